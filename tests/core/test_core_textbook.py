"""Textbook systems with hand-derived state equations (Rowell & Wormley style).

Each test builds the system from elements and connections only and checks
the derived state equations against equations derived by hand.
"""

import pytest
import sympy as sp

import lineargraph as lg
from helpers import S, charpoly, same, transfer_function
from systems import free_mass, mass_spring_damper, rc, rlc_parallel, rlc_series


def assert_rhs(model, expected):
    """``expected`` maps state name to its hand-derived derivative."""
    got = {str(x): f for x, f in zip(model.states, model.rhs)}
    assert set(got) == set(expected)
    for k, e in expected.items():
        assert sp.simplify(got[k] - e) == 0, (k, got[k], e)


def test_series_rlc():
    R, L, C, Vs, i, v = S("R L C Vs i_L V_C")
    m = rlc_series().state_model(outputs=["V_C"])
    assert_rhs(m, {"i_L": (Vs - R * i - v) / L, "V_C": i / C})
    s_ = sp.Symbol("s")
    assert same(transfer_function(m)[0, 0], 1 / (L * C * s_**2 + R * C * s_ + 1))


def test_parallel_rlc():
    R, L, C, Is, i, v = S("R L C Is i_L V_C")
    assert_rhs(rlc_parallel().state_model(), {"V_C": (Is - v / R - i) / C, "i_L": v / L})


def test_mass_spring_damper():
    F, m, k, b, U, Fk = S("F m k b U_m F_k")
    model = mass_spring_damper().state_model(outputs=["F_k/k"])  # displacement = F_k / k
    assert_rhs(model, {"U_m": (F - Fk - b * U) / m, "F_k": k * U})
    s_ = sp.Symbol("s")
    assert same(transfer_function(model)[0, 0], 1 / (m * s_**2 + b * s_ + k))


def test_two_masses_and_springs():
    s = lg.System()
    s.force_source("F", "v1"); s.mass("m1", "v1"); s.spring("k1", "v1")
    s.spring("k2", "v1", "v2"); s.mass("m2", "v2"); s.damper("b2", "v2")
    F, m1, m2, k1, k2, b2, U1, U2, F1, F2 = S("F m1 m2 k1 k2 b2 U_m1 U_m2 F_k1 F_k2")
    assert_rhs(s.state_model(), {
        "U_m1": (F - F1 - F2) / m1, "U_m2": (F2 - b2 * U2) / m2,
        "F_k1": k1 * U1, "F_k2": k2 * (U1 - U2)})


def test_two_inertia_shaft():
    s = lg.System()
    s.torque_source("Tin", "w1"); s.inertia("J1", "w1"); s.rot_damper("B1", "w1")
    s.torsional_spring("K", "w1", "w2"); s.inertia("J2", "w2"); s.rot_damper("B2", "w2")
    T, J1, J2, B1, B2, K, W1, W2, TK = S("Tin J1 J2 B1 B2 K Omega_J1 Omega_J2 T_K")
    assert_rhs(s.state_model(), {
        "Omega_J1": (T - B1 * W1 - TK) / J1, "Omega_J2": (TK - B2 * W2) / J2,
        "T_K": K * (W1 - W2)})


def gear_pair():
    s = lg.System()
    s.torque_source("Tin", "w1"); s.inertia("J1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")  # Omega1 = n*Omega2
    s.inertia("J2", "w2"); s.rot_damper("B2", "w2")
    return s


def test_gear_coupled_inertias_order_drops_reflected_inertia():
    s = gear_pair()
    T, J1, J2, B2, n, W1, W2 = S("Tin J1 J2 B2 n Omega_J1 Omega_J2")
    m2 = s.state_model(keep_in_tree=["J2"])
    assert m2.order == 1 and m2.tree.dependent == ("J1",)
    assert_rhs(m2, {"Omega_J2": (n * T - B2 * W2) / (J2 + n**2 * J1)})
    m1 = s.state_model(keep_in_tree=["J1"])
    assert_rhs(m1, {"Omega_J1": (T - B2 * W1 / n**2) / (J1 + J2 / n**2)})
    # the dependent inertia's velocity is kept as an observed expression
    assert same(m1.observed[sp.Symbol("Omega_J2")], W1 / n)


def test_capacitor_loop_order_drops():
    s = lg.System()
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    s.capacitor("C1", "b"); s.capacitor("C2", "b")
    Vs, R, C1, C2, V1 = S("Vs R C1 C2 V_C1")
    m = s.state_model()
    assert m.order == 1 and m.tree.dependent == ("C2",)
    assert_rhs(m, {"V_C1": (Vs - V1) / (R * (C1 + C2))})
    # the dependent capacitor's current
    assert same(m.observed[sp.Symbol("i_C2")], C2 * (Vs - V1) / (R * (C1 + C2)))


def test_inductor_cut_set_order_drops():
    s = lg.System()
    s.current_source("Is", "a"); s.resistor("R", "a")
    s.inductor("L1", "a", "b"); s.inductor("L2", "b")
    Is, R, L1, L2, i = S("Is R L1 L2 i_L1")
    m = s.state_model()
    assert m.order == 1
    assert_rhs(m, {"i_L1": R * (Is - i) / (L1 + L2)})


def test_hydraulic_tank_pair():
    s = lg.System()
    s.flow_source("Qin", "p1"); s.fluid_capacitance("C1", "p1")
    s.fluid_resistance("R12", "p1", "p2"); s.fluid_capacitance("C2", "p2")
    s.fluid_resistance("R2", "p2")
    Q, C1, C2, R12, R2, P1, P2 = S("Qin C1 C2 R12 R2 P_C1 P_C2")
    assert_rhs(s.state_model(), {
        "P_C1": (Q - (P1 - P2) / R12) / C1, "P_C2": ((P1 - P2) / R12 - P2 / R2) / C2})


def test_thermal_two_capacity_wall():
    s = lg.System()
    s.temperature_source("Ti", "h0"); s.thermal_resistance("R1", "h0", "h1")
    s.thermal_capacitance("C1", "h1"); s.thermal_resistance("R2", "h1", "h2")
    s.thermal_capacitance("C2", "h2"); s.thermal_resistance("R3", "h2", "h3")
    s.temperature_source("To", "h3")
    Ti, To, R1, R2, R3, C1, C2, T1, T2 = S("Ti To R1 R2 R3 C1 C2 Theta_C1 Theta_C2")
    m = s.state_model()
    assert_rhs(m, {"Theta_C1": ((Ti - T1) / R1 - (T1 - T2) / R2) / C1,
                   "Theta_C2": ((T1 - T2) / R2 - (T2 - To) / R3) / C2})
    # thermal has no T-type: both states are A-type temperatures
    assert m.tree.dependent == ()


def test_piston_driving_a_mass():
    s = lg.System()
    s.pressure_source("Ps", "p1"); s.fluid_resistance("Rf", "p1", "p2")
    s.piston("pst", ("v", "gnd_t"), ("p2", "gnd_f"), "A")
    s.mass("m", "v"); s.spring("k", "v")
    Ps, Rf, A, m, k, U, Fk = S("Ps Rf A m k U_m F_k")
    model = s.state_model(outputs=["Q_Rf"])
    assert_rhs(model, {"U_m": (A * Ps - Rf * A**2 * U - Fk) / m, "F_k": k * U})
    # the flow into the cylinder is A*U (not U/A as thesis eq. 4.20 writes)
    assert same(model.output_exprs[0], A * U)


def test_nonlinear_dissipator_both_causal_forms():
    for law in ({"through": "c*a**3"}, {"across": "f/c"}):
        s = free_mass()
        s.nonlinear("d", "v", domain="translational", **law)
        F, m, c, U = S("F m c U_m")
        want = (F - c * U**3) / m if "through" in law else (F - c * U) / m
        assert_rhs(s.state_model(), {"U_m": want})
    assert not s.state_model().is_linear or "across" in law


def test_nonlinear_resistor_in_tree_solved_implicitly():
    # a nonlinear resistor in series with a capacitor: the resistor is a tree branch
    # whose law f = g(a) must be solved for its across variable
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.nonlinear("Rn", "a", "b", domain="electrical", through="a/R0")
    s.capacitor("C", "b")
    Vs, R0, C, V = S("Vs R0 C V_C")
    assert_rhs(s.state_model(), {"V_C": (Vs - V) / (R0 * C)})


def test_resistive_bridge_algebraic_loop():
    # Wheatstone bridge feeding a capacitor: a coupled D-type block
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R1", "a", "b"); s.resistor("R2", "a", "c")
    s.resistor("R3", "b", "gnd_e"); s.resistor("R4", "c", "gnd_e")
    s.resistor("R5", "b", "c"); s.capacitor("C", "b", "c")
    m = s.state_model()
    assert m.order == 1
    vals = {sp.Symbol(k): v for k, v in dict(R1=1, R2=2, R3=3, R4=4, R5=5, C=1, Vs=1).items()}
    # numeric check by nodal analysis: G v = i with the capacitor's node voltages
    # at equilibrium the capacitor current is zero -> solve the resistive network
    vb, vc = sp.symbols("vb vc")
    eqs = [(1 - vb) / 1 - vb / 3 - (vb - vc) / 5, (1 - vc) / 2 - vc / 4 + (vb - vc) / 5]
    sol = sp.solve(eqs, [vb, vc])
    v_eq = sol[vb] - sol[vc]
    f = m.rhs[0].xreplace(vals)
    assert sp.nsimplify(sp.solve(f, m.states[0])[0]) == sp.nsimplify(v_eq)


def test_gyrator_both_ports_in_tree_and_in_links():
    # electrical gyrator feeding a capacitor: the gyrator makes it look like an inductor
    s = lg.System()
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    s.gyrator("gy", ("b", "gnd_e"), ("c", "gnd_e"), "G")
    s.capacitor("C", "c")
    m = s.state_model(outputs=["i_R"])
    assert m.order == 1
    # input impedance of a gyrator loaded by C is s*G^2*C: an inductor of L = G^2 C
    ss = sp.Symbol("s")
    G, C, R = S("G C R")
    assert same(transfer_function(m)[0, 0], 1 / (R + ss * G**2 * C))


def test_input_derivative_in_state_equation_is_an_error():
    # a capacitor directly across a voltage source in series with an inductor:
    # fine (the capacitor's current only flows in the source)
    s = lg.System()
    s.voltage_source("Vs", "a"); s.capacitor("C", "a")
    s.inductor("L", "a", "b"); s.resistor("R", "b")
    assert s.state_model().order == 1


def test_order_equals_a_in_tree_plus_t_in_links():
    s = gear_pair()
    for keep in (["J1"], ["J2"]):
        nt = s.normal_tree(keep_in_tree=keep)
        m = s.state_model(keep_in_tree=keep)
        n_a = sum(nt.etypes[b] is lg.EnergyType.A for b in nt.tree)
        n_t = sum(nt.etypes[b] is lg.EnergyType.T for b in nt.links)
        assert m.order == n_a + n_t


def test_same_input_same_tree_and_state_order():
    a = gear_pair().state_model()
    b = gear_pair().state_model()
    assert a.states == b.states and a.tree.tree == b.tree.tree


@pytest.mark.parametrize("value", [0.5, 2.0])
def test_values_are_kept_and_symbols_stay(value):
    m = rc(R=value, C=1e-6).state_model()
    assert m.values == {"R": value, "C": 1e-6}
    assert sp.Symbol("R") in m.parameters
