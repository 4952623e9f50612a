"""Fast simulation of linear models: exact discretisation and sparse right-hand sides.

For ``x' = A x + B u``, ``y = C x + D u`` with inputs held constant over each
step of a uniform output grid (zero-order hold), the step map is exact:
``x[k+1] = Ad x[k] + Bd u[k]`` with ``[[Ad, Bd], [0, I]] = expm([[A, B], [0, 0]] dt)``.
Small models use the dense matrix exponential once (scipy.linalg.expm) and a
loop of matrix-vector products; large sparse models never form ``Ad``: they
use :func:`scipy.sparse.linalg.expm_multiply` on the augmented state.  For
the general (solve_ivp) path use :mod:`lineargraph.sim.driver`; for large
linear models there :func:`sparse_rhs` gives the right-hand side and its
sparse Jacobian.

Examples
--------
>>> import numpy as np
>>> from lineargraph.core.generators import rlc_ladder
>>> r = simulate_linear(rlc_ladder(1, values="unit"), np.linspace(0, 40, 401), u=1.0,
...                     outputs=["V_C1"])
>>> round(float(r.y[-1, 0]), 6)  # the capacitor charges to the 1 V source
1.0
>>> bool(np.allclose(r.branch("V_R1"), r["i_L1"]))  # any branch variable: V_R = R i, R = 1
True
"""

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from .._api import expect, checked_arguments
from ..core.model import StateModel
from ..core.system import System
from ..exceptions import AnalysisError, SimulationError
from ..numeric.fastpath import numeric_state_space
from ..numeric.lti import LTI
from .result import SimulationResult

__all__ = ["discretize", "simulate_linear", "sparse_rhs"]


def _as_ss(model, outputs):
    """The numeric LTI of ``model`` (System, StateModel or LTI)."""
    if isinstance(model, LTI):
        if outputs is not None:
            raise SimulationError(f"outputs= needs a System or a StateModel (the LTI "
                                  f"{model.name!r} has its outputs: "
                                  f"{', '.join(model.outputs) or 'none'})")
        return model
    if isinstance(model, System):
        return numeric_state_space(model, outputs=outputs)
    if isinstance(model, StateModel):
        if outputs is not None:
            model = model.with_outputs(outputs)
        try:
            return LTI.from_model(model)
        except AnalysisError as exc:
            raise SimulationError(f"simulate_linear: {exc}") from None
    raise SimulationError(f"expected a System, a StateModel or an LTI, got "
                          f"{type(model).__name__}")


@checked_arguments
def discretize(ss, dt):
    """Exact zero-order-hold discretisation ``(Ad, Bd)`` of ``ss`` (dense).

    Parameters
    ----------
    ss : NumericStateSpace
        The continuous model.
    dt : float
        Sampling period.

    Examples
    --------
    >>> from lineargraph.core.generators import rlc_ladder
    >>> from lineargraph.numeric.fastpath import numeric_state_space
    >>> Ad, Bd = discretize(numeric_state_space(rlc_ladder(1, values="unit")), 0.1)
    >>> Ad.shape, Bd.shape
    ((2, 2), (2, 1))
    """
    expect(ss, LTI, discretize, "ss")
    if not (dt > 0 and np.isfinite(dt)):
        raise SimulationError(f"step dt must be positive and finite, got {dt!r}")
    A = ss.A.toarray() if sps.issparse(ss.A) else np.asarray(ss.A, dtype=float)
    B = ss.B.toarray() if sps.issparse(ss.B) else np.asarray(ss.B, dtype=float)
    n, m = B.shape
    Maug = np.zeros((n + m, n + m))
    Maug[:n, :n], Maug[:n, n:] = A * dt, B * dt
    E = sla.expm(Maug)
    return E[:n, :n], E[:n, n:]


def _inputs_on_grid(u, t, nu):
    if u is None:
        return np.zeros((len(t), nu))
    if callable(u):
        U = np.array([np.atleast_1d(np.asarray(u(tk), dtype=float)) for tk in t])
    else:
        U = np.asarray(u, dtype=float)
        if U.ndim == 0 or (U.ndim == 1 and U.shape[0] == nu and len(t) != nu):
            U = np.broadcast_to(np.atleast_1d(U), (len(t), nu))
    if U.ndim == 1:
        U = U[:, None]
    if U.shape != (len(t), nu):
        raise SimulationError(f"inputs: expected shape ({len(t)}, {nu}) (grid points, inputs), "
                              f"got {U.shape}")
    return U


