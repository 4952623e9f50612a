"""The integration loop of :func:`lineargraph.simulate`: stepping, events,
budgets, solver choice and the mode logic of stick-slip friction, on an
engine of bound functions; and the engine of a cache entry of generated
code (:class:`CodeEngine`).

Nothing here imports sympy: a simulation from a cache entry of generated
code (:mod:`lineargraph.numeric.cache`) runs with numpy and scipy only.
The symbolic engine (deriving the modes and generating their code) is
``_Engine`` in :mod:`lineargraph.sim.driver`, which also defines
:func:`~lineargraph.sim.driver.simulate`.
"""

import json
import math
import numbers
import reprlib
import time
import warnings

import numpy as np
from scipy import integrate, optimize
from scipy.linalg import LinAlgWarning, get_lapack_funcs, lu_factor, lu_solve

from .._api import checked_arguments
from ..exceptions import ArgumentError, LineargraphError, ModelError, SimulationError
from ..numeric.compiled import affine_from_parts, function_from_source
from .result import SimulationResult

__all__ = []

_METHODS = {"RK45": integrate.RK45, "RK23": integrate.RK23, "DOP853": integrate.DOP853,
            "Radau": integrate.Radau, "BDF": integrate.BDF, "LSODA": integrate.LSODA}
_IMPLICIT = {"Radau", "BDF", "LSODA"}

def _duration(s):
    """A time span in plain units: ``0.3 s``, ``2 ms``, ``80 us``, ``2.5 h``."""
    s = float(s)
    if not math.isfinite(s):
        return "infinite"
    for unit, f in (("h", 3600.0), ("min", 60.0), ("s", 1.0), ("ms", 1e-3), ("us", 1e-6),
                    ("ns", 1e-9)):
        if abs(s) >= f or unit == "ns":
            return f"{s / f:.3g} {unit}"
    return f"{s:.3g} s"  # pragma: no cover


def _stiffness(jac, horizon):
    """The stiffness estimate from a Jacobian over a horizon: a dict of
    ``fastest_rate`` (largest decay rate ``|Re l|``, 1/s), ``slowest_rate``
    (smallest non-zero ``|l|``), ``spread`` (their ratio),
    ``fastest_modulus`` (largest ``|l|`` of a decaying mode, 1/s, which
    bounds an explicit method's stable step), ``horizon`` (s)
    and ``stiff`` (spread above 1e2 and the fastest rate times the horizon
    above 1e3); None without a finite Jacobian."""
    jac = np.asarray(jac, dtype=float)
    if jac.size == 0 or not np.all(np.isfinite(jac)):
        return None
    lam = np.linalg.eigvals(jac)
    # fastest decay against the slowest mode (by magnitude, so that a slow
    # oscillation with a tiny real part still counts as slow)
    fast = float(np.abs(lam.real).max()) if lam.size else 0.0
    mag = np.abs(lam)
    nz = mag[mag > 0]
    slow = float(nz.min()) if nz.size else 0.0
    spread = fast / slow if slow > 0 else (math.inf if fast > 0 else 1.0)
    decaying = mag[lam.real < 0]
    return dict(fastest_rate=fast, slowest_rate=slow, spread=spread,
                fastest_modulus=float(decaying.max()) if decaying.size else 0.0,
                horizon=float(horizon),
                stiff=bool(spread > 1e2 and fast * horizon > 1e3))


def _scales(est):
    """The time scales of a stiffness estimate, in words."""
    fast, slow = est["fastest_rate"], est["slowest_rate"]
    if fast <= 0 and slow <= 0:
        return f"no dynamics that decay or oscillate over a {_duration(est['horizon'])} run"
    lo = _duration(1.0 / fast) if fast > 0 else _duration(1.0 / slow)
    hi = _duration(1.0 / slow) if slow > 0 else "infinite"
    return f"time scales from {lo} to {hi} over a {_duration(est['horizon'])} run"


@checked_arguments
def choose_method(jac, t_end):
    """``(method, info)`` from the eigenvalues of the Jacobian ``jac``
    (an array) at the initial state: ``Radau`` when the model is stiff
    there (the eigenvalues span more than two decades, largest decay rate
    over smallest modulus, and the fastest is more than a thousand times
    faster than the horizon), else ``RK45``; ``info`` says why in words.

    :func:`simulate` judges again along the run (at each mode switch and
    when the explicit method's steps are held by stability), see its
    ``method`` parameter.

    Parameters
    ----------
    jac : array
        The Jacobian at ``x0``.
    t_end : float
        The simulated time span.

    Examples
    --------
    >>> import numpy as np
    >>> choose_method(np.array([[-1e4, 0], [0, -1.0]]), 10.0)
    ('Radau', 'Radau: stiff (time scales from 100 us to 1 s over a 10 s run)')
    >>> choose_method(np.array([[-2.0, 0], [0, -1.0]]), 10.0)
    ('RK45', 'RK45: not stiff (time scales from 500 ms to 1 s over a 10 s run)')
    """
    est = _stiffness(jac, t_end)
    if est is None:
        return "RK45", "RK45: no finite Jacobian at the initial state to judge stiffness by"
    method = "Radau" if est["stiff"] else "RK45"
    return method, f"{method}: {'stiff' if est['stiff'] else 'not stiff'} ({_scales(est)})"


#: the explicit method's steps are checked for stiffness every this many steps
STIFFNESS_CHECK_STEPS = 32
#: a step is held by stability when it times the largest modulus of a decaying mode exceeds this
#: (the stability boundary of RK45 on the negative real axis is about 3.3; steps
#: limited by accuracy on an active mode stay well below 1 at the usual tolerances)
STABILITY_HELD = 1.5
#: switching pays when at least this many steps of that size remain
STEPS_LEFT_TO_SWITCH = 100

