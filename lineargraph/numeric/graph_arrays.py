"""The graph work of the numeric fast path in arrays (issue 14).

:func:`lineargraph.numeric.fastpath.numeric_state_space` reads a linear
network through this module: the branches become index arrays (ends,
energy types, declaration order) built in one pass over the graph; the
normal tree is Kruskal's union-find over those arrays in the priority
order of :func:`lineargraph.core.tree.normal_tree` (the same tree: the
same rule, the same ties); the fundamental loops are a sparse matrix
walked up the tree for all links at once (the cut-sets are minus its
transpose); and the elemental laws are read once per law and placement
(:meth:`lineargraph.core.laws.Law.causal` with a symbol for the
parameter), their coefficients evaluated for all elements of that group
at once.  No per-element Python object is made.

What the arrays do not cover, :func:`tree_and_laws` leaves to the
reference path (``None``): tree requests, more than
:data:`lineargraph.core.tree.MAX_EXHAUSTIVE` two-ports, a tree that fails
(the reference path raises the error that names the culprit), nonlinear,
modulated or unknown laws, a parameter that is zero, not finite or without
a value, tracked states, and algebraic loops (coupled unknowns, solved
block by block by the reference path).

Examples
--------
>>> from lineargraph.core.generators import rlc_ladder
>>> s = rlc_ladder(2, values="unit")
>>> ba = BranchArrays(s)
>>> ba.keys, ba.nodes[ba.u[1]], ba.nodes[ba.v[1]]
(['Vs', 'R1', 'L1', 'C1', 'R2', 'L2', 'C2'], 'n0', 'a1')
>>> t = normal_tree_mask(ba)
>>> [k for k, x in zip(ba.keys, t) if x] == list(s.normal_tree().tree)
True
"""

from itertools import product

import numpy as np
import scipy.sparse as sps
import scipy.sparse.csgraph as csg
import sympy as sp

from ..core.elements import KINDS, PRIORITY, EnergyType
from ..core.laws import Gyrator, LinearOnePort, Transformer
from ..core.domains import DOMAINS
from ..core.parsing import IDENTIFIER, parse_expr
from ..core.tree import MAX_EXHAUSTIVE, find_root

__all__ = ["BranchArrays", "normal_tree_mask", "loop_matrix", "tree_and_laws", "state_rows",
           "MAX_LEVELS"]

_ETYPES = list(EnergyType)
_CODE = {e: i for i, e in enumerate(_ETYPES)}
_A, _T, _D = _CODE[EnergyType.A], _CODE[EnergyType.T], _CODE[EnergyType.D]
_SA, _ST = _CODE[EnergyType.ACROSS_SOURCE], _CODE[EnergyType.THROUGH_SOURCE]
_TF, _GY = _CODE[EnergyType.TRANSFORMER], _CODE[EnergyType.GYRATOR]
_PRIO = np.array([PRIORITY.get(e, 99) for e in _ETYPES])
# the laws whose causal forms are linear in the parameter alone (element-free)
_ARRAY_LAWS = (LinearOnePort, Transformer, Gyrator)


