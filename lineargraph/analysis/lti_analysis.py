"""LTI analysis of linear state models (a linearized one included).

* :class:`LTI` (:mod:`lineargraph.numeric.lti`, the one numeric type, also
  what :func:`lineargraph.numeric_state_space` returns) is the numeric form
  ``(A, B, C, D)`` of a linear model with parameter values substituted
  (:func:`lti`); every numeric function below takes a linear StateModel
  (with ``params=``) or an LTI, and computes its numbers with the batched
  :mod:`lineargraph.numeric.metrics` (one parameter set).
* :func:`modes` (eigenvalues, natural frequencies, damping ratios, time
  constants, stiffness ratio), :func:`transfer_function` (symbolic
  ``C (sI - A)^-1 B + D``), :func:`step_response`, :func:`impulse_response`,
  :func:`frequency_response` and :func:`bode_plot`,
  :func:`steady_state_gain`, :func:`controllability`.
* the exports :func:`~lineargraph.analysis.interop.to_control` and
  :func:`~lineargraph.analysis.interop.to_scipy` are in :mod:`.interop`.

A model without outputs is analysed with its states as outputs.  Responses
are of deviations from the operating point for a linearized model.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import analysis as an
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> m = s.state_model(outputs=["V_C"])
>>> an.transfer_function(m, "Vs", "V_C")
1/(C*R*s + 1)
>>> an.modes(m, params={"R": 1e3, "C": 1e-6}).time_constants
array([0.001])
"""

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .._api import check_kwargs, checked_arguments, params_alias
from ..exceptions import AnalysisError
from ..core.model import StateModel
from ..core.system import System
from ..numeric import metrics as _metrics
from ..numeric.lti import (LTI, aslist, model_name, name_index, parameter_values,
                           symbolic_matrices, sympy_number)
from ..sim.result import SimulationResult, step_info

__all__ = [
    "s", "LTI", "lti", "Modes", "modes", "eigenvalues", "stiffness_ratio", "transfer_function",
    "transfer_matrix", "step_response", "impulse_response", "FrequencyResponse",
    "frequency_response", "bode_plot", "steady_state_gain", "Controllability", "controllability",
    "parameter_values", "step_info", "symbolic_matrices", "name_index",
]

#: The Laplace variable of :func:`transfer_function`.
s = sp.Symbol("s")


# ------------------------------------------------------------ numeric LTI
def lti(model, params=None, *, values=None, **kwargs):
    """The numeric LTI form of a linear model: :meth:`LTI.from_model
    <lineargraph.numeric.lti.LTI.from_model>` for a StateModel, the LTI
    itself for an LTI (from here or from
    :func:`~lineargraph.numeric.numeric_state_space`).

    Parameters
    ----------
    model : StateModel or LTI
        A linear model (use :func:`linearize` on a nonlinear one).
    params : dict, optional
        Parameter values overriding the model's (StateModel only).
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    LTI

    Raises
    ------
    ParameterError
        For an unknown parameter or a parameter without a value.
    AnalysisError
        For a nonlinear model, ``params=`` with an LTI (its numbers are
        fixed), or something else.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> lti(s.state_model()).A
    array([[-1.]])
    """
    params = params_alias("lti", params, values)
    check_kwargs(lti, kwargs)
    if isinstance(model, LTI):
        if params:
            raise AnalysisError(f"params= cannot be applied to the numeric LTI {model.name!r} "
                                f"(its parameter values are fixed: {dict(model.values)})")
        return model
    if not isinstance(model, StateModel):
        hint = (" (use its state_model(), or lineargraph.numeric_state_space for the numbers)"
                if isinstance(model, System) else "")
        raise AnalysisError(f"expected a linear StateModel or an LTI, got "
                            f"{type(model).__name__}{hint}")
    return LTI.from_model(model, params)


def selected(model, values, input=None, output=None):
    """The dense LTI of ``model`` from ``input`` to ``output`` (default all)."""
    return lti(model, values).select(input, output).dense()


def stacks(sys):
    """The stacks ``(1, ...)`` of one LTI's matrices, for :mod:`~lineargraph.numeric.metrics`."""
    return tuple(np.asarray(M)[None] for M in (sys.A, sys.B, sys.C, sys.D))


