"""Results on the user's grid (issue 11): ``dt=`` and ``n_points=`` report
on a grid from 0 to ``t_end`` (always included) and both sides of each
event, interpolated from the solver's dense output in every mode; bad
values are an ArgumentError naming the keyword."""

import csv
import math

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.exceptions import ArgumentError
from lineargraph.sim.driver import MAX_POINTS


def _rc(tau=1.0):
    s = lg.System("RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0)
    s.capacitor("C", "b", value=tau)
    return s


def test_dt_grid_ends_at_t_end_and_matches_the_analytic_response():
    r = lg.simulate(_rc(), 1.0, dt=0.3, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r.t, [0.0, 0.3, 0.6, 0.9, 1.0], rtol=0, atol=1e-15)
    assert r.t[-1] == 1.0
    np.testing.assert_allclose(r["V_C"], 1 - np.exp(-r.t), atol=1e-9)


def test_heated_room_48_hours_on_an_hourly_grid():
    m = lg.load_model("heated_room")
    default = lg.simulate(m, 48 * 3600.0)
    r = lg.simulate(m, 48 * 3600.0, dt=3600.0)
    assert len(r.t) == 49 and r.t[-1] == 48 * 3600.0
    assert not np.allclose(np.diff(default.t), 3600.0)  # the solver's own steps are uneven
    np.testing.assert_allclose(np.diff(r.t), 3600.0)
    # the grid interpolates the same trajectory the solver's steps give
    for name in r.states:
        np.testing.assert_allclose(r[name][-1], default[name][-1], rtol=1e-6)


def test_n_points_grid_with_both_sides_of_each_event():
    # a block pushed by F = 2 t against friction Fc = 2, Fs = 3: stuck until
    # F reaches 3 at t = 1.5, then U = (t^2 - 2.25) - 2 (t - 1.5)
    s = lg.System("block")
    s.force_source("F", "v", value=0.0)
    s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0)
    r = lg.simulate(s, 3.0, inputs={"F": lambda t: 2 * t}, n_points=7, rtol=1e-10, atol=1e-12)
    (te, label), = [e for e in r.events if "breaks" in e[1]] or [(None, None)]
    assert te == pytest.approx(1.5, abs=1e-9) and r.t[-1] == 3.0 and r.t[0] == 0.0
    grid = np.linspace(0.0, 3.0, 7)
    assert set(np.round(grid, 12)) <= set(np.round(r.t, 12))
    at = np.nonzero(r.t == te)[0]
    assert len(at) == 2  # the state just before and just after the switch
    assert len(r.t) == 7 + 2 - (1 if np.isclose(te, grid).any() else 0) or len(r.t) == 9
    exact = np.where(r.t < 1.5, 0.0, (r.t ** 2 - 2.25) - 2 * (r.t - 1.5))
    np.testing.assert_allclose(r["U_m"], exact, atol=1e-8)


def test_chapter4_figure_of_the_first_tenth_of_a_second_reaches_it():
    m = lg.load_model("eversion_robot", parameter_set="corrected")
    r = lg.simulate(m, 0.1, n_points=101)
    assert r.t[-1] == 0.1 and len(r.t) == 101 + 2 * r.n_events
    t_ev = r.events[0][0]
    k = np.nonzero(r.t == t_ev)[0]
    assert len(k) == 2 and r["U_m_ge"][k[1]] == 0.0  # after 'Fc stops': held at rest
    ref = lg.simulate(m, 0.1, t_eval=np.linspace(0.0, 0.1, 101))
    keep = np.isin(r.t, ref.t)
    keep[k] = False
    np.testing.assert_allclose(r.x[keep], ref.x, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("kw, what", [
    (dict(dt=0.0), "dt must be a positive finite number"),
    (dict(dt=-1.0), "dt must be a positive finite number"),
    (dict(dt=math.nan), "dt must be a positive finite number"),
    (dict(dt=math.inf), "dt must be a positive finite number"),
    (dict(dt="0.1"), "dt must be a positive finite number"),
    (dict(dt=True), "dt must be a positive finite number"),
    (dict(dt=1e-9), "dt=1e-09 gives 1e\\+09 points"),
    (dict(n_points=1), "n_points must be an integer from 2"),
    (dict(n_points=0), "n_points must be an integer from 2"),
    (dict(n_points=2.5), "n_points must be an integer from 2"),
    (dict(n_points=MAX_POINTS + 1), "n_points must be an integer from 2"),
    (dict(dt=0.1, n_points=5), "give one of t_eval, dt and n_points, not dt and n_points"),
    (dict(dt=0.1, t_eval=[0.0, 1.0]), "not t_eval and dt"),
])
def test_bad_grid_is_an_argument_error_naming_the_keyword(kw, what):
    with pytest.raises(ArgumentError, match=what):
        lg.simulate(_rc(), 1.0, **kw)


def test_csv_of_a_grid_run_has_units_and_even_rows(tmp_path):
    m = lg.load_model("eversion_robot", parameter_set="corrected")
    r = lg.simulate(m, 0.5, dt=0.01)
    r.to_csv(tmp_path / "r.csv")
    with open(tmp_path / "r.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "t [s]" and "U_m_ge [m/s]" in rows[0] and "F_K [N]" in rows[0]
    t = np.array([float(row[0]) for row in rows[1:]])
    assert t[-1] == 0.5 and len(t) == 51 + 2 * r.n_events
