"""Simulation of state models, hybrid stick-slip friction included.

:func:`simulate` integrates a :class:`~lineargraph.StateModel` or a
:class:`~lineargraph.System` (whose friction elements, see
:mod:`lineargraph.sim.friction`, make it a hybrid system) with one of
scipy's ODE solvers (:mod:`scipy.integrate`, the classes behind
``solve_ivp``), stepped here so that every simulation is bounded in steps
and in wall time and switches modes at events.

* Right-hand side and Jacobian are generated (:mod:`lineargraph.numeric.codegen`)
  with the parameter values folded in.
* Inputs are numbers, sympy expressions of ``t`` (or strings of them) or
  Python callables ``u(t)``; by default the model's own source values.
* The method is chosen from the stiffness at ``x0`` (:func:`choose_method`:
  the implicit ``Radau`` with the analytic Jacobian when the Jacobian's
  eigenvalues span more than two decades and the fastest is more than a
  thousand times faster than the horizon, otherwise ``RK45``) and judged
  again along the run: at each mode switch (the new mode's Jacobian at the
  switch state, over the time left) and every
  :data:`STIFFNESS_CHECK_STEPS` explicit steps, where steps held by
  stability (step times the largest modulus of a decaying mode above
  :data:`STABILITY_HELD`, with at least :data:`STEPS_LEFT_TO_SWITCH` such
  steps to go) switch the run to ``Radau`` for the rest of it.
  ``method_info`` says which method and why in words, ``method_choices``
  holds the numbers.
* The result gives every state and output by name, every branch variable
  on request (from the model's observed expressions), ``to_dataframe()``
  and ``plot()``.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
>>> r = lg.simulate(s, 5.0, rtol=1e-8, atol=1e-10)
>>> round(float(r["V_C"][-1]), 6), r.status
(0.993262, 'finished')
>>> round(float(r.branch("i_R")[-1]), 6)
0.006738
"""

import math
import numbers
import reprlib
import time

import numpy as np
import sympy as sp
from scipy import integrate, optimize

from ..numeric.codegen import affine_rhs, generate
from ..numeric.lti import LTI
from .._api import check_kwargs, checked_arguments
from ..core.parameters import resolve_parameters
from ..exceptions import (ArgumentError, LineargraphError, ModelError, ParameterError,
                          SimulationError)
from ..core.parsing import to_expr
from ..core.model import StateModel
from ..core.reduction import source_values
from ..core.system import System
from ..core.classification import t as T_SYMBOL, variables
from . import friction
from .linear_modes import affine_law, linear_modes
from .result import SimulationResult, unit_of

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "budget_error",
           "output_grid"]

_METHODS = {"RK45": integrate.RK45, "RK23": integrate.RK23, "DOP853": integrate.DOP853,
            "Radau": integrate.Radau, "BDF": integrate.BDF, "LSODA": integrate.LSODA}
_IMPLICIT = {"Radau", "BDF", "LSODA"}

def _duration(s):
    """A time span in plain units: ``0.3 s``, ``2 ms``, ``80 us``, ``2.5 h``."""
    s = float(s)
    if not math.isfinite(s):
        return "infinite"
    for unit, f in (("h", 3600.0), ("min", 60.0), ("s", 1.0), ("ms", 1e-3), ("us", 1e-6),
                    ("ns", 1e-9)):
        if abs(s) >= f or unit == "ns":
            return f"{s / f:.3g} {unit}"
    return f"{s:.3g} s"  # pragma: no cover


def _stiffness(jac, horizon):
    """The stiffness estimate from a Jacobian over a horizon: a dict of
    ``fastest_rate`` (largest decay rate ``|Re l|``, 1/s), ``slowest_rate``
    (smallest non-zero ``|l|``), ``spread`` (their ratio),
    ``fastest_modulus`` (largest ``|l|`` of a decaying mode, 1/s, which
    bounds an explicit method's stable step), ``horizon`` (s)
    and ``stiff`` (spread above 1e2 and the fastest rate times the horizon
    above 1e3); None without a finite Jacobian."""
    jac = np.asarray(jac, dtype=float)
    if jac.size == 0 or not np.all(np.isfinite(jac)):
        return None
    lam = np.linalg.eigvals(jac)
    # fastest decay against the slowest mode (by magnitude, so that a slow
    # oscillation with a tiny real part still counts as slow)
    fast = float(np.abs(lam.real).max()) if lam.size else 0.0
    mag = np.abs(lam)
    nz = mag[mag > 0]
    slow = float(nz.min()) if nz.size else 0.0
    spread = fast / slow if slow > 0 else (math.inf if fast > 0 else 1.0)
    decaying = mag[lam.real < 0]
    return dict(fastest_rate=fast, slowest_rate=slow, spread=spread,
                fastest_modulus=float(decaying.max()) if decaying.size else 0.0,
                horizon=float(horizon),
                stiff=bool(spread > 1e2 and fast * horizon > 1e3))


def _scales(est):
    """The time scales of a stiffness estimate, in words."""
    fast, slow = est["fastest_rate"], est["slowest_rate"]
    if fast <= 0 and slow <= 0:
        return f"no dynamics that decay or oscillate over a {_duration(est['horizon'])} run"
    lo = _duration(1.0 / fast) if fast > 0 else _duration(1.0 / slow)
    hi = _duration(1.0 / slow) if slow > 0 else "infinite"
    return f"time scales from {lo} to {hi} over a {_duration(est['horizon'])} run"


@checked_arguments
def choose_method(jac, t_end):
    """``(method, info)`` from the eigenvalues of the Jacobian ``jac``
    (an array) at the initial state: ``Radau`` when the model is stiff
    there (the eigenvalues span more than two decades, largest decay rate
    over smallest modulus, and the fastest is more than a thousand times
    faster than the horizon), else ``RK45``; ``info`` says why in words.

    :func:`simulate` judges again along the run (at each mode switch and
    when the explicit method's steps are held by stability), see its
    ``method`` parameter.

    Parameters
    ----------
    jac : array
        The Jacobian at ``x0``.
    t_end : float
        The simulated time span.

    Examples
    --------
    >>> import numpy as np
    >>> choose_method(np.array([[-1e4, 0], [0, -1.0]]), 10.0)
    ('Radau', 'Radau: stiff (time scales from 100 us to 1 s over a 10 s run)')
    >>> choose_method(np.array([[-2.0, 0], [0, -1.0]]), 10.0)
    ('RK45', 'RK45: not stiff (time scales from 500 ms to 1 s over a 10 s run)')
    """
    est = _stiffness(jac, t_end)
    if est is None:
        return "RK45", "RK45: no finite Jacobian at the initial state to judge stiffness by"
    method = "Radau" if est["stiff"] else "RK45"
    return method, f"{method}: {'stiff' if est['stiff'] else 'not stiff'} ({_scales(est)})"


#: the explicit method's steps are checked for stiffness every this many steps
STIFFNESS_CHECK_STEPS = 32
#: a step is held by stability when it times the largest modulus of a decaying mode exceeds this
#: (the stability boundary of RK45 on the negative real axis is about 3.3; steps
#: limited by accuracy on an active mode stay well below 1 at the usual tolerances)
STABILITY_HELD = 1.5
#: switching pays when at least this many steps of that size remain
STEPS_LEFT_TO_SWITCH = 100


# ----------------------------------------------------------------- engine
@checked_arguments
def budget_error(budget, limit, t, steps, name=None):
    """The :class:`SimulationError` of a reached budget of :func:`simulate`.

    Its message names the budget as the caller set it: ``name`` (a
    command-line flag such as ``"--max-wall-time"``), by default the
    keyword ``budget``; the exception carries ``budget`` (the keyword),
    ``limit``, ``t`` and ``steps``, so that a caller that exposes the
    budgets under other names can reword it with this function.

    Parameters
    ----------
    budget : str
        ``"max_steps"`` or ``"max_wall_time"``.
    limit : float
        The bound that was reached.
    t : float
        The simulated time reached, s.
    steps : int
        The solver steps taken.
    name : str, optional
        How the caller named the budget (default ``budget + "="``).

    Returns
    -------
    SimulationError

    Examples
    --------
    >>> e = budget_error("max_wall_time", 1.0, 0.25, 310, name="--max-wall-time")
    >>> str(e)
    'wall-time bound reached: --max-wall-time 1.0 s of integration elapsed by t=0.25 s after 310 steps (raise --max-wall-time)'
    >>> e.budget, e.limit, e.steps
    ('max_wall_time', 1.0, 310)
    """
    if budget not in ("max_steps", "max_wall_time"):
        raise ArgumentError(f"budget_error(): budget must be 'max_steps' or 'max_wall_time', "
                            f"got {budget!r}")
    shown, raise_ = (f"{name} ", name) if name else (f"{budget}=", f"{budget}=")
    if budget == "max_steps":
        exc = SimulationError(
            f"step bound reached: {shown}{limit} steps taken by t={t:.6g} s (raise {raise_}, or "
            "look for chattering or a stiff model on an explicit method)")
    else:
        exc = SimulationError(
            f"wall-time bound reached: {shown}{limit} s of integration elapsed by t={t:.6g} s "
            f"after {steps} steps (raise {raise_})")
    exc.budget, exc.limit, exc.t, exc.steps = budget, limit, float(t), int(steps)
    return exc


class _Budget:
    """The step and wall-time bounds of a run.  The wall time counts the
    integration only: the time spent deriving a mode and generating its
    code (``excluded()``, the engine's count) is left out."""

    def __init__(self, max_steps, max_wall_time, excluded=None):
        self.max_steps = max_steps
        self.max_wall_time = max_wall_time
        self.steps = 0
        self.start = time.perf_counter()
        self.excluded = excluded or (lambda: 0.0)  # seconds not counted, so far

    def elapsed(self):
        """Seconds of integration so far."""
        return time.perf_counter() - self.start - self.excluded()

    def check(self, t):
        if self.steps >= self.max_steps:
            raise budget_error("max_steps", self.max_steps, t, self.steps)
        if self.elapsed() > self.max_wall_time:
            raise budget_error("max_wall_time", self.max_wall_time, t, self.steps)


class _Binding:
    """A mode with its bound functions."""

    def __init__(self, mode, key, bound, events):
        self.mode = mode
        self.key = key  # (stuck, dirs)
        self.bound = bound
        self.events = events  # list of (fn(t,x)->float, direction, label, element, kind)


class _Engine:
    """Modes of a model or a system, bound to parameter values and inputs."""

    def __init__(self, obj, outputs, params, inputs, backend="numpy"):
        self.backend = backend
        self.transform = None
        if _is_controlled(obj):
            self.transform = obj.transform
            obj = obj.system
        self.hybrid = None
        if isinstance(obj, System):
            specs = friction.elements(obj)
            if specs:
                # cached on the system (dropped when it changes), so repeated runs
                # reuse the derived modes and their generated code
                key = ("hybrid", self.transform, tuple(str(o) for o in outputs or ()))
                self.hybrid = obj.cached(key, lambda: friction.HybridModel(
                    obj, transform=self.transform, outputs=outputs))
                base = self.hybrid.mode(frozenset()).model
            else:
                base = obj.state_model()
                if outputs:
                    base = base.with_outputs(outputs)
                if self.transform is not None:
                    base = self.transform(base)
        elif isinstance(obj, StateModel):
            base = obj.with_outputs(outputs) if outputs else obj
        else:
            raise SimulationError(
                f"simulate() needs a System, a StateModel or a controlled system, got "
                f"{type(obj).__name__}")
        self.base = base
        self.gen = {}
        # names the user may set
        self.param_names = set(str(p) for p in base.parameters)
        if self.hybrid is not None:
            self.param_names |= set(self.hybrid.parameter_values())
            self.param_names -= {f"{n}_dir" for n in self.hybrid.specs}
        self.input_names = [str(u) for u in base.inputs]
        # the parameters only the sources' expressions use (``V0*sin(w*t)``): set like the rest
        self.signal_params = {s.name for v in base.input_values.values()
                              if isinstance(v, sp.Basic) for s in v.free_symbols} \
            - {T_SYMBOL.name} - self.param_names - set(self.input_names)
        self.param_names |= self.signal_params
        self.params, self.inputs = self._split(params, inputs)
        self._bindings = {}
        self._maps = {}
        self.setup_time = 0.0  # seconds spent deriving modes and generating code

    def _split(self, params, inputs):
        if params is not None and not hasattr(params, "items"):
            raise ArgumentError(f"simulate(): params must be a dict of name to value, got "
                                f"{type(params).__name__}")
        params = dict(params or {})
        inputs = dict(inputs or {})
        for k in inputs:
            if k not in self.input_names:
                raise SimulationError(
                    f"unknown input {k!r} of model {self.base.name!r}; its inputs are "
                    + (", ".join(self.input_names) or "none"))
        for k in [k for k in params if k in self.input_names]:
            inputs[k] = params.pop(k)  # a constant input given with the parameters
        p = resolve_parameters(sorted(self.param_names), None, params,
                               where=f"model {self.base.name!r}", allow_missing=True,
                               rules=self.base.rules)
        if self.hybrid is not None:  # Fs >= Fc with the values given (Fs follows Fc if undeclared)
            for n, (_, fs) in friction.limits(self.hybrid.system, p).items():
                p.setdefault(f"{n}_static", fs)
        vals = {}
        for name in self.input_names:
            v = inputs.get(name, self.base.input_values.get(name))
            if v is None:
                raise SimulationError(
                    f"input {name!r} of model {self.base.name!r} has no value; pass inputs="
                    f"{{{name!r}: ...}} (a number, an expression of t or a function of t)")
            if isinstance(v, str):
                v = to_expr(v, f"input {name!r}")
            if isinstance(v, sp.Basic):
                known = {**self.base.values, **p}
                sub = {s: known[s.name] for s in v.free_symbols
                       if s.name in self.signal_params and s.name in known}
                if sub:
                    v = v.xreplace(sub)
                if v.is_number:
                    v = float(v)
                else:
                    bad = v.free_symbols - {T_SYMBOL} - set(self.base.parameters)
                    unset = sorted(x.name for x in bad if x.name in self.signal_params)
                    if unset:
                        raise ParameterError(
                            f"input {name!r}: no value for parameter(s) {', '.join(unset)} of "
                            f"its expression {v}; set them on the system or pass params="
                            f"{{{unset[0]!r}: ...}}")
                    if bad:
                        raise SimulationError(
                            f"input {name!r}: expression {v} uses unknown name(s) "
                            + ", ".join(sorted(map(str, bad))))
            if not callable(v) or isinstance(v, sp.Basic):
                if isinstance(v, (numbers.Real,)) and not isinstance(v, bool):
                    if not math.isfinite(float(v)):
                        raise ParameterError(f"input {name!r}: value {v!r} is not finite")
                elif not isinstance(v, sp.Basic):
                    raise SimulationError(
                        f"input {name!r}: {v!r} is neither a number, an expression of t nor a "
                        "callable")
            vals[name] = v
        return p, vals

    def generated(self, model):
        key = id(model)
        if key not in self.gen:
            self.gen[key] = (model, generate(model))
        return self.gen[key][1]

    def binding(self, stuck=frozenset(), dirs=()):
        key = (frozenset(stuck), tuple(sorted(dirs)))
        if key in self._bindings:
            return self._bindings[key]
        start = time.perf_counter()
        try:
            return self._new_binding(key)
        finally:  # deriving a mode and generating its code is not integration time
            self.setup_time += time.perf_counter() - start

    def _new_binding(self, key):
        if self.hybrid is None:
            mode = None
            model = self.base
        else:
            mode = self.hybrid.mode(key[0])
            model = mode.model
        gen = self.generated(model)
        pv = {k: v for k, v in self.params.items() if k in gen.parameter_names}
        for name, d in key[1]:
            pv[f"{name}_dir"] = float(d)
        inputs = {k: v for k, v in self.inputs.items() if k in gen.input_names}
        bound = gen.bind(pv, inputs, backend=self.backend)
        events = []
        if mode is not None:
            dmap = dict(key[1])
            for name, U in mode.velocity.items():
                if name not in self.hybrid.hybrid:
                    continue
                f = bound.function([U], f"velocity of {name}")
                events.append((lambda t, x, f=f: float(f(t, x)[0]), -dmap[name],
                               f"{name} stops", name, "stop"))
            for name, F in mode.force.items():
                fs = self._value(f"{name}_static", self.hybrid.specs[name].static)
                f = bound.function([F], f"friction force of {name}")
                events.append((lambda t, x, f=f, fs=fs: float(f(t, x)[0]) - fs, +1,
                               f"{name} breaks away (+)", name, "break+"))
                events.append((lambda t, x, f=f, fs=fs: float(f(t, x)[0]) + fs, -1,
                               f"{name} breaks away (-)", name, "break-"))
        b = _Binding(mode, key, bound, events)
        self._bindings[key] = b
        return b

    def _value(self, name, default):
        return self.params.get(name, default)

    def event_resolution(self, t_end, max_step=math.inf):
        """The spacing at which the event functions are sampled (see
        :func:`event_resolution`) for this engine's inputs, with their
        parameter values folded in."""
        subs = {sp.Symbol(k): v for k, v in dict(self.base.values).items()}
        subs.update({sp.Symbol(k): v for k, v in self.params.items()})
        us = []
        for v in self.inputs.values():
            if isinstance(v, sp.Basic):
                v = v.xreplace({s: sp.Float(subs[s]) for s in v.free_symbols if s in subs})
            us.append(v)
        return event_resolution(us, t_end, max_step)

    def input_fault(self, t):
        """The message naming the first input that has no finite value at
        time ``t`` (or whose function raises there), or None."""
        subs = dict(self.base.values)
        subs.update(self.params)
        for name in self.input_names:
            v = self.inputs[name]
            try:
                if isinstance(v, sp.Basic):
                    raw = v.xreplace({s: sp.Float(subs[str(s)]) for s in v.free_symbols
                                      if str(s) in subs}).xreplace({T_SYMBOL: sp.Float(t)})
                    raw = sp.nsimplify(raw) if raw.has(sp.zoo, sp.oo, sp.nan) else raw.evalf()
                else:
                    raw = v(t) if callable(v) else v
                val = complex(raw)
                ok = math.isfinite(val.real) and math.isfinite(val.imag) and val.imag == 0
                why = f"it is {raw}"
            except (ArithmeticError, ValueError, TypeError) as exc:
                ok, why = False, f"{type(exc).__name__}: {exc}"
            if not ok:
                shown = v if isinstance(v, sp.Basic) else "its function"
                return (f"input {name!r} = {shown} cannot be evaluated at t={t:.6g} s ({why}); "
                        "give an input that is finite on [0, t_end]")
        return None

    def mapper(self, src, dst):
        """Function mapping the state of binding ``src`` to that of ``dst``."""
        k = (src.key, dst.key)
        if k not in self._maps:
            sm, dm = self.model_of(src), self.model_of(dst)
            if sm is dm:
                self._maps[k] = lambda t, x: np.array(x, dtype=float)
            else:
                exprs = []
                for s in dm.states:
                    if s in sm.states:
                        exprs.append(s)
                    elif s in sm.observed:
                        exprs.append(sm.observed[s])
                    else:
                        raise ModelError(f"state {s} of a stick-slip mode has no value in another "
                                         "mode")
                start = time.perf_counter()
                self._maps[k] = src.bound.function(exprs, "mode map")
                self.setup_time += time.perf_counter() - start
        return self._maps[k]

    def model_of(self, b):
        """The state model of binding ``b``: the base model, or its friction mode's."""
        return self.base if b.mode is None else b.mode.model

    def friction_force(self, b, name, t, x):
        mode = b.mode
        if name in mode.force:
            F = mode.force[name]
        else:
            F = mode.model.observed[sp.Symbol(f"{'F' if self._trans(name) else 'T'}_{name}")]
        return float(b.bound.function([F])(t, x)[0])

    def _trans(self, name):
        return self.hybrid.system.branch(name)[2]["domain"] == "translational"

    def velocity(self, b, name, t, x):
        """The sliding velocity of friction element ``name`` in binding ``b``."""
        return float(b.bound.function([b.mode.velocity[name]])(t, x)[0])

    def branch_values(self, t, x, modes, name):
        """Branch variable ``name`` at every sample (see :func:`_branch_values`)."""
        return _branch_values(self, t, x, modes, name)

    def result_model(self):
        """The model a result reports (its states' model)."""
        return self.base

    # -------------------------------------------------------- mode logic
    def settle(self, t, x_base, stuck, dirs):
        """The consistent mode at a switching instant: iterate until every
        stuck element's constraint force is within its static limit."""
        stuck = set(stuck)
        dirs = dict(dirs)
        base_b = self.binding(frozenset(), tuple((n, dirs.get(n, 1.0)) for n in self.hybrid.hybrid))
        for _ in range(2 * len(self.hybrid.hybrid) + 2):
            b = self.binding(frozenset(stuck), tuple((n, dirs[n]) for n in self.hybrid.hybrid
                                                     if n not in stuck))
            x = self.mapper(base_b, b)(t, x_base)
            released = False
            for n in sorted(stuck):
                F = self.friction_force(b, n, t, x)
                fs = self._value(f"{n}_static", self.hybrid.specs[n].static)
                if abs(F) >= fs:
                    stuck.discard(n)
                    dirs[n] = 1.0 if F > 0 else -1.0
                    released = True
                    break
            if not released:
                return b, x
        raise SimulationError(f"friction: no consistent stick/slip mode at t={t:.6g} s")


