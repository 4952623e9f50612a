"""One plain description of a model for every exporter: states, inputs,
outputs and parameters with values, SI units and descriptions, and every
stick/slip mode with its right-hand side and event indicators.

:func:`describe` reads a :class:`~lineargraph.System` (with or without
friction elements), a controlled system (:mod:`lineargraph.controllers`)
or a :class:`~lineargraph.StateModel` and returns a
:class:`ModelDescription`.  It derives nothing new: the modes are those of
:class:`lineargraph.sim.friction.HybridModel`, the ones
:func:`lineargraph.simulate` switches between, so an exported model and
lineargraph's own simulation integrate the same equations.

One state vector for every mode
-------------------------------
A tool importing the model (an FMI importer, MATLAB's ``ode15s``) keeps one
state vector of fixed size.  The description's states are those of the
all-sliding mode (the base model).  In a mode where friction elements stick,
some of them are not states of that mode (the velocity of a stuck mass is
set by the stuck element): such a *held* state ``x_h`` has in that mode the
value ``g(x)`` of the mode's observed expression (:attr:`Mode.held`), to be
set on entering the mode, and the derivative ``dg/dx * f(x) + dg/dt``
(:attr:`Mode.derivatives`), so that it stays equal to ``g`` while the mode
lasts.  A held state whose value depends on an input is refused (its
derivative would need the input's derivative).

Events and the mode logic
-------------------------
The mode is the set of stuck elements and the sliding direction
``d = +1 | -1`` of each sliding one (the parameter ``<name>_dir`` of the
expressions).  In a mode, :meth:`ModelDescription.events` lists the event
indicators:

* a sliding element ``n`` stops when its velocity (:attr:`Mode.velocity`)
  crosses zero going against ``d`` (``direction = -d``);
* a stuck element ``n`` breaks away when its constraint force
  (:attr:`Mode.force`) minus its static limit ``n_static`` crosses zero
  upwards (then ``d = +1``), or the force plus the limit crosses zero
  downwards (``d = -1``).

At an event the new mode is *settled* as :func:`lineargraph.simulate` does
(:meth:`ModelDescription.settle` is that logic on numbers): the element
that stopped is stuck (its held states set to their values in the new
mode); then, repeatedly, the first stuck element (by name) whose constraint
force in the candidate mode has ``|F| >= F_static`` is released, sliding in
the direction of ``F``, until no stuck element breaks away.  At the start,
an element whose velocity is exactly zero is stuck and the same settling
runs.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph.export.hybrid import describe
>>> s = lg.System("block"); s.force_source("F", "v", value=1.0)
>>> s.mass("m", "v", value=2.0); s.spring("k", "v", value=8.0)
>>> lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0)
>>> d = describe(s)
>>> [x.name for x in d.states], [u.name for u in d.inputs]
(['U_m', 'F_k'], ['F'])
>>> [(p.name, p.value) for p in d.parameters]
[('Ffr', 2.0), ('Ffr_static', 3.0), ('k', 8.0), ('m', 2.0)]
>>> sorted(map(sorted, d.modes))
[[], ['Ffr']]
>>> d.mode().derivatives
(F/m - F_k/m - Ffr*Ffr_dir/m, U_m*k)
>>> d.mode({"Ffr"}).derivatives
(0, 0)
>>> dict(d.mode({"Ffr"}).held)
{U_m: 0}
"""

from dataclasses import dataclass, field
from itertools import combinations
import math
import numbers
from types import MappingProxyType
from typing import Mapping

import sympy as sp

from .._api import checked_arguments
from ..exceptions import ArgumentError, LineargraphError, ModelError, ParameterError
from ..core.classification import t as T_SYMBOL
from ..core.domains import DOMAINS
from ..core.parameters import resolve_parameters
from ..core.parsing import to_expr
from ..core.quantities import parameter_unit
from ..core.reduction import StateModel
from ..core.system import System
from ..numeric.codegen import jacobian
from ..numeric.lti import LTI
from ..sim import friction
from ..sim.result import signal_unit, unit_of

__all__ = ["Quantity", "FrictionElement", "Mode", "Event", "ModelDescription", "describe",
           "MAX_FRICTION_ELEMENTS"]

#: more hybrid friction elements than this (2**n modes) are refused
MAX_FRICTION_ELEMENTS = 6


@dataclass(frozen=True)
class Quantity:
    """A named scalar of an exported model.

    Attributes
    ----------
    name : str
        The name (as lineargraph prints it: ``i_L``, ``U_m_ge``, ``R``).
    symbol : sympy.Symbol
        Its symbol in the expressions.
    unit : str
        SI unit (``"m/s"``, ``"(V)/(rad/s)"``), ``""`` when not known or
        dimensionless.
    description : str
        What it is, in words (``"current of inductor 'L'"``).
    value : float or None
        A parameter's value, a state's start value, an input's constant
        value; None for an input whose default signal is a function of
        time (:attr:`signal`) and for an output.
    signal : sympy.Expr or None
        An input's default signal when it is an expression of ``t`` (and of
        parameters), else None.
    """

    name: str
    symbol: sp.Symbol
    unit: str
    description: str
    value: float | None = None
    signal: sp.Expr | None = None


@dataclass(frozen=True)
class FrictionElement:
    """A friction element with exact stick-slip (events).

    Attributes
    ----------
    name : str
        The element.
    static : sympy.Symbol
        The parameter of its static (break-away) limit, ``<name>_static``.
    direction : sympy.Symbol
        The sliding direction's symbol ``<name>_dir`` (+1 or -1) in the
        expressions of the modes where it slides.
    """

    name: str
    static: sp.Symbol
    direction: sp.Symbol


@dataclass(frozen=True)
class Mode:
    """One stick/slip mode, on the description's state vector.

    Attributes
    ----------
    stuck : frozenset of str
        The friction elements stuck in this mode (the others slide).
    derivatives : tuple of sympy.Expr
        ``dx/dt`` of every state of the description, in its order.
    outputs : tuple of sympy.Expr
        The outputs, in the description's order.
    held : dict
        Held state (symbol) -> its value in this mode (an expression of the
        states, parameters and ``t``); empty for the all-sliding mode.
    velocity : dict
        Sliding element -> its sliding velocity.
    force : dict
        Stuck element -> its constraint force.
    """

    stuck: frozenset
    derivatives: tuple
    outputs: tuple
    held: Mapping
    velocity: Mapping
    force: Mapping

    def jacobian(self, states):
        """``d(derivatives)/d(states)``, a sympy Matrix (the derivative almost
        everywhere, :func:`lineargraph.numeric.codegen.jacobian`).

        Parameters
        ----------
        states : sequence of sympy.Symbol
            The states, in the description's order.
        """
        return jacobian(self.derivatives, list(states))


@dataclass(frozen=True)
class Event:
    """An event indicator of a mode.

    Attributes
    ----------
    indicator : sympy.Expr
        The expression whose zero crossing is the event.
    direction : int or sympy.Expr
        ``+1``: crossing upwards, ``-1``: downwards (the mode's directions
        folded in); ``-<name>_dir`` when the events were asked for with the
        direction symbol (:meth:`ModelDescription.events`).
    element : str
        The friction element.
    kind : str
        ``"stop"`` (a sliding element's velocity reaches zero),
        ``"break+"`` or ``"break-"`` (a stuck element breaks away, sliding
        in that direction).
    """

    indicator: sp.Expr
    direction: int
    element: str
    kind: str

    @property
    def guard(self):
        """``-direction * indicator``: positive while the mode holds, and the
        event when it reaches zero (the form of an FMI event indicator or a
        MATLAB events function with a fixed direction).

        >>> Event(sp.Symbol("U"), -1, "Ffr", "stop").guard
        U
        """
        return -self.direction * self.indicator


@dataclass(frozen=True)
class ModelDescription:
    """A model as exporters read it (see the module's documentation).

    Attributes
    ----------
    name : str
        The model's name.
    states, inputs, outputs, parameters : tuple of Quantity
        The variables in their order (parameters by name).
    friction : tuple of FrictionElement
        The friction elements with exact stick-slip; empty for a plain ODE.
    modes : mapping
        ``frozenset`` of stuck elements -> :class:`Mode`, for every subset of
        :attr:`friction`; None for a subset whose stuck model cannot be
        derived (:attr:`unavailable` says why; an exporter stops with that
        message if the mode is entered).
    unavailable : mapping
        Stuck set -> the reason it has no mode.
    """

    name: str
    states: tuple
    inputs: tuple
    outputs: tuple
    parameters: tuple
    friction: tuple
    modes: Mapping
    unavailable: Mapping = field(default_factory=lambda: MappingProxyType({}))

    @property
    def is_hybrid(self) -> bool:
        """True when the model switches between stick/slip modes."""
        return bool(self.friction)

    def mode(self, stuck=frozenset()):
        """The :class:`Mode` with the elements in ``stuck`` stuck.

        Raises
        ------
        ModelError
            When that mode cannot be derived, or ``stuck`` names no friction
            element.
        """
        key = frozenset(stuck)
        if key not in self.modes:
            raise ModelError(f"model {self.name!r}: no mode with {sorted(key)} stuck; the "
                             f"friction elements are {[f.name for f in self.friction]}")
        m = self.modes[key]
        if m is None:
            raise ModelError(self.unavailable[key])
        return m

    def symbol_values(self):
        """Parameter symbol -> value (every parameter has one)."""
        return {p.symbol: p.value for p in self.parameters}

    def events(self, stuck=frozenset(), dirs=None):
        """The event indicators of a mode (see the module's documentation).

        Parameters
        ----------
        stuck : set of str
            The stuck elements.
        dirs : mapping, optional
            Sliding element -> direction (+1 or -1); 1 when not given.  A
            direction may also be the element's direction symbol
            (:attr:`FrictionElement.direction`), for an exporter that writes
            the mode logic with the direction as a variable: the stop
            event's ``direction`` is then that symbol's negative, and its
            :attr:`Event.guard` ``direction_symbol * velocity``.

        Returns
        -------
        list of Event

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System("block"); s.force_source("F", "v", value=1.0)
        >>> s.mass("m", "v", value=2.0)
        >>> lg.friction.attach(s, "Ffr", "v", Fc=0.5, Fs=0.8)
        >>> d = describe(s)
        >>> [(e.kind, e.guard) for e in d.events(dirs={"Ffr": -1})]
        [('stop', -U_m)]
        >>> [(e.kind, e.guard) for e in d.events(dirs={"Ffr": d.friction[0].direction})]
        [('stop', Ffr_dir*U_m)]
        >>> [(e.kind, e.guard) for e in d.events({"Ffr"})]
        [('break+', -F + Ffr_static), ('break-', F + Ffr_static)]
        """
        mode = self.mode(stuck)
        dirs = dict(dirs or {})
        out = []
        for f in self.friction:
            if f.name in mode.stuck:
                F = mode.force[f.name]
                out.append(Event(F - f.static, +1, f.name, "break+"))
                out.append(Event(F + f.static, -1, f.name, "break-"))
            else:
                d = dirs.get(f.name, 1)
                d = -d if d == f.direction else -int(d)
                out.append(Event(mode.velocity[f.name], d, f.name, "stop"))
        return out

    # ------------------------------------------------ the mode logic, on numbers
    def _numbers(self, exprs, t, x, u):
        subs = self.symbol_values()
        subs.update({s.symbol: float(v) for s, v in zip(self.states, x)})
        subs.update({i.symbol: float(v) for i, v in zip(self.inputs, u)})
        subs[T_SYMBOL] = float(t)
        return [float(sp.sympify(e).xreplace(subs)) for e in exprs]

    def settle(self, t, x, u, stuck, dirs):
        """The consistent mode at a switching instant, on numbers: the
        reference of the logic every exporter writes in its language.

        Parameters
        ----------
        t : float
            Time.
        x : sequence of float
            The states (description order) just before the switch.
        u : sequence of float
            The inputs.
        stuck : set of str
            The candidate stuck set (the element that stopped included).
        dirs : mapping
            Direction of every element that slides.

        Returns
        -------
        stuck : frozenset
        dirs : dict
        x : list of float
            The states with the held ones set to their values in that mode.
        """
        stuck, dirs = set(stuck), dict(dirs)
        for _ in range(2 * len(self.friction) + 2):
            mode = self.mode(stuck)
            held = list(mode.held.items())
            xs = list(map(float, x))
            if held:
                vals = self._numbers([e for _, e in held], t, xs, u)
                idx = {s.symbol: i for i, s in enumerate(self.states)}
                for (s, _), v in zip(held, vals):
                    xs[idx[s]] = v
            released = False
            limits = self.symbol_values()
            for f in sorted(self.friction, key=lambda f: f.name):
                if f.name not in stuck:
                    continue
                F, = self._numbers([mode.force[f.name]], t, xs, u)
                if abs(F) >= limits[f.static]:
                    stuck.discard(f.name)
                    dirs[f.name] = 1.0 if F > 0 else -1.0
                    released = True
                    break
            if not released:
                for n in stuck:
                    dirs.pop(n, None)
                return frozenset(stuck), dirs, xs
        raise ModelError(f"model {self.name!r}: no consistent stick/slip mode at t={t:.6g} s")


