"""The one time-series result of the package.

:class:`SimulationResult` is what :func:`lineargraph.simulate`,
:func:`lineargraph.sim.linear.simulate_linear`,
:func:`lineargraph.analysis.step_response`,
:func:`lineargraph.analysis.impulse_response` and
:func:`lineargraph.sim.sensitivity.sensitivities` return: times ``t``,
states ``x``, outputs ``y`` and inputs ``u`` with their names (``states``,
``outputs``, ``inputs``), every signal by name (``r["V_C"]``), any branch
variable recomputed from the model (``r.branch("i_R")``) when the result
knows its model, ``to_dataframe()``, ``to_csv()``, and one ``plot()``.
Results of a numerical integration carry the solver's report (``method``,
``status``, ``message``, ``nfev``, ``n_steps``, ``events``); a sensitivity
run carries ``S`` (``dy/dp``) and its signals ``"dy/dp"``.

Examples
--------
>>> import numpy as np
>>> from lineargraph.sim.result import SimulationResult
>>> t = np.linspace(0.0, 1.0, 3)
>>> r = SimulationResult(t, np.exp(-t)[:, None], states=("V_C",), name="RC")
>>> r["V_C"].round(4), r.states, r.outputs
(array([1.    , 0.6065, 0.3679]), ('V_C',), ())
"""

from __future__ import annotations

import importlib
import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .._api import Names, checked_arguments, require_extra
from ..exceptions import AnalysisError, ArgumentError, SimulationError
from ..numeric import metrics as _metrics

__all__ = ["SimulationResult", "signal_unit", "step_info", "unit_of"]


def _lower(module):
    """A module of a lower layer (the core's domains and quantities, the
    numeric LTI's name lookup), loaded on first use: a result made from a
    cache entry of generated code (no sympy loaded) is printed and written
    without them, from the units it was given."""
    return importlib.import_module(module)


_UNIT: dict[str, str] = {}


def _unit_table():
    if not _UNIT:
        for d in _lower("lineargraph.core.domains").DOMAINS.values():
            _UNIT[d.across_letter] = d.across_unit
            _UNIT[d.through_letter] = d.through_unit
    return _UNIT


@checked_arguments
def unit_of(name: str) -> str:
    """The SI unit of a branch variable from its name (``U_m`` -> ``m/s``),
    or ``""`` when the name is not a branch variable (an expression such as
    ``V_R*i_R`` included).

    Parameters
    ----------
    name : str or sympy.Symbol
        A variable name: a domain letter, ``_`` and the element
        (``i_L``, ``F_K``, ``Omega_J1``).

    Returns
    -------
    str

    Examples
    --------
    >>> unit_of("i_L"), unit_of("F_K"), unit_of("Omega_J1"), unit_of("V_R*i_R")
    ('A', 'N', 'rad/s', '')
    """
    name = str(name)
    if "_" in name and name.isidentifier():
        pre = name.split("_", 1)[0]
        return _unit_table().get(pre, "")
    return ""


def signal_unit(model: Any, name: str) -> str:
    """The SI unit of the signal ``name`` of ``model`` (a
    :class:`~lineargraph.StateModel`, or None): a tracked state's or a
    nonlinear storage element's energy variable from its branch (their
    names do not tell it: ``V_tank`` is a volume, not a voltage), a branch
    variable from its name (:func:`unit_of`), an input from the source it
    is the value of; ``""`` when unknown.  The one rule used by
    :meth:`SimulationResult.unit` and the exporters' descriptions.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.flow_source("Qs", "p"); s.nonlinear_tank("tank", "p", pressure="c*V**2")
    >>> m = s.state_model()
    >>> signal_unit(m, "V_tank"), signal_unit(m, "P_tank"), signal_unit(m, "Qs"), unit_of("V_tank")
    ('m^3', 'Pa', 'm^3/s', 'V')
    """
    name = str(name)
    v = getattr(model, "variables", None)
    if v is not None and getattr(model, "tree", None) is not None:
        named = {x.name: (b, "T") for x, b in v.tracked}
        named.update({x.name: (b, model.tree.etypes[b].value) for b, x in v.energy.items()})
        if name in named:
            b, etype = named[name]
            letter = v.across[b].name[: -len(b) - 1]
            domain = next(d.name for d in _lower("lineargraph.core.domains").DOMAINS.values()
                          if d.across_letter == letter)
            return _lower("lineargraph.core.quantities").energy_unit(domain, etype)
    u = unit_of(name)
    if u or getattr(model, "observed", None) is None:
        return u
    for k, e in model.observed.items():  # V_Vs: Vs -> the source's unit
        if str(e) == name and unit_of(k):
            return unit_of(k)
    return ""


