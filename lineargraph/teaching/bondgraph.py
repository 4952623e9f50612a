"""Bond-graph view of a linear graph, with sequential causality assignment.

Analogy, per domain
-------------------
A bond carries an **effort** and a **flow**.  Which linear-graph variable is
which depends on the domain, because lineargraph's mechanical domains use
velocity as the across variable (the mobility analogy):

=============  =====================  ======================
domain         linear-graph across    bond-graph role
=============  =====================  ======================
electrical     voltage                effort
fluid          pressure               effort
thermal        temperature            effort
translational  velocity               **flow**
rotational     angular velocity       **flow**
=============  =====================  ======================

So in an *effort-across* domain a node (common across = common effort) is a
0-junction and a branch (common through = common flow) a 1-junction; in a
*flow-across* domain a node (common velocity) is a 1-junction and a branch
(common force) a 0-junction.  The reference node has zero across variable
and its junction is dropped; junctions left with two bonds are removed.

Elements map as follows: an A-type element is a C in an effort-across domain
and an I in a flow-across domain (a mass stores momentum: ``F = m dU/dt``);
a T-type element is an I (inductor, fluid inertance) or a C (spring); a
D-type element an R; an across source an Se or an Sf (velocity source);
a through source an Sf or an Se (force source).  A linear-graph transformer
``a1 = N a2`` between two domains of the same role stays a TF (a gear); between
an effort-across and a flow-across domain it relates an effort to a flow and
becomes a **GY** (the DC motor ``V = Kt Omega``).  A linear-graph gyrator
between domains of different roles becomes a **TF** (the piston
``U = Q/A``, flow to flow), between domains of the same role a GY.

Causality
---------
:func:`assign_causality` is the standard sequential causality assignment
procedure (SCAP, Karnopp-Margolis-Rosenberg): (1) each source gets its
required causality and the consequences are propagated through the
junctions, TF and GY; (2) each storage element not yet assigned gets
integral causality (C imposes effort, I imposes flow), propagated; (3)
each R not yet assigned gets an arbitrary causality, propagated.  Storage
elements forced into derivative causality are the dependent storage; the
integral ones are the states.  A tentative choice is kept only if the
bond graph can still be completed consistently (a small depth-first search
with propagation checks it; the textbook procedure leaves such conflicts,
e.g. around a massless node joined only by dampers, to the modeller).
Steps 2 and 3 try the elements in a preference order; by default it follows the normal tree's tie breaking
(its state elements first), so that the assignment found is the one the
normal tree describes -- the procedure itself then confirms that those
elements can all be integral at once and that every other storage element
is forced into derivative causality.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System(); s.torque_source("Ts", "w1"); s.inertia("J1", "w1")
>>> s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
>>> s.inertia("J2", "w2"); s.rot_damper("B2", "w2")
>>> bg = bond_graph(s)
>>> sorted((e.name, e.kind) for e in bg.elements.values() if e.kind in ("I", "TF", "Se"))
[('J1', 'I'), ('J2', 'I'), ('Ts', 'Se'), ('gear', 'TF')]
>>> c = assign_causality(bg)
>>> c.integral, c.derivative
(('J2',), ('J1',))
"""

from dataclasses import dataclass, field
from itertools import pairwise
from types import MappingProxyType

import networkx as nx
import sympy as sp

from ..core.domains import DOMAINS
from ..core.elements import EnergyType
from .._api import expect, check_kwargs, checked_arguments
from ..exceptions import ArgumentError, ElementError, ModelError
from ._geometry import box_exit, points_per_unit, renderer, text_size_pt
from .tables import ENERGY_TYPE_NAMES, Table
from ..core.arguments import expect_system

__all__ = ["ROLE", "BGElement", "BondGraph", "Causality", "bond_graph", "assign_causality",
           "causality", "analogy_table", "draw_bond_graph", "modulus",
           "BG_COLORS"]

#: Bond-graph role of each domain's across variable.
ROLE = MappingProxyType({
    "electrical": "effort",
    "fluid": "effort",
    "thermal": "effort",
    "translational": "flow",
    "rotational": "flow",
})


@dataclass(frozen=True)
class BGElement:
    """A bond-graph node: a junction (``"0"``, ``"1"``) or an element
    (``"C" "I" "R" "Se" "Sf" "TF" "GY"``).

    ``name`` is the linear-graph element (or node/branch for junctions),
    ``source`` the linear-graph element it represents (None for junctions),
    ``param`` its parameter (a nonlinear C or I: its law, in its energy
    variable), ``modulated`` True for a modulated TF or GY, drawn and
    labelled ``MTF`` / ``MGY`` (:attr:`letter`).
    """

    id: str
    kind: str
    name: str
    source: str = None
    param: object = None
    domain: str = None
    modulated: bool = False

    @property
    def letter(self):
        """The element's letter as drawn: its kind, ``MTF`` / ``MGY`` when modulated."""
        return "M" + self.kind if self.modulated else self.kind


