"""Parameter estimation from measured trajectories.

:func:`read_measurements` reads a CSV of time and measured outputs (empty
or ``nan`` cells are gaps; the sampling may be uneven);
:func:`estimate` fits named parameters of a state model to it with
:func:`scipy.optimize.least_squares`, the Jacobian coming from the
forward sensitivity equations of the symbolic model, integrated by the
simulator's driver (:mod:`lineargraph.sim.sensitivity`).  The result gives the estimates, standard
errors (from the residual variance and ``(J^T J)^-1``), the correlation
matrix, and an :class:`IdentifiabilityWarning` when the data cannot pin
the parameters down (rank-deficient or ill-conditioned scaled sensitivity
matrix, correlations near +-1).

Examples
--------
>>> import numpy as np, lineargraph as lg
>>> from lineargraph import estimation
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 2.0); s.capacitor("C", "b", value=0.5)
>>> m = s.state_model(outputs=["V_C"])
>>> t = np.linspace(0.1, 3, 30)
>>> data = {"t": t, "V_C": 1 - np.exp(-t / 1.5)}      # measured with R*C = 1.5
>>> fit = estimation.estimate(m, data, ["R"])
>>> round(fit.values["R"], 6)
3.0
"""

from dataclasses import dataclass
import csv
import math
import re
import warnings

import numpy as np

from .._api import expect, check_kwargs, checked_arguments, params_alias
from ..exceptions import AnalysisError, SimulationError
from ..sim.result import unit_of
from ..sim.sensitivity import SensitivitySystem
from ..core.model import StateModel

__all__ = ["IdentifiabilityWarning", "Measurements", "read_measurements", "write_measurements",
           "Estimate", "estimate"]


class IdentifiabilityWarning(UserWarning):
    """The data do not determine the fitted parameters (some combination of
    them leaves the outputs unchanged, to the precision of the data)."""


@dataclass(frozen=True)
class Measurements:
    """Measured trajectories.

    Attributes
    ----------
    t : ndarray (nt,)
        Strictly increasing times.
    data : dict
        Output name to an (nt,) array, NaN where not measured.
    source : str
    """

    t: np.ndarray
    data: dict
    source: str = "data"

    @property
    def names(self):
        return tuple(self.data)


def _check_time(t, source):
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size == 0:
        raise AnalysisError(f"{source}: the time column is empty")
    if not np.all(np.isfinite(t)):
        i = int(np.nonzero(~np.isfinite(t))[0][0])
        raise AnalysisError(f"{source}: time is missing or not finite in data row {i + 1}")
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.nonzero(d <= 0)[0][0])
        raise AnalysisError(f"{source}: time is not increasing: t = {t[i + 1]:g} in data row "
                            f"{i + 2} follows t = {t[i]:g}")
    return t


#: A column name with its unit, as :meth:`SimulationResult.to_csv` writes it: ``U_m [m/s]``.
_WITH_UNIT = re.compile(r"^(.*?)\s*\[([^\[\]]*)\]$")


def _column_name(cell, time, source):
    """The name of a CSV column; a unit in brackets (``U_m [m/s]``) must be
    the SI unit of that variable (``s`` for time): the numbers are read as SI,
    so any other unit would be silently wrong."""
    m = _WITH_UNIT.match(cell)
    if m is None:
        return cell
    name, unit = m.group(1).strip(), m.group(2).strip()
    si = "s" if name == time else unit_of(name)
    if unit != si and not (si == "" and unit in ("", "1")):
        expected = f"its SI unit {si!r}" if si else "no unit (a plain number)"
        raise AnalysisError(f"{source}: column {cell!r}: the values are read in SI units, "
                            f"so the unit must be {expected}, not {unit!r}")
    return name


