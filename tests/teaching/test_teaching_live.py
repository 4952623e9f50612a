"""Live parameters (issue 15): sliders that re-simulate; the computation is
driven here without a browser and checked against lg.simulate."""

import os
import sys

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.teaching.live import Live, LiveState, live

from systems import rc

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ROBOT = os.path.join(ROOT, "models", "eversion_robot.py")   # this checkout's model file


def test_set_resimulates_as_simulate_does_and_the_rc_response_is_analytic():
    s = rc(Vs=2.0, R=1000.0, C=1e-3)
    lv = Live(s, 3.0)
    assert lv.names == ("C", "R", "Vs")
    st = lv.set(R=250.0, Vs=4.0)
    assert isinstance(st, LiveState) and st.values == {"C": 1e-3, "R": 250.0, "Vs": 4.0}
    ref = lg.simulate(s, 3.0, params={"C": 1e-3, "R": 250.0, "Vs": 4.0})
    np.testing.assert_allclose(st.result.t, ref.t)
    np.testing.assert_allclose(st.result.x, ref.x)
    # the analytic step response V_C = Vs (1 - exp(-t/RC)), RC = 0.25 s
    np.testing.assert_allclose(st.result["V_C"], 4.0 * (1 - np.exp(-st.result.t / 0.25)),
                               atol=1e-4)
    # the equations with the numbers in: dV_C/dt = -(V_C - Vs)/RC = -4 V_C + 4 Vs
    x = {z.name: z for z in st.equations[0].free_symbols}
    assert sp.simplify(st.equations[0].rhs - (-4 * x["V_C"] + 4 * x["Vs"])) == 0
    assert st.equations_text() == "dV_C/dt = -4.0*V_C + 4.0*Vs    (Vs = 4)"
    # the other values are kept for the next call
    assert lv.set(C=2e-3).values == {"C": 2e-3, "R": 250.0, "Vs": 4.0}


def test_sliders_are_log_scaled_around_the_value_with_units():
    pytest.importorskip("ipywidgets")
    s = rc(Vs=2.0, R=1000.0, C=1e-3)
    w = live(s, 1.0, ranges={"Vs": (-5.0, 5.0)})
    sl = w.sliders
    assert set(sl) == {"C", "R", "Vs"}
    assert type(sl["R"]).__name__ == "FloatLogSlider"
    assert (sl["R"].min, sl["R"].max, sl["R"].base) == (2.0, 4.0, 10)   # 100 .. 10 kOhm
    assert sl["R"].value == pytest.approx(1000.0)
    assert sl["R"].description == "R [ohm]" and sl["C"].description == "C [F]"
    assert type(sl["Vs"]).__name__ == "FloatSlider" and (sl["Vs"].min, sl["Vs"].max) == (-5, 5)
    assert sl["Vs"].description == "Vs [V]"
    assert w.plot.value[:8] == b"\x89PNG\r\n\x1a\n"   # drawn once at the start
    assert "aligned" in w.equations.value


def test_moving_a_slider_on_the_robot_resimulates():
    pytest.importorskip("ipywidgets")
    s = lg.load_model(ROBOT)
    w = live(s, 0.02, params=["Fc", "Fc_static", "K", "Ps"])
    assert list(w.sliders) == ["Fc", "Fc_static", "K", "Ps"]
    assert [x.description for x in w.sliders.values()] == ["Fc [N]", "Fc_static [N]",
                                                           "K [N/m]", "Ps [Pa]"]
    before = w.plot.value
    w.sliders["K"].value = 500.0
    w.sliders["Ps"].value = 1.2e5
    st = w.live.state
    want = {"Fc": 11.999, "Fc_static": 12.999, "K": 500.0, "Ps": 1.2e5}
    assert st.values == pytest.approx(want)
    ref = lg.simulate(s, 0.02, params=st.values)
    np.testing.assert_allclose(st.result.x[-1], ref.x[-1], rtol=1e-9)
    assert st.result.n_events == ref.n_events
    # the spring's state equation with the new stiffness in: dF_K/dt = K (U_m_ac - U_m_ge)
    eq = {str(e.lhs): e.rhs for e in st.equations}["dF_K/dt"]
    u = {z.name: z for z in eq.free_symbols}
    assert sp.simplify(eq - 500 * (u["U_m_ac"] - u["U_m_ge"])) == 0
    assert w.plot.value != before and w.message.value == ""


def test_a_refused_value_is_shown_not_raised_in_the_widget_and_raised_by_set():
    pytest.importorskip("ipywidgets")
    s = rc(Vs=1.0, R=10.0, C=1e-3)
    w = live(s, 0.1, ranges={"R": (-10.0, 100.0)})
    w.sliders["R"].value = 0.0   # R = 0: the model's expressions are infinite
    assert w.message.value.startswith("<b>error</b>") and "R" in w.message.value
    with pytest.raises(lg.ParameterError, match="R"):
        w.live.set(R=0.0)


def test_live_errors_name_what_is_wrong():
    s = rc(Vs=1.0, R=10.0, C=1e-3)
    with pytest.raises(lg.ParameterError, match="'Rx'.*did you mean 'R'"):
        Live(s, 1.0, params=["Rx"])
    with pytest.raises(lg.ArgumentError, match="'R'.*does not hold"):
        Live(s, 1.0, ranges={"R": (20.0, 30.0)})
    with pytest.raises(lg.ArgumentError, match="t_end"):
        Live(s, -1.0)
    with pytest.raises(lg.ParameterError, match="'L' has no slider"):
        Live(s, 1.0).set(L=1.0)
    # a starting value from a dict
    assert Live(s, 1.0, params={"R": 20.0}).values == {"R": 20.0}


def test_missing_ipywidgets_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ipywidgets", None)
    with pytest.raises(lg.MissingExtraError, match=r"lineargraph\[live\]"):
        live(rc(Vs=1.0, R=10.0, C=1e-3), 1.0)


def test_missing_nbformat_names_the_extra(monkeypatch):
    from lineargraph.teaching.exercises import exercises, write_notebook

    exs = exercises(rc(), "state equation")
    monkeypatch.setitem(sys.modules, "nbformat", None)
    with pytest.raises(lg.MissingExtraError, match=r"lineargraph\[teaching\]"):
        write_notebook(exs, "x.ipynb")


def test_the_robot_widget_says_the_equations_are_the_sliding_ones():
    pytest.importorskip("ipywidgets")
    w = live(ROBOT, 0.01, params=["K"])
    assert "Fc: friction, sticking and slipping in the simulation" in w.equations.value
    assert "inputs: Vs = 5, Fc = 12, Ps = 1.5e+05" in w.equations.value
    rc_widget = live(rc(Vs=1.0, R=10.0, C=1e-3), 0.1)
    assert "friction" not in rc_widget.equations.value
