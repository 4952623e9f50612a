"""The errata of the thesis (models/README.md, "Errata"): each test pins the
correct form by computing it with the package, and where it can, shows that
the thesis' printed form differs.  Test ``test_eNN_*`` is erratum NN."""

import importlib
import math
import sys

import networkx as nx
import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from helpers import S, model_path, same
from lineargraph.sim import choose_method
from lineargraph.units import check, to_si, variable_unit

sys.path.insert(0, model_path(""))
ch3 = importlib.import_module("dc_motor_rack_pinion")
ch4 = importlib.import_module("eversion_robot")
ch6 = importlib.import_module("eversion_velocity_control")

R, L, Kt, n, rho, J1, J2, B1, B2, m, B, Vs = S("R L Kt n rho J1 J2 B1 B2 m B Vs")
m_ac, K, m_ge, B3, A, Rf, Ps, Fc = S("m_ac K m_ge B3 A Rf Ps Fc")
DEN3 = rho**2 * m + n**2 * J1 + J2
DEN4 = rho**2 * m_ac + n**2 * J1 + J2


def numeric(model, matrix):
    """A sympy matrix of ``model`` with its values substituted, as floats."""
    return np.array(matrix.subs({sp.Symbol(k): v for k, v in model.values.items()}), dtype=float)


def steady_state(model, inputs):
    """x with A x + B u = 0 (the model's linear equilibrium), by name."""
    u = np.array([inputs[str(x)] for x in model.inputs])
    x = np.linalg.solve(numeric(model, model.A), -numeric(model, model.B) @ u)
    return dict(zip((str(s) for s in model.states), x))


@pytest.fixture(scope="module")
def motor():
    return lg.load_model(model_path("dc_motor_rack_pinion.py")).state_model(outputs=["U_m"])


@pytest.fixture(scope="module")
def robot():
    return lg.load_model(model_path("eversion_robot.py")).state_model()


@pytest.fixture(scope="module")
def robot_run():
    return lg.simulate(ch4.build("thesis"), 5.0)


@pytest.fixture(scope="module")
def loop_run():
    return lg.simulate(ch6.thesis_loop(), 1.0)


# ----------------------------------------------------------- the method (ch. 3)
def test_e01_thermal_across_is_temperature_through_is_heat_flow():
    # section 3.2.1 lists temperature difference as a through and heat flow as an across variable
    assert variable_unit("thermal", "across") == "K"
    assert variable_unit("thermal", "through") == "W"
    assert (variable_unit("translational", "across"), variable_unit("translational", "through")) \
        == ("m/s", "N")


@pytest.mark.parametrize("build, N_d, n_tree, n_links", [
    (lambda: ch3.build(), 3, 6, 9), (lambda: ch4.build(), 4, 9, 13)])
def test_e02_tree_and_link_counts_with_several_graphs(build, N_d, n_tree, n_links):
    s = build()
    c = s.variables().counts
    # N_d is the number of separate graphs of the system
    assert nx.number_weakly_connected_components(s.graph) == c.N_d == N_d
    tree = s.normal_tree()
    # eq. 3.8 B_T = N - 1 holds for one graph only; with N_d graphs B_T = N - N_d
    assert c.n_tree == len(tree.tree) == c.N - c.N_d == n_tree != c.N - 1
    # eq. 3.9 "B_L = B - B_T = B_N + 1": B_L = B - N + N_d
    assert c.n_links == len(tree.links) == c.B - c.N + c.N_d == n_links
    assert c.n_continuity == c.N - c.N_d - c.S_A and c.n_compatibility == c.B - c.N + c.N_d - c.S_T


def test_e03_N_d_counts_separate_graphs_not_energy_domains():
    # two shafts of one domain, each with its own reference node, joined by a gear
    g = lg.System("two shafts")
    g.ground("g1", "rotational")
    g.ground("g2", "rotational")
    g.torque_source("Ts", "w1", "g1")
    g.inertia("J1", "w1", "g1")
    g.transformer("gear", ("w1", "g1"), ("w2", "g2"), "n")
    g.inertia("J2", "w2", "g2")
    g.rot_damper("B2", "w2", "g2")
    c = g.variables().counts
    assert (c.domains, c.N_d) == (1, 2)
    assert c.n_tree == c.N - 2 and c.n_continuity == c.N - 2 - c.S_A