class BranchArrays:
    """The branches of a system as arrays, in declaration order.

    Parameters
    ----------
    system : lineargraph.System

    Attributes
    ----------
    keys : list of str
        Branch keys (``system.branches``).
    nodes : list of str
        Node names; ``u``, ``v`` index them.
    u, v : numpy.ndarray of int
        The two nodes of every branch (its direction ``u -> v``).
    etype : numpy.ndarray of int
        Energy type codes (``list(EnergyType)`` indices).
    order, port : numpy.ndarray of int
        Element declaration index and port (0 for a one-port).
    domains : list of str
        The domain of every branch (as validated).
    elements : list of str
        The element names in declaration order; ``first[k]`` is the index of
        its first branch, ``kinds[k]`` its kind and ``params[k]`` its stored
        parameter text (or None).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", value=2.0)
    >>> ba = BranchArrays(s)
    >>> ba.keys, ba.elements, ba.params, ba.nodes
    (['Vs', 'R'], ['Vs', 'R'], [None, 'R'], ['a', 'gnd_e'])
    """

    def __init__(self, system):
        # the stored branch data (no networkx graph is built), column by column: a
        # tight pass per field reads 300,000 branches in a fraction of a loop's time
        edata = system._edata  # (in declaration order, as system.branches)
        bkeys = system._branch_keys
        keys = list(edata)
        data = list(edata.values())
        index = {}
        nu, nv = [], []
        add_u, add_v, node = nu.append, nv.append, index.setdefault
        for u, v in system._ends.values():  # (the same order; nodes numbered as they come)
            add_u(node(u, len(index)))
            add_v(node(v, len(index)))
        etcode = {e.value: _CODE[e] for e in _ETYPES}
        code = [etcode[d["etype"]] for d in data]
        port = [d["port"] for d in data]
        self.domains = [d["domain"] for d in data]
        counts = np.fromiter((len(b) for b in bkeys.values()), dtype=np.int64, count=len(bkeys))
        order = np.repeat(np.arange(len(bkeys), dtype=np.int64), counts)
        first = np.cumsum(counts) - counts
        heads = [edata[b[0]] for b in bkeys.values()]
        self.elements = list(bkeys)
        self.kinds = [d["kind"] for d in heads]
        self.params = [d.get("param") for d in heads]
        # a nonlinear one-port's own law, or a modulus of states
        special = any(d.get("law") is not None or d.get("modulated") for d in heads)
        self.keys = keys
        self.nodes = list(index)
        stored = system._nodes
        self.node_domains = [stored[n] or None for n in self.nodes]  # (False: no domain)
        self.u, self.v = np.array(nu, dtype=np.int64), np.array(nv, dtype=np.int64)
        self.etype = np.array(code, dtype=np.int64)
        self.order = np.array(order, dtype=np.int64)
        self.port = np.array(port, dtype=np.int64)
        self.first = np.array(first, dtype=np.int64)
        self.special = special

    @property
    def n(self):
        """Number of branches."""
        return len(self.keys)

    def settled(self):
        """True when :meth:`lineargraph.System.validate` has nothing to
        refuse and nothing to tell: every branch has a known domain, the
        domain of both its nodes, and no node is touched by one branch only
        (told from the arrays, without the per-branch walk of the graph).
        False says only that the full validation must run.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
        >>> BranchArrays(s).settled()
        True
        >>> s.resistor("R2", "a", "b"); BranchArrays(s).settled()
        False
        """
        if not self.keys or any(d not in DOMAINS for d in set(self.domains)):
            return False
        code = {d: i for i, d in enumerate(DOMAINS)}
        node = np.array([code.get(d, -1) for d in self.node_domains], dtype=np.int64)
        branch = np.array([code[d] for d in self.domains], dtype=np.int64)
        degree = np.bincount(np.concatenate([self.u, self.v]), minlength=len(self.nodes))
        return bool((node[self.u] == branch).all() and (node[self.v] == branch).all()
                    and (degree >= 2).all())

    def sources(self):
        """The indices of the source branches (across and through), in order."""
        return np.flatnonzero((self.etype == _SA) | (self.etype == _ST))

    def energy_names(self, idx):
        """The names of the energy variables of the storage branches ``idx``:
        the across variable of an A-type branch, else the through variable."""
        out = []
        for i in idx.tolist():
            dom = DOMAINS[self.domains[i]]
            out.append(dom.across_name(self.keys[i]) if self.etype[i] == _A
                       else dom.through_name(self.keys[i]))
        return out


def _kruskal(ba, p0, sa, base, tree_in, tree_out, n_tree):
    """The tree mask of one Kruskal pass (as :func:`lineargraph.core.tree.normal_tree`'s)
    or None when the forced branches close a loop or the forest is not spanning."""
    p = list(p0)
    u, v = ba.u.tolist(), ba.v.tolist()
    chosen = np.zeros(ba.n, dtype=bool)
    count = 0

    def join(b):
        """Put branch ``b`` in the tree; False when it closes a loop."""
        nonlocal count
        ru, rv = find_root(p, u[b]), find_root(p, v[b])
        if ru == rv:
            return False
        p[ru] = rv
        chosen[b] = True
        count += 1
        return True

    for b in sa:  # forced: across sources, then the requested branches
        if not join(b):
            return None
    for b in tree_in:
        if not chosen[b] and not join(b):
            return None
    skip = set(tree_out)
    for b in base:
        if b not in skip and not chosen[b]:
            join(b)
    return chosen if count == n_tree else None


