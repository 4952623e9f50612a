"""LTI metrics, written once and batched: every function takes stacks of
matrices, ``A`` of shape ``(k, n, n)``, ``B`` ``(k, n, m)``, ``C``
``(k, p, n)``, ``D`` ``(k, p, m)`` (``k`` parameter sets), and returns arrays
whose first axis is ``k``.

The scalar analysis functions (:func:`lineargraph.analysis.modes`,
:func:`~lineargraph.analysis.steady_state_gain`, ...) are these with
``k = 1``; the parameter studies (:mod:`lineargraph.analysis.studies`) call
them on whole chunks of parameter sets.

* :func:`eigenvalues`: sorted by increasing ``|Re lambda|``, ties by
  increasing ``Im lambda`` (the slowest mode first, a conjugate pair with
  its negative imaginary part first);
  :func:`natural_frequencies`, :func:`damping_ratios`,
  :func:`time_constants`, :func:`spectral_abscissa`, :func:`min_damping`
  and :func:`stiffness_ratio` of those eigenvalues.
* :func:`frequency_response` ``C (j omega I - A)^-1 B + D`` and
  :func:`dc_gain` ``D - C A^-1 B``.
* :func:`step_response` and :func:`impulse_response`, exact at the sample
  times (modal form where the eigenvectors are well conditioned, matrix
  exponential of the augmented system otherwise), and :func:`step_info`.

Examples
--------
>>> import numpy as np
>>> A = np.array([[[-1.0]], [[-2.0]]]); B = np.ones((2, 1, 1))
>>> C = np.ones((2, 1, 1)); D = np.zeros((2, 1, 1))
>>> dc_gain(A, B, C, D)[:, 0, 0]
array([1. , 0.5])
>>> eigenvalues(A)[:, 0].real
array([-1., -2.])
"""

import numpy as np

from .._api import checked_arguments
from ..exceptions import AnalysisError

__all__ = ["eigenvalues", "natural_frequencies", "damping_ratios", "time_constants",
           "spectral_abscissa", "min_damping", "stiffness_ratio", "frequency_response",
           "dc_gain", "step_response", "impulse_response", "step_info", "time_grid",
           "frequency_grid"]

# condition number of A above which it counts as singular (dc_gain)
_SINGULAR_COND = 1e14
# condition number of the eigenvector matrix above which the modal form is
# not trusted (defective or nearly defective A): matrix exponential instead
_MODAL_COND = 1e8


def _stack(M, what, ndim=3):
    M = np.asarray(M)
    if M.ndim != ndim:
        raise AnalysisError(f"{what} must be a stack of matrices of shape (k, rows, columns); "
                            f"got shape {M.shape}")
    return M


def _names(names, n, prefix):
    return list(names) if names is not None else [f"{prefix}{i}" for i in range(n)]


# ------------------------------------------------------------------- modes
@checked_arguments
def eigenvalues(A):
    """Eigenvalues of each state matrix, in one order: increasing
    ``|Re lambda|``, ties by increasing ``Im lambda``.

    Parameters
    ----------
    A : array (k, n, n)
        State matrices of ``k`` systems of ``n`` states, 1/s.

    Returns
    -------
    ndarray (k, n) complex
        Eigenvalues, 1/s, one row per system.

    Examples
    --------
    >>> import numpy as np
    >>> eigenvalues(np.array([[[-3.0, 0.0], [0.0, -1.0]]]))
    array([[-1.+0.j, -3.+0.j]])
    """
    A = _stack(A, "A")
    if A.shape[-1] == 0:
        return np.zeros(A.shape[:1] + (0,), complex)
    lam = np.linalg.eigvals(A).astype(complex)
    order = np.lexsort((lam.imag, np.abs(lam.real)), axis=-1)
    return np.take_along_axis(lam, order, axis=-1)


@checked_arguments
def natural_frequencies(lam):
    """``|lambda|``, rad/s, of eigenvalues ``lam`` (any shape).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; any shape.

    Returns
    -------
    ndarray of float
        Natural frequencies, rad/s, of the shape of ``lam``.

    Examples
    --------
    >>> natural_frequencies([[-3 + 4j]])
    array([[5.]])
    """
    return np.abs(np.asarray(lam, complex))


