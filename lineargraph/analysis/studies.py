"""Parameter studies: sweeps, Monte Carlo, local sensitivities.

* :func:`sweep` evaluates metrics of a linear model over a parameter grid
  and :func:`monte_carlo` over samples of parameter distributions; both go
  through :func:`evaluate`, which lambdifies ``A, B, C, D`` once and
  evaluates them on whole arrays of parameter sets: batched
  ``numpy.linalg.eigvals`` / ``solve`` and a batched matrix exponential
  for step responses, no Python loop per parameter set.  Long runs show a
  tqdm progress bar (the ``progress`` extra) and run on Dask with
  ``dask=True`` (a ``LocalCluster``), ``dask="tcp://host:port"`` (any
  cluster) or ``dask=client``: the same chunks are evaluated in the same
  way, so the numbers equal the local run's.
* :func:`sensitivities` integrates the forward sensitivity equations
  ``dS/dt = df/dx S + df/dp`` derived symbolically from the model (linear
  or not), giving ``dy/dp`` of any output to any parameter (and to any
  constant input, e.g. a Coulomb friction force), plotted by
  :meth:`Sensitivity.plot`.

Metrics (``metrics=``): ``"eigenvalues"`` (N, n), ``"spectral_abscissa"``
(N,) the largest real part, ``"min_damping"`` (N,), ``"dc_gain"`` (N, ny,
nu), ``"frequency_response"`` (N, nw, ny, nu; needs ``omega``),
``"step"`` (N, nt, ny; needs ``input``, optional ``t``) and the step
characteristics ``"final_value"``, ``"overshoot"`` (percent),
``"rise_time"``, ``"settling_time"`` (N, ny).  A callable
``metric(A, B, C, D) -> array`` on the batched matrices (shape (N, ...))
is allowed too.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import studies
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
>>> s.capacitor("C", "b", value=1.0)
>>> r = studies.sweep(s.state_model(), {"R": [1.0, 2.0], "C": [1.0, 0.5]})
>>> r.n, r.parameters["R"], r["eigenvalues"][:, 0].real
(4, array([1., 1., 2., 2.]), array([-1. , -2. , -0.5, -1. ]))
"""

from dataclasses import dataclass
import warnings

import numpy as np
import sympy as sp

from .lti import _check_kwargs, default_time, lti, name_index, parameter_values, symbolic_matrices
from ..exceptions import AnalysisError
from ..core.classification import t as _t

__all__ = ["StudyResult", "evaluate", "sweep", "monte_carlo", "Sensitivity", "sensitivities",
           "METRICS"]

METRICS = ("eigenvalues", "spectral_abscissa", "min_damping", "dc_gain", "frequency_response",
           "step", "final_value", "overshoot", "rise_time", "settling_time")
_STEP_METRICS = {"step", "final_value", "overshoot", "rise_time", "settling_time"}


