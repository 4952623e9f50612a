"""Elimination: from the equations to explicit state equations.

The primary variables are the unknowns; the continuity and compatibility
equations express every secondary variable in them, so each non-source,
non-state element contributes one equation that determines its own primary
variable.  Those equations are ordered by their dependencies (strongly
connected components of a directed graph); a variable that depends only on
solved ones is substituted directly, and only the coupled blocks (algebraic
loops among D-type elements and two-ports) are solved, linearly where they
are linear.

Dependent storage (an A-type link or a T-type tree branch) enters through
the derivative of its energy variable, a symbol ``D`` held unknown at
first.  Its energy variable is tied to the states by a compatibility or
continuity equation ``e = g(x, u)``; differentiating gives
``D = dg/dx * x' + dg/du * u'`` with ``x' = h(x, u, D)``, which is solved for
the ``D``.  This is exactly how the reflected inertia of thesis eq. 3.82
arises.

Every eliminated variable is kept as an expression of the states and
inputs in :attr:`StateModel.observed`, so any branch variable can be
recomputed after a simulation.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("series RLC")
>>> s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
>>> m = s.state_model(outputs=["V_R"])
>>> m.states, m.inputs
((i_L, V_C), (Vs,))
>>> m.A
Matrix([
[-R/L, -1/L],
[ 1/C,    0]])
>>> m.C, m.D
(Matrix([[R, 0]]), Matrix([[0]]))
"""

from dataclasses import dataclass, field
from functools import cached_property
from collections.abc import Mapping
from types import MappingProxyType
import random

import networkx as nx
import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.matrices.exceptions import DMNonInvertibleMatrixError
from sympy.polys.polyerrors import CoercionFailed

from .._api import params_alias
from .elements import EnergyType
from .parameters import resolve_parameters
from .formulation import elemental_relations
from ..exceptions import ModelError
from .tree import gc_paused
from .parsing import to_expr
from .classification import derivative_symbol, t, variables

__all__ = ["StateModel", "state_model"]


def source_values(system, names, values):
    """The default signal of each source in ``names``: ``values[name]``, else
    the element's own value (a float, or an expression of ``t``); sources
    with neither are left out."""
    out = {}
    for name in names:
        el = system.elements[name]
        if name in values:
            out[name] = values[name]
        elif el.value is not None:
            out[name] = float(el.value) if el.value.is_number else el.value
    return out


