"""The symbolic state model: :class:`StateModel`, immutable.

:func:`lineargraph.core.reduction.state_model` derives it; this module
holds the model and its views (``A``, ``B``, ``C``, ``D`` of a linear
model, outputs, numeric parameter values) and the light algebra those
views and the elimination share (one cancelled fraction per coefficient).

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> m = s.state_model()
>>> type(m) is StateModel, m.states, m.A
(True, (V_C,), Matrix([[-1/(C*R)]]))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import sympy as sp
from sympy.polys.domains import EXRAW
from sympy.polys.matrices import DomainMatrix

from .._api import Params, checked_arguments, params_alias
from ..exceptions import ModelError
from .parameters import resolve_parameters
from .parsing import as_expr, expandable
from .printing import model_latex, model_text
from .classification import derivative_symbol, t
from .laws import add_terms

if TYPE_CHECKING:
    from .classification import Variables
    from .tree import NormalTree

__all__ = ["StateModel"]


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
        each dependent-storage variable, and the energy variable of each
        dependent nonlinear storage element) as an expression of states
        and inputs.
    values : mapping
        Numeric parameter values known to the system (name to float).
    input_values : mapping
        Default input signals (name to number or expression of ``t``).
    tree : NormalTree
    variables : Variables
    rules : mapping
        Parameter name to ``(element, rule)``, the range of its value
        (:meth:`System.parameter_rules`): every ``params=`` is checked
        against it as :meth:`System.set_values` checks values.
    """

    name: str
    states: tuple[sp.Symbol, ...]
    state_branches: tuple[str, ...]
    inputs: tuple[sp.Symbol, ...]
    parameters: tuple[sp.Symbol, ...]
    rhs: tuple[sp.Expr, ...]
    outputs: tuple[sp.Symbol, ...]
    output_exprs: tuple[sp.Expr, ...]
    observed: Mapping[sp.Symbol, sp.Expr]
    values: Mapping[str, float]
    input_values: Mapping[str, Any]
    tree: NormalTree | None = field(repr=False)
    variables: Variables | None = field(repr=False)
    rules: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}), repr=False)

    # ------------------------------------------------------------- views
    @property
    def order(self) -> int:
        """Number of states."""
        return len(self.states)

    @cached_property
    def equations(self) -> tuple[sp.Eq, ...]:
        """The state equations as ``Eq(dx/dt, f)``."""
        return tuple(sp.Eq(derivative_symbol(x), f, evaluate=False) for x, f in zip(self.states, self.rhs))

    @cached_property
    def output_equations(self) -> tuple[sp.Eq, ...]:
        """The output equations as ``Eq(y, g)``."""
        return tuple(sp.Eq(y, g, evaluate=False) for y, g in zip(self.outputs, self.output_exprs))

    @cached_property
    def is_linear(self) -> bool:
        """True when ``f`` and ``g`` are affine in the states and inputs with
        constant coefficients."""
        xu = set(self.states) | set(self.inputs)
        xut = xu | {t}
        structure = self._structure
        for e in self.rhs + self.output_exprs:
            fs = free_symbols(e)
            if t in fs:
                return False
            if structure[e] is not None:
                continue  # affine by structure: every coefficient is free of xu (and of t)
            # d e / d v is zero for every v that does not occur in e
            for v in fs & xu:
                if sp.diff(e, v).free_symbols & xut:
                    return False
        return True

    @cached_property
    def _structure(self):
        """The structural pass, done once for :attr:`is_linear` and the
        matrices: each expression of ``rhs`` and ``output_exprs`` to
        :func:`affine_terms` of it in the states and inputs (None where it
        is not affine by structure)."""
        xu = set(self.states) | set(self.inputs)
        out = {}
        for e in self.rhs + self.output_exprs:
            if e not in out:
                out[e] = known_affine_terms(e, xu)
        return out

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
        # (for a v of wrt, the coefficient terms in the states and inputs
        # are those in wrt alone: one structural pass serves A, B, C and D)
        col = {v: j for j, v in enumerate(wrt)}
        structure = self._structure
        entries = {}
        for i, e in enumerate(exprs):
            fs = free_symbols(e)
            present = sorted((v for v in fs if v in col), key=col.__getitem__)
            coeffs = structure.get(e)
            if coeffs is None and present:
                coeffs = affine_terms(e, set(present))
            row = {}
            for v in present:
                if coeffs is not None:
                    d = add_terms(coeffs[v]) if v in coeffs else sp.S.Zero
                else:
                    d = sp.diff(e, v)
                row[col[v]] = cancel_coefficient(d)
            if row:
                entries[i] = row
        return _matrix(entries, (len(exprs), len(wrt)))

    @cached_property
    def A(self) -> sp.Matrix:
        """State matrix ``df/dx`` (linear models)."""
        return self._linear(list(self.rhs), list(self.states))

    @cached_property
    def B(self) -> sp.Matrix:
        """Input matrix ``df/du`` (linear models)."""
        return self._linear(list(self.rhs), list(self.inputs))

    @cached_property
    def C(self) -> sp.Matrix:
        """Output matrix ``dg/dx`` (linear models)."""
        return self._linear(list(self.output_exprs), list(self.states))

    @cached_property
    def D(self) -> sp.Matrix:
        """Feedthrough matrix ``dg/du`` (linear models)."""
        return self._linear(list(self.output_exprs), list(self.inputs))

    # ------------------------------------------------------------ queries
    @checked_arguments
    def symbols(self) -> dict[str, sp.Symbol]:
        """Every name an output expression may use, mapped to its symbol."""
        table = {s.name: s for s in self.observed}
        table.update({s.name: s for s in self.states + self.inputs + self.parameters})
        return table

    @checked_arguments
    def express(self, expr: str | sp.Basic) -> sp.Expr:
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
        e = as_expr(expr, "output", symbols=table)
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

    @checked_arguments
    def with_outputs(self, outputs: Sequence[str | sp.Basic]) -> StateModel:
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
        for k in ("equations", "output_equations", "is_linear", "_structure", "A", "B", "C", "D"):
            d.pop(k, None)
        d.update(outputs=tuple(names), output_exprs=tuple(exprs))
        return StateModel(**d)

    @checked_arguments
    def numeric_values(self, params: Params | None = None, *,
                       values: Params | None = None) -> dict[str, float]:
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
                                  where=f"model {self.name!r}", rules=self.rules)

    def __str__(self):
        return model_text(self)

    def _repr_latex_(self):
        return "$\\displaystyle " + model_latex(self) + "$"


