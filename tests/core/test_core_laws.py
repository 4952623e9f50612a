"""The law table (lineargraph.core.laws): every law's causal form for every
tree placement against the relation written by hand, the symbolic and
numeric paths reading the same laws, and a new law as a one-place change."""


import numpy as np
import pytest
import sympy as sp
from systems import free_mass, gear_two_inertias

import lineargraph as lg
from lineargraph.core import laws
from lineargraph.core.elements import KINDS, ElementKind, EnergyType
from lineargraph.core.formulation import causal_equations
from lineargraph.core.laws import Var
from lineargraph.core.reduction import dependency_blocks
from lineargraph.numeric.fastpath import numeric_state_space
from lineargraph.teaching.trace import derivation

p, N, G = sp.symbols("p N G")


def sym(var):
    """A readable symbol per variable: a_b, f_b, da_b, df_b."""
    return sp.Symbol(f"{var.which}_{var.branch}")


def rel(c):
    """(target, rhs, role, implicit) of a causal equation with readable symbols."""
    return sym(c.target), c.rhs(sym), c.role, c.implicit


a_b, f_b, da_b, df_b = sp.symbols("a_b f_b da_b df_b")
a1, a2, f1, f2 = sp.symbols("a_b1 a_b2 f_b1 f_b2")


# ---------------------------------------------------------------- one-ports
@pytest.mark.parametrize("law, in_tree, expected", [
    # capacitive f = p da/dt: in the tree a state, as a link dependent storage
    (laws.CAPACITIVE, True, (da_b, f_b / p, "state", False)),
    (laws.CAPACITIVE, False, (f_b, p * da_b, "dependent", False)),
    # inductive a = p df/dt: as a link a state, in the tree dependent storage
    (laws.INDUCTIVE, False, (df_b, a_b / p, "state", False)),
    (laws.INDUCTIVE, True, (a_b, p * df_b, "dependent", False)),
    # stiffness df/dt = p a
    (laws.STIFFNESS, False, (df_b, p * a_b, "state", False)),
    (laws.STIFFNESS, True, (a_b, df_b / p, "dependent", False)),
    # resistive a = p f and conductive f = p a: each gives its primary variable
    (laws.RESISTIVE, True, (a_b, p * f_b, "algebraic", False)),
    (laws.RESISTIVE, False, (f_b, a_b / p, "algebraic", False)),
    (laws.CONDUCTIVE, True, (a_b, f_b / p, "algebraic", False)),
    (laws.CONDUCTIVE, False, (f_b, p * a_b, "algebraic", False)),
], ids=lambda x: getattr(x, "name", str(x)))
def test_linear_one_port_causal_forms(law, in_tree, expected):
    (c,) = law.causal(("b",), (in_tree,), p)
    assert rel(c) == expected
    assert c.linear and len(c.terms) == 1


@pytest.mark.parametrize("law", [laws.CAPACITIVE, laws.INDUCTIVE, laws.STIFFNESS,
                                 laws.RESISTIVE, laws.CONDUCTIVE], ids=lambda l: l.name)
def test_numeric_coefficients_are_the_symbolic_ones_evaluated(law):
    for in_tree in (True, False):
        (cs,) = law.causal(("b",), (in_tree,), p)
        (cn,) = law.causal(("b",), (in_tree,), 4.0)
        assert cn.target == cs.target and cn.role == cs.role
        [(ks, vs)], [(kn, vn)] = cs.terms, cn.terms
        assert vs == vn and isinstance(kn, float) and kn == float(ks.subs(p, 4.0))


class _El:
    """Just what a nonlinear law reads of an element."""

    def __init__(self, which, expr):
        self.law = (which, sp.sympify(expr))


@pytest.mark.parametrize("which, in_tree, expected", [
    # f = g(a): explicit as a link, implicit 0 = f - g(a) for a in the tree
    ("through", False, (f_b, sp.Symbol("c") * a_b ** 3, "algebraic", False)),
    ("through", True, (a_b, f_b - sp.Symbol("c") * a_b ** 3, "algebraic", True)),
    # a = h(f): explicit in the tree, implicit 0 = a - h(f) for f as a link
    ("across", True, (a_b, sp.Symbol("c") * f_b ** 3, "algebraic", False)),
    ("across", False, (f_b, a_b - sp.Symbol("c") * f_b ** 3, "algebraic", True)),
])
def test_nonlinear_causal_forms(which, in_tree, expected):
    expr = "c*a**3" if which == "through" else "c*f**3"
    (c,) = laws.NONLINEAR.causal(("b",), (in_tree,), None, _El(which, expr), {"b": a_b},
                                 {"b": f_b})
    assert not c.linear
    assert rel(c) == expected