class _NumericBase:
    """What the driver reads of the base model on the numeric route: names
    and values, no expressions (the symbolic model is derived only when a
    result asks for it)."""

    def __init__(self, name, states, inputs, parameters, values, input_values, rules):
        self.name = name
        self.states = tuple(sp.Symbol(s) for s in states)
        self.inputs = tuple(sp.Symbol(u) for u in inputs)
        self.parameters = tuple(sp.Symbol(p) for p in sorted(parameters))
        self.values = values
        self.input_values = input_values
        self.rules = rules
        self.outputs = ()

    @property
    def order(self):
        return len(self.states)


class _AffineBound:
    """A linear mode's bound functions: ``rhs = A @ x + b`` (the generated
    code's :func:`~lineargraph.numeric.codegen.affine_rhs`), its constant
    Jacobian, the constant inputs."""

    affine = True

    def __init__(self, A, b, u):
        self.jac_matrix = A
        self.rhs = affine_rhs(A, b, "dx/dt(t, x) = A @ x + b (values bound)")
        self._u = u

    def jac(self, t, x):
        return self.jac_matrix.copy()

    def u(self, t):
        return self._u.copy()


class _LinearEngine(_Engine):
    """The engine of a system with friction whose modes are all linear,
    with every parameter and input a number (:mod:`lineargraph.sim.linear_modes`):
    each mode's matrices from the numeric fast path, no sympy elimination
    and no generated code.  Built by :func:`_linear_engine`, which says
    when it applies; the results are those of :class:`_Engine` to rounding,
    and a result's model and branch variables come from the symbolic path
    when they are read."""

    def __init__(self, system, hybrid, params, inputs, backend):
        self.backend = backend
        self.transform = None
        self.hybrid = hybrid
        self.given = (params, inputs)
        s = system
        friction_params = set(hybrid.parameter_values()) - {f"{n}_dir" for n in hybrid.specs}
        names = set(s.parameter_names())
        base_inputs = [u for u in s.input_names() if u not in hybrid.specs]
        self.base = _NumericBase(
            s.name, (), base_inputs, names,
            {k: v for k, v in s.values.items() if k not in set(s.input_names())},
            source_values(s, base_inputs, s.values), s.parameter_rules())
        self.gen = {}
        self.param_names = names | friction_params
        self.input_names = list(base_inputs)
        self.signal_params = set()
        self.params, self.inputs = self._split(params, inputs)
        self._bindings = {}
        self._maps = {}
        self._symbolic = None
        self.setup_time = 0.0
        self.modes = None
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                   for v in self.inputs.values()):
            return  # an input varies (or is a function): not covered
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                   for v in self.params.values()):
            return
        values = {**s.values, **{k: v for k, v in self.params.items() if k in names}}
        values = {k: v for k, v in values.items() if k in names}
        laws = {n: affine_law(spec, self.params) for n, spec in hybrid.specs.items()}
        if any(law is None for law in laws.values()):
            return  # a slip law that is not d*Fc + Bv*U
        coulomb = {n: fc for n, (fc, _) in laws.items()}
        self.viscous = viscous = {n: bv for n, (_, bv) in laws.items()}
        self.modes = linear_modes(hybrid, values, self.inputs, coulomb, viscous)
        if self.modes is not None:
            base = self.modes.sets[frozenset()]
            self.base.states = tuple(sp.Symbol(x) for x in base.states)
            self.base.inputs = tuple(sp.Symbol(u) for u in self.modes.input_names)

    def _new_binding(self, key):
        stuck, dirs = key
        m = self.modes.sets[stuck]
        dfc = self.modes.dfc(stuck, dirs)
        bound = _AffineBound(m.A, m.b(dfc), self.modes.input_vector)
        mode = _LinearMode(m, dfc)
        events = []
        dmap = dict(dirs)
        for name in self.hybrid.hybrid:
            if name in stuck:
                continue
            c, d = m.row(self._names(name)[0], dfc)
            f = _row_function(c, d)
            mode.velocity[name] = f
            events.append((f, -dmap[name], f"{name} stops", name, "stop"))
        for name in sorted(stuck):
            fs = self._value(f"{name}_static", self.hybrid.specs[name].static)
            c, d = m.row(self._names(name)[1], dfc)
            f = _row_function(c, d)
            mode.force[name] = f
            events.append((lambda t, x, f=f, fs=fs: f(t, x) - fs, +1,
                           f"{name} breaks away (+)", name, "break+"))
            events.append((lambda t, x, f=f, fs=fs: f(t, x) + fs, -1,
                           f"{name} breaks away (-)", name, "break-"))
        b = _Binding(mode, key, bound, events)
        self._bindings[key] = b
        return b

    def _names(self, name):
        """The across and through variables of friction element ``name``."""
        return (f"{self.hybrid._across_prefix(name)}_{name}",
                f"{self.hybrid._through_prefix(name)}_{name}")

    def mapper(self, src, dst):
        k = (src.key, dst.key)
        if k not in self._maps:
            sm, dm = src.mode.matrices, dst.mode.matrices
            if sm is dm:
                self._maps[k] = lambda t, x: np.array(x, dtype=float)
            else:
                P = np.zeros((len(dm.states), len(sm.states)))
                q = np.zeros(len(dm.states))
                for i, s in enumerate(dm.states):
                    if s in sm.states:
                        P[i, sm.states.index(s)] = 1.0
                    else:
                        P[i], q[i] = sm.row(s, src.mode.dfc)
                self._maps[k] = lambda t, x, P=P, q=q: P @ np.asarray(x, dtype=float) + q
        return self._maps[k]

    def friction_force(self, b, name, t, x):
        if name in b.mode.force:
            return b.mode.force[name](t, x)
        d = dict(b.key[1])[name]
        U = b.mode.velocity[name](t, x)
        return d * self.modes.coulomb[name] + self.viscous[name] * U  # (affine_law)

    def velocity(self, b, name, t, x):
        return b.mode.velocity[name](t, x)

    def symbolic(self):
        """The symbolic engine of the same run (derived when first asked)."""
        if self._symbolic is None:
            self._symbolic = _Engine(self.hybrid.system, None, *self.given, self.backend)
        return self._symbolic

    def branch_values(self, t, x, modes, name):
        return _branch_values(self.symbolic(), t, x, modes, name)

    def result_model(self):
        def model():
            return self.symbolic().base
        # what a result reads of the model without its expressions (the states' units)
        model.tree = self.hybrid.system.normal_tree()
        model.variables = variables(self.hybrid.system, model.tree)
        return model


