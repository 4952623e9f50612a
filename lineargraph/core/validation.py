"""Validation of a :class:`~lineargraph.System` before derivation.

Checks what the graph alone can tell: every branch has a domain, no node is
left with a single branch (usually a mistyped node name), the ends of each
branch belong to the branch's domain.  Tree-level problems (loops of across
sources, cut-sets of through sources) are found by
:mod:`lineargraph.core.tree`.
"""

import difflib

from .domains import DOMAINS
from ..exceptions import TopologyError

__all__ = ["validate"]


def validate(system):
    """Raise :class:`~lineargraph.exceptions.TopologyError` on an ill-formed
    graph; return None.

    Branches of unknown domain (sources and two-ports declared before any
    element that fixes the domain of their nodes) take the domain of their
    nodes here.

    Parameters
    ----------
    system : System
        The system.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "gnd_e")
    >>> validate(s) is None
    True
    """
    g = system.graph
    if g.number_of_edges() == 0:
        raise TopologyError(f"system {system.name!r} has no elements")
    # resolve unknown domains from the nodes
    changed = True
    while changed:
        changed = False
        for u, v, k, d in g.edges(keys=True, data=True):
            nd = {g.nodes[u].get("domain"), g.nodes[v].get("domain")} - {None}
            if len(nd) > 1:
                raise TopologyError(
                    f"element {d['element']!r} joins node {u!r} ({g.nodes[u].get('domain')}) "
                    f"to node {v!r} ({g.nodes[v].get('domain')})"
                )
            if d.get("domain") is None and nd:
                d["domain"] = nd.pop()
                changed = True
            if d.get("domain") is not None:
                for n in (u, v):
                    have = g.nodes[n].get("domain")
                    if have is None:
                        g.nodes[n]["domain"] = d["domain"]
                        changed = True
                    elif have != d["domain"]:
                        raise TopologyError(
                            f"element {d['element']!r} ({d['domain']}) is joined to node {n!r}, "
                            f"which belongs to the {have} domain"
                        )
    for u, v, k, d in g.edges(keys=True, data=True):
        if d.get("domain") is None:
            raise TopologyError(
                f"element {d['element']!r}: cannot tell its domain from nodes {u!r} and {v!r}; "
                "pass domain= (or domains= for a two-port)"
            )
        if d["domain"] not in DOMAINS:
            raise TopologyError(f"element {d['element']!r}: unknown domain {d['domain']!r}")
    names = sorted(g.nodes, key=str)
    for n in names:
        deg = g.degree(n)
        if deg == 1:
            (edge,) = list(g.in_edges(n, keys=True)) + list(g.out_edges(n, keys=True))
            # a mistyped name leaves two dangling nodes: suggest the other one first
            dangling = [str(m) for m in names if m != n and g.degree(m) == 1]
            others = [str(m) for m in names if m != n and g.degree(m) > 1]
            close = (difflib.get_close_matches(str(n), dangling, n=1, cutoff=0.6)
                     or difflib.get_close_matches(str(n), others, n=1, cutoff=0.0))
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise TopologyError(f"node {n!r} is touched only by branch {edge[2]!r}{hint}")