# ---------------------------------------------------------------- two-ports
@pytest.mark.parametrize("law, in_tree, expected", [
    # transformer a1 = N a2, f2 = -N f1; decided by port 1
    (laws.TRANSFORMER, (True, False), [(a1, N * a2), (f2, -N * f1)]),
    (laws.TRANSFORMER, (False, True), [(a2, a1 / N), (f1, -f2 / N)]),
    # gyrator a1 = G f2, a2 = -G f1: both ports in the tree or both links
    (laws.GYRATOR, (True, True), [(a1, G * f2), (a2, -G * f1)]),
    (laws.GYRATOR, (False, False), [(f2, a1 / G), (f1, -a2 / G)]),
], ids=["TF-port1-tree", "TF-port2-tree", "GY-tree", "GY-links"])
def test_two_port_causal_forms(law, in_tree, expected):
    par = N if law is laws.TRANSFORMER else G
    cs = law.causal(("b1", "b2"), in_tree, par)
    assert [(sym(c.target), c.rhs(sym)) for c in cs] == expected
    assert all(c.role == "algebraic" and c.linear for c in cs)


@pytest.mark.parametrize("law, placements", [
    (laws.TRANSFORMER, [(True, False), (False, True)]),
    (laws.GYRATOR, [(True, True), (False, False)]),
], ids=["transformer", "gyrator"])
def test_two_port_placements_satisfy_the_written_law(law, placements):
    par = N if law is laws.TRANSFORMER else G
    written = law.elemental(("b1", "b2"), par, None, sym)
    for placement in placements:
        solved = {sym(c.target): c.rhs(sym) for c in law.causal(("b1", "b2"), placement, par)}
        for eq in written:
            assert sp.simplify((eq.lhs - eq.rhs).subs(solved)) == 0, (placement, eq)
    # the power into a two-port is zero: a1 f1 + a2 f2 = 0 under its law
    solved = {sym(c.target): c.rhs(sym) for c in law.causal(("b1", "b2"), placements[0], par)}
    assert sp.expand((a1 * f1 + a2 * f2).subs(solved)) == 0


def test_written_elemental_equations():
    C, L, k, R, B = sp.symbols("C L k R B")
    assert laws.CAPACITIVE.elemental(("b",), C, None, sym) == (sp.Eq(da_b, f_b / C),)
    assert laws.INDUCTIVE.elemental(("b",), L, None, sym) == (sp.Eq(df_b, a_b / L),)
    assert laws.STIFFNESS.elemental(("b",), k, None, sym) == (sp.Eq(df_b, k * a_b),)
    assert laws.RESISTIVE.elemental(("b",), R, None, sym) == (sp.Eq(a_b, R * f_b),)
    assert laws.CONDUCTIVE.elemental(("b",), B, None, sym) == (sp.Eq(f_b, B * a_b),)
    assert laws.TRANSFORMER.elemental(("b1", "b2"), N, None, sym) == (
        sp.Eq(a1, N * a2), sp.Eq(f2, -N * f1))
    assert laws.GYRATOR.elemental(("b1", "b2"), G, None, sym) == (
        sp.Eq(a1, G * f2), sp.Eq(a2, -G * f1))


