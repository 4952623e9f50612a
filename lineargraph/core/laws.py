"""Elemental laws: one object per law form, the only place a law is written.

Every element kind (:data:`lineargraph.core.elements.KINDS`) points to one
law object (:attr:`ElementKind.law`).  A law object gives

* :meth:`~Law.elemental`: its elemental equation(s) as written for display
  (``dV_C/dt = i_C/C``), which :func:`lineargraph.core.formulation.equations`
  lists in :attr:`EquationSet.elemental`;
* :meth:`~Law.causal`: its causal (oriented) form for a tree placement of
  its branch(es), as :class:`CausalEquation` objects: which variable each
  equation determines and from what.  These are the equations the
  symbolic elimination (:func:`lineargraph.core.reduction.state_model`), the
  numeric fast path (:func:`lineargraph.numeric.fastpath.numeric_state_space`)
  and the derivation traces (:mod:`lineargraph.teaching.trace`) read.

A variable is named by a :class:`Var`: ``Var("a", b)`` / ``Var("f", b)``
the across / through variable of branch ``b``, ``Var("da", b)`` /
``Var("df", b)`` their time derivatives; ``Var("e", b)`` / ``Var("de", b)``
the energy variable of a nonlinear storage element (its state: charge,
momentum, volume, flux linkage, displacement, angle) and its derivative.  A linear causal equation is a sum
of terms ``(coefficient, Var)``, the coefficient computed from the
element's parameter ``p`` by plain arithmetic, so it is a sympy expression
when ``p`` is the parameter symbol and a float when ``p`` is its value.  A
nonlinear one is a sympy expression of branch symbols.

Laws, with ``p`` the element's parameter (primary variables: the across
variable of a tree branch, the through variable of a link):

=================  ===================  =====================================
law                form                 causal forms (tree / link)
=================  ===================  =====================================
:data:`CAPACITIVE`  ``f = p da/dt``     state ``da/dt = f/p`` /
                                        dependent storage ``f = p da/dt``
:data:`INDUCTIVE`   ``a = p df/dt``     dependent storage ``a = p df/dt`` /
                                        state ``df/dt = a/p``
:data:`STIFFNESS`   ``df/dt = p a``     dependent storage ``a = (df/dt)/p`` /
                                        state ``df/dt = p a``
:data:`RESISTIVE`   ``a = p f``         ``a = p f`` / ``f = a/p``
:data:`CONDUCTIVE`  ``f = p a``         ``a = f/p`` / ``f = p a``
nonlinear, through  ``f = g(a)``        ``0 = f - g(a)`` for ``a`` /
                                        ``f = g(a)``
nonlinear, across   ``a = h(f)``        ``a = h(f)`` /
                                        ``0 = a - h(f)`` for ``f``
:data:`NONLINEAR_A` ``de/dt = f``,      state ``de/dt = f``, ``a = phi(e)`` /
                    ``a = phi(e)``      dependent ``f = de/dt``, ``e = phi^-1(a)``
:data:`NONLINEAR_T` ``de/dt = a``,      dependent ``a = de/dt``, ``e = phi^-1(f)`` /
                    ``f = phi(e)``      state ``de/dt = a``, ``f = phi(e)``
:data:`TRANSFORMER` ``a1 = N a2``,      port 1 in the tree: ``a1 = N a2``,
                    ``f2 = -N f1``      ``f2 = -N f1``; port 2 in the tree:
                                        ``a2 = a1/N``, ``f1 = -f2/N``
:data:`GYRATOR`     ``a1 = G f2``,      both ports in the tree: ``a1 = G f2``,
                    ``a2 = -G f1``      ``a2 = -G f1``; both links:
                                        ``f2 = a1/G``, ``f1 = -a2/G``
=================  ===================  =====================================

Adding a law is one class (or one instance of :class:`LinearOnePort`) here
and a kind pointing to it.

Examples
--------
>>> import sympy as sp
>>> N = sp.Symbol("N")
>>> [str(c) for c in TRANSFORMER.causal(("n_1", "n_2"), (False, True), N)]
['a(n_2) = a(n_1)/N', 'f(n_1) = -f(n_2)/N']
>>> [str(c) for c in CAPACITIVE.causal(("C",), (True,), sp.Symbol("C"))]
['da(C) = f(C)/C']
"""

