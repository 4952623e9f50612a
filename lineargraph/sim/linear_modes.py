"""The stick-slip modes of a linear system with friction as matrices.

When every parameter and input of a run has a number, the friction laws
are ``F = d*Fc + Bv*U`` (no Stribeck term, no smooth law) and every other
element is linear, each mode of :class:`lineargraph.sim.friction.HybridModel`
is ``x' = A x + b`` with constant ``A`` and ``b``, and every branch
variable a mode needs (a sliding velocity, a stuck element's constraint
force, a state of another mode) is a row ``c @ x + d``.  They follow from
the numeric fast path (:func:`lineargraph.numeric.fastpath.numeric_state_space`,
no sympy algebra) of the system and of each stuck system (the stuck
elements replaced by across sources of value 0, as
:meth:`HybridModel._stuck_system` does), with the friction law folded into
the matrices:

* a sliding element's force ``f = d*Fc + Bv*U`` with ``U = Cu x + Du u``
  gives ``A + B_f Bv Cu`` and ``b = B u + B_f (d Fc + Bv Du u)``;
* a stuck element's input (an across source of value 0) has the value 0
  and a zero derivative (``constant_inputs``).

:func:`linear_modes` returns None when a system is not covered (the
symbolic path then derives the modes); the results agree with the symbolic
path's to rounding.
"""

import functools
from itertools import combinations

import numpy as np
import sympy as sp

from ..core.domains import DOMAINS
from .._api import checked_arguments
from ..exceptions import LineargraphError
from ..numeric.fastpath import numeric_state_space
from .friction import friction_law

__all__ = ["MAX_ELEMENTS", "LinearModes", "linear_modes"]

#: Most friction elements whose modes are built as matrices (every stuck
#: set is built at once: 2**n of them); more go the symbolic way.
MAX_ELEMENTS = 3


class _StuckSet:
    """The matrices of one stuck set: ``x' = A x + b0 + Bf (d*Fc)`` and the
    rows ``y = C x + y0 + Df (d*Fc)`` by name."""

    def __init__(self, stuck, states, inputs, A, b0, Bf, rows, C, y0, Df):
        self.stuck = stuck
        self.states = states
        self.inputs = inputs
        self.A, self.b0, self.Bf = A, b0, Bf
        self.rows, self.C, self.y0, self.Df = rows, C, y0, Df

    def b(self, dfc):
        """The constant term of ``x'`` for the sliding forces ``dfc = d*Fc``."""
        return self.b0 + self.Bf @ dfc

    def row(self, name, dfc):
        """``(c, d)`` of branch variable ``name``: its value is ``c @ x + d``."""
        i = self.rows[name]
        return self.C[i], float(self.y0[i] + self.Df[i] @ dfc)


class LinearModes:
    """Every stuck set of a hybrid model as matrices (see the module
    docstring); ``sliding`` are the hybrid friction elements in order."""

    def __init__(self, sets, sliding, coulomb, input_names, input_vector):
        self.sets = sets
        self.sliding = sliding
        self.coulomb = coulomb
        self.input_names = input_names
        self.input_vector = input_vector

    def dfc(self, stuck, dirs):
        """The vector ``d*Fc`` of the elements sliding in ``stuck``'s set."""
        dirs = dict(dirs)
        return np.array([dirs[n] * self.coulomb[n] for n in self.sliding if n not in stuck],
                        dtype=float)


def _names(system, name):
    dom = DOMAINS[system.branch(name)[2]["domain"]]
    return dom.across_name(name), dom.through_name(name)


def affine_law(spec, values):
    """The Coulomb level and viscous coefficient ``(Fc, Bv)`` of the slip law
    of ``spec`` (:func:`lineargraph.sim.friction.friction_law`, the one
    place the law is written) with the numbers ``values`` (name to value:
    the friction parameters ``<name>``, ``<name>_viscous``), when the law is
    ``d*Fc + Bv*U`` in the direction ``d`` and the slip velocity ``U``;
    None for a law that is not (Stribeck, smooth).

    >>> from lineargraph.sim.friction import FrictionSpec
    >>> affine_law(FrictionSpec("Ffr", 2.0, 3.0, 0.1), {"Ffr": 2.5})
    (2.5, 0.1)
    >>> affine_law(FrictionSpec("Ffr", 2.0, 3.0, 0.1, stribeck_velocity=0.01), {}) is None
    True
    """
    coefficients = _law_coefficients(spec)
    if coefficients is None:
        return None
    n = spec.name
    sub = {sp.Symbol(n): sp.Float(values.get(n, spec.coulomb)),
           sp.Symbol(f"{n}_viscous"): sp.Float(values.get(f"{n}_viscous", spec.viscous))}
    fc, bv = (c.xreplace(sub) for c in coefficients)
    if fc.free_symbols or bv.free_symbols:
        return None
    return float(fc), float(bv)