# ---------------------------------------------------------------- the table
def test_every_kind_points_to_its_law():
    expected = {
        "capacitor": laws.CAPACITIVE, "mass": laws.CAPACITIVE, "inertia": laws.CAPACITIVE,
        "fluid_capacitance": laws.CAPACITIVE, "thermal_capacitance": laws.CAPACITIVE,
        "inductor": laws.INDUCTIVE, "fluid_inertance": laws.INDUCTIVE,
        "spring": laws.STIFFNESS, "torsional_spring": laws.STIFFNESS,
        "resistor": laws.RESISTIVE, "fluid_resistance": laws.RESISTIVE,
        "thermal_resistance": laws.RESISTIVE, "damper": laws.CONDUCTIVE,
        "rot_damper": laws.CONDUCTIVE, "nonlinear": laws.NONLINEAR,
        # nonlinear storage: the energy variable is the state
        "nonlinear_A": laws.NONLINEAR_A, "nonlinear_T": laws.NONLINEAR_T,
        "transformer": laws.TRANSFORMER, "gyrator": laws.GYRATOR,
        # a piston of area A is a gyrator of modulus 1/A (mechanical port first)
        "piston": laws.GYRATOR,
    }
    sources = {"across_source": EnergyType.ACROSS_SOURCE,
               "through_source": EnergyType.THROUGH_SOURCE,
               # friction is a through source f = Fc (stick/slip only when simulated)
               "friction": EnergyType.THROUGH_SOURCE}
    assert sorted(KINDS) == sorted(set(expected) | set(sources))
    for name, kind in KINDS.items():
        if name in sources:
            assert kind.etype is sources[name] and kind.law is None, name
        else:
            assert not kind.etype.is_source and kind.law is expected[name], name
    assert KINDS["piston"].etype is EnergyType.GYRATOR
    assert KINDS["piston"].domains == ("translational", "fluid")
    assert KINDS["friction"].domains == ("translational", "rotational")


def _piston_causal(s):
    eqs = s.equations()
    return [(str(eqs.symbol(c.target)), c.rhs(eqs.symbol)) for n, c in eqs.causal if n == "pst"]


@pytest.mark.parametrize("placement", ["links", "tree"])
def test_piston_follows_the_gyrator_law_of_modulus_one_over_area(placement):
    A = sp.Symbol("A")
    s = lg.System("piston")
    s.force_source("F", "v")
    if placement == "links":  # a piston driving a mass into a fluid capacitance
        s.mass("m", "v")
        s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
        s.fluid_capacitance("Cf", "p")
    else:  # a spring and a fluid inertance leave both ports to the tree
        s.spring("k", "v")
        s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
        s.fluid_inertance("If", "p")
    el = s.elements["pst"]
    assert el.kind is KINDS["piston"] and el.area == A and el.param == 1 / A
    in_tree = tuple(b in s.normal_tree().tree for b in el.branches)
    assert in_tree == ((False, False) if placement == "links" else (True, True))
    U, F, Q, P = sp.symbols("U_pst_1 F_pst_1 Q_pst_2 P_pst_2")
    got = _piston_causal(s)
    if placement == "links":  # f2 = a1/G, f1 = -a2/G: Q = A U, F = -A P
        assert got == [("Q_pst_2", A * U), ("F_pst_1", -A * P)]
    else:  # a1 = G f2, a2 = -G f1: U = Q/A, P = -F/A
        assert got == [("U_pst_1", Q / A), ("P_pst_2", -F / A)]
    # exactly the gyrator's causal form with G = 1/A
    gy = laws.GYRATOR.causal(el.branches, in_tree, 1 / A)
    assert [str(c) for c in el.kind.law.causal(el.branches, in_tree, el.param)] == \
        [str(c) for c in gy]
    # the written elemental equations: U = Q/A and P = -F/A (that is, F = -A P)
    assert [str(e.eq) for e in s.equations().elemental if "pst" in str(e.eq)] == [
        "Eq(U_pst_1, Q_pst_2/A)", "Eq(P_pst_2, -F_pst_1/A)"]


def test_piston_drives_a_mass_into_a_fluid_capacitance():
    """Hand derivation: the fluid pushes the mass with A*P_Cf, and the mass
    moving at U_m draws A*U_m from the capacitance."""
    s = lg.System("piston")
    s.force_source("F", "v"); s.mass("m", "v")
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.fluid_capacitance("Cf", "p")
    m = s.state_model()
    Fs, M, A, Cf, U, P = sp.symbols("F m A Cf U_m P_Cf")
    assert m.states == (U, P)
    assert [sp.simplify(f - g) for f, g in zip(m.rhs, ((Fs + A * P) / M, -A * U / Cf))] == [0, 0]
    # the numeric path reads the same law with the area's value
    s.set_values({"m": 2.0, "A": 0.5, "Cf": 4.0})
    ss = numeric_state_space(s)
    assert np.allclose(ss.A, [[0.0, 0.25], [-0.125, 0.0]]) and np.allclose(ss.B, [[0.5], [0.0]])