@dataclass(frozen=True)
class StateModel:
    """An explicit symbolic state model ``x' = f(x, u)``, ``y = g(x, u)``.

    Attributes
    ----------
    name : str
    states : tuple of sympy.Symbol
    state_branches : tuple of str
        The element branch each state belongs to.
    inputs : tuple of sympy.Symbol
        One per source, named after the source.
    parameters : tuple of sympy.Symbol
        Every parameter symbol in the model, sorted by name.
    rhs : tuple of sympy.Expr
        ``f(x, u)``, one per state.
    outputs : tuple of sympy.Symbol
        Output names.
    output_exprs : tuple of sympy.Expr
        ``g(x, u)``, one per output.
    observed : mapping
        Every branch across and through variable (and the derivative of
        each dependent-storage variable) as an expression of states and
        inputs.
    values : mapping
        Numeric parameter values known to the system (name to float).
    input_values : mapping
        Default input signals (name to number or expression of ``t``).
    tree : NormalTree
    variables : Variables
    """

    name: str
    states: tuple
    state_branches: tuple
    inputs: tuple
    parameters: tuple
    rhs: tuple
    outputs: tuple
    output_exprs: tuple
    observed: MappingProxyType
    values: MappingProxyType
    input_values: MappingProxyType
    tree: object = field(repr=False)
    variables: object = field(repr=False)

    # ------------------------------------------------------------- views
    @property
    def order(self):
        """Number of states."""
        return len(self.states)

    @cached_property
    def equations(self):
        """The state equations as ``Eq(dx/dt, f)``."""
        return tuple(sp.Eq(derivative_symbol(x), f, evaluate=False) for x, f in zip(self.states, self.rhs))

    @cached_property
    def output_equations(self):
        """The output equations as ``Eq(y, g)``."""
        return tuple(sp.Eq(y, g, evaluate=False) for y, g in zip(self.outputs, self.output_exprs))

    @cached_property
    def is_linear(self):
        """True when ``f`` and ``g`` are affine in the states and inputs with
        constant coefficients."""
        xu = set(self.states) | set(self.inputs)
        xut = xu | {t}
        for e in self.rhs + self.output_exprs:
            fs = e.free_symbols
            if t in fs:
                return False
            if _affine_terms(e, xu) is not None:
                continue  # affine by structure: every coefficient is free of xu (and of t)
            # d e / d v is zero for every v that does not occur in e
            for v in fs & xu:
                if sp.diff(e, v).free_symbols & xut:
                    return False
        return True

    def _linear(self, exprs, wrt):
        if not self.is_linear:
            raise ModelError(
                f"model {self.name!r} is nonlinear; linearize it about an operating point first"
            )
        if not exprs:
            return sp.zeros(0, len(wrt))
        if not wrt:
            return sp.zeros(len(exprs), 0)
        # the Jacobian, cancelled entry by entry, differentiating each
        # expression only by the variables it contains (the rest are zero)
        col = {v: j for j, v in enumerate(wrt)}
        M = sp.zeros(len(exprs), len(wrt))
        for i, e in enumerate(exprs):
            fs = e.free_symbols
            present = [v for v in wrt if v in fs]
            coeffs = _affine_terms(e, set(present)) if present else None
            for v in present:
                if coeffs is not None:
                    d = sp.Add(*coeffs[v]) if v in coeffs else sp.S.Zero
                else:
                    d = sp.diff(e, v)
                M[i, col[v]] = _cancel(d)
        return M

    @cached_property
    def A(self):
        """State matrix ``df/dx`` (linear models)."""
        return self._linear(list(self.rhs), list(self.states))

    @cached_property
    def B(self):
        """Input matrix ``df/du`` (linear models)."""
        return self._linear(list(self.rhs), list(self.inputs))

    @cached_property
    def C(self):
        """Output matrix ``dg/dx`` (linear models)."""
        return self._linear(list(self.output_exprs), list(self.states))

    @cached_property
    def D(self):
        """Feedthrough matrix ``dg/du`` (linear models)."""
        return self._linear(list(self.output_exprs), list(self.inputs))

    # ------------------------------------------------------------ queries
    def symbols(self):
        """Every name an output expression may use, mapped to its symbol."""
        table = {s.name: s for s in self.observed}
        table.update({s.name: s for s in self.states + self.inputs + self.parameters})
        return table

    def express(self, expr):
        """``expr`` (a string or sympy expression of branch variables,
        states, inputs and parameters) as an expression of states and inputs.

        Parameters
        ----------
        expr : str or sympy expression
            Branch variables, states, inputs and parameters.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
        >>> s.capacitor("C", "b")
        >>> s.state_model().express("V_R*i_R")
        (V_C**2 - 2*V_C*Vs + Vs**2)/R
        """
        table = self.symbols()
        e = to_expr(expr, "output", symbols=table) if isinstance(expr, str) else sp.sympify(expr)
        known = set(table.values()) | {t}
        unknown = sorted((s.name for s in e.free_symbols if s not in known))
        if unknown:
            raise ModelError(
                f"output {expr!s}: unknown name(s) {', '.join(unknown)}; outputs may use branch "
                "variables (e.g. " + ", ".join(sorted(s.name for s in self.observed)[:4]) + " ...), "
                "states, inputs and parameters"
            )
        obs = self.observed
        return _tidy(e.xreplace({s: obs[s] for s in e.free_symbols if s in obs}))

    def with_outputs(self, outputs):
        """A copy of the model with ``outputs`` (names or expressions).

        Parameters
        ----------
        outputs : sequence of str or sympy expression
            Names of branch variables, states or inputs, or expressions of them.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
        >>> s.capacitor("C", "b")
        >>> s.state_model().with_outputs(["i_C"]).output_exprs
        ((-V_C + Vs)/R,)
        """
        names, exprs = [], []
        for o in outputs:
            exprs.append(self.express(o))
            names.append(o if isinstance(o, sp.Symbol) else sp.Symbol(str(o)))
        d = dict(self.__dict__)
        for k in ("equations", "output_equations", "is_linear", "A", "B", "C", "D"):
            d.pop(k, None)
        d.update(outputs=tuple(names), output_exprs=tuple(exprs))
        return StateModel(**d)

    def numeric_values(self, params=None, *, values=None):
        """Every parameter's numeric value (name to float).

        Parameters
        ----------
        params : dict, optional
            Values by name overriding the model's own.
        values : dict, optional
            Deprecated alias of ``params``.

        Returns
        -------
        dict
            Parameter name to float.

        Raises
        ------
        ParameterError
            Naming an unknown parameter in ``params``, the parameters
            without a value, or a value that is not a finite real number.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
        >>> s.capacitor("C", "b")
        >>> s.state_model().numeric_values({"C": 1e-3})
        {'C': 0.001, 'R': 2.0}
        """
        params = params_alias("numeric_values", params, values)
        return resolve_parameters([p.name for p in self.parameters], self.values, params,
                                  where=f"model {self.name!r}")

    def __str__(self):
        from .printing import model_text

        return model_text(self)

    def _repr_latex_(self):
        from .printing import model_latex

        return "$\\displaystyle " + model_latex(self) + "$"


