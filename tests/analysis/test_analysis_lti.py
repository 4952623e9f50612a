"""Operating points, linearization, LTI analysis, export and controller design
(issue 7), checked against hand-derived and closed-form results and against
python-control."""

import os

import control
import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph import design
from lineargraph.exceptions import AnalysisError

from conftest import MODELS
from systems import free_mass, mass_spring_damper, rlc_series

S = sp.Symbol


@pytest.fixture(scope="module")
def motor():
    # the package's default tree (state Omega_J2); the model file asks for U_m (thesis)
    return lg.load_model(os.path.join(MODELS, "dc_motor_rack_pinion.py")).state_model(
        keep_in_tree=[])


@pytest.fixture(scope="module")
def robot():
    return lg.load_model(os.path.join(MODELS, "eversion_robot.py")).state_model()


def rlc(R=1.0, L=0.5, C=0.2):
    return rlc_series(Vs=1.0, R=R, L=L, C=C).state_model(outputs=["V_C", "i_L"])


def msd(m=2.0, k=50.0, b=3.0):
    return mass_spring_damper(F=1.0, m=m, k=k, b=b).state_model(outputs=["U_m", "F_k"])


# ------------------------------------------------------------- equilibria
def test_motor_equilibrium_symbolic_matches_hand_derivation(motor):
    op = an.operating_point(motor)  # Vs left symbolic
    assert op.symbolic
    Vs, R, Kt, n, rho, B, B1, B2 = (S(x) for x in "Vs R Kt n rho B B1 B2".split())
    Dt = B * rho**2 + B1 * n**2 + B2  # damping reflected to the pinion
    i_hand = Vs * Dt / (R * Dt + Kt**2 * n**2)
    w_hand = Kt * n * Vs / (R * Dt + Kt**2 * n**2)
    assert sp.simplify(op.states[S("i_L")] - i_hand) == 0
    assert sp.simplify(op.states[S("Omega_J2")] - w_hand) == 0
    x, u = op.evalf({**motor.values, "Vs": 12.0})
    vals = {S(k): v for k, v in motor.values.items()}
    assert x[S("i_L")] == pytest.approx(float(i_hand.subs(vals).subs(Vs, 12.0)), rel=1e-12)
    # numeric solution agrees
    opn = an.operating_point(motor, {"Vs": 12.0}, method="numeric")
    assert not opn.symbolic
    assert opn.states[S("Omega_J2")] == pytest.approx(x[S("Omega_J2")], rel=1e-9)


def test_robot_equilibrium_matches_hand_derivation(robot):
    v = dict(robot.values)
    op = an.operating_point(robot, {"Vs": 5.0, "Fc": 11.999, "Ps": 150000.0})
    x, _ = op.evalf(v)
    U = x[S("U_m_ac")]
    # spring at rest rate: both masses at one velocity
    assert x[S("U_m_ge")] == pytest.approx(U, rel=1e-12)
    # growing element: A*Ps + F_K - Fc - (A^2 Rf + B3) U = 0
    FK = 11.999 + (v["A"] ** 2 * v["Rf"] + v["B3"]) * U - v["A"] * 150000.0
    assert x[S("F_K")] == pytest.approx(FK, rel=1e-10)
    # motor: i = (Vs - Kt n U / rho) / R, and torque balance at the active channel
    i = (5.0 - v["Kt"] * v["n"] * U / v["rho"]) / v["R"]
    assert x[S("i_L")] == pytest.approx(i, rel=1e-10)
    torque = v["Kt"] * v["n"] * v["rho"] * i - (v["B1"] * v["n"] ** 2 + v["B2"]) * U \
        - FK * v["rho"] ** 2
    assert abs(torque) < 1e-12 * v["Kt"] * v["n"] * v["rho"] * abs(i)
    assert U == pytest.approx(4.14432244e-03, rel=1e-6)


def test_nonlinear_equilibrium_falls_back_to_numeric():
    # source -> diode (exponential law) -> capacitor || load resistor
    s = lg.System("diode RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.nonlinear("D", "a", "b", domain="electrical", through="I0*(exp(a/VT) - 1)",
                values={"I0": 1e-9, "VT": 0.025})
    s.capacitor("C", "b", value=1e-6)
    s.resistor("RL", "b", None, 1e3)
    m = s.state_model()
    op = an.operating_point(m, {"Vs": 1.0}, guess={"V_C": 0.5})
    assert not op.symbolic
    V = op.states[S("V_C")]
    assert 1e-9 * (np.exp((1.0 - V) / 0.025) - 1) == pytest.approx(V / 1e3, rel=1e-8)
    lin = an.linearize(m, op)
    gd = 1e-9 / 0.025 * np.exp((1.0 - V) / 0.025)
    A = float(lin.A[0, 0].subs({S("C"): 1e-6, S("RL"): 1e3, S("I0"): 1e-9, S("VT"): 0.025}))
    assert A == pytest.approx(-(gd + 1e-3) / 1e-6, rel=1e-8)
    assert lin.is_linear and lin.name.endswith("(linearized)")


# --------------------------------------------------------- linearization
def drag_model(law="c*a**2"):
    s = free_mass(F=4.0, m=1.0, name="mass with drag")
    s.nonlinear("drag", "v", domain="translational", through=law, values={"c": 1.0})
    return s.state_model(outputs=["U_m", "F_drag"])


def test_linearize_symbolic_quadratic_drag():
    m = drag_model()
    U0 = sp.Symbol("U0")
    c, mm, F = S("c"), S("m"), S("F")
    lin = an.linearize(m, states={"U_m": U0}, inputs={"F": c * U0**2})
    assert sp.simplify(lin.A[0, 0] + 2 * c * U0 / mm) == 0
    assert sp.simplify(lin.B[0, 0] - 1 / mm) == 0
    # output: drag force linearized, d/dU (c U^2) = 2 c U0
    assert sp.simplify(lin.C[1, 0] - 2 * c * U0) == 0
    # affine in absolute variables: zero rate at the point
    assert sp.simplify(lin.rhs[0].subs({S("U_m"): U0, F: c * U0**2})) == 0


def test_linearize_thesis_model_is_itself(motor):
    lin = an.linearize(motor, inputs={"Vs": 12.0})
    assert (lin.A - motor.A).applyfunc(sp.simplify) == sp.zeros(2, 2)
    assert (lin.B - motor.B).applyfunc(sp.simplify) == sp.zeros(2, 1)


def test_linearize_friction_in_slip_and_error_at_stick():
    m = drag_model("Fc*sign(a) + b*a")
    vals = {"Fc": 1.0, "b": 0.5, "m": 1.0}
    lin = an.linearize(m, states={"U_m": 6.0}, inputs={"F": 4.0}, params=vals)
    assert float(lin.A[0, 0].subs({S("b"): 0.5, S("m"): 1.0})) == pytest.approx(-0.5)
    with pytest.raises(AnalysisError, match="not differentiable"):
        an.linearize(m, states={"U_m": 0.0}, inputs={"F": 0.0}, params=vals)


def test_point_that_is_no_equilibrium_raises(motor):
    with pytest.raises(AnalysisError, match=r"not an equilibrium: di_L/dt = 4\d\d\d\d"):
        an.linearize(motor, states={"i_L": 0.0, "Omega_J2": 0.0}, inputs={"Vs": 12.0})
    with pytest.raises(AnalysisError, match="missing state"):
        an.linearize(motor, states={"i_L": 0.0}, inputs={"Vs": 12.0})
    with pytest.raises(AnalysisError, match="no input.*Ps"):
        an.operating_point(motor, {"Ps": 1.0})


def test_nonlinear_model_needs_linearization():
    with pytest.raises(AnalysisError, match="linearize"):
        an.modes(drag_model())


# ------------------------------------------------------------ LTI analysis
def test_modes_msd_closed_form():
    m, k, b = 2.0, 50.0, 3.0
    md = an.modes(msd(m, k, b))
    wn, zeta = np.sqrt(k / m), b / (2 * np.sqrt(k * m))
    assert np.allclose(md.natural_frequencies, wn)
    assert np.allclose(md.damping_ratios, zeta)
    assert np.allclose(md.time_constants, 1 / (zeta * wn))
    assert md.stable


def test_stiffness_ratio_motor(motor):
    lam = np.linalg.eigvals(an.lti(motor).A)
    assert an.stiffness_ratio(motor) == pytest.approx(abs(lam.real).max() / abs(lam.real).min())
    assert an.stiffness_ratio(motor) > 100


