"""P, PI and PID controllers closing a loop around a state model.

A controller measures a named output ``y`` (any branch variable or
expression of them, e.g. ``"U_m_ac"``), compares it with a setpoint ``r``
(a number or an expression of ``t``; it becomes the new input
``<source>_ref``) and drives a named source input ``u`` (e.g. ``"Vs"``):

``e = r - y``,
``u_raw = Kp*e + Ki*z + Kd*(e - w)/Tf``,
``u = Min(Max(u_raw, u_min), u_max)`` when limits are given,

with the integrator state ``z' = e`` (PI, PID; with back-calculation
anti-windup ``z' = e + (u - u_raw)/(Ki*Tt)`` when ``Tt`` is given) and the
derivative filter state ``w' = (e - w)/Tf`` (PID).  The closed loop is again
a :class:`~lineargraph.StateModel`: the source input is replaced by the
control law, the gains and limits are parameters (``<source>_Kp``,
``<source>_Ki``, ``<source>_Kd``, ``<source>_Tf``, ``<source>_Tt``,
``<source>_min``, ``<source>_max``), the new states are ``z_<source>`` and
``w_<source>``, and the control signal and error are observed variables
``<source>`` and ``e_<source>``, so the equations print like any model's.

Given a :class:`~lineargraph.System` with friction elements, the functions
return a :class:`ControlledSystem`, which :func:`lineargraph.sim.driver.simulate`
runs as a hybrid system with the same controller in every stick/slip mode.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("mass"); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
>>> s.damper("b", "v", value=1.0)
>>> cl = lg.controllers.pi(s.state_model(), output="U_m", source="F", setpoint=2.0, Kp=5.0, Ki=10.0)
>>> cl.states
(U_m, z_F)
>>> cl.rhs[1]
F_ref - U_m
>>> r = lg.simulate(cl, 10.0)
>>> round(float(r["U_m"][-1]), 4)
2.0
"""

from dataclasses import dataclass, fields
from types import MappingProxyType
import math
import numbers

import sympy as sp

from .._api import expect, check_kwargs, checked_arguments
from ..exceptions import ModelError, ParameterError
from ..core.parsing import to_expr
from ..core.reduction import StateModel
from ..core.system import System
from ..core.classification import t as T_SYMBOL

__all__ = ["Controller", "ControlledSystem", "p", "pi", "pid", "close_loop"]