def normal_tree_mask(ba):
    """The normal tree of the branches ``ba`` as a boolean mask (True: tree
    branch), the tree :func:`lineargraph.core.tree.normal_tree` chooses
    without tree requests, or None where that function does more than
    Kruskal (more than :data:`~lineargraph.core.tree.MAX_EXHAUSTIVE`
    two-ports) or fails (it then raises the error naming the culprit).

    Parameters
    ----------
    ba : BranchArrays

    Returns
    -------
    numpy.ndarray of bool or None

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b"); s.capacitor("C2", "b")
    >>> normal_tree_mask(BranchArrays(s)).tolist(), s.normal_tree().tree
    ([True, False, True, False], ('Vs', 'C'))
    """
    et = ba.etype
    n_nodes = len(ba.nodes)
    graph = sps.coo_matrix((np.ones(ba.n), (ba.u, ba.v)), shape=(n_nodes, n_nodes))
    n_comp = csg.connected_components(graph, directed=False)[0]
    n_tree = n_nodes - n_comp
    sa = np.flatnonzero(et == _SA).tolist()
    # Kruskal's order: priority, then declaration order (T-type reversed: the
    # earlier-declared storage element is the state), then port
    rest = np.flatnonzero((et != _SA) & (et != _ST))
    key_order = np.where(et[rest] == _T, -ba.order[rest], ba.order[rest])
    base = rest[np.lexsort((ba.port[rest], key_order, _PRIO[et[rest]]))].tolist()
    p0 = list(range(n_nodes))
    two = [i for i in ba.first.tolist() if et[i] in (_TF, _GY)]
    if len(two) > MAX_EXHAUSTIVE:
        return None

    def options(i):
        b1, b2 = i, i + 1
        if et[i] == _TF:
            return (((b1,), (b2,)), ((b2,), (b1,)))
        return (((), (b1, b2)), ((b1, b2), ()))

    def score(chosen):
        c = et[chosen]
        return (int(np.sum(c == _A)), -int(np.sum(c == _T)), int(np.sum(c == _D)))

    best = best_score = None
    for combo in product(*[options(i) for i in two]):
        chosen = _kruskal(ba, p0, sa, base, [b for c in combo for b in c[0]],
                          [b for c in combo for b in c[1]], n_tree)
        if chosen is not None:
            sc = score(chosen)
            if best is None or sc > best_score:
                best, best_score = chosen, sc
    return best