def test_equation_set_carries_the_causal_equations():
    s = gear_two_inertias(rotor_damper=False)
    eqs = s.equations()
    got = [(name, str(eqs.symbol(c.target)), sp.sstr(c.rhs(eqs.symbol)), c.role)
           for name, c in eqs.causal]
    # J1 is dependent storage: the gear's port 1 is in the tree, J2 the state
    assert got == [
        ("J1", "T_J1", "J1*dOmega_J1/dt", "dependent"),
        ("gear", "Omega_gear_1", "Omega_gear_2*n", "algebraic"),
        ("gear", "T_gear_2", "-T_gear_1*n", "algebraic"),
        ("J2", "dOmega_J2/dt", "T_J2/J2", "state"),
        ("B2", "T_B2", "B2*Omega_B2", "algebraic"),
    ]
    assert eqs.tree is s.normal_tree()
    assert eqs.secondary[sp.Symbol("Omega_J1")] == sp.Symbol("Omega_gear_1")
    # the state model is the elimination of exactly this equation set
    m = lg.state_model(s, equation_set=eqs)
    n, J1, J2, B2 = sp.symbols("n J1 J2 B2")
    assert sp.simplify(m.rhs[0] - (sp.Symbol("Ts") * n - B2 * sp.Symbol("Omega_J2"))
                       / (J2 + n ** 2 * J1)) == 0


# ------------------------------------------------- symbolic and numeric paths
def _model_systems():
    out = {name: lg.load_model(name) for name in lg.builtin_models()}
    s = lg.System("gyrator")
    s.current_source("Is", "a", value=1.0); s.capacitor("C1", "a", value=0.5)
    s.gyrator("g", ("a", "gnd_e"), ("c", "gnd_e"), "G", value=2.0)
    s.inductor("L", "c", value=0.3); s.resistor("R", "c", value=4.0)
    out["gyrator"] = s
    return out


@pytest.mark.parametrize("name", sorted(_model_systems()))
def test_symbolic_and_numeric_paths_agree(name):
    s = _model_systems()[name]
    m = s.state_model()
    assert m.is_linear
    outs = [str(k) for k in m.observed if not str(k).endswith("/dt")]  # every branch variable
    ss = numeric_state_space(s, outputs=outs, sparse=False)
    assert ss.states == tuple(x.name for x in m.states)
    assert ss.inputs == tuple(u.name for u in m.inputs)
    vals = {sp.Symbol(k): v for k, v in m.numeric_values().items()}
    mo = m.with_outputs(outs)
    for sym_M, num_M in ((mo.A, ss.A), (mo.B, ss.B), (mo.C, ss.C), (mo.D, ss.D)):
        ref = np.array(sym_M.xreplace(vals), dtype=float).reshape(num_M.shape)
        assert np.allclose(num_M, ref, rtol=1e-9, atol=1e-12 * max(1.0, np.abs(ref).max()))


# ---------------------------------------------- shared ordering and errors
def test_dependency_blocks_order_and_coupling():
    blocks = dependency_blocks({"r": ["q"], "q": ["q"], "y": ["x", "z"], "z": ["y"], "x": []})
    order = [b for block, _ in blocks for b in block]
    assert order.index("q") < order.index("r") and order.index("x") < order.index("y")
    assert {tuple(b): c for b, c in blocks} == {
        ("q",): True, ("r",): False, ("y", "z"): True, ("x",): False}


def _both(s, **kw):
    msgs = []
    for derive in (lambda: s.state_model(**kw), lambda: numeric_state_space(s, **kw)):
        with pytest.raises(lg.ModelError) as exc:
            derive()
        msgs.append(str(exc.value))
    assert msgs[0] == msgs[1]
    return msgs[0]


def test_input_derivative_error_is_the_same_in_both_paths():
    s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
    s.capacitor("C1", "a", "b", value=1.0); s.capacitor("C2", "b", value=2.0)
    assert _both(s) == (
        "the state equation of V_C1 needs the derivative of input Vs: a dependent storage "
        "element (C2) is driven directly by source Vs; add a series resistance or make it an "
        "independent storage")


