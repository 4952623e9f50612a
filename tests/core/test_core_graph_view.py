"""The System's own storage and its networkx view (issue 14): ``s.graph`` is
built from the storage when read, equals the graph the DSL's calls describe,
follows every change, and the numeric path never builds it."""

import pickle

import networkx as nx
import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.generators import rlc_ladder
from lineargraph.exceptions import TopologyError
from lineargraph.numeric.fastpath import numeric_state_space
from lineargraph.numeric.graph_arrays import BranchArrays


def _edge(element, kind, etype, order, port=0, domain="electrical", **data):
    return dict(element=element, kind=kind, domain=domain, etype=etype, port=port,
                order=order, **data)


def _same(g, h):
    """Same nodes with attributes, edges with keys and attributes, graph
    attributes, in the same order."""
    assert list(g.nodes(data=True)) == list(h.nodes(data=True))
    assert list(g.edges(keys=True, data=True)) == list(h.edges(keys=True, data=True))
    assert dict(g.graph) == dict(h.graph)
    assert isinstance(g, nx.MultiDiGraph)


def _declared():
    s = lg.System("view")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.transformer("T", ("b", "gnd_e"), ("c", "gnd_e"), "N", value=3.0)
    s.capacitor("C", "c", value=1e-3)
    return s


def test_graph_after_mutation_equals_a_graph_built_by_hand():
    s = _declared()
    s.graph  # read once: the later changes must show in the next read
    s.inductor("L", "c", "d", 0.5)
    s.resistor("R2", "d", value=4.0)
    s.remove("R")
    s.resistor("R3", "a", "b", 5.0)
    s.port("out", "d")

    h = nx.MultiDiGraph(name="view", ports={"out": "d"})
    for n in ("a", "gnd_e", "b", "c", "d"):
        h.add_node(n, domain="electrical")
    h.add_edge("a", "gnd_e", key="Vs", **_edge("Vs", "across_source", "SA", 0, value="1.0"))
    h.add_edge("b", "gnd_e", key="T_1", **_edge("T", "transformer", "TF", 1, 1, param="N"))
    h.add_edge("c", "gnd_e", key="T_2", **_edge("T", "transformer", "TF", 1, 2))
    h.add_edge("c", "gnd_e", key="C", **_edge("C", "capacitor", "A", 2, param="C"))
    h.add_edge("c", "d", key="L", **_edge("L", "inductor", "T", 3, param="L"))
    h.add_edge("d", "gnd_e", key="R2", **_edge("R2", "resistor", "D", 4, param="R2"))
    h.add_edge("a", "b", key="R3", **_edge("R3", "resistor", "D", 5, param="R3"))
    _same(s.graph, h)
    assert s.branch("R3") == ("a", "b", h.edges["a", "b", "R3"])


def test_a_system_changed_after_its_graph_was_read_is_consistent():
    s = _declared()
    g = s.graph
    assert s.graph is g  # kept while nothing changes
    s.resistor("Rx", "c", "e", 1.0); s.resistor("Ry", "e", value=1.0)
    assert s.graph is not g and ("c", "e", "Rx") in s.graph.edges(keys=True)
    assert "e" not in g  # the view read before is not the system any more
    s.remove("Ry"); s.remove("Rx")
    assert "e" not in s.graph and "Rx" not in {k for *_, k in s.graph.edges(keys=True)}
    assert [k for *_, k in s.graph.edges(keys=True)] == [k for *_, k in g.edges(keys=True)]
    # the derivation reads the same system: V_b = N V_C, i_C = N i_R = N (Vs - N V_C) / R,
    # so V_C' = -N**2 V_C / (R C) + N Vs / (R C)
    m = s.state_model()
    assert m.states == (sp.Symbol("V_C"),)
    assert float(m.A.subs(m.values)[0, 0]) == pytest.approx(-9 / (2.0 * 1e-3), rel=1e-12)
    assert float(m.B.subs(m.values)[0, 0]) == pytest.approx(3 / (2.0 * 1e-3), rel=1e-12)
    # an attribute change through the DSL shows in the view read before it
    mech = lg.System(); mech.force_source("F", "v", value=1.0)
    mech.mass("m", "v", value=1.0); mech.damper("b", "v", value=0.5)
    g = mech.graph
    mech.set_friction("F", Fs=2.0, Bv=0.1)
    u, v, _ = mech.branch("F")
    assert g.edges[u, v, "F"]["kind"] == "friction" and g.edges[u, v, "F"]["friction"]["Fs"] == 2.0
    # a copy's view is its own; pickling keeps the storage, not the view
    c = s.copy()
    _same(c.graph, s.graph)
    assert c.graph.edges["a", "b", "R"] is not s.graph.edges["a", "b", "R"]
    c.remove("C")
    assert "C" in {k for *_, k in s.graph.edges(keys=True)}
    p = pickle.loads(pickle.dumps(s))  # (after a derivation: its cache is not pickled)
    assert p._graph is None
    _same(p.graph, s.graph)
    assert p.state_model().A == m.A
    # a failed declaration leaves no node behind, in the storage or the view
    n = s.graph.number_of_nodes()
    with pytest.raises(lg.ElementError):
        s.resistor("R", "z1", "z2", 1.0)
    assert s.graph.number_of_nodes() == n and "z1" not in s.graph


