"""Parameter studies: sweeps, Monte Carlo, local sensitivities.

* :func:`sweep` evaluates metrics of a linear model over a parameter grid
  and :func:`monte_carlo` over samples of parameter distributions; both go
  through :func:`evaluate`, which lambdifies ``A, B, C, D`` once and
  evaluates them on whole arrays of parameter sets with the batched
  metrics of :mod:`lineargraph.numeric.metrics` (the same functions the
  scalar :mod:`lineargraph.analysis` calls use), no Python loop per
  parameter set.  Long runs show a
  tqdm progress bar (the ``progress`` extra) and run on Dask with
  ``dask=True`` (a ``LocalCluster``), ``dask="tcp://host:port"`` (any
  cluster) or ``dask=client``: the same chunks are evaluated in the same
  way, so the numbers equal the local run's.
* :func:`sensitivities` (from :mod:`lineargraph.sim.sensitivity`)
  integrates the forward sensitivity equations ``dS/dt = df/dx S + df/dp``
  derived symbolically from the model (linear or not) with the simulator's
  driver, giving ``dy/dp`` of any output to any parameter (and to any
  constant input, e.g. a Coulomb friction force) in a
  :class:`~lineargraph.sim.result.SimulationResult`.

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
import inspect

import numpy as np
import sympy as sp

from .lti_analysis import eigenvalues, name_index, parameter_values, symbolic_matrices
from ..core.parameters import check_not_singular, resolve_parameters
from .._api import expect, check_kwargs, checked_arguments, params_alias, require_extra
from ..numeric import metrics as _metrics
from ..exceptions import AnalysisError, MissingExtraError, ParameterError
from ..sim.sensitivity import sensitivities
from ..core.model import StateModel

__all__ = ["StudyResult", "evaluate", "sweep", "monte_carlo", "sensitivities", "METRICS"]

METRICS = ("eigenvalues", "spectral_abscissa", "min_damping", "dc_gain", "frequency_response",
           "step", "final_value", "overshoot", "rise_time", "settling_time")
_STEP_METRICS = {"step", "final_value", "overshoot", "rise_time", "settling_time"}


def _sample_array(name, v, model_name):
    """The samples of parameter ``name`` as a 1-D float array, or
    :class:`ParameterError` (complex or non-numeric samples)."""
    try:
        arr = np.atleast_1d(np.asarray(v))
        if arr.dtype.kind == "c":
            raise ParameterError(f"model {model_name!r}: samples of parameter {str(name)!r} are "
                                 "complex, not real numbers")
        return arr.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"model {model_name!r}: samples of parameter {str(name)!r} are not "
                             "real numbers") from None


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
        self.rules = dict(getattr(model, "rules", {}))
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
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # checked below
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
        bad = ~np.all([np.isfinite(M).reshape(N, -1).all(axis=1) for M in out], axis=0)
        if bad.any():  # a sample that makes the model singular: name its parameters
            i = int(np.flatnonzero(bad)[0])
            sample = {n: float(np.broadcast_to(pv[n], (N,))[i]) for n in self.names}
            where = f"model {self.name!r}, sample {i}"
            check_not_singular([e for M in self.mats for e in M], sample, rules=self.rules,
                               where=where)
            raise ParameterError(f"{where}: the matrices are not finite for "
                                 + ", ".join(f"{n} = {v}" for n, v in sample.items()))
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
                lam = _metrics.eigenvalues(A)
            if m == "eigenvalues":
                res[m] = lam
            elif m == "spectral_abscissa":
                res[m] = _metrics.spectral_abscissa(lam)
            elif m == "min_damping":
                res[m] = _metrics.min_damping(lam)
            elif m == "dc_gain":
                res[m] = _metrics.dc_gain(A, B, C, D, states=self.states, name=self.name)
            elif m == "frequency_response":
                res[m] = _metrics.frequency_response(A, B, C, D, opts["omega"])
        if _STEP_METRICS & {m for m in metrics if isinstance(m, str)}:
            j = opts["input_index"]
            y = _metrics.step_response(A, B[:, :, j:j + 1], C, D[:, :, j:j + 1],
                                       opts["t"])[..., 0]  # (N, nt, ny)
            info = _metrics.step_info(opts["t"], np.swapaxes(y, 1, 2))  # (N, ny)
            for m in metrics:
                if m == "step":
                    res[m] = y
                elif m in info:
                    res[m] = info[m]
        return res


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

    @checked_arguments
    def to_dataframe(self):
        """A pandas DataFrame of the parameters and the scalar metrics
        (per output for (N, ny) metrics)."""
        pd = require_extra("pandas", "to_dataframe()")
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
        against parameter ``x``; returns the axes.

        Parameters
        ----------
        x : str
            The parameter on the horizontal axis.
        metric : str
            A scalar metric (or one indexed by ``index``).
        ax : matplotlib Axes, optional
            Axes to draw on (default: new ones).
        index : int or tuple, optional
            Index into a non-scalar metric.
        **kwargs
            Line properties passed to ``Axes.plot``.
        """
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
        tqdm = require_extra("tqdm.auto", "progress=True").tqdm
    except MissingExtraError:
        if progress:
            raise
        return None  # a bar not asked for: shown only when tqdm is there
    return tqdm(total=total, unit="chunk", desc="lineargraph study")