@checked_arguments
def step_info(t: Any, y: Any, *, settling: float = 0.02) -> dict[str, float]:
    """Final value, overshoot (percent), rise time (10-90 %) and settling
    time (last exit from the ``settling`` band) of a step response.

    Parameters
    ----------
    t : array_like (nt,)
        Sample times, s (increasing).
    y : array_like (nt,)
        One step response sampled at ``t``.
    settling : float
        Half-width of the settling band, as a fraction of the step
        ``y[-1] - y[0]`` (default 0.02: 2 %).

    Returns
    -------
    dict of float
        ``final_value``, ``overshoot`` (percent), ``rise_time`` (s),
        ``settling_time`` (s, from ``t[0]``) and ``peak``: see
        :func:`lineargraph.numeric.metrics.step_info`.

    Raises
    ------
    AnalysisError
        When ``y`` is not 1-D or its length is not that of ``t``.

    Examples
    --------
    >>> import numpy as np
    >>> tt = np.linspace(0, 10, 2001)
    >>> info = step_info(tt, 1 - np.exp(-tt))
    >>> round(info["settling_time"], 2), info["overshoot"]
    (3.91, 0.0)
    """
    y = np.asarray(y, float)
    if y.ndim != 1:
        raise AnalysisError(f"step_info: y must be one response (1-D), got shape {y.shape}")
    return {k: float(v) for k, v in _metrics.step_info(t, y, settling=settling).items()}


def _frozen(a, shape=None):
    a = np.array(a, dtype=float)
    if shape is not None:
        a = a.reshape(shape)
    a.flags.writeable = False
    return a


_DEPRECATED = {"state_names": "states", "output_names": "outputs"}