# ------------------------------------------------------------------- modes
@dataclass(frozen=True)
class Modes:
    """The modes of a linear model, in the order of
    :func:`lineargraph.numeric.metrics.eigenvalues` (increasing ``|Re|``,
    ties by increasing ``Im``).

    Attributes
    ----------
    eigenvalues : ndarray of complex
    natural_frequencies : ndarray
        ``|lambda|``, rad/s.
    damping_ratios : ndarray
        ``-Re(lambda) / |lambda|`` (1 for a real stable pole).
    time_constants : ndarray
        ``-1 / Re(lambda)``; ``inf`` for a pole on the imaginary axis,
        negative for an unstable one.
    """

    eigenvalues: np.ndarray
    natural_frequencies: np.ndarray
    damping_ratios: np.ndarray
    time_constants: np.ndarray

    @property
    def stable(self):
        """All eigenvalues in the open left half plane."""
        return bool(np.all(self.eigenvalues.real < 0))

    @property
    def stiffness_ratio(self):
        """``max |Re lambda| / min |Re lambda|`` over the eigenvalues with
        nonzero real part."""
        return float(_metrics.stiffness_ratio(self.eigenvalues[None])[0])

    @checked_arguments
    def table(self):
        """A text table of the modes."""
        rows = ["eigenvalue                      wn [rad/s]   zeta      tau [s]"]
        for lam, w, z, tau in zip(self.eigenvalues, self.natural_frequencies,
                                  self.damping_ratios, self.time_constants):
            rows.append(f"{lam.real:13.6g} {lam.imag:+13.6g}j  {w:11.5g} {z:8.4f} {tau:12.5g}")
        return "\n".join(rows)


@checked_arguments
def eigenvalues(model, params=None, *, values=None):
    """Eigenvalues of the state matrix, sorted by increasing ``|Re|``.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> eigenvalues(s.state_model())
    array([-1.+0.j])
    """
    params = params_alias("eigenvalues", params, values)
    return modes(model, params).eigenvalues


@checked_arguments
def modes(model, params=None, *, values=None):
    """Eigenvalues, natural frequencies, damping ratios and time constants.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    Modes

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    >>> s.spring("k", "v", value=4.0); s.damper("b", "v", value=0.4)
    >>> md = modes(s.state_model())
    >>> md.natural_frequencies, md.damping_ratios
    (array([2., 2.]), array([0.1, 0.1]))
    >>> print(md.table().splitlines()[1])
             -0.2      -1.98997j            2   0.1000            5
    """
    params = params_alias("modes", params, values)
    lam = _metrics.eigenvalues(stacks(selected(model, params))[0])
    return Modes(lam[0], _metrics.natural_frequencies(lam)[0], _metrics.damping_ratios(lam)[0],
                 _metrics.time_constants(lam)[0])


@checked_arguments
def stiffness_ratio(model, params=None, *, values=None):
    """``max |Re lambda| / min |Re lambda|`` of the state matrix.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C1", "b", value=1.0); s.resistor("R2", "b", "c", 1e3)
    >>> s.capacitor("C2", "c", value=1.0)
    >>> round(stiffness_ratio(s.state_model()))
    1002
    """
    params = params_alias("stiffness_ratio", params, values)
    return modes(model, params).stiffness_ratio


