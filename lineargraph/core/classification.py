"""Branch variables: symbols named once, and their classification.

Every branch ``b`` of domain ``d`` has an across symbol
``d.across_name(b)`` (``V_R``, ``U_m``, ``Omega_J1``, ``P_Rf``,
``Theta_Ct``) and a through symbol ``d.through_name(b)`` (``i_R``, ``F_k``,
``T_J1``, ``Q_Rf``, ``q_Rt``).  Given a normal tree:

* primary variables: across of tree branches, through of links;
* secondary variables: through of tree branches, across of links;
* state variables: across of A-type tree branches, through of T-type links.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> v = s.variables()
>>> v.primary, v.secondary, v.states
((V_Vs, i_R, V_C), (i_Vs, V_R, i_C), (V_C,))
>>> v.counts.order, v.counts.B, v.counts.N, v.counts.n_elemental
(1, 3, 3, 2)
"""

from dataclasses import dataclass, field
from types import MappingProxyType

import sympy as sp

from .._api import checked_arguments
from .domains import DOMAINS
from .elements import EnergyType
from .arguments import expect_system

__all__ = ["t", "Variables", "Counts", "variables", "derivative_symbol", "branch_symbols"]

#: The time symbol.
t = sp.Symbol("t")


def derivative_symbol(sym):
    """The symbol standing for the time derivative of ``sym``: ``dx/dt``.

    >>> derivative_symbol(sp.Symbol("i_L"))
    di_L/dt
    """
    return sp.Symbol(f"d{sym.name}/dt")


def branch_symbols(system):
    """``(across, through)``: dicts from branch key to its two symbols."""
    across, through = {}, {}
    for u, v, k, d in system.graph.edges(keys=True, data=True):
        dom = DOMAINS[d["domain"]]
        across[k] = sp.Symbol(dom.across_name(k))
        through[k] = sp.Symbol(dom.through_name(k))
    return across, through


@dataclass(frozen=True)
class Counts:
    """The counts of the thesis' tables.

    ``B`` branches, ``N`` nodes, ``S`` sources (``S_A`` across, ``S_T``
    through), ``N_d`` separate graphs (the thesis' number of domains: a
    gear keeps the rotational subsystem one graph), ``domains`` distinct
    physical domains, ``order``, and the numbers of elemental (``B - S``),
    continuity (``N - N_d - S_A``) and compatibility (``B - N + N_d - S_T``)
    equations.  ``order`` counts the independent energy storage elements
    (the system's order); ``tracked`` the states added by
    :meth:`~lineargraph.System.track`, so that the state model has
    ``order + tracked`` states.
    """

    B: int
    N: int
    S: int
    S_A: int
    S_T: int
    N_d: int
    domains: int
    order: int
    n_elemental: int
    n_continuity: int
    n_compatibility: int
    n_tree: int
    n_links: int
    tracked: int = 0

    def as_dict(self):
        return dict(self.__dict__)


@dataclass(frozen=True)
class Variables:
    """Symbols and classification of every branch variable.

    Attributes
    ----------
    across, through : mapping
        Branch key to symbol.
    primary, secondary, states : tuple of sympy.Symbol
        In declaration order.
    state_branches : tuple of str
        The branch of each state.
    inputs : tuple of sympy.Symbol
        One per source, named after it.
    counts : Counts
    energy : mapping
        The branch of every nonlinear storage element to its energy
        variable's symbol (its state when it is not dependent storage).
    tracked : tuple of (sympy.Symbol, str)
        The tracked states (:meth:`lineargraph.System.track`) and the
        branch whose across variable each integrates; states after
        ``states``.
    """

    across: MappingProxyType
    through: MappingProxyType
    primary: tuple
    secondary: tuple
    states: tuple
    state_branches: tuple
    inputs: tuple
    input_branches: tuple
    counts: Counts
    energy: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    tracked: tuple = ()

    def energy_variable(self, branch, etype):
        """The across symbol of an A-type branch, the through of a T-type
        (a nonlinear storage element's: its energy variable)."""
        if branch in self.energy:
            return self.energy[branch]
        return self.across[branch] if etype is EnergyType.A else self.through[branch]


@checked_arguments
def variables(system, tree=None):
    """Symbols and classification for ``system`` under ``tree``.

    Parameters
    ----------
    system : lineargraph.System
    tree : NormalTree, optional
        Default: ``system.normal_tree()``.

    Returns
    -------
    Variables
    """
    expect_system(system, variables)
    tree = tree if tree is not None else system.normal_tree()
    across, through = branch_symbols(system)
    order = list(tree.tree) + list(tree.links)
    decl = {b: i for i, b in enumerate(system.branches)}
    order.sort(key=decl.get)
    in_tree = set(tree.tree)
    primary = tuple(across[b] if b in in_tree else through[b] for b in order)
    secondary = tuple(through[b] if b in in_tree else across[b] for b in order)
    energy = {el.branches[0]: sp.Symbol(el.state) for el in system.elements.values()
              if el.state is not None}
    states = tuple(energy[b] if b in energy else across[b] if tree.etypes[b] is EnergyType.A
                   else through[b] for b in tree.states)
    src = [b for b in order if tree.etypes[b].is_source]
    inputs = tuple(sp.Symbol(system.graph.edges[(*tree.ends[b], b)]["element"]) for b in src)
    n_sa = sum(tree.etypes[b] is EnergyType.ACROSS_SOURCE for b in order)
    n_st = sum(tree.etypes[b] is EnergyType.THROUGH_SOURCE for b in order)
    B = len(order)
    N = system.graph.number_of_nodes() - sum(1 for n in system.graph.nodes
                                               if system.graph.degree(n) == 0)
    Nd = len(tree.components)
    doms = {d["domain"] for _, _, d in system.graph.edges(data=True)}
    counts = Counts(B=B, N=N, S=n_sa + n_st, S_A=n_sa, S_T=n_st, N_d=Nd, domains=len(doms),
                    order=len(states), n_elemental=B - n_sa - n_st,
                    n_continuity=len(tree.tree) - n_sa, n_compatibility=len(tree.links) - n_st,
                    n_tree=len(tree.tree), n_links=len(tree.links),
                    tracked=len(system.tracked))
    tracked = tuple((sp.Symbol(x), b) for x, b in system.tracked.items())
    return Variables(MappingProxyType(across), MappingProxyType(through), primary, secondary,
                     states, tuple(tree.states), inputs, tuple(src), counts,
                     MappingProxyType(energy), tracked)
