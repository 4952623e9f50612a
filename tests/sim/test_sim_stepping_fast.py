"""Issue 14: the integration loop's two shortcuts change no number.

* An event affine in the state (a linear mode's sliding velocity or
  constraint force) is bounded over each step from the dense output's
  polynomial (``stepping._quiet_events``): a step where it provably stays
  off its level is not sampled.  What the search finds is the same as
  without the bound, bit for bit, and an excursion across the level and
  back inside one step is still found.
* The implicit solvers' dense LU goes to LAPACK directly
  (``stepping._DirectLU``): the same steps to the last bit, scipy's errors
  and warnings where scipy would give them.
"""

import math
import os
import sys
import warnings

import numpy as np
import pytest
from scipy import integrate
from scipy.linalg import LinAlgWarning
from scipy.integrate._ivp.radau import RadauDenseOutput
from scipy.integrate._ivp.rk import RkDenseOutput

import lineargraph as lg
from lineargraph.numeric.compiled import linear_function
from lineargraph.sim import stepping

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "models"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import eversion_robot as ch4  # noqa: E402  (this tree's model files)
from test_sim_linear_modes import SYSTEMS  # noqa: E402


def _events(rng, n, m):
    """``m`` affine events of an ``n``-state model, as the engines make them."""
    out = []
    for j in range(m):
        kind = ("stop", "break+", "break-")[j % 3]
        f = linear_function(rng.normal(size=(1, n)), rng.normal(size=1) * 0.1)
        out.append((stepping.event_function(f, kind, level=0.05), (-1, 1, -1)[j % 3]))
    return out


def _plain(evs):
    """The same events without their affine form (never bounded)."""
    return [((lambda t, x, g=g: g(t, x)), d) for g, d in evs]


def _search(evs, sol, t0, t1, bounded):
    g_old = [e[0](t0, sol(t0)) for e in evs]
    g_new = [e[0](t1, sol(t1)) for e in evs]
    return stepping._first_event(evs, sol, t0, t1, g_old, g_new, (math.inf, ()),
                                 stepping._event_bounds(evs) if bounded else None)


@pytest.mark.parametrize("small", [32, 0])  # the bound in floats, in numpy
@pytest.mark.parametrize("output", [RadauDenseOutput, RkDenseOutput])
def test_bounded_search_finds_what_the_sampled_one_finds(output, small, monkeypatch):
    """Random steps (a state far from or near the events' levels, small and
    large polynomial parts): the same event and time, bit for bit; some
    steps bounded away, some with events (crossings and excursions)."""
    monkeypatch.setattr(stepping, "_SMALL_BOUNDS", small)
    rng = np.random.default_rng(7)
    quiet = found = excursions = 0
    for trial in range(600):
        n = int(rng.integers(1, 6))
        evs = _events(rng, n, int(rng.integers(1, 4)))
        t0, h = float(rng.uniform(0, 3)), float(10 ** rng.uniform(-4, -1))
        Q = rng.normal(size=(n, 3)) * 10 ** rng.uniform(-4, 0.5)
        if output is RkDenseOutput:  # y = y_old + h Q @ p there
            Q /= h
        sol = output(t0, t0 + h, rng.normal(size=n) * 0.3, Q)
        ref = _search(_plain(evs), sol, t0, t0 + h, bounded=False)
        got = _search(evs, sol, t0, t0 + h, bounded=True)
        assert got == ref, trial
        flags = stepping._quiet_events(stepping._event_bounds(evs), sol,
                                       [e[0](t0, sol(t0)) for e in evs],
                                       [e[0](t0 + h, sol(t0 + h)) for e in evs])
        quiet += all(flags)
        if ref is not None:
            found += 1
            assert not flags[ref[1]]  # never bounded away where an event is found
            i = ref[1]
            g0, g1 = evs[i][0](t0, sol(t0)), evs[i][0](t0 + h, sol(t0 + h))
            excursions += (g0 < 0) == (g1 < 0)
    assert quiet > 100 and found > 50 and excursions > 0, (quiet, found, excursions)


def test_an_excursion_inside_one_step_is_found_by_the_bounded_search():
    """x(s) = -1e-3 + 8e-3 s (1 - s) rises above 0 and falls back inside
    the step (both ends below the level, 1e-3 above it at s = 1/2): the
    break-away is the first root of the polynomial."""
    c = 1.0
    # x(s) = y_old + q1 s + q2 s^2 + q3 s^3 with x(0) = x(1) = -1e-3, max 1e-3 at s = 1/2
    y_old, q1, q2 = -1e-3, 8e-3, -8e-3
    sol = RadauDenseOutput(2.0, 2.5, np.array([y_old]), np.array([[q1, q2, 0.0]]))
    f = linear_function([[c]], [0.0])
    evs = [(stepping.event_function(f, "break+", level=0.0), 1)]
    flags = stepping._quiet_events(stepping._event_bounds(evs), sol, [y_old], [y_old])
    assert flags == [False]
    tr, i = _search(evs, sol, 2.0, 2.5, bounded=True)
    s1 = (1 - math.sqrt(1 - 4 * 1e-3 / 8e-3)) / 2  # -1e-3 + 8e-3 s - 8e-3 s^2 = 0
    assert i == 0 and tr == pytest.approx(2.0 + 0.5 * s1, abs=1e-12)
    assert (tr, i) == _search(_plain(evs), sol, 2.0, 2.5, bounded=False)
    # the same polynomial a little lower stays below the level: nothing, and bounded
    sol = RadauDenseOutput(2.0, 2.5, np.array([-3e-3]), np.array([[q1, q2, 0.0]]))
    assert _search(evs, sol, 2.0, 2.5, bounded=True) is None
    sol = RadauDenseOutput(2.0, 2.5, np.array([-2e-2]), np.array([[q1, q2, 0.0]]))
    assert stepping._quiet_events(stepping._event_bounds(evs), sol, [-2e-2], [-2e-2]) == [True]


