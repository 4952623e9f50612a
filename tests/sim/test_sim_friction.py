"""Hybrid stick-slip friction against analytic solutions, and chapter 4."""

import math

import numpy as np
import pytest

import lineargraph as lg
from systems import chapter4, free_mass


def test_breakaway_under_force_ramp_at_static_limit():
    c, Fs, Fc, m = 2.0, 3.0, 2.0, 1.0
    s = free_mass(F=f"{c}*t", m=m, name="block")
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=Fs)
    r = lg.simulate(s, 3.0, rtol=1e-10, atol=1e-12)
    assert [e[1] for e in r.events] == ["Ffr breaks away (+)"]
    tb = r.events[0][0]
    assert tb == pytest.approx(Fs / c, rel=1e-9)
    before = r.t < tb  # (at tb itself there is a sample on each side of the switch)
    assert np.all(r["U_m"][before] == 0.0)  # exactly stuck
    np.testing.assert_allclose(r.branch("F_Ffr")[before], c * r.t[before], rtol=1e-9, atol=1e-12)
    # after: m v' = c t - Fc from v(tb) = 0
    after = r.t > tb
    tt = r.t[after]
    exact = (c * (tt ** 2 - tb ** 2) / 2 - Fc * (tt - tb)) / m
    np.testing.assert_allclose(r["U_m"][after], exact, rtol=1e-7)


def test_callable_input_and_t_eval_across_a_switch():
    s = free_mass(F=0.0, m=1.0, name="block")
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0)
    te = np.linspace(0.0, 3.0, 7)
    r = lg.simulate(s, 3.0, inputs={"F": lambda t: 2 * t}, t_eval=te, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(r.t, te)
    exact = np.where(te < 1.5, 0.0, (te ** 2 - 2.25) - 2 * (te - 1.5))
    np.testing.assert_allclose(r["U_m"], exact, atol=1e-8)


def test_sliding_block_stops_at_analytic_time_and_stays():
    m, v0, Fc = 2.0, 1.0, 1.0
    s = lg.System("slide"); s.mass("m", "v", value=m)
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=1.5, Bv=0.0)
    r = lg.simulate(s, 5.0, x0=[v0])
    assert len(r.events) == 1 and r.events[0][1] == "Ffr stops"
    assert r.events[0][0] == pytest.approx(m * v0 / Fc, rel=1e-9)
    late = r.t > m * v0 / Fc
    assert np.all(r["U_m"][late] == 0.0)
    np.testing.assert_allclose(r.branch("F_Ffr")[late], 0.0, atol=1e-12)
    np.testing.assert_allclose(r["U_m"][~late], v0 - Fc / m * r.t[~late], atol=1e-9)


def test_viscous_and_coulomb_stop_time():
    # m v' = -Fc - Bv v  ->  t_stop = m/Bv * ln(1 + Bv v0 / Fc)
    m, v0, Fc, Bv = 1.0, 2.0, 0.5, 0.7
    s = lg.System("slide"); s.mass("m", "v", value=m)
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Bv=Bv)
    r = lg.simulate(s, 10.0, x0=[v0], rtol=1e-10, atol=1e-12)
    assert r.events[0][0] == pytest.approx(m / Bv * math.log(1 + Bv * v0 / Fc), rel=1e-8)
    assert r.n_events == 1


def test_mass_spring_coulomb_loses_4Fc_over_k_per_cycle_and_stops_in_band():
    m, k, Fc = 1.0, 100.0, 1.0
    x0 = -0.1
    s = lg.System("mass-spring"); s.mass("m", "v", value=m); s.spring("k", "v", value=k)
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=Fc)
    r = lg.simulate(s, 10.0, x0={"F_k": k * x0}, rtol=1e-10, atol=1e-12)
    half = math.pi * math.sqrt(m / k)
    times = [e[0] for e in r.events]
    # turning points every half period; amplitude falls by 2Fc/k per half cycle
    turning = [x0]
    for te in times:
        i = np.searchsorted(r.t, te)
        turning.append(r["F_k"][i] / k)
    np.testing.assert_allclose(times, half * np.arange(1, len(times) + 1), rtol=1e-8)
    amps = np.abs(turning)
    np.testing.assert_allclose(amps[:-2] - amps[2:], 4 * Fc / k, atol=1e-9)  # per full cycle
    # it stops at the first turning point inside the band |x| <= Fs/k and stays
    assert abs(turning[-1]) <= Fc / k
    assert all(abs(x) > Fc / k for x in turning[:-1])
    n_cycles_expected = math.ceil((abs(x0) - Fc / k) / (2 * Fc / k))
    assert len(times) == n_cycles_expected
    assert np.all(r["U_m"][r.t > times[-1]] == 0.0)