@dataclass(frozen=True)
class BondGraph:
    """A bond graph: ``graph`` is a :class:`networkx.MultiGraph` whose nodes
    are element ids (attribute ``element``: :class:`BGElement`) and whose
    edges are bonds (key: bond number; attributes ``tail``/``head``: the
    half-arrow's direction of positive power, ``domain``).

    Attributes
    ----------
    graph : networkx.MultiGraph
    elements : mapping
        Id to :class:`BGElement`.
    system : lineargraph.System
    """

    graph: nx.MultiGraph
    elements: MappingProxyType
    system: object = field(repr=False)

    @property
    def bonds(self):
        """Tuples ``(bond, a, b)`` of every bond."""
        return tuple((k, u, v) for u, v, k in self.graph.edges(keys=True))

    def counts(self):
        """Number of elements of each kind.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
        >>> s.capacitor("C", "b")
        >>> bond_graph(s).counts()  # a series RC: one 1-junction
        {'1': 1, 'C': 1, 'R': 1, 'Se': 1}
        """
        out = {}
        for e in self.elements.values():
            out[e.kind] = out.get(e.kind, 0) + 1
        return dict(sorted(out.items()))


def _grounds(system):
    return {d.ground for d in DOMAINS.values()} | set(system.grounds)


def _role(domain, what):
    if domain not in ROLE:
        raise ElementError(f"{what}: domain {domain!r} has no bond-graph analogy "
                           "(give the element a domain)")
    return ROLE[domain]


def bond_graph(system, **kwargs):
    """Convert ``system`` to its bond graph.

    Parameters
    ----------
    system : lineargraph.System

    Returns
    -------
    BondGraph

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "c", "gnd_e")
    >>> s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> s.inertia("J", "w")
    >>> bond_graph(s).counts()
    {'GY': 1, 'I': 1, 'Se': 1}
    """
    expect_system(system, bond_graph)
    check_kwargs(bond_graph, kwargs)
    system.validate()
    grounds = set(_grounds(system))
    # a component without a reference node (a floating mechanism) has its
    # first node (by name) as datum, as the normal tree has
    lgu = nx.Graph(system.graph.to_undirected())
    lgu.remove_nodes_from([n for n in list(lgu) if system.graph.degree(n) == 0])
    for comp in nx.connected_components(lgu):
        if not comp & grounds:
            grounds.add(sorted(comp, key=str)[0])
    g = nx.MultiGraph()
    elements = {}
    bond_id = [0]

    def add(el):
        elements[el.id] = el
        g.add_node(el.id, element=el)
        return el.id

    def bond(a, b, domain):
        bond_id[0] += 1
        g.add_edge(a, b, key=bond_id[0], tail=a, head=b, domain=domain)

    # node junctions
    node_j = {}
    for n, d in system.graph.nodes(data=True):
        if n in grounds or system.graph.degree(n) == 0:
            continue
        dom = d.get("domain")
        kind = "0" if _role(dom, f"node {n!r}") == "effort" else "1"
        node_j[n] = add(BGElement(f"{kind}:{n}", kind, n, domain=dom))

    def port_junction(branch, delivers=False):
        """The junction a one-port (or a two-port's port) attaches to.  Power
        passes through a branch's junction from its ``n1`` node to its ``n2``
        node when the branch receives power (``a(n1) - a(n2)`` is its across
        variable), from ``n2`` to ``n1`` when it ``delivers`` (a source, the
        second port of a two-port)."""
        u, v, d = system.branch(branch)
        dom = d["domain"]
        role = _role(dom, f"branch {branch!r}")
        ends = [node_j[n] for n in (u, v) if n not in grounds]
        if len(ends) == 1:
            return ends[0]
        kind = "1" if role == "effort" else "0"
        j = add(BGElement(f"{kind}:{branch}", kind, branch, domain=dom))
        first, second = (ends[1], ends[0]) if delivers else (ends[0], ends[1])
        bond(first, j, dom)
        bond(j, second, dom)
        return j

    kinds = {}
    for name, el in system.elements.items():
        et = el.etype
        if et.is_two_port:
            b1, b2 = el.branches
            d1 = system.branch(b1)[2]["domain"]
            d2 = system.branch(b2)[2]["domain"]
            same = _role(d1, f"element {name!r}") == _role(d2, f"element {name!r}")
            if et is EnergyType.TRANSFORMER:
                kind = "TF" if same else "GY"
            else:
                kind = "GY" if same else "TF"
            eid = add(BGElement(f"{kind}:{name}", kind, name, name, el.param, f"{d1}/{d2}",
                                el.modulated))
            bond(port_junction(b1), eid, d1)
            bond(eid, port_junction(b2, delivers=True), d2)
            continue
        b = el.branches[0]
        dom = system.branch(b)[2]["domain"]
        role = _role(dom, f"element {name!r}")
        if et is EnergyType.A:
            kind = "C" if role == "effort" else "I"
        elif et is EnergyType.T:
            kind = "I" if role == "effort" else "C"
        elif et is EnergyType.D:
            kind = "R"
        elif et is EnergyType.ACROSS_SOURCE:
            kind = "Se" if role == "effort" else "Sf"
        else:
            kind = "Sf" if role == "effort" else "Se"
        kinds[name] = kind
        param = el.law[1] if el.state is not None else el.param  # nonlinear C, I: the law
        eid = add(BGElement(f"{kind}:{name}", kind, name, name, param, dom))
        j = port_junction(b, delivers=et.is_source)
        if et.is_source:
            bond(eid, j, dom)
        else:
            bond(j, eid, dom)
    _simplify(g, elements)
    return BondGraph(g, MappingProxyType(elements), system)


