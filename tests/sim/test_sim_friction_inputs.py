"""Stick-slip friction under time-varying inputs (issue 12, item 2).

Every event whose function depends on an input must be located however
the solver steps, also in a stuck mode without states; ``max_step`` holds
in every mode.  References are analytic (a single mass: ``m v' = F(t) -
Fc*sign(v)`` integrates in closed form) or a hand-written scipy
integration of the stick-slip equations (two masses and a spring).
"""

import math

import numpy as np
import pytest
import sympy as sp
from scipy import integrate, optimize

import lineargraph as lg
from lineargraph.sim.driver import SAMPLES_PER_PERIOD, event_resolution
from systems import free_mass

W = 2 * math.pi * 50  # the 50-Hz force of the issue


def sine_block(A=20.0, Fc=1.0, Fs=10.0, m=1.0):
    s = free_mass(F=f"{A}*sin(2*pi*50*t)", m=m, name="sine-driven block")
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=Fs)
    return s


def slip_velocity(t, t1, A=20.0, Fc=1.0, m=1.0, d=1.0, v1=0.0):
    """v(t) of ``m v' = A sin(W t) - d*Fc`` from ``v(t1) = v1``."""
    return v1 + (A / W * (math.cos(W * t1) - np.cos(W * t)) - d * Fc * (t - t1)) / m