def _matrix(entries, shape):
    """The ``Matrix`` of ``shape`` with ``entries`` (row to column to value,
    the rest zero), as ``sympy.zeros`` and item assignment build it (the
    same domain and entries) without assigning item by item: each
    assignment costs about 10 us, and a state matrix of 1,000 sections has
    6,000 nonzero entries.

    >>> x = sp.Symbol("x")
    >>> _matrix({0: {1: x}, 1: {0: sp.S.Zero}}, (2, 2))
    Matrix([
    [0, x],
    [0, 0]])
    """
    values = [v for row in entries.values() for v in row.values()]
    if all(v.is_Rational for v in values):  # a ZZ or QQ matrix: item by item
        M = sp.zeros(*shape)
        for i, row in entries.items():
            for j, v in row.items():
                M[i, j] = v
        return M
    # the EXRAW matrix item assignment makes: its sparse rows hold the
    # entries that are true (the zeros are left out)
    rows = {}
    for i, row in entries.items():
        kept = {j: v for j, v in row.items() if v}
        if kept:
            rows[i] = kept
    return DomainMatrix(rows, shape, EXRAW).to_Matrix()


class ComputedOnRead(Mapping):
    """A read-only mapping whose value for a key is ``fn(raw[key])``,
    computed the first time it is read and kept.  For the package: the
    observed expressions of a model (:class:`TidyOnRead`) and of a friction
    mode (:mod:`lineargraph.sim.friction`), so that a caller reading a few
    branch variables does not pay for all of them."""

    __slots__ = ("_raw", "_done", "_fn")

    def __init__(self, raw, fn):
        self._raw = raw
        self._fn = fn
        self._done = {}

    def __getitem__(self, key):
        try:
            return self._done[key]
        except KeyError:
            pass
        e = self._fn(self._raw[key])  # KeyError for an unknown key, as a dict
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


class TidyOnRead(ComputedOnRead):
    """The observed expressions, each passed through :func:`_tidy` the first
    time it is read (cancelling every branch variable of a large network up
    front costs more than the rest of the derivation).  For the package:
    :func:`lineargraph.core.reduction.state_model` wraps its observed
    expressions in it."""

    __slots__ = ()

    def __init__(self, raw):
        super().__init__(raw, _tidy)

    def add_free_symbols(self, known, skip):
        """``known`` plus the free symbols of every tidied expression.

        Cancelling can only remove symbols, so an expression is tidied here
        only when its raw form has a symbol not yet in ``known | skip``."""
        known = set(known)
        for k, e in self._raw.items():
            if _has_symbol_outside(e, known, skip):
                known |= self[k].free_symbols
        return known