def _simplify(g, elements):
    """Remove junctions with two bonds (they only pass power on) and join
    neighbouring junctions of the same kind."""
    changed = True
    while changed:
        changed = False
        for n in list(g.nodes):
            el = elements[n]
            if el.kind not in ("0", "1"):
                continue
            edges = list(g.edges(n, keys=True, data=True))
            if len(edges) == 2:
                (_, a, k1, d1), (_, b, k2, d2) = edges
                if a == n or b == n or a == b:
                    continue
                g.remove_node(n)
                del elements[n]
                tail = a if d1["tail"] == a else b
                if (d1["tail"] == n) == (d2["tail"] == n):  # both in or both out: power
                    # passes from a source, into a storage or R element
                    ka, kb = elements[a].kind, elements[b].kind
                    if kb in ("Se", "Sf") or ka in ("C", "I", "R"):
                        tail = b
                    elif ka in ("Se", "Sf") or kb in ("C", "I", "R"):
                        tail = a
                head = b if tail == a else a
                g.add_edge(tail, head, key=min(k1, k2), tail=tail, head=head, domain=d1["domain"])
                changed = True
                break
            for _, m, k, d in edges:
                if m != n and elements[m].kind == el.kind and m in g:
                    # merge m into n
                    for _, x, k2, d2 in list(g.edges(m, keys=True, data=True)):
                        if x == n:
                            continue
                        tail = n if d2["tail"] == m else x
                        head = x if tail == n else n
                        g.add_edge(tail, head, key=k2, tail=tail, head=head, domain=d2["domain"])
                    g.remove_node(m)
                    del elements[m]
                    changed = True
                    break
            if changed:
                break
    for n in list(g.nodes):
        if elements[n].kind in ("0", "1") and g.degree(n) == 0:
            g.remove_node(n)
            del elements[n]


@dataclass(frozen=True)
class Causality:
    """Result of :func:`assign_causality`.

    Attributes
    ----------
    effort_from : mapping
        Bond to the element id that imposes the effort on it (the causal
        stroke is at the other end).
    integral, derivative : tuple of str
        Linear-graph names of the storage elements in integral and in
        derivative causality, in declaration order.
    log : tuple of str
        The SCAP steps, for teaching.
    """

    effort_from: MappingProxyType
    integral: tuple
    derivative: tuple
    log: tuple


class _Conflict(Exception):
    pass


def _propagate(bg, ef, start):
    """Apply the junction/TF/GY rules from the bonds in ``start`` until nothing changes."""
    g, elements = bg.graph, bg.elements
    ends = {k: (u, v) for u, v, k in g.edges(keys=True)}
    incident = {n: [k for _, _, k in g.edges(n, keys=True)] for n in g.nodes}
    stack = list(start)

    def other(k, n):
        u, v = ends[k]
        return v if u == n else u

    def setb(k, who):
        if k in ef:
            if ef[k] != who:
                raise _Conflict(k)
            return
        ef[k] = who
        stack.append(k)

    while stack:
        k = stack.pop()
        for n in ends[k]:
            kind = elements[n].kind
            ks = incident[n]
            if kind == "0":  # one bond brings the effort in
                into = [b for b in ks if b in ef and ef[b] != n]
                if len(into) > 1:
                    raise _Conflict(k)
                if into:
                    for b in ks:
                        if b != into[0]:
                            setb(b, n)
                else:
                    free = [b for b in ks if b not in ef]
                    if len(free) == 1:
                        setb(free[0], other(free[0], n))
                    elif not free:
                        raise _Conflict(k)
            elif kind == "1":  # one bond gets its effort from the junction (sets the flow)
                out = [b for b in ks if b in ef and ef[b] == n]
                if len(out) > 1:
                    raise _Conflict(k)
                if out:
                    for b in ks:
                        if b != out[0]:
                            setb(b, other(b, n))
                else:
                    free = [b for b in ks if b not in ef]
                    if len(free) == 1:
                        setb(free[0], n)
                    elif not free:
                        raise _Conflict(k)
            elif kind in ("TF", "GY"):
                a, b = ks
                for x, y in ((a, b), (b, a)):
                    if x in ef:
                        x_from_me = ef[x] == n
                        want_me = (not x_from_me) if kind == "TF" else x_from_me
                        setb(y, n if want_me else other(y, n))


def _causal_cycle(bg, ef):
    """True if the 0- and 1-junctions alone (no element, no TF or GY) pass a
    variable round a closed causal path: a structurally singular assignment,
    such as two capacitors in parallel both in integral causality (their
    efforts would be tied by junctions only, with gain one).  Loops through a
    TF or GY have a parameter gain and are left to the algebraic solver, as
    loops through R are.  Only junctions whose bonds are all assigned count."""
    g, elements = bg.graph, bg.elements
    sig = nx.DiGraph()
    for n in g.nodes:
        kind = elements[n].kind
        if kind not in ("0", "1"):
            continue
        ks = [k for _, _, k in g.edges(n, keys=True)]
        if any(k not in ef for k in ks):
            continue
        if kind == "0":
            kin = next(k for k in ks if ef[k] != n)
            for k in ks:
                if k != kin:
                    sig.add_edge(("e", kin), ("e", k))
                    sig.add_edge(("f", k), ("f", kin))
        elif kind == "1":
            kset = next(k for k in ks if ef[k] == n)
            for k in ks:
                if k != kset:
                    sig.add_edge(("f", kset), ("f", k))
                    sig.add_edge(("e", k), ("e", kset))
    return not nx.is_directed_acyclic_graph(sig)