def test_an_end_on_the_level_or_another_dense_output_is_never_bounded():
    f = linear_function([[1.0]], [0.0])
    evs = [(stepping.event_function(f, "stop"), -1)]
    b = stepping._event_bounds(evs)
    sol = RadauDenseOutput(0.0, 1.0, np.array([0.0]), np.array([[1e-9, 0.0, 0.0]]))
    assert stepping._quiet_events(b, sol, [0.0], [1e-9]) == [False]  # starts on the level
    sol = RadauDenseOutput(0.0, 1.0, np.array([1.0]), np.array([[1e-3, 0.0, 0.0]]))
    assert stepping._quiet_events(b, sol, [1.0], [-1.0]) == [False]  # an end disagrees
    assert stepping._quiet_events(b, sol, [1.0], [1.001]) == [True]
    bdf = integrate.BDF(lambda t, x: -x, 0.0, np.array([1.0]), 1.0)
    bdf.step()
    assert stepping._quiet_events(b, bdf.dense_output(), [1.0], [0.9]) is None
    # a generated (not affine) event function: not bounded
    assert stepping._event_bounds(_plain(evs)) is None


def _flags(monkeypatch, on):
    monkeypatch.setattr(stepping, "EVENT_BOUNDS", on)
    monkeypatch.setattr(stepping, "DIRECT_LU", on)


@pytest.mark.parametrize("name, small", [(n, 32) for n in SYSTEMS]
                         + [("chapter 4, thesis", 0), ("two friction elements", 0)])
def test_linear_modes_give_the_same_run_to_the_bit(name, small, monkeypatch):
    build, t_end, kw = SYSTEMS[name]
    monkeypatch.setattr(stepping, "_SMALL_BOUNDS", small)  # 0: the bound in numpy
    for grid in ({}, {"dt": t_end / 300}):
        with monkeypatch.context() as m:
            _flags(m, False)
            ref = lg.simulate(build(), t_end, **kw, **grid)
        r = lg.simulate(build(), t_end, **kw, **grid)
        assert r.events == ref.events and r.n_steps == ref.n_steps and r.nfev == ref.nfev
        assert np.array_equal(r.t, ref.t) and np.array_equal(r.x, ref.x)


def test_a_cache_hit_gives_the_same_run_to_the_bit(on, monkeypatch):
    with monkeypatch.context() as m:
        _flags(m, False)
        ref = lg.simulate(ch4.build("thesis"), 5.0)  # the miss, written to the cache
    hit = lg.simulate(ch4.build("thesis"), 5.0)
    assert hit.events == ref.events and np.array_equal(hit.x, ref.x)
    assert np.array_equal(hit.t, ref.t) and hit.n_steps == ref.n_steps


@pytest.mark.parametrize("method", ["Radau", "BDF"])
def test_direct_lu_steps_as_scipy_does(method, monkeypatch):
    """A stiff linear system of 6 states: 40 steps with the LU through
    scipy.linalg and through LAPACK directly, identical; the solvers' LU
    count is kept."""
    rng = np.random.default_rng(3)
    A = -np.diag(10.0 ** rng.uniform(-1, 4, 6)) + rng.normal(size=(6, 6))

    def run(direct):
        monkeypatch.setattr(stepping, "DIRECT_LU", direct)
        s = stepping._METHODS[method](lambda t, x: A @ x + 1.0, 0.0, np.ones(6), 10.0,
                                      jac=A, rtol=1e-8, atol=1e-10)
        stepping._DirectLU.install(s)
        assert isinstance(getattr(s.lu, "__self__", None), stepping._DirectLU) == direct
        ys = []
        for _ in range(40):
            s.step()
            ys.append((s.t, s.y.copy()))
        return ys, s.nlu

    ref, nlu = run(False)
    got, nlu2 = run(True)
    assert nlu == nlu2 > 0
    assert all(a[0] == b[0] and np.array_equal(a[1], b[1]) for a, b in zip(ref, got))


def test_direct_lu_errors_and_warnings_are_scipys():
    s = integrate.Radau(lambda t, x: -x, 0.0, np.ones(2), 1.0, jac=-np.eye(2))
    stepping._DirectLU.install(s)
    n = s.nlu
    with pytest.warns(LinAlgWarning, match="exactly zero"):
        lu = s.lu(np.array([[1.0, 2.0], [2.0, 4.0]]))
    assert s.nlu == n + 1 and lu[0].shape == (2, 2)
    with pytest.raises(ValueError, match="infs or NaNs"):
        s.lu(np.array([[1.0, np.nan], [0.0, 1.0]]))
    LU = s.lu(np.array([[2.0, 1.0], [0.0, 4.0]]))
    with pytest.raises(ValueError, match="infs or NaNs"):
        s.solve_lu(LU, np.array([1.0, np.inf]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        x = s.solve_lu(LU, np.array([3.0, 4.0]))
    np.testing.assert_array_equal(x, [1.0, 1.0])
    z = s.solve_lu(s.lu(np.array([[2.0 + 1j, 0.0], [0.0, 1.0]])), np.array([2.0 + 1j, 1j]))
    np.testing.assert_allclose(z, [1.0, 1j], rtol=0, atol=1e-15)
    # a sparse Jacobian keeps scipy's own sparse LU
    from scipy import sparse
    sp_solver = integrate.Radau(lambda t, x: -x, 0.0, np.ones(2), 1.0,
                                jac=sparse.csc_matrix(-np.eye(2)))
    before = sp_solver.lu
    stepping._DirectLU.install(sp_solver)
    assert sp_solver.lu is before
