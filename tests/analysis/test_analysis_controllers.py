"""Closed loops: P/PI/PID as state models; chapter 6."""

import os
import sys

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from helpers import ROOT
from systems import mass_damper

sys.path.insert(0, os.path.join(ROOT, "models"))
import eversion_velocity_control as ch6  # noqa: E402


def _plant():
    return mass_damper(m=1.0, b=2.0)


def test_p_loop_is_a_state_model_with_analytic_steady_state():
    cl = lg.controllers.p(_plant().state_model(), output="U_m", source="F", setpoint=1.0, Kp=8.0)
    assert cl.states == (sp.Symbol("U_m"),) and sp.Symbol("F_ref") in cl.inputs
    assert "F_Kp" in str(cl)
    r = lg.simulate(cl, 5.0, rtol=1e-10, atol=1e-12)
    assert r["U_m"][-1] == pytest.approx(8.0 / (8.0 + 2.0), rel=1e-8)  # Kp/(Kp+b)
    assert r["e_F"][-1] == pytest.approx(2.0 / 10.0, rel=1e-7)


def test_pi_removes_error_and_pid_adds_filter_state():
    m = _plant().state_model()
    cl = lg.controllers.pi(m, output="U_m", source="F", setpoint="1 + 0*t", Kp=4.0, Ki=8.0)
    assert [str(x) for x in cl.states] == ["U_m", "z_F"]
    r = lg.simulate(cl, 15.0, rtol=1e-10, atol=1e-12)
    assert r["U_m"][-1] == pytest.approx(1.0, rel=1e-6)
    cl = lg.controllers.pid(m, output="U_m", source="F", setpoint=1.0, Kp=4.0, Ki=8.0, Kd=0.5,
                        Tf=0.01)
    assert [str(x) for x in cl.states] == ["U_m", "z_F", "w_F"]
    r = lg.simulate(cl, 15.0)
    assert r["U_m"][-1] == pytest.approx(1.0, rel=1e-5)


def test_time_varying_setpoint_and_saturation_bounds():
    m = _plant().state_model()
    cl = lg.controllers.pi(m, output="U_m", source="F", setpoint=sp.sin(lg.t), Kp=50.0, Ki=10.0,
                       limits=(-1.5, 1.5), Tt=0.1)
    assert any(isinstance(a, (sp.Min, sp.Max)) for a in sp.preorder_traversal(cl.rhs[0]))
    r = lg.simulate(cl, 10.0)
    F = r["F"]
    assert F.max() <= 1.5 + 1e-12 and F.min() >= -1.5 - 1e-12
    assert np.isclose(F.max(), 1.5) and np.isclose(F.min(), -1.5)  # it does saturate


def test_controller_errors_name_what_is_wrong():
    m = _plant().state_model()
    with pytest.raises(lg.ModelError, match="output 'U_x'"):
        lg.controllers.p(m, output="U_x", source="F", setpoint=1.0, Kp=1.0)
    with pytest.raises(lg.ModelError, match="'Vs' is not an input"):
        lg.controllers.p(m, output="U_m", source="Vs", setpoint=1.0, Kp=1.0)
    with pytest.raises(lg.ModelError, match="output 'U_x'"):
        lg.controllers.p(_plant(), output="U_x", source="F", setpoint=1.0, Kp=1.0)
    with pytest.raises(lg.ParameterError, match="Kd needs a filter"):
        lg.controllers.pid(m, output="U_m", source="F", setpoint=1.0, Kp=1.0, Ki=1.0, Kd=1.0,
                       Tf=None)
    with pytest.raises(lg.ArgumentError, match="unknown keyword"):
        lg.controllers.p(m, output="U_m", source="F", setpoint=1.0, Kp=1.0, gain=2)


def test_back_emf_and_required_voltage():
    assert ch6.back_emf_constant(ch6.CHAPTER6) == pytest.approx(37500.0)
    V, i = ch6.required_voltage(ch6.CHAPTER6)
    assert 112.5 < V < 114 and 2.4 < i < 2.6
    Vf, _ = ch6.required_voltage(ch6.FEASIBLE)
    assert Vf < ch6.V_MAX


def test_thesis_p_loop_error_is_voltage_over_gain():
    r = lg.simulate(ch6.thesis_loop(), 1.0)
    V, _ = ch6.required_voltage(ch6.CHAPTER6)
    # the growing element sticks at times; the active channel's error is V/Kp (2.24e-5)
    assert r["e_Vs"][-1] == pytest.approx(V / ch6.KP_THESIS, rel=0.02)
    assert r["Vs"][-1] > 100  # far beyond the motor's 12 V


def test_pi_loop_feasible_reaches_setpoint_and_stays_within_limits():
    r = lg.simulate(ch6.pi_loop("feasible"), 3.0)
    assert r["U_m_ac"][-1] == pytest.approx(ch6.SETPOINT, rel=1e-3)
    Vs = r["Vs"]
    assert Vs.max() <= ch6.V_MAX + 1e-9 and Vs.min() >= -ch6.V_MAX - 1e-9
    r = lg.simulate(ch6.pi_loop("thesis"), 1.0)
    Vs = r["Vs"]
    assert Vs.max() <= ch6.V_MAX + 1e-9 and Vs.min() >= -ch6.V_MAX - 1e-9
    assert np.isclose(Vs[-1], ch6.V_MAX)  # saturated: the setpoint is out of reach
    # at most 12 V / (n*Kt/rho) = 3.2e-4 m/s (plus the little the tank's push on the
    # channel adds when the motor current turns negative): a tenth of the setpoint
    vmax = ch6.V_MAX / ch6.back_emf_constant(ch6.CHAPTER6)
    assert r["U_m_ac"].max() < 1.01 * vmax < 0.11 * ch6.SETPOINT


def test_thesis_control_code_reproduces_figure_6_1_error():
    import importlib
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    tf = importlib.import_module("thesis_figures")
    th = tf.run_thesis(tf.thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT)), 1.0, 4,
                       tf.ODE45_4)
    assert ch6.SETPOINT - th.y[2, -1] == pytest.approx(2.2425e-5, rel=2e-3)  # fig. 6.1
    # run_thesis is MATLAB's ode45 (max-norm error control): the current still wanders,
    # between about 2.46 and 2.51 A after 0.8 s, and ends at about 2.50 A
    late = th.t > 0.8
    assert 2.44 < th.y[0][late].min() < 2.47 < 2.5 < th.y[0][late].max() < 2.52
    assert th.y[0, -1] == pytest.approx(2.50, abs=0.005)
    # under scipy's RK45 with the same tolerances (looser RMS norm) it wanders further
    th = tf.run_scipy_rk45(tf.thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT)), 1.0,
                           4, tf.ODE45_4)
    late = th.t > 0.8
    assert 2.3 < th.y[0][late].min() < 2.45 < 2.5 < th.y[0][late].max()  # "2.4 A": ode45 noise