def _has_symbol_outside(e, known, skip):
    """True when ``e`` has a free symbol in neither ``known`` nor ``skip``:
    ``e.free_symbols - known - skip``, by one walk that stops at the first
    such symbol instead of building a set at every node."""
    stack = [e]
    while stack:
        node = stack.pop()
        if node.is_Symbol:
            if node not in known and node not in skip:
                return True
        elif node.is_Add or node.is_Mul or node.is_Pow or isinstance(node, sp.Function):
            stack.extend(node.args)
        elif not node.is_Atom and node.free_symbols - known - skip:
            return True  # anything else (which may bind variables): its own free symbols
    return False


def is_monomial(e):
    """A rational number times symbols to integer powers (which
    :func:`sympy.cancel` returns unchanged).

    >>> x, y = sp.symbols("x y")
    >>> is_monomial(-2 * x / y), is_monomial(x + y)
    (True, False)
    """
    if e.is_Symbol or e.is_Rational:
        return True
    if e.is_Pow:
        return e.base.is_Symbol and e.exp.is_Integer
    if e.is_Mul:
        return all(a.is_Symbol or a.is_Rational or (a.is_Pow and a.base.is_Symbol and a.exp.is_Integer)
                   for a in e.args)
    return False


def cancel_coefficient(e):
    """:func:`sympy.cancel`, skipped for a monomial (already canonical) and
    memoised (sympy expressions are immutable and hash by structure; a
    cancelled coefficient of a state equation is met again in ``A``).
    Shared with :mod:`lineargraph.core.reduction`."""
    if is_monomial(e):
        return e
    c = _CANCELLED.get(e)
    if c is None:
        # cancelling is for display; on a large multivariate expression sympy's
        # GCD can take minutes, so a large coefficient is kept as it is
        c = sp.cancel(e) if cancellable(e) else e
        if len(_CANCELLED) > 100_000:
            _CANCELLED.clear()
        _CANCELLED[e] = c
        _CANCELLED.setdefault(c, c)  # cancel is idempotent
    return c


_CANCELLED: dict[Any, Any] = {}


def cancellable(e, count_ops=True):
    """True when the derivation may put ``e`` over one denominator with
    :func:`sympy.cancel` in bounded time: at most :data:`CANCEL_LIMIT`
    operations (unless ``count_ops`` is False), :data:`CANCEL_TERMS` expanded
    terms, and no radical or
    function value nested in another (such as the real root of a cubic
    law, ``(sqrt(a*x**2 + b) - c*x)**(1/3)``, whose algebraically dependent
    generators make sympy's GCD run for minutes).  An expression that is
    not cancellable is kept as it is: still exact, only not one fraction.

    >>> import sympy as sp
    >>> x, a = sp.symbols("x a")
    >>> cancellable((x**2 - a**2) / (x - a)), cancellable(sp.sinh(x / a) / a)
    (True, True)
    >>> cancellable(1 / (sp.sqrt(x**2 + a) - x) ** sp.Rational(1, 3))
    False
    """
    if count_ops and (_nodes(e, 10 * CANCEL_LIMIT) >= 10 * CANCEL_LIMIT
                      or sp.count_ops(e) > CANCEL_LIMIT):
        # (count_ops costs much more than counting nodes up to a cap; an
        # expression has at most about five nodes per operation)
        return False
    return expandable(e, limit=CANCEL_TERMS) and not _nested_generator(e)


def _nodes(e, cap):
    """The number of nodes of the expression tree ``e``, counted up to ``cap``."""
    n = 0
    for _ in sp.preorder_traversal(e):
        n += 1
        if n > cap:
            break
    return n


def _nested_generator(e):
    """True when a radical or function value of ``e`` holds another one
    (one walk over the tree)."""
    stack = [(e, False)]
    while stack:
        node, inside = stack.pop()
        gen = node.is_Function or (node.is_Pow and not node.exp.is_Integer)
        if gen and inside:
            return True
        stack.extend((a, inside or gen) for a in node.args)
    return False

#: Largest expression (in sympy operations) that the derivation cancels into
#: one fraction; larger ones are kept unsimplified (still exact).
CANCEL_LIMIT = 400