def _dask_client(dask, dask_options):
    distributed = require_extra("distributed", "dask=")
    Client, LocalCluster = distributed.Client, distributed.LocalCluster
    if dask is True:
        cluster = LocalCluster(**(dask_options or {}))
        return Client(cluster), cluster
    if isinstance(dask, str):
        return Client(dask), None
    if isinstance(dask, Client):
        return dask, None
    raise AnalysisError(f"dask= must be True, an address string or a distributed.Client, "
                        f"not {type(dask).__name__}")


def evaluate(model, samples, metrics=("eigenvalues",), *, params=None, input=None, t=None,
             omega=None, chunk_size=2000, progress=None, dask=None, dask_options=None, values=None,
             **kwargs):
    """Evaluate ``metrics`` of a linear model on arrays of parameter values.

    Parameters
    ----------
    model : StateModel
        Linear (:func:`lineargraph.analysis.linearize` a nonlinear one).
    samples : dict
        Parameter name to an array of N values (all the same length);
        parameters not named keep their value (``params``, then the
        model's).
    metrics : sequence
        Names from :data:`METRICS`, or callables ``f(A, B, C, D)``.
    params : dict, optional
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
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    StudyResult

    Raises
    ------
    ParameterError
        For unknown parameters (in ``samples`` or ``params``) or parameters
        without a value.
    AnalysisError
        For unknown metrics, samples of unequal length, or a nonlinear
        model.
    """
    expect(model, StateModel, evaluate, "model")
    params = params_alias("evaluate", params, values)
    check_kwargs(evaluate, kwargs)
    ev = _BatchEvaluator(model)
    base = parameter_values(model, params, allow_missing=True)
    samples = {str(k): _sample_array(k, v, model.name) for k, v in samples.items()}
    for k, v in samples.items():
        if k in ev.names and v.size:
            # the values a rule (finite, positive or nonzero) can refuse first: the least, the
            # greatest, the smallest in magnitude, each through the one check of set_values
            probe = {v[np.argmin(v)], v[np.argmax(v)], v[np.argmin(np.abs(v))],
                     v[np.argmin(np.isfinite(v))]}
            for x in probe:
                resolve_parameters([k], None, {k: float(x)}, where=f"model {model.name!r}",
                                   rules=ev.rules)
    unknown = sorted(set(samples) - set(ev.names))
    if unknown:
        raise ParameterError(f"model {model.name!r} has no parameter(s) {', '.join(unknown)}; its "
                             f"parameters are {', '.join(ev.names)}")
    lens = {k: v.shape for k, v in samples.items()}
    if len({v for v in lens.values()}) > 1 or any(len(v) != 1 for v in lens.values()):
        raise AnalysisError(f"samples must be 1-D arrays of one length; got shapes {lens}")
    N = next(iter(lens.values()))[0] if lens else 1
    missing = [n for n in ev.names if n not in samples and sp.Symbol(n) not in base]
    if missing:
        raise ParameterError(f"parameter(s) {', '.join(missing)} of model {model.name!r} have no "
                             "value; give them in params= or samples")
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
            t = _metrics.time_grid(eigenvalues(model, {k.name: v for k, v in base.items()}), 400)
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


def _evaluate_options(func, kwargs):
    """Reject the keywords of ``func`` (which forwards to :func:`evaluate`)
    that :func:`evaluate` does not take, naming ``func``."""
    opts = [n for n, p in inspect.signature(evaluate).parameters.items()
            if p.kind is p.KEYWORD_ONLY]
    check_kwargs(func, {k: v for k, v in kwargs.items() if k not in opts}, known=opts)


def sweep(model, grid, metrics=("eigenvalues",), *, product=True, **kwargs):
    """Evaluate ``metrics`` over a parameter grid (see :func:`evaluate` for
    the keyword arguments, including ``dask=``).

    Parameters
    ----------
    grid : dict
        Parameter name to a 1-D array of values.  ``product=True``: every
        combination (the first name varies slowest); ``product=False``:
        the arrays are zipped (equal lengths).
    model : StateModel (linear)
        The model.
    metrics : sequence
        Metric names or callables, as for :func:`evaluate`.
    product : bool
        Every combination of the grid (True) or the arrays zipped (False).
    **kwargs
        Options of :func:`evaluate` (``params``, ``dask``, ``progress`` ...).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> sweep(s.state_model(), {"R": [1, 2, 4]}, ["dc_gain", "spectral_abscissa"],
    ...       product=False)["spectral_abscissa"]
    array([-1.  , -0.5 , -0.25])
    """
    expect(model, StateModel, sweep, "model")
    _evaluate_options(sweep, kwargs)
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
    model : StateModel (linear)
        The model.
    metrics : sequence
        Metric names or callables, as for :func:`evaluate`.
    **kwargs
        Options of :func:`evaluate` (``params``, ``dask``, ``progress`` ...).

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
    expect(model, StateModel, monte_carlo, "model")
    _evaluate_options(monte_carlo, kwargs)
    rng = np.random.default_rng(seed)
    samples = {str(k): _draw(k, d, int(n), rng) for k, d in distributions.items()}
    return evaluate(model, samples, metrics, **kwargs)