def loop_matrix(ba, tree):
    """The fundamental loops of the tree ``tree`` (a mask) as a sparse
    matrix: row ``l`` (a branch index, nonzero for links only) holds the
    signs ``c_b`` of the tree branches of the loop of link ``l``, with
    ``a_l = sum(c_b a_b)`` (:attr:`lineargraph.core.tree.NormalTree.loops`).
    The cut-sets are minus its transpose (``f_b = sum(-c_lb f_l)``).

    All links are walked up the tree together (one array step per level),
    from a breadth-first search of the tree.

    Parameters
    ----------
    ba : BranchArrays
    tree : numpy.ndarray of bool

    Returns
    -------
    scipy.sparse.csr_matrix
        ``(ba.n, ba.n)``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RLC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
    >>> ba = BranchArrays(s); L = loop_matrix(ba, normal_tree_mask(ba))
    >>> {ba.keys[j]: int(c) for j, c in zip(L[2].indices, L[2].data)} == dict(s.normal_tree().loops["L"])
    True
    """
    n_nodes = len(ba.nodes)
    tb = np.flatnonzero(tree)
    tu, tv = ba.u[tb], ba.v[tb]
    # a breadth-first search from a virtual root joined to one node of every component
    comp = csg.connected_components(
        sps.coo_matrix((np.ones(ba.n), (ba.u, ba.v)), shape=(n_nodes, n_nodes)),
        directed=False)[1]
    _, roots = np.unique(comp, return_index=True)
    root = n_nodes
    adj = sps.coo_matrix(
        (np.ones(len(tb) + len(roots)), (np.concatenate([tu, roots]),
                                         np.concatenate([tv, np.full(len(roots), root)]))),
        shape=(n_nodes + 1, n_nodes + 1)).tocsr()
    order, pred = csg.breadth_first_order(adj, root, directed=False, return_predecessors=True)
    # the tree branch from each node to its parent, and the sign of a_b in x_child - x_parent
    child = np.where(pred[tv] == tu, tv, tu)
    pbranch = np.full(n_nodes + 1, -1, dtype=np.int64)
    psign = np.zeros(n_nodes + 1)
    pbranch[child] = tb
    psign[child] = np.where(child == tv, -1.0, 1.0)
    depth = np.zeros(n_nodes + 1, dtype=np.int64)
    parent = pred.copy()
    parent[root] = root
    for x in order[1:].tolist():  # breadth-first: a parent's depth is known first
        depth[x] = depth[parent[x]] + 1
    links = np.flatnonzero(~tree)
    a, b = ba.u[links].copy(), ba.v[links].copy()
    rows, cols, vals = [], [], []
    live = a != b
    lk, a, b = links[live], a[live], b[live]
    while lk.size:
        up = depth[a] >= depth[b]
        x = np.where(up, a, b)
        rows.append(lk)
        cols.append(pbranch[x])
        vals.append(np.where(up, psign[x], -psign[x]))
        a = np.where(up, parent[a], a)
        b = np.where(up, b, parent[b])
        live = a != b
        lk, a, b = lk[live], a[live], b[live]
    if rows:
        r, c, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    else:
        r = c = np.zeros(0, dtype=np.int64)
        w = np.zeros(0)
    return sps.csr_matrix((w, (r, c)), shape=(ba.n, ba.n))


def _templates(law, ports, placement):
    """The causal equations of ``law`` for ``placement``, with the port
    index for each branch and a function of the parameter values for each
    coefficient: ``[(role, (which, port), [(coef_fn, (which, port))])]``."""
    P = sp.Symbol("p")
    names = tuple(f"#{k}" for k in range(ports))
    out = []
    for c in law.causal(names, placement, P):
        if c.terms is None:
            return None
        terms = [(sp.lambdify(P, k, "numpy"), (v.which, names.index(v.branch)))
                 for k, v in c.terms]
        out.append((c.role, (c.target.which, names.index(c.target.branch)), terms))
    return out