def _preference(bg, tree):
    """Storage and R elements in the order SCAP tries them."""
    system = bg.system
    decl = {name: i for i, name in enumerate(system.elements)}
    stor = [e for e in bg.elements.values() if e.kind in ("C", "I")]
    if tree is not None:
        states = set(tree.states)
        stor.sort(key=lambda e: (e.source not in states, decl[e.source]))
    else:
        stor.sort(key=lambda e: (system.elements[e.source].etype is not EnergyType.A,
                                 decl[e.source]))
    rs = sorted((e for e in bg.elements.values() if e.kind == "R"), key=lambda e: decl[e.source])
    return stor, rs


def assign_causality(bg, prefer="tree", **kwargs):
    """Sequential causality assignment (SCAP) on a bond graph.

    Parameters
    ----------
    bg : BondGraph
    prefer : {"tree", "declaration"} or sequence of str
        Order in which storage elements are offered integral causality:
        ``"tree"`` (default) the normal tree's states first (so ties are
        broken as the tree breaks them); ``"declaration"`` A-type elements
        then T-type, each in declaration order; or explicit element names
        (the rest follow in declaration order).

    Returns
    -------
    Causality

    Raises
    ------
    ModelError
        When the sources conflict (a loop of across sources, a cut-set of
        through sources) or no consistent assignment is found.

    Examples
    --------
    Two capacitors in parallel: one is in derivative causality.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.capacitor("C1", "a")
    >>> s.capacitor("C2", "a"); s.resistor("R", "a")
    >>> c = assign_causality(bond_graph(s))
    >>> c.integral, c.derivative
    (('C1',), ('C2',))
    """
    expect(bg, BondGraph, assign_causality, "bg")
    check_kwargs(assign_causality, kwargs)
    g, elements = bg.graph, bg.elements
    system = bg.system
    if isinstance(prefer, str):
        if prefer == "tree":
            tree = system.normal_tree()
        elif prefer == "declaration":
            tree = None
        else:
            raise ArgumentError(f"prefer={prefer!r}: use 'tree', 'declaration' or names")
        stor, rs = _preference(bg, tree)
    else:
        names = list(prefer)
        unknown = [n for n in names if n not in system.elements]
        if unknown:
            raise ElementError(f"prefer: no element named {unknown[0]!r}")
        stor, rs = _preference(bg, None)
        rank = {n: i for i, n in enumerate(names)}
        stor.sort(key=lambda e: rank.get(e.source, len(rank)))
    bond_of = {}
    for u, v, k in g.edges(keys=True):
        for n in (u, v):
            if elements[n].kind not in ("0", "1", "TF", "GY"):
                bond_of[n] = k
    ef = {}
    log = []
    decl = {name: i for i, name in enumerate(system.elements)}

    def other_end(n):
        k = bond_of[n]
        u, v, _ = next((a, b, kk) for a, b, kk in g.edges(keys=True) if kk == k)
        return v if u == n else u

    def attempt(n, imposes_effort):
        trial = dict(ef)
        who = n if imposes_effort else other_end(n)
        k = bond_of[n]
        if k in trial and trial[k] != who:
            return None
        trial[k] = who
        try:
            _propagate(bg, trial, [k])
        except _Conflict:
            return None
        return None if _causal_cycle(bg, trial) else trial

    # 1. sources
    for e in sorted((e for e in elements.values() if e.kind in ("Se", "Sf")),
                    key=lambda e: decl[e.source]):
        t = attempt(e.id, e.kind == "Se")
        if t is None:
            raise ModelError(f"source {e.source!r}: its causality conflicts with another source "
                             "(a loop of across sources or a cut-set of through sources)")
        ef = t
        log.append(f"source {e.source} ({e.kind}): causality fixed, propagated")
    # free bonds in the order the search fixes them: resistors' bonds first
    r_bonds = [bond_of[e.id] for e in rs]
    rest = sorted(k for _, _, k in g.edges(keys=True) if k not in set(r_bonds))
    search_order = r_bonds + rest
    ends = {k: (u, v) for u, v, k in g.edges(keys=True)}
    r_ids = {e.id for e in rs}

    def complete(assign):
        """A full consistent assignment extending ``assign`` (depth-first, with
        propagation), or None."""
        free = next((k for k in search_order if k not in assign), None)
        if free is None:
            return assign
        u, v = ends[free]
        first, second = (v, u) if u in r_ids else (u, v)  # R receives the effort first
        for who in (first, second):
            trial = dict(assign)
            trial[free] = who
            try:
                _propagate(bg, trial, [free])
            except _Conflict:
                continue
            if _causal_cycle(bg, trial):
                continue
            done = complete(trial)
            if done is not None:
                return done
        return None

    if _causal_cycle(bg, ef) or complete(ef) is None:
        raise ModelError(f"bond graph of {system.name!r}: the sources admit no consistent "
                         "causality")
    # 2. storage: integral causality wherever it can still be completed consistently
    integral, derivative = [], []
    for e in stor:
        integral_effort = e.kind == "C"  # C imposes effort, I imposes flow
        k = bond_of[e.id]
        if k in ef:
            is_int = (ef[k] == e.id) == integral_effort
            (integral if is_int else derivative).append(e.source)
            log.append(f"storage {e.source} ({e.kind}): already forced to "
                       f"{'integral' if is_int else 'derivative'} causality")
            continue
        t = attempt(e.id, integral_effort)
        if t is not None and complete(t) is not None:
            ef = t
            integral.append(e.source)
            log.append(f"storage {e.source} ({e.kind}): integral causality, propagated")
            continue
        t = attempt(e.id, not integral_effort)
        if t is None or complete(t) is None:
            raise ModelError(f"storage element {e.source!r}: no consistent causality")
        ef = t
        derivative.append(e.source)
        log.append(f"storage {e.source} ({e.kind}): integral causality conflicts, so derivative")
    # 3. resistors (arbitrary causality, propagated) and 4. any bond still free
    before = set(ef)
    ef = complete(ef)
    for e in rs:
        if bond_of[e.id] not in before:
            log.append(f"resistor {e.source}: arbitrary causality, propagated")
    _verify(bg, ef)
    order = lambda names: tuple(sorted(names, key=decl.get))
    return Causality(MappingProxyType(ef), order(integral), order(derivative), tuple(log))