# ----------------------------------------------------------- the evaluator
class _BatchEvaluator:
    """``A, B, C, D`` of a linear model as functions of its parameters,
    evaluated on arrays.  Picklable (the compiled functions are rebuilt on
    the worker)."""

    def __init__(self, model):
        A, B, C, D, outs = symbolic_matrices(model)
        self.mats = (A, B, C, D)
        self.params = tuple(model.parameters)
        self.names = tuple(p.name for p in self.params)
        self.states = tuple(str(x) for x in model.states)
        self.inputs = tuple(str(u) for u in model.inputs)
        self.outputs = outs
        self.name = model.name
        self._f = None

    def __getstate__(self):
        d = dict(self.__dict__)
        d["_f"] = None
        return d

    def _compiled(self):
        if self._f is None:
            entries = [e for M in self.mats for e in M]
            self._f = sp.lambdify(self.params, entries, "numpy", cse=True) if entries else None
        return self._f

    def matrices(self, pv):
        """Batched ``A, B, C, D`` (N, r, c) from ``pv`` (name -> array (N,))."""
        N = len(next(iter(pv.values()))) if pv else 1
        f = self._compiled()
        vals = f(*[np.asarray(pv[n], float) for n in self.names]) if f else []
        out, k = [], 0
        for M in self.mats:
            r, c = M.shape
            arr = np.empty((N, r, c))
            for i in range(r):
                for j in range(c):
                    arr[:, i, j] = np.broadcast_to(np.asarray(vals[k], float), (N,))
                    k += 1
            out.append(arr)
        return out

    def evaluate(self, pv, metrics, opts):
        A, B, C, D = self.matrices(pv)
        res = {}
        lam = None
        for m in metrics:
            if callable(m):
                res[getattr(m, "__name__", "metric")] = np.asarray(m(A, B, C, D))
                continue
            if m in ("eigenvalues", "spectral_abscissa", "min_damping") and lam is None:
                lam = np.linalg.eigvals(A) if A.shape[1] else np.zeros((A.shape[0], 0))
                order = np.lexsort((lam.imag, np.abs(lam.real)), axis=-1)
                lam = np.take_along_axis(lam, order, axis=-1)
            if m == "eigenvalues":
                res[m] = lam
            elif m == "spectral_abscissa":
                res[m] = lam.real.max(axis=-1)
            elif m == "min_damping":
                wn = np.abs(lam)
                res[m] = np.min(np.where(wn > 0, -lam.real / np.where(wn > 0, wn, 1), 1.0),
                                axis=-1)
            elif m == "dc_gain":
                res[m] = D - C @ np.linalg.solve(A, B)
            elif m == "frequency_response":
                w = np.asarray(opts["omega"], float)
                n = A.shape[1]
                M = 1j * w[None, :, None, None] * np.eye(n) - A[:, None]
                X = np.linalg.solve(M, np.broadcast_to(B[:, None], M.shape[:2] + B.shape[1:]))
                res[m] = C[:, None] @ X + D[:, None]
        if _STEP_METRICS & {m for m in metrics if isinstance(m, str)}:
            j = opts["input_index"]
            y = _batched_step(A, B[:, :, j:j + 1], C, D[:, :, j:j + 1], opts["t"])
            info = _batched_info(opts["t"], y)
            for m in metrics:
                if m == "step":
                    res[m] = y
                elif m in info:
                    res[m] = info[m]
        return res


def _batched_step(A, B, C, D, t):
    """Unit step responses (N, nt, ny) of N systems, exact at the samples.

    By the eigendecomposition ``A = V diag(lambda) V^-1`` (fully
    vectorised) where ``V`` is well conditioned; by the matrix exponential
    of the augmented system for the others (defective ``A``)."""
    N, n, _ = A.shape
    t = np.asarray(t, float)
    ny = C.shape[1]
    y = np.empty((N, t.size, ny))
    if n == 0:
        y[:] = D[:, None, :, 0]
        return y
    lam, V = np.linalg.eig(A)
    cond = np.linalg.cond(V)
    good = np.isfinite(cond) & (cond < 1e8)
    real = good & np.all(lam.imag == 0, axis=1)
    for sel, dtype in ((real, float), (good & ~real, complex)):
        if not sel.any():
            continue
        lg, Vg = (lam[sel].real, V[sel].real) if dtype is float else (lam[sel], V[sel])
        W = np.linalg.solve(Vg, B[sel].astype(dtype))  # (G, n, 1)
        CVW = C[sel] @ (Vg * W[:, None, :, 0])  # (G, ny, n): C V diag(V^-1 B)
        with np.errstate(over="ignore"):
            phi = np.expm1(lg[:, None, :] * t[None, :, None])  # (G, nt, n)
        zero = lg == 0
        phi /= np.where(zero, 1, lg)[:, None, :]  # (e^(lambda t) - 1)/lambda, accurate
        if zero.any():  # ... and t in the limit lambda -> 0
            gi, ki = np.nonzero(zero)
            phi[gi, :, ki] = t
        yy = phi @ np.swapaxes(CVW, 1, 2)  # (G, nt, ny)
        y[sel] = (yy.real if dtype is complex else yy) + D[sel][:, None, :, 0]
    bad = np.nonzero(~good)[0]
    if bad.size:
        from scipy.linalg import expm

        Ab, Bb = A[bad], B[bad]
        M = np.zeros((bad.size, n + 1, n + 1))
        M[:, :n, :n], M[:, :n, n:] = Ab, Bb
        dt = np.diff(t)
        if dt.size and np.allclose(dt, dt[0], rtol=1e-9, atol=0):
            xs = np.empty((bad.size, t.size, n))
            x = expm(M * t[0])[:, :n, n] if t[0] != 0 else np.zeros((bad.size, n))
            xs[:, 0] = x
            E = expm(M * dt[0])
            for k in range(1, t.size):
                x = np.einsum("nij,nj->ni", E[:, :n, :n], x) + E[:, :n, n]
                xs[:, k] = x
        else:
            xs = expm(M[:, None] * t[None, :, None, None])[:, :, :n, n]  # (nb, nt, n)
        y[bad] = np.einsum("nij,ntj->nti", C[bad], xs) + D[bad][:, None, :, 0]
    return y