class _TidyOnRead(Mapping):
    """The observed expressions, each passed through :func:`_tidy` the first
    time it is read (cancelling every branch variable of a large network up
    front costs more than the rest of the derivation)."""

    __slots__ = ("_raw", "_done")

    def __init__(self, raw):
        self._raw = raw
        self._done = {}

    def __getitem__(self, key):
        try:
            return self._done[key]
        except KeyError:
            pass
        e = _tidy(self._raw[key])  # KeyError for an unknown key, as a dict
        self._done[key] = e
        return e

    def __iter__(self):
        return iter(self._raw)

    def __len__(self):
        return len(self._raw)

    def __contains__(self, key):
        return key in self._raw

    def __repr__(self):
        return repr(dict(self))

    def add_free_symbols(self, known, skip):
        """``known`` plus the free symbols of every tidied expression.

        Cancelling can only remove symbols, so an expression is tidied here
        only when its raw form has a symbol not yet in ``known | skip``."""
        known = set(known)
        for k, e in self._raw.items():
            if e.free_symbols - known - skip:
                known |= self[k].free_symbols
        return known


def _is_monomial(e):
    """A rational number times symbols to integer powers (which
    :func:`sympy.cancel` returns unchanged)."""
    if e.is_Symbol or e.is_Rational:
        return True
    if e.is_Pow:
        return e.base.is_Symbol and e.exp.is_Integer
    if e.is_Mul:
        return all(a.is_Symbol or a.is_Rational or (a.is_Pow and a.base.is_Symbol and a.exp.is_Integer)
                   for a in e.args)
    return False


def _cancel(e):
    """:func:`sympy.cancel`, skipped for a monomial (already canonical) and
    memoised (sympy expressions are immutable and hash by structure; a
    cancelled coefficient of a state equation is met again in ``A``)."""
    if _is_monomial(e):
        return e
    c = _CANCELLED.get(e)
    if c is None:
        # cancelling is for display; on a large multivariate expression sympy's
        # GCD can take minutes, so a large coefficient is kept as it is
        c = sp.cancel(e) if sp.count_ops(e) <= CANCEL_LIMIT else e
        if len(_CANCELLED) > 100_000:
            _CANCELLED.clear()
        _CANCELLED[e] = c
        _CANCELLED.setdefault(c, c)  # cancel is idempotent
    return c


_CANCELLED = {}

#: Largest expression (in sympy operations) that the derivation cancels into
#: one fraction; larger ones are kept unsimplified (still exact).
CANCEL_LIMIT = 400


def _affine_terms(e, xset):
    """``{x: [terms of its coefficient]}`` with key ``1`` for the terms free
    of ``xset``, when ``e`` is affine in ``xset`` by its structure (sums and
    products, no expansion); None otherwise."""
    fs = e.free_symbols
    if not fs & xset:
        return {1: [e]}
    if e in xset:
        return {e: [sp.S.One]}
    if e.is_Add:
        out = {}
        for a in e.args:
            d = _affine_terms(a, xset)
            if d is None:
                return None
            for k, v in d.items():
                out.setdefault(k, []).extend(v)
        return out
    if e.is_Mul:
        dep = [i for i, a in enumerate(e.args) if a.free_symbols & xset]
        if len(dep) != 1:
            return None
        d = _affine_terms(e.args[dep[0]], xset)
        if d is None:
            return None
        rest = sp.Mul(*[a for i, a in enumerate(e.args) if i != dep[0]])
        return {k: [rest * c for c in v] for k, v in d.items()}
    return None


