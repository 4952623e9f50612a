"""Normal tree selection and the graph facts derived from it.

Graph-only code: no sympy.  A normal tree is a spanning forest (one tree
per connected component of the system graph) that holds

1. every across source,
2. as many A-type branches as possible,
3. then as few T-type branches as possible (each is dependent storage),
4. then as many D-type branches as possible,

never a through source, exactly one port of each transformer and both or
neither port of each gyrator.  Without two-ports Kruskal's algorithm with
union-find in that priority order gives it (a greedy basis of the graphic
matroid is optimal for lexicographic weights).  Two-ports add a small
search: every choice of ports (which transformer port goes in the tree,
whether a gyrator's ports do) is tried with Kruskal and the best tree wins,
ties going to the earlier choice in declaration order (among equal storage
elements the earlier-declared one becomes the state); beyond
:data:`MAX_EXHAUSTIVE` two-ports a greedy choice made during Kruskal is used.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RLC")
>>> s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
>>> nt = s.normal_tree()
>>> nt.tree, nt.links, nt.states
(('Vs', 'R', 'C'), ('L',), ('L', 'C'))
>>> sorted(nt.loops["L"])
[('C', -1), ('R', -1), ('Vs', 1)]
"""

from contextlib import contextmanager
from dataclasses import dataclass
from itertools import product
import gc
from types import MappingProxyType

import networkx as nx

from .._api import checked_arguments
from .domains import DOMAINS
from .elements import PRIORITY, EnergyType
from ..exceptions import TreeError
from .arguments import expect_system

__all__ = ["NormalTree", "normal_tree", "MAX_EXHAUSTIVE"]

#: Most two-ports for which every port choice is tried.
MAX_EXHAUSTIVE = 12


def find_root(p, x):
    """The root of ``x`` in the union-find parent table ``p`` (a dict, or a
    list of node indices), compressing the path: the one find of the
    normal tree's Kruskal passes (here and in
    :mod:`lineargraph.numeric.graph_arrays`)."""
    root = x
    while p[root] != root:
        root = p[root]
    while p[x] != root:
        p[x], x = root, p[x]
    return root


class _DSU:
    __slots__ = ("p",)

    def __init__(self):
        self.p = {}

    def find(self, x):
        self.p.setdefault(x, x)
        return find_root(self.p, x)

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.p[ra] = rb
        return True


@dataclass(frozen=True)
class NormalTree:
    """A normal tree and its fundamental loops and cut-sets.

    Attributes
    ----------
    tree : tuple of str
        Tree branches, in declaration order.
    links : tuple of str
        Links, in declaration order.
    loops : mapping
        ``loops[l]`` is a tuple of ``(tree_branch, sign)``: the
        compatibility equation of link ``l`` is ``a_l = sum(sign * a_b)``.
    cutsets : mapping
        ``cutsets[b]`` is a tuple of ``(link, sign)``: the continuity
        equation of tree branch ``b`` is ``f_b = sum(sign * f_l)``.
    etypes : mapping
        Energy type of every branch.
    ends : mapping
        ``(n1, n2)`` of every branch.
    states : tuple of str
        Branches whose energy variable is a state: A-type tree branches
        (their across) and T-type links (their through).
    dependent : tuple of str
        Dependent storage: A-type links and T-type tree branches.
    components : tuple of frozenset
        Node sets of the connected components.
    """

    tree: tuple
    links: tuple
    loops: MappingProxyType
    cutsets: MappingProxyType
    etypes: MappingProxyType
    ends: MappingProxyType
    states: tuple
    dependent: tuple
    components: tuple

    @property
    def order(self):
        """Number of state variables."""
        return len(self.states)

    def in_tree(self, branch):
        """Whether ``branch`` is a tree branch."""
        return branch in self.tree_set

    @property
    def tree_set(self):
        """The tree branches as a frozenset (fast membership tests)."""
        return frozenset(self.tree)


def _branch_table(system):
    g = system.graph
    rows = []
    for u, v, k, d in g.edges(keys=True, data=True):
        rows.append((d["order"], d["port"], k, u, v, EnergyType(d["etype"]), d["element"]))
    rows.sort()
    return rows