# ----------------------------------------------------------------- engine
@checked_arguments
def budget_error(budget, limit, t, steps, name=None):
    """The :class:`SimulationError` of a reached budget of :func:`simulate`.

    Its message names the budget as the caller set it: ``name`` (a
    command-line flag such as ``"--max-wall-time"``), by default the
    keyword ``budget``; the exception carries ``budget`` (the keyword),
    ``limit``, ``t`` and ``steps``, so that a caller that exposes the
    budgets under other names can reword it with this function.

    Parameters
    ----------
    budget : str
        ``"max_steps"`` or ``"max_wall_time"``.
    limit : float
        The bound that was reached.
    t : float
        The simulated time reached, s.
    steps : int
        The solver steps taken.
    name : str, optional
        How the caller named the budget (default ``budget + "="``).

    Returns
    -------
    SimulationError

    Examples
    --------
    >>> e = budget_error("max_wall_time", 1.0, 0.25, 310, name="--max-wall-time")
    >>> str(e)
    'wall-time bound reached: --max-wall-time 1.0 s of integration elapsed by t=0.25 s after 310 steps (raise --max-wall-time)'
    >>> e.budget, e.limit, e.steps
    ('max_wall_time', 1.0, 310)
    """
    if budget not in ("max_steps", "max_wall_time"):
        raise ArgumentError(f"budget_error(): budget must be 'max_steps' or 'max_wall_time', "
                            f"got {budget!r}")
    shown, raise_ = (f"{name} ", name) if name else (f"{budget}=", f"{budget}=")
    if budget == "max_steps":
        exc = SimulationError(
            f"step bound reached: {shown}{limit} steps taken by t={t:.6g} s (raise {raise_}, or "
            "look for chattering or a stiff model on an explicit method)")
    else:
        exc = SimulationError(
            f"wall-time bound reached: {shown}{limit} s of integration elapsed by t={t:.6g} s "
            f"after {steps} steps (raise {raise_})")
    exc.budget, exc.limit, exc.t, exc.steps = budget, limit, float(t), int(steps)
    return exc


class Budget:
    """The step and wall-time bounds of a run.  The wall time counts the
    integration only: the time spent deriving a mode and generating its
    code (``excluded()``, the engine's count) is left out."""

    def __init__(self, max_steps, max_wall_time, excluded=None):
        self.max_steps = max_steps
        self.max_wall_time = max_wall_time
        self.steps = 0
        self.start = time.perf_counter()
        self.excluded = excluded or (lambda: 0.0)  # seconds not counted, so far

    def elapsed(self):
        """Seconds of integration so far."""
        return time.perf_counter() - self.start - self.excluded()

    def check(self, t):
        if self.steps >= self.max_steps:
            raise budget_error("max_steps", self.max_steps, t, self.steps)
        if self.elapsed() > self.max_wall_time:
            raise budget_error("max_wall_time", self.max_wall_time, t, self.steps)


class Binding:
    """A mode with its bound functions."""

    def __init__(self, mode, key, bound, events):
        self.mode = mode
        self.key = key  # (stuck, dirs)
        self.bound = bound
        self.events = events  # list of (fn(t,x)->float, direction, label, element, kind)


# ------------------------------------------------------------ output grid
#: the most output times :func:`simulate` reports on a ``dt`` or ``n_points`` grid
MAX_POINTS = 10_000_000


@checked_arguments
def output_grid(t_end, *, dt=None, n_points=None, t_eval=None):
    """The output times of :func:`simulate` for ``dt=`` or ``n_points=``:
    from 0 to ``t_end``, ``t_end`` always included; None when neither is
    given (``t_eval``, if any, is the caller's).

    Parameters
    ----------
    t_end : float
        The horizon, s (checked by the caller).
    dt : float, optional
        Spacing: ``0, dt, 2 dt, ...`` and ``t_end`` (a last point closer
        than ``1e-9 dt`` to ``t_end`` is ``t_end`` itself).
    n_points : int, optional
        Number of equally spaced times, ``>= 2``.
    t_eval : sequence, optional
        Only checked to be absent when ``dt`` or ``n_points`` is given.

    Returns
    -------
    ndarray or None

    Raises
    ------
    ArgumentError
        Naming the keyword: not finite, not positive, ``n_points`` below 2
        or not an integer, more than :data:`MAX_POINTS` points, or two of
        ``t_eval``, ``dt``, ``n_points`` given together.

    Examples
    --------
    >>> output_grid(1.0, dt=0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> output_grid(1.0, dt=0.4).tolist()
    [0.0, 0.4, 0.8, 1.0]
    >>> output_grid(1.0, n_points=3).tolist()
    [0.0, 0.5, 1.0]
    >>> output_grid(1.0, dt=0.0)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: simulate(): dt must be a positive finite number of seconds, got 0.0
    """
    given = [k for k, v in (("t_eval", t_eval), ("dt", dt), ("n_points", n_points))
             if v is not None]
    if len(given) > 1:
        raise ArgumentError(f"simulate(): give one of t_eval, dt and n_points, not "
                            f"{' and '.join(given)}")
    if dt is not None:
        if (isinstance(dt, bool) or not isinstance(dt, numbers.Real) or not math.isfinite(dt)
                or dt <= 0):
            raise ArgumentError(f"simulate(): dt must be a positive finite number of seconds, "
                                f"got {reprlib.repr(dt)}")
        n = t_end / float(dt)
        if n + 1 > MAX_POINTS:
            raise ArgumentError(f"simulate(): dt={dt!r} gives {n:.3g} points over t_end={t_end:g}"
                                f" s, more than MAX_POINTS={MAX_POINTS}; give a larger dt")
        k = np.arange(math.floor(n * (1 + 1e-12)) + 1)
        grid = k * float(dt)
        grid = grid[grid < t_end * (1 - 1e-12) - 1e-9 * float(dt)] if grid.size else grid
        return np.append(grid, t_end)
    if n_points is not None:
        if (isinstance(n_points, bool) or not isinstance(n_points, numbers.Integral)
                or n_points < 2 or n_points > MAX_POINTS):
            raise ArgumentError(f"simulate(): n_points must be an integer from 2 to "
                                f"MAX_POINTS={MAX_POINTS}, got {reprlib.repr(n_points)}")
        grid = np.linspace(0.0, t_end, int(n_points))
        grid[-1] = t_end
        return grid
    return None


# ------------------------------------------------------------- stepping
def _crossed(g_old, g_new, direction):
    if direction > 0:
        return g_old < 0 <= g_new
    if direction < 0:
        return g_old > 0 >= g_new
    return (g_old < 0 <= g_new) or (g_old > 0 >= g_new)