def tree_and_laws(system, ba, vals):
    """The normal tree and the causal equations of ``system`` as arrays, or
    None where the reference path must be taken (see the module notes).

    Parameters
    ----------
    system : lineargraph.System
        Validated (:meth:`lineargraph.System.validate`).
    ba : BranchArrays
        Its branches.
    vals : mapping
        The resolved parameter values by name.

    Returns
    -------
    (numpy.ndarray of bool, list) or None
        The tree mask (:func:`normal_tree_mask`) and the equations, each
        ``(role, target which, target branch indices, [(coefficients, which,
        branch indices)])``: one entry per law, placement and equation of the
        law (:meth:`lineargraph.core.laws.Law.causal`), over all the elements
        of that group in declaration order.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.resistor("R", "a", value=2.0)
    >>> tree, eqs = tree_and_laws(s.validate(), BranchArrays(s), {"R": 2.0})
    >>> tree.tolist(), [(r, w, t.tolist(), [(c.tolist(), v, q.tolist()) for c, v, q in terms])
    ...                 for r, w, t, terms in eqs]
    ([False, True], [('algebraic', 'a', [1], [([2.0], 'f', [1])])])
    """
    if system.tracked or ba.special:
        return None
    tree = normal_tree_mask(ba)
    if tree is None:
        return None
    laws = []
    law_of = {}
    for kind in ba.kinds:
        law = KINDS[kind].law
        if law is not None and not isinstance(law, _ARRAY_LAWS):
            return None
        laws.append(law_of.setdefault(id(law), (len(law_of), law))[0] if law is not None else -1)
    lid = np.array(laws, dtype=np.int64)
    first = ba.first
    two = (ba.etype[first] == _TF) | (ba.etype[first] == _GY)
    t1 = tree[first]
    t2 = np.where(two, tree[np.minimum(first + 1, ba.n - 1)], False)
    group = (lid * 4 + t1 * 2 + t2)[lid >= 0]
    members_all = np.flatnonzero(lid >= 0)
    by_law = {i: law for i, law in law_of.values()}
    groups = {}
    for g in np.unique(group).tolist():
        members = members_all[group == g]
        law = by_law[g // 4]
        ports = 2 if two[members[0]] else 1
        placement = (bool(g & 2),) + ((bool(g & 1),) if ports == 2 else ())
        groups[(g, placement)] = (law, ports, members.tolist())
    eqs = []
    for (_, placement), (law, ports, members) in groups.items():
        values = []
        for k in members:
            text = ba.params[k]
            if text is None:
                return None
            if IDENTIFIER.match(text) and text in vals:
                values.append(vals[text])
                continue
            expr = parse_expr(text, "stored expression")  # of parameters (a piston's 1/A)
            if any(x.name not in vals for x in expr.free_symbols):
                return None  # no value: the reference path names the element
            values.append(float(expr.xreplace({x: sp.Float(vals[x.name])
                                               for x in expr.free_symbols})))
        p = np.array(values, dtype=float)
        if not np.all(np.isfinite(p)) or np.any(p == 0):
            return None
        tmpl = _templates(law, ports, placement)
        if tmpl is None:
            return None
        first = ba.first[np.array(members, dtype=np.int64)]
        for role, (tw, tp), terms in tmpl:
            eqs.append((role, tw, first + tp,
                        [(np.broadcast_to(np.asarray(fn(p), dtype=float), p.shape), w, first + q)
                         for fn, (w, q) in terms]))
    return tree, eqs


#: Most substitution rounds for the unknowns (the depth of their dependency
#: graph); a deeper one is left to the reference path's ordered substitution.
MAX_LEVELS = 64


def state_rows(ba, tree, eqs, outputs):
    """The state equations, the energy variables of the dependent storage
    and the outputs as sparse rows over ``[states, inputs, derivatives of
    the dependent storage's energy variables]``: what
    :func:`lineargraph.numeric.fastpath.numeric_state_space` assembles.

    Every branch variable is a signed sum of primaries (:func:`loop_matrix`
    and its transpose); the unknown primaries (D-type elements, two-port
    ports, dependent storage) follow from ``Z = Tk + Tz Z``, substituted
    round by round (exact once every unknown's dependencies are settled).

    Parameters
    ----------
    ba : BranchArrays
    tree, eqs
        As :func:`tree_and_laws` returns them.
    outputs : list of (str, int)
        ``(which, branch index)``, ``which`` one of ``"a"``, ``"f"`` or
        ``"u"`` (the input of a source branch).

    Returns
    -------
    tuple or None
        ``(states, sources, dependent, H, G, C)``: branch indices in
        declaration order and three CSR matrices; None when unknowns are
        coupled (an algebraic loop) or their substitution is deeper than
        :data:`MAX_LEVELS` (the reference path solves those).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> ba = BranchArrays(s.validate())
    >>> st, src, dep, H, G, C = state_rows(ba, *tree_and_laws(s, ba, {"R": 2.0, "C": 0.5}),
    ...                                    [("f", 1)])
    >>> st.tolist(), H.toarray(), C.toarray()  # dV_C/dt = (Vs - V_C)/(R C); i_R
    ([2], array([[-1.,  1.]]), array([[-0.5,  0.5]]))
    """
    n, et = ba.n, ba.etype
    state = (tree & (et == _A)) | (~tree & (et == _T))
    source = (et == _SA) | (et == _ST)
    unknown = ~state & ~source
    states, src, unk = np.flatnonzero(state), np.flatnonzero(source), np.flatnonzero(unknown)
    nx, nu, nz = len(states), len(src), len(unk)
    dep_which = {}
    targets = []
    for role, tw, t, terms in eqs:
        if role == "state":
            continue
        primary = np.where(tree[t], "a", "f")
        if np.any(primary != tw) or np.any(state[t] | source[t]):
            return None
        targets.append(t)
        if role == "dependent":
            ((_, w, q),) = terms
            dep_which.update(zip(q.tolist(), [w[1:]] * len(q)))
    targets = np.concatenate(targets) if targets else np.zeros(0, dtype=np.int64)
    if len(targets) != nz or not np.array_equal(np.sort(targets), unk):
        return None
    dep = np.array(sorted(dep_which), dtype=np.int64)
    nD = len(dep)
    dpos = np.full(n, -1, dtype=np.int64)
    dpos[dep] = np.arange(nD)
    K = nx + nu + nD
    # every branch variable as primaries: across of a tree branch / through of a link
    # themselves, the others their loop and cut-set
    L = loop_matrix(ba, tree)
    Ea = (sps.diags(tree.astype(float)) + L).tocsr()
    Ef = (sps.diags((~tree).astype(float)) - L.T).tocsr()
    E = {"a": Ea, "f": Ef}
    rows, cols, data = [], [], []
    for role, tw, t, terms in eqs:
        for coef, w, q in terms:
            if w in E:
                sub = E[w][q].tocoo()
                rows.append(t[sub.row])
                cols.append(sub.col)
                data.append(coef[sub.row] * sub.data)
            else:  # the derivative of a dependent storage's energy variable
                if np.any(dpos[q] < 0):
                    return None
                rows.append(t)
                cols.append(n + dpos[q])
                data.append(np.asarray(coef, dtype=float))
    M = sps.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(n, n + nD))
    # columns in the order [states, inputs, D, unknowns]
    colmap = np.empty(n + nD, dtype=np.int64)
    colmap[states] = np.arange(nx)
    colmap[src] = nx + np.arange(nu)
    colmap[unk] = K + np.arange(nz)
    colmap[n:] = nx + nu + np.arange(nD)
    Pc = sps.csr_matrix((np.ones(n + nD), (np.arange(n + nD), colmap)), shape=(n + nD, K + nz))
    Tz = (M[unk] @ Pc).tocsr()
    Tzk, Tzz = Tz[:, :K].tocsr(), Tz[:, K:].tocsr()
    Z = Tzk
    if Tzz.nnz:
        if np.any(Tzz.diagonal()) or csg.connected_components(
                Tzz, directed=True, connection="strong")[0] < nz:
            return None  # coupled unknowns: solved block by block by the reference path
        for _ in range(MAX_LEVELS):
            nxt = (Tzk + Tzz @ Z).tocsr()
            if (nxt != Z).nnz == 0:
                break
            Z = nxt
        else:
            return None

    def resolve(R):
        R = (R @ Pc).tocsr()
        return (R[:, :K] + R[:, K:] @ Z).tocsr()

    def pad(R):
        return sps.hstack([R, sps.csr_matrix((R.shape[0], nD))]).tocsr()

    H = resolve(M[states])
    is_a = np.array([dep_which[b] == "a" for b in dep.tolist()], dtype=float)
    G = resolve(pad(sps.diags(is_a) @ Ea[dep] + sps.diags(1 - is_a) @ Ef[dep]))
    crow = []
    for which, b in outputs:
        if which == "u":
            crow.append(sps.csr_matrix(([1.0], ([0], [nx + int(np.searchsorted(src, b))])),
                                       shape=(1, K)))
        else:
            crow.append(resolve(pad(E[which][[b]])))
    C = sps.vstack(crow).tocsr() if crow else sps.csr_matrix((0, K))
    return states, src, dep, H, G, C