def test_e04_order_is_the_number_of_independent_storage_elements(motor):
    s = ch3.build()
    tree = s.normal_tree()
    storage = [e for e in ("L", "J1", "J2", "m") if e in s.elements]
    assert len(storage) == 4 and motor.order == 2
    # the states: the T-type L in the links, the A-type m in the tree; J1, J2 are dependent
    assert "L" in tree.links and "m" in tree.tree
    assert sorted(tree.dependent) == ["J1", "J2"]
    assert motor.state_branches == ("L", "m")


def test_e05_output_equation_is_y_not_its_derivative(motor):
    # eq. 3.11 writes dy/dt = C x + D u; eq. 3.85 has y = C x + D u
    assert motor.C == sp.Matrix([[0, 1]]) and motor.D == sp.Matrix([[0]])
    assert motor.outputs == (S("U_m"),)


def test_e06_e07_a22_keeps_the_rack_damper_and_its_minus_sign(motor):
    a22 = motor.A[1, 1]
    assert same(a22, -(n**2 * B1 + B2 + rho**2 * B) / DEN3)
    # the intermediate line of eq. 3.82 drops B*U_m; eq. 3.92 drops the minus sign
    assert not same(a22, -(n**2 * B1 + B2) / DEN3)
    assert not same(a22, (n**2 * B1 + B2 + rho**2 * B) / DEN3)
    assert numeric(motor, motor.A)[1, 1] < 0


def test_e08_e09_motor_m_precedence_and_swapped_labels(motor):
    assert same(motor.A[0, 1], -n * Kt / (rho * L))
    assert not same(motor.A[0, 1], -n * Kt * L / rho)  # motor.m: n*Kt/radius*L
    x = steady_state(motor, {"Vs": 12.0})
    v = ch3.THESIS
    Dt = v["B"] * v["rho"] ** 2 + v["B1"] * v["n"] ** 2 + v["B2"]  # damping reflected to the pinion
    i_hand = 12.0 * Dt / (v["R"] * Dt + (v["Kt"] * v["n"]) ** 2)
    U_hand = v["rho"] * v["Kt"] * v["n"] * 12.0 / (v["R"] * Dt + (v["Kt"] * v["n"]) ** 2)
    assert x["i_L"] == pytest.approx(i_hand, rel=1e-12) == pytest.approx(148.76, abs=0.01)
    assert x["U_m"] == pytest.approx(U_hand, rel=1e-12) == pytest.approx(1.0139, abs=1e-4)
    # fig. 3.16's "1 A" is U_m in m/s, fig. 3.17's "150 m/s" is i_L in A; with motor.m's a12
    # the back-EMF (n*Kt*L/rho = 3.6e-8 V per m/s) vanishes and i_L -> Vs/R
    A_code = numeric(motor, motor.A)
    A_code[0, 1] = -v["n"] * v["Kt"] / v["rho"] * v["L"]
    x_code = np.linalg.solve(A_code, -numeric(motor, motor.B)[:, 0] * 12.0)
    assert x_code[0] == pytest.approx(12.0 / v["R"], rel=1e-6)


def test_e10_no_load_speed_in_rad_per_s():
    w_nl = to_si("8130 rpm", expected="rad/s")
    assert w_nl == pytest.approx(8130 * 2 * math.pi / 60)
    assert ch3.CORRECTED["B1"] == pytest.approx(0.32 / w_nl * 13.7e-3)
    assert ch3.THESIS["B1"] == pytest.approx(ch3.CORRECTED["B1"] / 3600)  # 8130*2*pi*60