import random
from dataclasses import dataclass
from typing import NamedTuple

import sympy as sp

from ..exceptions import ModelError

__all__ = ["Var", "CausalEquation", "Law", "LinearOnePort", "NonlinearDissipator",
           "NonlinearStorage", "Transformer", "Gyrator", "CAPACITIVE", "INDUCTIVE",
           "STIFFNESS", "RESISTIVE", "CONDUCTIVE", "NONLINEAR", "NONLINEAR_A", "NONLINEAR_T",
           "TRANSFORMER", "GYRATOR"]


class Var(NamedTuple):
    """A branch variable: ``which`` is ``"a"``, ``"f"`` (across, through),
    ``"e"`` (a nonlinear storage element's energy variable) or ``"da"``,
    ``"df"``, ``"de"`` (their time derivatives); ``branch`` the branch key.

    >>> Var("da", "C").derivative_of
    Var(which='a', branch='C')
    """

    which: str
    branch: str

    @property
    def is_derivative(self):
        return self.which in ("da", "df", "de")

    @property
    def derivative_of(self):
        """The variable whose derivative this is (None for a plain variable)."""
        return Var(self.which[1], self.branch) if self.is_derivative else None

    def __str__(self):
        return f"{self.which}({self.branch})"


@dataclass(frozen=True)
class CausalEquation:
    """One oriented elemental equation: ``target`` is determined by it.

    Attributes
    ----------
    target : Var
        The variable the equation determines: a primary variable of the
        element, or the derivative of a state (``role == "state"``).
    terms : tuple of (coefficient, Var) or None
        Linear form: ``target = sum(coefficient * var)``.
    expr : sympy.Expr or None
        Nonlinear form, in the branch symbols listed in ``symbols``:
        ``target = expr``, or ``0 = expr`` when ``implicit``.
    symbols : tuple of (sympy.Symbol, Var)
        The branch symbols ``expr`` is written in.
    implicit : bool
    role : str
        ``"state"`` (a state's derivative from its elemental law),
        ``"dependent"`` (a dependent storage element's primary variable, from
        the derivative of its energy variable) or ``"algebraic"``.
    energy : sympy.Expr or None
        For a ``"dependent"`` equation whose energy variable is not the
        plain variable its derivative term names (nonlinear storage): the
        energy variable in the branch symbols of ``symbols`` (the inverse
        of its law, ``e = phi^-1(a)``).
    energy_rate : sympy.Expr or None
        With ``energy``: its derivative with respect to the branch symbol
        of ``symbols`` by the inverse function theorem,
        ``d phi^-1/da = 1/phi'(phi^-1(a))``, so that the derivation never
        differentiates the inverse itself (the real root of a cubic law is
        a nested radical whose derivative is several times its size).

    Examples
    --------
    >>> import sympy as sp
    >>> c = RESISTIVE.causal(("R",), (False,), sp.Symbol("R"))[0]
    >>> c.target, c.terms, c.rhs(lambda v: sp.Symbol(str(v)))
    (Var(which='f', branch='R'), ((1/R, Var(which='a', branch='R')),), a(R)/R)
    """

    target: Var
    terms: tuple = None
    expr: object = None
    symbols: tuple = ()
    implicit: bool = False
    role: str = "algebraic"
    energy: object = None
    energy_rate: object = None

    @property
    def linear(self):
        return self.terms is not None

    def energy_value(self, value):
        """The energy variable of a ``"dependent"`` equation with every
        variable replaced by ``value(var)``: its ``energy`` expression, or
        the variable whose derivative its one term is."""
        if self.energy is None:
            ((_, d),) = self.terms
            return value(d.derivative_of)
        return self.energy.xreplace({s: value(v) for s, v in self.symbols})

    def energy_rate_value(self, value):
        """:attr:`energy_rate` with every variable replaced by ``value(var)``
        (None when the equation has none)."""
        if self.energy_rate is None:
            return None
        return self.energy_rate.xreplace({s: value(v) for s, v in self.symbols})

    def rhs(self, value):
        """The right-hand side with every variable replaced by ``value(var)``
        (a symbol, or an expression of the primary variables)."""
        if self.terms is not None:
            return add_terms([c * value(v) for c, v in self.terms])
        return self.expr.xreplace({s: value(v) for s, v in self.symbols})

    def __str__(self):
        lhs = "0" if self.implicit else str(self.target)
        return f"{lhs} = {sp.sstr(self.rhs(lambda v: sp.Symbol(str(v))))}"


