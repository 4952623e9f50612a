"""Coulomb, static (breakaway), viscous and Stribeck friction as an element.

A friction element (kind ``friction``, :meth:`lineargraph.System.friction`)
is a **through source** branch between a mechanical node and its reference
(``n1 -> n2``) whose element carries its
:class:`~lineargraph.core.elements.Friction` data.  Its
through variable ``F_<name>`` is the force it takes from the node (the
package's sign convention: ``U*F`` is the power it takes in), its across
variable ``U_<name>`` the sliding velocity.  In the plain
:meth:`System.state_model` it stays an ordinary through source: the input
``<name>`` is a constant force drawn from the node (thesis eq. 4.28, where
the Coulomb force ``F_c`` is a source).  :func:`lineargraph.sim.driver.simulate`
sees the friction data and simulates it as a hybrid system:

slip (``U != 0``)
    the element is the through source ``F = d*(Fc + (Fs - Fc)*exp(-(U/vs)^2)) + Bv*U``
    with the sliding direction ``d = +1`` or ``-1`` held fixed while
    sliding (so the right-hand side is smooth inside a mode); the
    Stribeck term is present only if ``vs`` is given.
stick (``U == 0``)
    the same graph with the friction branch replaced by an across source
    of value 0: the velocity is exactly zero, the friction force is the
    constraint force ``F_<name>`` of that model's observed variables.

Events switch between them: sliding -> stick when ``U`` reaches 0 and
``|F| < Fs`` in the stuck model (else the element slides on, in the
direction of ``F``); stick -> slide when ``|F|`` reaches ``Fs``.  Both
models are derived from the same graph, so no hand-written equation is
involved and the step count does not blow up near ``U = 0`` (no
chattering, no ``DUm`` band as in the thesis' code).  The event functions
depend on the inputs, so they are sampled at the inputs' time scale in
every mode, also in a stuck mode without states, and a crossing (or a
crossing and return) between two samples is located
(:func:`lineargraph.sim.driver.event_resolution` states the resolution).

``smooth=eps`` replaces all of this by the smooth law
``F = Fc*tanh(U/eps) + Bv*U`` (+ Stribeck): an *approximation*, a plain
ODE without events, which never truly sticks (under a net force below
``Fs`` it creeps at a velocity of order ``eps*F/Fc``).

Parameter names (for ``simulate(..., params={...})``): the Coulomb level is
the source's own name (its input value), the others are
``<name>_static``, ``<name>_viscous`` and ``<name>_vs``.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("block"); s.force_source("F", "v", value=0.0); s.mass("m", "v", value=1.0)
>>> lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0)
>>> sorted(lg.friction.elements(s))
['Ffr']
>>> s.state_model().inputs
(F, Ffr)
"""

from dataclasses import dataclass, fields
import numbers
from types import MappingProxyType

import sympy as sp

from .._api import expect, check_kwargs, checked_arguments
from ..exceptions import ModelError, ParameterError, TreeError
from ..core.model import ComputedOnRead, TidyOnRead
from ..core.classification import variables
from ..numeric import cache
from ..core.reduction import StateModel, state_model
from ..core.classification import derivative_symbol
from ..core.arguments import expect_system

__all__ = ["FrictionSpec", "attach", "mark", "elements", "limits", "HybridModel",
           "friction_law"]


@dataclass(frozen=True)
class FrictionSpec:
    """Friction data of one element (values in SI units).

    Attributes
    ----------
    name : str
        The element (through source) name; also the Coulomb level's name.
    coulomb : float
        Coulomb (kinetic) friction force ``Fc``, N (or N*m rotational).
    static : float
        Breakaway limit ``Fs >= Fc``.
    viscous : float
        Viscous coefficient ``Bv`` (0 for none).
    stribeck_velocity : float or None
        Stribeck velocity ``vs``; None for no Stribeck term.
    smooth : float or None
        Velocity scale of the tanh approximation; None for the hybrid
        (exact) stick-slip simulation.
    """

    name: str
    coulomb: float
    static: float
    viscous: float = 0.0
    stribeck_velocity: float | None = None
    smooth: float | None = None

    def parameter_values(self):
        """The friction parameters by name."""
        out = {self.name: self.coulomb, f"{self.name}_static": self.static}
        if self.viscous:
            out[f"{self.name}_viscous"] = self.viscous
        if self.stribeck_velocity is not None:
            out[f"{self.name}_vs"] = self.stribeck_velocity
        if self.smooth is not None:
            out[f"{self.name}_eps"] = self.smooth
        return out


def attach(system, name, node, n2=None, *, Fc, Fs=None, Bv=0.0, vs=None, smooth=None, **kwargs):
    """Attach a friction element to a mechanical node.

    Parameters
    ----------
    system : System
    name : str
        Element name (the branch ``node -> n2``; variables ``U_<name>``,
        ``F_<name>``).
    node : str
        The moving node (translational or rotational).
    n2 : str, optional
        The surface it rubs on (default: the domain's reference node).
    Fc : float
        Coulomb friction force (N, or N*m for a rotational node).
    Fs : float, optional
        Static (breakaway) limit, ``Fs >= Fc`` (default ``Fc``).
    Bv : float, optional
        Viscous coefficient (N*s/m), default 0.
    vs : float, optional
        Stribeck velocity (m/s): the force falls from ``Fs`` at rest to
        ``Fc`` as ``exp(-(U/vs)^2)``.
    smooth : float, optional
        Use the smooth approximation ``Fc*tanh(U/smooth)`` instead of the
        exact stick-slip (documented approximation: no true sticking).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.mass("m", "v", value=1.0)
    >>> lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=1.5, Bv=0.1)
    >>> lg.friction.elements(s)["Ffr"].static
    1.5
    """
    expect_system(system, attach)
    check_kwargs(attach, kwargs)
    if not isinstance(Fc, numbers.Real) or isinstance(Fc, bool):
        raise ParameterError(f"friction {name!r}: Fc must be a finite number, got {Fc!r}")
    system.friction(name, node, n2, Fc, Fs=Fs, Bv=Bv, vs=vs, smooth=smooth)


def mark(system, name, *, Fs=None, Bv=0.0, vs=None, smooth=None, **kwargs):
    """Make the existing through source ``name`` a friction element whose
    Coulomb level is the source's value.

    Parameters
    ----------
    system : System
        The system.
    name : str
        An existing through source of ``system``.
    Fs : float, optional
        Static (breakaway) level (default: the Coulomb level).
    Bv : float
        Viscous coefficient.
    vs : float, optional
        Stribeck velocity.
    smooth : float, optional
        Velocity scale of a smooth (tanh) law instead of hybrid stick/slip.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.mass("m", "v", value=1.0); s.through_source("Fc", "v", "gnd_t", 2.0)
    >>> lg.friction.mark(s, "Fc", Fs=2.5)
    >>> lg.friction.elements(s)["Fc"].coulomb
    2.0
    """
    expect_system(system, mark)
    check_kwargs(mark, kwargs)
    system.set_friction(name, Fs=Fs, Bv=Bv, vs=vs, smooth=smooth)


@checked_arguments
def elements(system):
    """The friction elements of ``system``: a dict name -> :class:`FrictionSpec`
    (their element data, with the Coulomb level resolved).

    Parameters
    ----------
    system : System
        The system.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.mass("m", "v", value=1.0); s.friction("Ffr", "v", value=2.0, Bv=0.5)
    >>> elements(s)["Ffr"]
    FrictionSpec(name='Ffr', coulomb=2.0, static=2.0, viscous=0.5, stribeck_velocity=None, smooth=None)
    """
    expect_system(system, elements)
    out = {}
    for name, el in system.elements.items():
        if el.friction is None:
            continue
        fc = system.coulomb_level(name)
        if fc is None:
            raise ParameterError(f"friction {name!r}: the Coulomb level (input {name}) has no "
                                 "numeric value")
        f = el.friction
        out[name] = FrictionSpec(name, fc, f.static_limit(name, fc), f.viscous,
                                 f.stribeck_velocity, f.smooth)
    return out