@checked_arguments
def damping_ratios(lam):
    """``-Re(lambda) / |lambda|`` (1 for a pole at zero).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; any shape.

    Returns
    -------
    ndarray of float
        Damping ratios (dimensionless), of the shape of ``lam``.

    Examples
    --------
    >>> damping_ratios([[-3 + 4j, 0j]])
    array([[0.6, 1. ]])
    """
    lam = np.asarray(lam, complex)
    wn = np.abs(lam)
    return np.where(wn > 0, -lam.real / np.where(wn > 0, wn, 1.0), 1.0)


@checked_arguments
def time_constants(lam):
    """``-1 / Re(lambda)``: ``inf`` for a pole on the imaginary axis,
    negative for an unstable one.

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; any shape.

    Returns
    -------
    ndarray of float
        Time constants, s, of the shape of ``lam``.

    Examples
    --------
    >>> time_constants([[-2 + 1j, 1j]])
    array([[0.5, inf]])
    """
    re = np.asarray(lam, complex).real
    return np.where(re != 0, -1.0 / np.where(re != 0, re, 1.0), np.inf)


@checked_arguments
def spectral_abscissa(lam):
    """The largest real part of each row of eigenvalues (``-inf`` for no
    states).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; shape (k, n) for k systems of n states (any leading shape).

    Returns
    -------
    ndarray of float
        The largest real part, 1/s, of each row: shape ``lam.shape[:-1]``.

    Examples
    --------
    >>> spectral_abscissa([[-1 + 2j, -0.5 + 0j]])
    array([-0.5])
    """
    return np.max(np.asarray(lam, complex).real, axis=-1, initial=-np.inf)


@checked_arguments
def min_damping(lam):
    """The smallest damping ratio of each row of eigenvalues (1 for no
    states).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; shape (k, n) for k systems of n states (any leading shape).

    Returns
    -------
    ndarray of float
        The smallest damping ratio of each row: shape ``lam.shape[:-1]``.

    Examples
    --------
    >>> min_damping([[-3 + 4j, -1 + 0j]])
    array([0.6])
    """
    return np.min(damping_ratios(lam), axis=-1, initial=1.0)


@checked_arguments
def stiffness_ratio(lam):
    """``max |Re lambda| / min |Re lambda|`` over the eigenvalues of each row
    with nonzero real part (1 when there are none).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues (poles), 1/s; shape (k, n) for k systems of n states (any leading shape).

    Returns
    -------
    ndarray of float
        The stiffness ratio (dimensionless) of each row: shape
        ``lam.shape[:-1]``.

    Examples
    --------
    >>> stiffness_ratio([[-1.0 + 0j, -1000.0 + 0j, 0j]])
    array([1000.])
    """
    re = np.abs(np.asarray(lam, complex).real)
    nz = re > 0
    hi = np.max(np.where(nz, re, 0.0), axis=-1, initial=0.0)
    lo = np.min(np.where(nz, re, np.inf), axis=-1, initial=np.inf)
    return np.where(np.isfinite(lo), hi / np.where(np.isfinite(lo), lo, 1.0), 1.0)


# -------------------------------------------------------- frequency domain
@checked_arguments
def frequency_response(A, B, C, D, omega):
    """``H(j omega) = C (j omega I - A)^-1 B + D`` on the grid ``omega``.

    Parameters
    ----------
    A : array (k, n, n)
        State matrices of ``k`` systems.
    B : array (k, n, m)
        Input matrices.
    C : array (k, p, n)
        Output matrices.
    D : array (k, p, m)
        Feedthrough matrices.
    omega : array_like of float
        Angular frequencies, rad/s (flattened to ``nw`` values).

    Returns
    -------
    ndarray (k, nw, p, m) complex
        ``H[i, w, j, l]``: from input ``l`` to output ``j`` of system ``i``
        at ``omega[w]``.

    Raises
    ------
    AnalysisError
        When ``j omega`` is an eigenvalue of ``A`` (a pole on the imaginary
        axis at a grid frequency).

    Examples
    --------
    >>> import numpy as np
    >>> H = frequency_response(-np.ones((1, 1, 1)), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
    ...                        np.zeros((1, 1, 1)), [1.0])
    >>> H[0, 0, 0, 0]
    np.complex128(0.5-0.5j)
    """
    A, B, C, D = (_stack(M, w) for M, w in ((A, "A"), (B, "B"), (C, "C"), (D, "D")))
    w = np.asarray(omega, float).reshape(-1)
    n = A.shape[-1]
    M = 1j * w[None, :, None, None] * np.eye(n) - A[:, None]
    try:
        X = np.linalg.solve(M, np.broadcast_to(B[:, None], M.shape[:2] + B.shape[1:]))
    except np.linalg.LinAlgError:
        raise AnalysisError("the frequency response is undefined on the grid: j*omega is a pole "
                            "(an eigenvalue of A on the imaginary axis, e.g. a free integrator "
                            "at omega = 0)") from None
    return C[:, None] @ X + D[:, None]