def test_e11_chapter3_runs_the_motor_near_stall(motor):
    v = ch3.THESIS
    x = steady_state(motor, {"Vs": 12.0})
    assert x["i_L"] > 0.97 * 12.0 / v["R"]  # the stall current Vs/R = 152 A
    assert x["i_L"] > 20 * 6.0  # the nominal (max. continuous) current is 6 A
    # the rack mass (200*10^(-2) = 2 kg) does not enter the steady state
    y = steady_state(ch3.build({**v, "m": 0.2}).state_model(), {"Vs": 12.0})
    assert y["i_L"] == pytest.approx(x["i_L"], rel=1e-12)


def test_e12_mechanical_time_constant_confirms_J1_in_kg_m2():
    v = ch3.THESIS
    # the data sheet's 4.21 ms (tconstant, unused by motor.m) is R*J1/Kt^2 with J1 = 9.95e-6
    assert v["R"] * v["J1"] / v["Kt"] ** 2 == pytest.approx(4.21e-3, rel=0.01)
    assert to_si("99.5 g*cm^2", expected="kg*m^2") == pytest.approx(v["J1"])


def test_e13_listings_values_are_the_powers_of_ten():
    # parameters.m of chapter 4 prints 10−6, 2*10−3 ... with a typographic minus (and B3 with an
    # unbalanced parenthesis); chapter 6's parameters.m writes 10^(-6): the values are those
    v = ch4.THESIS
    assert (v["L"], v["rho"], v["m_ge"], v["m_ac"]) == (0.128e-3, 2e-3, 1e-4, 4e-4)
    assert v["B3"] == pytest.approx(320e-3 / ((8130 * 2 * math.pi) / 60))
    assert {k: x for k, x in ch6.CHAPTER6.items() if k != "n"} == {k: x for k, x in v.items()
                                                                    if k != "n"}


# ------------------------------------------------------------------ chapter 4
def test_e14_U7_is_the_growing_elements_velocity(robot):
    # the variables table of section 4.2.3 calls U_7 the velocity of the active channel
    assert robot.observed[S("U_piston_1")] == S("U_m_ge")
    assert robot.observed[S("U_piston_1")] != S("U_m_ac")


def test_e15_derived_state_order_is_the_list_of_section_423(robot):
    assert [str(x) for x in robot.states] == ["i_L", "U_m_ac", "F_K", "U_m_ge"]
    assert [str(x) for x in robot.states] != ["i_L", "F_K", "U_m_ac", "U_m_ge"]  # eq. 4.94


def test_e16_B3_is_a_translational_damper():
    # eqs. 4.16 and 4.69 write F_B3 = B3*Omega_B3
    el = ch4.build().elements["B3"]
    assert el.kind.domain == "translational" and el.kind.param_unit == "N*s/m"


def test_e17_piston_flow_is_A_times_U(robot):
    # eq. 4.20 Q_8 = U_7/A: 1/(m*s), not m^3/s; the piston gives Q = A*U, P = F/A
    assert same(robot.observed[S("Q_piston_2")], A * S("U_m_ge"))
    assert check(ch4.build("corrected"), units={"A": "m^2"}).elements() == []
    s = lg.System("Q = U/A")
    s.force_source("F", "v")
    s.mass("m", "v")
    s.gyrator("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")  # modulus A: Q = U/A
    s.fluid_resistance("Rf", "p")
    assert check(s, units={"A": "m^2"}).elements() == ["pst"]


def test_e18_growing_element_damping_is_B3_plus_Rf_A2(robot):
    assert same(robot.A[3, 3], -(B3 + A**2 * Rf) / m_ge)
    v = ch4.THESIS
    b = -numeric(robot, robot.A)[3, 3] * v["m_ge"]
    assert b == pytest.approx(v["B3"] + v["Rf"] * v["A"] ** 2, rel=1e-12)
    assert b == pytest.approx(5.559e-3, rel=1e-3)
    # eq. 4.89's (B3 + 1), and (B3 + Rf) that its own eq. 4.84 would give, are both wrong
    assert abs(b - (v["B3"] + 1)) > 0.99 and abs(b - (v["B3"] + v["Rf"])) > 2e5