class _LinearMode:
    """A linear mode: its matrices, the sliding directions' ``d*Fc``, the
    velocity and force rows as functions of ``(t, x)``."""

    def __init__(self, matrices, dfc):
        self.matrices = matrices
        self.dfc = dfc
        self.velocity = {}
        self.force = {}


def _row_function(c, d):
    c = np.array(c, dtype=float)
    nz = np.flatnonzero(c)
    if nz.size == 1:  # one state (a velocity is often one): no product
        i, ci = int(nz[0]), float(c[nz[0]])
        return lambda t, x: ci * float(x[i]) + d
    return lambda t, x: float(c @ x) + d


#: ``simulate`` builds the modes of a linear system with friction as
#: matrices where :func:`_linear_engine` covers it (no symbolic derivation,
#: no generated code); False: always the symbolic path (whose derived modes
#: the persistent cache, :mod:`lineargraph.numeric.cache`, holds)
LINEAR_MODES = True


def _linear_engine(model, outputs, params, inputs, backend):
    """The :class:`_LinearEngine` of a run, or None where it does not apply:
    anything but a System with friction elements, outputs, another backend,
    an input or parameter that is not a number, a mode that is not linear
    (a Stribeck or smooth law, a nonlinear element, a modulated two-port),
    or anything the fast path does not derive."""
    if (not LINEAR_MODES or type(model) is not System or outputs or backend != "numpy"
            or not any(el.friction is not None for el in model.elements.values())):
        return None
    if params is not None and not hasattr(params, "items"):
        return None
    try:
        specs = friction.elements(model)
        hybrid = model.cached(("hybrid", None, ()), lambda: friction.HybridModel(
            model, transform=None, outputs=None))
        if hybrid.smooth or not hybrid.hybrid:
            return None
        eng = _LinearEngine(model, hybrid, params, inputs, backend)
    except LineargraphError:  # the symbolic engine says what is wrong
        return None
    return eng if eng.modes is not None and specs else None


def _is_controlled(obj):
    return hasattr(obj, "transform") and hasattr(obj, "system") and not isinstance(obj, StateModel)


# ------------------------------------------------- event sampling resolution
#: event-function samples per period of the fastest sinusoidal input (per
#: time constant of an exponential one)
SAMPLES_PER_PERIOD = 16
#: event-function samples over the horizon, at least, when an input varies
#: (a polynomial of degree d: d times as many; a callable: this many)
SAMPLES_PER_HORIZON = 64

_PERIODIC = (sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc)
_EXPONENTIAL = (sp.exp, sp.sinh, sp.cosh, sp.tanh, sp.coth)
_KINKED = (sp.Heaviside, sp.sign, sp.Abs, sp.floor, sp.ceiling, sp.frac, sp.DiracDelta)


def _max_rate(g, grid):
    """max |dg/dt| over ``grid`` (0 if it cannot be evaluated there)."""
    with np.errstate(all="ignore"):
        try:
            d = sp.lambdify(T_SYMBOL, sp.diff(g, T_SYMBOL), "numpy")(grid)
            v = np.abs(np.broadcast_to(np.asarray(d, dtype=complex), grid.shape))
        except Exception:  # a derivative numpy cannot evaluate: no time scale from it
            return 0.0
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else 0.0


def _zeros(g, grid):
    """The zeros of ``g(t)`` on ``grid`` (sign changes between grid points
    refined with brentq, exact zeros at grid points)."""
    try:
        f = sp.lambdify(T_SYMBOL, g, "numpy")
        with np.errstate(all="ignore"):
            v = np.real(np.broadcast_to(np.asarray(f(grid), dtype=complex), grid.shape))
    except Exception:
        return []
    out = list(grid[v == 0])
    for k in np.nonzero(v[:-1] * v[1:] < 0)[0]:
        try:
            out.append(optimize.brentq(lambda tt: float(np.real(f(tt))), grid[k], grid[k + 1]))
        except (ValueError, ArithmeticError, TypeError):
            out.append(0.5 * (grid[k] + grid[k + 1]))
    return out


def _features(e, t_end, grid):
    """``(scale, breaks)`` of an input expression ``e`` of ``t``: the
    shortest time over which it may rise and fall (period of the fastest
    sinusoid, time constant of the fastest exponential, horizon over the
    polynomial degree), and its breakpoints (where a step, a kink or a
    Piecewise condition switches)."""
    scale, breaks = math.inf, []
    for node in sp.preorder_traversal(e):
        if not getattr(node, "free_symbols", set()) & {T_SYMBOL}:
            continue
        if isinstance(node, _PERIODIC):
            r = _max_rate(node.args[0], grid)
            scale = min(scale, 2 * math.pi / r if r > 0 else math.inf)
        elif isinstance(node, _EXPONENTIAL):
            r = _max_rate(node.args[0], grid)
            scale = min(scale, 1.0 / r if r > 0 else math.inf)
        elif isinstance(node, sp.Pow) and node.exp.has(T_SYMBOL):
            r = _max_rate(node.exp * sp.log(node.base), grid)
            scale = min(scale, 1.0 / r if r > 0 else math.inf)
        elif isinstance(node, _KINKED):
            breaks += _zeros(node.args[0], grid)
        elif isinstance(node, (sp.Max, sp.Min)):
            for i, a in enumerate(node.args):
                for b in node.args[i + 1:]:
                    breaks += _zeros(a - b, grid)
        elif isinstance(node, sp.Piecewise):
            for _, cond in node.args:
                for rel in getattr(cond, "atoms", lambda *a: ())(sp.core.relational.Relational):
                    breaks += _zeros(rel.lhs - rel.rhs, grid)
    try:
        degree = sp.Poly(e, T_SYMBOL).degree() if e.is_polynomial(T_SYMBOL) else 1
    except sp.PolynomialError:
        degree = 1
    scale = min(scale, t_end * SAMPLES_PER_PERIOD / (SAMPLES_PER_HORIZON * max(degree, 1)))
    return scale, breaks