@checked_arguments
def limits(system, params):
    """The Coulomb level and static limit of every friction element of
    ``system`` with the values ``params`` (by name: ``Ffr``,
    ``Ffr_static``) overriding the declared ones, checked ``Fs >= Fc``.

    A static limit that was not declared follows the Coulomb level.

    Parameters
    ----------
    system : System
        The system.
    params : mapping
        Values by name overriding the declared ones.

    Returns
    -------
    dict
        Element name -> ``(Fc, Fs)``.

    Raises
    ------
    ParameterError
        Naming the element when the static limit is below the Coulomb level.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.mass("m", "v", value=1.0); s.friction("Ffr", "v", value=2.0, Fs=3.0)
    >>> limits(s, {"Ffr": 2.5})
    {'Ffr': (2.5, 3.0)}
    >>> limits(s, {"Ffr": 4.0})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: friction 'Ffr': static limit Ffr_static=3 is below the Coulomb level Ffr=4
    """
    expect_system(system, limits)
    out = {}
    for n, spec in elements(system).items():
        fc = float(params.get(n, spec.coulomb))
        key = f"{n}_static"
        if key in params:
            fs = float(params[key])
        elif system.elements[n].friction.static is None:
            fs = fc
        else:
            fs = spec.static
        if fs < fc:
            raise ParameterError(f"friction {n!r}: static limit {key}={fs:g} is below the "
                                 f"Coulomb level {n}={fc:g}")
        out[n] = (fc, fs)
    return out


@checked_arguments
def friction_law(spec, U, direction):
    """The slip law ``F(U)`` of ``spec`` in symbols (direction a symbol or
    +-1): ``d*(Fc + (Fs-Fc)*exp(-(U/vs)^2)) + Bv*U``; with ``smooth`` the
    direction is replaced by ``tanh(U/eps)``.

    Parameters
    ----------
    spec : FrictionSpec
        The friction data.
    U : sympy expression
        The slip velocity.
    direction : sympy expression or int
        The sign of the motion.

    Examples
    --------
    >>> import sympy as sp
    >>> spec = FrictionSpec("Ffr", 1.0, 1.0, 0.5)
    >>> friction_law(spec, sp.Symbol("U"), 1)
    Ffr + Ffr_viscous*U
    """
    expect(spec, FrictionSpec, friction_law, "spec")
    n = spec.name
    Fc = sp.Symbol(n)
    level = Fc
    if spec.stribeck_velocity is not None:
        level = Fc + (sp.Symbol(f"{n}_static") - Fc) * sp.exp(-(U / sp.Symbol(f"{n}_vs")) ** 2)
    d = sp.tanh(U / sp.Symbol(f"{n}_eps")) if spec.smooth is not None else direction
    law = d * level
    if spec.viscous:
        law += sp.Symbol(f"{n}_viscous") * U
    return law


def _replace(model, **changes):
    d = {f.name: getattr(model, f.name) for f in fields(StateModel)}
    d.update(changes)
    return StateModel(**d)


class _Substituted(ComputedOnRead):
    """A mode's observed expressions: the base model's (tidied on read)
    with the friction substitution applied, each when first read."""

    __slots__ = ("substitution",)

    def __init__(self, raw, substitution):
        super().__init__(raw, lambda e: e.xreplace(substitution))
        self.substitution = substitution


@dataclass
class Mode:
    """One mode of a hybrid model: which elements stick, its state model."""

    stuck: frozenset
    model: StateModel
    velocity: dict  # slipping element -> expression of U
    force: dict  # stuck element -> expression of F (constraint force)