def _affine_coeffs(e, xs):
    """``{x: cancelled coefficient}`` of the ``xs`` in ``e`` when ``e`` is
    structurally affine in them with no constant term; None otherwise."""
    d = _affine_terms(e, set(xs))
    if d is None:
        return None
    if 1 in d and sp.Add(*d.pop(1)) != 0:
        return None
    out = {}
    for x in xs:
        if x in d:
            c = _cancel(sp.Add(*d[x]))
            if c != 0:
                out[x] = c
    return out


def _tidy(e):
    """Light simplification: one fraction per coefficient."""
    try:
        return sp.cancel(e) if e.count_ops() <= CANCEL_LIMIT else e
    except (sp.PolynomialError, TypeError, ValueError):
        return e


def _collect(e, xs):
    """Write ``e`` as a sum of cancelled coefficients times ``xs`` when it is
    affine in them (one fraction per coefficient, as the thesis writes
    eq. 3.84); otherwise a light :func:`_tidy`."""
    fast = _collect_affine(e, xs)
    if fast is not None:
        return fast
    if sp.count_ops(e) > CANCEL_LIMIT:
        return e
    try:
        num, den = sp.fraction(sp.cancel(e))
    except (sp.PolynomialError, TypeError, ValueError):
        return e
    if den.free_symbols & set(xs):
        return num / den
    try:
        p = sp.Poly(num, *xs) if xs else None
    except sp.PolynomialError:
        return num / den
    if p is None or p.total_degree() > 1:
        return num / den
    terms = []
    for x in xs:
        c = p.coeff_monomial(x)
        if c != 0:
            terms.append(sp.cancel(c / den) * x)
    c0 = p.coeff_monomial(1)
    if c0 != 0:
        terms.append(sp.cancel(c0 / den))
    return sp.Add(*terms)


def _collect_affine(e, xs):
    """:func:`_collect` without cancelling or expanding all of ``e``: when
    ``e`` is affine in ``xs`` with no constant term, the coefficient of
    ``x`` is ``de/dx``, and cancelling it gives the same canonical fraction
    as the polynomial route.  None when that does not apply."""
    if not xs:
        return None
    fs = e.free_symbols
    present = [x for x in xs if x in fs]
    if not present:
        return None
    coeffs = _affine_coeffs(e, present)
    if coeffs is None:
        if e.xreplace({x: 0 for x in present}) != 0:
            return None
        xset = set(xs)
        coeffs = {}
        for x in present:
            d = sp.diff(e, x)
            if d.free_symbols & xset:
                return None
            d = _cancel(d)
            if d != 0:
                coeffs[x] = d
    return sp.Add(*[c * x for x, c in coeffs.items()])


def state_model(system, tree=None, outputs=None):
    """Derive the state model of ``system``.

    Parameters
    ----------
    system : lineargraph.System
    tree : NormalTree, optional
        Default: ``system.normal_tree()``.
    outputs : sequence, optional
        Output names or expressions (strings or sympy) of branch
        variables, e.g. ``["U_m", "V_R*i_R"]``.

    Returns
    -------
    StateModel

    Raises
    ------
    ModelError
        When an algebraic loop is singular or has no unique solution, or
        dependent storage is of higher index.
    """
    with gc_paused():
        return _state_model(system, tree, outputs)


