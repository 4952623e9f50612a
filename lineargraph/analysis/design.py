"""Controller design on a linear state model.

The loops are closed with :mod:`lineargraph.analysis.controllers` (so the closed loop
is a StateModel whose gains are the parameters ``<source>_Kp``,
``<source>_Ki``) and evaluated with :mod:`lineargraph.analysis.studies` (batched
over the gains):

* :func:`root_locus`: closed-loop poles as a function of the
  proportional gain;
* :func:`design_pi`: a PI controller meeting a settling-time and overshoot
  target, by a search over a gain grid, verified by the exact step
  response of the closed loop;
* :func:`input_authority` and :func:`steady_state_inputs`: what a set of
  control inputs can reach in steady state (the steady-state gain matrix,
  its rank, controllability), e.g. the chapter-4 robot with the motor
  voltage alone or with the tank pressure as a second control input.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import design
>>> s = lg.System("mass"); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
>>> s.damper("b", "v", value=1.0)
>>> rl = design.root_locus(s.state_model(), output="U_m", source="F", gains=[0.0, 1.0, 3.0])
>>> rl.poles[:, 0].real
array([-1., -2., -4.])
"""

from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from . import controllers as control
from . import lti_analysis as an
from . import studies
from .._api import expect, check_kwargs, checked_arguments, params_alias
from ..exceptions import AnalysisError
from ..core.parsing import as_expr
from ..core.model import StateModel

__all__ = ["RootLocus", "root_locus", "PIDesign", "design_pi", "InputAuthority",
           "input_authority", "steady_state_inputs", "with_values"]


def _closed(model, output, source, kind, values):
    if str(source) not in {u.name for u in model.inputs}:
        raise AnalysisError(f"model {model.name!r} has no input {str(source)!r} to control; its "
                            f"inputs are {', '.join(u.name for u in model.inputs)}")
    if values:
        an.parameter_values(model, values)  # names checked
        vals = {k: v for k, v in values.items()}
    else:
        vals = {}
    try:
        if kind == "p":
            cl = control.p(model, output=output, source=source, setpoint=0.0, Kp=1.0)
        else:
            cl = control.pi(model, output=output, source=source, setpoint=0.0, Kp=1.0, Ki=1.0)
    except Exception as exc:  # ModelError naming the output
        raise AnalysisError(f"cannot close the loop {source} <- {output}: {exc}") from None
    if not cl.is_linear:
        raise AnalysisError(f"the closed loop of {model.name!r} is nonlinear; linearize the model "
                            "first (lineargraph.analysis.linearize)")
    return cl.with_outputs([output]), vals