def _batched_info(t, y, settling=0.02):
    """Step characteristics along axis 1 of ``y`` (N, nt, ny)."""
    y0, yf = y[:, 0], y[:, -1]
    span = yf - y0
    safe = np.where(span != 0, span, 1.0)
    rel = (y - y0[:, None]) / safe[:, None]
    over = np.maximum(0.0, rel.max(axis=1) - 1.0) * 100.0
    i10 = np.argmax(rel >= 0.1, axis=1)
    i90 = np.argmax(rel >= 0.9, axis=1)
    outside = np.abs(rel - 1.0) > settling
    last = t.size - 1 - np.argmax(outside[:, ::-1], axis=1)
    any_out = outside.any(axis=1)
    nxt = np.minimum(last + 1, t.size - 1)
    ts = np.where(any_out, np.where(last + 1 < t.size, t[nxt], np.inf), t[0]) - t[0]
    zero = span == 0
    return dict(final_value=yf, overshoot=np.where(zero, 0.0, over),
                rise_time=np.where(zero, 0.0, t[i90] - t[i10]),
                settling_time=np.where(zero, 0.0, ts))


def _chunk_eval(evaluator, pv, metrics, opts):
    return evaluator.evaluate(pv, metrics, opts)


# -------------------------------------------------------------- results
@dataclass(frozen=True)
class StudyResult:
    """The outcome of a study.

    Attributes
    ----------
    parameters : dict
        Parameter name to the (N,) array of values of the varied ones.
    results : dict
        Metric name to its array, first axis N.
    states, inputs, outputs : tuple of str
        The orderings of the metric arrays' axes.
    """

    parameters: dict
    results: dict
    states: tuple
    inputs: tuple
    outputs: tuple
    name: str = ""

    @property
    def n(self):
        """The number of parameter sets."""
        return len(next(iter(self.parameters.values()))) if self.parameters else 0

    def __getitem__(self, metric):
        try:
            return self.results[metric]
        except KeyError:
            raise AnalysisError(f"study has no metric {metric!r}; it has "
                                f"{', '.join(self.results)}") from None

    def to_dataframe(self):
        """A pandas DataFrame of the parameters and the scalar metrics
        (per output for (N, ny) metrics)."""
        import pandas as pd

        cols = {k: v for k, v in self.parameters.items()}
        for k, v in self.results.items():
            if v.ndim == 1:
                cols[k] = v
            elif v.ndim == 2 and k in ("final_value", "overshoot", "rise_time", "settling_time"):
                for j, o in enumerate(self.outputs):
                    cols[f"{k}[{o}]"] = v[:, j]
        return pd.DataFrame(cols)

    def plot(self, x, metric, ax=None, index=None, **kwargs):
        """Scatter of ``metric`` (a scalar metric, or ``index`` into it)
        against parameter ``x``; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        y = self[metric]
        if index is not None:
            y = y[(slice(None),) + tuple(np.atleast_1d(index))]
        if np.iscomplexobj(y):
            y = y.real
        ax.plot(self.parameters[x], y if y.ndim == 1 else y.reshape(len(y), -1), ".", **kwargs)
        ax.set_xlabel(x)
        ax.set_ylabel(metric)
        ax.grid(True)
        return ax


# --------------------------------------------------------------- evaluate
def _progress_bar(total, progress, n_sets):
    if progress is False or (progress is None and (total < 2 or n_sets < 20_000)):
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            warnings.warn("progress=True needs tqdm: pip install 'lineargraph[progress]'",
                          stacklevel=3)
        return None
    return tqdm(total=total, unit="chunk", desc="lineargraph study")


def _dask_client(dask, dask_options):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ImportError("dask.distributed is needed: pip install 'lineargraph[dask]'") from None
    if dask is True:
        cluster = LocalCluster(**(dask_options or {}))
        return Client(cluster), cluster
    if isinstance(dask, str):
        return Client(dask), None
    if isinstance(dask, Client):
        return dask, None
    raise AnalysisError(f"dask= must be True, an address string or a distributed.Client, "
                        f"not {type(dask).__name__}")


def evaluate(model, samples, metrics=("eigenvalues",), *, values=None, input=None, t=None,
             omega=None, chunk_size=2000, progress=None, dask=None, dask_options=None, **kwargs):
    """Evaluate ``metrics`` of a linear model on arrays of parameter values.

    Parameters
    ----------
    model : StateModel
        Linear (:func:`lineargraph.analysis.linearize` a nonlinear one).
    samples : dict
        Parameter name to an array of N values (all the same length);
        parameters not named keep their value (``values``, then the
        model's).
    metrics : sequence
        Names from :data:`METRICS`, or callables ``f(A, B, C, D)``.
    values : dict, optional
        Fixed parameter values overriding the model's.
    input : str, optional
        The stepped input for the step metrics (default the first).
    t : array, optional
        Time grid of the step metrics (default: from the nominal model's
        slowest mode).
    omega : array, optional
        Frequencies of ``"frequency_response"``.
    chunk_size : int
        Parameter sets per chunk (one task each; the same chunks locally
        and on Dask).
    progress : bool or None
        A tqdm bar over the chunks (the ``progress`` extra); None: for long
        runs (20,000 parameter sets or more, in two chunks or more).
    dask : True, str or distributed.Client, optional
        Run the chunks on Dask: ``True`` starts a ``LocalCluster``
        (``dask_options`` are its arguments) and closes it afterwards; a
        string is a scheduler address.
    dask_options : dict, optional

    Returns
    -------
    StudyResult

    Raises
    ------
    AnalysisError
        For unknown parameters or metrics, samples of unequal length, or a
        nonlinear model.
    """
    _check_kwargs("evaluate", kwargs)
    ev = _BatchEvaluator(model)
    base = parameter_values(model, values, allow_missing=True)
    samples = {str(k): np.atleast_1d(np.asarray(v, float)) for k, v in samples.items()}
    unknown = sorted(set(samples) - set(ev.names))
    if unknown:
        raise AnalysisError(f"model {model.name!r} has no parameter(s) {', '.join(unknown)}; its "
                            f"parameters are {', '.join(ev.names)}")
    lens = {k: v.shape for k, v in samples.items()}
    if len({v for v in lens.values()}) > 1 or any(len(v) != 1 for v in lens.values()):
        raise AnalysisError(f"samples must be 1-D arrays of one length; got shapes {lens}")
    N = next(iter(lens.values()))[0] if lens else 1
    missing = [n for n in ev.names if n not in samples and sp.Symbol(n) not in base]
    if missing:
        raise AnalysisError(f"parameter(s) {', '.join(missing)} of model {model.name!r} have no "
                            "value; give them in values= or samples")
    metrics = list(metrics)
    for m in metrics:
        if not callable(m) and m not in METRICS:
            raise AnalysisError(f"unknown metric {m!r}; choose from {', '.join(METRICS)} or give a "
                                "callable f(A, B, C, D)")
    opts = {}
    if "frequency_response" in metrics:
        if omega is None:
            raise AnalysisError("metric 'frequency_response' needs omega=")
        opts["omega"] = np.asarray(omega, float)
    if _STEP_METRICS & {m for m in metrics if isinstance(m, str)}:
        opts["input_index"] = 0 if input is None else name_index(ev.inputs, input, "input",
                                                                  repr(model.name))
        if t is None:
            t = default_time(lti(model, {k.name: v for k, v in base.items()}).A, 400)
        opts["t"] = np.asarray(t, float)
    full = {}
    for n in ev.names:
        full[n] = samples[n] if n in samples else np.full(N, base[sp.Symbol(n)])
    chunk_size = max(1, int(chunk_size))
    chunks = [{k: v[i:i + chunk_size] for k, v in full.items()} for i in range(0, N, chunk_size)]
    bar = _progress_bar(len(chunks), progress, N)
    parts = []
    if dask:
        client, cluster = _dask_client(dask, dask_options)
        try:
            from distributed import as_completed

            evf = client.scatter(ev, broadcast=True)
            futs = client.map(_chunk_eval, [evf] * len(chunks), chunks, [metrics] * len(chunks),
                              [opts] * len(chunks), pure=False)
            index = {f.key: i for i, f in enumerate(futs)}
            got = [None] * len(chunks)
            for f in as_completed(futs):
                got[index[f.key]] = f.result()
                if bar is not None:
                    bar.update(1)
            parts = got
        finally:
            if cluster is not None:
                client.close()
                cluster.close()
    else:
        for c in chunks:
            parts.append(ev.evaluate(c, metrics, opts))
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    results = {k: np.concatenate([p[k] for p in parts], axis=0) for k in parts[0]} if parts else {}
    return StudyResult({k: samples[k] for k in samples}, results, ev.states, ev.inputs,
                       ev.outputs, model.name)


def sweep(model, grid, metrics=("eigenvalues",), *, product=True, **kwargs):
    """Evaluate ``metrics`` over a parameter grid (see :func:`evaluate` for
    the keyword arguments, including ``dask=``).

    Parameters
    ----------
    grid : dict
        Parameter name to a 1-D array of values.  ``product=True``: every
        combination (the first name varies slowest); ``product=False``:
        the arrays are zipped (equal lengths).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> sweep(s.state_model(), {"R": [1, 2, 4]}, ["dc_gain", "spectral_abscissa"],
    ...       product=False)["spectral_abscissa"]
    array([-1.  , -0.5 , -0.25])
    """
    grid = {str(k): np.atleast_1d(np.asarray(v, float)) for k, v in grid.items()}
    if product and grid:
        mesh = np.meshgrid(*grid.values(), indexing="ij")
        samples = {k: m.ravel() for k, m in zip(grid, mesh)}
    else:
        samples = grid
    return evaluate(model, samples, metrics, **kwargs)


def _draw(name, dist, n, rng):
    if hasattr(dist, "rvs"):
        return np.asarray(dist.rvs(size=n, random_state=rng), float)
    if callable(dist):
        return np.asarray(dist(rng, n), float)
    if isinstance(dist, (tuple, list)) and dist and isinstance(dist[0], str):
        kind, *a = dist
        if kind == "normal" and len(a) == 2:
            return rng.normal(a[0], a[1], n)
        if kind == "uniform" and len(a) == 2:
            return rng.uniform(a[0], a[1], n)
        if kind == "lognormal" and len(a) == 2:  # median, sigma of log
            return a[0] * np.exp(rng.normal(0.0, a[1], n))
        raise AnalysisError(f"parameter {name!r}: unknown distribution {dist!r}; use "
                            "('normal', mean, sd), ('uniform', low, high), ('lognormal', median, "
                            "sigma), a scipy.stats distribution or a callable(rng, n)")
    arr = np.asarray(dist, float)
    if arr.shape != (n,):
        raise AnalysisError(f"parameter {name!r}: give a distribution or {n} samples, got shape "
                            f"{arr.shape}")
    return arr


def monte_carlo(model, distributions, n, metrics=("eigenvalues",), *, seed=None, **kwargs):
    """Evaluate ``metrics`` on ``n`` random parameter sets.

    Parameters
    ----------
    distributions : dict
        Parameter name to ``("normal", mean, sd)``, ``("uniform", low,
        high)``, ``("lognormal", median, sigma_of_log)``, a frozen
        ``scipy.stats`` distribution, a callable ``(rng, n) -> samples``,
        or an array of n samples.
    n : int
    seed : int, optional
        Seed of the ``numpy.random.default_rng`` the samples are drawn
        from (in the calling process, so a Dask run sees the same ones).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> r = monte_carlo(s.state_model(), {"R": ("uniform", 1, 2)}, 1000, ["spectral_abscissa"],
    ...                 seed=1)
    >>> bool(((-1 <= r["spectral_abscissa"]) & (r["spectral_abscissa"] <= -0.5)).all())
    True
    """
    rng = np.random.default_rng(seed)
    samples = {str(k): _draw(k, d, int(n), rng) for k, d in distributions.items()}
    return evaluate(model, samples, metrics, **kwargs)


# ------------------------------------------------------------ sensitivity
class _SensitivitySystem:
    """The model and its forward sensitivity equations for a fixed set of
    parameters to vary (the others and the inputs folded in)."""

    def __init__(self, model, parameters, *, outputs=None, inputs=None, values=None):
        from ..numeric.codegen import jacobian, lambdify

        name = model.name
        if isinstance(parameters, str):
            parameters = [parameters]
        pnames = [str(p) for p in parameters]
        if not pnames:
            raise AnalysisError("give at least one parameter")
        dup = sorted({p for p in pnames if pnames.count(p) > 1})
        if dup:
            raise AnalysisError(f"parameter(s) {', '.join(dup)} given twice")
        params = {p.name: p for p in model.parameters}
        in_syms = {u.name: u for u in model.inputs}
        unknown = [p for p in pnames if p not in params and p not in in_syms]
        if unknown:
            raise AnalysisError(
                f"model {name!r} has no parameter {', '.join(map(repr, unknown))}; its parameters "
                f"are {', '.join(params) or '(none)'} (a constant input, "
                f"{', '.join(in_syms) or 'none here'}, may be fitted too)")
        self.parameters = tuple(pnames)
        self.psyms = [params.get(p) or in_syms[p] for p in pnames]
        # outputs
        if outputs is None:
            if model.outputs:
                outs, oexprs = [str(o) for o in model.outputs], list(model.output_exprs)
            else:
                outs, oexprs = [str(x) for x in model.states], list(model.states)
        else:
            outs = [str(o) for o in ([outputs] if isinstance(outputs, str) else outputs)]
            have = {str(o): e for o, e in zip(model.outputs, model.output_exprs)}
            have.update({str(x): x for x in model.states})
            oexprs = []
            for o in outs:
                if o in have:
                    oexprs.append(have[o])
                else:
                    try:
                        oexprs.append(model.express(o))
                    except Exception as exc:  # ModelError / ParseError naming the name
                        raise AnalysisError(
                            f"model {name!r} has no output {o!r}: {exc}") from None
        self.outputs = tuple(outs)
        # values: parameters not varied, inputs
        vals = dict(values or {})
        fixed_names = [p for p in params if p not in pnames]
        unknown = sorted(str(k) for k in vals if str(k) not in params and str(k) not in in_syms)
        if unknown:
            raise AnalysisError(f"model {name!r} has no parameter or input {', '.join(unknown)}")
        sub = {}
        for p in fixed_names:
            v = vals.get(p, model.values.get(p))
            if v is None:
                raise AnalysisError(f"parameter {p!r} of model {name!r} has no value")
            sub[params[p]] = sp.Float(float(v))
        self.nominal = {}
        for p, sym in zip(pnames, self.psyms):
            v = vals.get(p, model.values.get(p) if p in params else model.input_values.get(p))
            if v is not None:
                try:
                    self.nominal[p] = float(v)
                except (TypeError, ValueError):
                    raise AnalysisError(f"{p!r}: value {v!r} is not a constant number") from None
        inputs = dict(inputs or {})
        bad = sorted(str(k) for k in inputs if str(k) not in in_syms)
        if bad:
            raise AnalysisError(f"model {name!r} has no input(s) {', '.join(bad)}; its inputs are "
                                f"{', '.join(in_syms) or '(none)'}")
        for u in model.inputs:
            if u.name in pnames:
                continue
            v = inputs.get(u.name, model.input_values.get(u.name))
            if v is None:
                raise AnalysisError(f"input {u.name!r} of model {name!r} has no value; give it in "
                                    "inputs=")
            if callable(v) and not isinstance(v, sp.Basic):
                raise AnalysisError(f"input {u.name!r}: give a number or an expression of t "
                                    "(a string or sympy), not a Python callable")
            e = sp.sympify(v).xreplace(sub)
            if e.free_symbols - {_t}:
                raise AnalysisError(f"input {u.name!r} = {v}: unknown name(s) "
                                    f"{', '.join(sorted(map(str, e.free_symbols - {_t})))}")
            sub[u] = e
        xs = list(model.states)
        self.states = tuple(str(x) for x in xs)
        f = sp.Matrix([sp.sympify(e).xreplace(sub) for e in model.rhs])
        g = sp.Matrix([sp.sympify(e).xreplace(sub) for e in oexprs])
        P = self.psyms
        fx = jacobian(f, xs)
        fp = jacobian(f, P)
        gx = jacobian(g, xs) if xs else sp.zeros(len(outs), 0)
        gp = jacobian(g, P)
        args = (_t, xs, P)
        self.n, self.np, self.ny = len(xs), len(P), len(outs)
        self._f = lambdify(args, list(f), "rhs")
        self._fx = lambdify(args, list(fx), "df/dx")
        self._fp = lambdify(args, list(fp), "df/dp")
        self._g = lambdify(args, list(g), "outputs")
        self._gx = lambdify(args, list(gx), "dg/dx")
        self._gp = lambdify(args, list(gp), "dg/dp")
        self.name = name

    def pvector(self, p=None):
        if p is None:
            missing = [k for k in self.parameters if k not in self.nominal]
            if missing:
                raise AnalysisError(f"no value for {', '.join(missing)}; give values=")
            return np.array([self.nominal[k] for k in self.parameters])
        if isinstance(p, dict):
            d = dict(self.nominal)
            d.update({str(k): float(v) for k, v in p.items()})
            return np.array([d[k] for k in self.parameters])
        return np.asarray(p, float)

    def solve(self, t, p, x0=None, *, t0=0.0, method="LSODA", rtol=1e-8, atol=None,
              sensitivities=True):
        """Outputs (nt, ny) and sensitivities (nt, ny, np) at ``t``."""
        from scipy.integrate import solve_ivp

        n, q = self.n, self.np
        t = np.asarray(t, float)
        x0 = np.zeros(n) if x0 is None else np.asarray(x0, float)

        def rhs(tt, z):
            x = z[:n]
            dx = self._f(tt, x, p)
            if not sensitivities:
                return dx
            S = z[n:].reshape(n, q)
            dS = self._fx(tt, x, p).reshape(n, n) @ S + self._fp(tt, x, p).reshape(n, q)
            return np.concatenate([dx, dS.ravel()])

        def jac(tt, z):
            fx = self._fx(tt, z[:n], p).reshape(n, n)
            if not sensitivities:
                return fx
            m = n * (1 + q)
            J = np.zeros((m, m))
            J[:n, :n] = fx
            for k in range(q):  # dS[:, k]/dt = fx S[:, k] + ...
                idx = n + np.arange(n) * q + k
                J[np.ix_(idx, idx)] = fx
            return J

        z0 = np.concatenate([x0, np.zeros(n * q if sensitivities else 0)])
        if atol is None:
            atol = 1e-12
        span = (float(t0), float(t[-1]))
        if span[1] == span[0]:
            Z = np.repeat(z0[:, None], t.size, axis=1)
        else:
            kw = {"jac": jac} if method in ("LSODA", "BDF", "Radau") else {}
            sol = solve_ivp(rhs, span, z0, method=method, t_eval=t, rtol=rtol, atol=atol, **kw)
            if sol.status != 0:
                raise AnalysisError(f"integration of {self.name!r} failed: {sol.message}")
            Z = sol.y
        Y = np.empty((t.size, self.ny))
        SY = np.empty((t.size, self.ny, q))
        for i, tt in enumerate(t):
            x = Z[:n, i]
            Y[i] = self._g(tt, x, p)
            if sensitivities:
                S = Z[n:, i].reshape(n, q)
                SY[i] = self._gx(tt, x, p).reshape(self.ny, n) @ S + \
                    self._gp(tt, x, p).reshape(self.ny, q)
        return Y, SY


@dataclass(frozen=True)
class Sensitivity:
    """Local sensitivities ``dy/dp`` along a trajectory.

    Attributes
    ----------
    t : ndarray (nt,)
    y : ndarray (nt, ny)
    S : ndarray (nt, ny, np)
        ``S[i, j, k] = d y_j / d p_k`` at ``t[i]``.
    outputs, parameters : tuple of str
    values : dict
        The parameter values (name to float).
    """

    t: np.ndarray
    y: np.ndarray
    S: np.ndarray
    outputs: tuple
    parameters: tuple
    values: dict

    def relative(self):
        """``(p / y) dy/dp``, NaN where ``y = 0``."""
        p = np.array([self.values[k] for k in self.parameters])
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.y[:, :, None] != 0, self.S * p / self.y[:, :, None], np.nan)

    def scaled(self):
        """``p dy/dp``: the change of ``y`` per relative change of ``p``."""
        p = np.array([self.values[k] for k in self.parameters])
        return self.S * p

    def __getitem__(self, key):
        """``sens[output, parameter]`` -> the (nt,) array ``dy/dp``."""
        o, p = key
        return self.S[:, name_index(self.outputs, o, "output", "sensitivity"),
                      name_index(self.parameters, p, "parameter", "sensitivity")]

    def plot(self, output=0, *, scaled=True, ax=None):
        """Plot the sensitivities of one output to every parameter (scaled
        ``p dy/dp`` by default); returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        j = name_index(self.outputs, output, "output", "sensitivity")
        data = self.scaled() if scaled else self.S
        for k, p in enumerate(self.parameters):
            ax.plot(self.t, data[:, j, k], label=(f"{p} d/d{p}" if scaled else f"d/d{p}"))
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"sensitivity of {self.outputs[j]}")
        ax.legend()
        ax.grid(True)
        return ax