def add_terms(terms):
    """``sympy.Add(*terms)``, without sympy's call for a single sympy term
    (``Add(x)`` is ``x``): most causal equations and coefficients of the
    derivation are one term.  Shared with :mod:`lineargraph.core.formulation`,
    :mod:`lineargraph.core.reduction` and :mod:`lineargraph.core.model`.

    >>> x, y = sp.symbols("x y")
    >>> add_terms([x]) is x, add_terms([x, y, x]), add_terms([2.0])
    (True, 2*x + y, 2.00000000000000)
    """
    if len(terms) == 1 and isinstance(terms[0], sp.Basic):
        return terms[0]
    return sp.Add(*terms)


def scaled(p, power, sign=1):
    """A law's coefficient from its parameter ``p``: ``p`` (``power`` 1) or
    ``1/p`` (``power`` -1), negated when ``sign`` is -1, written as the
    laws write them (``1 / p``, ``-1 / p``, ``-p``).  For a sympy ``p`` the
    result is memoised: each element's law is read for its displayed
    equation and again for its causal form, and each ``1 / p`` is a sympy
    construction; a number is computed each time.

    >>> R = sp.Symbol("R")
    >>> scaled(R, -1), scaled(R, -1, -1), scaled(R, 1, -1), scaled(4.0, -1)
    (1/R, -1/R, -R, 0.25)
    """
    if not isinstance(p, sp.Basic):
        return _scale(p, power, sign)
    key = (p, power, sign)
    c = _SCALED.get(key)
    if c is None:
        c = _scale(p, power, sign)
        if len(_SCALED) > 100_000:
            _SCALED.clear()
        _SCALED[key] = c
    return c


def _scale(p, power, sign):
    if power == -1:
        return 1 / p if sign == 1 else -1 / p
    return p if sign == 1 else -p


_SCALED = {}


class Law:
    """The interface of a law object (one per law form).

    Attributes
    ----------
    name : str
    linear : bool
        True when the causal forms are linear (terms with coefficients).
    """

    name = ""
    linear = True

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        """The causal equations for the placement ``in_tree`` (one bool per
        branch), with ``p`` the parameter (a sympy expression or a number).
        ``element``, ``across`` and ``through`` (branch key to symbol) are
        read by nonlinear laws only."""
        raise NotImplementedError

    def elemental(self, branches, p, element, value):
        """The elemental equation(s) as written for display, as
        ``sympy.Eq``; ``value(var)`` gives the symbol of a variable."""
        raise NotImplementedError

    def __repr__(self):
        return f"<law {self.name}>"


def _eq(c, value):
    return sp.Eq(value(c.target), c.rhs(value), evaluate=False)


