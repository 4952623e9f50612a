"""Bond graphs and SCAP causality against the normal tree (issue 4)."""

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

import lineargraph as lg  # noqa: E402
from lineargraph.teaching.bondgraph import (ROLE, assign_causality, bond_graph, causality,  # noqa: E402
                                   draw_bond_graph)
from lineargraph.core.elements import EnergyType  # noqa: E402

import systems  # noqa: E402
from systems import chapter3, chapter4  # noqa: E402


def all_systems():
    out = {k: f() for k, f in systems.CAUSALITY_SYSTEMS.items()}
    out["ch3"] = chapter3()
    s = chapter3(); s.keep_in_tree = ["m"]; out["ch3_keep_m"] = s
    s = chapter3(); s.keep_in_tree = ["J1"]; out["ch3_keep_J1"] = s
    out["ch4"] = chapter4()
    s = chapter4(); s.keep_in_tree = []; out["ch4_default_tree"] = s
    return out


SYSTEMS = all_systems()


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_causality_agrees_with_normal_tree(name):
    s = SYSTEMS[name]
    tree = s.normal_tree()
    c = causality(s)
    assert c.integral == tree.states
    assert c.derivative == tree.dependent
    assert len(c.integral) == s.state_model().order


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_declaration_order_scap_finds_a_valid_state_set(name):
    """Plain SCAP (A-type first, declaration order) finds as many integral
    storage elements as the tree has states, and the normal tree asked to
    realise that choice has exactly those states."""
    s = SYSTEMS[name]
    c = causality(s, prefer="declaration")
    tree = s.normal_tree()
    assert len(c.integral) == len(tree.states)
    assert len(c.derivative) == len(tree.dependent)
    et = {b: tree.etypes[b] for b in tree.etypes}
    in_tree = [b for b in c.integral if et[b] is EnergyType.A] + \
              [b for b in c.derivative if et[b] is EnergyType.T]
    in_links = [b for b in c.integral if et[b] is EnergyType.T] + \
               [b for b in c.derivative if et[b] is EnergyType.A]
    t2 = s.normal_tree(keep_in_tree=in_tree, keep_in_links=in_links)
    assert set(t2.states) == set(c.integral) and set(t2.dependent) == set(c.derivative)


def test_known_dependent_storage():
    assert causality(systems.capacitor_loop()).derivative == ("C3",)
    assert causality(systems.inductor_cutset()).derivative == ("L2",)
    assert causality(systems.gear_two_inertias()).derivative == ("J1",)
    c = causality(chapter3(), prefer=["m"])
    assert c.integral == ("L", "m") and c.derivative == ("J1", "J2")
    assert "derivative" in " ".join(c.log)


def test_analogy_motor_is_gyrator_piston_is_transformer():
    assert ROLE["translational"] == ROLE["rotational"] == "flow"
    assert ROLE["electrical"] == ROLE["fluid"] == ROLE["thermal"] == "effort"
    kinds = {e.name: e.kind for e in bond_graph(chapter4()).elements.values()
             if e.source is not None}
    assert kinds["motor"] == "GY"      # linear-graph transformer, electrical -> rotational
    assert kinds["gear"] == "TF"       # rotational -> rotational
    assert kinds["rack"] == "TF"       # translational -> rotational: both flow-across
    assert kinds["piston"] == "TF"     # linear-graph gyrator, translational -> fluid
    assert kinds["m_ac"] == kinds["m_ge"] == kinds["J1"] == kinds["L"] == "I"
    assert kinds["K"] == "C"           # a spring is a bond-graph C
    assert kinds["Vs"] == kinds["Ps"] == "Se" and kinds["Fc"] == "Se"  # force source = effort
    assert kinds["R"] == kinds["Rf"] == kinds["B3"] == "R"
    s = lg.System(); s.velocity_source("Us", "v"); s.damper("b", "v")
    s.gyrator("gy", ("a", "gnd_e"), ("b", "gnd_e"), "G"); s.capacitor("C", "a")
    s.resistor("Rb", "b")
    k = {e.name: e.kind for e in bond_graph(s).elements.values() if e.source}
    assert k["Us"] == "Sf" and k["gy"] == "GY"


def test_junction_structure():
    bg = bond_graph(systems.rlc_series())
    assert bg.counts() == {"1": 1, "C": 1, "I": 1, "R": 1, "Se": 1}
    bg = bond_graph(systems.rlc_parallel())
    assert bg.counts() == {"0": 1, "C": 1, "I": 1, "R": 1, "Sf": 1}
    bg = bond_graph(systems.two_masses())  # 1(v1) - 0(spring) - 1(v2)
    assert bg.counts() == {"0": 1, "1": 2, "C": 1, "I": 2, "R": 1, "Se": 1}