@checked_arguments
def event_resolution(inputs, t_end, max_step=math.inf):
    """The sampling of event functions that depend on the inputs: ``(dt,
    breaks)``, the largest spacing between two samples and the input
    breakpoints in ``[0, t_end]`` (always sampled).

    :func:`simulate` samples the event functions of a hybrid (stick-slip)
    model at least every ``dt`` in every mode (also one without states,
    where it steps time by at most ``dt`` and ``max_step``) and locates a
    sign change between two samples with ``brentq``; between two samples
    where the function rises then falls (or falls then rises) without
    reaching its level, the extremum is searched for, so an excursion
    across the level and back between two samples is found too.  The
    guarantee: ``dt`` is at most ``max_step``, 1/:data:`SAMPLES_PER_PERIOD`
    of the period of the fastest sinusoid in an input (of the time
    constant of the fastest exponential), ``t_end/SAMPLES_PER_HORIZON``
    for any input that varies (a callable included: give ``max_step`` for
    a callable with faster features), that over the degree for a
    polynomial input, and every breakpoint (step, kink, Piecewise switch)
    is a sample.  Constant inputs give ``dt = max_step``.

    Parameters
    ----------
    inputs : sequence
        The input values: numbers, sympy expressions of ``t`` (with
        numbers for their parameters) or callables ``u(t)``.
    t_end : float
        The horizon, s.
    max_step : float
        The caller's bound on the step.

    Examples
    --------
    >>> import sympy as sp
    >>> t = sp.Symbol("t")
    >>> dt, breaks = event_resolution([20 * sp.sin(2 * sp.pi * 50 * t)], 1.0)
    >>> round(dt * 50 * SAMPLES_PER_PERIOD, 9), breaks
    (1.0, [])
    >>> event_resolution([sp.Heaviside(t - 0.25), 1.0], 1.0, max_step=0.1)
    (0.015625, [0.25])
    >>> event_resolution([1.0], 1.0, max_step=0.1)
    (0.1, [])
    """
    t_end = float(t_end)
    grid = np.linspace(0.0, t_end, 4097)
    scale, breaks = math.inf, []
    for u in inputs:
        if isinstance(u, sp.Basic):
            if not u.has(T_SYMBOL):
                continue
            sc, br = _features(u, t_end, grid)
        elif callable(u):
            sc, br = t_end * SAMPLES_PER_PERIOD / SAMPLES_PER_HORIZON, []
        else:
            continue
        scale = min(scale, sc)
        breaks += br
    dt = min(float(max_step), scale / SAMPLES_PER_PERIOD)
    breaks = sorted({float(b) for b in breaks if 0.0 < b < t_end})
    return dt, breaks


# ------------------------------------------------------------ output grid
#: the most output times :func:`simulate` reports on a ``dt`` or ``n_points`` grid
MAX_POINTS = 10_000_000


@checked_arguments
def output_grid(t_end, *, dt=None, n_points=None, t_eval=None):
    """The output times of :func:`simulate` for ``dt=`` or ``n_points=``:
    from 0 to ``t_end``, ``t_end`` always included; None when neither is
    given (``t_eval``, if any, is the caller's).

    Parameters
    ----------
    t_end : float
        The horizon, s (checked by the caller).
    dt : float, optional
        Spacing: ``0, dt, 2 dt, ...`` and ``t_end`` (a last point closer
        than ``1e-9 dt`` to ``t_end`` is ``t_end`` itself).
    n_points : int, optional
        Number of equally spaced times, ``>= 2``.
    t_eval : sequence, optional
        Only checked to be absent when ``dt`` or ``n_points`` is given.

    Returns
    -------
    ndarray or None

    Raises
    ------
    ArgumentError
        Naming the keyword: not finite, not positive, ``n_points`` below 2
        or not an integer, more than :data:`MAX_POINTS` points, or two of
        ``t_eval``, ``dt``, ``n_points`` given together.

    Examples
    --------
    >>> output_grid(1.0, dt=0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> output_grid(1.0, dt=0.4).tolist()
    [0.0, 0.4, 0.8, 1.0]
    >>> output_grid(1.0, n_points=3).tolist()
    [0.0, 0.5, 1.0]
    >>> output_grid(1.0, dt=0.0)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: simulate(): dt must be a positive finite number of seconds, got 0.0
    """
    given = [k for k, v in (("t_eval", t_eval), ("dt", dt), ("n_points", n_points))
             if v is not None]
    if len(given) > 1:
        raise ArgumentError(f"simulate(): give one of t_eval, dt and n_points, not "
                            f"{' and '.join(given)}")
    if dt is not None:
        if (isinstance(dt, bool) or not isinstance(dt, numbers.Real) or not math.isfinite(dt)
                or dt <= 0):
            raise ArgumentError(f"simulate(): dt must be a positive finite number of seconds, "
                                f"got {reprlib.repr(dt)}")
        n = t_end / float(dt)
        if n + 1 > MAX_POINTS:
            raise ArgumentError(f"simulate(): dt={dt!r} gives {n:.3g} points over t_end={t_end:g}"
                                f" s, more than MAX_POINTS={MAX_POINTS}; give a larger dt")
        k = np.arange(math.floor(n * (1 + 1e-12)) + 1)
        grid = k * float(dt)
        grid = grid[grid < t_end * (1 - 1e-12) - 1e-9 * float(dt)] if grid.size else grid
        return np.append(grid, t_end)
    if n_points is not None:
        if (isinstance(n_points, bool) or not isinstance(n_points, numbers.Integral)
                or n_points < 2 or n_points > MAX_POINTS):
            raise ArgumentError(f"simulate(): n_points must be an integer from 2 to "
                                f"MAX_POINTS={MAX_POINTS}, got {reprlib.repr(n_points)}")
        grid = np.linspace(0.0, t_end, int(n_points))
        grid[-1] = t_end
        return grid
    return None


# ------------------------------------------------------------- stepping
def _crossed(g_old, g_new, direction):
    if direction > 0:
        return g_old < 0 <= g_new
    if direction < 0:
        return g_old > 0 >= g_new
    return (g_old < 0 <= g_new) or (g_old > 0 >= g_new)


def _segment(fun, jac, evs, t0, x0, t_end, method, opts, budget, record, t_eval,
             diagnose=None, sampling=(math.inf, ()), stiff_check=None):
    """Integrate ``x' = fun(t, x)`` (Jacobian ``jac``, a function or an
    array, for the implicit methods) from ``t0`` until ``t_end`` or the
    first of the events ``evs``, within ``budget``; ``record(sol, t_old,
    t_new, t_eval, x_new)`` takes each step.  Returns ``(t, x, event_index
    or None, nfev, njev)``.  ``sampling = (dt, breaks)`` (from
    :func:`event_resolution`): the event functions are sampled at least
    every ``dt`` and at each breakpoint inside a step; a model without
    states steps by ``dt`` (and ``max_step``).  ``stiff_check(t, x, h)``
    (an explicit method only): called every :data:`STIFFNESS_CHECK_STEPS`
    steps with the latest step ``h``; when it returns true the segment ends
    there with the event index :data:`_STIFF`.

    An arithmetic error or a ``ValueError`` while evaluating (``1/t`` at
    ``t = 0``) is a :class:`SimulationError` giving the time, and the
    message of ``diagnose(t)`` when that names a culprit (an input)."""
    kw = dict(rtol=opts["rtol"], atol=opts["atol"], max_step=opts["max_step"])
    if opts.get("first_step"):
        kw["first_step"] = min(opts["first_step"], t_end - t0)
    if t_end - t0 <= 0:
        return t0, x0, None, 0, 0
    last = [t0]  # the time of the latest evaluation, for the message of a failing one

    def rhs(t, x):
        last[0] = t
        return fun(t, x)

    if method in _IMPLICIT and jac is not None:
        if callable(jac):
            def jacobian(t, x):
                last[0] = t
                return jac(t, x)
        elif method == "LSODA":  # scipy's LSODA takes a Jacobian function only
            def jacobian(t, x, J=np.asarray(jac, dtype=float)):
                return J
        else:
            jacobian = jac
        kw["jac"] = jacobian
    try:
        return _steps(rhs, evs, t0, x0, t_end, method, kw, budget, record, t_eval, sampling,
                      stiff_check if method not in _IMPLICIT else None)
    except LineargraphError:
        raise
    except _EVALUATION_ERRORS as exc:
        raise _evaluation_error(exc, last[0], diagnose) from exc