class LinearOnePort(Law):
    """A linear one-port law ``lhs = p * rhs``, each side one of ``"a"``,
    ``"f"``, ``"da"``, ``"df"``.

    Its causal form for one placement is written once for every such law:
    the element determines its primary variable (across in the tree,
    through as a link); when the law does not contain that variable but
    its derivative, the law gives the derivative (a state equation).

    >>> import sympy as sp
    >>> [str(c) for c in STIFFNESS.causal(("k",), (True,), sp.Symbol("k"))]
    ['a(k) = df(k)/k']
    """

    def __init__(self, name, lhs, rhs, storage):
        self.name, self.lhs, self.rhs, self.storage = name, lhs, rhs, storage

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        (b,), (tb,) = branches, in_tree
        primary = "a" if tb else "f"
        target = primary if primary in (self.lhs, self.rhs) else "d" + primary
        if target == self.lhs:
            coef, other = p, self.rhs
        else:
            coef, other = scaled(p, -1), self.lhs
        role = ("state" if target.startswith("d") else
                "dependent" if other.startswith("d") else "algebraic")
        return (CausalEquation(Var(target, b), ((coef, Var(other, b)),), role=role),)

    def elemental(self, branches, p, element, value):
        (b,) = branches
        if self.storage:  # the state form: the derivative of the energy variable
            state = "a" if self.storage == "A" else "f"
            (c,) = self.causal(branches, (state == "a",), p)
            return (_eq(c, value),)
        return (sp.Eq(value(Var(self.lhs, b)), p * value(Var(self.rhs, b)), evaluate=False),)


#: ``f = p da/dt``: capacitor, mass, inertia, fluid and thermal capacitance.
CAPACITIVE = LinearOnePort("capacitive", "f", "da", "A")
#: ``a = p df/dt``: inductor, fluid inertance.
INDUCTIVE = LinearOnePort("inductive", "a", "df", "T")
#: ``df/dt = p a``: spring, torsional spring (``p`` a stiffness).
STIFFNESS = LinearOnePort("stiffness", "df", "a", "T")
#: ``a = p f``: resistor, fluid and thermal resistance.
RESISTIVE = LinearOnePort("resistive", "a", "f", None)
#: ``f = p a``: damper, rotational damper (``p`` a conductance).
CONDUCTIVE = LinearOnePort("conductive", "f", "a", None)


class NonlinearDissipator(Law):
    """A nonlinear dissipator, its law given per element
    (:attr:`Element.law`): ``("through", g)`` for ``f = g(a)`` or
    ``("across", h)`` for ``a = h(f)``, written with the symbols ``a`` and
    ``f``.  The explicit form applies where the law's left side is the
    primary variable; elsewhere the equation is implicit.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v")
    >>> s.nonlinear("d", "v", domain="translational", through="c*a**3")
    >>> el, v = s.elements["d"], s.variables()
    >>> str(NONLINEAR.causal(el.branches, (True,), None, el, v.across, v.through)[0])
    '0 = -a(d)**3*c + f(d)'
    """

    name = "nonlinear"
    linear = False

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        (b,), (tb,) = branches, in_tree
        which, law = element.law
        a, f = across[b], through[b]
        syms = ((a, Var("a", b)), (f, Var("f", b)))
        if which == "through":
            lhs, expr = "f", law.xreplace({sp.Symbol("a"): a})
        else:
            lhs, expr = "a", law.xreplace({sp.Symbol("f"): f})
        primary = "a" if tb else "f"
        if primary == lhs:
            return (CausalEquation(Var(lhs, b), expr=expr, symbols=syms),)
        own = a if lhs == "a" else f
        return (CausalEquation(Var(primary, b), expr=own - expr, symbols=syms, implicit=True),)

    def elemental(self, branches, p, element, value):
        (b,) = branches
        tb = element.law[0] == "across"  # the placement where the law is explicit
        (c,) = self.causal(branches, (tb,), p, element, {b: value(Var("a", b))},
                           {b: value(Var("f", b))})
        return (_eq(c, value),)


#: Nonlinear dissipator (kind ``nonlinear``).
NONLINEAR = NonlinearDissipator()


