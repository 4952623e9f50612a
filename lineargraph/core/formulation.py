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
"""

from dataclasses import dataclass

import sympy as sp

from .elements import EnergyType
from .classification import derivative_symbol, variables

__all__ = ["Equation", "EquationSet", "equations", "elemental_relations"]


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
    """All equations of a system under one normal tree."""

    elemental: tuple
    continuity: tuple
    compatibility: tuple
    sources: tuple
    variables: object

    @property
    def all(self):
        return self.elemental + self.continuity + self.compatibility

    def __len__(self):
        return len(self.all)

    def __iter__(self):
        return iter(self.all)


def elemental_relations(system, across, through):
    """Elemental laws of every non-source element as tuples
    ``(element, branch, kind, data)``; shared by :func:`equations` and
    :mod:`lineargraph.core.reduction` so the law is written in one place.

    ``kind`` is ``"A"`` (``d a/dt = f / p``), ``"T"`` (``d f/dt = a / p``
    or ``= p a`` when stiff), ``"R"`` (``a = p f``), ``"G"`` (``f = p a``),
    ``"NLf"`` (``f = g(a)``), ``"NLa"`` (``a = h(f)``), ``"TF"`` or ``"GY"``.
    """
    out = []
    for name, el in system.elements.items():
        et = el.etype
        if et.is_source:
            continue
        if et.is_two_port:
            b1, b2 = el.branches
            out.append((name, (b1, b2), et.value, el.param))
            continue
        b = el.branches[0]
        if el.law is not None:
            which, expr = el.law
            if which == "through":
                out.append((name, b, "NLf", expr.xreplace({sp.Symbol("a"): across[b]})))
            else:
                out.append((name, b, "NLa", expr.xreplace({sp.Symbol("f"): through[b]})))
        elif et is EnergyType.A:
            out.append((name, b, "A", el.param))
        elif et is EnergyType.T:
            out.append((name, b, "Tk" if el.kind.inverse else "T", el.param))
        else:
            out.append((name, b, "G" if el.kind.inverse else "R", el.param))
    return out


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
        link that is not a through source) and ``sources`` (the source
        functions).
    """
    tree = tree if tree is not None else system.normal_tree()
    v = variables(system, tree)
    a, f = v.across, v.through
    elemental = []
    for name, b, kind, p in elemental_relations(system, a, f):
        if kind == "A":
            elemental.append(Equation(sp.Eq(derivative_symbol(a[b]), f[b] / p), "elemental", name))
        elif kind == "T":
            elemental.append(Equation(sp.Eq(derivative_symbol(f[b]), a[b] / p), "elemental", name))
        elif kind == "Tk":
            elemental.append(Equation(sp.Eq(derivative_symbol(f[b]), p * a[b]), "elemental", name))
        elif kind == "R":
            elemental.append(Equation(sp.Eq(a[b], p * f[b]), "elemental", name))
        elif kind == "G":
            elemental.append(Equation(sp.Eq(f[b], p * a[b]), "elemental", name))
        elif kind == "NLf":
            elemental.append(Equation(sp.Eq(f[b], p), "elemental", name))
        elif kind == "NLa":
            elemental.append(Equation(sp.Eq(a[b], p), "elemental", name))
        elif kind == "TF":
            b1, b2 = b
            elemental.append(Equation(sp.Eq(a[b1], p * a[b2]), "elemental", name))
            elemental.append(Equation(sp.Eq(f[b2], -p * f[b1]), "elemental", name))
        elif kind == "GY":
            b1, b2 = b
            elemental.append(Equation(sp.Eq(a[b1], p * f[b2]), "elemental", name))
            elemental.append(Equation(sp.Eq(a[b2], -p * f[b1]), "elemental", name))
    sources = []
    for b in v.input_branches:
        el = system.graph.edges[(*tree.ends[b], b)]["element"]
        var = a[b] if tree.etypes[b] is EnergyType.ACROSS_SOURCE else f[b]
        sources.append(Equation(sp.Eq(var, sp.Symbol(el)), "source", el))
    continuity = []
    for b in tree.tree:
        if tree.etypes[b] is EnergyType.ACROSS_SOURCE:
            continue
        rhs = sp.Add(*[c * f[l] for l, c in tree.cutsets[b]])
        continuity.append(Equation(sp.Eq(f[b], rhs), "continuity", b))
    compatibility = []
    for l in tree.links:
        if tree.etypes[l] is EnergyType.THROUGH_SOURCE:
            continue
        rhs = sp.Add(*[c * a[br] for br, c in tree.loops[l]])
        compatibility.append(Equation(sp.Eq(a[l], rhs), "compatibility", l))
    return EquationSet(tuple(elemental), tuple(continuity), tuple(compatibility), tuple(sources), v)
