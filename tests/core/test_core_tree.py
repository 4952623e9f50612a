"""Normal tree: an exhaustive check on small graphs, requests and their errors.

For every small random graph, all spanning forests are enumerated by brute
force; the engine's tree must be one of them, meet every rule (all across
sources in, no through source, one port of each transformer, both or
neither of each gyrator) and have the largest possible number of A-type
branches, then the fewest T-type branches, then the most D-type branches.
"""

import itertools
import random

import pytest

import lineargraph as lg
from lineargraph.core.elements import EnergyType
from systems import rlc_series

KINDS = ["capacitor", "inductor", "resistor"]


def is_forest(edges, nodes):
    parent = {n: n for n in nodes}

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for u, v in edges:
        ru, rv = find(u), find(v)
        if ru == rv:
            return False
        parent[ru] = rv
    return True


def random_system(rng):
    """A connected electrical graph of 3-5 nodes with 4-8 branches, maybe a two-port."""
    s = lg.System("random")
    n_nodes = rng.randint(3, 5)
    nodes = ["gnd_e"] + [f"n{i}" for i in range(1, n_nodes)]
    # a random spanning tree first keeps it connected
    edges = []
    for i in range(1, n_nodes):
        edges.append((nodes[i], nodes[rng.randrange(i)]))
    for _ in range(rng.randint(1, 4)):
        u, v = rng.sample(nodes, 2)
        edges.append((u, v))
    for n in nodes:  # no dangling node (that is a validation error, tested elsewhere)
        if sum(n in e for e in edges) < 2:
            edges.append((n, rng.choice([m for m in nodes if m != n])))
    has_sa = False
    for k, (u, v) in enumerate(edges):
        r = rng.random()
        if r < 0.12 and not has_sa:
            s.voltage_source(f"V{k}", u, v)
            has_sa = True
        elif r < 0.2:
            s.current_source(f"I{k}", u, v)
        else:
            s.add(rng.choice(KINDS), f"E{k}", u, v)
    if rng.random() < 0.5:
        # a two-port between two node pairs of the graph, loaded on its far side
        a, b = rng.sample(nodes, 2)
        kind = rng.choice(["transformer", "gyrator"])
        getattr(s, kind)("TP", (a, b), ("m1", "gnd_e"))
        s.add(rng.choice(KINDS), "Load", "m1", "gnd_e")
        s.add(rng.choice(KINDS), "Load2", "m1", "gnd_e")
    return s


def rules_ok(s, tree_set):
    et = {k: EnergyType(d["etype"]) for _, _, k, d in s.graph.edges(keys=True, data=True)}
    for b, e in et.items():
        if e is EnergyType.ACROSS_SOURCE and b not in tree_set:
            return False
        if e is EnergyType.THROUGH_SOURCE and b in tree_set:
            return False
    for el in s.elements.values():
        if el.etype.is_two_port:
            k = sum(b in tree_set for b in el.branches)
            if el.etype is EnergyType.TRANSFORMER and k != 1:
                return False
            if el.etype is EnergyType.GYRATOR and k == 1:
                return False
    return True


def score(s, tree_set):
    et = {k: EnergyType(d["etype"]) for _, _, k, d in s.graph.edges(keys=True, data=True)}
    return (sum(et[b] is EnergyType.A for b in tree_set), -sum(et[b] is EnergyType.T for b in tree_set),
            sum(et[b] is EnergyType.D for b in tree_set))


def brute_force_best(s):
    ends = {k: (u, v) for u, v, k in s.graph.edges(keys=True)}
    nodes = [n for n in s.graph.nodes if s.graph.degree(n) > 0]
    import networkx as nx

    comps = nx.number_connected_components(nx.Graph(s.graph.to_undirected()).subgraph(nodes))
    size = len(nodes) - comps
    best = None
    for combo in itertools.combinations(sorted(ends), size):
        if not is_forest([ends[b] for b in combo], nodes):
            continue
        ts = set(combo)
        if not rules_ok(s, ts):
            continue
        sc = score(s, ts)
        best = sc if best is None or sc > best else best
    return best


@pytest.mark.parametrize("seed", range(150))
def test_tree_is_normal_and_optimal(seed):
    rng = random.Random(seed)
    s = random_system(rng)
    best = brute_force_best(s)
    if best is None:
        with pytest.raises(lg.TreeError):
            s.normal_tree()
        return
    try:
        nt = s.normal_tree()
    except lg.LineargraphError as exc:  # a valid tree exists: the engine must find it
        pytest.fail(f"no tree found but one exists: {exc}")
    ts = set(nt.tree)
    ends = {k: (u, v) for u, v, k in s.graph.edges(keys=True)}
    nodes = [n for n in s.graph.nodes if s.graph.degree(n) > 0]
    assert is_forest([ends[b] for b in nt.tree], nodes)
    assert len(nt.tree) == len(nodes) - len(nt.components)
    assert rules_ok(s, ts)
    assert score(s, ts) == best
    assert set(nt.tree) | set(nt.links) == set(ends) and not ts & set(nt.links)


def test_loops_and_cutsets_are_consistent():
    # Q_f = -B_f^T: the cut-set coefficient of (tree b, link l) is minus the loop coefficient
    for seed in range(30):
        s = random_system(random.Random(seed))
        try:
            nt = s.normal_tree()
        except lg.TreeError:
            continue
        loop = {(l, b): c for l, terms in nt.loops.items() for b, c in terms}
        cut = {(l, b): c for b, terms in nt.cutsets.items() for l, c in terms}
        assert set(loop) == set(cut)
        assert all(cut[k] == -loop[k] for k in loop)


def test_keep_in_tree_and_links_requests():
    s = rlc_series()
    nt = s.normal_tree(keep_in_tree=["L"])
    assert "L" in nt.tree and "R" in nt.links
    nt = s.normal_tree(keep_in_links=["C"])
    assert "C" in nt.links and nt.dependent == ("L", "C") and nt.order == 0


@pytest.mark.parametrize("kwargs, words", [
    (dict(keep_in_tree=["Nope"]), ["Nope", "no such"]),
    (dict(keep_in_tree=["C"], keep_in_links=["C"]), ["'C'", "both"]),
    (dict(keep_in_links=["Vs"]), ["'Vs'", "across source"]),
    (dict(keep_in_tree=["R", "L", "C"]), ["keeping 'C' in the tree would close a loop with",
                                           "Vs", "R", "L"]),
    (dict(keep_in_links=["R", "L"]), ["with R, L in the links nothing else joins node 'a'"]),
])
def test_impossible_requests_say_why(kwargs, words):
    with pytest.raises(lg.TreeError) as e:
        rlc_series().normal_tree(**kwargs)
    for w in words:
        assert w in str(e.value)


def test_through_source_cannot_be_kept_in_tree():
    s = lg.System(); s.current_source("Is", "a"); s.resistor("R", "a")
    with pytest.raises(lg.TreeError, match="'Is'.*always a link"):
        s.normal_tree(keep_in_tree=["Is"])