def test_stuck_block_breaks_away_under_a_sine_force_at_the_analytic_time():
    r = lg.simulate(sine_block(), 0.05, rtol=1e-10, atol=1e-12)
    t1 = math.asin(10.0 / 20.0) / W  # 20 sin(100 pi t) = 10: t = 1/600 s
    assert t1 == pytest.approx(1 / 600, rel=1e-12)
    label = [e[1] for e in r.events]
    assert label[0] == "Ffr breaks away (+)" and label[1] == "Ffr stops"
    assert r.events[0][0] == pytest.approx(t1, rel=1e-9, abs=1e-12)
    before = r.t < r.events[0][0]  # (at the event there is a sample on each side)
    assert before.sum() >= 2 and np.all(r["U_m"][before] == 0.0)
    # stuck: the friction force is the whole applied force, within the static limit
    F = 20 * np.sin(W * r.t[before])
    np.testing.assert_allclose(r.branch("F_Ffr")[before], F, rtol=1e-9, atol=1e-9)
    assert np.all(np.abs(F) <= 10.0)
    # sliding forward from t1 until v = 0 again (analytic stop time)
    ts = np.linspace(t1 + 1e-9, 0.05, 50001)
    k = np.nonzero(slip_velocity(ts, t1) <= 0)[0][0]
    t2 = optimize.brentq(lambda tt: slip_velocity(tt, t1), ts[k - 1], ts[k])
    assert r.events[1][0] == pytest.approx(t2, rel=1e-8)
    slide = (r.t > t1) & (r.t < t2)
    assert slide.sum() > 10
    np.testing.assert_allclose(r["U_m"][slide], slip_velocity(r.t[slide], t1),
                               rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("max_step", [None, 1e-3])
def test_block_moves_whatever_max_step(max_step):
    """The issue's reproduction: one step, no event, a block that never moved."""
    r = lg.simulate(sine_block(), 1.0, max_step=max_step)
    assert r.n_events > 10 and r.events[0][1] == "Ffr breaks away (+)"
    assert r.events[0][0] == pytest.approx(1 / 600, rel=1e-9)
    assert np.abs(r["U_m"]).max() > 0.05


@pytest.mark.parametrize("max_step", [1e-3, 0.05])
def test_max_step_holds_in_every_mode_also_without_states(max_step):
    # stuck throughout (a constant force below Fs): the stuck mode has no state
    s = free_mass(F=0.5, m=1.0, name="block at rest")
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=2.0)
    r = lg.simulate(s, 1.0, max_step=max_step)
    assert r.n_events == 0 and np.all(r["U_m"] == 0.0)
    assert np.diff(r.t).max() <= max_step * (1 + 1e-9) and r.t[-1] == 1.0
    # switching between the stateless stuck mode and the sliding mode
    r = lg.simulate(sine_block(), 0.2, max_step=max_step)
    assert r.n_events > 4
    assert np.diff(r.t).max() <= max_step * (1 + 1e-9)
    # a model without states and without friction
    s = lg.System("divider"); s.voltage_source("Vs", "a", value="sin(t)")
    s.resistor("R1", "a", "b", 1.0); s.resistor("R2", "b", value=1.0)
    r = lg.simulate(s, 1.0, max_step=max_step)
    assert np.diff(r.t).max() <= max_step * (1 + 1e-9) and r.t[-1] == 1.0
    np.testing.assert_allclose(r.branch("V_R2"), np.sin(r.t) / 2, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("eps", [1e-6, 1e-9])
def test_force_grazing_the_static_limit_between_samples_is_caught(eps):
    """A sine whose peak exceeds Fs by a fraction eps is above it for a
    fraction ~sqrt(2 eps)/pi of its period, far less than a sample
    spacing (1/16 period): the excursion is still found."""
    Fs = 10.0
    A = Fs * (1 + eps)
    s = free_mass(F=f"{A!r}*sin(2*pi*50*t)", m=1.0, name="grazing")
    lg.friction.attach(s, "Ffr", "v", Fc=9.0, Fs=Fs)
    r = lg.simulate(s, 0.04, rtol=1e-10, atol=1e-12)
    t1 = math.asin(Fs / A) / W
    assert r.events[0][1] == "Ffr breaks away (+)"
    assert r.events[0][0] == pytest.approx(t1, abs=2e-7 / 50)
    # just below the limit: never moves
    s.set_values(F=f"{Fs * (1 - eps)!r}*sin(2*pi*50*t)")
    r = lg.simulate(s, 0.04)
    assert r.n_events == 0 and np.all(r["U_m"] == 0.0)


def test_polynomial_force_grazing_the_limit_is_caught():
    # F = Fs + 1e-6 - 100 (t - 0.37)^2 exceeds Fs only on 0.37 +- 1e-4
    s = free_mass(F="10.000001 - 100*(t - 0.37)**2", m=1.0, name="parabola")
    lg.friction.attach(s, "Ffr", "v", Fc=9.0, Fs=10.0)
    r = lg.simulate(s, 1.0, rtol=1e-10, atol=1e-12)
    assert r.events[0][1] == "Ffr breaks away (+)"
    assert r.events[0][0] == pytest.approx(0.37 - 1e-4, abs=1e-9)


T = sp.Symbol("t")


@pytest.mark.parametrize("force", [
    "20*Heaviside(t - 0.3) - 20*Heaviside(t - 0.3001)",
    sp.Piecewise((20, (T >= 0.3) & (T < 0.3001)), (0, True)),
])
def test_short_force_pulse_breaks_the_block_away(force):
    """A 0.1-ms pulse of 20 N (Fs = 10) in a 1-s run: break-away at 0.3 s,
    then v(0.3001) = (20 - Fc) * 1e-4 / m, stopping v/Fc later."""
    s = free_mass(F=0.0, m=1.0, name="pulse")
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=10.0)
    r = lg.simulate(s, 1.0, inputs={"F": force}, rtol=1e-10, atol=1e-13)
    assert [e[1] for e in r.events] == ["Ffr breaks away (+)", "Ffr stops"]
    assert r.events[0][0] == pytest.approx(0.3, abs=1e-9)
    v1 = 19.0 * 1e-4
    assert r.events[1][0] == pytest.approx(0.3001 + v1 / 1.0, rel=1e-6)
    assert np.abs(r["U_m"]).max() == pytest.approx(v1, rel=1e-5)