@dataclass(frozen=True)
class RootLocus:
    """Closed-loop poles of ``u = K (r - y)`` for each gain.

    Attributes
    ----------
    gains : ndarray (ng,)
    poles : ndarray (ng, n) complex, each row sorted by increasing ``|Re|``
    """

    gains: np.ndarray
    poles: np.ndarray

    def stable(self):
        """Boolean (ng,): all poles in the open left half plane."""
        return np.all(self.poles.real < 0, axis=1)

    def stable_range(self):
        """``(low, high)``: the gains of the grid's first stable stretch
        (None when no gain stabilises the loop)."""
        st = self.stable()
        if not st.any():
            return None
        i = int(np.argmax(st))
        j = i
        while j + 1 < st.size and st[j + 1]:
            j += 1
        return float(self.gains[i]), float(self.gains[j])

    def plot(self, ax=None):
        """The locus in the complex plane; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        sc = ax.scatter(self.poles.real.ravel(), self.poles.imag.ravel(),
                        c=np.repeat(self.gains, self.poles.shape[1]), s=6, cmap="viridis")
        ax.figure.colorbar(sc, ax=ax, label="gain")
        ax.axvline(0, color="k", lw=0.5)
        ax.set_xlabel("Re")
        ax.set_ylabel("Im")
        ax.set_title("root locus")
        ax.grid(True)
        return ax


@checked_arguments
def root_locus(model, *, output, source, gains, params=None, values=None):
    """Closed-loop poles for proportional gains ``gains``.

    Parameters
    ----------
    model : StateModel (linear)
    output : str
        The measured output (any name :meth:`StateModel.express` accepts).
    source : str
        The controlled input.
    gains : array
    params : dict, optional
        Parameter values.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    RootLocus
    """
    expect(model, StateModel, root_locus, "model")
    params = params_alias("root_locus", params, values)
    cl, vals = _closed(model, output, source, "p", params)
    g = np.asarray(gains, float)
    r = studies.sweep(cl, {f"{source}_Kp": g}, ["eigenvalues"], params=vals, progress=False)
    return RootLocus(g, r["eigenvalues"])


@dataclass(frozen=True)
class PIDesign:
    """A PI design ``u = Kp e + Ki \\int e``.

    Attributes
    ----------
    kp, ki : float
    settling_time, overshoot : float
        Of the verified closed-loop unit step response (s, percent).
    poles : ndarray
    closed_loop : StateModel
        The loop (reference input ``<source>_ref``) with the gains set.
    response : lineargraph.sim.SimulationResult
        The verifying step response.
    feasible : int
        How many grid points met the targets.
    """

    kp: float
    ki: float
    settling_time: float
    overshoot: float
    poles: np.ndarray
    closed_loop: object
    response: object
    feasible: int


def design_pi(model, *, output, source, settling_time, overshoot, params=None, kp=None, ki=None,
              t=None, band=0.02, values=None, **kwargs):
    """A PI controller meeting a settling-time and overshoot target.

    Searches a grid of gains (batched closed-loop eigenvalues and exact
    step responses), keeps the stable ones whose unit reference step
    settles within ``settling_time`` (``band`` of the final value, which
    must be the reference) with at most ``overshoot`` percent, picks the
    one with the smallest ``Kp`` (then ``Ki``), and verifies it with
    :func:`lineargraph.analysis.step_response`.

    Parameters
    ----------
    model : StateModel (linear)
    output, source : str
    settling_time : float
        Seconds.
    overshoot : float
        Percent.
    kp, ki : array, optional
        Grids; default log-spaced around ``1/|G(0)|`` and
        ``(4/settling_time)/|G(0)|``.
    t : array, optional
        Time grid of the step responses (default 0 to 3 ``settling_time``).
    values : dict, optional
        Deprecated alias of ``params``.
    params : dict, optional
        Parameter values overriding the model's.
    band : float
        Settling band, as a fraction of the final value.

    Raises
    ------
    AnalysisError
        When no gain of the grid meets the targets (the message gives the
        best settling time reached).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("mass"); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    >>> s.damper("b", "v", value=1.0)
    >>> d = design_pi(s.state_model(), output="U_m", source="F", settling_time=0.5, overshoot=5)
    >>> d.settling_time <= 0.5 and d.overshoot <= 5
    True
    """
    expect(model, StateModel, design_pi, "model")
    params = params_alias("design_pi", params, values)
    check_kwargs(design_pi, kwargs)
    if settling_time <= 0 or overshoot < 0:
        raise AnalysisError("design_pi: settling_time must be > 0 and overshoot >= 0")
    g0 = an.steady_state_gain(model.with_outputs([output]) if output not in
                              [str(o) for o in model.outputs] else model,
                              inputs=[source], outputs=[output], params=params)[0, 0]
    if g0 == 0:
        raise AnalysisError(f"the steady-state gain from {source} to {output} is zero")
    k0 = 1.0 / abs(g0) * np.sign(g0)
    kp = k0 * np.logspace(-1, 3, 41) if kp is None else np.asarray(kp, float)
    ki = k0 * (4.0 / settling_time) * np.logspace(-2, 3, 41) if ki is None else \
        np.asarray(ki, float)
    t = np.linspace(0, 3 * settling_time, 601) if t is None else np.asarray(t, float)
    cl, vals = _closed(model, output, source, "pi", params)
    ref = f"{source}_ref"
    r = studies.sweep(cl, {f"{source}_Kp": kp, f"{source}_Ki": ki},
                      ["spectral_abscissa", "final_value", "overshoot", "settling_time"],
                      params=vals, input=ref, t=t, progress=False)
    fv = r["final_value"][:, 0]
    ok = (r["spectral_abscissa"] < 0) & (np.abs(fv - 1.0) < band / 2) & \
        (r["settling_time"][:, 0] <= settling_time) & (r["overshoot"][:, 0] <= overshoot)
    P, I = r.parameters[f"{source}_Kp"], r.parameters[f"{source}_Ki"]
    if not ok.any():
        stable = r["spectral_abscissa"] < 0
        best = np.min(r["settling_time"][stable, 0]) if stable.any() else np.inf
        raise AnalysisError(
            f"no PI gains of the grid (Kp {kp.min():.3g}..{kp.max():.3g}, Ki {ki.min():.3g}.."
            f"{ki.max():.3g}) meet settling time {settling_time} s and overshoot {overshoot} %; "
            f"the fastest stable settling reached is {best:.3g} s; widen the grids or relax the "
            "targets")
    idx = np.nonzero(ok)[0]
    i = idx[np.lexsort((np.abs(I[idx]), np.abs(P[idx])))[0]]
    gains = {f"{source}_Kp": float(P[i]), f"{source}_Ki": float(I[i])}
    allv = dict(vals)
    allv.update(gains)
    final = with_values(cl, allv)
    resp = an.step_response(final, ref, output, t=t)
    info = an.step_info(resp.t, resp.y[:, 0], settling=band)
    if not (info["settling_time"] <= settling_time + 1e-12 and info["overshoot"] <= overshoot + 1e-9):
        raise AnalysisError("design_pi: the verifying step response misses the targets "
                            f"({info}); refine the time grid t=")
    return PIDesign(gains[f"{source}_Kp"], gains[f"{source}_Ki"], info["settling_time"],
                    info["overshoot"], an.eigenvalues(final), final, resp, int(ok.sum()))


@checked_arguments
def with_values(model, values):
    """A copy of ``model`` with parameter ``values`` (name -> float) set.

    Parameters
    ----------
    model : StateModel
        The model to copy.
    values : dict
        Parameter name to its new stored value.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> with_values(s.state_model(), {"R": 3.0}).values["R"]
    3.0
    """
    expect(model, StateModel, with_values, "model")
    an.parameter_values(model, values)
    d = dict(model.values)
    d.update({str(k): float(v) for k, v in values.items()})
    return replace(model, values=MappingProxyType(d))


@dataclass(frozen=True)
class InputAuthority:
    """What a set of inputs can do to a set of outputs in steady state.

    Attributes
    ----------
    inputs, outputs : tuple of str
    gain : ndarray (ny, nu)
        Steady-state gain matrix ``G(0)``.
    rank : int
        Of the (row-scaled) gain matrix: the number of outputs the inputs
        can set independently.
    singular_values : ndarray
        Of the gain matrix with each row scaled by its largest entry.
    controllable : bool
        All modes reachable from these inputs.
    """

    inputs: tuple
    outputs: tuple
    gain: np.ndarray
    rank: int
    singular_values: np.ndarray
    controllable: bool


@checked_arguments
def input_authority(model, inputs, outputs, *, params=None, tol=1e-9, values=None):
    """Steady-state gain matrix, its rank and controllability for a choice
    of control inputs.

    Parameters
    ----------
    model : StateModel (linear)
        The model.
    inputs : list of str
        The inputs to choose.
    outputs : list of str
        The outputs they should move.
    params : dict, optional
        Parameter values overriding the model's.
    tol : float
        Relative tolerance of the rank decisions.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> input_authority(s.state_model(), ["Vs"], ["V_C"]).rank
    1
    """
    expect(model, StateModel, input_authority, "model")
    params = params_alias("input_authority", params, values)
    m = model.with_outputs(list(outputs))
    G = an.steady_state_gain(m, inputs=list(inputs), params=params)
    scale = np.max(np.abs(G), axis=1, keepdims=True)
    Gs = G / np.where(scale > 0, scale, 1.0)
    sv = np.linalg.svd(Gs, compute_uv=False)
    rank = int(np.sum(sv > tol * max(sv.max(initial=0), 1e-300)))
    c = an.controllability(m, list(inputs), params=params)
    return InputAuthority(tuple(map(str, inputs)), tuple(map(str, outputs)), G, rank, sv,
                          c.controllable)


@checked_arguments
def steady_state_inputs(model, targets, inputs, *, params=None, fixed=None, report=(), values=None):
    """The constant levels of ``inputs`` that bring ``targets`` (output
    name -> value) to steady state, the other inputs held at ``fixed`` (or
    their default values).  Least squares when the targets cannot all be
    met: ``residual`` says by how much they are missed.  ``report`` names
    further outputs whose steady-state values are returned too.

    Parameters
    ----------
    model : StateModel (linear)
        The model.
    targets : dict
        Output name to its steady-state target.
    inputs : list of str
        The inputs to solve for.
    params : dict, optional
        Parameter values overriding the model's.
    fixed : dict, optional
        Levels of the other inputs (default: their default values).
    report : sequence of str
        Further outputs whose steady-state values are returned.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    dict
        ``{"inputs": {name: level}, "outputs": {name: reached}, "residual": {name: miss}}``

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> steady_state_inputs(s.state_model(), {"V_C": 3.0}, ["Vs"])["inputs"]
    {'Vs': 3.0}
    """
    expect(model, StateModel, steady_state_inputs, "model")
    params = params_alias("steady_state_inputs", params, values)
    outs = list(targets)
    extra = [str(o) for o in report if str(o) not in outs]
    m = model.with_outputs(outs + extra)
    free = [str(u) for u in inputs]
    names = [u.name for u in m.inputs]
    for u in free:
        an.name_index(names, u, "input", repr(model.name))
    others = [u for u in names if u not in free]
    fixed = dict(fixed or {})
    bad = sorted(set(fixed) - set(others))
    if bad:
        raise AnalysisError(f"fixed=: {', '.join(bad)} are not inputs held fixed here")
    u_fix = []
    for u in others:
        v = fixed.get(u, m.input_values.get(u))
        e = None if v is None else as_expr(v, f"fixed={{{u!r}: ...}}: input {u!r}")
        if e is None or e.free_symbols:
            raise AnalysisError(f"input {u!r} has no constant value; give it in fixed=")
        u_fix.append(_level(e, f"fixed={{{u!r}: ...}}: input {u!r}"))
    Gall = an.steady_state_gain(m, params=params)
    G, Ge = Gall[:len(outs)], Gall[len(outs):]
    Gf = G[:, [names.index(u) for u in free]]
    Go = G[:, [names.index(u) for u in others]]
    goal = {o: _level(as_expr(targets[o], f"targets={{{o!r}: ...}}: output {o!r}"),
                      f"targets={{{o!r}: ...}}: output {o!r}") for o in outs}
    y = np.array([goal[o] for o in outs]) - (Go @ np.array(u_fix) if others else 0.0)
    u, *_ = np.linalg.lstsq(Gf, y, rcond=None)
    reached = Gf @ u + (Go @ np.array(u_fix) if others else 0.0)
    ufull = np.zeros(len(names))
    ufull[[names.index(k) for k in free]] = u
    if others:
        ufull[[names.index(k) for k in others]] = u_fix
    rep = Ge @ ufull if extra else []
    return {"inputs": {k: float(v) for k, v in zip(free, u)},
            "outputs": {o: float(v) for o, v in zip(outs + extra, list(reached) + list(rep))},
            "residual": {o: float(v - goal[o]) for o, v in zip(outs, reached)}}


def _level(e, field):
    """The float of the constant expression ``e``, or an AnalysisError naming ``field``."""
    try:
        v = float(e)
    except (TypeError, ValueError):
        raise AnalysisError(f"{field}: {e} is not a real number") from None
    if not np.isfinite(v):
        raise AnalysisError(f"{field}: {e} is not finite")
    return v
