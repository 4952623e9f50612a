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
from types import MappingProxyType

import networkx as nx

from ..core.domains import DOMAINS
from ..core.elements import EnergyType
from .._api import check_kwargs
from ..exceptions import ArgumentError, ElementError, ModelError
from .tables import ENERGY_TYPE_NAMES, Table

__all__ = ["ROLE", "BGElement", "BondGraph", "Causality", "bond_graph", "assign_causality",
           "causality", "analogy_table", "draw_bond_graph"]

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

    def port_junction(branch):
        """The junction a one-port (or a two-port's port) attaches to."""
        u, v, d = system.branch(branch)
        dom = d["domain"]
        role = _role(dom, f"branch {branch!r}")
        ends = [node_j[n] for n in (u, v) if n not in grounds]
        if len(ends) == 1:
            return ends[0]
        kind = "1" if role == "effort" else "0"
        j = add(BGElement(f"{kind}:{branch}", kind, branch, domain=dom))
        for e in ends:
            bond(e, j, dom)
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
            bond(eid, port_junction(b2), d2)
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
        j = port_junction(b)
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
def draw_bond_graph(bg, causality=None, ax=None, **kwargs):
    """Draw a bond graph: elements as labels, bonds as half-arrows, causal strokes.

    Parameters
    ----------
    bg : BondGraph
    causality : Causality, optional
        Default: :func:`assign_causality` of ``bg``.  The causal stroke is
        drawn at the end of each bond away from the element imposing the effort.
    ax : matplotlib Axes, optional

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
    check_kwargs(draw_bond_graph, kwargs)
    import numpy as np  # with matplotlib, only to draw
    from matplotlib.figure import Figure

    c = causality if causality is not None else assign_causality(bg)
    g = bg.graph
    simple = nx.Graph(g)
    pos = nx.kamada_kawai_layout(simple) if len(simple) > 2 else nx.spring_layout(simple, seed=1)
    if ax is None:
        n = len(g)
        fig = Figure(figsize=(min(16, 4 + 0.55 * n), min(12, 3 + 0.4 * n)))
        ax = fig.add_subplot(1, 1, 1)
    else:
        fig = ax.figure
    colors = {"0": "black", "1": "black", "C": "#1f77b4", "I": "#2ca02c", "R": "#d62728",
              "Se": "#9467bd", "Sf": "#e377c2", "TF": "#8c564b", "GY": "#ff7f0e"}
    for n, (x, y) in pos.items():
        e = bg.elements[n]
        text = e.kind if e.kind in ("0", "1") else f"{e.letter}:{e.name}"
        ax.text(x, y, text, ha="center", va="center", fontsize=9, color=colors[e.kind],
                gid=f"bg:{n}", zorder=3,
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec=colors[e.kind], lw=0.8))
    span = max(np.ptp([p[0] for p in pos.values()]), np.ptp([p[1] for p in pos.values()]), 1e-9)
    for u, v, k, d in g.edges(keys=True, data=True):
        t, h = np.array(pos[d["tail"]]), np.array(pos[d["head"]])
        vec = h - t
        L = np.linalg.norm(vec) or 1.0
        uvec = vec / L
        shrink = min(0.09 * span, 0.3 * L)
        stroke = min(0.03 * span, 0.12 * L)
        a, b = t + uvec * shrink, h - uvec * shrink
        ax.plot([a[0], b[0]], [a[1], b[1]], color="0.2", lw=1.3, zorder=1, gid=f"bond:{k}")
        # half arrow at the head
        perp = np.array([-uvec[1], uvec[0]])
        barb = b - uvec * stroke * 1.2 + perp * stroke
        ax.plot([b[0], barb[0]], [b[1], barb[1]], color="0.2", lw=1.3, zorder=1)
        # causal stroke at the end away from the effort-imposing element
        src = c.effort_from.get(k)
        if src is not None:
            end = b if src == d["tail"] else a
            p1, p2 = end + perp * stroke, end - perp * stroke
            ax.plot([p1[0], p2[0]], [p1[1], p2[1]], color="black", lw=2.2, zorder=2,
                    gid=f"stroke:{k}")
    ax.set_title(f"Bond graph of {bg.system.name!r}: integral "
                 + (", ".join(c.integral) or "none") + "; derivative "
                 + (", ".join(c.derivative) or "none"), fontsize=10)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig
