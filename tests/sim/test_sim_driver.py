"""lineargraph.sim.driver on linear models, inputs, results, bounds and errors."""

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

import lineargraph as lg
from systems import chapter3, rc


def _num(M, values):
    return np.array(M.xreplace({sp.Symbol(k): v for k, v in values.items()}).evalf(), dtype=float)


def test_chapter3_motor_matches_matrix_exponential():
    s = chapter3()
    m = s.state_model()
    A, B = _num(m.A, s.values), _num(m.B, s.values)
    u = np.array([s.values["Vs"]])
    te = np.linspace(0.0, 1.0, 21)[1:]
    r = lg.simulate(s, 1.0, t_eval=te, rtol=1e-11, atol=1e-13)
    assert r.method == "Radau"  # L/R = 0.33 ms against a 1-s horizon: stiff
    Ainv_B_u = np.linalg.solve(A, B @ u)
    for k, tt in enumerate(te):
        exact = (scipy.linalg.expm(A * tt) - np.eye(2)) @ Ainv_B_u
        np.testing.assert_allclose(r.x[k], exact, rtol=1e-6)
    # forced explicit method agrees too
    r2 = lg.simulate(s, 1.0, t_eval=te, method="DOP853", rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(r2.x, r.x, rtol=1e-6)


def _rc():
    return rc(Vs=1.0, R=2.0, C=0.5)


def test_inputs_constant_expression_callable():
    s = _rc()
    te = np.linspace(0.1, 3.0, 8)
    exact = 1 - np.exp(-te)
    for u in (1.0, sp.Integer(1) + 0 * lg.t, "1", lambda t: 1.0):
        r = lg.simulate(s, 3.0, inputs={"Vs": u}, t_eval=te, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(r["V_C"], exact, rtol=1e-7)
    r = lg.simulate(s, 3.0, inputs={"Vs": sp.sin(lg.t)}, t_eval=te, rtol=1e-10, atol=1e-12)
    # V' = sin t - V, V(0)=0 -> V = (sin t - cos t + e^-t)/2
    np.testing.assert_allclose(r["V_C"], (np.sin(te) - np.cos(te) + np.exp(-te)) / 2, rtol=1e-7)


def test_result_branches_dataframe_plot(tmp_path):
    s = _rc()
    r = lg.simulate(s, 2.0, outputs=["V_R*i_R"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r.branch("i_R"), (1 - r["V_C"]) / 2, rtol=1e-12)
    np.testing.assert_allclose(r["V_R*i_R"], (1 - r["V_C"]) ** 2 / 2, rtol=1e-12)
    assert r.nfev > 0 and r.n_steps > 0 and r.n_events == 0 and r.status == "finished"
    df = r.to_dataframe(variables=["i_R"])
    assert list(df.columns) == ["V_C", "V_R*i_R", "i_R"] and df.index.name == "t"
    fig = r.plot(path=tmp_path / "rc.png")
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels[0] == "V_C [V]" and fig.axes[-1].get_xlabel() == "t [s]"
    assert (tmp_path / "rc.png").stat().st_size > 1000


def test_step_and_wall_bounds_name_themselves():
    s = chapter3()
    with pytest.raises(lg.SimulationError, match="max_steps=5"):
        lg.simulate(s, 1.0, max_steps=5)
    with pytest.raises(lg.SimulationError, match="max_wall_time=1e-09"):
        lg.simulate(s, 1.0, max_wall_time=1e-9)


def test_bad_input_raises_own_errors():
    s = chapter3()
    with pytest.raises(lg.ParameterError, match="'Rx'"):
        lg.simulate(s, 1.0, params={"Rx": 1.0})
    with pytest.raises(lg.SimulationError, match="x0 has 3 values but the model has 2 states"):
        lg.simulate(s, 1.0, x0=[0, 0, 0])
    with pytest.raises(lg.SimulationError, match="non-finite initial value of (U_m|Omega_J2)"):
        lg.simulate(s, 1.0, x0=[0, float("inf")])
    with pytest.raises(lg.ParameterError, match="'R'.*not a finite"):
        lg.simulate(s, 1.0, params={"R": float("nan")})
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(lg.SimulationError, match="t_end must be a positive"):
            lg.simulate(s, bad)
    with pytest.raises(lg.ArgumentError, match="unknown keyword.*tend"):
        lg.simulate(s, 1.0, tend=2)
    with pytest.raises(lg.SimulationError, match="unknown input 'Vx'"):
        lg.simulate(s, 1.0, inputs={"Vx": 1.0})
    with pytest.raises(lg.SimulationError, match="unknown method"):
        lg.simulate(s, 1.0, method="Euler")


def test_method_choice():
    assert lg.simulate(_rc(), 1.0).method == "RK45"
    assert lg.simulate.__module__ == "lineargraph.sim.driver"


def _thesis_figures():
    import importlib
    import os
    import sys

    from helpers import ROOT
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    return importlib.import_module("thesis_figures")


def test_thesis_motor_code_explains_figures_3_16_and_3_17():
    tf = _thesis_figures()
    th = tf.run_thesis(tf.thesis_motor_rhs(), 1.0, 2, tf.ODE45_3)
    # swapped labels: the "1 A current" is U_m in m/s, the "150 m/s" is i_L in A = Vs/R
    assert th.y[1, -1] == pytest.approx(1.0, abs=0.05)
    assert th.y[0, -1] == pytest.approx(12 / 0.0788, rel=1e-3)
    fx = tf.run_thesis(tf.thesis_motor_rhs(fix_precedence=True), 1.0, 2, tf.ODE45_3)
    s = chapter3()
    s.keep_in_tree = ["m"]
    r = lg.simulate(s, 1.0)
    assert fx.y[0, -1] == pytest.approx(r["i_L"][-1], rel=2e-3)
    assert fx.y[1, -1] == pytest.approx(r["U_m"][-1], rel=2e-3)