def test_transfer_functions_closed_form():
    s = an.s
    R, L, C = S("R"), S("L"), S("C")
    m = rlc()
    assert sp.simplify(an.transfer_function(m, "Vs", "V_C") - 1 / (L * C * s**2 + R * C * s + 1)) == 0
    assert sp.simplify(an.transfer_function(m, "Vs", "i_L") - C * s / (L * C * s**2 + R * C * s + 1)) == 0
    mm, k, b = S("m"), S("k"), S("b")
    d = msd()
    assert sp.simplify(an.transfer_function(d, "F", "U_m") - s / (mm * s**2 + b * s + k)) == 0
    assert sp.simplify(an.transfer_function(d, "F", "F_k") - k / (mm * s**2 + b * s + k)) == 0
    with pytest.raises(AnalysisError, match="no output 'V_R'"):
        an.transfer_function(m, "Vs", "V_R")


def test_step_impulse_frequency_closed_form_rlc():
    R, L, C = 1.0, 0.5, 0.2
    m = rlc(R, L, C)
    wn = 1 / np.sqrt(L * C)
    zeta = R / 2 * np.sqrt(C / L)
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.concatenate([np.linspace(0, 1, 37), np.linspace(1.1, 6, 50)])  # uneven
    y = an.step_response(m, "Vs", "V_C", t).y[:, 0]
    exact = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))
    assert np.allclose(y, exact, atol=1e-12)
    h = an.impulse_response(m, "Vs", "V_C", t).y[:, 0]
    assert np.allclose(h, wn**2 / wd * np.exp(-zeta * wn * t) * np.sin(wd * t), atol=1e-11)
    w = np.logspace(-1, 2, 40)
    fr = an.frequency_response(m, w, input="Vs", output="V_C")
    assert np.allclose(fr.magnitude(), 1 / np.sqrt((1 - L * C * w**2) ** 2 + (R * C * w) ** 2))
    info = an.step_info(*(lambda r: (r.t, r.y[:, 0]))(an.step_response(m, "Vs", "V_C",
                                                                         np.linspace(0, 10, 20001))))
    assert info["overshoot"] == pytest.approx(100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)),
                                              rel=1e-4)


def test_msd_step_final_value_and_bode_plot():
    import matplotlib

    matplotlib.use("Agg")
    d = msd()
    r = an.step_response(d, "F", "F_k")
    assert r.y[-1, 0] == pytest.approx(1.0, abs=1e-3)  # static: spring takes the force
    assert np.allclose(an.steady_state_gain(d), [[0.0], [1.0]], atol=1e-12)
    fig = an.bode_plot(d, "F", "U_m")
    assert len(fig.axes) == 2
    fig = r.plot()
    assert fig.axes[-1].get_xlabel() == "t [s]" and fig.axes[0].get_ylabel() == "F_k [N]"


def test_against_python_control(motor, robot):
    for model, inp, out in ((motor, "Vs", "Omega_J2"), (robot.with_outputs(["U_m_ge", "i_L"]),
                                                          "Ps", "U_m_ge")):
        sys = an.to_control(model, inputs=[inp], outputs=[out])
        ours = an.lti(model).select([inp], [out])
        assert np.allclose(np.sort_complex(sys.poles()), np.sort_complex(np.linalg.eigvals(ours.A)))
        t = np.linspace(0, 0.5, 501)
        theirs = control.step_response(sys, T=t)
        mine = an.step_response(model, inp, out, t)
        assert np.allclose(np.squeeze(theirs.outputs), mine.y[:, 0], rtol=1e-6,
                           atol=1e-9 * np.abs(mine.y).max())
        imp = control.impulse_response(sys, T=t)
        mi = an.impulse_response(model, inp, out, t)
        assert np.allclose(np.squeeze(imp.outputs), mi.y[:, 0], rtol=1e-6,
                           atol=1e-8 * np.abs(mi.y).max())
        w = np.logspace(0, 4, 30)
        mag, phase, _ = control.frequency_response(sys, w)
        fr = an.frequency_response(model, w, input=inp, output=out)
        assert np.allclose(np.squeeze(mag), fr.magnitude(), rtol=1e-8)
        # the symbolic transfer function, evaluated, agrees with python-control's
        tf = an.to_control(model, inputs=[inp], outputs=[out], kind="tf")
        G = an.transfer_function(model, inp, out, params={})
        f = sp.lambdify(an.s, G)
        for sv in (1j * 3.0, 1j * 300.0, -5.0 + 2j):
            assert complex(f(sv)) == pytest.approx(complex(tf(sv)), rel=1e-6)
        assert np.allclose(np.squeeze(control.dcgain(sys)), an.steady_state_gain(ours))


def test_against_scipy_signal(motor):
    from scipy import signal

    sys = an.to_scipy(motor, outputs=["Omega_J2"])
    t = np.linspace(0, 0.3, 301)
    _, y = signal.step(sys, T=t)
    assert np.allclose(y, an.step_response(motor, "Vs", "Omega_J2", t).y[:, 0], rtol=1e-6,
                       atol=1e-9)
    assert isinstance(sys, signal.lti)


def test_analysis_takes_the_fast_path_lti_of_the_motor(motor):
    """analysis on numeric_state_space(system) (it used to end in an AttributeError) gives
    the numbers of the StateModel."""
    from lineargraph.numeric import numeric_state_space

    system = lg.load_model(os.path.join(MODELS, "dc_motor_rack_pinion.py"))
    ss = numeric_state_space(system, outputs=["Omega_J2", "i_L"])
    m = motor.with_outputs(["Omega_J2", "i_L"])
    assert np.allclose(an.modes(ss).eigenvalues, an.modes(m).eigenvalues, rtol=1e-12)
    t = np.linspace(0, 0.3, 61)
    assert np.allclose(an.step_response(ss, "Vs", "Omega_J2", t).y,
                       an.step_response(m, "Vs", "Omega_J2", t).y, rtol=1e-10, atol=1e-14)
    assert np.allclose(an.steady_state_gain(ss), an.steady_state_gain(m), rtol=1e-12)
    w = np.logspace(0, 4, 9)
    assert np.allclose(an.frequency_response(ss, w).H, an.frequency_response(m, w).H,
                       rtol=1e-12)
    assert an.controllability(ss).controllable
    G = an.transfer_function(ss, "Vs", "Omega_J2")
    G_ref = an.transfer_function(m, "Vs", "Omega_J2", params={})
    for sv in (3j, 300j, -5.0 + 2j):
        assert complex(G.subs(an.s, sv)) == pytest.approx(complex(G_ref.subs(an.s, sv)),
                                                          rel=1e-10)


def test_dc_gain_of_a_free_integrator_names_it():
    s = lg.System("rack")
    s.force_source("F", "v", value=1.0)
    s.mass("m", "v", value=2.0)
    s.spring("k", "v", "w", value=10.0)
    s.mass("m2", "w", value=1.0)  # the pair floats: a pole at zero
    with pytest.raises(AnalysisError, match="pole at zero .*free integrator in U_m, U_m2"):
        an.steady_state_gain(s.state_model())


def test_controllability_pbh():
    s = lg.System("two equal RC branches")
    s.voltage_source("Vs", "a")
    for k in "12":
        s.resistor("R" + k, "a", "b" + k, 1.0)
        s.capacitor("C" + k, "b" + k, value=1.0)
    c = an.controllability(s.state_model())
    assert not c.controllable and c.rank == 1
    assert an.controllability(rlc()).controllable


def test_unknown_keyword_raises(motor):
    with pytest.raises(TypeError, match="colour"):
        an.step_response(motor, "Vs", colour="red")


# --------------------------------------------------------------- design
def test_root_locus_robot_velocity_loop(robot):
    gains = np.array([0.0, 1e3, 1e5, 5e6])
    rl = design.root_locus(robot, output="U_m_ac", source="Vs", gains=gains)
    ol = np.sort_complex(np.linalg.eigvals(an.lti(robot).A))
    assert np.allclose(np.sort_complex(rl.poles[0]), ol)
    sysn = an.lti(robot.with_outputs(["U_m_ac"]))
    b = sysn.B[:, [0]]
    for g, poles in zip(gains, rl.poles):
        hand = np.linalg.eigvals(sysn.A - g * b @ sysn.C)
        assert np.allclose(np.sort_complex(poles), np.sort_complex(hand), rtol=1e-9)
    assert rl.stable().all()  # the thesis gain Kp = 5e6 too


def test_pi_design_meets_targets(robot):
    d = design.design_pi(robot, output="U_m_ac", source="Vs", settling_time=0.05, overshoot=5.0,
                         kp=np.logspace(2.5, 5, 11), ki=np.logspace(3.5, 6.5, 13))
    assert d.settling_time <= 0.05 and d.overshoot <= 5.0
    assert np.all(d.poles.real < 0)
    info = d.response.info(0)
    assert info["final_value"] == pytest.approx(1.0, abs=0.01)
    with pytest.raises(AnalysisError, match="no PI gains"):
        design.design_pi(robot, output="U_m_ac", source="Vs", settling_time=1e-5, overshoot=0.1,
                         kp=[1e3, 1e4], ki=[1e3, 1e4])


def test_second_control_input_for_pressure(robot):
    v = robot.values
    one = design.input_authority(robot, ["Vs"], ["U_m_ge", "F_K"])
    two = design.input_authority(robot, ["Vs", "Ps"], ["U_m_ge", "F_K"])
    assert one.rank == 1 and two.rank == 2 and two.controllable
    # Vs alone: set the velocity to 3 mm/s, the spring stays stretched
    r1 = design.steady_state_inputs(robot, {"U_m_ge": 3e-3}, ["Vs"], report=["F_K"])
    assert r1["outputs"]["U_m_ge"] == pytest.approx(3e-3)
    FK1 = 11.999 + (v["A"] ** 2 * v["Rf"] + v["B3"]) * 3e-3 - v["A"] * 150000.0
    assert r1["outputs"]["F_K"] == pytest.approx(FK1, rel=1e-9)
    assert FK1 < -9
    # Vs and Ps: velocity and an unloaded spring at once, Ps by hand
    r2 = design.steady_state_inputs(robot, {"U_m_ge": 3e-3, "F_K": 0.0}, ["Vs", "Ps"])
    Ps = (11.999 + (v["A"] ** 2 * v["Rf"] + v["B3"]) * 3e-3) / v["A"]
    assert r2["inputs"]["Ps"] == pytest.approx(Ps, rel=1e-9)
    assert abs(r2["residual"]["F_K"]) < 1e-9


def test_robot_with_smooth_coulomb_friction_linearized_in_slip(robot):
    """Chapter 4 with the Coulomb force as a nonlinear law Fc*tanh(U/eps):
    the numeric equilibrium (sympy cannot solve it) is the constant-source
    model's, and in slip the linearization is that model's A plus the
    friction slope Fc/eps*sech(U0/eps)^2 (negligible here)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("robot_model",
                                                  os.path.join(MODELS, "eversion_robot.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    s = mod.build()
    s.remove("Fc")
    s.nonlinear("fr", "v_ge", domain="translational", through="Fc*tanh(a/eps)",
                values={"Fc": 11.999, "eps": 1e-3})
    nl = s.state_model()
    assert not nl.is_linear
    guess = {"i_L": 25.0, "U_m_ac": 4e-3, "F_K": -9.0, "U_m_ge": 4e-3}
    op = an.operating_point(nl, {"Vs": 5.0, "Ps": 150000.0}, guess=guess)
    assert not op.symbolic
    ref, _ = an.operating_point(robot, {"Vs": 5.0, "Fc": 11.999, "Ps": 150000.0}).evalf(
        robot.values)
    U0 = op.states[S("U_m_ge")]
    # tanh(U0/eps) = 1 - 2e-3.6: the force differs from Fc by 12*(1 - tanh)
    assert U0 == pytest.approx(ref[S("U_m_ge")], rel=1e-3)
    lin = an.linearize(nl, op)
    A_lin = an.lti(lin).A
    A_ref = an.lti(robot).A
    v = robot.values
    slope = 11.999 / 1e-3 / np.cosh(U0 / 1e-3) ** 2
    A_ref[3, 3] -= slope / v["m_ge"]
    assert np.allclose(A_lin, A_ref, rtol=1e-9)
    with pytest.raises(AnalysisError, match="not an equilibrium: dU_m_ac/dt"):
        an.linearize(nl, states={"i_L": op.states[S("i_L")], "U_m_ac": U0, "F_K": 0.0,
                                 "U_m_ge": U0}, inputs={"Vs": 5.0, "Ps": 150000.0})


def test_velocity_loop_design_example_runs(tmp_path):
    import runpy

    from conftest import EXAMPLES

    mod = runpy.run_path(os.path.join(EXAMPLES, "velocity_loop_design.py"))
    rl, d, one, two, r1, r2 = mod["main"](str(tmp_path))
    assert (tmp_path / "root_locus.png").exists() and (tmp_path / "pi_step.png").exists()
    assert d.settling_time <= 0.05 and d.overshoot <= 5.0
    assert (one.rank, two.rank) == (1, 2)
    assert r1["outputs"]["F_K"] < -9 and abs(r2["residual"]["F_K"]) < 1e-9