class NonlinearStorage(Law):
    """Nonlinear storage: the element's energy variable ``e`` is its state
    (an A-type element's ``e = integral of f``: charge, momentum, volume,
    heat; a T-type's ``e = integral of a``: flux linkage, displacement,
    angle, pressure momentum), and its law, given per element
    (:attr:`Element.law`, ``("storage", phi)`` written in the state symbol
    :attr:`Element.state`), is ``a = phi(e)`` (A-type) or ``f = phi(e)``
    (T-type).

    Placed as a state (an A-type tree branch, a T-type link) it gives
    ``de/dt = f`` (``a``) and its primary variable ``a = phi(e)``
    (``f = phi(e)``).  Placed as dependent storage it gives its primary
    variable ``f = de/dt`` (``a = de/dt``) with the energy variable
    ``e = phi^-1(a)`` (``phi^-1(f)``): the inverse of its law, which must be
    unique (a :class:`~lineargraph.exceptions.ModelError` naming the
    element otherwise).

    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
    >>> s.nonlinear_spring("k", "v", force="k1*x + k3*x**3")
    >>> el, v = s.elements["k"], s.variables()
    >>> [str(c) for c in NONLINEAR_T.causal(el.branches, (False,), None, el, v.across, v.through)]
    ['de(k) = a(k)', 'f(k) = e(k)**3*k3 + e(k)*k1']
    """

    linear = False

    def __init__(self, etype):
        self.etype = etype
        self.name = f"nonlinear storage {etype}"

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        (b,), (tb,) = branches, in_tree
        own, other = ("a", "f") if self.etype == "A" else ("f", "a")
        e = sp.Symbol(element.state)
        syms = ((e, Var("e", b)),)
        if tb == (self.etype == "A"):  # a state
            return (CausalEquation(Var("de", b), ((1, Var(other, b)),), role="state"),
                    CausalEquation(Var(own, b), expr=element.law[1], symbols=syms))
        x = (across if own == "a" else through)[b]
        inverse = self.inverse(element, x)
        rate = 1 / sp.diff(element.law[1], e).xreplace({e: inverse})
        return (CausalEquation(Var(other, b), ((1, Var("de", b)),), role="dependent",
                               energy=inverse, energy_rate=rate, symbols=((x, Var(own, b)),)),)

    def inverse(self, element, x):
        """The energy variable of ``element`` as a function of ``x`` (its
        across or through symbol), the unique solution of its law; a
        :class:`ModelError` naming the element when there is none or several."""
        e = sp.Symbol(element.state)
        law = element.law[1]
        var = "across" if self.etype == "A" else "through"
        try:
            sols = sp.solve(sp.Eq(x, law), e, dict=True)
        except (NotImplementedError, ValueError, TypeError):
            sols = None
        if sols:  # the variables are real: a branch through the complex plane is none
            sols = [d for d in sols if not d.get(e, sp.I).has(sp.I)]
        if sols and len(sols) > 1:
            sols = [d for d in sols if _real_inverse(d.get(e), law, e, x)]
        if not sols or len(sols) != 1 or e not in sols[0]:
            found = "no" if not sols else f"{len(sols)}"
            raise ModelError(
                f"nonlinear storage element {element.name!r}: the normal tree makes it dependent "
                f"storage, which needs its energy variable {e} as a function of its {var} "
                f"variable {x}, but its law {x} = {law} is not invertible (sympy finds {found} "
                "real solutions); give the other storage element on its loop or cut-set a series "
                "dissipator, or a law with a unique inverse")
        return sols[0][e]

    def elemental(self, branches, p, element, value):
        tb = self.etype == "A"  # the state placement
        return tuple(_eq(c, value) for c in self.causal(branches, (tb,), p, element))