def test_stribeck_breaks_at_static_and_slides_lower():
    s = free_mass(F="t", m=1.0, name="block")
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=2.0, vs=0.01)
    r = lg.simulate(s, 4.0)
    assert r.events[0][0] == pytest.approx(2.0, rel=1e-9)
    F = r.branch("F_Ffr")
    assert F[-1] == pytest.approx(1.0, rel=1e-6)  # Stribeck term decayed at speed


def test_smooth_option_is_an_ode_without_events():
    s = lg.System("slide"); s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, smooth=1e-3)
    r = lg.simulate(s, 3.0, x0=[1.0])
    assert r.n_events == 0 and abs(r["U_m"][-1]) < 1e-3  # creeps to ~0, never exactly 0


def test_bad_friction_values():
    s = lg.System(); s.mass("m", "v", value=1.0)
    with pytest.raises(lg.ParameterError, match="Fs=1.0 is below the Coulomb level Fc=2.0"):
        lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=1.0)
    assert "Ffr" not in s.elements
    with pytest.raises(lg.ArgumentError, match="unknown keyword"):
        lg.friction.attach(s, "Ffr", "v", Fc=2.0, mu=0.3)
    s.capacitor("C", "e")
    with pytest.raises(lg.ElementError, match="translational or rotational"):
        lg.friction.attach(s, "Fe", "e", Fc=1.0)


def test_chapter4_plain_model_unchanged():
    m = chapter4().state_model()
    c = m.variables.counts
    assert m.order == 4 and [str(x) for x in m.states] == ["i_L", "U_m_ac", "F_K", "U_m_ge"]
    assert (c.B, c.N, c.S) == (22, 13, 3)


def test_chapter4_with_friction_5s_without_chattering():
    s = chapter4()
    r = lg.simulate(s, 5.0)
    # Events: after each stop the element sticks while the active channel winds the spring
    # up by 2*(Fs - Fc) = 2 N (the slip overshoot), i.e. for 2*(Fs - Fc)/(K*U_ac) = 0.48 s at
    # U_ac = 4.1 mm/s; so at most two events per 0.48 s cycle, plus the first stop.
    U_ac = r["U_m_ac"][-1]
    period = 2 * (12.999 - 11.999) / (1e3 * U_ac)
    assert 2 <= r.n_events <= 2 * math.ceil(5.0 / period) + 2
    # Steps: each event restarts the solver, which needs some 10-20 steps to grow its step
    # from ~1e-6 s back to the 0.1-s scale (growth is bounded per step), plus ~100 steps for
    # the start-up transients; so 100 + 40 per event.  Chattering at v = 0 (the thesis'
    # DUm band) would cost thousands of steps or events instead.
    assert r.n_steps <= 100 + 40 * r.n_events
    # stick phases have the growing element's velocity exactly 0; the friction force
    # stays within the static limit there and equals Fc while sliding forward
    U = r["U_m_ge"]
    F = r.branch("F_Fc")
    stuck = U == 0.0
    assert stuck.any() and (~stuck).any()
    assert np.all(np.abs(F[stuck]) <= 12.999 + 1e-9)
    np.testing.assert_allclose(F[U > 0], 11.999)
    assert 3e-3 < U_ac < 5e-3


def test_thesis_code_never_sticks():
    import importlib
    import os
    import sys

    from helpers import ROOT
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    sys.path.insert(0, os.path.join(ROOT, "models"))
    tf = importlib.import_module("thesis_figures")
    th = tf.run_thesis(tf.thesis_whole_rhs(1 / 200), 5.0, 4, tf.ODE45_4)
    assert not np.any(np.abs(th.y[3][1:]) < 1e-6)  # its DUm band is never entered
    assert th.y[1, -1] == pytest.approx(-9.2, abs=0.01)  # steady sliding: Fc - A*Ps
    assert th.y[0, -1] == pytest.approx(25.17, abs=0.01)  # "a little over 20 A"


def test_friction_metadata_round_trips_through_json():
    s = chapter4()
    s2 = lg.System.from_json(s.to_json())
    assert lg.friction.elements(s2) == lg.friction.elements(s)
    assert lg.friction.elements(s.copy())["Fc"].static == lg.friction.elements(s)["Fc"].static