#: what a generated function raises on a value it cannot compute (1/0, log(-1) of math)
_EVALUATION_ERRORS = (ArithmeticError, ValueError)


def _evaluation_error(exc, t, diagnose=None):
    """The :class:`SimulationError` for ``exc``, raised evaluating the model
    at time ``t``: ``diagnose(t)`` names the culprit when it finds one."""
    t = float(t)
    detail = diagnose(t) if diagnose is not None else None
    return SimulationError(detail or f"the right-hand side cannot be evaluated at t={t:.6g} s "
                                     f"({type(exc).__name__}: {exc})")


class _Static:
    """The stepping of a model without states (scipy's solvers jump to the
    end in one step there, whatever ``max_step``): steps of ``max_step``
    (the smaller of the caller's and the event sampling's), exact."""

    def __init__(self, t0, t_end, max_step):
        self.t = self.t_old = float(t0)
        self.t_end = float(t_end)
        self.h = float(max_step)
        self.y = np.zeros(0)
        self.status = "running"
        self.nfev = self.njev = 0

    def step(self):
        self.t_old = self.t
        remaining = self.t_end - self.t
        n = math.ceil(remaining / self.h) if math.isfinite(self.h) else 1
        # equal steps, none longer than h (and no sliver of a last step)
        self.t = self.t_end if n <= 1 else self.t + remaining / n
        if self.t >= self.t_end:
            self.status = "finished"

    def dense_output(self):
        return lambda tt: np.zeros(0)


def _excursion(f, a, b, ga, gb, direction):
    """``(a, c)`` bracketing a crossing of ``f`` through 0 in ``direction``
    inside ``[a, b]`` although ``f(a)`` and ``f(b)`` are on the same side:
    when ``f`` heads towards 0 at ``a`` and away at ``b``, its extremum in
    between is searched for; None when it stays on its side."""
    for sign in ((1.0,) if direction > 0 else (-1.0,) if direction < 0 else (1.0, -1.0)):
        # sign +1: looking for a maximum reaching 0 from below; -1: a minimum from above
        if not (sign * ga < 0 and sign * gb < 0):
            continue
        d = (b - a) * 1e-6
        if not (sign * f(a + d) > sign * ga and sign * f(b - d) > sign * gb):
            continue  # not rising then falling towards the level: no extremum inside
        res = optimize.minimize_scalar(lambda tt: -sign * f(tt), bounds=(a, b), method="bounded",
                                       options=dict(xatol=1e-12 * max(b - a, abs(b))))
        if -res.fun >= 0:
            return a, float(res.x)
    return None


def _first_reached(f, lo, hi, direction):
    """The first time in ``[lo, hi]`` where ``f`` reaches 0 from below
    (``direction > 0``) or from above: bisection to rounding, for a
    bracket whose end is exactly on the level (where brentq would return
    that end)."""
    while True:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            return hi
        if (f(mid) >= 0) if direction > 0 else (f(mid) <= 0):
            hi = mid
        else:
            lo = mid


def _first_event(evs, sol, t_old, t_new, g_old, g_new, sampling):
    """The earliest event of ``evs`` in the step ``[t_old, t_new]`` (dense
    output ``sol``): ``(time, index)`` or None.  The event functions are
    sampled every ``sampling[0]`` at least and at the breakpoints
    ``sampling[1]`` inside the step; a sign change between two samples, or
    an excursion across the level and back (:func:`_excursion`), is
    located with brentq."""
    dt, breaks = sampling
    n = max(1, math.ceil((t_new - t_old) / dt)) if math.isfinite(dt) else 1
    ts = set(np.linspace(t_old, t_new, n + 1)[1:-1].tolist())
    ts |= {b for b in breaks if t_old < b < t_new}
    ts = [t_old] + sorted(ts) + [t_new]
    G = [g_old] + [[e[0](tt, sol(tt)) for e in evs] for tt in ts[1:-1]] + [g_new]
    for k in range(len(ts) - 1):
        a, b = ts[k], ts[k + 1]
        best = None
        for i, e in enumerate(evs):
            def f(tt, fn=e[0]):
                return fn(tt, sol(tt))
            ga, gb = G[k][i], G[k + 1][i]
            if _crossed(ga, gb, e[1]):
                bracket = (a, b)
            else:
                bracket = _excursion(f, a, b, ga, gb, e[1])
                if bracket is None:
                    continue
            lo, hi = bracket
            if f(hi) == 0:  # the level reached at hi, maybe earlier (a plateau on it)
                tr = _first_reached(f, lo, hi, e[1] if e[1] else (1.0 if ga < 0 else -1.0))
            else:
                tr = optimize.brentq(f, lo, hi,
                                     xtol=4 * np.finfo(float).eps * max(abs(hi), 1e-300),
                                     rtol=4 * np.finfo(float).eps)
            if best is None or tr < best[0]:
                best = (tr, i)
        if best is not None:
            return best
    return None


#: the "event" index of a segment ended because the explicit method's steps are held by stiffness
_STIFF = -1


def _steps(fun, evs, t0, x0, t_end, method, kw, budget, record, t_eval,
           sampling=(math.inf, ()), stiff_check=None):
    """The stepping of :func:`_segment`, with the solver options ``kw``."""
    x0 = np.array(x0, dtype=float)
    if x0.size == 0:
        solver = _Static(t0, t_end, min(kw["max_step"], sampling[0]))
    else:
        solver = _METHODS[method](fun, t0, x0, t_end, **kw)
    g_old = [e[0](t0, x0) for e in evs]
    n_taken = 0
    while True:
        budget.check(solver.t)
        msg = solver.step()
        budget.steps += 1
        if solver.status == "failed":
            raise SimulationError(f"the solver ({method}) failed at t={solver.t:.6g} s: {msg}")
        t_old, t_new = solver.t_old, solver.t
        y_new = solver.y
        if not np.all(np.isfinite(y_new)):
            raise SimulationError(f"the state became non-finite at t={t_new:.6g} s")
        g_new = [e[0](t_new, y_new) for e in evs]
        sol = solver.dense_output() if evs else None
        best = _first_event(evs, sol, t_old, t_new, g_old, g_new, sampling) if evs else None
        if best is not None:
            tr, i = best
            xr = sol(tr)
            record(sol, t_old, tr, t_eval, xr)
            return tr, xr, i, solver.nfev, solver.njev
        if t_eval is not None and sol is None:
            sol = solver.dense_output()
        record(sol, t_old, t_new, t_eval, y_new)
        g_old = g_new
        if solver.status == "finished":
            return t_new, y_new, None, solver.nfev, solver.njev
        n_taken += 1
        if (stiff_check is not None and n_taken % STIFFNESS_CHECK_STEPS == 0
                and stiff_check(t_new, y_new, t_new - t_old)):
            return t_new, y_new, _STIFF, solver.nfev, solver.njev


def _branch_values(eng, t, x, modes, name):
    """Branch variable ``name`` at every sample, from the observed
    expressions of each sample's mode (the states ``x`` are the base
    model's)."""
    out = np.empty(len(t))
    for key in set(modes):
        idx = [i for i, k in enumerate(modes) if k == key]
        b = eng.binding(*key)
        model = eng.model_of(b)
        sym = sp.Symbol(name)
        if sym in model.observed:
            e = model.observed[sym]  # as derived (express() would re-simplify it)
        elif sym in model.states or sym in model.inputs:
            e = sym
        else:
            e = model.express(name)
        f = b.bound.function([e], name)
        m = None
        if eng.hybrid is not None:
            dirs = dict(key[1])
            base = eng.binding(frozenset(), tuple((n, dirs.get(n, 1.0)) for n in eng.hybrid.hybrid))
            m = eng.mapper(base, b)
        for i in idx:
            xi = x[i] if m is None else m(t[i], x[i])
            out[i] = f(t[i], xi)[0]
    return out


def _result(eng, T, X, modes, method, info, nfev, njev, nsteps, events, wall, choices=()):
    """The :class:`SimulationResult` of a run of ``eng``."""
    t = np.asarray(T, dtype=float)
    x = np.asarray(X, dtype=float).reshape(len(t), eng.base.order)
    model = eng.base

    def branch(name):
        return eng.branch_values(t, x, modes, name)

    def inputs():
        if not model.inputs:
            return np.zeros((len(t), 0))
        b = eng.binding(frozenset(), tuple((n, 1.0) for n in eng.hybrid.hybrid)) \
            if eng.hybrid is not None else eng.binding()
        return np.array([b.bound.u(tt) for tt in t], dtype=float)

    outputs = tuple(str(s) for s in model.outputs)
    y = np.column_stack([branch(n) for n in outputs]) if outputs else None
    return SimulationResult(
        t, x, states=model.states, y=y, outputs=outputs, u=inputs, inputs=model.inputs,
        name=model.name, kind="simulation", model=eng.result_model(), branch=branch, method=method,
        method_info=info, method_choices=choices, status="finished", nfev=nfev, njev=njev, n_steps=nsteps, events=events,
        wall_time=wall, message=(f"reached t_end={t[-1]:.6g} s in {nsteps} steps, {len(events)} "
                                 f"events, {nfev} rhs evaluations ({method})"))