def test_e19_e20_e21_input_columns(robot):
    col = {str(u): k for k, u in enumerate(robot.inputs)}
    Bm = robot.B
    assert same(Bm[3, col["Fc"]], -1 / m_ge)  # eq. 4.82 has +F_C
    assert same(Bm[3, col["Ps"]], A / m_ge)  # eq. 4.89 line 3 drops the A of F_7 = (P_Rf - P_s)*A
    assert same(Bm[0, col["Vs"]], 1 / L)
    assert len(robot.inputs) == 3  # eqs. 4.96-4.99 merge -F_c + P_s*A into one input "u"


def test_e22_matrix_495_row_3(robot):
    assert same(robot.A[1, 0], rho * n * Kt / DEN4)  # a31 is right
    assert same(robot.A[1, 2], -rho**2 / DEN4)
    assert not same(robot.A[1, 2], -1 / rho**2)
    assert same(robot.A[1, 1], -(B1 * n**2 + B2) / DEN4)
    assert not same(robot.A[1, 1], -B1 * n**2 + B2)


def test_e23_dydt3_precedence_changes_only_the_transient(robot):
    v = ch4.THESIS
    a31 = numeric(robot, robot.A)[1, 0]
    d = v["rho"] ** 2 * v["m_ac"] + v["J1"] * v["n"] ** 2 + v["J2"]
    assert a31 == pytest.approx(v["rho"] * v["n"] * v["Kt"] / d, rel=1e-12)
    code_ch4 = v["rho"] * v["n"] * v["Kt"] / v["m_ac"] * (v["rho"] ** 2 + v["J1"] * v["n"] ** 2
                                                           + v["J2"])
    assert code_ch4 / a31 == pytest.approx(0.1522, rel=1e-3)  # /m_ac*(rd^2+J1*n^2+J2)
    # the steady state does not depend on the inertias
    u = {"Vs": 5.0, "Fc": v["Fc"], "Ps": v["Ps"]}
    x = steady_state(robot, u)
    y = steady_state(ch4.build({**v, "J1": 1.0, "J2": 1.0}).state_model(), u)
    assert all(y[k] == pytest.approx(x[k], rel=1e-9) for k in x)


def test_e24_e25_e30_breakaway_at_the_static_limit_friction_opposes_velocity(robot_run):
    r = robot_run
    v = ch4.THESIS
    net = v["A"] * v["Ps"] + r["F_K"]  # ForceE of whole_system.m
    breaks = [t for t, lab in r.events if "breaks away" in lab]
    assert len(breaks) >= 5
    for t in breaks:  # eqs. 4.104-4.105 ("F_ext > F_c"): it breaks away at Fs = 12.999, not Fc
        assert np.interp(t, r.t, net) == pytest.approx(ch4.FR_STATIC, abs=1e-6)
    # sticking: velocity exactly 0 while |ForceE| <= Fs; it never slides backwards
    stuck = (r["U_m_ge"] == 0.0) & (r.t > 0)  # at t = 0 it starts to slide at once (net 21 N)
    assert stuck.sum() > 10
    assert np.all(np.abs(net[stuck]) <= ch4.FR_STATIC + 1e-9)
    assert r["U_m_ge"].min() > -1e-9


def test_e26_e27_units_of_J1_J2_and_B3():
    thesis = ch4.build("thesis")
    assert set(check(thesis, units={"J1": "g*m^2", "J2": "g*m^2"}).elements()) >= {"J1", "J2"}
    assert ch4.CORRECTED["J1"] == pytest.approx(to_si("0.0058 g*m^2", expected="kg*m^2"))
    assert ch4.CORRECTED["J2"] == pytest.approx(to_si("0.0078 g*m^2", expected="kg*m^2"))
    ok = check(ch4.build("corrected"), units={"J1": "kg*m^2", "J2": "kg*m^2"}).elements()
    assert "J1" not in ok and "J2" not in ok
    # B3 = i_nl/w_nl of the chapter-3 motor: A per rad/s, not N*s/m
    assert "B3" in check(ch4.build(), units={"B3": "A*s"}).elements()