def _state_model(system, tree, outputs):
    tree = tree if tree is not None else system.normal_tree()
    v = variables(system, tree)
    a, f = v.across, v.through
    in_tree = set(tree.tree)
    et = tree.etypes

    # every across / through variable in terms of primaries
    A_expr, F_expr = {}, {}
    for b in et:
        A_expr[b] = a[b] if b in in_tree else sp.Add(*[c * a[br] for br, c in tree.loops[b]])
        F_expr[b] = f[b] if b not in in_tree else sp.Add(*[c * f[l] for l, c in tree.cutsets[b]])

    # known primaries: sources and states
    known = {}
    elem_of = {}
    for _, _, k, d in system.graph.edges(keys=True, data=True):
        elem_of[k] = d["element"]
    for b in et:
        if et[b] is EnergyType.ACROSS_SOURCE:
            known[a[b]] = sp.Symbol(elem_of[b])
        elif et[b] is EnergyType.THROUGH_SOURCE:
            known[f[b]] = sp.Symbol(elem_of[b])
    states = set(v.states)

    # one equation per unknown primary: ("x", rhs) explicit, ("i", expr) implicit (= 0)
    eqs = {}
    dsym = {}
    state_rhs = {}
    for name, b, kind, p in elemental_relations(system, a, f):
        if kind in ("TF", "GY"):
            b1, b2 = b
            if kind == "TF":
                if b1 in in_tree:
                    eqs[a[b1]] = ("x", p * A_expr[b2], name)
                    eqs[f[b2]] = ("x", -p * F_expr[b1], name)
                else:
                    eqs[a[b2]] = ("x", A_expr[b1] / p, name)
                    eqs[f[b1]] = ("x", -F_expr[b2] / p, name)
            else:
                if b1 in in_tree and b2 in in_tree:
                    eqs[a[b1]] = ("x", p * F_expr[b2], name)
                    eqs[a[b2]] = ("x", -p * F_expr[b1], name)
                else:
                    eqs[f[b2]] = ("x", A_expr[b1] / p, name)
                    eqs[f[b1]] = ("x", -A_expr[b2] / p, name)
            continue
        tb = b in in_tree
        if kind == "A":
            if tb:
                state_rhs[a[b]] = F_expr[b] / p
            else:
                D = derivative_symbol(a[b])
                dsym[b] = D
                eqs[f[b]] = ("x", p * D, name)
        elif kind in ("T", "Tk"):
            law = (lambda e: e / p) if kind == "T" else (lambda e: p * e)
            if not tb:
                state_rhs[f[b]] = law(A_expr[b])
            else:
                D = derivative_symbol(f[b])
                dsym[b] = D
                eqs[a[b]] = ("x", p * D if kind == "T" else D / p, name)
        elif kind == "R":
            eqs[a[b] if tb else f[b]] = ("x", p * F_expr[b], name) if tb else ("x", A_expr[b] / p, name)
        elif kind == "G":
            eqs[a[b] if tb else f[b]] = ("x", F_expr[b] / p, name) if tb else ("x", p * A_expr[b], name)
        elif kind == "NLf":  # f = g(a)
            if tb:
                eqs[a[b]] = ("i", F_expr[b] - p, name)
            else:
                eqs[f[b]] = ("x", p.xreplace({a[b]: A_expr[b]}), name)
        elif kind == "NLa":  # a = h(f)
            if tb:
                eqs[a[b]] = ("x", p.xreplace({f[b]: F_expr[b]}), name)
            else:
                eqs[f[b]] = ("i", A_expr[b] - p, name)

    sol = _solve_algebraic(eqs, known, system)

    def sub(e):
        return e.xreplace(sol).xreplace(known)

    xs = list(v.states)
    us = list(v.inputs)
    h = {x: sub(state_rhs[x]) for x in xs}

    # dependent storage
    if dsym:
        Ds = list(dsym.values())
        udots = {u: derivative_symbol(u) for u in us}
        cons = []
        for b, D in dsym.items():
            g = sub(A_expr[b] if et[b] is EnergyType.A else F_expr[b])
            if g.free_symbols & set(Ds):
                raise ModelError(
                    f"dependent storage element {elem_of[b]!r}: its energy variable depends on "
                    "another storage element's derivative (higher-index model); add a small "
                    "dissipative element to decouple them"
                )
            dg = sp.Add(*[sp.diff(g, x) * h[x] for x in xs]) + sp.Add(
                *[sp.diff(g, u) * udots[u] for u in us])
            cons.append(D - dg)
        Dsol = _solve_block(cons, Ds, "dependent storage " + ", ".join(elem_of[b] for b in dsym),
                            system)
        h = {x: e.xreplace(Dsol) for x, e in h.items()}
        for x, e in h.items():
            bad = e.free_symbols & set(udots.values())
            if bad:
                u = next(u for u, d in udots.items() if d in bad)
                raise ModelError(
                    f"the state equation of {x} needs the derivative of input {u}: a dependent "
                    f"storage element ({', '.join(elem_of[b] for b in dsym)}) is driven directly by "
                    f"source {u}; add a series resistance or make it an independent storage"
                )
        sol = {k: e.xreplace(Dsol) for k, e in sol.items()}
        sol.update(Dsol)
    rhs = tuple(_collect(h[x], xs + us) for x in xs)

    observed = {}
    for b in et:
        observed[a[b]] = sub(A_expr[b]) if not dsym else sub(A_expr[b]).xreplace(sol)
        observed[f[b]] = sub(F_expr[b]) if not dsym else sub(F_expr[b]).xreplace(sol)
    for D in dsym.values():
        observed[D] = sol[D]
    observed = _TidyOnRead(observed)

    params = set()
    for e in rhs:
        params |= e.free_symbols
    params = observed.add_free_symbols(params, set(xs) | set(us) | {t})
    params -= set(xs) | set(us) | {t}
    params -= {derivative_symbol(u) for u in us}
    input_values = source_values(system, [u.name for u in us], system.values)
    model = StateModel(
        name=system.name, states=tuple(xs), state_branches=tuple(tree.states), inputs=tuple(us),
        parameters=tuple(sorted(params, key=lambda s: s.name)), rhs=rhs, outputs=(),
        output_exprs=(), observed=MappingProxyType(observed),
        values=MappingProxyType({k: val for k, val in system.values.items()
                                 if k not in {u.name for u in us}}),
        input_values=MappingProxyType(input_values), tree=tree, variables=v)
    if outputs:
        model = model.with_outputs(outputs)
    return model


