"""python-control and sympy.physics.control exports
(lineargraph.analysis.interop): their responses are lineargraph's own."""

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph.core.io import load_simulation
from lineargraph.exceptions import AnalysisError, ParameterError

import systems

control = pytest.importorskip("control")

THESIS = ["dc_motor_rack_pinion", "eversion_robot", "eversion_velocity_control"]


def evaluated_coefficients(G, values):
    """Numerator and denominator coefficients of a symbolic transfer
    function, evaluated, the denominator monic (the reference)."""
    n, d = sp.fraction(sp.cancel(sp.together(G), an.s))
    cn = [float(sp.sympify(c).xreplace(values)) for c in sp.Poly(sp.expand(n), an.s).all_coeffs()]
    cd = [float(sp.sympify(c).xreplace(values)) for c in sp.Poly(sp.expand(d), an.s).all_coeffs()]
    return np.array(cn) / cd[0], np.array(cd) / cd[0]


@pytest.mark.parametrize("model", THESIS + ["rlc_series", "two_tanks"])
def test_state_space_responses_are_lineargraphs(model):
    """Poles, step responses and frequency responses of the exported
    StateSpace against lineargraph's modes, step_response, frequency_response;
    a model with friction exports its plain state model (friction a constant
    input)."""
    obj = load_simulation(model)
    sm = obj.state_model()
    sys = an.to_control(obj)
    assert isinstance(sys, control.StateSpace)
    assert sys.name == an.interop._clean(sm.name) and "$" not in sys.name
    assert sys.state_labels == [str(x) for x in sm.states]
    assert sys.input_labels == [str(u) for u in sm.inputs]
    if model.startswith("eversion"):
        assert "Fc" in sys.input_labels  # the Coulomb force, a through source
    lam = an.modes(sm).eigenvalues
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(lam), rtol=1e-9)
    tau = 1 / np.min(np.abs(lam.real))
    t = np.linspace(0, 3 * tau, 400)
    inp, out = str(sm.inputs[-1]), str(sm.states[0])
    theirs = control.step_response(sys, T=t, input=sys.input_labels.index(inp))
    mine = an.step_response(sm, inp, out, t)
    y = np.squeeze(theirs.outputs)[sys.output_labels.index(out)]
    np.testing.assert_allclose(y, mine.y[:, 0], rtol=1e-6, atol=1e-9 * np.abs(mine.y).max())
    w = np.logspace(-1, 5, 25)
    fr = an.frequency_response(sm, w)
    H = control.frequency_response(sys, w)
    np.testing.assert_allclose(np.asarray(H.complex), np.moveaxis(fr.H, 0, -1), rtol=1e-9,
                               atol=1e-12 * np.abs(fr.H).max())


@pytest.mark.parametrize("model", THESIS)
def test_the_transfer_function_is_the_symbolic_one_evaluated(model):
    """Coefficient by coefficient the symbolic numerator and denominator
    evaluated (no tiny spurious terms of a numeric ss -> tf conversion);
    the frequency response lineargraph's."""
    obj = load_simulation(model)
    sm = obj.state_model()
    inp = "Vs_ref" if model == "eversion_velocity_control" else "Vs"
    out = str(sm.states[1])
    tf = an.to_control(obj, kind="tf", inputs=[inp], outputs=[out])
    assert isinstance(tf, control.TransferFunction)
    assert tf.name == an.interop._clean(sm.name) and "converted" not in tf.name
    assert tf.input_labels == [inp] and tf.output_labels == [out]
    G = an.transfer_function(sm, inp, out)  # symbolic
    values = {sp.Symbol(k): v for k, v in sm.values.items()}
    cn, cd = evaluated_coefficients(G, values)
    num, den = tf.num_array[0, 0], tf.den_array[0, 0]
    assert len(num) == len(cn) and len(den) == len(cd) == len(sm.states) + 1
    np.testing.assert_allclose(num, cn, rtol=1e-12)
    np.testing.assert_allclose(den, cd, rtol=1e-12)
    assert np.all(num != 0) or model == "eversion_velocity_control"
    w = np.logspace(0, 5, 20)
    fr = an.frequency_response(sm, w, input=inp, output=out)
    np.testing.assert_allclose(np.squeeze(control.frequency_response(tf, w).complex),
                               fr.H[:, 0, 0], rtol=1e-9)


def test_a_mimo_transfer_function_and_params():
    sm = systems.rlc_series(Vs=None, R=2.0, L=0.5, C=0.1).state_model(outputs=["V_C", "i_L"])
    tf = an.to_control(sm, kind="tf", params={"R": 4.0})
    assert tf.noutputs == 2 and tf.ninputs == 1 and tf.output_labels == ["V_C", "i_L"]
    # V_C/Vs = 1/(LC s^2 + RC s + 1) with R = 4: den s^2 + 8 s + 20, num 20
    np.testing.assert_allclose(tf.den_array[0, 0], [1.0, 8.0, 20.0], rtol=1e-15)
    np.testing.assert_allclose(tf.num_array[0, 0], [20.0], rtol=1e-15)
    # i_L/Vs = C s/(LC s^2 + RC s + 1) = 2 s / (s^2 + 8 s + 20)
    np.testing.assert_allclose(tf.num_array[1, 0], [2.0, 0.0], rtol=1e-15)
    with pytest.raises(ParameterError, match="Rx"):
        an.to_control(sm, kind="tf", params={"Rx": 4.0})


def nonlinear_mass():
    """A mass with a cubic damper and a spring, forced: x'' = (F - c v^3 - k x)/m."""
    s = lg.System("cubic")
    s.force_source("F", "v", value=1.0)
    s.mass("m", "v", value=0.5)
    s.spring("k", "v", value=2.0)
    s.nonlinear("D", "v", domain="translational", through="c*a**3", values={"c": 0.8})
    return s


def test_nlsys_integrates_as_lineargraph():
    s = nonlinear_mass()
    sm = s.state_model(outputs=["F_D"])
    sys = an.to_control(sm)  # nonlinear: nlsys by default
    assert isinstance(sys, control.NonlinearIOSystem) and sys.name == "cubic"
    assert sys.state_labels == [str(x) for x in sm.states] and sys.input_labels == ["F"]
    assert sys.output_labels == ["F_D"] and sys.params == {"c": 0.8, "k": 2.0, "m": 0.5}
    t = np.linspace(0, 5, 101)
    for prm in ({}, {"c": 2.0}):
        r = control.input_output_response(sys, t, U=np.full_like(t, 3.0), X0=[0.3, -0.1],
                                          params=prm, solve_ivp_kwargs={"rtol": 1e-10,
                                                                        "atol": 1e-12})
        x0 = dict(zip(map(str, sm.states), (0.3, -0.1)))
        ref = lg.simulate(sm, 5.0, x0=x0, inputs={"F": 3.0}, t_eval=t, rtol=1e-10, atol=1e-12,
                          params=prm or None)
        for j, n in enumerate(sys.state_labels):
            np.testing.assert_allclose(r.states[j], ref[n], atol=1e-7 * np.ptp(ref[n]))
        np.testing.assert_allclose(np.squeeze(r.outputs), ref["F_D"], atol=1e-7 * np.ptp(ref["F_D"]))
    # a linear model as nlsys: the same dynamics as its StateSpace
    lin = systems.rlc_series(Vs=None, R=2.0, L=0.5, C=0.1).state_model()
    nl, ss = an.to_control(lin, kind="nlsys"), an.to_control(lin)
    x, u = np.array([0.2, -0.4]), np.array([1.5])
    np.testing.assert_allclose(nl.dynamics(0.0, x, u), ss.A @ x + ss.B @ u, rtol=1e-14)


def test_bad_requests_are_named():
    sm = nonlinear_mass().state_model()
    with pytest.raises(AnalysisError, match="kind must be one of 'nlsys', 'ss', 'tf', not 'zpk'"):
        an.to_control(sm, kind="zpk")
    with pytest.raises(AnalysisError, match="keeps every input"):
        an.to_control(sm, kind="nlsys", inputs=["F"])
    with pytest.raises(AnalysisError):
        an.to_control(sm, kind="ss")  # nonlinear
    with pytest.raises(AnalysisError, match="expected a StateModel.*got str"):
        an.to_control("model")
    with pytest.raises(AnalysisError, match="kind must be 'ss' or 'tf'"):
        an.to_sympy(sm, kind="zpk")
    unvalued = systems.rc().state_model(outputs=["V_C"])
    with pytest.raises(ParameterError, match="C"):
        an.to_control(unvalued, kind="tf")


# ------------------------------------------------------------------ sympy
def test_sympy_transfer_function_is_lineargraphs_symbolic_one():
    from sympy.physics.control import StateSpace, TransferFunction, TransferFunctionMatrix

    sm = systems.rlc_series().state_model(outputs=["V_C"])
    tf = an.to_sympy(sm, "tf")
    assert isinstance(tf, TransferFunction) and tf.var == an.s
    R, L, C = sp.symbols("R L C")
    assert sp.simplify(tf.to_expr() - 1 / (L * C * an.s ** 2 + R * C * an.s + 1)) == 0
    assert sp.simplify(tf.to_expr() - an.transfer_function(sm, "Vs", "V_C")) == 0
    ss = an.to_sympy(sm)
    assert isinstance(ss, StateSpace)
    A, B, Cm, D, _ = an.symbolic_matrices(sm)
    assert ss.A == A and ss.B == B and ss.C == Cm and ss.D == D
    # sympy's own StateSpace -> TransferFunction conversion agrees
    G = ss.rewrite(TransferFunction)[0][0]
    assert sp.simplify(G.to_expr() - tf.to_expr()) == 0
    drive = load_simulation("dc_motor_rack_pinion").state_model()
    m = an.to_sympy(drive, "tf")
    assert isinstance(m, TransferFunctionMatrix) and m.shape == (2, 1)
    assert sp.simplify(m.args[0][1][0].to_expr() - an.transfer_function(drive, "Vs", "U_m")) == 0


@pytest.mark.parametrize("model", ["dc_motor_rack_pinion", "eversion_robot"])
def test_sympy_objects_with_numbers_respond_as_lineargraph(model):
    sm = load_simulation(model).state_model()
    ss = an.to_sympy(sm, params={})
    sys = an.lti(sm)
    np.testing.assert_allclose(np.array(ss.A, dtype=float), sys.dense().A, rtol=1e-14)
    tf = an.to_sympy(sm, "tf", params={}, inputs=["Vs"], outputs=[str(sm.states[0])])
    f = sp.lambdify(an.s, tf.to_expr())
    w = np.logspace(0, 5, 15)
    fr = an.frequency_response(sm, w, input="Vs", output=str(sm.states[0]))
    np.testing.assert_allclose([complex(f(1j * x)) for x in w], fr.H[:, 0, 0], rtol=1e-9)
    poles = np.array([complex(p) for p in sp.Poly(tf.den, an.s).nroots(n=30)])
    lam = an.modes(sm).eigenvalues
    # the transfer function's poles are modes of the model (some may cancel)
    for p in poles:
        assert np.min(np.abs(lam - p)) < 1e-6 * np.abs(p), p
    # the numeric step response of sympy's state space is lineargraph's
    t = np.linspace(0, 0.05, 51)
    r = an.step_response(sm, "Vs", str(sm.states[0]), t)
    A, B = np.array(ss.A, dtype=float), np.array(ss.B, dtype=float)[:, [0]]
    from scipy.signal import StateSpace as SciSS, step
    _, y = step(SciSS(A, B, np.eye(A.shape[0])[[0]], [[0.0]]), T=t)
    np.testing.assert_allclose(y, r.y[:, 0], rtol=1e-6, atol=1e-9 * np.abs(r.y).max())