def test_json_round_trip_through_the_view():
    s = _declared()
    s.ground("g2", "electrical")
    t = lg.System.from_json(s.to_json())
    # (loading declares the reference nodes first: the same nodes, in another order)
    assert dict(t.graph.nodes(data=True)) == dict(s.graph.nodes(data=True))
    assert list(t.graph.edges(keys=True, data=True)) == list(s.graph.edges(keys=True, data=True))
    assert t.grounds == s.grounds and dict(t.values) == dict(s.values)


def test_the_numeric_route_builds_no_networkx_graph():
    s = rlc_ladder(3000)
    ss = numeric_state_space(s)
    assert s._graph is None  # no view was built: the arrays read the storage
    assert ss.A.shape == (6000, 6000)
    # the first section against its hand-derived rows: dV_C1/dt = (i_L1 - i_L2)/C1,
    # di_L1/dt = (V_C0 - R1 i_L1 - V_C1)/L1 with the source for V_C0
    v = s.values
    i = {x: k for k, x in enumerate(ss.states)}
    A = ss.A.toarray() if hasattr(ss.A, "toarray") else ss.A
    assert A[i["i_L1"], i["i_L1"]] == pytest.approx(-v["R1"] / v["L1"], rel=1e-12)
    assert A[i["i_L1"], i["V_C1"]] == pytest.approx(-1 / v["L1"], rel=1e-12)
    assert A[i["V_C1"], i["i_L2"]] == pytest.approx(-1 / v["C1"], rel=1e-12)
    B = ss.B.toarray() if hasattr(ss.B, "toarray") else ss.B
    assert B[i["i_L1"], 0] == pytest.approx(1 / v["L1"], rel=1e-12)


def test_the_arrays_validation_falls_back_to_the_full_one():
    # a source declared before any element fixes its domain: the arrays are not
    # settled, the full validation tells the domain, and the result is the RC circuit
    s = lg.System()
    s.across_source("Es", "a", "b", value=1.0)
    s.resistor("R", "a", "c", 2.0); s.capacitor("C", "c", value=0.5)
    s.resistor("Rb", "b", value=1.0)
    assert not BranchArrays(s).settled()
    ss = numeric_state_space(s)
    assert s.branch("Es")[2]["domain"] == "electrical"
    np.testing.assert_allclose(ss.A, [[-1 / (3.0 * 0.5)]], rtol=1e-12)
    # a dangling node: the same error as the full validation's
    bad = lg.System(); bad.voltage_source("Vs", "a"); bad.resistor("R", "a", "b", 1.0)
    with pytest.raises(TopologyError, match="node 'b' is touched only by branch 'R'"):
        numeric_state_space(bad)


def test_the_graph_view_refuses_a_structural_change():
    """An edge or node added through ``s.graph`` would not be the system's
    (the view is rebuilt from the storage): the view is frozen, so that is
    loud; attributes written through it are the system's."""
    s = lg.System()
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "gnd_e", value=2.0)
    g = s.graph
    for change in (lambda: g.add_edge("a", "b", key="X"), lambda: g.add_node("z"),
                   lambda: g.remove_edge("a", "gnd_e", "R")):
        with pytest.raises(nx.NetworkXError, match="Frozen graph"):
            change()
    assert sorted(s.elements) == ["R", "Vs"] and sorted(s.graph.nodes) == ["a", "gnd_e"]
    g.graph["note"] = "kept"  # an attribute: written to the system's own dict
    assert s.graph.graph["note"] == "kept"
    h = s.graph.copy()  # a copy is the user's to change
    h.add_edge("a", "b", key="X")
    assert "X" not in s.branches