def test_two_friction_elements_with_different_inputs():
    """Two separate blocks in one system: the second breaks away while the
    first slides (a stuck mode with states), at its own analytic time."""
    s = lg.System("two blocks")
    s.force_source("F1", "v1", value="20*sin(2*pi*50*t)"); s.mass("m1", "v1", value=1.0)
    s.force_source("F2", "v2", value="3*t**2"); s.mass("m2", "v2", value=2.0)
    lg.friction.attach(s, "Ff1", "v1", Fc=1.0, Fs=10.0)
    lg.friction.attach(s, "Ff2", "v2", Fc=0.5, Fs=0.75)
    r = lg.simulate(s, 0.6, rtol=1e-10, atol=1e-12)
    first = {}
    for tt, label in r.events:
        first.setdefault(label, tt)
    assert first["Ff1 breaks away (+)"] == pytest.approx(1 / 600, rel=1e-9)
    tb = math.sqrt(0.75 / 3)
    assert first["Ff2 breaks away (+)"] == pytest.approx(tb, rel=1e-9)
    after = r.t > tb + 1e-9
    tt = r.t[after]
    np.testing.assert_allclose(r["U_m2"][after], ((tt ** 3 - tb ** 3) - 0.5 * (tt - tb)) / 2.0,
                               rtol=1e-6)
    assert np.all(r["U_m2"][r.t < tb] == 0.0)


def test_callable_input_breaks_away_with_max_step():
    s = free_mass(F=0.0, m=1.0, name="block")
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=10.0)
    r = lg.simulate(s, 0.05, inputs={"F": lambda t: 20 * math.sin(W * t)}, max_step=1e-3,
                    rtol=1e-10, atol=1e-12)
    assert r.events[0][1] == "Ffr breaks away (+)"
    assert r.events[0][0] == pytest.approx(1 / 600, rel=1e-9)


def test_sliding_block_stop_under_a_fast_force_is_found():
    """A block sliding at v0 under F = -A sin(W t): its velocity dips to 0
    within the first half period (analytic time) and would rise again."""
    s = sine_block(A=-20.0, Fc=1.0, Fs=30.0)
    v0 = 0.1
    r = lg.simulate(s, 0.02, x0=[v0], rtol=1e-10, atol=1e-12)

    def v(tt):
        return slip_velocity(tt, 0.0, A=-20.0, v1=v0)

    ts = np.linspace(0.0, 0.02, 20001)
    k = np.nonzero(v(ts) <= 0)[0][0]
    t2 = optimize.brentq(v, ts[k - 1], ts[k])
    assert r.events[0][1] == "Ffr stops"
    assert r.events[0][0] == pytest.approx(t2, rel=1e-8)
    # stuck afterwards: |F| = 20 < Fs = 30
    assert r.n_events == 1 and np.all(r["U_m"][r.t > r.events[0][0]] == 0.0)


def test_event_resolution_of_input_forms():
    t = sp.Symbol("t")
    dt, br = event_resolution([20 * sp.sin(2 * sp.pi * 50 * t), sp.cos(2 * sp.pi * 7 * t)], 1.0)
    assert dt == pytest.approx(1 / (50 * SAMPLES_PER_PERIOD), rel=1e-12) and br == []
    dt, _ = event_resolution([sp.sin(t ** 2)], 10.0)  # chirp: fastest rate 2 t = 20 rad/s
    assert dt == pytest.approx(2 * math.pi / 20 / SAMPLES_PER_PERIOD, rel=1e-3)
    dt, _ = event_resolution([sp.exp(-t / 1e-3)], 1.0)
    assert dt == pytest.approx(1e-3 / SAMPLES_PER_PERIOD, rel=1e-12)
    _, br = event_resolution([sp.Heaviside(t - 0.25) + sp.Piecewise((1, t > 0.5), (0, True))
                              + sp.Abs(t - 0.75)], 1.0)
    assert br == pytest.approx([0.25, 0.5, 0.75], abs=1e-12)
    assert event_resolution([2.0], 1.0) == (math.inf, [])
    assert event_resolution([lambda tt: tt], 1.0, max_step=1e-3) == (1e-3, [])


# --------------------------------------------------- two masses, a spring, a ramp
M1, M2, K0, K, B, C, FC, FS = 1.0, 0.5, 40.0, 10.0, 0.8, 1.0, 1.0, 1.5


def two_mass_system():
    """A block m1 with friction on a wall spring k0, pushed by a ramp force,
    coupled by a spring k to a second mass m2 with a damper to the wall."""
    s = lg.System("two masses and a spring")
    s.force_source("F", "v1", value=f"{C}*t")
    s.mass("m1", "v1", value=M1)
    s.spring("k0", "v1", value=K0)
    s.spring("k", "v1", "v2", value=K)
    s.mass("m2", "v2", value=M2)
    s.damper("b", "v2", value=B)
    lg.friction.attach(s, "Ffr", "v1", Fc=FC, Fs=FS)
    return s