def _verify(bg, ef):
    g, elements = bg.graph, bg.elements
    for n in g.nodes:
        kind = elements[n].kind
        ks = [k for _, _, k in g.edges(n, keys=True)]
        mine = sum(ef[k] == n for k in ks)
        if kind == "0" and mine != len(ks) - 1:
            raise ModelError(f"causality check failed at 0-junction {n}")
        if kind == "1" and mine != 1:
            raise ModelError(f"causality check failed at 1-junction {n}")
        if kind == "TF" and mine != 1:
            raise ModelError(f"causality check failed at transformer {n}")
        if kind == "GY" and mine not in (0, 2):
            raise ModelError(f"causality check failed at gyrator {n}")


def causality(system, prefer="tree", **kwargs):
    """:func:`assign_causality` of :func:`bond_graph` of ``system``.

    Parameters
    ----------
    system : System
        The system.
    prefer : {"tree", "declaration"} or sequence of str
        As for :func:`assign_causality`.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
    >>> c = causality(s)
    >>> c.integral == s.normal_tree().states, c.derivative
    (True, ())
    """
    expect_system(system, causality)
    check_kwargs(causality, kwargs)
    return assign_causality(bond_graph(system), prefer=prefer)


def analogy_table(system, **kwargs):
    """How each element maps to the bond graph, with the role of its domains'
    across variable and its causality.

    Parameters
    ----------
    system : lineargraph.System

    Returns
    -------
    lineargraph.teaching.tables.Table
        Columns element, domain, across is, linear graph, bond graph, causality.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "c", "gnd_e"); s.resistor("R", "c")
    >>> s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> s.inertia("J", "w")
    >>> [r[3:5] for r in analogy_table(s).rows]
    [('across source', 'Se'), ('D', 'R'), ('transformer', 'GY'), ('A', 'I')]
    """
    expect_system(system, analogy_table)
    check_kwargs(analogy_table, kwargs)
    bg = bond_graph(system)
    c = assign_causality(bg)
    kind_of = {e.source: e.kind for e in bg.elements.values() if e.source is not None}
    rows = []
    for name, el in system.elements.items():
        doms = [system.branch(b)[2]["domain"] for b in el.branches]
        dom = " / ".join(dict.fromkeys(d or "?" for d in doms))
        role = " / ".join(dict.fromkeys(ROLE.get(d, "?") for d in doms))
        if name in c.integral:
            caus = "integral"
        elif name in c.derivative:
            caus = "derivative"
        else:
            caus = ""
        rows.append((name, dom, role, ENERGY_TYPE_NAMES[el.etype], kind_of[name], caus))
    return Table(f"Bond-graph analogy of {system.name!r}",
                 ("element", "domain", "across is", "linear graph", "bond graph", "causality"),
                 tuple(rows))


# ---------------------------------------------------------------- drawing
#: Colour of each bond-graph kind in :func:`draw_bond_graph`.
BG_COLORS = MappingProxyType({"0": "black", "1": "black", "C": "#1f77b4", "I": "#2ca02c",
                              "R": "#d62728", "Se": "#9467bd", "Sf": "#e377c2",
                              "TF": "#8c564b", "GY": "#ff7f0e"})

_FONT = 10.0  # points
_PAD = 2.5  # points between a label's text and its box
_BOND = 38.0  # points: the shortest bond between two boxes
_GAP = 14.0  # points between neighbouring subtrees
_STROKE = 6.0  # points: half length of a causal stroke
_BARB = (9.0, 6.0)  # points: a half-arrow's length along the bond and its width