#: Largest expanded size (:func:`lineargraph.core.parsing.expanded_terms`)
#: that the derivation cancels, expands or solves; larger expressions (a
#: high power of a sum in a law or ratio) are kept as they are (exact).
CANCEL_TERMS = 400


def affine_terms(e, xset):
    """``{x: [terms of its coefficient]}`` with key ``1`` for the terms free
    of ``xset``, when ``e`` is affine in ``xset`` by its structure (sums and
    products, no expansion); None otherwise.  Shared with
    :mod:`lineargraph.core.reduction`.

    >>> x, y, a = sp.symbols("x y a")
    >>> affine_terms(a * (x - 2 * y) + a, {x, y})
    {1: [a], x: [a], y: [-2*a]}
    >>> affine_terms(x * y, {x, y}) is None
    True
    """
    d = _affine(e, xset)
    return {1: [e]} if d is _FREE_OF else d


#: :func:`_affine`'s answer for a subexpression free of the symbols.
_FREE_OF = object()


def _affine(e, xset):
    """:func:`affine_terms` in one walk over ``e`` (each node once; asking
    every node for its free symbols would walk each subtree again at every
    level above it): :data:`_FREE_OF` where ``e`` holds no symbol of
    ``xset``, None where it is not affine by structure."""
    if e in xset:
        return {e: [sp.S.One]}
    if e.is_Atom:
        return _FREE_OF
    if e.is_Add:
        out = {}
        dependent = False
        for a in e.args:
            d = _affine(a, xset)
            if d is None:
                return None
            if d is _FREE_OF:
                out.setdefault(1, []).append(a)
                continue
            dependent = True
            for k, v in d.items():
                out.setdefault(k, []).extend(v)
        return out if dependent else _FREE_OF
    if e.is_Mul:
        dep = d = None
        for i, a in enumerate(e.args):
            da = _affine(a, xset)
            if da is None:
                return None
            if da is not _FREE_OF:
                if dep is not None:  # two factors hold symbols of xset
                    return None
                dep, d = i, da
        if dep is None:
            return _FREE_OF
        others = [a for i, a in enumerate(e.args) if i != dep]
        rest = others[0] if len(others) == 1 else sp.Mul(*others)
        one = sp.S.One
        return {k: [rest if c is one else rest * c for c in v] for k, v in d.items()}
    return _FREE_OF if not e.free_symbols & xset else None


def known_affine_terms(e, xset):
    """:func:`affine_terms` of ``e``, read from what the elimination already
    found (:func:`remember_affine_terms`) when it can.  The result depends
    only on the symbols of ``xset`` that are in ``e``, which key the memo.
    Shared with :mod:`lineargraph.core.reduction`."""
    key = (e, free_symbols(e) & xset)
    d = _AFFINE.get(key)
    if d is None:
        d = affine_terms(e, xset)
    return d


def free_symbols(e):
    """``e.free_symbols`` as a frozenset, memoised: sympy walks the whole
    tree on every ``free_symbols``, and a state equation is asked for its
    symbols by the elimination, the parameters, :attr:`StateModel.is_linear`
    and each of ``A``, ``B``.  Shared with :mod:`lineargraph.core.reduction`.

    >>> x, y = sp.symbols("x y")
    >>> sorted(free_symbols(x * y + 1), key=str)
    [x, y]
    """
    fs = _FREE.get(e)
    if fs is None:
        fs = frozenset(e.free_symbols)
        if len(_FREE) > 100_000:
            _FREE.clear()
        _FREE[e] = fs
    return fs


_FREE: dict[Any, frozenset] = {}


def remember_affine_terms(e, coeffs):
    """Record that ``e`` is ``sum(c * x for x, c in coeffs.items())``, the
    sum :func:`lineargraph.core.reduction._collect_affine` builds from its
    cancelled coefficients (each free of the ``x``): its affine terms in any
    set holding those ``x`` are ``{x: [c]}``, so the structural pass over a
    state equation is not done a second time for ``is_linear`` and ``A``."""
    if len(_AFFINE) > 100_000:
        _AFFINE.clear()
    _AFFINE[(e, frozenset(coeffs))] = {x: [c] for x, c in coeffs.items()}


_AFFINE: dict[Any, Any] = {}


def _tidy(e):
    """Light simplification: one fraction per coefficient."""
    try:
        return sp.cancel(e) if cancellable(e) else e
    except (sp.PolynomialError, TypeError, ValueError):
        return e