def two_mass_reference(t_end):
    """Hand-written stick-slip integration with scipy's solve_ivp: states
    ``(x1, x2, v1, v2)``; stuck: ``v1 = 0`` until ``|F_net| = Fs``; sliding:
    until ``v1 = 0``, then stuck if the net force is within Fs.  Returns
    ``(t -> (v1, v2), events)``."""
    pieces, events = [], []
    t0, y, mode = 0.0, np.zeros(4), "stuck"

    def net(t, y):
        return C * t - K0 * y[0] - K * (y[0] - y[1])

    def m2(y):
        return (K * (y[0] - y[1]) - B * y[3]) / M2

    while t0 < t_end:
        if mode == "stuck":
            def rhs(t, y):
                return [0.0, y[3], 0.0, m2(y)]
            ev = [lambda t, y: net(t, y) - FS, lambda t, y: net(t, y) + FS]
            ev[0].direction, ev[1].direction = 1, -1
        else:
            d = 1.0 if mode == "+" else -1.0

            def rhs(t, y, d=d):
                return [y[2], y[3], (net(t, y) - d * FC) / M1, m2(y)]
            ev = [lambda t, y: y[2]]
            ev[0].direction = -d
        for e in ev:
            e.terminal = True
        sol = integrate.solve_ivp(rhs, (t0, t_end), y, events=ev, dense_output=True,
                                  rtol=1e-11, atol=1e-13, max_step=1e-2)
        pieces.append((t0, sol.t[-1], sol.sol, mode))
        if sol.status != 1:
            break
        t0 = sol.t[-1]
        y = sol.y[:, -1].copy()
        if mode == "stuck":
            mode = "+" if net(t0, y) > 0 else "-"
            events.append((t0, "break"))
        else:
            y[2] = 0.0
            mode = "stuck" if abs(net(t0, y)) < FS else ("+" if net(t0, y) > 0 else "-")
            events.append((t0, "stop"))

    def at(tt):
        out = np.empty((len(tt), 2))
        for i, ti in enumerate(tt):
            for a, b, f, m in pieces:
                if a <= ti <= b:
                    y = f(ti)
                    out[i] = (0.0 if m == "stuck" else y[2], y[3])
                    break
        return out
    return at, events


def test_two_masses_springs_ramp_against_a_scipy_reference():
    t_end = 8.0
    r = lg.simulate(two_mass_system(), t_end, rtol=1e-10, atol=1e-12)
    at, ref_events = two_mass_reference(t_end)
    assert len(ref_events) >= 5  # break, stop, break, ... (stick-slip)
    assert len(r.events) == len(ref_events)
    for (t_lg, label), (t_ref, kind) in zip(r.events, ref_events):
        assert t_lg == pytest.approx(t_ref, abs=1e-7)
        assert ("breaks away" in label) == (kind == "break")
    assert r.events[0][0] == pytest.approx(FS / C, rel=1e-9)  # springs slack until then
    ref = at(r.t)
    np.testing.assert_allclose(r["U_m1"], ref[:, 0], atol=1e-7)
    np.testing.assert_allclose(r["U_m2"], ref[:, 1], atol=1e-7)


def test_step_to_exactly_the_static_limit_breaks_away_at_the_step():
    """F steps to exactly Fs at 0.01 s (|F| >= Fs breaks away): the event
    is at the step, not at the next sample where F is on the level."""
    s = free_mass(F="0.5*Heaviside(t - 0.01)", m=1.0, name="step to the limit")
    lg.friction.attach(s, "Ffr", "v", Fc=0.1, Fs=0.5)
    r = lg.simulate(s, 1.0, rtol=1e-10, atol=1e-12)
    assert r.events[0][1] == "Ffr breaks away (+)"
    assert r.events[0][0] == pytest.approx(0.01, abs=1e-12)
    after = r.t > 0.01 + 1e-9
    np.testing.assert_allclose(r["U_m"][after], 0.4 * (r.t[after] - 0.01), rtol=1e-7)