@functools.lru_cache(maxsize=256)
def _law_coefficients(spec):
    """The symbolic ``(Fc, Bv)`` of the slip law of ``spec`` when it is
    ``d*Fc + Bv*U`` (None otherwise), derived once per friction data (not
    on every simulation).

    With both partial derivatives free of ``U`` and ``d``, ``law - Fc*d -
    Bv*U`` has a zero gradient: it is the constant ``law(U=0, d=0)``, so the
    law is ``d*Fc + Bv*U`` exactly when that is 0 (read by substitution: no
    sum is built and simplified, whose first one in a process makes sympy
    import its tensor module, some 50 ms)."""
    U, d = sp.Dummy("U"), sp.Dummy("d")
    law = friction_law(spec, U, d)
    fc, bv = law.diff(d), law.diff(U)
    if (fc.free_symbols | bv.free_symbols) & {U, d} or law.xreplace({U: 0, d: 0}) != 0:
        return None
    return fc, bv


@checked_arguments
def linear_modes(hybrid, values, inputs, coulomb, viscous):
    """Every stuck set of ``hybrid`` as matrices, or None when a mode is not
    linear or the numeric fast path does not derive it.

    Parameters
    ----------
    hybrid : lineargraph.sim.friction.HybridModel
        The modes of a system with friction (no transform, no outputs).
    values : dict
        Parameter values by name (the system's parameters).
    inputs : dict
        Constant values of the inputs other than the friction forces.
    coulomb, viscous : dict
        The Coulomb level and the viscous coefficient of each friction
        element.

    Returns
    -------
    LinearModes or None
        ``sets[stuck]``: the matrices of the mode with the elements in
        ``stuck`` stuck (``A``, ``b(dfc)`` and the rows ``row(name, dfc)``
        of the branch variables the modes need; ``dfc = dfc(stuck, dirs)``).

    Examples
    --------
    A block pulled by a force of 2.5 N against Coulomb friction of 2 N:
    sliding forward, ``m v' = 2.5 - 2 - 0.1 v``; stuck, no state.

    >>> import lineargraph as lg
    >>> from lineargraph.sim.friction import HybridModel
    >>> s = lg.System(); s.force_source("F", "v", value=2.5); s.mass("m", "v", value=1.0)
    >>> lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.1)
    >>> lm = linear_modes(HybridModel(s), {"m": 1.0}, {"F": 2.5}, {"Ffr": 2.0}, {"Ffr": 0.1})
    >>> slip = lm.sets[frozenset()]
    >>> slip.states, slip.A, slip.b(lm.dfc(frozenset(), {"Ffr": 1.0}))
    (('U_m',), array([[-0.1]]), array([0.5]))
    >>> lm.sets[frozenset({"Ffr"})].states
    ()
    """
    names = list(hybrid.hybrid)
    if len(names) > MAX_ELEMENTS or hybrid.smooth or any(
            hybrid.specs[n].stribeck_velocity is not None for n in names):
        return None
    try:
        sets = {}
        base_states = None
        for k in range(len(names) + 1):
            for stuck in combinations(names, k):
                stuck = frozenset(stuck)
                sets[stuck] = _stuck_set(hybrid, stuck, values, inputs, coulomb, viscous,
                                         base_states)
                if not stuck:
                    base_states = sets[stuck].states
        extra = sorted({s for m in sets.values() for s in m.states} - set(base_states))
        if extra:  # a stuck state the sliding model has not: read it there too
            sets[frozenset()] = _stuck_set(hybrid, frozenset(), values, inputs, coulomb,
                                           viscous, extra)
    except _NotLinear:
        return None
    except LineargraphError:  # the symbolic path says what is wrong
        return None
    fr = set(hybrid.specs)
    base_inputs = tuple(u for u in sets[frozenset()].inputs if u not in fr)
    return LinearModes(sets, names, coulomb, base_inputs,
                       np.array([float(inputs[u]) for u in base_inputs], dtype=float))


class _NotLinear(Exception):
    """A mode the matrices do not cover."""


def _stuck_set(hybrid, stuck, values, inputs, coulomb, viscous, other_states):
    system = hybrid.system
    if stuck:
        system, _ = hybrid._stuck_system(stuck)
    sliding = [n for n in hybrid.hybrid if n not in stuck]
    outputs = [_names(system, n)[0] for n in sliding] + [_names(system, n)[1] for n in stuck]
    outputs += [s for s in (other_states or ()) if s not in outputs]
    lti = numeric_state_space(system, outputs, dict(values), sparse=False,
                              constant_inputs=stuck)
    us = list(lti.inputs)
    fr = set(hybrid.specs)
    J = [us.index(n) for n in sliding]
    uvec = np.array([0.0 if u in fr else float(inputs[u]) for u in us], dtype=float)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (lti.A, lti.B, lti.C, lti.D))
    nU = len(sliding)
    Uc, Ud = C[:nU], D[:nU]
    if nU and np.any(Ud[:, [us.index(n) for n in fr if n in us]] != 0.0):
        raise _NotLinear  # a sliding velocity depends on a friction force: the symbolic error
    bv = np.array([float(viscous[n]) for n in sliding], dtype=float)
    BJ, DJ = B[:, J], D[:, J]
    # f = d*Fc + Bv*(Uc x + Ud u): folded into the matrices
    A = A + BJ @ (bv[:, None] * Uc)
    C = C + DJ @ (bv[:, None] * Uc)
    fv = bv * (Ud @ uvec)
    b0 = B @ uvec + BJ @ fv
    y0 = D @ uvec + DJ @ fv
    return _StuckSet(stuck, tuple(lti.states), tuple(us), A, b0, BJ,
                     {o: i for i, o in enumerate(lti.outputs)}, C, y0, DJ)