def test_causal_rules_hold():
    for s in (chapter4(), systems.capacitor_loop(), systems.piston_system()):
        bg = bond_graph(s)
        c = assign_causality(bg)
        assert set(c.effort_from) == {k for k, _, _ in bg.bonds}
        for n, e in bg.elements.items():
            mine = sum(c.effort_from[k] == n for _, _, k in bg.graph.edges(n, keys=True))
            deg = bg.graph.degree(n)
            if e.kind == "0":
                assert mine == deg - 1
            elif e.kind == "1":
                assert mine == 1
            elif e.kind == "Se":
                assert mine == 1
            elif e.kind == "Sf":
                assert mine == 0


def test_errors_and_drawing(tmp_path):
    s = lg.System(); s.current_source("I1", "a"); s.current_source("I2", "a", "b")
    s.resistor("R", "b")
    with pytest.raises(lg.LineargraphError):
        causality(s)
    with pytest.raises(lg.LineargraphError, match="no element named 'x'"):
        causality(systems.rlc_series(), prefer=["x"])
    with pytest.raises(TypeError):
        bond_graph(systems.rlc_series(), simplify=False)
    bg = bond_graph(chapter4())
    fig = draw_bond_graph(bg)
    texts = {t.get_text() for t in fig.axes[0].texts}
    assert {"GY:motor", "TF:piston", "C:K", "I:m_ge", "Se:Fc"} <= texts
    strokes = [l for l in fig.axes[0].lines if (l.get_gid() or "").startswith("stroke:")]
    assert len(strokes) == len(bg.bonds)
    fig.savefig(tmp_path / "bg.png", dpi=50)


def _random_system(rng):
    """A random system over four domains with motors, gears, racks, pistons, gyrators."""
    s = lg.System("random")
    doms = {"e": ("gnd_e", ["resistor", "capacitor", "inductor"]),
            "r": ("gnd_r", ["inertia", "rot_damper", "torsional_spring"]),
            "t": ("gnd_t", ["mass", "damper", "spring"]),
            "f": ("gnd_f", ["fluid_capacitance", "fluid_resistance", "fluid_inertance"])}
    grounded = ("inertia", "mass", "fluid_capacitance")
    nodes, n = {}, 0
    for d, (g, kinds) in doms.items():
        nodes[d] = [g] + [f"{d}{i}" for i in range(rng.randint(1, 3))]
        for a in nodes[d][1:]:
            for _ in range(rng.randint(1, 3)):
                kind = rng.choice(kinds)
                b = g if kind in grounded else rng.choice([x for x in nodes[d] if x != a])
                n += 1
                getattr(s, kind)(f"X{n}", a, b)
    srcs = {"e": ("voltage_source", "current_source"), "t": ("velocity_source", "force_source"),
            "r": ("angular_velocity_source", "torque_source"),
            "f": ("pressure_source", "flow_source")}
    for d in rng.sample(sorted(doms), rng.randint(1, 2)):
        n += 1
        getattr(s, rng.choice(srcs[d]))(f"S{n}", rng.choice(nodes[d][1:]))
    pairs = [("e", "r", "transformer"), ("r", "t", "transformer"), ("r", "r", "transformer"),
             ("t", "f", "piston"), ("e", "e", "gyrator")]
    for i, (d1, d2, kind) in enumerate(rng.sample(pairs, rng.randint(1, 3))):
        a, b = rng.choice(nodes[d1][1:]), rng.choice(nodes[d2][1:])
        if a == b:
            continue
        p1, p2 = (a, doms[d1][0]), (b, doms[d2][0])
        if kind == "piston":
            s.piston(f"P{i}", p1, p2, f"A{i}")
        else:
            getattr(s, kind)(f"T{i}", p1, p2, f"k{i}")
    return s


def test_random_systems_agree():
    """On random four-domain systems with motors, gears, racks, pistons and
    gyrators, SCAP and the normal tree pick the same states and the same
    dependent storage.  (This test found the normal tree's old D-before-T
    rule making an independent storage element dependent next to a gyrator;
    normal_tree.py now prefers fewest T-type tree branches first.)"""
    import random

    rng = random.Random(0)
    checked = 0
    for _ in range(70):
        s = _random_system(rng)
        try:
            tree = s.normal_tree()
        except lg.LineargraphError:
            continue  # not a valid system (dangling node, source loop ...)
        c = causality(s)
        assert (c.integral, c.derivative) == (tree.states, tree.dependent), s.elements
        assert len(causality(s, prefer="declaration").integral) == len(tree.states)
        checked += 1
    assert checked >= 25


def test_analogy_table():
    from lineargraph.teaching.bondgraph import analogy_table

    rows = {r[0]: r for r in analogy_table(chapter4()).rows}
    assert rows["motor"][2:5] == ("effort / flow", "transformer", "GY")
    assert rows["piston"][2:5] == ("flow / effort", "gyrator", "TF")
    assert rows["J1"][5] == rows["J2"][5] == "derivative"
    assert {n for n, r in rows.items() if r[5] == "integral"} == {"L", "m_ac", "K", "m_ge"}