# ------------------------------------------------------------------ reading
def _real(name, v, what):
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise ParameterError(f"{what} {name!r}: {v!r} is not a real number")
    v = float(v)
    if not math.isfinite(v):
        raise ParameterError(f"{what} {name!r}: {v!r} is not finite")
    return v


def source_of(obj, where="describe"):
    """(system or None, StateModel or None, transform) of what the
    exports take; ``where`` names the function in the error."""
    transform = getattr(obj, "transform", None)
    if transform is not None and isinstance(getattr(obj, "system", None), System):
        return obj.system, None, transform
    if isinstance(obj, System):
        return obj, None, None
    if isinstance(obj, LTI):
        return None, obj.to_state_model(), None
    if isinstance(obj, StateModel):
        return None, obj, None
    raise ArgumentError(f"{where}(): needs a System, a controlled system or a StateModel, got "
                        f"{type(obj).__name__}")


def _state_description(system, s, branch):
    if branch and system is not None and branch in system.branches:
        d = system.branch(branch)[2]
        el = d.get("element", branch)
        kind = system.elements[el].kind.name.replace("_", " ") if el in system.elements else "element"
        what = "across variable" if str(s).startswith(("V_", "U_", "Omega_", "P_", "Theta_")) \
            else "through variable"
        return f"{what} of {kind} {el!r}"
    name = str(s)
    if name.startswith("z_"):
        return f"integral of the control error of {name[2:]!r}"
    if name.startswith("w_"):
        return f"derivative-filter state of the controller of {name[2:]!r}"
    return "state"


def _parameter_description(system, name, specs=()):
    if name in specs:
        return f"Coulomb (sliding) friction level of friction element {name!r}"
    if system is not None:
        el = system.owner_of(name)
        if el is not None:
            e = system.elements[el]
            return f"parameter of {e.kind.name.replace('_', ' ')} {el!r}"
    for suffix, what in (("_static", "static (break-away) friction limit"),
                         ("_viscous", "viscous friction coefficient"),
                         ("_vs", "Stribeck velocity"), ("_eps", "smoothing velocity")):
        if name.endswith(suffix):
            return f"{what} of friction element {name[:-len(suffix)]!r}"
    for suffix, what in (("_Kp", "proportional gain"), ("_Ki", "integral gain"),
                         ("_Kd", "derivative gain"), ("_Tf", "derivative filter time"),
                         ("_Tt", "anti-windup time"), ("_min", "lower limit"),
                         ("_max", "upper limit")):
        if name.endswith(suffix):
            return f"{what} of the controller of {name[:-len(suffix)]!r}"
    return "parameter"


def _friction_unit(system, name, spec_name, suffix):
    d = system.branch(spec_name)[2]["domain"]
    force, vel = ("N", "m/s") if d == "translational" else ("N*m", "rad/s")
    return {"": force, "_static": force, "_viscous": f"({force})/({vel})", "_vs": vel,
            "_eps": vel}[suffix]


def _parameter_unit(system, name, specs):
    if system is None:
        return ""
    for n in specs:
        for suffix in ("", "_static", "_viscous", "_vs", "_eps"):
            if name == n + suffix:
                return _friction_unit(system, name, n, suffix)
    el = system.owner_of(name)
    if el is None:
        return ""
    e = system.elements[el]
    if e.param is not None and e.param.free_symbols == {sp.Symbol(name)}:
        return parameter_unit(system, el) or ""
    return ""


def _input_default(name, v, where):
    if v is None:
        raise ModelError(f"{where}: input {name!r} has no value; give it with inputs=")
    if isinstance(v, str):
        v = to_expr(v, f"input {name!r}")
    if isinstance(v, sp.Basic):
        if v.is_number:
            return _real(name, complex(v).real if v.is_real else v, "input"), None
        return None, v
    if callable(v):
        raise ModelError(f"{where}: input {name!r} is a Python function; an exported model "
                         "needs a number or an expression of t")
    return _real(name, v, "input"), None


def _held_derivative(where, s, g, mstates, mrhs, inputs):
    """d/dt of a held state's value ``g`` along the mode (chain rule)."""
    bad = g.free_symbols & set(inputs)
    if bad:
        raise ModelError(
            f"{where}: state {s} is held at {g} in this mode, which depends on the input(s) "
            f"{', '.join(sorted(map(str, bad)))}: an exported model cannot follow it (it would "
            "need the inputs' derivatives)")
    dg = sum((sp.diff(g, x) * f for x, f in zip(mstates, mrhs)), sp.Integer(0))
    return dg + sp.diff(g, T_SYMBOL)