def test_e28_electrical_time_constant_is_not_the_files_tconstant(robot):
    v = ch4.THESIS
    tau = -1 / numeric(robot, robot.A)[0, 0]
    assert tau == pytest.approx(v["L"] / v["R"], rel=1e-12) == pytest.approx(0.6465e-3, rel=1e-3)
    assert abs(tau - 1.16e-3) > 0.5e-3  # tconstant = 1.16*10−3 (unused)


def test_e29_chapter4_steady_state_current_and_velocity(robot):
    v = ch4.THESIS
    x = steady_state(robot, {"Vs": 5.0, "Fc": v["Fc"], "Ps": v["Ps"]})
    # by hand: both masses at U; F_K = Fc - A*Ps + (B3 + A^2 Rf) U; i from the torque balance;
    # Vs = R i + n Kt U / rho: linear in U
    b = v["B3"] + v["A"] ** 2 * v["Rf"]
    k = v["rho"] * v["n"] * v["Kt"]
    c0 = (v["Fc"] - v["A"] * v["Ps"]) * v["rho"] ** 2 / k  # i = c0 + c1*U
    c1 = (v["B1"] * v["n"] ** 2 + v["B2"] + b * v["rho"] ** 2) / k
    U = (5.0 - v["R"] * c0) / (v["R"] * c1 + v["n"] * v["Kt"] / v["rho"])
    assert x["U_m_ac"] == pytest.approx(U, rel=1e-9) == pytest.approx(4.144e-3, rel=1e-3)
    assert x["i_L"] == pytest.approx(c0 + c1 * U, rel=1e-9) == pytest.approx(25.17, abs=0.01)
    # the text reports "a little more than 20 A" and 5e-3 m/s


# ---------------------------------------------------------------- chapters 5, 6
def test_e31_error_is_reference_minus_output():
    plant = ch6.build().state_model()
    Am, Bm = numeric(plant, plant.A), numeric(plant, plant.B)
    b = Bm[:, [str(u) for u in plant.inputs].index("Vs")]
    c = np.array([1.0 if str(x) == "U_m_ac" else 0.0 for x in plant.states])
    closed = Am - ch6.KP_THESIS * np.outer(b, c)  # Vs = Kp*(R - C): the code's error1
    assert np.linalg.eigvals(closed).real.max() < 0
    assert np.linalg.eigvals(Am + ch6.KP_THESIS * np.outer(b, c)).real.max() > 0  # eq. 5.1 E = C - R
    loop = ch6.thesis_loop().state_model()
    assert np.allclose(numeric(loop, loop.A), closed, rtol=1e-12)


def test_e32_e34_loop_controls_the_active_channel_the_growing_element_stays_stuck(loop_run):
    r = loop_run
    assert r["e_Vs"][-1] == pytest.approx(r["Vs"][-1] / ch6.KP_THESIS, rel=1e-9)
    assert r["e_Vs"][-1] == pytest.approx(2.243e-5, rel=2e-3)
    # section 6's third plot: the growing element's error is the full setpoint, not 2.243e-5
    assert r["U_m_ge"][-1] == 0.0
    assert ch6.SETPOINT - r["U_m_ge"][-1] == ch6.SETPOINT
    # current (text: 2.4 A): the torque balance with the stuck element and the wound spring
    v = ch6.CHAPTER6
    i = ((v["B1"] * v["n"] ** 2 + v["B2"]) * r["U_m_ac"][-1] + r["F_K"][-1] * v["rho"] ** 2) / (
        v["rho"] * v["n"] * v["Kt"])
    assert r["i_L"][-1] == pytest.approx(i, rel=1e-3) == pytest.approx(2.483, abs=2e-3)