@checked_arguments
def normal_tree(system, keep_in_tree=(), keep_in_links=()):
    """Choose a normal tree of ``system``.

    Parameters
    ----------
    system : lineargraph.System
    keep_in_tree, keep_in_links : sequence of str
        Branch or element names the user wants in the tree or in the links
        (a teaching aid; the result is then the best normal tree under
        that request).  An element name of a two-port means its first
        port.

    Returns
    -------
    NormalTree

    Raises
    ------
    TreeError
        On a loop of across sources, a cut-set of through sources or an
        impossible request.

    Examples
    --------
    Two inertias coupled through a gear: one of them is dependent storage.

    >>> import lineargraph as lg
    >>> s = lg.System()
    >>> s.torque_source("Ts", "w1"); s.inertia("J1", "w1")
    >>> s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    >>> s.inertia("J2", "w2"); s.rot_damper("B2", "w2")
    >>> nt = normal_tree(s)
    >>> nt.states, nt.dependent
    (('J2',), ('J1',))
    """
    expect_system(system, normal_tree)
    with gc_paused():
        return _normal_tree(system, keep_in_tree, keep_in_links)


@contextmanager
def gc_paused():
    """Pause Python's cyclic garbage collector for a derivation: it allocates
    many small acyclic objects, and on a large network the collector's
    repeated full passes over them cost more than the derivation itself.
    Cycles made meanwhile are collected once it is resumed.

    >>> import gc
    >>> with gc_paused():
    ...     gc.isenabled()
    False
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _normal_tree(system, keep_in_tree, keep_in_links):
    system.validate()
    rows = _branch_table(system)
    names = {r[2] for r in rows}
    elements = system.elements
    ends = {r[2]: (r[3], r[4]) for r in rows}
    etypes = {r[2]: r[5] for r in rows}

    def resolve(req, what):
        out = []
        for b in req:
            if b in names:
                out.append(b)
            elif b in elements:
                out.append(elements[b].branches[0])
            else:
                raise TreeError(f"cannot keep {b!r} in the {what}: there is no such branch or element")
        return out

    forced_in = resolve(keep_in_tree, "tree")
    forced_out = resolve(keep_in_links, "links")
    both = set(forced_in) & set(forced_out)
    if both:
        raise TreeError(f"branch {sorted(both)[0]!r} is asked to be both in the tree and in the links")
    for b in forced_in:
        if etypes[b] is EnergyType.THROUGH_SOURCE:
            raise TreeError(f"cannot keep {b!r} in the tree: a through source is always a link")
    for b in forced_out:
        if etypes[b] is EnergyType.ACROSS_SOURCE:
            raise TreeError(f"cannot keep {b!r} in the links: an across source is always in the tree")

    # connected components of the nodes that have branches (union-find)
    comp_dsu = _DSU()
    for r in rows:
        comp_dsu.union(r[3], r[4])
    groups = {}
    for n in comp_dsu.p:
        groups.setdefault(comp_dsu.find(n), []).append(n)
    components = tuple(frozenset(c) for c in sorted(
        groups.values(), key=lambda c: min(str(n) for n in c)))
    n_tree = len(comp_dsu.p) - len(components)

    # 1. across sources must not form a loop
    dsu = _DSU()
    sa = [r for r in rows if r[5] is EnergyType.ACROSS_SOURCE]
    for r in sa:
        if not dsu.union(r[3], r[4]):
            loop = _loop_among([x for x in sa if x[2] != r[2]], r[3], r[4])
            raise TreeError(
                "across sources form a loop: " + ", ".join(sorted(loop + [r[2]]))
                + " (their values would be over-determined)"
            )
    # 2. through sources must not form a cut-set
    dsu = _DSU()
    for r in rows:
        if r[5] is not EnergyType.THROUGH_SOURCE:
            dsu.union(r[3], r[4])
    cut = [r[2] for r in rows if r[5] is EnergyType.THROUGH_SOURCE
           and dsu.find(r[3]) != dsu.find(r[4])]
    if cut:
        raise TreeError(
            "through sources form a cut-set: " + ", ".join(cut)
            + " (nothing else joins the nodes they connect, so continuity over-determines them)"
        )

    two_ports = []
    for e in elements.values():
        if e.etype.is_two_port:
            two_ports.append(e)

    def options(e):
        b1, b2 = e.branches
        if e.etype is EnergyType.TRANSFORMER:
            return (((b1,), (b2,)), ((b2,), (b1,)))
        return (((), (b1, b2)), ((b1, b2), ()))

    base_order = [r for r in rows if r[5] not in (EnergyType.ACROSS_SOURCE, EnergyType.THROUGH_SOURCE)]
    # ties by declaration order; T-type in reverse, so that among equal storage
    # elements the earlier-declared one is the state (A in the tree, T a link)
    base_order.sort(key=lambda r: (PRIORITY[r[5]], -r[0] if r[5] is EnergyType.T else r[0], r[1]))

    def kruskal(tree_in, tree_out, greedy_two_ports=False):
        dsu = _DSU()
        chosen = []
        for r in sa:
            dsu.union(r[3], r[4])
            chosen.append(r[2])
        for b in list(forced_in) + list(tree_in):
            u, v = ends[b]
            if b in chosen:
                continue
            if not dsu.union(u, v):
                return None
            chosen.append(b)
        excluded = set(forced_out) | set(tree_out) | set(chosen)
        tp_state = {}
        for r in base_order:
            b = r[2]
            if b in excluded:
                continue
            if greedy_two_ports and r[5].is_two_port:
                el = elements[r[6]]
                if el.name in tp_state:
                    continue
                b1, b2 = el.branches
                if r[5] is EnergyType.TRANSFORMER:
                    other = b2 if b == b1 else b1
                    if dsu.union(*ends[b]):
                        chosen.append(b)
                        tp_state[el.name] = True
                        excluded.add(other)
                    continue
                # gyrator: both or neither
                trial = _DSU()
                trial.p = dict(dsu.p)
                if trial.union(*ends[b1]) and trial.union(*ends[b2]):
                    dsu.p = trial.p
                    chosen.extend([b1, b2])
                tp_state[el.name] = True
                continue
            if dsu.union(r[3], r[4]):
                chosen.append(b)
        if len(chosen) != n_tree:
            return None
        if greedy_two_ports:
            for el in two_ports:
                k = sum(b in chosen for b in el.branches)
                if (el.etype is EnergyType.TRANSFORMER and k != 1) or (
                        el.etype is EnergyType.GYRATOR and k == 1):
                    return None
        return chosen

    def score(chosen):
        na = sum(etypes[b] is EnergyType.A for b in chosen)
        nd = sum(etypes[b] is EnergyType.D for b in chosen)
        # fewest T-type tree branches first: with gyrators the options put
        # different numbers of two-port branches in the tree, so more D-type
        # branches need not mean fewer T-type ones (a T-type tree branch is
        # dependent storage)
        nt = sum(etypes[b] is EnergyType.T for b in chosen)
        return (na, -nt, nd)

    best = None
    if len(two_ports) <= MAX_EXHAUSTIVE:
        for combo in product(*[options(e) for e in two_ports]):
            tin = [b for c in combo for b in c[0]]
            tout = [b for c in combo for b in c[1]]
            if set(tin) & set(forced_out) or set(tout) & set(forced_in):
                continue
            chosen = kruskal(tin, tout)
            if chosen is not None and (best is None or score(chosen) > score(best)):
                best = chosen
    else:
        best = kruskal([], [], greedy_two_ports=True)
    if best is None:
        _explain_failure(forced_in, forced_out, two_ports, rows, ends)
    tree_set = set(best)
    order_index = {r[2]: i for i, r in enumerate(rows)}
    tree = tuple(sorted(tree_set, key=order_index.get))
    links = tuple(r[2] for r in rows if r[2] not in tree_set)
    loops, cutsets = _loops_and_cutsets(tree, links, ends, components, system)
    states = tuple(b for b in (r[2] for r in rows)
                   if (etypes[b] is EnergyType.A and b in tree_set)
                   or (etypes[b] is EnergyType.T and b not in tree_set))
    dependent = tuple(b for b in (r[2] for r in rows)
                      if (etypes[b] is EnergyType.A and b not in tree_set)
                      or (etypes[b] is EnergyType.T and b in tree_set))
    return NormalTree(tree, links, MappingProxyType(loops), MappingProxyType(cutsets),
                      MappingProxyType(etypes), MappingProxyType(ends), states, dependent,
                      components)


def _loop_among(rows, u, v):
    """Branch names of a path from u to v using the given rows (BFS)."""
    g = nx.MultiGraph()
    g.add_edges_from((r[3], r[4], r[2]) for r in rows)
    if u not in g or v not in g:
        return []
    try:
        path = nx.shortest_path(g, u, v)
    except nx.NetworkXNoPath:
        return []
    out = []
    for a, b in zip(path, path[1:]):
        out.append(next(iter(g[a][b])))
    return out


def _explain_failure(forced_in, forced_out, two_ports, rows, ends):
    if forced_in or forced_out:
        reason = None
        # a requested tree branch that closes a loop with the across sources
        # or the other requested tree branches
        dsu = _DSU()
        kept = [r for r in rows if r[5] is EnergyType.ACROSS_SOURCE]
        for r in kept:
            dsu.union(r[3], r[4])
        done = [r[2] for r in kept]
        for b in forced_in:
            u, v = ends[b]
            if not dsu.union(u, v):
                loop = _loop_among([r for r in rows if r[2] in done], u, v)
                reason = (f"keeping {b!r} in the tree would close a loop with "
                          + ", ".join(loop))
                break
            done.append(b)
        if reason is None and forced_out:
            dsu = _DSU()
            for r in rows:
                if r[2] not in forced_out and r[5] is not EnergyType.THROUGH_SOURCE:
                    dsu.union(r[3], r[4])
            for b in forced_out:
                u, v = ends[b]
                if dsu.find(u) != dsu.find(v):
                    reason = (f"with {', '.join(forced_out)} in the links nothing else joins "
                              f"node {u!r} to node {v!r}")
                    break
        req = []
        if forced_in:
            req.append("in the tree: " + ", ".join(forced_in))
        if forced_out:
            req.append("in the links: " + ", ".join(forced_out))
        raise TreeError(
            "no normal tree satisfies the request to keep " + "; ".join(req) + ": "
            + (reason or "the request conflicts with a transformer's one-port-in-tree or a "
               "gyrator's both-or-neither rule")
        )
    names = ", ".join(e.name for e in two_ports) or "none"
    raise TreeError(
        "no normal tree satisfies the two-port rules (exactly one port of each transformer, "
        f"both or neither port of each gyrator in the tree); two-ports: {names}. "
        "A port that is the only branch at a node must be in the tree, so such ports of one "
        "transformer, or a gyrator with one such port and one port on a loop, cannot be placed"
    )


def _loops_and_cutsets(tree, links, ends, components, system):
    """Fundamental loops (per link) and cut-sets (per tree branch)."""
    adj = {}
    for b in tree:
        u, v = ends[b]
        adj.setdefault(u, []).append((v, b, +1))  # going u->v along b's direction
        adj.setdefault(v, []).append((u, b, -1))
    parent = {}
    depth = {}
    grounds = {d.ground for d in DOMAINS.values()}
    grounds |= set(system.grounds)
    for comp in components:
        roots = sorted((n for n in comp if n in grounds), key=str) or sorted(comp, key=str)
        root = roots[0]
        parent[root] = None
        depth[root] = 0
        stack = [root]
        while stack:
            n = stack.pop()
            for m, b, s in adj.get(n, ()):
                if m not in depth:
                    # edge from child m to parent n: sign of (x_m - x_n) in terms of a_b
                    # b oriented n->m has a_b = x_n - x_m, so x_m - x_n = -a_b: s=+1 -> -1
                    parent[m] = (n, b, -s)
                    depth[m] = depth[n] + 1
                    stack.append(m)
    loops = {}
    cut = {b: [] for b in tree}
    for l in links:
        u, v = ends[l]
        coef = {}
        a, b = u, v
        while a != b:
            if depth[a] >= depth[b]:
                p, br, s = parent[a]
                coef[br] = coef.get(br, 0) + s
                a = p
            else:
                p, br, s = parent[b]
                coef[br] = coef.get(br, 0) - s
                b = p
        terms = tuple((br, c) for br, c in coef.items() if c)
        loops[l] = terms
        for br, c in terms:
            cut[br].append((l, -c))
    cutsets = {b: tuple(v) for b, v in cut.items()}
    return loops, cutsets