def segment(fun, jac, evs, t0, x0, t_end, method, opts, budget, record, t_eval,
             diagnose=None, sampling=(math.inf, ()), stiff_check=None):
    """Integrate ``x' = fun(t, x)`` (Jacobian ``jac``, a function or an
    array, for the implicit methods) from ``t0`` until ``t_end`` or the
    first of the events ``evs``, within ``budget``; ``record(sol, t_old,
    t_new, t_eval, x_new)`` takes each step.  Returns ``(t, x, event_index
    or None, nfev, njev)``.  ``sampling = (dt, breaks)`` (from
    :func:`event_resolution`): the event functions are sampled at least
    every ``dt`` and at each breakpoint inside a step; a model without
    states steps by ``dt`` (and ``max_step``).  ``stiff_check(t, x, h)``
    (an explicit method only): called every :data:`STIFFNESS_CHECK_STEPS`
    steps with the latest step ``h``; when it returns true the segment ends
    there with the event index :data:`_STIFF`.

    An arithmetic error or a ``ValueError`` while evaluating (``1/t`` at
    ``t = 0``) is a :class:`SimulationError` giving the time, and the
    message of ``diagnose(t)`` when that names a culprit (an input)."""
    kw = dict(rtol=opts["rtol"], atol=opts["atol"], max_step=opts["max_step"])
    if opts.get("first_step"):
        kw["first_step"] = min(opts["first_step"], t_end - t0)
    if t_end - t0 <= 0:
        return t0, x0, None, 0, 0
    last = [t0]  # the time of the latest evaluation, for the message of a failing one

    def rhs(t, x):
        last[0] = t
        return fun(t, x)

    if method in _IMPLICIT and jac is not None:
        if callable(jac):
            def jacobian(t, x):
                last[0] = t
                return jac(t, x)
        elif method == "LSODA":  # scipy's LSODA takes a Jacobian function only
            def jacobian(t, x, J=np.asarray(jac, dtype=float)):
                return J
        else:
            jacobian = jac
        kw["jac"] = jacobian
    try:
        return _steps(rhs, evs, t0, x0, t_end, method, kw, budget, record, t_eval, sampling,
                      stiff_check if method not in _IMPLICIT else None)
    except LineargraphError:
        raise
    except EVALUATION_ERRORS as exc:
        raise evaluation_error(exc, last[0], diagnose) from exc


#: what a generated function raises on a value it cannot compute (1/0, log(-1) of math)
EVALUATION_ERRORS = (ArithmeticError, ValueError)


def evaluation_error(exc, t, diagnose=None):
    """The :class:`SimulationError` for ``exc``, raised evaluating the model
    at time ``t``: ``diagnose(t)`` names the culprit when it finds one."""
    t = float(t)
    detail = diagnose(t) if diagnose is not None else None
    return SimulationError(detail or f"the right-hand side cannot be evaluated at t={t:.6g} s "
                                     f"({type(exc).__name__}: {exc})")


#: the implicit solvers' dense LU through LAPACK directly (:class:`_DirectLU`);
#: False: through :mod:`scipy.linalg` (the same numbers)
DIRECT_LU = True


class _DirectLU:
    """The dense LU factorisation and solve of an implicit solver (scipy's
    ``Radau`` and ``BDF`` with a dense Jacobian: their ``lu(A)`` is
    ``lu_factor(A, overwrite_a=True)``, their ``solve_lu(LU, b)``
    ``lu_solve(LU, b, overwrite_b=True)``), calling the LAPACK routines
    (``getrf``, ``getrs``) those call, with the same arguments, directly:
    the same numbers to the last bit, without the per-call argument
    handling and batching wrapper of :mod:`scipy.linalg` (about a fifth of
    a small model's step).  Anything those would reject or warn about (a
    non-finite matrix or right-hand side, an empty one, a singular matrix,
    mismatching shapes) goes to scipy's own functions, so their errors and
    warnings are unchanged."""

    def __init__(self, solver, lu, solve_lu):
        self.solver, self.lu_scipy, self.solve_scipy = solver, lu, solve_lu
        self.getrf, self.getrs = {}, {}

    @classmethod
    def install(cls, solver):
        """Replace ``solver.lu`` and ``solver.solve_lu`` (a Radau or BDF
        solver with a dense Jacobian; any other is left as it is)."""
        if (not DIRECT_LU or type(solver) not in (integrate.Radau, integrate.BDF)
                or not isinstance(getattr(solver, "J", None), np.ndarray)
                or not (callable(getattr(solver, "lu", None))
                        and callable(getattr(solver, "solve_lu", None)))):
            return
        d = cls(solver, lambda A: lu_factor(A, overwrite_a=True),
                lambda LU, b: lu_solve(LU, b, overwrite_b=True))
        solver.lu, solver.solve_lu = d.lu, d.solve_lu

    def lu(self, A):
        self.solver.nlu += 1
        a = np.asarray(A)
        if a.size == 0 or a.ndim != 2 or not np.isfinite(a).all():
            return self.lu_scipy(a)
        getrf = self.getrf.get(a.dtype.char)
        if getrf is None:
            getrf = self.getrf[a.dtype.char] = get_lapack_funcs(("getrf",), (a,))[0]
        lu, piv, info = getrf(a, overwrite_a=True)
        if info > 0:  # what lu_factor says of it, and returns
            warnings.warn(f"Diagonal number {info} is exactly zero. Singular matrix.",
                          LinAlgWarning, stacklevel=2)
        elif info < 0:  # a bad argument (the matrix untouched): lu_factor's error
            return self.lu_scipy(A)
        return lu, piv

    def solve_lu(self, LU, b):
        lu, piv = LU
        b1 = np.asarray(b)
        if (b1.size == 0 or b1.ndim > 2 or lu.shape[0] != b1.shape[0]
                or not np.isfinite(b1).all()):
            return self.solve_scipy(LU, b)
        k = (lu.dtype.char, b1.dtype.char)
        getrs = self.getrs.get(k)
        if getrs is None:
            getrs = self.getrs[k] = get_lapack_funcs(("getrs",), (lu, b1))[0]
        x, info = getrs(lu, piv, b1, trans=0, overwrite_b=True)
        if info != 0:
            return self.solve_scipy(LU, b)
        return x


class _Static:
    """The stepping of a model without states (scipy's solvers jump to the
    end in one step there, whatever ``max_step``): steps of ``max_step``
    (the smaller of the caller's and the event sampling's), exact."""

    def __init__(self, t0, t_end, max_step):
        self.t = self.t_old = float(t0)
        self.t_end = float(t_end)
        self.h = float(max_step)
        self.y = np.zeros(0)
        self.status = "running"
        self.nfev = self.njev = 0

    def step(self):
        self.t_old = self.t
        remaining = self.t_end - self.t
        n = math.ceil(remaining / self.h) if math.isfinite(self.h) else 1
        # equal steps, none longer than h (and no sliver of a last step)
        self.t = self.t_end if n <= 1 else self.t + remaining / n
        if self.t >= self.t_end:
            self.status = "finished"

    def dense_output(self):
        return lambda tt: np.zeros(0)


