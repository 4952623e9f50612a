"""The automatic solver choice holds along the trajectory (issue 11): the
default run re-judges stiffness at each mode switch and when the explicit
method's steps are held by stability, and says why in words."""

import math
import os
import sys

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.exceptions import SimulationError

MODELS = os.path.join(os.path.dirname(__file__), "..", "..", "models")


def _steps_or_more(model, method, t_end, bound):
    """The steps of ``method``, or ``bound + 1`` when it needs more than
    ``bound`` (the run is cut there: no method is run to exhaustion)."""
    try:
        return lg.simulate(model, t_end, method=method, max_steps=bound).n_steps
    except SimulationError as exc:
        assert "max_steps" in str(exc)
        return bound + 1


def _check_rule(model, t_end):
    d = lg.simulate(model, t_end)
    counts = {m: _steps_or_more(model, m, t_end, d.n_steps)
              for m in ("RK45", "Radau", "BDF", "LSODA")}
    best = min(counts.values())
    assert d.n_steps <= 1.5 * best, (d.n_steps, counts, d.method_info)
    return d, counts


def _loops():
    sys.path.insert(0, os.path.abspath(MODELS))
    import eversion_velocity_control as ev
    return ev


def test_chapter4_corrected_default_within_1_5x_of_best_method():
    m = lg.load_model("eversion_robot", parameter_set="corrected")
    d, counts = _check_rule(m, 1.0)
    # the old choice (RK45 from x0, kept all along) needs more than ten times as many
    assert _steps_or_more(m, "RK45", 1.0, 10 * d.n_steps) > 10 * d.n_steps
    assert d.method == "Radau"
    first, later = d.method_choices[0], d.method_choices[1:]
    assert first["method"] == "RK45" and first["t"] == 0.0 and not first["stiff"]
    assert later and later[0]["method"] == "Radau" and 0.0 < later[0]["t"] < 1.0
    assert "switched to Radau at t = " in d.method_info
    # the same events and final state as Radau from the start
    r = lg.simulate(m, 1.0, method="Radau")
    assert [lab for _, lab in d.events] == [lab for _, lab in r.events]
    np.testing.assert_allclose([tt for tt, _ in d.events], [tt for tt, _ in r.events], atol=1e-5)
    scale = np.abs(r.x).max(axis=0)
    assert np.all(np.abs(d.x[-1] - r.x[-1]) <= 1e-3 * scale + 1e-9)


def test_chapter6_closed_loop_default_within_1_5x_of_best_method():
    ev = _loops()
    loop = ev.thesis_loop("corrected")
    d, counts = _check_rule(loop, 0.2)
    assert d.method == "Radau" and d.status == "finished"


def test_stiffness_that_appears_only_over_the_horizon_switches_to_radau():
    # one fast mode (RC = 0.1 ms) and nothing slower: the eigenvalue spread at x0
    # is 1, so the x0 rule says RK45; its steps are then held by stability
    s = lg.System("fast RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0)
    s.capacitor("C", "b", value=1e-4)
    d = lg.simulate(s, 5.0)
    rk = lg.simulate(s, 5.0, method="RK45")
    assert rk.n_steps > 10_000  # about 5 s / (3.3 * 0.1 ms)
    assert d.method == "Radau" and d.n_steps < rk.n_steps / 20
    ch = d.method_choices[-1]
    assert ch["step"] * ch["fastest_modulus"] >= 1.5
    assert math.isclose(ch["fastest_rate"], 1e4, rel_tol=1e-9)
    assert math.isclose(ch["fastest_modulus"], 1e4, rel_tol=1e-9)
    assert d["V_C"][-1] == pytest.approx(1.0 - math.exp(-5.0 / 1e-4), abs=1e-6)


def test_oscillator_keeps_rk45_and_says_why_in_words():
    m = lg.load_model("mass_spring_damper")
    d = lg.simulate(m, 5.0)
    assert d.method == "RK45" and len(d.method_choices) == 1
    assert d.method_info.startswith("RK45: not stiff (time scales from ")
    assert "over a 5 s run" in d.method_info
    assert "spread" not in d.method_info  # the numbers are in method_choices
    c = d.method_choices[0]
    assert set(c) >= {"t", "method", "reason", "fastest_rate", "slowest_rate", "spread", "horizon"}
    assert c["horizon"] == 5.0


def test_method_given_by_the_caller_is_kept_and_said():
    m = lg.load_model("eversion_robot", parameter_set="corrected")
    r = lg.simulate(m, 0.05, method="RK45")
    assert r.method == "RK45" and r.method_info == "RK45: given by the caller"
    assert [c["method"] for c in r.method_choices] == ["RK45"]


def test_fast_damped_oscillation_is_judged_by_its_modulus():
    # a lightly damped fast series RLC (w = 1e5 rad/s, decay rate R/2L = 500 1/s),
    # where the decay rate alone says "not stiff": once the oscillation has died
    # out (after about 10 ms of a 0.5 s run), RK45's step stays held by |l| = 1e5
    s = lg.System("LC + RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1e-3)
    s.inductor("L", "b", "c", 1e-6)
    s.capacitor("C", "c", value=1e-4)
    d = lg.simulate(s, 0.5)
    rk = _steps_or_more(s, "RK45", 0.5, 3 * d.n_steps)
    assert rk > 3 * d.n_steps
    assert d.method == "Radau"
    assert d.method_choices[-1]["fastest_modulus"] == pytest.approx(1e5, rel=1e-2)
    assert d["V_C"][-1] == pytest.approx(1.0, abs=1e-6)


# ------------------------------------------------------- budgets (issue 11)
def test_wall_time_budget_counts_the_integration_only(monkeypatch):
    import time as _time

    import lineargraph.sim.driver as driver
    real = driver.generate

    def slow_generate(model, *a, **k):  # code generation that takes longer than the budget
        _time.sleep(0.6)
        return real(model, *a, **k)

    monkeypatch.setattr(driver, "generate", slow_generate)
    s = lg.System("RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0)
    s.capacitor("C", "b", value=1.0)
    r = lg.simulate(s, 1.0, max_wall_time=0.3)  # was: "elapsed by t=0 s after 0 steps"
    assert r.status == "finished" and r.wall_time < 0.3
    assert r["V_C"][-1] == pytest.approx(1 - math.exp(-1.0), rel=1e-5)


def test_budget_error_carries_the_budget_and_names_the_callers_flag():
    from lineargraph.sim.driver import budget_error
    m = lg.load_model("mass_spring_damper")
    with pytest.raises(SimulationError, match=r"max_steps=5 steps taken by t=") as info:
        lg.simulate(m, 5.0, max_steps=5)
    e = info.value
    assert (e.budget, e.limit, e.steps) == ("max_steps", 5, 5) and 0 < e.t < 5.0
    cli = budget_error(e.budget, e.limit, e.t, e.steps, name="--max-steps")
    assert isinstance(cli, SimulationError)
    assert str(cli).startswith("step bound reached: --max-steps 5 steps taken by t=")
    assert "max_steps=" not in str(cli) and "(raise --max-steps," in str(cli)
    w = budget_error("max_wall_time", 1.0, 0.0, 0, name="--max-wall-time")
    assert "--max-wall-time 1.0 s of integration" in str(w) and "max_wall_time=" not in str(w)
    with pytest.raises(lg.ArgumentError, match="budget_error.*'max_time'"):
        budget_error("max_time", 1.0, 0.0, 0)