# --------------------------------------------------------- transfer functions
@checked_arguments
def transfer_matrix(model, *, params=None, inputs=None, outputs=None, values=None, exact=False):
    """The symbolic transfer matrix ``C (sI - A)^-1 B + D`` in :data:`s`,
    each entry cancelled.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        An LTI gives rational functions with float coefficients.
    params : dict, optional
        Parameter values to substitute first (numeric coefficients;
        StateModel only).
    inputs, outputs : list, optional
        Names (default all).
    values : dict, optional
        Deprecated alias of ``params``.
    exact : bool
        With ``params`` (StateModel only): substitute each value as the
        exact rational number its float is, so that the elimination and the
        cancellation are exact (rational coefficients, no rounding); the
        fast way to the symbolic transfer function's numbers.

    Returns
    -------
    sympy.Matrix

    Examples
    --------
    >>> import lineargraph as lg
    >>> sy = lg.System("RC"); sy.voltage_source("Vs", "a"); sy.resistor("R", "a", "b", 2.0)
    >>> sy.capacitor("C", "b", value=0.5)
    >>> m = sy.state_model(outputs=["V_C"])
    >>> transfer_matrix(m), transfer_matrix(lti(m))
    (Matrix([[1/(C*R*s + 1)]]), Matrix([[1/(s + 1)]]))
    >>> transfer_matrix(m, params={"C": 0.25}, exact=True)
    Matrix([[2/(s + 2)]])
    """
    params = params_alias("transfer_matrix", params, values)
    if isinstance(model, LTI):
        sys = lti(model, params).dense()
        A, B, C, D = (sp.Matrix(*M.shape, [sympy_number(v) for v in np.ravel(M)])
                      for M in (sys.A, sys.B, sys.C, sys.D))
        outs, ins, numeric = sys.outputs, sys.inputs, True
    else:
        if not isinstance(model, StateModel):
            lti(model)  # the error for anything else
        A, B, C, D, outs = symbolic_matrices(model)
        ins = [str(u) for u in model.inputs]
        numeric = params is not None
        if numeric:
            pv = parameter_values(model, params, allow_missing=True)
            if exact:
                pv = {k: sp.Rational(v) for k, v in pv.items()}
            A, B, C, D = (M.xreplace(pv) for M in (A, B, C, D))
    where = repr(model_name(model))
    ii = list(range(len(ins))) if inputs is None else \
        [name_index(ins, i, "input", where) for i in aslist(inputs)]
    oo = list(range(len(outs))) if outputs is None else \
        [name_index(outs, o, "output", where) for o in aslist(outputs)]
    n = A.shape[0]
    M = s * sp.eye(n) - A
    Bs = B[:, ii]
    X = M.LUsolve(Bs) if n else sp.zeros(0, len(ii))
    G = C[oo, :] * X + D[oo, ii]
    return G.applyfunc(lambda e: sp.cancel(sp.together(e)) if numeric
                       else sp.factor(sp.cancel(sp.together(e)), s))


@checked_arguments
def transfer_function(model, input, output, *, params=None, values=None):
    """The symbolic transfer function from ``input`` to ``output``.

    Parameters
    ----------
    model : StateModel (linear)
    input, output : str or int
        An input name, an output name (a state name when the model has no
        outputs).
    params : dict, optional
        Substitute parameter values first.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    sympy.Expr
        A cancelled rational function of :data:`s`.

    Examples
    --------
    >>> import lineargraph as lg
    >>> sy = lg.System("RLC"); sy.voltage_source("Vs", "a"); sy.resistor("R", "a", "b")
    >>> sy.inductor("L", "b", "c"); sy.capacitor("C", "c")
    >>> transfer_function(sy.state_model(outputs=["V_C"]), "Vs", "V_C")
    1/(C*L*s**2 + C*R*s + 1)
    """
    params = params_alias("transfer_function", params, values)
    return transfer_matrix(model, params=params, inputs=[input], outputs=[output])[0, 0]


# --------------------------------------------------------------- responses
def _response(model, sys, values, kind, t, amplitude):
    """The :class:`~lineargraph.sim.result.SimulationResult` of a step or
    impulse response of the selected ``sys`` (one input) of ``model``: the
    states from :mod:`lineargraph.numeric.metrics` (exact at the samples),
    the outputs from them."""
    A, B, C, D = stacks(sys)
    t = _metrics.time_grid(_metrics.eigenvalues(A)[0]) if t is None else np.asarray(t, float)
    eye = np.eye(sys.order)[None]  # the states are the outputs of (A, B, I, 0)
    if kind == "step":
        zero = np.zeros((1, sys.order, 1))
        X = _metrics.step_response(A, B, eye, zero, t)[0, :, :, 0] * amplitude
        Y = _metrics.step_response(A, B, C, D, t)[0, :, :, 0] * amplitude
        U = np.full((t.size, 1), amplitude)
    else:
        X = _metrics.impulse_response(A, B, eye, t)[0, :, :, 0]
        Y = _metrics.impulse_response(A, B, C, t)[0, :, :, 0]
        U = np.zeros((t.size, 1))

    def branch(name):
        one = selected(model.with_outputs([name]), values, sys.inputs[0])
        return (X @ one.C.T + U @ one.D.T)[:, 0]

    known = isinstance(model, StateModel)
    return SimulationResult(t, X, y=Y, u=U, states=sys.states,
                            outputs=sys.outputs, inputs=sys.inputs, name=sys.name, kind=kind,
                            model=model if known else None, branch=branch if known else None,
                            method="expm")