def _as_x0(x0, names):
    n = len(names)
    if x0 is None:
        return np.zeros(n)
    if isinstance(x0, dict):
        unknown = [k for k in x0 if k not in names]
        if unknown:
            raise SimulationError(f"x0: unknown state(s) {', '.join(unknown)}; the states are "
                                  + ", ".join(names))
        x = np.zeros(n)
        for k, v in x0.items():
            x[names.index(k)] = _real_values(f"x0[{k!r}]", v, scalar=True).reshape(-1)[0]
    else:
        x = _real_values("x0", x0).reshape(-1)
        if x.size != n:
            raise SimulationError(f"x0 has {x.size} values but the model has {n} states "
                                  f"({', '.join(names)})")
    if not np.all(np.isfinite(x)):
        bad = [names[i] for i in range(n) if not np.isfinite(x[i])]
        raise SimulationError(f"x0: non-finite initial value of {', '.join(bad)}")
    return x


def _real_values(name, v, scalar=False):
    """``v`` as a float array, or a :class:`SimulationError` naming the
    argument ``name`` when ``v`` is not real numbers: a complex value
    (never cut to its real part), a string, a bool, anything else numpy
    would convert or refuse with its own error.  ``scalar``: ``v`` must be
    a single number."""
    try:
        a = np.asarray(v)
    except Exception:  # a ragged sequence, an object numpy cannot read
        a = None
    if a is not None and a.dtype == object:
        ok = all(isinstance(e, numbers.Real) and not isinstance(e, (bool, np.bool_))
                 for e in a.reshape(-1))
        a = a.astype(float) if ok else None
    if a is None or a.dtype.kind not in "iuf" or (scalar and a.size != 1):
        what = "a real number" if scalar else "real numbers"
        raise SimulationError(f"{name} must be {what}, got {reprlib.repr(v)}")
    return a.astype(float)


def _positive(name, v, allow_none=False):
    if v is None and allow_none:
        return None
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise SimulationError(f"{name} must be a positive finite number, got {v!r}")
    return float(v)


def _options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time):
    """The checked solver options (``max_steps`` and ``max_wall_time`` for
    a :class:`_Budget` among them)."""
    rtol = _positive("rtol", rtol)
    atol = _positive("atol", atol)
    max_step = math.inf if max_step is None else _positive("max_step", max_step)
    first_step = _positive("first_step", first_step, allow_none=True)
    if isinstance(max_steps, bool) or not isinstance(max_steps, numbers.Integral) or max_steps < 1:
        raise SimulationError(f"max_steps must be a positive integer, got {max_steps!r}")
    max_wall_time = _positive("max_wall_time", max_wall_time)
    if method is not None and method not in _METHODS:
        raise SimulationError(f"unknown method {method!r}; use one of {', '.join(_METHODS)}")
    return dict(rtol=rtol, atol=atol, max_step=max_step, first_step=first_step,
                max_steps=int(max_steps), max_wall_time=max_wall_time)


def integrate_ode(fun, x0, t, *, t0=0.0, jac=None, method="RK45", rtol=1e-6, atol=1e-9,
               max_step=None, first_step=None, max_steps=200_000, max_wall_time=120.0):
    """Integrate ``x' = fun(t, x)`` from ``x0`` at ``t0``, reporting at the
    increasing times ``t`` (``>= t0``), with the stepping and the budgets
    of :func:`simulate` (no events).  Returns ``(X, info)``: the states,
    shape ``(len(t), len(x0))``, and a dict of ``nfev``, ``njev``,
    ``n_steps``, ``wall_time``.

    Raises :class:`SimulationError` as :func:`simulate` does (a budget
    reached, a solver failure, a non-finite state).  For the package: the
    sensitivities (:mod:`lineargraph.sim.sensitivity`) integrate with it.
    """
    opts = _options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time)
    budget = _Budget(opts["max_steps"], opts["max_wall_time"])
    t = np.asarray(t, dtype=float).reshape(-1)
    x0 = np.array(x0, dtype=float)
    X = [x0.copy()] if t.size and t[0] == t0 else []

    def record(sol, t_old, t_new, te, y_new):
        X.extend(sol(tt) for tt in te[(te > t_old) & (te <= t_new)])

    nfev = njev = 0
    if t.size and t[-1] > t0:
        _, _, _, nfev, njev = _segment(fun, jac, (), float(t0), x0, float(t[-1]), method, opts,
                                       budget, record, t)
    X = np.array(X, dtype=float).reshape(len(X), x0.size)
    return X, dict(nfev=nfev, njev=njev, n_steps=budget.steps,
                   wall_time=time.perf_counter() - budget.start)