def read_measurements(path, *, time="t", **kwargs):
    """Read a CSV file: a header row, a time column named ``time``, one
    column per measured output; empty cells and ``nan`` are gaps.  A column
    name may carry its unit in brackets, as :meth:`SimulationResult.to_csv
    <lineargraph.sim.SimulationResult.to_csv>` writes it (``t [s]``,
    ``U_m [m/s]``); the unit must be the variable's SI unit.

    Parameters
    ----------
    path : str or path-like or file
        The CSV file.
    time : str
        Name of the time column.

    Raises
    ------
    AnalysisError
        When the time column is missing, a time is missing, or time does
        not increase; when a cell is not a number.

    Examples
    --------
    >>> import io
    >>> m = read_measurements(io.StringIO("t,y\\n0,1\\n0.5,\\n2,3\\n"))
    >>> m.t, m.data["y"]
    (array([0. , 0.5, 2. ]), array([ 1., nan,  3.]))
    >>> read_measurements(io.StringIO("t [s],V_C [V]\\n0,0\\n1,0.5\\n")).data["V_C"]
    array([0. , 0.5])
    """
    check_kwargs(read_measurements, kwargs)
    close = False
    if hasattr(path, "read"):
        fh, source = path, getattr(path, "name", "CSV data")
    else:
        fh, source, close = open(path, newline=""), str(path), True
    try:
        rows = list(csv.reader(fh))
    finally:
        if close:
            fh.close()
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise AnalysisError(f"{source}: the CSV file is empty")
    header = [_column_name(h.strip(), time, source) for h in rows[0]]
    if time not in header:
        raise AnalysisError(f"{source}: no time column {time!r} (columns: {', '.join(header)})")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise AnalysisError(f"{source}: duplicate column(s) {', '.join(dup)}")
    cols = {h: [] for h in header}
    for k, r in enumerate(rows[1:], start=2):
        if len(r) > len(header):
            raise AnalysisError(f"{source}: line {k} has {len(r)} cells, the header {len(header)}")
        r = list(r) + [""] * (len(header) - len(r))
        for h, c in zip(header, r):
            c = c.strip()
            try:
                cols[h].append(float(c) if c else math.nan)
            except ValueError:
                raise AnalysisError(f"{source}: line {k}, column {h!r}: {c!r} is not a number") \
                    from None
    t = _check_time(cols.pop(time), source)
    return Measurements(t, {h: np.asarray(v, float) for h, v in cols.items()}, source)


@checked_arguments
def write_measurements(path, t, data, *, time="t"):
    """Write a CSV readable by :func:`read_measurements` (NaN as empty cells).

    Parameters
    ----------
    path : str or path-like
        The CSV file to write.
    t : array
        Times.
    data : dict
        Column name to an array of values at ``t``.
    time : str
        Name of the time column.
    """
    names = list(data)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([time] + names)
        for i, ti in enumerate(np.asarray(t, float)):
            row = [repr(float(ti))]
            for n in names:
                v = float(np.asarray(data[n], float)[i])
                row.append("" if math.isnan(v) else repr(v))
            w.writerow(row)


def _as_measurements(data, time):
    if isinstance(data, Measurements):
        return data
    if isinstance(data, (str, bytes)) or hasattr(data, "__fspath__") or hasattr(data, "read"):
        return read_measurements(data, time=time)
    if hasattr(data, "columns") and hasattr(data, "to_numpy"):  # pandas DataFrame
        data = {str(c): data[c].to_numpy(dtype=float) for c in data.columns}
    if isinstance(data, dict):
        if time not in data:
            raise AnalysisError(f"measured data: no time column {time!r} "
                                f"(columns: {', '.join(map(str, data))})")
        t = _check_time(data[time], "measured data")
        cols = {}
        for k, v in data.items():
            if k == time:
                continue
            v = np.asarray(v, float)
            if v.shape != t.shape:
                raise AnalysisError(f"measured data: column {k!r} has {v.size} values, time "
                                    f"{t.size}")
            cols[str(k)] = v
        return Measurements(t, cols, "measured data")
    raise AnalysisError(f"measured data: expected a CSV path, a dict of arrays, a DataFrame or "
                        f"Measurements, not {type(data).__name__}")


@dataclass(frozen=True)
class Estimate:
    """The outcome of :func:`estimate`.

    Attributes
    ----------
    parameters : tuple of str
    values : dict
        Estimates, name to float.
    stderr : dict
        Standard errors, name to float (inf when not identifiable).
    correlation : ndarray (np, np)
    covariance : ndarray (np, np)
    initial : dict
    residuals : ndarray
        ``(model - measured)/sigma`` at the measured points.
    cost : float
        Half the sum of squared residuals.
    dof : int
        Number of measured points minus number of parameters.
    condition_number : float
        Of the parameter-scaled sensitivity (Jacobian) matrix.
    rank : int
    identifiable : bool
    success : bool
    message : str
    nfev : int
    """

    parameters: tuple
    values: dict
    stderr: dict
    correlation: np.ndarray
    covariance: np.ndarray
    initial: dict
    residuals: np.ndarray
    cost: float
    dof: int
    condition_number: float
    rank: int
    identifiable: bool
    success: bool
    message: str
    nfev: int

    @checked_arguments
    def summary(self):
        """A text table of the estimates, standard errors and correlations."""
        w = max(len(p) for p in self.parameters)
        lines = [f"{'parameter':<{w}}  {'estimate':>13}  {'std. error':>11}  {'rel.':>7}"]
        for p in self.parameters:
            v, e = self.values[p], self.stderr[p]
            rel = abs(e / v) if v else math.inf
            lines.append(f"{p:<{w}}  {v:13.6g}  {e:11.3g}  {rel:7.2%}")
        lines.append("correlations:")
        for i, p in enumerate(self.parameters):
            lines.append(f"  {p:<{w}} " + " ".join(f"{c:+6.3f}" for c in self.correlation[i]))
        lines.append(f"cost {self.cost:.4g}, dof {self.dof}, condition number "
                     f"{self.condition_number:.3g}, {'identifiable' if self.identifiable else 'NOT identifiable'}")
        return "\n".join(lines)


def estimate(model, data, parameters, *, initial=None, inputs=None, x0=None, params=None,
             bounds=None, sigma=None, time="t", t0=0.0, method="LSODA", rtol=1e-8, atol=None,
             max_nfev=100, cond_limit=1e8, corr_limit=0.995, values=None, **kwargs):
    """Fit ``parameters`` of ``model`` to measured trajectories.

    Parameters
    ----------
    model : StateModel
        Linear or nonlinear.
    data : str, path, dict, DataFrame or Measurements
        A CSV file (see :func:`read_measurements`) or columns; column names
        are output names: the model's outputs, its states, or any branch
        variable or expression :meth:`StateModel.express` accepts.
    parameters : list of str
        The parameters to fit (a constant input, such as a friction force
        source, may be fitted too).
    initial : dict, optional
        Initial guesses; default the model's values.
    inputs : dict, optional
        Input signals during the measurement (numbers or expressions of
        ``t``); default the model's ``input_values``.
    x0 : array, optional
        The state at ``t0`` (default zeros).
    params : dict, optional
        Values of the parameters that are not fitted.
    bounds : dict, optional
        Parameter name to ``(low, high)``; default ``(0, inf)`` for every
        parameter whose initial value is positive, else unbounded.
    sigma : dict or float, optional
        Measurement standard deviation per output (weights ``1/sigma``);
        default 1 (the residual variance then estimates the noise).
    time : str
        Name of the time column.
    t0 : float
        Time of ``x0``; measurement times must not precede it.
    max_nfev : int
    cond_limit, corr_limit : float
        Identifiability thresholds (condition number of the scaled
        sensitivity matrix, absolute correlation).
    values : dict, optional
        Deprecated alias of ``params``.
    method : str
        ``scipy.integrate.solve_ivp`` method of the model and sensitivity equations.
    rtol, atol : float, optional
        Tolerances of the integration.

    Returns
    -------
    Estimate

    Raises
    ------
    ParameterError
        For a parameter the model lacks.
    AnalysisError
        For a column that is no output of the model, bad time data.

    Warns
    -----
    IdentifiabilityWarning
        When the parameters are not identifiable from these data.
    """
    expect(model, StateModel, estimate, "model")
    params = params_alias("estimate", params, values)
    check_kwargs(estimate, kwargs)
    meas = _as_measurements(data, time)
    if not meas.data:
        raise AnalysisError(f"{meas.source}: no measured output columns besides {time!r}")
    if meas.t[0] < t0:
        raise AnalysisError(f"{meas.source}: the first time {meas.t[0]:g} precedes t0 = {t0:g}")
    pnames = [str(p) for p in ([parameters] if isinstance(parameters, str) else parameters)]
    outs = list(meas.data)
    # the outputs: check them first, naming the unknown ones
    known = {str(o) for o in model.outputs} | {str(x) for x in model.states}
    unknown = []
    for o in outs:
        if o in known:
            continue
        try:
            model.express(o)
        except Exception:
            unknown.append(o)
    if unknown:
        raise AnalysisError(
            f"{meas.source}: column(s) {', '.join(map(repr, unknown))} are not outputs of model "
            f"{model.name!r}; use its outputs, states ({', '.join(sorted(known))}) or branch "
            "variables such as " + ", ".join(sorted(str(s) for s in model.observed)[:6]))
    vals = dict(params or {})
    clash = sorted(set(vals) & set(pnames))
    if clash:
        raise AnalysisError(f"{', '.join(clash)} both fitted and fixed in params=")
    sysm = SensitivitySystem(model, pnames, outputs=outs, inputs=inputs, values=vals)
    init = dict(sysm.nominal)
    init.update({str(k): float(v) for k, v in (initial or {}).items()})
    bad = sorted(set(str(k) for k in (initial or {})) - set(pnames))
    if bad:
        raise AnalysisError(f"initial= names {', '.join(bad)}, which are not being fitted")
    missing = [p for p in pnames if p not in init]
    if missing:
        raise AnalysisError(f"no initial value for {', '.join(missing)}; give initial=")
    p0 = np.array([init[p] for p in pnames])
    # weights
    if sigma is None:
        sig = np.ones(len(outs))
    elif isinstance(sigma, dict):
        bad = sorted(set(map(str, sigma)) - set(outs))
        if bad:
            raise AnalysisError(f"sigma= names {', '.join(bad)}, which are not measured")
        sig = np.array([float(sigma.get(o, 1.0)) for o in outs])
    else:
        sig = np.full(len(outs), float(sigma))
    if np.any(sig <= 0):
        raise AnalysisError("sigma must be positive")
    Ymeas = np.column_stack([meas.data[o] for o in outs])
    mask = np.isfinite(Ymeas)
    if mask.sum() <= len(pnames):
        raise AnalysisError(f"{mask.sum()} measured params cannot determine {len(pnames)} "
                            "parameters")
    rows = np.nonzero(mask.any(axis=1))[0]
    tt = meas.t[rows]
    Ym, mk = Ymeas[rows], mask[rows]
    # bounds and scaling (fit theta = p / |p0|)
    lo, hi = np.full(len(pnames), -np.inf), np.full(len(pnames), np.inf)
    bounds = dict(bounds or {})
    bad = sorted(set(map(str, bounds)) - set(pnames))
    if bad:
        raise AnalysisError(f"bounds= names {', '.join(bad)}, which are not being fitted")
    for i, p in enumerate(pnames):
        if p in bounds:
            lo[i], hi[i] = map(float, bounds[p])
        elif p0[i] > 0:
            lo[i] = 0.0
    scale = np.where(p0 != 0, np.abs(p0), 1.0)
    cache = {}

    def run(theta):
        key = theta.tobytes()
        if key not in cache:
            cache.clear()
            p = theta * scale
            try:
                _, Y, S, _ = sysm.solve(tt, p, x0, t0=t0, method=method, rtol=rtol, atol=atol)
            except SimulationError:  # the solver failed for these values: a huge residual
                Y = np.full((tt.size, len(outs)), 1e150)
                S = np.zeros((tt.size, len(outs), len(pnames)))
            cache[key] = (Y, S)
        return cache[key]

    def fun(theta):
        Y, _ = run(theta)
        return ((Y - Ym) / sig)[mk]

    def jac(theta):
        _, S = run(theta)
        return (S * scale[None, None, :] / sig[None, :, None])[mk]

    from scipy.optimize import least_squares

    th0 = np.clip(p0 / scale, lo / scale, hi / scale)
    th0 = np.where(th0 == lo / scale, th0 + 1e-9 * (1 + np.abs(th0)), th0)
    res = least_squares(fun, th0, jac=jac, bounds=(lo / scale, hi / scale), x_scale="jac",
                        max_nfev=max_nfev, method="trf")
    p_hat = res.x * scale
    r = fun(res.x)
    J = jac(res.x) / scale[None, :]  # d r / d p
    m_pts, q = r.size, len(pnames)
    dof = max(m_pts - q, 1)
    s2 = float(r @ r) / dof if sigma is None else 1.0
    # identifiability: the parameter-scaled Jacobian
    Js = J * np.where(p_hat != 0, np.abs(p_hat), 1.0)[None, :]
    sv = np.linalg.svd(Js, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else math.inf
    rank = int(np.sum(sv > sv[0] * 1e-12)) if sv[0] > 0 else 0
    try:
        JtJ_inv = np.linalg.pinv(J.T @ J, rcond=1e-15, hermitian=True)
        cov = s2 * JtJ_inv
    except np.linalg.LinAlgError:
        cov = np.full((q, q), np.inf)
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        corr = cov / np.outer(se, se)
    corr = np.where(np.isfinite(corr), corr, np.nan)
    np.fill_diagonal(corr, 1.0)
    problems = []
    if rank < q:
        problems.append(f"the sensitivity matrix has rank {rank} < {q}")
    if cond > cond_limit:
        problems.append(f"condition number {cond:.3g} of the scaled sensitivity matrix")
    pairs = [(pnames[i], pnames[j], corr[i, j]) for i in range(q) for j in range(i + 1, q)
             if np.isfinite(corr[i, j]) and abs(corr[i, j]) > corr_limit]
    for a, b, c in pairs:
        problems.append(f"correlation {c:+.4f} between {a} and {b}")
    identifiable = not problems
    if not identifiable:
        se = np.where(rank < q, np.inf, se) if rank < q else se
        warnings.warn(f"parameters {', '.join(pnames)} of model {model.name!r} are not "
                      f"identifiable from {meas.source}: " + "; ".join(problems),
                      IdentifiabilityWarning, stacklevel=2)
    return Estimate(tuple(pnames), dict(zip(pnames, map(float, p_hat))),
                    dict(zip(pnames, map(float, se))), corr, cov, dict(zip(pnames, p0.tolist())),
                    r, float(res.cost), m_pts - q, cond, rank, identifiable, bool(res.success),
                    str(res.message), int(res.nfev))
