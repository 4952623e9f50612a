"""Elemental, continuity and compatibility equations.

Each equation is a :class:`sympy.Eq` attributed to what it comes from: an
element (elemental), the fundamental cut-set of a tree branch
(continuity) or the fundamental loop of a link (compatibility).  Storage
elements are written in derivative form (``dU_m/dt = F_m/m``) with
derivative symbols from :func:`lineargraph.core.classification.derivative_symbol`.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> eqs = s.equations()
>>> [str(e.eq) for e in eqs.elemental]
['Eq(V_R, R*i_R)', 'Eq(dV_C/dt, i_C/C)']
>>> [str(e.eq) for e in eqs.continuity], [str(e.eq) for e in eqs.compatibility]
(['Eq(i_C, i_R)'], ['Eq(V_R, -V_C + V_Vs)'])

The causal (oriented) equations say which variable each elemental law
determines under this tree (:mod:`lineargraph.core.laws`); the elimination
(:func:`lineargraph.core.reduction.state_model`) solves them:

>>> [(name, str(c)) for name, c in eqs.causal]
[('R', 'f(R) = a(R)/R'), ('C', 'da(C) = f(C)/C')]
"""

from dataclasses import dataclass
from types import MappingProxyType

import sympy as sp

from .._api import checked_arguments
from .elements import EnergyType
from .laws import add_terms
from .classification import derivative_symbol, variables
from .arguments import expect_system

__all__ = ["Equation", "EquationSet", "equations", "causal_equations"]


@dataclass(frozen=True)
class Equation:
    """One equation and where it comes from.

    Attributes
    ----------
    eq : sympy.Eq
    kind : str
        ``"elemental"``, ``"continuity"``, ``"compatibility"`` or ``"source"``.
    source : str
        The element (elemental, source), tree branch (continuity) or link
        (compatibility) it belongs to.
    """

    eq: sp.Eq
    kind: str
    source: str

    def __str__(self):
        return f"{sp.sstr(self.eq.lhs)} = {sp.sstr(self.eq.rhs)}"


@dataclass(frozen=True)
class EquationSet:
    """All equations of a system under one normal tree.

    Attributes
    ----------
    elemental, continuity, compatibility, sources : tuple of Equation
    variables : Variables
    causal : tuple of (str, CausalEquation)
        Every elemental law in its causal form for this tree, with the
        element it belongs to, in declaration order.
    tree : NormalTree
    secondary : mapping
        The secondary variable of every branch (sources included) as an
        expression of the primary variables (its cut-set or loop).
    """

    elemental: tuple
    continuity: tuple
    compatibility: tuple
    sources: tuple
    variables: object
    causal: tuple = ()
    tree: object = None
    secondary: MappingProxyType = None

    @property
    def all(self):
        return self.elemental + self.continuity + self.compatibility

    def __len__(self):
        return len(self.all)

    def __iter__(self):
        return iter(self.all)

    def symbol(self, var):
        """The symbol of a :class:`~lineargraph.core.laws.Var`.

        >>> import lineargraph as lg
        >>> from lineargraph.core.laws import Var
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.capacitor("C", "a")
        >>> s.equations().symbol(Var("da", "C"))
        dV_C/dt
        """
        return _symbol(self.variables, var)


def _symbol(v, var):
    w = var.which
    sym = (v.energy if w in ("e", "de") else v.across if w in ("a", "da") else v.through)[
        var.branch]
    return derivative_symbol(sym) if var.is_derivative else sym


def causal_equations(system, tree, across=None, through=None, param=None):
    """The causal form of every elemental law of ``system`` under ``tree``.

    Parameters
    ----------
    system : lineargraph.System
    tree : NormalTree
    across, through : mapping, optional
        Branch key to symbol; read only by nonlinear laws.
    param : callable, optional
        ``param(element)`` gives the parameter the laws' coefficients are
        computed from (default: the element's parameter symbol or
        expression; the numeric fast path passes its number).

    Returns
    -------
    tuple of (str, CausalEquation)
        One entry per determined variable, with its element, in
        declaration order.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.resistor("R", "a", value=2.0)
    >>> tree = s.normal_tree()
    >>> [(n, c.target, c.terms) for n, c in causal_equations(s, tree, param=lambda el: 2.0)]
    [('R', Var(which='a', branch='R'), ((2.0, Var(which='f', branch='R')),))]
    """
    in_tree = set(tree.tree)
    out = []
    for name, el in system.elements.items():
        law = el.kind.law
        if law is None:  # a source: its variable is an input
            continue
        p = el.param if param is None else param(el)
        placement = tuple(b in in_tree for b in el.branches)
        out.extend((name, c) for c in law.causal(el.branches, placement, p, el, across, through))
    return tuple(out)


def _signed(c, x):
    """``c * x`` for the integer sign ``c`` of a cut-set or loop and a
    branch symbol ``x``: the same expression, without sympy's product for
    the common signs (``1 * x`` is ``x``; ``-1 * x`` is ``-x``)."""
    return x if c == 1 else -x if c == -1 else c * x


@checked_arguments
def equations(system, tree=None):
    """The equations of ``system`` under ``tree`` (default: its normal tree).

    Parameters
    ----------
    system : System
        The system.
    tree : NormalTree, optional
        Default: ``system.normal_tree()``.

    Returns
    -------
    EquationSet
        ``elemental`` (``B - S`` equations), ``continuity`` (one per tree
        branch that is not an across source), ``compatibility`` (one per
        link that is not a through source), ``sources`` (the source
        functions) and ``causal`` (the elemental laws oriented by the tree).
    """
    expect_system(system, equations)
    tree = tree if tree is not None else system.normal_tree()
    v = variables(system, tree)
    a, f = v.across, v.through
    secondary = {}
    for b in tree.tree:
        secondary[f[b]] = add_terms([_signed(c, f[l]) for l, c in tree.cutsets[b]])
    for l in tree.links:
        secondary[a[l]] = add_terms([_signed(c, a[br]) for br, c in tree.loops[l]])
    def symbol(var):
        return _symbol(v, var)

    elemental = []
    for name, el in system.elements.items():
        if el.kind.law is not None:
            elemental.extend(Equation(e, "elemental", name)
                             for e in el.kind.law.elemental(el.branches, el.param, el, symbol))
    sources = []
    for b in v.input_branches:
        el = system.graph.edges[(*tree.ends[b], b)]["element"]
        var = a[b] if tree.etypes[b] is EnergyType.ACROSS_SOURCE else f[b]
        sources.append(Equation(sp.Eq(var, sp.Symbol(el), evaluate=False), "source", el))
    continuity = tuple(Equation(sp.Eq(f[b], secondary[f[b]], evaluate=False), "continuity", b)
                       for b in tree.tree if tree.etypes[b] is not EnergyType.ACROSS_SOURCE)
    compatibility = tuple(Equation(sp.Eq(a[l], secondary[a[l]], evaluate=False), "compatibility", l)
                          for l in tree.links if tree.etypes[l] is not EnergyType.THROUGH_SOURCE)
    return EquationSet(tuple(elemental), continuity, compatibility, tuple(sources), v,
                       causal_equations(system, tree, a, f), tree, MappingProxyType(secondary))