def _num(what, v, allow_none=True):
    if v is None and allow_none:
        return None
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
        raise ParameterError(f"controller: {what} must be a finite number, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class Controller:
    """A P/PI/PID controller (see the module docstring for the law)."""

    output: str
    source: str
    setpoint: object
    Kp: float
    Ki: float | None = None
    Kd: float | None = None
    Tf: float | None = None
    limits: tuple | None = None
    Tt: float | None = None

    def __post_init__(self):
        _num("Kp", self.Kp, allow_none=False)
        _num("Ki", self.Ki)
        _num("Kd", self.Kd)
        if self.Kd and (self.Tf is None or _num("Tf", self.Tf) <= 0):
            raise ParameterError("controller: a derivative gain Kd needs a filter time constant "
                                 "Tf > 0 (s)")
        if self.Tt is not None and (_num("Tt", self.Tt) <= 0 or not self.Ki):
            raise ParameterError("controller: anti-windup Tt must be positive and needs Ki")
        if self.limits is not None:
            if len(self.limits) != 2:
                raise ParameterError("controller: limits must be (u_min, u_max)")
            lo, hi = (_num("u_min", self.limits[0]), _num("u_max", self.limits[1]))
            if lo is not None and hi is not None and lo >= hi:
                raise ParameterError(f"controller: limits ({lo}, {hi}) must satisfy u_min < u_max")

    def close(self, model):
        """The closed-loop StateModel of ``model`` with this controller."""
        if not isinstance(model, StateModel):
            raise ModelError(f"controller: expected a StateModel, got {type(model).__name__}")
        src = sp.Symbol(self.source)
        if src not in model.inputs:
            raise ModelError(
                f"controller: {self.source!r} is not an input of model {model.name!r}; its inputs "
                "are " + (", ".join(map(str, model.inputs)) or "none"))
        try:
            y = model.express(self.output)
        except Exception as exc:
            raise ModelError(f"controller: output {self.output!r} is not in model "
                             f"{model.name!r} ({exc})") from None
        if src in y.free_symbols:
            raise ModelError(f"controller: output {self.output!r} depends directly on the "
                             f"controlled input {self.source} (algebraic loop)")
        n = self.source
        ref = sp.Symbol(f"{n}_ref")
        Kp = sp.Symbol(f"{n}_Kp")
        e = ref - y
        raw = Kp * e
        states = list(model.states)
        new_rhs = []
        values = dict(model.values)
        values[f"{n}_Kp"] = float(self.Kp)
        z = w = None
        if self.Ki:
            z = sp.Symbol(f"z_{n}")
            raw += sp.Symbol(f"{n}_Ki") * z
            values[f"{n}_Ki"] = float(self.Ki)
        if self.Kd:
            w = sp.Symbol(f"w_{n}")
            Tf = sp.Symbol(f"{n}_Tf")
            raw += sp.Symbol(f"{n}_Kd") * (e - w) / Tf
            values[f"{n}_Kd"] = float(self.Kd)
            values[f"{n}_Tf"] = float(self.Tf)
        u = raw
        if self.limits is not None:
            lo, hi = self.limits
            if lo is not None:
                u = sp.Max(u, sp.Symbol(f"{n}_min"))
                values[f"{n}_min"] = float(lo)
            if hi is not None:
                u = sp.Min(u, sp.Symbol(f"{n}_max"))
                values[f"{n}_max"] = float(hi)
        if z is not None:
            dz = e
            if self.Tt is not None:
                dz = e + (u - raw) / (sp.Symbol(f"{n}_Ki") * sp.Symbol(f"{n}_Tt"))
                values[f"{n}_Tt"] = float(self.Tt)
            states.append(z)
            new_rhs.append(dz)
        if w is not None:
            states.append(w)
            new_rhs.append((e - w) / sp.Symbol(f"{n}_Tf"))
        sub = {src: u}
        rhs = tuple(f.xreplace(sub) for f in model.rhs) + tuple(new_rhs)
        observed = {k: v.xreplace(sub) for k, v in model.observed.items()}
        observed[src] = u
        observed[sp.Symbol(f"e_{n}")] = e
        inputs = tuple(i for i in model.inputs if i != src) + (ref,)
        input_values = {k: v for k, v in model.input_values.items() if k != n}
        sp_ = self.setpoint
        if isinstance(sp_, str):
            sp_ = to_expr(sp_, "setpoint")
        if isinstance(sp_, sp.Basic):
            if sp_.free_symbols - {T_SYMBOL}:
                raise ParameterError(f"controller: setpoint {sp_} may only use t")
            input_values[f"{n}_ref"] = float(sp_) if sp_.is_number else sp_
        elif callable(sp_):
            input_values[f"{n}_ref"] = sp_
        else:
            input_values[f"{n}_ref"] = _num("setpoint", sp_, allow_none=False)
        params = set(model.parameters)
        for ex in rhs:
            params |= ex.free_symbols
        params -= set(states) | set(inputs) | {T_SYMBOL}
        d = {f.name: getattr(model, f.name) for f in fields(StateModel)}
        d.update(name=f"{model.name} + {self.kind} control of {self.output} by {n}",
                 states=tuple(states),
                 state_branches=tuple(model.state_branches) + tuple(
                     f"controller {n}" for _ in new_rhs),
                 inputs=inputs, parameters=tuple(sorted(params, key=lambda s: s.name)), rhs=rhs,
                 output_exprs=tuple(g.xreplace(sub) for g in model.output_exprs),
                 observed=MappingProxyType(observed), values=type(model.values)(values),
                 input_values=type(model.input_values)(input_values))
        return StateModel(**d)

    @property
    def kind(self):
        return "PID" if self.Kd else ("PI" if self.Ki else "P")


@dataclass(frozen=True)
class ControlledSystem:
    """A System (with friction elements) and a controller: simulate() runs
    it as a hybrid system, closing the loop in every stick/slip mode."""

    system: object
    controller: Controller

    def transform(self, model):
        return self.controller.close(model)

    def state_model(self):
        """The closed loop of the plain (all-sliding) model."""
        return self.controller.close(self.system.state_model())

    @property
    def name(self):
        return self.system.name


@checked_arguments
def close_loop(model, controller):
    """Close ``controller`` around ``model`` (StateModel -> StateModel;
    System -> ControlledSystem).  The output is checked at once.

    Parameters
    ----------
    model : StateModel
        The plant.
    controller : Controller
        The controller (output, source, setpoint, gains, limits).
    """
    expect(model, (System, StateModel), close_loop, "model")
    if isinstance(model, System):
        controller.close(model.state_model())  # checks output and source names
        return ControlledSystem(model, controller)
    return controller.close(model)


def p(model, *, output, source, setpoint, Kp, limits=None, **kwargs):
    """Proportional control: ``u = Kp*(r - y)`` (optionally saturated).

    Parameters
    ----------
    model : StateModel
        The plant.
    output : str
        The measured output (a state, output or branch variable of ``model``).
    source : str
        The source the controller drives (an input of ``model``).
    setpoint : float, str or sympy expression
        The reference ``r`` (a number or an expression of ``t``).
    Kp : float
        Proportional gain.
    limits : (float, float), optional
        Actuator saturation ``(u_min, u_max)``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    >>> s.damper("b", "v", value=1.0)
    >>> lg.controllers.p(s.state_model(), output="U_m", source="F", setpoint=1.0, Kp=9.0).rhs
    (F_Kp*(F_ref - U_m)/m - U_m*b/m,)
    """
    check_kwargs(p, kwargs)
    return close_loop(model, Controller(output, source, setpoint, Kp, limits=limits))


def pi(model, *, output, source, setpoint, Kp, Ki, limits=None, Tt=None, **kwargs):
    """Proportional-integral control (integrator state ``z_<source>``); with
    ``limits`` the actuator saturates, with ``Tt`` back-calculation
    anti-windup is added.  See :func:`p`.

    Parameters
    ----------
    model, output, source, setpoint, Kp, limits
        As for :func:`p`.
    Ki : float
        Integral gain.
    Tt : float, optional
        Time constant of the back-calculation anti-windup (needs ``limits``).
    """
    check_kwargs(pi, kwargs)
    return close_loop(model, Controller(output, source, setpoint, Kp, Ki=Ki, limits=limits, Tt=Tt))


def pid(model, *, output, source, setpoint, Kp, Ki, Kd, Tf, limits=None, Tt=None, **kwargs):
    """PID control with a first-order filtered derivative (time constant
    ``Tf``, state ``w_<source>``).  See :func:`p`.

    Parameters
    ----------
    model, output, source, setpoint, Kp, Ki, limits, Tt
        As for :func:`pi`.
    Kd : float
        Derivative gain.
    Tf : float
        Time constant of the derivative filter.
    """
    check_kwargs(pid, kwargs)
    return close_loop(model, Controller(output, source, setpoint, Kp, Ki=Ki, Kd=Kd, Tf=Tf,
                                        limits=limits, Tt=Tt))