def _solve_algebraic(eqs, known, system):
    """Solve the per-element equations for the unknown primaries."""
    unknowns = set(eqs)
    g = nx.DiGraph()
    g.add_nodes_from(eqs)
    for z, (form, e, _) in eqs.items():
        for s in e.free_symbols:
            if s in unknowns:
                g.add_edge(s, z)  # z needs s
    sol = {}
    cond = nx.condensation(g)
    for c in nx.topological_sort(cond):
        block = list(cond.nodes[c]["members"])
        if len(block) == 1:
            z = block[0]
            form, e, name = eqs[z]
            if form == "x" and z not in e.free_symbols:
                sol[z] = e.xreplace(sol).xreplace(known)
                continue
        block.sort(key=lambda s: s.name)
        exprs = []
        for z in block:
            form, e, name = eqs[z]
            e = e.xreplace(sol).xreplace(known)
            exprs.append(z - e if form == "x" else e)
        names = sorted({eqs[z][2] for z in block})
        sol.update(_solve_block(exprs, block, "algebraic loop among " + ", ".join(names), system))
    return sol


def _solve_block(exprs, unknowns, what, system):
    """Solve ``exprs == 0`` for ``unknowns``; linear when possible.

    A linear block is solved exactly over the field of rational functions
    of its symbols (sympy's DomainMatrix), which gives each unknown as one
    cancelled fraction and detects a singular block exactly.
    """
    try:
        M, rhs = sp.linear_eq_to_matrix(exprs, unknowns)
        linear = True
    except (sp.polys.polyerrors.PolynomialError, ValueError, NotImplementedError):
        linear = False
    if linear:
        if len(unknowns) == 1:
            if M[0, 0] == 0:
                raise ModelError(f"{what}: the equations are singular")
            return {unknowns[0]: sp.cancel(rhs[0] / M[0, 0])}
        try:
            Md = DomainMatrix.from_Matrix(M)
            bd = DomainMatrix.from_Matrix(rhs)
            Md, bd = Md.unify(bd)
            Md, bd = Md.to_field(), bd.to_field()
            x = Md.lu_solve(bd).to_Matrix()
        except DMNonInvertibleMatrixError:
            raise ModelError(
                f"{what}: the equations are singular (the elements over- or under-determine "
                "each other's variables)"
            ) from None
        except (CoercionFailed, NotImplementedError, ValueError):
            _check_regular(M, what, system)
            x = M.LUsolve(rhs)
        return {z: xi for z, xi in zip(unknowns, x)}
    try:
        sols = sp.solve(exprs, unknowns, dict=True)
    except (NotImplementedError, ValueError, TypeError) as exc:
        raise ModelError(f"{what}: sympy cannot solve the nonlinear equations ({exc})") from None
    if len(sols) != 1 or set(sols[0]) != set(unknowns):
        raise ModelError(
            f"{what}: the nonlinear equations have {len(sols)} solutions for "
            f"{', '.join(map(str, unknowns))}; give the law in the other causal form "
            "(across as a function of through or the reverse)"
        )
    return sols[0]


def _check_regular(M, what, system):
    """Raise ModelError if ``M`` is singular for generic parameter values."""
    syms = sorted(M.free_symbols, key=str)
    rng = random.Random(12345)
    vals = {s: sp.Float(system.values.get(s.name, rng.uniform(0.5, 2.0))) for s in syms}
    import numpy as np

    try:
        Mn = np.array(M.xreplace(vals).evalf(), dtype=float)
    except (TypeError, ValueError):
        return
    if Mn.size and np.linalg.matrix_rank(Mn) < Mn.shape[0]:
        raise ModelError(
            f"{what}: the equations are singular (the elements over- or under-determine "
            "each other's variables)"
        )