def _two_blocks_by_hand(F, m1, m2, b, Fc, Fs, t_end):
    """Block 1 (driven by F(t), viscous b to the ground) carries block 2 with
    Coulomb/static friction between them, integrated by hand: sliding,
    ``m1 v1' = F - b v1 - Ff``, ``m2 v2' = Ff`` with ``Ff = -Fc sign(v2 - v1)``
    the force on block 2; stuck, both at ``v``, ``(m1 + m2) v' = F - b v``,
    and the force that holds block 2 is ``m2 v'``."""
    from scipy.integrate import solve_ivp

    t, x, stuck, d, events, pieces = 0.0, np.zeros(2), True, 0.0, [], []
    while t < t_end:
        if stuck:
            def f(tt, y):
                a = (F(tt) - b * y[0]) / (m1 + m2)
                return [a, a]

            def hold(tt, y):  # |m2 a| reaches Fs
                return Fs - abs(m2 * (F(tt) - b * y[0]) / (m1 + m2))
            ev = hold
        else:
            def f(tt, y, d=d):
                return [(F(tt) - b * y[0] + d * Fc) / m1, -d * Fc / m2]

            def ev(tt, y, d=d):  # the relative velocity returns to zero
                return d * (y[1] - y[0])
        ev.terminal, ev.direction = True, -1
        sol = solve_ivp(f, (t, t_end), x, method="LSODA", rtol=1e-11, atol=1e-13, events=ev,
                        dense_output=True, max_step=0.01)
        pieces.append((t, sol.t[-1], sol.sol))
        if not len(sol.t_events[0]):
            break
        t = float(sol.t_events[0][0]); x = sol.sol(t)
        events.append(t)
        if stuck:
            a = (F(t) - b * x[0]) / (m1 + m2)
            stuck, d = False, (1.0 if m2 * a > 0 else -1.0)
            # sliding: block 2 lags, so the relative velocity takes the sign of -a
            d = -d
        else:
            x = np.array([x[0], x[0]])
            a = (F(t) - b * x[0]) / (m1 + m2)
            if abs(m2 * a) < Fs:
                stuck = True
            else:
                d = -1.0 if m2 * a > 0 else 1.0  # stops and slides on the other way

    def at(tt):
        for t0, t1, fn in pieces:
            if t0 <= tt <= t1:
                return fn(tt)
    return at, events


def test_friction_between_two_moving_bodies_against_a_hand_integration():
    """A friction element between two masses (not to the ground): stuck, the
    two bodies move together, one mass is dependent storage driven by the
    stuck element (an across source of value 0, whose derivative is zero)."""
    s = lg.System("two blocks")
    s.force_source("F", "v1", value="3*sin(2*t)")
    s.mass("m1", "v1", value=1.0)
    s.mass("m2", "v2", value=0.5)
    s.damper("b", "v1", value=0.3)
    lg.friction.attach(s, "Fr", "v2", "v1", Fc=0.4, Fs=0.6)
    grid = np.linspace(0.0, 6.0, 601)
    r = lg.simulate(s, 6.0, rtol=1e-10, atol=1e-12, t_eval=grid)
    at, events = _two_blocks_by_hand(lambda t: 3 * np.sin(2 * t), 1.0, 0.5, 0.3, 0.4, 0.6, 6.0)
    assert len(r.events) == len(events) >= 3
    for (tr, _), te in zip(r.events, events):
        assert abs(tr - te) < 1e-7
    X = np.array([at(tt) for tt in r.t])
    for j, name in enumerate(["U_m1", "U_m2"]):
        assert np.max(np.abs(r[name] - X[:, j])) < 1e-6 * np.ptp(X[:, j])


def test_params_keep_the_static_limit_above_the_coulomb_level():
    """``params=`` is checked as ``set_values`` checks: ``Fs >= Fc``; a static
    limit that was not declared follows the Coulomb level."""
    from lineargraph.export.hybrid import describe

    s = lg.load_model("eversion_robot")  # Fc = 11.999, Fs = 12.999
    with pytest.raises(lg.ParameterError, match="'Fc'.*Fc_static=12.999.*below.*Fc=14"):
        lg.simulate(s, 0.01, params={"Fc": 14.0})
    with pytest.raises(lg.ParameterError, match="'Fc'.*Fc_static=5"):
        lg.simulate(s, 0.01, params={"Fc_static": 5.0})
    with pytest.raises(lg.ParameterError, match="'Fc'.*below"):
        describe(s, params={"Fc": 14.0})
    # undeclared Fs: it is Fc, also when Fc is given (a block pushed by 1.5 N, Fc 1 -> 2)
    b = lg.System("block"); b.force_source("F", "v", value=1.5); b.mass("m", "v", value=1.0)
    lg.friction.attach(b, "Ffr", "v", Fc=1.0)
    assert lg.simulate(b, 1.0)["U_m"][-1] == pytest.approx(0.5, rel=1e-6)
    assert np.all(lg.simulate(b, 1.0, params={"Ffr": 2.0})["U_m"] == 0.0)
    d = describe(b, params={"Ffr": 2.0})
    assert {p.name: p.value for p in d.parameters}["Ffr_static"] == 2.0