def _excursion(f, a, b, ga, gb, direction):
    """``(a, c)`` bracketing a crossing of ``f`` through 0 in ``direction``
    inside ``[a, b]`` although ``f(a)`` and ``f(b)`` are on the same side:
    when ``f`` heads towards 0 at ``a`` and away at ``b``, its extremum in
    between is searched for; None when it stays on its side."""
    for sign in ((1.0,) if direction > 0 else (-1.0,) if direction < 0 else (1.0, -1.0)):
        # sign +1: looking for a maximum reaching 0 from below; -1: a minimum from above
        if not (sign * ga < 0 and sign * gb < 0):
            continue
        d = (b - a) * 1e-6
        if not (sign * f(a + d) > sign * ga and sign * f(b - d) > sign * gb):
            continue  # not rising then falling towards the level: no extremum inside
        res = optimize.minimize_scalar(lambda tt: -sign * f(tt), bounds=(a, b), method="bounded",
                                       options=dict(xatol=1e-12 * max(b - a, abs(b))))
        if -res.fun >= 0:
            return a, float(res.x)
    return None


def _first_reached(f, lo, hi, direction):
    """The first time in ``[lo, hi]`` where ``f`` reaches 0 from below
    (``direction > 0``) or from above: bisection to rounding, for a
    bracket whose end is exactly on the level (where brentq would return
    that end)."""
    while True:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            return hi
        if (f(mid) >= 0) if direction > 0 else (f(mid) <= 0):
            hi = mid
        else:
            lo = mid


def _first_event(evs, sol, t_old, t_new, g_old, g_new, sampling, bounds=None):
    """The earliest event of ``evs`` in the step ``[t_old, t_new]`` (dense
    output ``sol``): ``(time, index)`` or None.  The event functions are
    sampled every ``sampling[0]`` at least and at the breakpoints
    ``sampling[1]`` inside the step; a sign change between two samples, or
    an excursion across the level and back (:func:`_excursion`), is
    located with brentq.  ``bounds`` (:func:`_event_bounds`): the events
    that provably stay off their level over the whole step
    (:func:`_quiet_events`) are not sampled; what is found is the same."""
    active = range(len(evs))
    if bounds is not None:
        quiet = _quiet_events(bounds, sol, g_old, g_new)
        if quiet is not None:
            active = [i for i in active if not quiet[i]]
            if not active:
                return None
    dt, breaks = sampling
    n = max(1, math.ceil((t_new - t_old) / dt)) if math.isfinite(dt) else 1
    ts = set(np.linspace(t_old, t_new, n + 1)[1:-1].tolist())
    ts |= {b for b in breaks if t_old < b < t_new}
    ts = [t_old] + sorted(ts) + [t_new]
    G = ([g_old] + [{i: evs[i][0](tt, x) for i in active} for tt, x in
                    ((tt, sol(tt)) for tt in ts[1:-1])] + [g_new])
    for k in range(len(ts) - 1):
        a, b = ts[k], ts[k + 1]
        best = None
        for i in active:
            e = evs[i]

            def f(tt, fn=e[0]):
                return fn(tt, sol(tt))
            ga, gb = G[k][i], G[k + 1][i]
            if _crossed(ga, gb, e[1]):
                bracket = (a, b)
            else:
                bracket = _excursion(f, a, b, ga, gb, e[1])
                if bracket is None:
                    continue
            lo, hi = bracket
            if f(hi) == 0:  # the level reached at hi, maybe earlier (a plateau on it)
                tr = _first_reached(f, lo, hi, e[1] if e[1] else (1.0 if ga < 0 else -1.0))
            else:
                tr = optimize.brentq(f, lo, hi,
                                     xtol=4 * np.finfo(float).eps * max(abs(hi), 1e-300),
                                     rtol=4 * np.finfo(float).eps)
            if best is None or tr < best[0]:
                best = (tr, i)
        if best is not None:
            return best
    return None


#: the scipy dense outputs whose polynomial :func:`_quiet_events` reads:
#: ``y(s) = y_old + w * Q @ [s, s**2, ...]`` for ``s = (t - t_old) / h`` in
#: ``[0, 1]``, ``w`` 1 (Radau, "we don't multiply by h") or ``h`` (RK23, RK45)
_POLYNOMIAL_OUTPUTS = {}
for _module, _name, _by_h in (("radau", "RadauDenseOutput", False), ("rk", "RkDenseOutput", True)):
    _cls = getattr(getattr(getattr(integrate, "_ivp", None), _module, None), _name, None)
    if _cls is not None:
        _POLYNOMIAL_OUTPUTS[_cls] = _by_h
del _module, _name, _by_h, _cls

#: events whose function is affine in the state (``g.affine``) are bounded
#: over a step (:func:`_quiet_events`); False: every event is sampled
EVENT_BOUNDS = True


def _event_bounds(evs):
    """What :func:`_quiet_events` needs of the events ``evs``: the indices,
    rows ``c`` (and ``|c|``) of those affine in the state (``g(t, x) = c @ x
    + offset``, ``g.affine`` set by :func:`event_function`) and the
    magnitude of each offset's terms; None when none is."""
    if not EVENT_BOUNDS:
        return None
    idx = [i for i, e in enumerate(evs) if getattr(e[0], "affine", None) is not None]
    if not idx:
        return None
    C = np.array([evs[i][0].affine[0] for i in idx], dtype=float)
    d_scale = [evs[i][0].affine[2] for i in idx]
    if C.shape[0] * C.shape[1] > _SMALL_BOUNDS:
        d_scale = np.array(d_scale, dtype=float)
    return ((None if len(idx) == len(evs) else idx), C, np.abs(C), d_scale, len(evs),
            [(c, [abs(v) for v in c]) for c in C.tolist()])