def _free_integrator(A, states):
    """Names of the states in the null space of the singular ``A``."""
    if A.shape[0] == 0:
        return "(no states)"
    _, sv, Vh = np.linalg.svd(A)
    v = np.abs(Vh[-1])
    idx = np.nonzero(v > 1e-6 * v.max())[0]
    return ", ".join(str(states[i]) for i in idx)


@checked_arguments
def dc_gain(A, B, C, D, *, states=None, name="model"):
    """DC gain ``G(0) = D - C A^-1 B`` of each system.

    Parameters
    ----------
    A, B, C, D : arrays (k, ...)
        State-space matrices of ``k`` systems, shaped as in
        :func:`frequency_response`.
    states : sequence of str, optional
        State names, to name the free integrator in the error.
    name : str
        The model's name, for the error.

    Returns
    -------
    ndarray (k, p, m)

    Raises
    ------
    AnalysisError
        When an ``A`` is singular: a pole at zero (a free integrator), so
        no unique steady state.  The message names the states that
        integrate freely (and the parameter set, when ``k > 1``).

    Examples
    --------
    >>> import numpy as np
    >>> dc_gain(np.zeros((1, 1, 1)), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
    ...         np.zeros((1, 1, 1)), states=["U_m"], name="free mass")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.AnalysisError: model 'free mass': the state matrix is singular: a pole at zero (a free integrator in U_m), so there is no unique steady state
    """
    A, B, C, D = (_stack(M, w) for M, w in ((A, "A"), (B, "B"), (C, "C"), (D, "D")))
    k, n = A.shape[0], A.shape[-1]
    states = _names(states, n, "x")
    if n == 0:
        return np.array(D, float, copy=True)
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(A)
    bad = np.nonzero(~(np.isfinite(cond) & (cond <= _SINGULAR_COND)))[0]
    if bad.size:
        i = int(bad[0])
        where = f" (parameter set {i})" if k > 1 else ""
        raise AnalysisError(
            f"model {name!r}{where}: the state matrix is singular: a pole at zero (a free "
            f"integrator in {_free_integrator(A[i], states)}), so there is no unique steady state")
    return D - C @ np.linalg.solve(A, B)


# ------------------------------------------------------------- time domain
def _check_times(t):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) <= 0) or not np.all(np.isfinite(t)):
        raise AnalysisError("time vector t must be 1-D, finite and strictly increasing")
    return t


