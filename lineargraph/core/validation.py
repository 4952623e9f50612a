"""Validation of a :class:`~lineargraph.System` before derivation.

Checks what the graph alone can tell: every branch has a domain, no node is
left with a single branch (usually a mistyped node name), the ends of each
branch belong to the branch's domain.  Tree-level problems (loops of across
sources, cut-sets of through sources) are found by
:mod:`lineargraph.core.tree`.
"""

import difflib

from .._api import checked_arguments
from .domains import DOMAINS
from ..exceptions import TopologyError
from .arguments import expect_system

__all__ = ["validate", "branch_domains", "check_nodes"]


def branch_domains(system):
    """The domain of every branch and node of ``system``, those not declared
    (a source or two-port declared before any element that fixes the domain
    of its nodes) told from their neighbours.  A pure function: the system
    is not changed.

    Parameters
    ----------
    system : lineargraph.System

    Returns
    -------
    branches, nodes : dict
        Branch name to domain name, node to domain name.

    Raises
    ------
    TopologyError
        Naming the element: a branch joining nodes of two domains, a branch
        whose domain cannot be told, an unknown domain.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.across_source("Es", "a", "b"); s.resistor("R", "a", "b")
    >>> s.branch("Es")[2]["domain"] is None
    True
    >>> branches, nodes = branch_domains(s)
    >>> branches["Es"], nodes["b"], s.branch("Es")[2]["domain"] is None
    ('electrical', 'electrical', True)
    """
    # the system's storage, not its networkx view (issue 14: the numeric path builds none)
    node_dom = {n: d or None for n, d in system._nodes.items()}  # (False: no domain attribute)
    edata = system._edata
    edges = [(u, v, k, edata[k]) for k, (u, v) in system._ends.items()]
    edge_dom = {k: d.get("domain") for u, v, k, d in edges}
    changed = True
    while changed:
        changed = False
        for u, v, k, d in edges:
            dom = edge_dom[k]
            if dom is not None and node_dom[u] == dom and node_dom[v] == dom:
                continue  # settled: nothing to tell, nothing to refuse
            nd = {node_dom[u], node_dom[v]} - {None}
            if len(nd) > 1:
                raise TopologyError(
                    f"element {d['element']!r} joins node {u!r} ({node_dom[u]}) "
                    f"to node {v!r} ({node_dom[v]})"
                )
            if edge_dom[k] is None and nd:
                edge_dom[k] = nd.pop()
                changed = True
            if edge_dom[k] is not None:
                for n in (u, v):
                    have = node_dom[n]
                    if have is None:
                        node_dom[n] = edge_dom[k]
                        changed = True
                    elif have != edge_dom[k]:
                        raise TopologyError(
                            f"element {d['element']!r} ({edge_dom[k]}) is joined to node {n!r}, "
                            f"which belongs to the {have} domain"
                        )
    for u, v, k, d in edges:
        if edge_dom[k] is None:
            raise TopologyError(
                f"element {d['element']!r}: cannot tell its domain from nodes {u!r} and {v!r}; "
                "pass domain= (or domains= for a two-port)"
            )
        if edge_dom[k] not in DOMAINS:
            raise TopologyError(f"element {d['element']!r}: unknown domain {edge_dom[k]!r}")
    return edge_dom, node_dom


@checked_arguments
def validate(system):
    """Raise :class:`~lineargraph.exceptions.TopologyError` on an ill-formed
    graph; return None.  A pure check: the system is not changed.

    A branch of unknown domain (a source or two-port declared before any
    element that fixes the domain of its nodes) is accepted when the
    domain follows from its nodes.

    Parameters
    ----------
    system : lineargraph.System
        The system to check.

    Raises
    ------
    TopologyError
        Naming the element or node at fault: no elements, a branch joining
        nodes of two domains, a branch whose domain cannot be told, an
        unknown domain, a node touched by one branch only.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "gnd_e")
    >>> validate(s) is None
    True
    """
    expect_system(system, validate)
    if not system._ends:
        raise TopologyError(f"system {system.name!r} has no elements")
    branch_domains(system)
    check_nodes(system)


@checked_arguments
def check_nodes(system):
    """The node part of :func:`validate` (its domain part is
    :func:`branch_domains`): a :class:`TopologyError` naming the node
    touched by one branch only (with a guess at the name meant).  A pure
    check, one walk of the graph.

    Parameters
    ----------
    system : lineargraph.System
        The system to check.

    Raises
    ------
    TopologyError
        Naming the node touched by one branch only, and the branch.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "gnd_e")
    >>> check_nodes(s) is None
    True
    """
    degree = dict.fromkeys(system._nodes, 0)  # from the storage: no networkx graph is built
    for u, v in system._ends.values():
        degree[u] += 1
        degree[v] += 1
    if 1 not in degree.values():
        return
    g = system.graph
    names = sorted(g.nodes, key=str)
    for n in names:
        deg = degree[n]
        if deg == 1:
            (edge,) = list(g.in_edges(n, keys=True)) + list(g.out_edges(n, keys=True))
            # a mistyped name leaves two dangling nodes: suggest the other one first
            dangling = [str(m) for m in names if m != n and g.degree(m) == 1]
            others = [str(m) for m in names if m != n and g.degree(m) > 1]
            close = (difflib.get_close_matches(str(n), dangling, n=1, cutoff=0.6)
                     or difflib.get_close_matches(str(n), others, n=1, cutoff=0.0))
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise TopologyError(f"node {n!r} is touched only by branch {edge[2]!r}{hint}")