def _quiet_events(bounds, sol, g_old, g_new):
    """For each event: True when it provably neither crosses nor touches its
    level anywhere in the step of the dense output ``sol``, so that
    :func:`_first_event` would find nothing there (None: ``sol`` is not a
    polynomial output read here).

    Along the step, an affine event is the polynomial ``g(s) = g(0) +
    sum_k a_k s**k`` (``a_k = w c @ Q_k``), so ``|g(s) - g(0)| <= sum_k
    |a_k|`` on ``[0, 1]``; ``g(0)`` is the value at the start of the step
    (``g_old``: the same state ``y_old``).  The event is quiet when
    ``|g_old|`` exceeds that sum by more than a bound on the rounding of
    the evaluated ``g`` (``16 (n + 16)`` ulps of the magnitudes of its
    terms, ``|c| @ (|y_old| + w sum_k |Q_k|) + |offset|``: far above what
    evaluating the dense output and ``c @ x + offset`` can err), and the
    value at the end of the step (from the solver's state) is on the same
    side: then no evaluated sample, bracket or extremum search can reach
    the level."""
    by_h = _POLYNOMIAL_OUTPUTS.get(type(sol))
    if by_h is None:
        return None
    idx, C, absC, d_scale, m, C_lists = bounds
    Q = sol.Q
    w = abs(sol.h) if by_h else 1.0
    n = Q.shape[0]
    eps16 = 16.0 * (n + 16) * _EPS
    rows = range(m) if idx is None else idx
    if n * len(C) <= _SMALL_BOUNDS:  # a few states: plain floats cost less than numpy's calls
        q, y = Q.tolist(), sol.y_old.tolist()
        mag = [abs(y[r]) + w * sum(map(abs, q[r])) for r in range(n)]
        ok = []
        for j, i in enumerate(rows):
            c, ac = C_lists[j]
            reach = 0.0
            for col in zip(*q):
                a = 0.0
                for cr, v in zip(c, col):
                    a += cr * v
                reach += abs(a)
            scale = d_scale[j]
            for acr, mr in zip(ac, mag):
                scale += acr * mr
            g0 = g_old[i]
            ok.append(abs(g0) - w * reach > eps16 * scale and g0 * g_new[i] > 0)
    else:
        reach = np.abs(C @ Q).sum(axis=1)
        scale = absC @ (np.abs(sol.y_old) + w * np.abs(Q).sum(axis=1)) + d_scale
        g0, g1 = np.array([g_old[i] for i in rows]), np.array([g_new[i] for i in rows])
        ok = ((np.abs(g0) - w * reach > eps16 * scale) & (g0 * g1 > 0)).tolist()
    if idx is None:
        return ok
    quiet = [False] * m
    for i, q in zip(idx, ok):
        quiet[i] = q
    return quiet


_EPS = float(np.finfo(float).eps)
#: up to this many (states x affine events) :func:`_quiet_events` bounds in plain floats
_SMALL_BOUNDS = 32


#: the "event" index of a segment ended because the explicit method's steps are held by stiffness
_STIFF = -1


def _steps(fun, evs, t0, x0, t_end, method, kw, budget, record, t_eval,
           sampling=(math.inf, ()), stiff_check=None):
    """The stepping of :func:`segment`, with the solver options ``kw``."""
    x0 = np.array(x0, dtype=float)
    if x0.size == 0:
        solver = _Static(t0, t_end, min(kw["max_step"], sampling[0]))
    else:
        solver = _METHODS[method](fun, t0, x0, t_end, **kw)
        _DirectLU.install(solver)
    g_old = [e[0](t0, x0) for e in evs]
    bounds = _event_bounds(evs) if evs else None
    n_taken = 0
    while True:
        budget.check(solver.t)
        msg = solver.step()
        budget.steps += 1
        if solver.status == "failed":
            raise SimulationError(f"the solver ({method}) failed at t={solver.t:.6g} s: {msg}")
        t_old, t_new = solver.t_old, solver.t
        y_new = solver.y
        if not np.all(np.isfinite(y_new)):
            raise SimulationError(f"the state became non-finite at t={t_new:.6g} s")
        g_new = [e[0](t_new, y_new) for e in evs]
        sol = solver.dense_output() if evs else None
        best = (_first_event(evs, sol, t_old, t_new, g_old, g_new, sampling, bounds)
                if evs else None)
        if best is not None:
            tr, i = best
            xr = sol(tr)
            record(sol, t_old, tr, t_eval, xr)
            return tr, xr, i, solver.nfev, solver.njev
        if t_eval is not None and sol is None:
            sol = solver.dense_output()
        record(sol, t_old, t_new, t_eval, y_new)
        g_old = g_new
        if solver.status == "finished":
            return t_new, y_new, None, solver.nfev, solver.njev
        n_taken += 1
        if (stiff_check is not None and n_taken % STIFFNESS_CHECK_STEPS == 0
                and stiff_check(t_new, y_new, t_new - t_old)):
            return t_new, y_new, _STIFF, solver.nfev, solver.njev


def _branch_values(eng, t, x, modes, name):
    """Branch variable ``name`` at every sample, from the observed
    expressions of each sample's mode (the states ``x`` are the base
    model's)."""
    out = np.empty(len(t))
    for key in set(modes):
        idx = [i for i, k in enumerate(modes) if k == key]
        b = eng.binding(*key)
        f = eng.branch_function(b, name)
        m = None
        if eng.has_modes:
            dirs = dict(key[1])
            base = eng.binding(frozenset(), tuple((n, dirs.get(n, 1.0)) for n in eng.switching))
            m = eng.mapper(base, b)
        for i in idx:
            xi = x[i] if m is None else m(t[i], x[i])
            out[i] = f(t[i], xi)[0]
    return out


def _result(eng, T, X, modes, method, info, nfev, njev, nsteps, events, wall, choices=()):
    """The :class:`SimulationResult` of a run of ``eng``."""
    t = np.asarray(T, dtype=float)
    x = np.asarray(X, dtype=float).reshape(len(t), len(eng.state_names))

    def branch(name):
        return _branch_values(eng, t, x, modes, name)

    def inputs():
        if not eng.input_names:
            return np.zeros((len(t), 0))
        u = eng.input_function(eng.binding(frozenset(), tuple((n, 1.0) for n in eng.switching)))
        return np.array([u(tt) for tt in t], dtype=float)

    outputs = tuple(eng.output_names)
    y = np.column_stack([branch(n) for n in outputs]) if outputs else None
    return SimulationResult(
        t, x, states=eng.state_names, y=y, outputs=outputs, u=inputs, inputs=eng.input_names,
        name=eng.name, kind="simulation", model=eng.model, branch=branch, method=method,
        method_info=info, method_choices=choices, status="finished", nfev=nfev, njev=njev, n_steps=nsteps, events=events,
        wall_time=wall, units=eng.units, model_loader=eng.model_loader,
        message=(f"reached t_end={t[-1]:.6g} s in {nsteps} steps, {len(events)} "
                 f"events, {nfev} rhs evaluations ({method})"))


def as_x0(x0, names):
    n = len(names)
    if x0 is None:
        return np.zeros(n)
    if isinstance(x0, dict):
        unknown = [k for k in x0 if k not in names]
        if unknown:
            raise SimulationError(f"x0: unknown state(s) {', '.join(unknown)}; the states are "
                                  + ", ".join(names))
        x = np.zeros(n)
        for k, v in x0.items():
            x[names.index(k)] = real_values(f"x0[{k!r}]", v, scalar=True).reshape(-1)[0]
    else:
        x = real_values("x0", x0).reshape(-1)
        if x.size != n:
            raise SimulationError(f"x0 has {x.size} values but the model has {n} states "
                                  f"({', '.join(names)})")
    if not np.all(np.isfinite(x)):
        bad = [names[i] for i in range(n) if not np.isfinite(x[i])]
        raise SimulationError(f"x0: non-finite initial value of {', '.join(bad)}")
    return x