class SimulationResult:
    """A time series of a model: states, outputs and inputs at times ``t``.

    Immutable: its attributes cannot be set and its arrays are read-only.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times, s.
    x : ndarray, shape (nt, n_states)
        States, in the order of ``states``.
    y : ndarray, shape (nt, n_outputs)
        Outputs, in the order of ``outputs``.
    u : ndarray, shape (nt, n_inputs)
        Inputs, in the order of ``inputs`` (a step response: the step; an
        impulse response: zero, the impulse having set ``x(0+) = B``).
    states, outputs, inputs : tuple of str
    name : str
        The model's name.
    kind : str
        ``"simulation"``, ``"linear"`` (exact discretisation), ``"step"``,
        ``"impulse"`` or ``"sensitivity"``.
    model : StateModel or None
        The model whose states are reported (for a system with friction:
        the all-sliding mode), when the producer had one (a producer may
        give a function that returns it, called when it is first read).
    method : str or None
        The integration method (``"RK45"`` ...) or how the result was
        computed exactly (``"zoh-dense"``, ``"zoh-sparse"``, ``"expm"``).
    method_info : str or None
        Which method and why, in words (``"RK45: not stiff (time scales
        from 2 ms to 0.3 s over a 5 s run)"``, and each later switch:
        ``"; switched to Radau at t = 0.12 s: stiff after ..."``).
    method_choices : tuple of dict
        The same decisions as numbers, one dict per choice in time order:
        ``t`` (s), ``method``, ``reason`` and, for an automatic choice, the
        stiffness estimate it was made from: ``fastest_rate`` (largest
        decay rate of the Jacobian's eigenvalues, 1/s), ``slowest_rate``
        (smallest non-zero modulus, 1/s), ``spread`` (their ratio),
        ``fastest_modulus`` (largest modulus of a decaying mode, 1/s),
        ``horizon`` (the time left, s), ``stiff``, and ``step`` (s, the
        explicit method's step when it was found held by stability).
    status, message : str or None
        The solver's report (``"finished"``); None without a solver.
    nfev, njev, n_steps : int or None
        Right-hand-side and Jacobian evaluations, solver steps.
    events : tuple of (t, description)
        Mode switches (stick/slip) of a hybrid simulation.
    wall_time : float or None
        Seconds spent integrating.
    S : ndarray, shape (nt, n_outputs, n_parameters), or None
        Sensitivities of a sensitivity run: ``S[i, j, k] = d y_j / d p_k``
        at ``t[i]``; also the signals ``"d<output>/d<parameter>"``
        (:attr:`sensitivity_names`).
    parameters : tuple of str
        The parameters of ``S``.
    values : dict
        Their values (name to float).
    """

    def __init__(self, t: Any, x: Any, *, states: Sequence[str], y: Any = None,
                 outputs: Sequence[str] = (), u: Any = None, inputs: Sequence[str] = (),
                 name: str = "", kind: str = "simulation", model: Any = None,
                 branch: Any = None, method: str | None = None, method_info: str | None = None,
                 method_choices: Sequence[Mapping[str, Any]] = (),
                 status: int | None = None, message: str | None = None,
                 nfev: int | None = None, njev: int | None = None, n_steps: int | None = None,
                 events: Sequence[tuple[float, str]] = (), wall_time: float | None = None,
                 S: Any = None, parameters: Sequence[str] = (),
                 values: Mapping[str, float] | None = None,
                 units: Mapping[str, str] | None = None, model_loader: Any = None) -> None:
        """Made by the producers listed in the module docstring.  ``y`` and
        ``u`` may be zero-argument callables (computed on first use);
        ``branch`` is ``f(name) -> (nt,) array`` or None; ``units`` the
        units of signals by name (what :meth:`unit` gives them first);
        ``model_loader`` a zero-argument callable giving ``model`` on first
        use (a simulation from a cache entry of generated code: sympy is
        loaded only then)."""
        d = self.__dict__
        d["t"] = _frozen(t).reshape(-1)
        nt = d["t"].size
        d["states"] = tuple(str(s) for s in states)
        d["outputs"] = tuple(str(s) for s in outputs)
        d["inputs"] = tuple(str(s) for s in inputs)
        d["x"] = _frozen(x, (nt, len(d["states"])))
        d["_lazy"] = {}
        for key, val, n in (("y", y, len(d["outputs"])), ("u", u, len(d["inputs"]))):
            if callable(val):
                d["_lazy"][key] = (val, n)
            else:
                d[key] = _frozen(np.zeros((nt, n)) if val is None else val, (nt, n))
        if model_loader is not None and model is None:
            d["_lazy_model"] = model_loader  # ``model`` on first use (__getattr__)
        else:
            d["model"] = model
        d.update(name=str(name), kind=kind, _branch=branch, method=method, _units=dict(units or {}),
                 method_info=method_info,
                 method_choices=tuple(dict(c) for c in method_choices), status=status, message=message, nfev=nfev, njev=njev,
                 n_steps=n_steps, events=tuple(events), wall_time=wall_time,
                 S=None if S is None else _frozen(S, (nt, len(d["outputs"]), len(parameters))),
                 parameters=tuple(str(p) for p in parameters), values=dict(values or {}))

    def __getattr__(self, attr):
        if attr == "model" and "_lazy_model" in self.__dict__:
            self.__dict__["model"] = self.__dict__.pop("_lazy_model")()
            return self.__dict__["model"]
        lazy = self.__dict__.get("_lazy", {})
        if attr in lazy:
            f, n = lazy.pop(attr)
            self.__dict__[attr] = _frozen(f(), (self.t.size, n))
            return self.__dict__[attr]
        if attr in _DEPRECATED:
            new = _DEPRECATED[attr]
            warnings.warn(f"SimulationResult.{attr} is deprecated; use .{new}",
                          DeprecationWarning, stacklevel=2)
            return getattr(self, new)
        if attr == "input":
            warnings.warn("SimulationResult.input is deprecated; use .inputs[0]",
                          DeprecationWarning, stacklevel=2)
            return self.inputs[0]
        raise AttributeError(f"'SimulationResult' object has no attribute {attr!r}")

    def __setattr__(self, attr, value):
        raise AttributeError(f"SimulationResult is immutable: cannot set {attr!r}")

    def __delattr__(self, attr):
        raise AttributeError(f"SimulationResult is immutable: cannot delete {attr!r}")

    def __repr__(self):
        what = self.message or f"{self.t.size} samples, t = {self.t[0]:.6g} .. {self.t[-1]:.6g} s"
        return f"<SimulationResult ({self.kind}) of {self.name!r}: {what}>"

    # ---------------------------------------------------------- signals
    @property
    def n_events(self) -> int:
        """Number of mode switches."""
        return len(self.events)

    @property
    def sensitivity_names(self) -> tuple[str, ...]:
        """Names ``"d<output>/d<parameter>"`` of the sensitivity signals."""
        return tuple(f"d{o}/d{p}" for o in self.outputs for p in self.parameters)

    @property
    def branch_names(self) -> list[str]:
        """Names of every branch variable :meth:`branch` can give (none when
        the result does not know its model)."""
        if self._branch is None or self.model is None:
            return []
        return sorted(str(k) for k in self.model.observed if not str(k).endswith("/dt"))

    def _signals(self):
        return ", ".join(("t",) + self.states + self.outputs + self.inputs
                         + self.sensitivity_names)

    def __getitem__(self, name):
        """A signal by name: ``"t"``, a state, an output, an input, a
        sensitivity ``"dy/dp"`` (or ``r[output, parameter]``), else any
        branch variable (see :meth:`branch`)."""
        if isinstance(name, tuple):
            return self.sensitivity(*name)
        if type(name).__module__.startswith("sympy."):  # a Symbol (sympy is not imported here)
            name = str(name)
        if not isinstance(name, str):
            # r[0] would read "0" as an expression (a constant signal)
            raise ArgumentError(f"a result is indexed by a signal's name (a str such as "
                                f"{(self.states or ('t',))[0]!r}), got {type(name).__name__} "
                                f"{name!r}; the arrays are r.t, r.x, r.y, r.u")
        if name == "t":
            return self.t
        for names, arr in ((self.states, "x"), (self.outputs, "y"), (self.inputs, "u")):
            if name in names:
                return getattr(self, arr)[:, names.index(name)]
        if name in self.sensitivity_names:
            k = self.sensitivity_names.index(name)
            return self.S[:, k // len(self.parameters), k % len(self.parameters)]
        return self.branch(name)

    def __iter__(self):
        # without it, Python would iterate r[0], r[1], ... for ever
        raise ArgumentError(f"a result is not iterable: read its arrays r.t, r.x, r.y, r.u or "
                            f"a signal by name, r[name] (names: {self._signals()})")

    def _index(self, names, which, what):
        return _lower("lineargraph.numeric.lti").name_index(
            names, which, what, f"the result of {self.name!r}", SimulationError)

    @checked_arguments
    def sensitivity(self, output: str, parameter: str) -> np.ndarray:
        """``dy/dp`` of one output (name or index) to one parameter, (nt,).

        Parameters
        ----------
        output : str or int
            An output of the sensitivity run (name or index into
            ``outputs``).
        parameter : str or int
            One of its ``parameters`` (name or index).

        Returns
        -------
        ndarray (nt,)
            ``d output / d parameter`` at every time, in the output's unit
            per unit of the parameter.

        Raises
        ------
        SimulationError
            When the result has no sensitivities, or for an unknown output
            or parameter.
        """
        if self.S is None:
            raise SimulationError(f"the {self.kind} result of {self.name!r} has no sensitivities; "
                                  "use lineargraph.sim.sensitivity.sensitivities()")
        return self.S[:, self._index(self.outputs, output, "output"),
                      self._index(self.parameters, parameter, "parameter")]

    def _pvalues(self):
        if self.S is None:
            self.sensitivity(0, 0)  # raises the error naming the remedy
        return np.array([self.values[k] for k in self.parameters])

    @checked_arguments
    def relative(self) -> np.ndarray:
        """Relative sensitivities ``(p / y) dy/dp``, NaN where ``y = 0``."""
        p = self._pvalues()
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.y[:, :, None] != 0, self.S * p / self.y[:, :, None], np.nan)

    @checked_arguments
    def scaled(self) -> np.ndarray:
        """``p dy/dp``: the change of ``y`` per relative change of ``p``."""
        return self.S * self._pvalues()

    @checked_arguments
    def branch(self, name: str) -> np.ndarray:
        """Any branch variable (or expression of branch variables, states,
        inputs and parameters) at every time of the result, recomputed from
        the model's observed expressions.

        Parameters
        ----------
        name : str
            A state, an output, a branch variable of the model (``"i_R"``)
            or an expression of them (``"V_R*i_R"``).

        Returns
        -------
        ndarray (nt,)

        Raises
        ------
        SimulationError
            When the result does not know its model (made from a numeric
            state space or LTI).
        ModelError
            For a name that is no branch variable of the model.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
        >>> s.resistor("R", "a", "b", 2.0); s.capacitor("C", "b", value=0.5)
        >>> r = lg.simulate(s, 1.0, t_eval=[0.0, 1.0])
        >>> r.branch("i_R").round(4)  # (Vs - V_C) / R
        array([0.5   , 0.1839])
        """
        name = str(name)
        if name in self.states:
            return self.x[:, self.states.index(name)].copy()
        if name in self.outputs:
            return self.y[:, self.outputs.index(name)].copy()
        if self._branch is None:
            raise SimulationError(
                f"{name!r} is not a signal of the {self.kind} result of {self.name!r} "
                f"({self._signals()}), and branch variables need the model, which this result "
                "does not know (it was computed from numeric matrices; pass the System or "
                "StateModel instead)")
        return np.asarray(self._branch(name), dtype=float).reshape(self.t.size)

    @checked_arguments
    def info(self, output: int | str = 0, settling: float = 0.02) -> dict[str, float]:
        """Step characteristics of one output (name or index): see
        :func:`step_info`.

        Parameters
        ----------
        output : str or int
            The output (name or index into ``outputs``; default the first).
        settling : float
            Half-width of the settling band, as a fraction of the step
            (default 0.02: 2 %).

        Returns
        -------
        dict of float
            ``final_value``, ``overshoot`` (percent), ``rise_time`` (s),
            ``settling_time`` (s) and ``peak``.
        """
        j = self._index(self.outputs, output, "output")
        return step_info(self.t, self.y[:, j], settling=settling)

    # ------------------------------------------------------------ export
    def _columns(self, variables):
        cols = list(self.states + self.outputs + self.sensitivity_names)
        return cols + [str(v) for v in variables or ()]

    @checked_arguments
    def to_dataframe(self, variables: Names | None = None) -> Any:
        """A pandas DataFrame indexed by ``t``: the states, the outputs, the
        sensitivities and the extra ``variables`` (names of branch
        variables).  Needs the ``dataframe`` extra (pandas).

        Parameters
        ----------
        variables : sequence of str, optional
            Extra columns: branch variables or expressions (anything
            ``r[name]`` gives), after the states, outputs and sensitivities.

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        MissingExtraError
            When pandas is not installed (naming the extra).

        Examples
        --------
        >>> import numpy as np
        >>> r = SimulationResult([0.0, 1.0], [[0.0], [1.0]], states=("V_C",))
        >>> r.to_dataframe()
               V_C
        t
        0.0    0.0
        1.0    1.0
        """
        pd = require_extra("pandas", "to_dataframe()")
        cols = {c: self[c] for c in self._columns(variables)}
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t"))

    @checked_arguments
    def to_csv(self, path: str | os.PathLike[str], variables: Names | None = None) -> None:
        """Write ``t``, the states, the outputs, the sensitivities (and
        ``variables``) as CSV.

        Parameters
        ----------
        path : str, path or file
            Where to write (as :func:`numpy.savetxt`); a header row names
            the columns with their units, as :meth:`label` writes them
            (``t [s]``, ``U_m_ge [m/s]``; a name alone when its unit is
            unknown).
        variables : sequence of str, optional
            Extra columns: branch variables or expressions (anything
            ``r[name]`` gives).

        Examples
        --------
        >>> import io
        >>> r = SimulationResult([0.0, 1.0], [[0.0], [0.5]], states=("U_m",))
        >>> buf = io.StringIO(); r.to_csv(buf); print(buf.getvalue().strip())
        t [s],U_m [m/s]
        0,0
        1,0.5
        """
        cols = self._columns(variables)
        data = np.column_stack([self.t] + [self[c] for c in cols])
        header = ",".join(["t [s]"] + [self.label(c) for c in cols])
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.12g")

    # -------------------------------------------------------------- plot
    @checked_arguments
    def unit(self, name: str) -> str:
        """The SI unit of a signal: from the domain of a branch variable
        (``U_m`` -> ``m/s``), of the source of an input (``Vs`` -> ``V``),
        ``unit(y)/unit(p)`` of a sensitivity; ``""`` when unknown (an
        expression).

        Parameters
        ----------
        name : str
            A signal name (state, output, input, branch variable or
            sensitivity ``"dy/dp"``).

        Returns
        -------
        str

        Examples
        --------
        >>> r = SimulationResult([0.0], [[0.0]], states=("U_m",))
        >>> r.unit("U_m"), r.label("U_m"), r.unit("U_m**2")
        ('m/s', 'U_m [m/s]', '')
        """
        name = str(name)
        if name in self.sensitivity_names:
            k = self.sensitivity_names.index(name)
            o, p = self.outputs[k // len(self.parameters)], self.parameters[k % len(self.parameters)]
            uo, up = self.unit(o), self.unit(p)
            if not uo and not up:
                return ""
            return f"({uo or '1'})/({up})" if up else f"{uo} per unit of {p}"
        units = self.__dict__.get("_units") or {}
        if name in units:
            return units[name]
        return signal_unit(self.model, name)

    @checked_arguments
    def label(self, name: str) -> str:
        """``"name [unit]"`` (or the name when its unit is unknown).

        Parameters
        ----------
        name : str
            A signal name, as for :meth:`unit`.

        Returns
        -------
        str
        """
        u = self.unit(name)
        return f"{name} [{u}]" if u else str(name)

    def _default_names(self):
        if self.kind == "sensitivity":
            return list(self.sensitivity_names)
        if self.kind in ("step", "impulse"):
            return list(self.outputs)
        return list(self.states + self.outputs)

    def plot(self, names: Names | str | None = None, *, ax: Any = None, title: str | None = None,
             path: str | os.PathLike[str] | None = None, **kwargs: Any) -> Any:
        """Plot signals against time; returns the matplotlib Figure.

        Parameters
        ----------
        names : str or sequence of str, optional
            Signals (anything ``r[name]`` gives); default the states and
            outputs (a step or impulse response: the outputs; a sensitivity
            run: the sensitivities).
        ax : matplotlib Axes or sequence of Axes, optional
            One Axes: every signal on it (with a legend); a sequence: one
            signal on each; default a new figure with one Axes per signal.
        title : str, optional
            Default the model's name (a response: which one, to which
            input); on given axes only when given.
        path : str or path, optional
            Save the figure there.
        **kwargs
            Passed to ``Axes.plot``.

        Every y axis is labelled with its signal's SI unit, the x axis
        ``t [s]``.

        Examples
        --------
        >>> import matplotlib; matplotlib.use("Agg")
        >>> import numpy as np
        >>> r = SimulationResult(np.linspace(0, 1, 5), np.ones((5, 1)), states=("V_C",))
        >>> fig = r.plot()
        >>> fig.axes[0].get_ylabel(), fig.axes[0].get_xlabel()
        ('V_C [V]', 't [s]')
        """
        import matplotlib.pyplot as plt  # headless: matplotlib falls back to Agg by itself

        if hasattr(names, "plot"):
            raise SimulationError("plot(): the first argument is the signal names; give the "
                                  "matplotlib Axes as ax=")
        names = [names] if isinstance(names, str) else list(names or self._default_names())
        if not names:
            raise SimulationError(f"the result of {self.name!r} has no signal to plot")
        data = [self[n] for n in names]  # unknown names fail before a figure is made
        if ax is None:
            fig, axs = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                                    figsize=(7, 1.9 * len(names) + 0.6))
            axes = list(axs[:, 0])
        elif hasattr(ax, "plot"):
            axes, fig = [ax] * len(names), ax.figure
        else:
            axes = list(ax)
            if len(axes) != len(names) or not all(hasattr(a, "plot") for a in axes):
                raise SimulationError(f"ax: {len(axes)} axes given for {len(names)} signals "
                                      f"({', '.join(names)}); give one Axes or one per signal")
            fig = axes[0].figure
        for a, n, v in zip(axes, names, data):
            a.plot(self.t, v, label=self.label(n), **{"lw": 1.2, **kwargs})
        for a in dict.fromkeys(axes):  # each distinct Axes once, in order
            mine = [n for b, n in zip(axes, names) if b is a]
            units = {self.unit(n) for n in mine}
            if len(mine) == 1:
                a.set_ylabel(self.label(mine[0]))
            elif len(units) == 1 and units != {""}:
                a.set_ylabel(f"{', '.join(mine)} [{units.pop()}]")
            else:
                a.set_ylabel("; ".join(self.label(n) for n in mine))
            if len(mine) > 1:
                a.legend()
            a.grid(True, alpha=0.3)
        for a in (axes[-1:] if ax is None else dict.fromkeys(axes)):  # a new figure shares t
            a.set_xlabel("t [s]")
        if ax is None:
            if title is None and self.kind in ("step", "impulse"):
                title = f"{self.kind} response of {self.name} to {self.inputs[0]}"
            fig.suptitle(title or self.name)
            fig.tight_layout()
        elif title is not None:
            axes[0].set_title(title)
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig
