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
import sys
import time

import numpy as np
import sympy as sp
from scipy import optimize

from ..numeric import cache
from ..numeric.compiled import (affine_from_parts, constant_function, function_source,
                                linear_function)
from .._api import check_kwargs, checked_arguments, lazy_attributes
from ..core.parameters import resolve_parameters
from ..exceptions import (ArgumentError, LineargraphError, ModelError, ParameterError,
                          SimulationError)
from ..core.parsing import to_expr
from ..core.model import StateModel
from ..core.reduction import source_values
from ..core.system import System
from ..core.classification import t as T_SYMBOL, variables
from . import friction
from .result import SimulationResult, signal_unit, unit_of
# the integration loop, sympy-free (a cache hit runs it alone); its names are the driver's too
from .stepping import (MAX_POINTS, STABILITY_HELD,  # noqa: F401
                       STEPS_LEFT_TO_SWITCH, STIFFNESS_CHECK_STEPS, Binding, CodeEngine, Modes,
                       budget_error, choose_method, event_function, integrate_ode, mode_key_text,
                       output_grid, run)

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "budget_error",
           "output_grid"]

# what only a run that derives uses (code generation, the matrix route and the numeric
# fast path under it, the LTI type) loads with that run: a cache hit never does
__getattr__, __dir__ = lazy_attributes(__name__, {
    "generate": ("lineargraph.numeric.codegen", "generate"),
    "affine_rhs": ("lineargraph.numeric.codegen", "affine_rhs"),
    "affine_law": ("lineargraph.sim.linear_modes", "affine_law"),
    "linear_modes": ("lineargraph.sim.linear_modes", "linear_modes"),
    "LTI": ("lineargraph.numeric.lti", "LTI")}, globals())


def _lazy(name):
    """This module's lazily loaded ``name`` (as set, when a caller replaced it)."""
    return globals()[name] if name in globals() else __getattr__(name)


class _Engine(Modes):
    """Modes of a model or a system, bound to parameter values and inputs
    (derived and generated with sympy; what it made is recorded for
    :func:`code_entry`)."""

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
        # what the integration loop reads (stepping.run), the same for a CodeEngine
        self.state_names = tuple(str(x) for x in base.states)
        self.output_names = tuple(str(y) for y in base.outputs)
        self.name = base.name
        self.switching = list(self.hybrid.hybrid) if self.hybrid is not None else []
        self.has_modes = self.hybrid is not None
        self.model = base
        self.model_loader = None
        self.units = None
        # the functions made, by (mode key, role), and the event samplings: code_entry()
        self.roles = {}
        self.samplings = {}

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
            self.gen[key] = (model, _lazy("generate")(model))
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
        b = Binding(mode, key, bound, [])
        self._bindings[key] = b
        if mode is None:
            b.event_specs, b.events = [], []
        else:
            _friction_events(self, b, [n for n in mode.velocity if n in self.hybrid.hybrid],
                             list(mode.force))
        return b

    def _role(self, b, role):
        """The bound function of ``role`` in mode ``b`` (``velocity:NAME``,
        ``force:NAME``, ``branch:NAME``), recorded for :func:`code_entry`."""
        k = (b.key, role)
        if k not in self.roles:
            kind, _, name = role.partition(":")
            if kind == "velocity":
                e, what = b.mode.velocity[name], f"velocity of {name}"
            elif kind == "force":
                e, what = self._force_expr(b, name), f"friction force of {name}"
            else:
                e, what = self._branch_expr(b, name), name
            self.roles[k] = b.bound.function([e], what)
        return self.roles[k]

    def _force_expr(self, b, name):
        mode = b.mode
        if name in mode.force:
            return mode.force[name]
        return mode.model.observed[sp.Symbol(f"{'F' if self._trans(name) else 'T'}_{name}")]

    def _branch_expr(self, b, name):
        model = self.model_of(b)
        sym = sp.Symbol(name)
        if sym in model.observed:
            return model.observed[sym]  # as derived (express() would re-simplify it)
        if sym in model.states or sym in model.inputs:
            return sym
        return model.express(name)

    def velocity(self, b, name):
        """The sliding velocity of friction element ``name`` in mode ``b``, ``f(t, x)``."""
        return self._role(b, f"velocity:{name}")

    def branch_function(self, b, name):
        """Branch variable (or expression) ``name`` in mode ``b``, ``f(t, x)``."""
        return self._role(b, f"branch:{name}")

    def input_function(self, b):
        """The input vector ``u(t)`` of mode ``b``."""
        self.roles[(b.key, "u")] = b.bound
        return b.bound.u

    def static(self, name):
        """The static (breakaway) limit of friction element ``name``."""
        return self.params.get(f"{name}_static", self.hybrid.specs[name].static)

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
        out = event_resolution(us, t_end, max_step)
        self.samplings[f"{float(t_end)!r} {float(max_step)!r}"] = out
        return out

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
                self.roles[k] = None  # the identity (code_entry)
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
                self._maps[k] = self.roles[k] = src.bound.function(exprs, "mode map")
                self.setup_time += time.perf_counter() - start
        return self._maps[k]

    def model_of(self, b):
        """The state model of binding ``b``: the base model, or its friction mode's."""
        return self.base if b.mode is None else b.mode.model

    def friction_force(self, b, name, t, x):
        return float(self._role(b, f"force:{name}")(t, x)[0])

    def _trans(self, name):
        return self.hybrid.system.branch(name)[2]["domain"] == "translational"


def _friction_events(eng, b, sliding, stuck):
    """Set the friction events of binding ``b`` of engine ``eng``: each
    element in ``sliding`` stops (its velocity crosses zero against its
    direction), each in ``stuck`` breaks away in either direction (its
    constraint force reaches its static limit); ``b.event_specs`` keeps
    them as ``(role, direction, label, element, kind, level)`` for
    :func:`code_entry`."""
    dmap = dict(b.key[1])
    specs = [(f"velocity:{n}", -dmap[n], f"{n} stops", n, "stop", 0.0) for n in sliding]
    for n in stuck:
        fs = eng.static(n)
        specs.append((f"force:{n}", +1, f"{n} breaks away (+)", n, "break+", fs))
        specs.append((f"force:{n}", -1, f"{n} breaks away (-)", n, "break-", fs))
    b.event_specs = specs
    b.events = [(event_function(eng._role(b, role), kind, level), direction, label, name,
                 kind) for role, direction, label, name, kind, level in specs]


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
    Jacobian, the constant inputs (``u``; ``_ufun`` for :func:`code_entry`)."""

    affine = True

    def __init__(self, A, b, u):
        self.jac_matrix = A
        self.rhs = affine_from_parts(A, np.asarray(b, dtype=float),
                                     what="dx/dt(t, x) = A @ x + b (values bound)")
        self.u = self._ufun = constant_function(u)

    def jac(self, t, x):
        return self.jac_matrix.copy()


class _LinearEngine(_Engine):
    """The engine of a system with friction whose modes are all linear,
    with every parameter and input a number (:mod:`lineargraph.sim.linear_modes`):
    each mode's matrices from the numeric fast path, no sympy elimination
    and no generated code; its rows (sliding velocities, constraint forces,
    maps between modes) are :func:`~lineargraph.numeric.compiled.linear_function`,
    so that :func:`code_entry` caches a run as it caches a symbolic one.
    Built by :func:`_linear_engine`, which says when it applies; the
    results are those of :class:`_Engine` to rounding, and a result's model
    and branch variables come from the symbolic path when they are read."""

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
        self.roles = {}
        self.samplings = {}
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                   for v in self.inputs.values()):
            return  # an input varies (or is a function): not covered
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                   for v in self.params.values()):
            return
        values = {**s.values, **{k: v for k, v in self.params.items() if k in names}}
        values = {k: v for k, v in values.items() if k in names}
        affine_law = _lazy("affine_law")
        laws = {n: affine_law(spec, self.params) for n, spec in hybrid.specs.items()}
        if any(law is None for law in laws.values()):
            return  # a slip law that is not d*Fc + Bv*U
        coulomb = {n: fc for n, (fc, _) in laws.items()}
        self.viscous = viscous = {n: bv for n, (_, bv) in laws.items()}
        self.modes = _lazy("linear_modes")(hybrid, values, self.inputs, coulomb, viscous)
        if self.modes is None:
            return
        base = self.modes.sets[frozenset()]
        self.base.states = tuple(sp.Symbol(x) for x in base.states)
        self.base.inputs = tuple(sp.Symbol(u) for u in self.modes.input_names)
        self.input_names = list(self.modes.input_names)  # (in the model's order, not a set's)
        # what the integration loop reads (stepping.run), as _Engine sets it
        self.state_names = tuple(base.states)
        self.output_names = ()
        self.name = s.name
        self.switching = list(hybrid.hybrid)
        self.has_modes = True
        self.model = None
        self.model_loader = lambda: self.symbolic().model
        tree = s.normal_tree()
        probe = _UnitsOf(tree, variables(s, tree))
        self.units = {n: signal_unit(probe, n) for n in self.state_names + tuple(base_inputs)}

    def _new_binding(self, key):
        stuck, dirs = key
        m = self.modes.sets[stuck]
        dfc = self.modes.dfc(stuck, dirs)
        bound = _AffineBound(m.A, m.b(dfc), self.modes.input_vector)
        b = Binding(_LinearMode(m, dfc), key, bound, [])
        self._bindings[key] = b
        self.roles[(key, "u")] = bound
        sliding = [n for n in self.hybrid.hybrid if n not in stuck]
        for name in sliding:
            self.roles[(key, f"velocity:{name}")] = linear_function(
                *m.row(self._names(name)[0], dfc))
        for name in sorted(stuck):
            self.roles[(key, f"force:{name}")] = linear_function(*m.row(self._names(name)[1], dfc))
        _friction_events(self, b, sliding, sorted(stuck))
        return b

    def _role(self, b, role):
        return self.roles[(b.key, role)]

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
                self.roles[k] = None  # the identity (code_entry)
            else:
                P = np.zeros((len(dm.states), len(sm.states)))
                q = np.zeros(len(dm.states))
                for i, s in enumerate(dm.states):
                    if s in sm.states:
                        P[i, sm.states.index(s)] = 1.0
                    else:
                        P[i], q[i] = sm.row(s, src.mode.dfc)
                self._maps[k] = self.roles[k] = linear_function(P, q)
        return self._maps[k]

    def friction_force(self, b, name, t, x):
        if name in b.mode.force_names:
            return float(self._role(b, f"force:{name}")(t, x)[0])
        d = dict(b.key[1])[name]
        U = float(self._role(b, f"velocity:{name}")(t, x)[0])
        return d * self.modes.coulomb[name] + self.viscous[name] * U  # (affine_law)

    def velocity(self, b, name):
        return self._role(b, f"velocity:{name}")

    def input_function(self, b):
        return b.bound.u

    def symbolic(self):
        """The symbolic engine of the same run (derived when first asked)."""
        if self._symbolic is None:
            self._symbolic = _Engine(self.hybrid.system, None, *self.given, self.backend)
        return self._symbolic

    def branch_function(self, b, name):
        sym = self.symbolic()  # (the same states in each mode as the matrices')
        return sym.branch_function(sym.binding(*b.key), name)


class _UnitsOf:
    """What :func:`~lineargraph.sim.result.signal_unit` reads of a model:
    its tree and variables (no expressions)."""

    def __init__(self, tree, variables):
        self.tree, self.variables = tree, variables


class _LinearMode:
    """A linear mode: its matrices, the sliding directions' ``d*Fc``, the
    names of the stuck elements (whose force rows it has)."""

    def __init__(self, matrices, dfc):
        self.matrices = matrices
        self.dfc = dfc
        self.force_names = frozenset(matrices.stuck)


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


# ------------------------------------------- the cache of generated code
def run_key(model, outputs=None, params=None, inputs=None, backend="numpy"):
    """The persistent cache key (:mod:`lineargraph.numeric.cache`) of the
    generated code of a :func:`simulate` run, or None when it is not cached:
    the cache off, a model that is not a System (a StateModel, a closed
    loop: no saved form to key it by), the numba backend, a parameter or
    input that is not plain data (a Python function), or a system of more
    than :data:`CACHED_ELEMENTS` elements.  The key holds the
    system as saved (values, friction data, tree requests), the parameter
    and input values, the outputs, the backend, the package's source hash
    and the Python, numpy, scipy and sympy versions."""
    if not cache.enabled() or not isinstance(model, System) or backend != "numpy":
        return None
    if len(model.elements) > CACHED_ELEMENTS:  # a large network: not cached (CACHED_MATRIX_SIZE)
        return None

    def value(v):
        if isinstance(v, numbers.Real) and not isinstance(v, bool):
            return ["number", repr(float(v))]
        if isinstance(v, str):
            return ["text", v]
        if isinstance(v, sp.Basic):
            return ["expr", sp.srepr(v)]
        raise TypeError

    try:
        request = {
            "what": "generated code of a simulation", "backend": backend,
            "params": sorted([str(k), value(v)] for k, v in dict(params or {}).items()),
            "inputs": sorted([str(k), value(v)] for k, v in dict(inputs or {}).items()),
            "outputs": [sp.srepr(o) if isinstance(o, sp.Basic) else value(o)
                        for o in (outputs or ())],
        }
        return cache.key(model, request)
    except Exception:  # a callable, a value or element with no saved form: not cached
        return None


def symbolic_engine(model, outputs=None, params=None, inputs=None, backend="numpy"):
    """The engine :func:`simulate` derives and generates (what a
    :class:`~lineargraph.sim.stepping.CodeEngine` falls back on for what its
    cache entry does not hold)."""
    return _Engine(model, outputs, params, inputs, backend)


#: cache entries of generated code read in this process: key -> (the entry file's stamp,
#: the entry, its functions executed); read again when the file changes
_READ = {}


#: the largest matrix (entries) the cache of generated code holds: a model
#: with more states than its square root is not cached (its code is matrices)
CACHED_MATRIX_SIZE = 250_000
#: nor a system of more elements than this (saving it to key it would cost more than it saves)
CACHED_ELEMENTS = 1500


class _NotCached(Exception):
    """Something of a run that the cache cannot hold."""


def code_entry(eng):
    """The cache entry of the generated code of engine ``eng`` after a run
    (JSON data, or None when it cannot be cached): for each mode the run
    bound, the source of its right-hand side and Jacobian (or the constant
    matrices of a linear mode) and of every function the run read (the
    event functions, the maps between modes, the friction forces, the
    outputs, the inputs), the event definitions and static limits, the
    event samplings, and the names and units of the result.
    :class:`~lineargraph.sim.stepping.CodeEngine` runs it."""
    if eng.backend != "numpy" or eng.transform is not None or any(
            callable(v) and not isinstance(v, sp.Basic) for v in eng.inputs.values()):
        return None
    functions, ids, keep = [], {}, []

    def fid(fn):
        fn = getattr(fn, "generated", fn)
        if id(fn) not in ids:
            d = function_source(fn)
            if d is None:
                raise _NotCached
            ids[id(fn)] = len(functions)
            functions.append(d)
            keep.append(fn)  # ids stay unique while the entry is made
        return ids[id(fn)]

    try:
        modes = []
        for key, b in eng._bindings.items():
            bound = b.bound
            n = len(eng.state_names)
            if n * n > CACHED_MATRIX_SIZE:  # a large model: its matrices stay out of the cache
                return None
            if bound.affine:
                A, b0, idx, bf = bound.rhs.parts
                A = A.toarray() if hasattr(A, "toarray") else np.asarray(A)
                rhs = {"affine": [A.ravel().tolist(), b0.tolist(),
                                  None if idx is None else idx.tolist(),
                                  None if bf is None else fid(bf)]}
            else:
                rhs = {"function": fid(bound.rhs)}
            if bound.jac_matrix is not None:
                jac = {"matrix": bound.jac_matrix.ravel().tolist(),
                       "shape": list(bound.jac_matrix.shape)}
            else:
                jac = {"function": fid(bound.jac)}
            roles = {}
            for (k, role), g in eng.roles.items():
                if k == key and isinstance(role, str):
                    roles[role] = fid(g._ufun if role == "u" else g)
            modes.append({"key": mode_key_text(key), "rhs": rhs, "jac": jac, "roles": roles,
                          "events": [list(e) for e in getattr(b, "event_specs", ())]})
        maps = [[mode_key_text(k[0]), mode_key_text(k[1]), None if g is None else fid(g)]
                for k, g in eng.roles.items() if not isinstance(k[1], str)]
    except _NotCached:
        return None
    names = eng.state_names + tuple(eng.input_names) + eng.output_names
    probe = SimulationResult([0.0], np.zeros((1, len(eng.state_names))), states=eng.state_names,
                             outputs=eng.output_names, inputs=eng.input_names, model=eng.base)
    return {"name": eng.name, "states": list(eng.state_names), "inputs": list(eng.input_names),
            "outputs": list(eng.output_names), "switching": list(eng.switching),
            "has_modes": eng.has_modes, "units": {n: probe.unit(n) for n in names},
            "static": {n: float(eng.static(n)) for n in eng.switching},
            "sampling": {k: [float(dt), [float(v) for v in br]]
                         for k, (dt, br) in eng.samplings.items()},
            "functions": functions, "bindings": modes, "maps": maps}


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

    Notes
    -----
    With the persistent cache on (:mod:`lineargraph.numeric.cache`; off
    with ``LINEARGRAPH_CACHE=0``), a System simulated with the same values,
    inputs (numbers or expressions), outputs and backend as in an earlier
    run, in any process, runs the code generated then (:func:`code_entry`):
    nothing is derived or generated, and the numbers are those of a run
    without the cache to the last bit.  Its ``model`` and branch variables
    that the entry does not hold are derived on first use.  Not cached:
    callable inputs, a StateModel or closed loop, the numba backend.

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
    opts = dict(method=method, rtol=rtol, atol=atol, max_step=max_step, first_step=first_step,
                t_eval=t_eval, dt=dt, n_points=n_points, max_steps=max_steps,
                max_wall_time=max_wall_time)
    lti = sys.modules.get("lineargraph.numeric.lti")  # (no LTI without its module loaded)
    if lti is not None and isinstance(model, lti.LTI):  # a numeric LTI: as the model of its numbers
        model = model.to_state_model()

    def fresh():
        # a linear system with friction and numbers: its modes as matrices
        return _linear_engine(model, outputs, params, inputs, backend) or _Engine(
            model, outputs, params, inputs, backend)

    k = run_key(model, outputs, params, inputs, backend)
    if k is not None:
        stamp = cache.stamp(k)
        read = _READ.get(k)
        entry, functions = read[1:] if read and read[0] == stamp else (cache.load(k), {})
        if entry is not None:
            try:
                r = run(lambda: CodeEngine(entry, fresh, functions), t_end, x0, **opts)
            except Exception:  # anything the entry lacks, or an error: the run without it
                _READ.pop(k, None)
            else:
                while len(_READ) >= 32:  # the entries read in this process, their code executed
                    _READ.pop(next(iter(_READ)))
                _READ[k] = (stamp, entry, functions)
                return r
    made = []
    r = run(lambda: made.append(fresh()) or made[-1], t_end, x0, **opts)
    if k is not None:
        entry = code_entry(made[0])
        if entry is not None:
            cache.store(k, entry)
    return r