def test_higher_index_error_is_the_same_in_both_paths():
    s = lg.System(); s.voltage_source("Vs", "a", value=1.0); s.resistor("R", "a", "b", value=1.0)
    s.capacitor("C1", "b", value=1.0); s.inductor("L", "b", "c", value=1.0)
    s.capacitor("C2", "c", value=1.0)
    assert _both(s, keep_in_tree=["L"]) == (
        "dependent storage element 'L': its energy variable depends on another storage "
        "element's derivative (higher-index model); add a small dissipative element to "
        "decouple them")


def test_singular_loop_error_is_the_same_in_both_paths():
    s = lg.System()
    s.voltage_source("Vs", "a", value=1.0); s.resistor("R", "a", "b", value=1.0)
    s.transformer("T1", ("b", "gnd_e"), ("c", "gnd_e"), 1)
    s.transformer("T2", ("c", "gnd_e"), ("b", "gnd_e"), 1)
    s.capacitor("C", "c", value=1.0)
    assert _both(s) == ("algebraic loop among T1, T2: the equations are singular (the elements "
                        "over- or under-determine each other's variables)")


# ------------------------------------------------ a new law in one place
class DoubledResistive(laws.Law):
    """Test-only law ``a = 2 p f`` (two equal resistors in series)."""

    name = "doubled resistive"

    def causal(self, branches, in_tree, p, element=None, across=None, through=None):
        (b,), (tb,) = branches, in_tree
        if tb:
            return (laws.CausalEquation(Var("a", b), ((2 * p, Var("f", b)),)),)
        return (laws.CausalEquation(Var("f", b), ((1 / (2 * p), Var("a", b)),)),)

    def elemental(self, branches, p, element, value):
        (b,) = branches
        return (sp.Eq(value(Var("a", b)), 2 * p * value(Var("f", b)), evaluate=False),)


@pytest.fixture
def doubled_kind(monkeypatch):
    kind = ElementKind("doubled_resistor", "electrical", EnergyType.D, False, "ohm",
                       "two resistors R in series: V = 2 R i", DoubledResistive())
    monkeypatch.setitem(KINDS, "doubled_resistor", kind)
    return kind


def test_a_new_law_flows_through_every_stage(doubled_kind):
    s = lg.System("RC with a doubled resistor")
    s.voltage_source("Vs", "a"); s.add("doubled_resistor", "X", "a", "b", 5.0)
    s.capacitor("C", "b", value=0.1)
    X, C, V, Vs = sp.symbols("X C V_C Vs")
    # equations: the law as written
    assert [str(e.eq) for e in s.equations().elemental] == ["Eq(V_X, 2*X*i_X)",
                                                            "Eq(dV_C/dt, i_C/C)"]
    # state model: dV_C/dt = (Vs - V_C) / (2 X C)
    m = s.state_model()
    assert sp.simplify(m.rhs[0] - (Vs - V) / (2 * X * C)) == 0
    # numeric fast path, with numbers for the law's coefficients
    ss = numeric_state_space(s)
    assert np.allclose(ss.A, [[-1.0]]) and np.allclose(ss.B, [[1.0]])
    # derivation: the law's causal form is the substitution step
    d = derivation(s, "V_C")
    assert "elemental equation of X: i_X = V_X/(2*X)" in [st.reason for st in d.steps]
    assert d.final.rhs == m.rhs[0]


def test_nonlinear_law_reaches_the_fast_path_as_a_named_error():
    s = free_mass(m=1.0)
    s.nonlinear("drag", "v", domain="translational", through="c*a**3", values={"c": 1.0})
    with pytest.raises(lg.ModelError, match="element 'drag' is nonlinear"):
        numeric_state_space(s)
    v = s.variables()
    [c] = [c for n, c in causal_equations(s, s.normal_tree(), v.across, v.through) if n == "drag"]
    # the drag is a link: its law gives its through variable explicitly
    assert not c.implicit and c.target == Var("f", "drag")
    assert c.rhs(lambda var: v.across[var.branch] if var.which == "a" else v.through[var.branch]) \
        == sp.Symbol("c") * sp.Symbol("U_drag") ** 3