def real_values(name, v, scalar=False):
    """``v`` as a float array, or a :class:`SimulationError` naming the
    argument ``name`` when ``v`` is not real numbers: a complex value
    (never cut to its real part), a string, a bool, anything else numpy
    would convert or refuse with its own error.  ``scalar``: ``v`` must be
    a single number."""
    try:
        a = np.asarray(v)
    except Exception:  # a ragged sequence, an object numpy cannot read
        a = None
    if a is not None and a.dtype == object:
        ok = all(isinstance(e, numbers.Real) and not isinstance(e, (bool, np.bool_))
                 for e in a.reshape(-1))
        a = a.astype(float) if ok else None
    if a is None or a.dtype.kind not in "iuf" or (scalar and a.size != 1):
        what = "a real number" if scalar else "real numbers"
        raise SimulationError(f"{name} must be {what}, got {reprlib.repr(v)}")
    return a.astype(float)


def positive(name, v, allow_none=False):
    if v is None and allow_none:
        return None
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise SimulationError(f"{name} must be a positive finite number, got {v!r}")
    return float(v)


def options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time):
    """The checked solver options (``max_steps`` and ``max_wall_time`` for
    a :class:`Budget` among them)."""
    rtol = positive("rtol", rtol)
    atol = positive("atol", atol)
    max_step = math.inf if max_step is None else positive("max_step", max_step)
    first_step = positive("first_step", first_step, allow_none=True)
    if isinstance(max_steps, bool) or not isinstance(max_steps, numbers.Integral) or max_steps < 1:
        raise SimulationError(f"max_steps must be a positive integer, got {max_steps!r}")
    max_wall_time = positive("max_wall_time", max_wall_time)
    if method is not None and method not in _METHODS:
        raise SimulationError(f"unknown method {method!r}; use one of {', '.join(_METHODS)}")
    return dict(rtol=rtol, atol=atol, max_step=max_step, first_step=first_step,
                max_steps=int(max_steps), max_wall_time=max_wall_time)


def integrate_ode(fun, x0, t, *, t0=0.0, jac=None, method="RK45", rtol=1e-6, atol=1e-9,
               max_step=None, first_step=None, max_steps=200_000, max_wall_time=120.0):
    """Integrate ``x' = fun(t, x)`` from ``x0`` at ``t0``, reporting at the
    increasing times ``t`` (``>= t0``), with the stepping and the budgets
    of :func:`simulate` (no events).  Returns ``(X, info)``: the states,
    shape ``(len(t), len(x0))``, and a dict of ``nfev``, ``njev``,
    ``n_steps``, ``wall_time``.

    Raises :class:`SimulationError` as :func:`simulate` does (a budget
    reached, a solver failure, a non-finite state).  For the package: the
    sensitivities (:mod:`lineargraph.sim.sensitivity`) integrate with it.
    """
    opts = options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time)
    budget = Budget(opts["max_steps"], opts["max_wall_time"])
    t = np.asarray(t, dtype=float).reshape(-1)
    x0 = np.array(x0, dtype=float)
    X = [x0.copy()] if t.size and t[0] == t0 else []

    def record(sol, t_old, t_new, te, y_new):
        X.extend(sol(tt) for tt in te[(te > t_old) & (te <= t_new)])

    nfev = njev = 0
    if t.size and t[-1] > t0:
        _, _, _, nfev, njev = segment(fun, jac, (), float(t0), x0, float(t[-1]), method, opts,
                                       budget, record, t)
    X = np.array(X, dtype=float).reshape(len(X), x0.size)
    return X, dict(nfev=nfev, njev=njev, n_steps=budget.steps,
                   wall_time=time.perf_counter() - budget.start)


def run(make_engine, t_end, x0=None, *, method=None, rtol=1e-6, atol=1e-9, max_step=None,
        first_step=None, t_eval=None, dt=None, n_points=None, max_steps=200_000,
        max_wall_time=120.0):
    """The integration of :func:`lineargraph.simulate` (its arguments but the
    model's, checked here first): ``make_engine()`` gives the engine, an
    ``_Engine`` of :mod:`lineargraph.sim.driver` (symbolic) or a
    :class:`CodeEngine` (a cache entry of generated code), whose modes are
    switched by the same logic (:class:`Modes`).  Returns the
    :class:`SimulationResult`."""
    t_end = positive("t_end", t_end)
    opts = options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time)
    if t_eval is not None:
        t_eval = real_values("t_eval", t_eval).reshape(-1)
        if not np.all(np.isfinite(t_eval)):
            raise SimulationError(f"t_eval: non-finite time(s) "
                                  f"{', '.join(map(str, t_eval[~np.isfinite(t_eval)]))}")
        if t_eval.size == 0 or np.any(np.diff(t_eval) <= 0) or t_eval[0] < 0 or t_eval[-1] > t_end:
            raise SimulationError("t_eval must be increasing times within [0, t_end]")
    grid = output_grid(t_end, dt=dt, n_points=n_points, t_eval=t_eval)
    sides = grid is not None  # a requested grid also gets both sides of each event
    if sides:
        t_eval = grid

    eng = make_engine()
    names = list(eng.state_names)
    x = as_x0(x0, names)
    budget = Budget(opts["max_steps"], opts["max_wall_time"], lambda: eng.setup_time)

    # initial mode (at t = 0: an input without a value there is named)
    try:
        if eng.switching:
            b0 = eng.binding(frozenset(), tuple((n, 1.0) for n in eng.switching))
            stuck, dirs = set(), {}
            for n in eng.switching:
                U = float(eng.velocity(b0, n)(0.0, x)[0])
                if U == 0.0:
                    stuck.add(n)
                    dirs[n] = 1.0
                else:
                    dirs[n] = 1.0 if U > 0 else -1.0
            b, xm = eng.settle(0.0, x, stuck, dirs)
        else:
            b = eng.binding()
            xm = x

        auto = method is None
        if auto:
            est = _stiffness(_jacobian_at(b, 0.0, xm), t_end)
            method, info = choose_method(_jacobian_at(b, 0.0, xm), t_end)
            choices = [dict(t=0.0, method=method, reason="initial state", **(est or {}))]
        else:
            info = f"{method}: given by the caller"
            choices = [dict(t=0.0, method=method, reason="given by the caller")]
    except LineargraphError:
        raise
    except EVALUATION_ERRORS as exc:
        raise evaluation_error(exc, 0.0, eng.input_fault) from exc

    T, X, M = [0.0], [x.copy()], [b.key]

    to_base_maps = {}  # mode key -> the map of its state to the base mode's

    def to_base(bb, tt, xx):
        if not eng.switching:
            return np.array(xx, dtype=float)
        f = to_base_maps.get(bb.key)
        if f is None:
            base_b = eng.binding(frozenset(), tuple(
                (n, dict(bb.key[1]).get(n, 1.0)) for n in eng.switching))
            f = to_base_maps[bb.key] = eng.mapper(bb, base_b)
        return f(tt, xx)

    def record(bb, sol, t_old, t_new, te, y_new):
        if te is not None:
            sel = te[(te > t_old) & (te <= t_new)]
            for tt in sel:
                T.append(float(tt))
                X.append(to_base(bb, tt, sol(tt)))
                M.append(bb.key)
        else:
            T.append(float(t_new))
            X.append(to_base(bb, t_new, y_new))
            M.append(bb.key)

    if t_eval is not None:
        if t_eval[0] > 0:
            T, X, M = [], [], []

    nfev = njev = 0
    events = []
    t = 0.0
    stall = 0
    sampling, seg_opts = (math.inf, ()), opts
    if eng.switching:
        # events depend on the inputs: sample them at the inputs' time scale in every
        # mode, and keep the solver's steps within a few samples (no step over a period)
        sampling = eng.event_resolution(t_end, opts["max_step"])
        seg_opts = dict(opts, max_step=min(opts["max_step"], 4 * sampling[0]))

    def held(bb, tt, xx, h):
        """The explicit steps (last one ``h``) are held by stability: the
        stiffness estimate of mode ``bb`` at ``(tt, xx)``, or None."""
        if not h < 0.5 * seg_opts["max_step"] or (t_end - tt) / h < STEPS_LEFT_TO_SWITCH:
            return None
        est = _stiffness(_jacobian_at(bb, tt, xx), t_end - tt)
        if est is None or est["fastest_modulus"] * h < STABILITY_HELD:
            return None
        return dict(est, step=float(h))

    def switch(tt, why, est):
        nonlocal method, info
        method = "Radau"
        choices.append(dict(t=float(tt), method=method, reason=why, **est))
        info += f"; switched to Radau at t = {tt:.3g} s: {why}"

    while True:
        found = []
        t_new, x_new, ev, nf, nj = segment(
            b.bound.rhs, b.bound.jac if b.bound.jac_matrix is None else b.bound.jac_matrix,
            b.events, t, xm, t_end, method, seg_opts, budget,
            lambda *a, b=b: record(b, *a), t_eval, eng.input_fault, sampling,
            (lambda tt, xx, h, b=b: bool(found.append(held(b, tt, xx, h)) or found[-1]))
            if auto else None)
        nfev += nf
        njev += nj
        if ev is None:
            break
        if ev == _STIFF:
            est = found[-1]
            switch(t_new, f"stiff (the explicit steps were held at {_duration(est['step'])} by "
                          f"a mode of time scale {_duration(1 / est['fastest_modulus'])}, with "
                          f"{_duration(t_end - t_new)} to go)", est)
            t, xm = t_new, x_new
            if t >= t_end:
                break
            continue
        _, _, label, name, kind = b.events[ev]
        events.append((float(t_new), label))
        stall = stall + 1 if t_new - t <= 1e-12 * max(1.0, abs(t_end)) else 0
        if stall > 4 * len(eng.switching) + 4:
            raise SimulationError(f"friction {name!r}: stick/slip switching without progress at "
                                  f"t={t_new:.6g} s (Zeno behaviour)")
        budget.steps += 1
        budget.check(t_new)
        x_base = to_base(b, t_new, x_new)
        stuck = set(b.key[0])
        dirs = dict(b.key[1])
        if kind == "stop":
            stuck.add(name)
            dirs[name] = 1.0
        else:
            stuck.discard(name)
            dirs[name] = 1.0 if kind == "break+" else -1.0
        # a slipping element reaching zero velocity sticks if its constraint force is
        # within the static limit (else it slides on in the direction of that force)
        b_before = b
        b, xm = eng.settle(t_new, x_base, stuck, dirs)
        if sides:  # the grid with the state just before and just after the switch
            if not (T and T[-1] == t_new and M[-1] == b_before.key):
                T.append(float(t_new))
                X.append(x_base)
                M.append(b_before.key)
            T.append(float(t_new))
            X.append(to_base(b, t_new, xm))
            M.append(b.key)
        if auto and method not in _IMPLICIT:  # the new mode judged at the switch state
            est = _stiffness(_jacobian_at(b, t_new, xm), t_end - t_new)
            if est is not None and est["stiff"]:
                switch(t_new, f"stiff after {label!r} ({_scales(est)})", est)
        if t_eval is None:
            T.append(float(t_new))
            X.append(to_base(b, t_new, xm))
            M.append(b.key)
        t = t_new
        if t >= t_end:
            break
    wall = budget.elapsed()
    return _result(eng, T, X, M, method, info, nfev, njev, budget.steps, events, wall, choices)



def _jacobian_at(b, t, x):
    """The Jacobian of binding ``b`` at ``(t, x)`` (an array)."""
    if b.bound.jac_matrix is not None:
        return b.bound.jac_matrix
    return b.bound.jac(t, x)



# ------------------------------------------------------------ mode logic
def event_function(f, kind, level=0.0):
    """The event function ``g(t, x)`` of a friction event: ``f(t, x)[0]``
    (``kind`` ``"stop"``: the sliding velocity), minus the static limit
    ``level`` (``"break+"``) or plus it (``"break-"``).  When ``f`` is
    affine in the state (``f.linear = (C, d)``,
    :func:`~lineargraph.numeric.compiled.linear_function`), ``g.affine`` is
    ``(c, offset, scale)``: ``g(t, x) = c @ x + offset`` (to rounding), and
    the magnitude of the offset's terms, which bound the event over a step
    (:func:`_quiet_events`)."""
    shift = 0.0 if kind == "stop" else -float(level) if kind == "break+" else float(level)
    if kind == "stop":
        def g(t, x):
            return float(f(t, x)[0])
    elif kind == "break+":
        def g(t, x):
            return float(f(t, x)[0]) - level
    else:
        def g(t, x):
            return float(f(t, x)[0]) + level
    lin = getattr(f, "linear", None)
    if lin is not None:
        C, d = lin
        g.affine = (np.asarray(C[0], dtype=float), float(d[0]) + shift,
                    abs(float(d[0])) + abs(shift))
    return g


def mode_key_text(key):
    """A mode key ``(stuck, dirs)`` as text (a cache entry's key of a mode)."""
    return json.dumps([sorted(key[0]), [[n, float(d)] for n, d in key[1]]])