def step_response(model, input=0, output=None, t=None, *, params=None, amplitude=1.0,
                  values=None, **kwargs):
    """Response of the outputs to a step of one input, from rest.

    Computed exactly (:func:`lineargraph.numeric.metrics.step_response`),
    so any time grid, even uneven, gives samples of the true response.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    input : str or int
    output : str, int or list, optional
        Default all outputs.
    t : array, optional
        Default: 1000 points over 7 slowest time constants.
    params : dict, optional
        Parameter values overriding the model's.
    amplitude : float
        Height of the step.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    SimulationResult
        ``kind="step"``: the states, the outputs and the input (the step);
        :meth:`~lineargraph.sim.result.SimulationResult.info` gives the step
        characteristics.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> r = step_response(s.state_model(), "Vs", t=[0, 1, 2])
    >>> r.y[:, 0].round(4)
    array([0.    , 0.6321, 0.8647])
    """
    params = params_alias("step_response", params, values)
    check_kwargs(step_response, kwargs)
    sys = selected(model, params, input, output)
    return _response(model, sys, params, "step", t, float(amplitude))


def impulse_response(model, input=0, output=None, t=None, *, params=None, values=None, **kwargs):
    """Response to a unit impulse of one input: ``y = C e^(At) B`` (the
    ``D delta(t)`` term left out, as python-control does).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    input : int or str
        The input.
    output : int or str, optional
        Default all outputs.
    t : array, optional
        Default: 1000 points over 7 slowest time constants.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    SimulationResult
        ``kind="impulse"``; its input ``u`` is zero (the impulse, at
        ``t = 0-``, has set ``x(0+) = B``).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> impulse_response(s.state_model(), "Vs", t=[0, 1]).y[:, 0].round(4)
    array([1.    , 0.3679])
    """
    params = params_alias("impulse_response", params, values)
    check_kwargs(impulse_response, kwargs)
    sys = selected(model, params, input, output)
    return _response(model, sys, params, "impulse", t, 1.0)