@checked_arguments
def modulus(bg, element):
    """The bond-graph modulus of a TF or GY of ``bg``.

    Bond 1 is the bond that points into the element (the linear-graph port
    1), bond 2 the one that points out.  A TF of modulus ``m`` has
    ``e1 = m*e2`` and ``f2 = m*f1``; a GY of modulus ``r`` has ``e1 = r*f2``
    and ``e2 = r*f1``.  From the linear-graph ratio or modulus ``p`` this is
    ``p`` when port 1's across variable is an effort (electrical, fluid,
    thermal) and ``1/p`` when it is a flow (translational, rotational).

    Parameters
    ----------
    bg : BondGraph
    element : str
        The linear-graph name of the two-port (``"gear"``) or its bond-graph
        id (``"TF:gear"``).

    Returns
    -------
    sympy.Expr

    Raises
    ------
    ElementError
        When ``element`` is no TF or GY of ``bg``.

    Examples
    --------
    The DC motor ``V = Kt*Omega`` is a GY of modulus ``Kt``; the piston
    (``Q = A*U``, ``F = A*P``) a TF of modulus ``A``.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
    >>> s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A"); s.fluid_resistance("Rf", "p")
    >>> modulus(bond_graph(s), "pst")
    A
    """
    expect(bg, BondGraph, modulus, "bg")
    found = [e for e in bg.elements.values()
             if e.kind in ("TF", "GY") and element in (e.id, e.source)]
    if not found:
        raise ElementError(f"modulus: {element!r} is no TF or GY of the bond graph")
    el = bg.system.elements[found[0].source]
    d1 = bg.system.branch(el.branches[0])[2]["domain"]
    p = sp.sympify(el.param)
    return p if ROLE[d1] == "effort" else 1 / p


def _bg_lines(bg, n):
    """The text lines of a node's label, top first: ``(text, role)``."""
    e = bg.elements[n]
    if e.kind in ("0", "1"):
        return [(e.kind, "label")]
    lines = [(f"{e.letter}:{e.name}", "label")]
    if e.kind in ("TF", "GY"):
        lines.insert(0, (f"{'m' if e.kind == 'TF' else 'r'} = {modulus(bg, n)}", "modulus"))
    return lines


def _spine(bg, sub):
    """The main chain of a component: the longest path through its junctions,
    TF and GY, with a source at an end carried on in line."""
    elements = bg.elements
    decl = {name: i for i, name in enumerate(bg.system.elements)}

    def order(n):
        e = elements[n]
        return (decl.get(e.source, len(decl)), n)

    struct = [n for n in sub if elements[n].kind in ("0", "1", "TF", "GY")]
    if not struct:
        a = min(sub, key=order)
        far = nx.single_source_shortest_path(sub, a)
        b = max(far, key=lambda n: (len(far[n]), -decl.get(elements[n].source, 0)))
        path = far[b]
        return path if elements[path[-1]].kind not in ("Se", "Sf") else path[::-1]
    tree = nx.bfs_tree(sub.subgraph(struct), min(struct, key=order)).to_undirected()

    def farthest(a):
        d = nx.single_source_shortest_path(tree, a)
        return d[max(d, key=lambda n: (len(d[n]), -order(n)[0]))]

    sources = sorted((n for n in sub if elements[n].kind in ("Se", "Sf")), key=order)
    path = farthest(farthest(min(struct, key=order))[-1])
    on = set(path)

    def leaves(end):
        return sorted((m for m in sub[end] if m not in on and sub.degree(m) == 1), key=order)

    def pick(end):
        ls = leaves(end)
        src = [m for m in ls if elements[m].kind in ("Se", "Sf")]
        if src:
            return src[0]
        return ls[0] if len(ls) >= 3 else None

    left = pick(path[0])
    if left is not None:
        path.insert(0, left)
        on.add(left)
    right = pick(path[-1])
    if right is not None:
        path.append(right)
    # the first declared source on the left
    rank = {n: i for i, n in enumerate(sources)}
    if rank.get(path[-1], len(rank)) < rank.get(path[0], len(rank)):
        path.reverse()
    return path


class _Tidy:
    """Subtrees hung from a spine node: their widths and their placement in
    rows, away from the spine (``d`` = +1 up, -1 down)."""

    def __init__(self, children, half):
        self.children, self.half, self.width, self.pos = children, half, {}, {}

    def measure(self, n):
        ws = [self.measure(c) for c in self.children[n]]
        self.width[n] = max(2 * self.half[n][0], sum(ws) + _GAP * max(len(ws) - 1, 0))
        return self.width[n]

    def row_width(self, cs):
        return sum(self.width[c] for c in cs) + _GAP * max(len(cs) - 1, 0)

    def place(self, cs, cx, cy, hh, d):
        if not cs:
            return
        ch = max(self.half[c][1] for c in cs)
        y = cy + d * (hh + _BOND + ch)
        x = cx - self.row_width(cs) / 2
        for c in cs:
            self.pos[c] = (x + self.width[c] / 2, y)
            self.place(self.children[c], x + self.width[c] / 2, y, self.half[c][1], d)
            x += self.width[c] + _GAP