class Modes:
    """The mode logic of a hybrid (stick-slip) engine, shared by the
    symbolic engine and :class:`CodeEngine`: what they provide is
    ``binding``, ``mapper``, ``friction_force``, ``static`` and
    ``switching`` (the names of the friction elements that stick and slip)."""

    def settle(self, t, x_base, stuck, dirs):
        """The consistent mode at a switching instant: iterate until every
        stuck element's constraint force is within its static limit."""
        stuck = set(stuck)
        dirs = dict(dirs)
        base_b = self.binding(frozenset(), tuple((n, dirs.get(n, 1.0)) for n in self.switching))
        for _ in range(2 * len(self.switching) + 2):
            b = self.binding(frozenset(stuck), tuple((n, dirs[n]) for n in self.switching
                                                     if n not in stuck))
            x = self.mapper(base_b, b)(t, x_base)
            released = False
            for n in sorted(stuck):
                F = self.friction_force(b, n, t, x)
                fs = self.static(n)
                if abs(F) >= fs:
                    stuck.discard(n)
                    dirs[n] = 1.0 if F > 0 else -1.0
                    released = True
                    break
            if not released:
                return b, x
        raise SimulationError(f"friction: no consistent stick/slip mode at t={t:.6g} s")


class Miss(Exception):
    """A cache entry of generated code lacks what the run needs (a mode, a
    map, an event sampling): the caller runs again without it."""


class _Bound:
    """The bound functions of a mode from a cache entry: ``rhs(t, x)``,
    ``jac(t, x)`` or the constant ``jac_matrix``."""

    def __init__(self, rhs, jac, jac_matrix):
        self.rhs, self.jac, self.jac_matrix = rhs, jac, jac_matrix


class CodeEngine(Modes):
    """The engine of a simulation from a cache entry of generated code
    (:func:`lineargraph.sim.driver.code_entry` writes it): each mode's
    functions executed from their cached source, the names, units, static
    limits and event samplings from the entry; no sympy.  What the entry
    lacks raises :class:`Miss`, but the branch variables a result is asked
    for later (``r.branch(...)``) and its ``model``, which come from
    ``symbolic()``: the symbolic engine, made on first use."""

    def __init__(self, entry, symbolic, functions=None):
        self.entry = entry
        self._make_symbolic = symbolic
        self._symbolic = None
        self.state_names = tuple(entry["states"])
        self.input_names = tuple(entry["inputs"])
        self.output_names = tuple(entry["outputs"])
        self.name = entry["name"]
        self.switching = list(entry["switching"])
        self.has_modes = bool(entry["has_modes"])
        self.units = dict(entry["units"])
        self.setup_time = 0.0
        self._modes = {b["key"]: b for b in entry["bindings"]}
        self._maps_data = {(a, b): f for a, b, f in entry["maps"]}
        # the functions executed from the entry, by index (shared by the engines of one entry)
        self._functions = {} if functions is None else functions
        self._bindings = {}
        self._maps = {}

    # the symbolic side, on first use
    def symbolic(self):
        """The symbolic engine of the same run (derives the model)."""
        if self._symbolic is None:
            self._symbolic = self._make_symbolic()
        return self._symbolic

    #: the model of a result: derived on first use (``model_loader``)
    model = None

    def model_loader(self):
        """The symbolic engine's model (the all-sliding mode's)."""
        return self.symbolic().model

    def _function(self, i):
        if i not in self._functions:
            start = time.perf_counter()
            self._functions[i] = function_from_source(self.entry["functions"][i])
            self.setup_time += time.perf_counter() - start
        return self._functions[i]

    def _role(self, b, role):
        i = self._modes[mode_key_text(b.key)]["roles"].get(role)
        if i is None:
            raise Miss(role)
        f = self._function(i)
        if getattr(f, "linear", None) is not None:
            return f  # f(t, x) = C @ x + d (its ``linear`` bounds the events)
        return lambda t, x, f=f: f(t, x, ())

    def binding(self, stuck=frozenset(), dirs=()):
        key = (frozenset(stuck), tuple(sorted(dirs)))
        if key in self._bindings:
            return self._bindings[key]
        data = self._modes.get(mode_key_text(key))
        if data is None:
            raise Miss("mode")
        start = time.perf_counter()
        rhs = data["rhs"]
        if "affine" in rhs:
            A, b0, idx, bf = rhs["affine"]
            fun = affine_from_parts(np.array(A, dtype=float).reshape(len(b0), len(b0)), b0, idx,
                                    None if bf is None else self._function(bf))
        else:
            fun = self._function(rhs["function"])
        jac = data["jac"]
        if "matrix" in jac:
            matrix = np.array(jac["matrix"], dtype=float).reshape(jac["shape"])
            bound = _Bound(fun, None, matrix)
        else:
            bound = _Bound(fun, self._function(jac["function"]), None)
        b = Binding(None, key, bound, [])
        self._bindings[key] = b
        b.events = [(event_function(self._role(b, role), kind, level), direction, label, name,
                     kind) for role, direction, label, name, kind, level in data["events"]]
        self.setup_time += time.perf_counter() - start
        return b

    def mapper(self, src, dst):
        k = (src.key, dst.key)
        if k not in self._maps:
            kt = (mode_key_text(src.key), mode_key_text(dst.key))
            if kt not in self._maps_data:
                raise Miss("map")
            i = self._maps_data[kt]
            if i is None:
                self._maps[k] = lambda t, x: np.array(x, dtype=float)
            else:
                f = self._function(i)
                self._maps[k] = lambda t, x, f=f: f(t, x, ())
        return self._maps[k]

    def velocity(self, b, name):
        return self._role(b, f"velocity:{name}")

    def friction_force(self, b, name, t, x):
        return float(self._role(b, f"force:{name}")(t, x)[0])

    def static(self, name):
        return self.entry["static"][name]

    def branch_function(self, b, name):
        try:
            return self._role(b, f"branch:{name}")
        except Miss:  # a branch variable the entry does not hold: the symbolic engine's
            sym = self.symbolic()
            return sym.branch_function(sym.binding(*b.key), name)

    def input_function(self, b):
        i = self._modes[mode_key_text(b.key)]["roles"].get("u")
        if i is None:
            sym = self.symbolic()
            return sym.input_function(sym.binding(*b.key))
        return self._function(i)

    def event_resolution(self, t_end, max_step=math.inf):
        k = f"{float(t_end)!r} {float(max_step)!r}"
        if k not in self.entry["sampling"]:
            raise Miss("sampling")
        dt, breaks = self.entry["sampling"][k]
        return float(dt), [float(v) for v in breaks]

    def input_fault(self, t):
        return None  # an error on a cached run: run again without the cache (its message)
