"""Property test: stick-slip friction under random time-varying forces.

A block (mass ``m``, an optional damper ``b`` to the wall) with a friction
element (``Fc <= Fs``) is pushed by a random force ``F(t)``, a sum of
sines of random frequency, amplitude and phase, steps (``Heaviside``) and
a ramp.  Starting at rest, the block is stuck while ``|F| < Fs`` (the
damper carries nothing at zero velocity), so, against an independent
reference computed from ``F`` alone with numpy (dense sampling, brentq on
each sign change):

* the first break-away is at the first root of ``|F(t)| = Fs`` (and in the
  direction of ``F`` there), or there is none and the block never moves;
* wherever the result has the block stuck (two consecutive samples with
  velocity exactly 0), ``|F| <= Fs`` at every densely sampled time between
  them: no stuck interval holds a net force above the static limit.

Counts: 20 examples by default, 300 under ``LINEARGRAPH_FULL=1``.
Hypothesis runs with ``derandomize=True`` and no example database (the
conventions of :mod:`test_oracle_properties`), so every run draws the
same examples.
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from scipy import optimize

import lineargraph as lg

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")
N_EXAMPLES = 300 if FULL else 20
T_END = 1.0
COMMON = dict(derandomize=True, database=None, deadline=None, print_blob=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
if FULL:
    COMMON["phases"] = (Phase.explicit, Phase.reuse, Phase.generate)

#: reference grid: points over the horizon (about 3000 per period of the fastest sine)
GRID = 100_001


def _num(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False).map(lambda v: round(v, 6))


sine = st.tuples(st.just("sin"), _num(0.5, 30.0), _num(0.5, 20.0), _num(0.0, 2 * math.pi))
step = st.tuples(st.just("step"), _num(0.01, 0.99), _num(-15.0, 15.0))
ramp = st.tuples(st.just("ramp"), _num(-30.0, 30.0))


@st.composite
def cases(draw):
    terms = draw(st.lists(st.one_of(sine, step, ramp), min_size=1, max_size=4))
    Fs = draw(_num(0.5, 15.0))
    Fc = round(Fs * draw(_num(0.2, 1.0)), 6)
    m = draw(_num(0.1, 5.0))
    b = draw(st.one_of(st.just(0.0), _num(0.01, 2.0)))
    return terms, Fc, Fs, m, b


def force_text(terms):
    """F(t) as the package reads it."""
    parts = []
    for term in terms:
        if term[0] == "sin":
            _, f, A, phi = term
            parts.append(f"{A!r}*sin(2*pi*{f!r}*t + {phi!r})")
        elif term[0] == "step":
            _, t0, a = term
            parts.append(f"{a!r}*Heaviside(t - {t0!r})")
        else:
            parts.append(f"{term[1]!r}*t")
    return " + ".join(parts)


def force(terms, t):
    """F(t) evaluated independently with numpy (Heaviside(0) = 1/2, as sympy's)."""
    t = np.asarray(t, dtype=float)
    out = np.zeros_like(t)
    for term in terms:
        if term[0] == "sin":
            _, f, A, phi = term
            out = out + A * np.sin(2 * np.pi * f * t + phi)
        elif term[0] == "step":
            _, t0, a = term
            out = out + a * np.heaviside(t - t0, 0.5)
        else:
            out = out + term[1] * t
    return out


def first_root(h, lo, hi):
    """The first t in [lo, hi] with h(t) >= 0, given h(lo) < 0 <= h(hi):
    brentq on a sign change, bisection when h(hi) is exactly 0 (a plateau
    on the level, e.g. a step to exactly Fs)."""
    if h(hi) > 0:
        return optimize.brentq(h, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    while lo < 0.5 * (lo + hi) < hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if h(mid) >= 0 else (mid, hi)
    return hi


def first_breakaway(terms, Fs):
    """``(t, exact)``: the first time on [0, T_END] where |F(t)| reaches
    Fs (None if never) by dense sampling, brentq on the first sign change
    (``exact`` True) and, before it, a bounded maximisation of |F| around
    each sampled local maximum below Fs (a touch or a crossing and return
    between two grid points; ``exact`` False: a tangent's time is known to
    about the square root of the rounding)."""
    ts = np.linspace(0.0, T_END, GRID)
    a = np.abs(force(terms, ts))
    g = a - Fs
    if g[0] >= 0:
        return 0.0, True
    k = np.nonzero(g >= 0)[0]
    first = None
    if k.size:
        k = k[0]
        first = (first_root(lambda tt: abs(float(force(terms, tt))) - Fs, ts[k - 1], ts[k]),
                 True)
    peaks = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    for p in peaks:
        if first is not None and ts[p - 1] >= first[0]:
            break
        res = optimize.minimize_scalar(lambda tt: -abs(float(force(terms, tt))),
                                       bounds=(ts[p - 1], ts[p + 1]), method="bounded",
                                       options=dict(xatol=1e-13))
        if -res.fun >= Fs:  # reaches Fs between two grid points: its first root before the peak
            def h(tt):
                return abs(float(force(terms, tt))) - Fs
            return first_root(h, ts[p - 1], float(res.x)), -res.fun - Fs > 1e-9 * Fs
    return first


def system(terms, Fc, Fs, m, b):
    s = lg.System("randomly pushed block")
    s.force_source("F", "v", value=force_text(terms))
    s.mass("m", "v", value=m)
    if b:
        s.damper("b", "v", value=b)
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=Fs)
    return s


@settings(max_examples=N_EXAMPLES, **COMMON)
@given(cases())
def test_breakaway_and_sticking_match_the_force(case):
    terms, Fc, Fs, m, b = case
    r = lg.simulate(system(*case), T_END, rtol=1e-8, atol=1e-11, max_wall_time=60.0)
    U = r["U_m"]
    ref = first_breakaway(terms, Fs)
    tb, exact = ref if ref is not None else (None, True)
    if tb is None:
        assert r.n_events == 0 and np.all(U == 0.0), force_text(terms)
    elif tb > 0:
        assert r.events, (force_text(terms), f"no event; |F| reaches Fs at t={tb}")
        t_ev, label = r.events[0]
        assert "breaks away" in label, (force_text(terms), r.events[:3])
        assert t_ev == pytest.approx(tb, abs=1e-9 if exact else 1e-6), \
            (force_text(terms), r.events[:3])
        near = force(terms, [t_ev - 1e-9, t_ev, t_ev + 1e-9])  # (a step: F jumps at t_ev)
        sign = "(+)" if near[np.argmax(np.abs(near))] > 0 else "(-)"
        assert label.endswith(sign)
        assert np.all(U[r.t < t_ev] == 0.0)
    # every stuck interval: |F| <= Fs throughout (dense independent samples)
    stuck = np.nonzero((U[:-1] == 0.0) & (U[1:] == 0.0))[0]
    worst = 0.0
    for i in stuck:
        a, c = r.t[i], r.t[i + 1]
        if c > a:
            ts = np.linspace(a, c, 201)[:-1]  # (at a break-away by a step, F jumps at c)
            worst = max(worst, float(np.abs(force(terms, ts)).max()) - Fs)
    assert worst <= 1e-9 * max(1.0, Fs), (force_text(terms), worst)