def _real_inverse(candidate, law, e, x, n=6):
    """True when ``candidate`` (an expression of ``x``) is a real inverse of
    ``law`` (an expression of ``e``) at ``n`` sample points: ``x`` of both
    signs, every other symbol (parameters, as everywhere in the derivation's
    numeric checks, and any state or input the law reads) drawn from
    ``(0.5, 2)``.  Picks the real branch among the solutions sympy returns
    without assumptions (``a*sinh(e/b) = x`` has ``b*log((x -+ sqrt(x**2 +
    a**2))/a)``, of which only ``+`` is real)."""
    if candidate is None:
        return False
    rng = random.Random(20261215)
    others = sorted((candidate.free_symbols | law.free_symbols) - {e, x}, key=str)
    for i in range(n):
        vals = {s: sp.Float(rng.uniform(0.5, 2.0)) for s in others}
        vals[x] = sp.Float(rng.uniform(0.1, 2.0) * (-1) ** i)
        try:
            v = complex(candidate.evalf(subs=vals))
            back = complex(law.evalf(subs={**vals, e: sp.Float(v.real)}))
        except (TypeError, ValueError, ZeroDivisionError):
            return False
        scale = 1.0 + abs(v)
        if abs(v.imag) > 1e-9 * scale or abs(back - complex(vals[x])) > 1e-8 * (1 + abs(back)):
            return False
    return True


#: Nonlinear A-type storage (kind ``nonlinear_A``): ``de/dt = f``, ``a = phi(e)``.
NONLINEAR_A = NonlinearStorage("A")
#: Nonlinear T-type storage (kind ``nonlinear_T``): ``de/dt = a``, ``f = phi(e)``.
NONLINEAR_T = NonlinearStorage("T")


class Transformer(Law):
    """Ideal transformer, ratio ``N``: ``a1 = N a2`` and ``f2 = -N f1``.

    The placement is decided by port 1 (a normal tree holds exactly one of
    the two ports).

    >>> import sympy as sp
    >>> [str(c) for c in TRANSFORMER.causal(("t_1", "t_2"), (True, False), sp.Symbol("N"))]
    ['a(t_1) = N*a(t_2)', 'f(t_2) = -N*f(t_1)']
    """

    name = "transformer"

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        b1, b2 = branches
        if in_tree[0]:
            return (CausalEquation(Var("a", b1), ((p, Var("a", b2)),)),
                    CausalEquation(Var("f", b2), ((scaled(p, 1, -1), Var("f", b1)),)))
        return (CausalEquation(Var("a", b2), ((scaled(p, -1), Var("a", b1)),)),
                CausalEquation(Var("f", b1), ((scaled(p, -1, -1), Var("f", b2)),)))

    def elemental(self, branches, p, element, value):
        return tuple(_eq(c, value) for c in self.causal(branches, (True, False), p))


class Gyrator(Law):
    """Ideal gyrator, modulus ``G``: ``a1 = G f2`` and ``a2 = -G f1``.

    The placement is both ports in the tree, or (otherwise) both links.

    >>> import sympy as sp
    >>> [str(c) for c in GYRATOR.causal(("g_1", "g_2"), (False, False), sp.Symbol("G"))]
    ['f(g_2) = a(g_1)/G', 'f(g_1) = -a(g_2)/G']
    """

    name = "gyrator"

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        b1, b2 = branches
        if in_tree[0] and in_tree[1]:
            return (CausalEquation(Var("a", b1), ((p, Var("f", b2)),)),
                    CausalEquation(Var("a", b2), ((scaled(p, 1, -1), Var("f", b1)),)))
        return (CausalEquation(Var("f", b2), ((scaled(p, -1), Var("a", b1)),)),
                CausalEquation(Var("f", b1), ((scaled(p, -1, -1), Var("a", b2)),)))

    def elemental(self, branches, p, element, value):
        return tuple(_eq(c, value) for c in self.causal(branches, (True, True), p))


#: Ideal transformer (kind ``transformer``).
TRANSFORMER = Transformer()
#: Ideal gyrator (kinds ``gyrator``, and a piston of modulus ``1/A``).
GYRATOR = Gyrator()