@checked_arguments
def simulate_linear(model, t, x0=None, u=None, *, outputs=None, method="auto"):
    """Simulate a linear model exactly on the uniform grid ``t``.

    Parameters
    ----------
    model : System, StateModel or LTI
        A System is turned into numbers by
        :func:`lineargraph.numeric.fastpath.numeric_state_space`, a (linear)
        StateModel by :meth:`lineargraph.numeric.LTI.from_model` at its own
        parameter values.
    t : array_like
        Uniform, increasing output times.
    x0 : array_like, optional
        Initial state (default zeros).
    u : float, array_like or callable, optional
        Inputs held over each step: a constant (per input), an array of
        shape ``(len(t), n_inputs)`` or ``u(t) -> array``; default zero.
    outputs : sequence of str, optional
        Output names (with a System or a StateModel).
    method : {"auto", "dense", "sparse"}
        ``dense``: expm once and matrix-vector steps; ``sparse``:
        expm_multiply on the augmented state; ``auto``: dense when the model
        has dense matrices.

    Returns
    -------
    SimulationResult
        ``kind="linear"``, ``method`` ``"zoh-dense"`` or ``"zoh-sparse"``;
        with a System, :meth:`~SimulationResult.branch` gives any branch
        variable.

    Examples
    --------
    >>> import numpy as np
    >>> from lineargraph.core.generators import rlc_ladder
    >>> t = np.linspace(0, 1, 11)
    >>> a = simulate_linear(rlc_ladder(3), t, u=1.0, method="dense")
    >>> b = simulate_linear(rlc_ladder(3), t, u=1.0, method="sparse")
    >>> bool(np.allclose(a.x, b.x, atol=1e-10))
    True
    """
    if method not in ("auto", "dense", "sparse"):
        raise SimulationError(f"method must be 'auto', 'dense' or 'sparse', got {method!r}")
    ss = _as_ss(model, outputs)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) < 2:
        raise SimulationError("t must be a 1-d grid of at least two times")
    dt = t[1] - t[0]
    if not dt > 0 or not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0):
        raise SimulationError("t must be uniform and increasing (exact discretisation uses one step)")
    n, nu = ss.order, len(ss.inputs)
    x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).copy()
    if x.shape != (n,):
        raise SimulationError(f"x0: expected {n} values (states {', '.join(ss.states[:4])} ...), "
                              f"got shape {x.shape}")
    U = _inputs_on_grid(u, t, nu)
    X = np.empty((len(t), n))
    X[0] = x
    use_sparse = method == "sparse" or (method == "auto" and ss.is_sparse)
    if not use_sparse:
        Ad, Bd = discretize(ss, dt)
        for k in range(len(t) - 1):
            x = Ad @ x + Bd @ U[k]
            X[k + 1] = x
    else:
        from scipy.sparse.linalg import expm_multiply

        A = sps.csr_matrix(ss.A)
        B = sps.csr_matrix(ss.B)
        Maug = sps.bmat([[A, B], [None, sps.csr_matrix((nu, nu))]], format="csr")
        constant = nu == 0 or bool(np.all(U == U[0]))
        if constant:
            v = np.concatenate([x, U[0]])
            Z = expm_multiply(Maug, v, start=0.0, stop=t[-1] - t[0], num=len(t), endpoint=True)
            X[:] = Z[:, :n]
        else:
            for k in range(len(t) - 1):
                v = expm_multiply(Maug * dt, np.concatenate([x, U[k]]))
                x = v[:n]
                X[k + 1] = x
    branch = None if not isinstance(model, System) else (
        lambda name: _linear_outputs(numeric_state_space(model, outputs=[name]), X, U)[:, 0])
    return SimulationResult(t, X, y=_linear_outputs(ss, X, U), u=U, states=ss.states,
                            outputs=ss.outputs, inputs=ss.inputs,
                            name=getattr(model, "name", "state space"), kind="linear",
                            method="zoh-sparse" if use_sparse else "zoh-dense", branch=branch)


def _linear_outputs(ss, X, U):
    C = ss.C.toarray() if sps.issparse(ss.C) else np.asarray(ss.C, dtype=float)
    D = ss.D.toarray() if sps.issparse(ss.D) else np.asarray(ss.D, dtype=float)
    return X @ C.T + U @ D.T


@checked_arguments
def sparse_rhs(model, u=None):
    """``(fun, jac)`` for :func:`scipy.integrate.solve_ivp` of a linear model:
    ``fun(t, x) = A x + B u(t)`` with a sparse ``A``, and ``jac`` the sparse
    ``A`` itself.

    Parameters
    ----------
    model : System, StateModel or LTI
    u : float, array_like or callable, optional
        Constant inputs or ``u(t) -> array``; default zero.

    Examples
    --------
    >>> from scipy.integrate import solve_ivp
    >>> from lineargraph.core.generators import rlc_ladder
    >>> fun, jac = sparse_rhs(rlc_ladder(200), u=1.0)
    >>> sol = solve_ivp(fun, (0, 1), [0.0] * 400, method="BDF", jac=jac)
    >>> sol.success
    True
    """
    ss = _as_ss(model, None)
    A = sps.csr_matrix(ss.A)
    B = sps.csr_matrix(ss.B)
    nu = B.shape[1]
    if callable(u):
        def fun(t, x):
            return A @ x + B @ np.atleast_1d(np.asarray(u(t), dtype=float))
    else:
        bu = B @ (np.zeros(nu) if u is None else np.broadcast_to(np.asarray(u, dtype=float), (nu,)))

        def fun(t, x):
            return A @ x + bu
    return fun, A