def test_e33_chapter6_gear_ratio_needs_113_volt():
    plant = ch6.build().state_model()
    v = ch6.CHAPTER6
    base = {"Vs": 0.0, "Fc": v["Fc"], "Ps": v["Ps"]}
    u0 = steady_state(plant, base)["U_m_ac"]
    u1 = steady_state(plant, {**base, "Vs": 1.0})["U_m_ac"]
    V = (ch6.SETPOINT - u0) / (u1 - u0)  # the steady state is linear in Vs
    assert V == pytest.approx(ch6.required_voltage(v)[0], rel=1e-9)
    assert V == pytest.approx(113.0, abs=0.05) and V > 9 * ch6.V_MAX
    assert ch6.back_emf_constant(v) == pytest.approx(37500.0)
    assert ch6.required_voltage(ch6.FEASIBLE)[0] == pytest.approx(3.49, abs=0.01)  # n = 1/200


def test_claim_chapter6_loop_starts_rk45_and_switches_to_radau(loop_run):
    loop = ch6.thesis_loop().state_model()
    Am = numeric(loop, loop.A)
    lam = np.linalg.eigvals(Am)
    assert np.all(lam.real < 0) and np.abs(lam.imag).max() == pytest.approx(2.016e4, rel=1e-3)
    # fastest decay / slowest mode = 778 / 3162: not stiff by the spread of decay rates
    assert np.abs(lam.real).max() / np.abs(lam).min() < 1
    assert choose_method(Am, 1.0)[0] == "RK45"
    # ... but RK45's steps are held by the 2e4 rad/s oscillation: the run switches
    first, then = loop_run.method_choices[0], loop_run.method_choices[-1]
    assert first["method"] == "RK45" and first["t"] == 0.0
    assert then["method"] == "Radau" and 0.0 < then["t"] < 0.1
    assert loop_run.method == "Radau"


def _thesis_figures():
    from helpers import ROOT
    import os
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    return importlib.import_module("thesis_figures")


def test_claim_ode45_transcription_is_matlabs():
    tf = _thesis_figures()
    r = tf.ode45(lambda t, y: [-y[0], -10 * y[1]], [0.0, 1.0], [1.0, 1.0], reltol=1e-6,
                 abstol=1e-9, maxstep=0.1, initstep=1e-3)
    assert r.t[-1] == 1.0 and len(r.t) == 4 * r.n_steps + 1  # every step, Refine = 4
    exact = np.exp(-np.outer([1.0, 10.0], r.t))
    assert np.max(np.abs(r.y - exact)) < 1e-5
    assert np.all(np.diff(r.t) > 0) and np.diff(r.t).max() <= 0.1 / 4 + 1e-15


def test_claim_thesis_code_column_comes_from_ode45():
    tf = _thesis_figures()
    f = tf.thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT))
    th = tf.run_thesis(f, 1.0, 4, tf.ODE45_4)
    assert th.y[0, -1] == pytest.approx(2.498, abs=1e-3)  # the printed program: about 2.50 A
    assert tf.run_scipy_rk45(f, 1.0, 4, tf.ODE45_4).y[0, -1] == pytest.approx(2.423, abs=1e-3)
    th3 = tf.run_thesis(tf.thesis_motor_rhs(), 1.0, 2, tf.ODE45_3)
    assert th3.y[:, -1] == pytest.approx([152.26, 1.038], abs=5e-3)


def test_claim_eversion_robot_docstring_names_the_derived_order(robot):
    order = ", ".join(str(x) for x in robot.states)
    assert order == "i_L, U_m_ac, F_K, U_m_ge"
    assert f"``{order}``" in " ".join(ch4.__doc__.split())


def test_claim_chapter3_cli_prints_the_thesis_state(capsys):
    from lineargraph.cli import main
    assert main(["equations", model_path("dc_motor_rack_pinion.py")]) == 0
    out = capsys.readouterr().out
    assert "order 2, states i_L, U_m, inputs Vs" in out
    model = out[out.index("State model"):]
    assert "dU_m/dt = " in model and "Omega_J2" not in model