def simulate(model, t_end, x0=None, inputs=None, params=None, *, outputs=None, method=None,
             rtol=1e-6, atol=1e-9, max_step=None, first_step=None, t_eval=None, dt=None,
             n_points=None, max_steps=200_000, max_wall_time=120.0, backend="numpy", **kwargs):
    """Simulate a model from ``t = 0`` to ``t_end``.

    Parameters
    ----------
    model : System, StateModel, LTI or controlled system
        A System with friction elements is simulated as a hybrid
        stick-slip system; a numeric :class:`~lineargraph.numeric.LTI` as
        the linear model ``x' = A x + B u`` of its numbers (its outputs
        ``C x + D u`` as outputs).
    t_end : float
        End time, s (> 0).
    x0 : sequence or dict, optional
        Initial state, in the model's state order (or by name); default 0.
    inputs : dict, optional
        Input name -> number, sympy expression of ``t``, string of one, or
        callable ``u(t)``; default: the model's own source values.
    params : dict, optional
        Parameter (or constant input) values overriding the model's.
    outputs : sequence of str, optional
        Output expressions of branch variables.
    method : str, optional
        ``RK45``, ``RK23``, ``DOP853``, ``Radau``, ``BDF`` or ``LSODA``
        (kept for the whole run); default: chosen from the stiffness at
        ``x0`` (see :func:`choose_method`) and judged again along the run
        (at each mode switch, and when the explicit steps are held by
        stability: then ``Radau`` from there on).  The result's
        ``method`` is the last method used, ``method_info`` and
        ``method_choices`` every choice.
    rtol, atol : float
        Tolerances.
    max_step, first_step : float, optional
        Bounds on the solver's step and its first step.  ``max_step``
        holds in every mode, also in a mode without states (a friction
        element stuck on a massless node, or a purely resistive model),
        where time is stepped by ``max_step``.  A hybrid model's events
        are also sampled at the inputs' own time scale whatever the step
        (see :func:`event_resolution`).
    t_eval : sequence, optional
        Report only these times (from the dense output); by default every
        accepted step and both sides of each event.
    dt : float, optional
        Report on the grid ``0, dt, 2 dt, ...`` and ``t_end`` (always
        included), and both sides of each event (the state just before
        and just after a mode switch, at the same time), interpolated from
        the solver's dense output in every mode.  Exclusive with
        ``t_eval`` and ``n_points``; at most :data:`MAX_POINTS` points.
    n_points : int, optional
        Report on ``n_points`` equally spaced times from 0 to ``t_end``
        (both included; ``n_points >= 2``), and both sides of each event,
        as for ``dt``.
    max_steps : int
        Bound on the number of solver steps (all modes together).
    max_wall_time : float
        Bound on the wall time of the integration, s: deriving the model
        (and each friction mode) and generating its code are not counted.
        A reached budget is a :class:`SimulationError` made by
        :func:`budget_error` (it carries ``budget``, ``limit``, ``t`` and
        ``steps``; a caller that exposes the budgets under other names,
        such as the command line's ``--max-wall-time``, rewords it with
        ``budget_error(e.budget, e.limit, e.t, e.steps, name=...)``).
    backend : str
        ``"numpy"`` (default, always available) or ``"numba"`` (compiled
        right-hand side and Jacobian; optional extra ``lineargraph[numba]``;
        inputs must be numbers or expressions of ``t``).

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationError
        For bad arguments (``t_end <= 0``, wrong ``x0``), a solver failure,
        or when ``max_steps`` or ``max_wall_time`` is reached (the message
        says which).
    ParameterError
        For an unknown parameter name or a non-finite value.
    ArgumentError
        For an unknown keyword argument, ``params`` that is not a dict, or
        a bad ``dt`` or ``n_points`` (not finite, not positive, fewer than
        two points, more than :data:`MAX_POINTS`, or given with
        ``t_eval`` or each other); the message names the keyword.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v", value=1.0); s.mass("m", "v", value=2.0)
    >>> r = lg.simulate(s, 2.0)
    >>> round(float(r["U_m"][-1]), 9)
    1.0
    >>> lg.simulate(s, 0.0)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.SimulationError: t_end must be a positive finite number, got 0.0
    """
    check_kwargs(simulate, kwargs)
    t_end = _positive("t_end", t_end)
    opts = _options(method, rtol, atol, max_step, first_step, max_steps, max_wall_time)
    if t_eval is not None:
        t_eval = _real_values("t_eval", t_eval).reshape(-1)
        if not np.all(np.isfinite(t_eval)):
            raise SimulationError(f"t_eval: non-finite time(s) "
                                  f"{', '.join(map(str, t_eval[~np.isfinite(t_eval)]))}")
        if t_eval.size == 0 or np.any(np.diff(t_eval) <= 0) or t_eval[0] < 0 or t_eval[-1] > t_end:
            raise SimulationError("t_eval must be increasing times within [0, t_end]")
    grid = output_grid(t_end, dt=dt, n_points=n_points, t_eval=t_eval)
    sides = grid is not None  # a requested grid also gets both sides of each event
    if sides:
        t_eval = grid

    if isinstance(model, LTI):  # a numeric LTI: simulated as the linear model of its numbers
        model = model.to_state_model()
    eng = _linear_engine(model, outputs, params, inputs, backend) or _Engine(
        model, outputs, params, inputs, backend)
    names = [str(s) for s in eng.base.states]
    x = _as_x0(x0, names)
    budget = _Budget(opts["max_steps"], opts["max_wall_time"], lambda: eng.setup_time)

    # initial mode (at t = 0: an input without a value there is named)
    try:
        if eng.hybrid is not None and eng.hybrid.hybrid:
            b0 = eng.binding(frozenset(), tuple((n, 1.0) for n in eng.hybrid.hybrid))
            stuck, dirs = set(), {}
            for n in eng.hybrid.hybrid:
                U = eng.velocity(b0, n, 0.0, x)
                if U == 0.0:
                    stuck.add(n)
                    dirs[n] = 1.0
                else:
                    dirs[n] = 1.0 if U > 0 else -1.0
            b, xm = eng.settle(0.0, x, stuck, dirs)
        else:
            b = eng.binding()
            xm = x

        auto = method is None
        if auto:
            est = _stiffness(_jacobian_at(b, 0.0, xm), t_end)
            method, info = choose_method(_jacobian_at(b, 0.0, xm), t_end)
            choices = [dict(t=0.0, method=method, reason="initial state", **(est or {}))]
        else:
            info = f"{method}: given by the caller"
            choices = [dict(t=0.0, method=method, reason="given by the caller")]
    except LineargraphError:
        raise
    except _EVALUATION_ERRORS as exc:
        raise _evaluation_error(exc, 0.0, eng.input_fault) from exc

    T, X, M = [0.0], [x.copy()], [b.key]

    def to_base(bb, tt, xx):
        if eng.hybrid is None or not eng.hybrid.hybrid:
            return np.array(xx, dtype=float)
        base_b = eng.binding(frozenset(), tuple(
            (n, dict(bb.key[1]).get(n, 1.0)) for n in eng.hybrid.hybrid))
        return eng.mapper(bb, base_b)(tt, xx)

    def record(bb, sol, t_old, t_new, te, y_new):
        if te is not None:
            sel = te[(te > t_old) & (te <= t_new)]
            for tt in sel:
                T.append(float(tt))
                X.append(to_base(bb, tt, sol(tt)))
                M.append(bb.key)
        else:
            T.append(float(t_new))
            X.append(to_base(bb, t_new, y_new))
            M.append(bb.key)

    if t_eval is not None:
        if t_eval[0] > 0:
            T, X, M = [], [], []

    nfev = njev = 0
    events = []
    t = 0.0
    stall = 0
    sampling, seg_opts = (math.inf, ()), opts
    if eng.hybrid is not None and eng.hybrid.hybrid:
        # events depend on the inputs: sample them at the inputs' time scale in every
        # mode, and keep the solver's steps within a few samples (no step over a period)
        sampling = eng.event_resolution(t_end, opts["max_step"])
        seg_opts = dict(opts, max_step=min(opts["max_step"], 4 * sampling[0]))

    def held(bb, tt, xx, h):
        """The explicit steps (last one ``h``) are held by stability: the
        stiffness estimate of mode ``bb`` at ``(tt, xx)``, or None."""
        if not h < 0.5 * seg_opts["max_step"] or (t_end - tt) / h < STEPS_LEFT_TO_SWITCH:
            return None
        est = _stiffness(_jacobian_at(bb, tt, xx), t_end - tt)
        if est is None or est["fastest_modulus"] * h < STABILITY_HELD:
            return None
        return dict(est, step=float(h))

    def switch(tt, why, est):
        nonlocal method, info
        method = "Radau"
        choices.append(dict(t=float(tt), method=method, reason=why, **est))
        info += f"; switched to Radau at t = {tt:.3g} s: {why}"

    while True:
        found = []
        t_new, x_new, ev, nf, nj = _segment(
            b.bound.rhs, b.bound.jac if b.bound.jac_matrix is None else b.bound.jac_matrix,
            b.events, t, xm, t_end, method, seg_opts, budget,
            lambda *a, b=b: record(b, *a), t_eval, eng.input_fault, sampling,
            (lambda tt, xx, h, b=b: bool(found.append(held(b, tt, xx, h)) or found[-1]))
            if auto else None)
        nfev += nf
        njev += nj
        if ev is None:
            break
        if ev == _STIFF:
            est = found[-1]
            switch(t_new, f"stiff (the explicit steps were held at {_duration(est['step'])} by "
                          f"a mode of time scale {_duration(1 / est['fastest_modulus'])}, with "
                          f"{_duration(t_end - t_new)} to go)", est)
            t, xm = t_new, x_new
            if t >= t_end:
                break
            continue
        _, _, label, name, kind = b.events[ev]
        events.append((float(t_new), label))
        stall = stall + 1 if t_new - t <= 1e-12 * max(1.0, abs(t_end)) else 0
        if stall > 4 * len(eng.hybrid.hybrid) + 4:
            raise SimulationError(f"friction {name!r}: stick/slip switching without progress at "
                                  f"t={t_new:.6g} s (Zeno behaviour)")
        budget.steps += 1
        budget.check(t_new)
        x_base = to_base(b, t_new, x_new)
        stuck = set(b.key[0])
        dirs = dict(b.key[1])
        if kind == "stop":
            stuck.add(name)
            dirs[name] = 1.0
        else:
            stuck.discard(name)
            dirs[name] = 1.0 if kind == "break+" else -1.0
        # a slipping element reaching zero velocity sticks if its constraint force is
        # within the static limit (else it slides on in the direction of that force)
        b_before = b
        b, xm = eng.settle(t_new, x_base, stuck, dirs)
        if sides:  # the grid with the state just before and just after the switch
            if not (T and T[-1] == t_new and M[-1] == b_before.key):
                T.append(float(t_new))
                X.append(x_base)
                M.append(b_before.key)
            T.append(float(t_new))
            X.append(to_base(b, t_new, xm))
            M.append(b.key)
        if auto and method not in _IMPLICIT:  # the new mode judged at the switch state
            est = _stiffness(_jacobian_at(b, t_new, xm), t_end - t_new)
            if est is not None and est["stiff"]:
                switch(t_new, f"stiff after {label!r} ({_scales(est)})", est)
        if t_eval is None:
            T.append(float(t_new))
            X.append(to_base(b, t_new, xm))
            M.append(b.key)
        t = t_new
        if t >= t_end:
            break
    wall = budget.elapsed()
    return _result(eng, T, X, M, method, info, nfev, njev, budget.steps, events, wall, choices)


def _jacobian_at(b, t, x):
    """The Jacobian of binding ``b`` at ``(t, x)`` (an array)."""
    if b.bound.jac_matrix is not None:
        return b.bound.jac_matrix
    return b.bound.jac(t, x)