class HybridModel:
    """The modes of a system with friction elements, derived on demand.

    ``HybridModel(system, transform=None)``: ``transform`` (a function
    StateModel -> StateModel, e.g. closing a control loop) is applied to
    every mode's model.  ``mode(stuck)`` returns the :class:`Mode` with the
    elements in ``stuck`` stuck and the others sliding (their direction is
    the parameter ``<name>_dir``).
    """

    def __init__(self, system, transform=None, outputs=None):
        self.system = system
        self.transform = transform
        self.outputs = tuple(outputs or ())
        self.specs = elements(system)
        self.smooth = {n for n, s in self.specs.items() if s.smooth is not None}
        self.hybrid = [n for n in self.specs if n not in self.smooth]
        self._modes = {}

    def parameter_values(self):
        out = {}
        for s in self.specs.values():
            out.update(s.parameter_values())
        return out

    def mode(self, stuck=frozenset()):
        stuck = frozenset(stuck)
        if stuck not in self._modes:
            self._modes[stuck] = self._cached_derive(stuck)
        return self._modes[stuck]

    def _cache_key(self, stuck):
        """The persistent cache key of a mode (None: not cached, as for a
        ``transform``, a Python function)."""
        if self.transform is not None or not cache.enabled():
            return None
        return cache.key(self.system, {"what": "friction mode", "stuck": sorted(stuck),
                                       "outputs": [str(o) for o in self.outputs]})

    def _cached_derive(self, stuck):
        """The mode from the persistent cache (:mod:`lineargraph.numeric.cache`)
        or derived (and stored)."""
        k = self._cache_key(stuck)
        if k is None:
            return self._derive(stuck)
        data = cache.load(k)
        if data is not None:
            try:
                return self._load_mode(stuck, data)
            except Exception:  # a damaged entry of any kind: derive again
                pass
        mode = self._derive(stuck)
        data = self._dump_mode(mode)
        if data is not None:
            cache.store(k, data)
        return mode

    def _stuck_system(self, stuck):
        """The system with the elements in ``stuck`` replaced by across
        sources of value 0, and its normal tree."""
        s = self.system.copy()
        for name in self.hybrid:
            if name in stuck:
                u, v, d = s.branch(name)
                s.remove(name)
                s.across_source(name, u, v, 0.0, domain=d["domain"])
        try:
            return s, s.normal_tree()
        except TreeError:
            s.keep_in_tree = []
            try:
                return s, s.normal_tree()
            except TreeError as exc:
                raise ModelError(f"friction: the stuck model ({', '.join(sorted(stuck))}) "
                                 f"cannot be derived: {exc}") from None

    def _stuck_model(self, stuck):
        """The state model with the elements in ``stuck`` stuck (cached on
        the system, so dropped when it changes)."""
        s, tree = self._stuck_system(stuck)
        try:
            # a stuck element is an across source of value 0: never another value,
            # so a mass it makes dependent (two bodies stuck together) needs no
            # derivative of an input
            return state_model(s, tree, constant_inputs=stuck)
        except TreeError as exc:
            raise ModelError(f"friction: the stuck model ({', '.join(sorted(stuck))}) "
                             f"cannot be derived: {exc}") from None

    # ----------------------------------------------- persistent cache entries
    def _dump_mode(self, mode):
        """A mode as JSON data (expressions as text), or None when it holds
        something that is not plain data (a Python function as an input)."""
        m = mode.model
        obs = m.observed
        if not (isinstance(obs, _Substituted) and isinstance(obs._raw, TidyOnRead)):
            return None
        d = cache.dump_expr
        ivals = {}
        for k, v in m.input_values.items():
            if isinstance(v, sp.Basic):
                ivals[k] = ["expr", d(v)]
            elif isinstance(v, numbers.Real) and not isinstance(v, bool):
                ivals[k] = ["number", float(v)]
            else:
                return None
        values = {}
        for k, v in m.values.items():
            if not isinstance(v, numbers.Real) or isinstance(v, bool):
                return None
            values[k] = float(v)
        return {
            "stuck": sorted(mode.stuck), "name": m.name,
            "states": [d(x) for x in m.states], "state_branches": list(m.state_branches),
            "inputs": [d(u) for u in m.inputs], "parameters": [d(p) for p in m.parameters],
            "rhs": [d(e) for e in m.rhs], "outputs": [d(y) for y in m.outputs],
            "output_exprs": [d(e) for e in m.output_exprs],
            "values": values, "input_values": ivals,
            "base_observed": [[d(k), d(e)] for k, e in obs._raw._raw.items()],
            "substitution": [[d(k), d(e)] for k, e in obs.substitution.items()],
            "velocity": {n: d(e) for n, e in mode.velocity.items()},
            "force": {n: d(e) for n, e in mode.force.items()},
        }

    def _load_mode(self, stuck, data):
        """The :class:`Mode` of a cache entry (the tree and variables from
        the graph, which costs no algebra)."""
        ld = cache.load_expr
        if sorted(stuck) != data["stuck"]:
            raise ValueError("another mode")
        if stuck:
            system, tree = self._stuck_system(stuck)
        else:
            system, tree = self.system, self.system.normal_tree()
        sub = {ld(k): ld(e) for k, e in data["substitution"]}
        base_obs = TidyOnRead({ld(k): ld(e) for k, e in data["base_observed"]})
        observed = _Substituted(base_obs, sub)
        ivals = {k: (ld(v) if kind == "expr" else v) for k, (kind, v) in data["input_values"].items()}
        m = StateModel(
            name=data["name"], states=tuple(ld(x) for x in data["states"]),
            state_branches=tuple(data["state_branches"]),
            inputs=tuple(ld(u) for u in data["inputs"]),
            parameters=tuple(ld(p) for p in data["parameters"]),
            rhs=tuple(ld(e) for e in data["rhs"]), outputs=tuple(ld(y) for y in data["outputs"]),
            output_exprs=tuple(ld(e) for e in data["output_exprs"]), observed=observed,
            values=MappingProxyType(dict(data["values"])), input_values=MappingProxyType(ivals),
            tree=tree, variables=variables(system, tree), rules=system.parameter_rules())
        return Mode(stuck, m, {n: ld(e) for n, e in data["velocity"].items()},
                    {n: ld(e) for n, e in data["force"].items()})

    def _derive(self, stuck):
        s = self.system
        if stuck:
            base = s.cached(("stuck", tuple(s.keep_in_tree), tuple(s.keep_in_links), stuck),
                             lambda: self._stuck_model(stuck))
        else:
            base = s.state_model()
        obs = base.observed  # lazy: only the variables read here are simplified
        sub = {}
        vel = {}
        for name in self.specs:
            if name in stuck:
                sub[sp.Symbol(name)] = sp.Integer(0)
                sub[derivative_symbol(sp.Symbol(name))] = sp.Integer(0)
        for name, spec in self.specs.items():
            if name in stuck:
                continue
            U = obs[sp.Symbol(f"{self._across_prefix(name)}_{name}")]
            if U.free_symbols & {sp.Symbol(n) for n in self.specs}:
                raise ModelError(
                    f"friction {name!r}: the sliding velocity depends on a friction force "
                    "(no mass or inertia on its node); attach a mass to the node")
            vel[name] = U
            sub[sp.Symbol(name)] = friction_law(spec, U, sp.Symbol(f"{name}_dir"))

        def r(e):
            return e.xreplace(sub)

        rhs = tuple(r(e) for e in base.rhs)
        observed = _Substituted(obs, sub)
        values = dict(base.values)
        for name, spec in self.specs.items():
            for k, v in spec.parameter_values().items():
                values[k] = v
        params = self._mode_parameters(base, rhs, sub, observed)
        fr = {sp.Symbol(n) for n in self.specs}
        inputs = tuple(u for u in base.inputs if u not in fr)
        params -= set(base.states) | set(inputs) | {sp.Symbol("t")}
        params = {p for p in params if not p.name.endswith("/dt")}
        for name in self.specs:
            if name not in stuck and name in self.hybrid:
                values[f"{name}_dir"] = 1.0
        force = {}
        for name in stuck:
            force[name] = observed[sp.Symbol(f"{self._through_prefix(name)}_{name}")]
        m = _replace(base, rhs=rhs, inputs=inputs,
                     parameters=tuple(sorted(params, key=lambda x: x.name)),
                     observed=observed,
                     values=type(base.values)({k: v for k, v in values.items()
                                               if sp.Symbol(k) in params}),
                     input_values=type(base.input_values)(
                         {k: v for k, v in base.input_values.items()
                          if sp.Symbol(k) in set(inputs)}),
                     outputs=(), output_exprs=())
        if self.outputs:
            m = m.with_outputs(self.outputs)
        if self.transform is not None:
            m = self.transform(m)
        return Mode(stuck, m, vel, force)

    def _mode_parameters(self, base, rhs, sub, observed):
        """The free symbols of the mode's right-hand side and observed
        expressions (before the states, inputs and derivatives are taken
        out), reading as few observed expressions as possible.

        ``base.parameters`` already holds every symbol of the base model's
        observed expressions but its states, inputs, ``t`` and input
        derivatives; the substitution ``sub`` maps only friction inputs (and
        their derivatives) to expressions, so the mode's observed expressions
        add exactly the symbols of the law of each friction input that occurs
        in them.  A friction input occurs in its own through variable (the
        source's value); only when it does not is every observed expression
        read.
        """
        params = set(base.parameters)
        for e in rhs:
            params |= e.free_symbols
        for s, law in sub.items():
            if not law.free_symbols:
                continue  # a stuck element's input (and its derivative): 0
            own = sp.Symbol(f"{self._through_prefix(s.name)}_{s.name}")
            if own in base.observed and s in base.observed[own].free_symbols:
                params |= law.free_symbols
            else:  # not met here: read them all (exact, slower)
                for e in observed.values():
                    params |= e.free_symbols
                break
        return params

    def _across_prefix(self, name):
        d = self.system.branch(name)[2]["domain"]
        return "U" if d == "translational" else "Omega"

    def _through_prefix(self, name):
        d = self.system.branch(name)[2]["domain"]
        return "F" if d == "translational" else "T"