def sensitivities(model, parameters, t, *, outputs=None, inputs=None, x0=None, values=None,
                  method="LSODA", rtol=1e-8, atol=None, **kwargs):
    """Local sensitivities of outputs to parameters by the forward
    sensitivity equations, derived from the symbolic model.

    Parameters
    ----------
    model : StateModel
        Linear or nonlinear.
    parameters : list of str
        Parameter names (or names of constant inputs).
    t : array
        Output times (increasing; integration starts at 0).
    outputs : list of str, optional
        Output names (model outputs, states, or any expression
        :meth:`StateModel.express` accepts); default the model's outputs,
        or the states.
    inputs : dict, optional
        Input name to a number or an expression of ``t``; default the
        model's ``input_values``.
    x0 : array, optional
        Initial state (default zeros).
    values : dict, optional
        Parameter values overriding the model's.

    Returns
    -------
    Sensitivity

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
    >>> s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
    >>> sens = sensitivities(s.state_model(), ["R"], [0.0, 1.0])
    >>> round(float(sens["V_C", "R"][1]), 5)  # d/dR (1 - exp(-t/R)) = -t/R^2 exp(-t/R)
    -0.36788
    """
    _check_kwargs("sensitivities", kwargs)
    sysm = _SensitivitySystem(model, parameters, outputs=outputs, inputs=inputs, values=values)
    p = sysm.pvector()
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) <= 0) or t[0] < 0:
        raise AnalysisError("t must be a 1-D, strictly increasing array of times >= 0")
    Y, S = sysm.solve(t, p, x0, method=method, rtol=rtol, atol=atol)
    return Sensitivity(t, Y, S, sysm.outputs, sysm.parameters, dict(zip(sysm.parameters, p)))