def _bg_layout(bg, half):
    """Node centres in points: each component's spine left to right, every
    other element and junction hung above or below the spine node it
    attaches to (tidy subtrees, never overlapping); and the height of the
    level run below the spine of each bond that closes a loop between two
    spine nodes (``{bond: y}``)."""
    g = nx.Graph(bg.graph)
    decl = {name: i for i, name in enumerate(bg.system.elements)}

    def order(n):
        return (decl.get(bg.elements[n].source, len(decl)), n)

    pos, routes = {}, {}
    top = 0.0
    comps = sorted(nx.connected_components(g), key=lambda c: min(order(n) for n in c))
    for comp in comps:
        sub = g.subgraph(comp)
        spine = _spine(bg, sub)
        parent = {n: None for n in spine}
        children = {n: [] for n in comp}
        frontier = list(spine)
        while frontier:
            nxt = []
            for n in frontier:
                for m in sorted(sub[n], key=order):
                    if m not in parent:
                        parent[m] = n
                        children[n].append(m)
                        nxt.append(m)
            frontier = nxt
        # bonds the tree leaves out close loops of the junction structure: those
        # between two spine nodes run below the spine (no hanger below their ends)
        kept = {frozenset(p) for p in pairwise(spine)}
        kept |= {frozenset((m, p)) for m, p in parent.items() if p is not None}
        loops = []
        for u, v, key in sorted(bg.graph.subgraph(comp).edges(keys=True), key=lambda e: e[2]):
            pair = frozenset((u, v))
            if pair in kept:
                kept.discard(pair)
            else:
                loops.append((key, u, v))
        low = {u for key, u, v in loops if u in parent and v in parent
               and parent[u] is None and parent[v] is None}
        low |= {v for key, u, v in loops if u in low or v in low}
        tidy = _Tidy(children, half)
        side = {}
        for n in spine:
            up, down = [], []
            for c in children[n]:
                tidy.measure(c)
                if n in low or tidy.row_width(up) <= tidy.row_width(down):
                    up.append(c)
                else:
                    down.append(c)
            side[n] = (up, down)
        x = 0.0
        for i, n in enumerate(spine):
            if i:
                p = spine[i - 1]
                x += max(half[p][0] + half[n][0] + _BOND + 12.0,
                         (tidy.row_width(side[p][0]) + tidy.row_width(side[n][0])) / 2 + _GAP,
                         (tidy.row_width(side[p][1]) + tidy.row_width(side[n][1])) / 2 + _GAP)
            tidy.pos[n] = (x, 0.0)
        for n in spine:
            up, down = side[n]
            tidy.place(up, tidy.pos[n][0], 0.0, half[n][1], +1)
            tidy.place(down, tidy.pos[n][0], 0.0, half[n][1], -1)
        ys_top = max(tidy.pos[n][1] + half[n][1] for n in comp)
        ys_bot = min(tidy.pos[n][1] - half[n][1] for n in comp)
        shift = top - ys_top
        for key, u, v in loops:
            if u not in low or v not in low:
                continue
            ys_bot -= _GAP
            routes[key] = ys_bot + shift
        for n in comp:
            pos[n] = (tidy.pos[n][0], tidy.pos[n][1] + shift)
        top += shift + ys_bot - 3 * _GAP
    return pos, routes


#: points between the stacked lines of a label (a modulus above its TF or GY):
#: rendered glyphs may reach past the measured line height
_LINE_GAP = 2.0

def draw_bond_graph(bg, causality=None, ax=None, **kwargs):
    """Draw a bond graph: elements as labels, bonds as half-arrows, causal strokes.

    Each component is drawn along its main chain (the longest path through
    its junctions, TF and GY, a source at the left), with the other elements
    hung above and below the junction they attach to.  A label is
    ``kind:name`` (``Se:Vs``, ``R:R``, ``I:L``); a TF or GY carries its
    modulus above it (``m = 1/n``, ``r = Kt``; see :func:`modulus`).  Every
    bond runs from the boundary of one label's box to the boundary of the
    other's; its half-arrow (the direction of positive power) is attached to
    the end it points to, and the causal stroke lies across the end away from
    the element that imposes the effort.

    Artists carry gids: ``bgbox:<id>`` (the label's box, a Rectangle),
    ``bg:<id>`` (its text), ``bgmod:<id>`` (a modulus), ``bond:<k>``,
    ``halfarrow:<k>``, ``stroke:<k>`` (``<id>`` a :class:`BGElement` id,
    ``<k>`` a bond number).

    Parameters
    ----------
    bg : BondGraph
    causality : Causality, optional
        Default: :func:`assign_causality` of ``bg``.  The causal stroke is
        drawn at the end of each bond away from the element imposing the effort.
    ax : matplotlib Axes, optional
        Default: a new figure sized to the drawing (text at 10 points).  On a
        given axes the drawing is scaled to fit, text included.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> fig = draw_bond_graph(bond_graph(s))
    >>> sorted(t.get_text() for t in fig.axes[0].texts)
    ['1', 'C:C', 'R:R', 'Se:Vs']
    """
    expect(bg, BondGraph, draw_bond_graph, "bg")
    check_kwargs(draw_bond_graph, kwargs)
    import numpy as np  # with matplotlib, only to draw
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    c = causality if causality is not None else assign_causality(bg)
    g = bg.graph
    # label sizes in points, measured with the renderer
    scratch = Figure(dpi=72)
    rend = renderer(scratch)
    lines, half = {}, {}
    for n in g.nodes:
        ls = [(t, role, text_size_pt(scratch.text(0, 0, t, fontsize=_size(role)), rend))
              for t, role in _bg_lines(bg, n)]
        lines[n] = ls
        pad = _PAD + (3.0 if bg.elements[n].kind in ("0", "1") else 0.0)  # room for the strokes
        half[n] = (max(s[0] for _, _, s in ls) / 2 + pad,
                   (sum(s[1] for _, _, s in ls) + _LINE_GAP * (len(ls) - 1)) / 2 + pad)
    pos, routes = _bg_layout(bg, half)
    xs0 = min(pos[n][0] - half[n][0] for n in pos) - 12
    xs1 = max(pos[n][0] + half[n][0] for n in pos) + 12
    ys0 = min([pos[n][1] - half[n][1] for n in pos] + list(routes.values())) - 12
    ys1 = max(pos[n][1] + half[n][1] for n in pos) + 12
    title = (f"Bond graph of {bg.system.name!r}\nintegral causality: "
             + (", ".join(c.integral) or "none") + ";  derivative causality: "
             + (", ".join(c.derivative) or "none"))
    tw, th = text_size_pt(scratch.text(0, 0, title, fontsize=_FONT), rend)
    if ax is None:
        fw, fh = max(xs1 - xs0, tw + 24), ys1 - ys0 + th + 18
        fig = Figure(figsize=(fw / 72, fh / 72))
        ax = fig.add_axes(((fw - (xs1 - xs0)) / 2 / fw, 0, (xs1 - xs0) / fw, (ys1 - ys0) / fh))
    else:
        fig = ax.figure
    ax.set_xlim(xs0, xs1)
    ax.set_ylim(ys0, ys1)
    ax.set_aspect("equal", adjustable="datalim")
    ppu = points_per_unit(ax)
    f = min(ppu, 1.0)  # fonts shrink with a small axes; lengths follow in data units
    k = f / ppu  # data units per nominal point of a length drawn at the font's scale
    for n, (x, y) in pos.items():
        e = bg.elements[n]
        hw, hh = half[n][0] * k, half[n][1] * k
        color = BG_COLORS[e.kind]
        ax.add_patch(Rectangle((x - hw, y - hh), 2 * hw, 2 * hh, fc="white", ec="none",
                               zorder=2, gid=f"bgbox:{n}"))
        yt = y + (sum(s[1] for _, _, s in lines[n]) + _LINE_GAP * (len(lines[n]) - 1)) * k / 2
        for t, role, (_, h) in lines[n]:
            ax.text(x, yt - h * k / 2, t, ha="center", va="center", fontsize=_size(role) * f,
                    color=color, zorder=3, gid=f"bg:{n}" if role == "label" else f"bgmod:{n}",
                    fontweight="bold" if e.kind in ("0", "1") else "normal",
                    style="italic" if role == "modulus" else "normal")
            yt -= (h + _LINE_GAP) * k
    for _, _, key, d in g.edges(keys=True, data=True):
        tl, hd = d["tail"], d["head"]
        if key in routes:  # down from the tail's box, along below the spine, up into the head's
            y = routes[key]
            pts = [(pos[tl][0], pos[tl][1] - half[tl][1] * k), (pos[tl][0], y), (pos[hd][0], y),
                   (pos[hd][0], pos[hd][1] - half[hd][1] * k)]
        else:
            pts = [box_exit(pos[tl], (half[tl][0] * k, half[tl][1] * k), pos[hd]),
                   box_exit(pos[hd], (half[hd][0] * k, half[hd][1] * k), pos[tl])]
        pts = np.array(pts)
        ax.plot(pts[:, 0], pts[:, 1], color="0.15", lw=1.3 * f, zorder=1,
                solid_capstyle="butt", gid=f"bond:{key}")
        ends = []  # each end: the point, the unit vector along the bond into it, its normal
        for end, before in ((pts[0], pts[1]), (pts[-1], pts[-2])):
            uvec = (end - before) / (np.linalg.norm(end - before) or 1.0)
            perp = np.array([-uvec[1], uvec[0]])
            if perp[1] < -1e-9 or (abs(perp[1]) <= 1e-9 and perp[0] < 0):
                perp = -perp  # the barb above a level bond, right of an upright one
            ends.append((end, uvec, perp))
        b, uvec, perp = ends[1]
        barb = b - uvec * _BARB[0] * k + perp * _BARB[1] * k
        ax.plot([b[0], barb[0]], [b[1], barb[1]], color="0.15", lw=1.3 * f, zorder=1,
                solid_capstyle="butt", gid=f"halfarrow:{key}")
        src = c.effort_from.get(key)
        if src is not None:
            end, _, perp = ends[1] if src == tl else ends[0]
            p1, p2 = end + perp * _STROKE * k, end - perp * _STROKE * k
            ax.plot([p1[0], p2[0]], [p1[1], p2[1]], color="black", lw=2.2 * f, zorder=1,
                    solid_capstyle="butt", gid=f"stroke:{key}")
    ax.set_title(title, fontsize=_FONT * f, pad=6)
    ax.axis("off")
    return fig


def _size(role):
    return _FONT if role == "label" else _FONT - 1.5