@dataclass(frozen=True)
class FrequencyResponse:
    """``H(j omega)`` of a linear model.

    Attributes
    ----------
    omega : ndarray (nw,)
        rad/s.
    H : ndarray (nw, ny, nu) complex
    inputs, outputs : tuple of str
    """

    omega: np.ndarray
    H: np.ndarray
    inputs: tuple
    outputs: tuple

    @checked_arguments
    def magnitude(self, output=0, input=0):
        """``|H(j omega)|`` of one entry.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return np.abs(self._h(output, input))

    @checked_arguments
    def magnitude_db(self, output=0, input=0):
        """``20 log10 |H(j omega)|`` of one entry.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return 20 * np.log10(self.magnitude(output, input))

    @checked_arguments
    def phase_deg(self, output=0, input=0):
        """Unwrapped phase in degrees.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return np.degrees(np.unwrap(np.angle(self._h(output, input))))

    def _h(self, output, input):
        return self.H[:, name_index(self.outputs, output, "output", "response"),
                      name_index(self.inputs, input, "input", "response")]

    @checked_arguments
    def plot(self, output=0, input=0, axes=None, *, hz=False):
        """Bode plot (magnitude in dB and phase in degrees); returns the figure.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        axes : (Axes, Axes), optional
            Magnitude and phase axes to draw on (default: a new figure).
        hz : bool
            Frequency axis in Hz (``omega / 2 pi``) instead of rad/s.
        """
        import matplotlib.pyplot as plt

        if axes is None:
            fig, axes = plt.subplots(2, 1, sharex=True)
        else:
            fig = axes[0].figure
        f = self.omega / (2 * np.pi) if hz else self.omega
        axes[0].semilogx(f, self.magnitude_db(output, input))
        axes[1].semilogx(f, self.phase_deg(output, input))
        axes[0].set_ylabel("|H| [dB]")
        axes[1].set_ylabel("phase [deg]")
        axes[1].set_xlabel("f [Hz]" if hz else "omega [rad/s]")
        o = self.outputs[name_index(self.outputs, output, "output", "response")]
        i = self.inputs[name_index(self.inputs, input, "input", "response")]
        axes[0].set_title(f"Bode: {i} -> {o}")
        for a in axes:
            a.grid(True, which="both")
        return fig


def frequency_response(model, omega=None, *, input=None, output=None, params=None, values=None,
                       **kwargs):
    """``H(j omega) = C (j omega I - A)^-1 B + D`` on a grid (vectorised).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    omega : array, optional
        Angular frequencies in rad/s (default: around the model's modes).
    input, output : int or str, optional
        One input and one output (default all).
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fr = frequency_response(s.state_model(), [1.0])
    >>> round(float(fr.magnitude_db()[0]), 3), round(float(fr.phase_deg()[0]), 1)
    (-3.01, -45.0)
    """
    params = params_alias("frequency_response", params, values)
    check_kwargs(frequency_response, kwargs)
    sys = selected(model, params, input, output)
    A, B, C, D = stacks(sys)
    omega = (_metrics.frequency_grid(_metrics.eigenvalues(A)[0]) if omega is None
             else np.asarray(omega, float))
    return FrequencyResponse(omega, _metrics.frequency_response(A, B, C, D, omega)[0],
                             sys.inputs, sys.outputs)


@checked_arguments
def bode_plot(model, input=0, output=0, omega=None, *, params=None, axes=None, hz=False,
              values=None):
    """Bode plot of one input-output pair; returns the matplotlib figure.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    input, output : int or str
        The input and output of the pair.
    omega : array, optional
        Angular frequencies in rad/s (default: around the model's modes).
    params : dict, optional
        Parameter values overriding the model's.
    axes : (Axes, Axes), optional
        Magnitude and phase axes to draw on.
    hz : bool
        Frequency axis in Hz instead of rad/s (``omega`` is in rad/s either way).
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fig = bode_plot(s.state_model(), "Vs", "V_C")
    >>> len(fig.axes)
    2
    >>> bode_plot(s.state_model(), "Vs", "V_C", hz=True).axes[1].get_xlabel()
    'f [Hz]'
    """
    params = params_alias("bode_plot", params, values)
    fr = frequency_response(model, omega, input=input, output=output, params=params)
    return fr.plot(axes=axes, hz=hz)


# --------------------------------------------------- gains, controllability
@checked_arguments
def steady_state_gain(model, *, inputs=None, outputs=None, params=None, values=None):
    """DC gain ``G(0) = D - C A^-1 B`` (outputs x inputs).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    inputs, outputs : list of str or int, optional
        Names or indices (default all).
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Raises
    ------
    AnalysisError
        When ``A`` is singular (a pole at zero, a free integrator: no unique
        steady state); the message names the states that integrate freely.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> steady_state_gain(s.state_model())
    array([[1.]])
    """
    params = params_alias("steady_state_gain", params, values)
    sys = selected(model, params, inputs, outputs)
    return _metrics.dc_gain(*stacks(sys), states=sys.states, name=sys.name)[0]


@dataclass(frozen=True)
class Controllability:
    """Controllability of ``(A, B)`` by the PBH test.

    Attributes
    ----------
    controllable : bool
    rank : int
        Number of controllable modes.
    uncontrollable : ndarray
        The eigenvalues no chosen input reaches.
    inputs : tuple of str
    margins : ndarray
        For each eigenvalue, the smallest singular value of
        ``[lambda I - A, B]`` with its rows normalised (0 = uncontrollable;
        a repeated eigenvalue counts as many uncontrollable modes as the
        rank of that matrix falls short of ``n``).
    """

    controllable: bool
    rank: int
    uncontrollable: np.ndarray
    inputs: tuple
    eigenvalues: np.ndarray
    margins: np.ndarray


@checked_arguments
def controllability(model, inputs=None, *, params=None, tol=1e-9, values=None):
    """Which modes ``inputs`` can move (PBH test, robust to stiffness).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    inputs : list of str or int, optional
        The inputs (default all).
    params : dict, optional
        Parameter values overriding the model's.
    tol : float
        Relative tolerance of the rank test.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> controllability(s.state_model()).controllable
    True
    """
    params = params_alias("controllability", params, values)
    sys = selected(model, params, inputs, None)
    n = sys.order
    lam = _metrics.eigenvalues(sys.A[None])[0]
    # balance the scales: columns of A and rows by the state's magnitude
    margins = np.ones(lam.size)
    unc = []
    done = np.zeros(lam.size, bool)
    for i, l in enumerate(lam):
        if done[i]:
            continue
        same = np.abs(lam - l) <= 1e-8 * max(abs(l), 1.0)
        done |= same
        M = np.hstack([l * np.eye(n) - sys.A, sys.B])
        Mn = M / np.maximum(np.linalg.norm(M, axis=1, keepdims=True), 1e-300)
        sv = np.linalg.svd(Mn, compute_uv=False)
        deficiency = int(np.sum(sv < tol))
        margins[same] = sv[-1]
        unc.extend([l] * deficiency)
    unc = np.array(unc, dtype=lam.dtype)
    return Controllability(bool(unc.size == 0), int(n - unc.size), unc, sys.inputs, lam, margins)