def _response(A, B, C, t, kind):
    """``C x(t)`` (k, nt, p, m) for ``x' = A x``: ``x(0) = B`` (impulse) or
    ``x' = A x + B``, ``x(0) = 0`` (unit step of each input column)."""
    k, n, m = B.shape
    p = C.shape[1]
    y = np.zeros((k, t.size, p, m))
    if n == 0 or m == 0 or p == 0:
        return y
    with np.errstate(all="ignore"):
        lam, V = np.linalg.eig(A)
        cond = np.linalg.cond(V)
    good = np.isfinite(cond) & (cond < _MODAL_COND)
    real = good & np.all(lam.imag == 0, axis=1)
    for sel, dtype in ((real, float), (good & ~real, complex)):
        if not sel.any():
            continue
        lg, Vg = (lam[sel].real, V[sel].real) if dtype is float else (lam[sel], V[sel])
        W = np.linalg.solve(Vg, B[sel].astype(dtype))  # (G, n, m): V^-1 B
        CV = C[sel] @ Vg  # (G, p, n)
        lt = lg[:, None, :] * t[None, :, None]  # (G, nt, n)
        with np.errstate(over="ignore", invalid="ignore"):
            if kind == "impulse":
                phi = np.exp(lt)
            else:  # (e^(lambda t) - 1) / lambda, accurate, and t in the limit lambda -> 0
                zero = lg == 0
                phi = np.expm1(lt) / np.where(zero, 1, lg)[:, None, :]
                if zero.any():
                    gi, ki = np.nonzero(zero)
                    phi[gi, :, ki] = t
        yy = np.einsum("gpn,gtn,gnm->gtpm", CV, phi, W)
        y[sel] = yy.real if dtype is complex else yy
    bad = np.nonzero(~good)[0]
    if bad.size:
        from scipy.linalg import expm

        # augmented z = [x; w], z' = [[A, B], [0, 0]] z: x(t) = e^(At) x0 + int e^(As) ds B w
        Ab, Bb = A[bad], B[bad]
        M = np.zeros((bad.size, n + m, n + m))
        M[:, :n, :n], M[:, :n, n:] = Ab, Bb
        Z0 = np.zeros((bad.size, n + m, m))
        if kind == "impulse":
            M[:, :n, n:] = 0.0
            Z0[:, :n] = Bb
        else:
            Z0[:, n:] = np.eye(m)
        dt = np.diff(t)
        if dt.size and np.allclose(dt, dt[0], rtol=1e-9, atol=0):
            Z = np.empty((bad.size, t.size, n + m, m))
            Z[:, 0] = expm(M * t[0]) @ Z0 if t[0] != 0 else Z0
            E = expm(M * dt[0])
            for i in range(1, t.size):
                Z[:, i] = E @ Z[:, i - 1]
        else:
            Z = expm(M[:, None] * t[None, :, None, None]) @ Z0[:, None]
        y[bad] = np.einsum("bpn,btnm->btpm", C[bad], Z[:, :, :n])
    return y


@checked_arguments
def step_response(A, B, C, D, t):
    """Responses from rest to a unit step of each input, exact at the
    samples ``t`` (any increasing grid, even uneven).

    Parameters
    ----------
    A : array (k, n, n)
        State matrices of ``k`` systems.
    B : array (k, n, m)
        Input matrices.
    C : array (k, p, n)
        Output matrices.
    D : array (k, p, m)
        Feedthrough matrices (the response's jump at ``t = 0``).
    t : array_like (nt,)
        Sample times, s: 1-D, finite, strictly increasing; the step is
        applied at ``t = 0``.

    Returns
    -------
    ndarray (k, nt, p, m)
        ``y[i, :, j, l]``: output ``j`` of system ``i`` for a unit step of
        input ``l``.

    Examples
    --------
    >>> import numpy as np
    >>> y = step_response(-np.ones((1, 1, 1)), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
    ...                   np.zeros((1, 1, 1)), [0.0, 1.0])
    >>> y[0, :, 0, 0].round(4)
    array([0.    , 0.6321])
    """
    A, B, C, D = (_stack(M, w) for M, w in ((A, "A"), (B, "B"), (C, "C"), (D, "D")))
    t = _check_times(t)
    return _response(A, B, C, t, "step") + D[:, None]


@checked_arguments
def impulse_response(A, B, C, t):
    """Responses ``C e^(At) B`` to a unit impulse of each input (the
    ``D delta(t)`` term left out).

    Parameters
    ----------
    A : array (k, n, n)
        State matrices of ``k`` systems.
    B : array (k, n, m)
        Input matrices.
    C : array (k, p, n)
        Output matrices.
    t : array_like (nt,)
        Sample times, s: 1-D, finite, strictly increasing; the impulse is
        applied at ``t = 0``.

    Returns
    -------
    ndarray (k, nt, p, m)
        ``y[i, :, j, l]``: output ``j`` of system ``i`` for a unit impulse
        of input ``l``.

    Examples
    --------
    >>> import numpy as np
    >>> y = impulse_response(-np.ones((1, 1, 1)), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
    ...                      [0.0, 1.0])
    >>> y[0, :, 0, 0].round(4)
    array([1.    , 0.3679])
    """
    A, B, C = (_stack(M, w) for M, w in ((A, "A"), (B, "B"), (C, "C")))
    t = _check_times(t)
    return _response(A, B, C, t, "impulse")