@checked_arguments
def describe(model, *, params=None, inputs=None, outputs=None, x0=None):
    """The plain description every exporter reads.

    Parameters
    ----------
    model : System, controlled system or StateModel
        What to export (a model file's ``load_simulation`` result, say).
    params : dict, optional
        Parameter values overriding the model's (checked as ``simulate``
        checks them); every parameter must have a value.
    inputs : dict, optional
        Input name -> a number or an expression of ``t`` (a string or
        sympy), overriding the sources' own values.
    outputs : list of str, optional
        Output expressions (branch variables and expressions of them, as in
        ``simulate``); the model's own outputs when not given.
    x0 : dict or sequence, optional
        Start values of the states (0 when not given).

    Returns
    -------
    ModelDescription

    Raises
    ------
    ParameterError
        A parameter without a value, an unknown name in ``params``.
    ModelError
        A Python function as an input, a mode whose held state depends on an
        input, more than :data:`MAX_FRICTION_ELEMENTS` friction elements.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    >>> s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    >>> d = describe(s, outputs=["i_R"])
    >>> d.states[0].name, d.states[0].unit, d.states[0].description
    ('V_C', 'V', "across variable of capacitor 'C'")
    >>> d.mode().derivatives, d.mode().outputs
    ((-V_C/(C*R) + Vs/(C*R),), ((-V_C + Vs)/R,))
    >>> [(p.name, p.unit, p.value) for p in d.parameters]
    [('C', 'F', 1e-06), ('R', 'ohm', 1000.0)]
    """
    system, sm, transform = source_of(model)
    specs = friction.elements(system) if system is not None else {}
    hybrid = None
    if specs:
        hybrid = friction.HybridModel(system, transform=transform, outputs=outputs)
        names = list(hybrid.hybrid)
        if len(names) > MAX_FRICTION_ELEMENTS:
            raise ModelError(f"model {system.name!r}: {len(names)} friction elements with "
                             f"exact stick-slip ({2 ** len(names)} modes); an export takes at "
                             f"most {MAX_FRICTION_ELEMENTS} (use smooth= on some)")
        base = hybrid.mode(frozenset()).model
    else:
        names = []
        if sm is None:
            sm = system.state_model()
            if transform is not None:
                sm = transform(sm)
        base = sm.with_outputs(outputs) if outputs else sm
    where = f"model {base.name!r}"

    # the modes (all subsets of the hybrid friction elements)
    raw_modes, unavailable = {}, {}
    if hybrid is None:
        raw_modes[frozenset()] = (base, {}, {})
    else:
        for k in range(len(names) + 1):
            for sub in combinations(sorted(names), k):
                key = frozenset(sub)
                try:
                    m = hybrid.mode(key)
                except ModelError as exc:
                    unavailable[key] = f"{where}: {exc}"
                    continue
                raw_modes[key] = (m.model, dict(m.velocity), dict(m.force))

    states = tuple(base.states)
    input_syms = tuple(base.inputs)
    dir_syms = {sp.Symbol(f"{n}_dir") for n in names}

    modes = {}
    for key, (m, vel, force) in raw_modes.items():
        missing = [s for s in m.states if s not in states]
        if missing:
            raise ModelError(f"{where}: the mode with {sorted(key)} stuck has the state(s) "
                             f"{', '.join(map(str, missing))}, which the sliding model has "
                             "not; this model cannot be exported with one state vector")
        rhs = dict(zip(m.states, m.rhs))
        held = {}
        ders = []
        for s in states:
            if s in rhs:
                ders.append(rhs[s])
                continue
            if s not in m.observed:
                raise ModelError(f"{where}: state {s} has no value in the mode with "
                                 f"{sorted(key)} stuck")
            g = m.observed[s]
            held[s] = g
            ders.append(_held_derivative(f"{where}, mode with {sorted(key)} stuck", s, g,
                                         m.states, m.rhs, input_syms))
        modes[key] = Mode(key, tuple(ders), tuple(m.output_exprs), MappingProxyType(held),
                          MappingProxyType(vel), MappingProxyType(force))

    # parameters: every free symbol of every mode's expressions but states, inputs, t, dirs
    used = set()
    for mode in modes.values():
        for e in (*mode.derivatives, *mode.outputs, *mode.held.values(), *mode.velocity.values(),
                  *mode.force.values()):
            used |= sp.sympify(e).free_symbols
    static = {sp.Symbol(f"{n}_static") for n in names}
    used |= static
    defaults = dict(base.values)
    if hybrid is not None:
        defaults.update(hybrid.parameter_values())
    for m, _, _ in raw_modes.values():
        defaults.update({k: v for k, v in m.values.items() if k not in defaults})

    # inputs and their default signals (their parameters are parameters too)
    inputs = dict(inputs or {})
    unknown = sorted(set(inputs) - {str(u) for u in input_syms})
    if unknown:
        raise ModelError(f"{where}: unknown input(s) {', '.join(map(repr, unknown))}; its inputs "
                         f"are {', '.join(map(str, input_syms)) or 'none'}")
    params = dict(params or {})
    for k in [k for k in params if k in {str(u) for u in input_syms}]:
        inputs[k] = params.pop(k)
    in_defaults = {}
    for u in input_syms:
        v = inputs.get(str(u), base.input_values.get(str(u)))
        in_defaults[u] = _input_default(str(u), v, where)
        if in_defaults[u][1] is not None:
            used |= in_defaults[u][1].free_symbols - {T_SYMBOL}

    used -= set(states) | set(input_syms) | {T_SYMBOL} | dir_syms
    derivs = {s for s in used if s.name.endswith("/dt")}
    if derivs:
        raise ModelError(f"{where}: the equations use the input derivative(s) "
                         f"{', '.join(sorted(map(str, derivs)))} (dependent storage driven by a "
                         "source); an exported model cannot take input derivatives")
    pnames = sorted(s.name for s in used)
    values = resolve_parameters(pnames, defaults, params, where=where, rules=base.rules)
    if hybrid is not None:  # Fs >= Fc with the values given (Fs follows Fc if undeclared)
        for n, (_, fs) in friction.limits(system, params).items():
            if f"{n}_static" in values:
                values[f"{n}_static"] = fs
    # quantities
    branches = dict(zip(base.states, base.state_branches)) if base.state_branches else {}
    x0v = _start_values(x0, states, where)
    qs = tuple(Quantity(str(s), s, signal_unit(base, str(s)), _state_description(
        system, s, branches.get(s)), x0v[i]) for i, s in enumerate(states))
    qu = []
    for u in input_syms:
        c, sig = in_defaults[u]
        unit = unit_of(f"{_input_prefix(system, str(u))}") if system is not None else ""
        desc = _parameter_description(system, str(u)).replace("parameter of", "input of")
        if desc == "parameter":
            desc = "input"
        if str(u).endswith("_ref"):
            desc = f"setpoint of the controller of {str(u)[:-4]!r}"
        qu.append(Quantity(str(u), u, unit, desc, c, sig))
    qy = tuple(Quantity(str(y), sp.Symbol(str(y)), signal_unit(base, str(y)), "output") for y in
               base.outputs)
    qp = tuple(Quantity(n, sp.Symbol(n), _parameter_unit(system, n, specs),
                        _parameter_description(system, n, specs), float(values[n]))
               for n in pnames)
    fr = tuple(FrictionElement(n, sp.Symbol(f"{n}_static"), sp.Symbol(f"{n}_dir"))
               for n in sorted(names))
    return ModelDescription(base.name, qs, tuple(qu), qy, qp, fr, MappingProxyType(modes),
                            MappingProxyType(unavailable))


def _input_prefix(system, name):
    """The across or through variable name of a source (for its unit)."""
    try:
        u, v, d = system.branch(name)
    except LineargraphError:
        return name
    dom = DOMAINS.get(d.get("domain"))
    if dom is None:
        return name
    return dom.across_name(name) if d["etype"] == "SA" else dom.through_name(name)


def _start_values(x0, states, where):
    if x0 is None:
        return [0.0] * len(states)
    names = [str(s) for s in states]
    if hasattr(x0, "items"):
        unknown = sorted(set(map(str, x0)) - set(names))
        if unknown:
            raise ModelError(f"{where}: x0 names unknown state(s) {', '.join(unknown)}; its "
                             f"states are {', '.join(names)}")
        return [_real(n, x0.get(n, 0.0), "start value of state") for n in names]
    vals = list(x0)
    if len(vals) != len(names):
        raise ModelError(f"{where}: x0 has {len(vals)} values for {len(names)} states "
                         f"({', '.join(names)})")
    return [_real(n, v, "start value of state") for n, v in zip(names, vals)]