@checked_arguments
def step_info(t, y, *, settling=0.02):
    """Step characteristics along the last axis of ``y`` (time samples at
    ``t``): final value, overshoot (percent), rise time (10-90 %), settling
    time (last exit from the ``settling`` band, relative to ``t[0]``) and
    peak.

    Parameters
    ----------
    t : array (nt,)
        Sample times, s (increasing).
    y : array (..., nt)
        Step responses, sampled at ``t`` along the last axis.
    settling : float
        Half-width of the settling band, as a fraction of the step
        ``y[..., -1] - y[..., 0]`` (default 0.02: 2 %).

    Returns
    -------
    dict of arrays of shape ``y.shape[:-1]``
        ``final_value``, ``overshoot``, ``rise_time``, ``settling_time``,
        ``peak``.  A response that does not move has all zero (and its
        value as final value and peak).

    Examples
    --------
    >>> import numpy as np
    >>> tt = np.linspace(0, 10, 2001)
    >>> info = step_info(tt, np.stack([1 - np.exp(-tt), 1 - np.exp(-2 * tt)]))
    >>> info["settling_time"].round(2), info["overshoot"]
    (array([3.91, 1.96]), array([0., 0.]))
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if y.shape[-1:] != t.shape:
        raise AnalysisError(f"step_info: y has {y.shape[-1:]} samples along its last axis, "
                            f"t has {t.shape}")
    y0, yf = y[..., 0], y[..., -1]
    span = yf - y0
    zero = span == 0
    rel = (y - y0[..., None]) / np.where(zero, 1.0, span)[..., None]
    top = rel.max(axis=-1)
    over = np.maximum(0.0, top - 1.0) * 100.0
    i10 = np.argmax(rel >= 0.1, axis=-1)
    i90 = np.argmax(rel >= 0.9, axis=-1)
    outside = np.abs(rel - 1.0) > settling
    last = t.size - 1 - np.argmax(outside[..., ::-1], axis=-1)
    nxt = np.minimum(last + 1, t.size - 1)
    ts = np.where(outside.any(axis=-1), np.where(last + 1 < t.size, t[nxt] - t[0], np.inf), 0.0)
    return dict(final_value=yf, overshoot=np.where(zero, 0.0, over),
                rise_time=np.where(zero, 0.0, t[i90] - t[i10]),
                settling_time=np.where(zero, 0.0, ts),
                peak=np.where(zero, yf, y0 + span * top))


# ------------------------------------------------------------- default grids
@checked_arguments
def time_grid(lam, n=1000):
    """A time grid over seven of the slowest stable time constants of the
    eigenvalues ``lam`` (one system, shape (n_states,)).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues of one system, 1/s (flattened); none gives the grid of
        a pole at -1.
    n : int
        Number of samples.

    Returns
    -------
    ndarray (n,)
        Evenly spaced times, s, from 0 to ``7 / min |Re lambda|`` over the
        stable eigenvalues (``70 / max(|lambda|, 1)`` when none is stable).

    Examples
    --------
    >>> time_grid([-1.0, -10.0], 8)[-1]
    np.float64(7.0)
    """
    lam = np.asarray(lam, complex).reshape(-1)
    if lam.size == 0:
        lam = np.array([-1.0 + 0j])
    re = np.abs(lam.real[lam.real < 0])
    slow = re.min() if re.size else max(np.abs(lam).max(), 1.0) / 10
    return np.linspace(0.0, 7.0 / slow, n)


@checked_arguments
def frequency_grid(lam, n=500):
    """A log grid from a hundredth of the slowest to a hundred times the
    fastest natural frequency of the eigenvalues ``lam`` (one system).

    Parameters
    ----------
    lam : array_like of complex
        Eigenvalues of one system, 1/s (flattened); poles at zero are
        ignored (all at zero, or none: a grid around 1 rad/s).
    n : int
        Number of frequencies.

    Returns
    -------
    ndarray (n,)
        Logarithmically spaced angular frequencies, rad/s.

    Examples
    --------
    >>> g = frequency_grid([-1.0, -100.0], 5); float(g[0]), float(g[-1])
    (0.01, 10000.0)
    """
    w = np.abs(np.asarray(lam, complex).reshape(-1))
    w = w[w > 0] if np.any(w > 0) else np.array([1.0])
    return np.logspace(np.log10(w.min()) - 2, np.log10(w.max()) + 2, n)
