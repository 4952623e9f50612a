"""Parametric systems: RLC ladders and mass-spring-damper chains of any
size, and the DC-motor drive train the thesis models share.

The ladders and chains are used by the scale tests and the derivation
benchmarks, and are handy to try the numeric fast path
(:mod:`lineargraph.numeric.fastpath`) on large networks;
:func:`dc_motor_drive` is the motor, gear and rack-and-pinion part of the
models in ``models/``.

Examples
--------
>>> from lineargraph.core.generators import rlc_ladder, msd_chain
>>> s = rlc_ladder(2)
>>> s.state_model().states
(i_L1, V_C1, i_L2, V_C2)
>>> msd_chain(3).normal_tree().order
6
"""

import random

from .._api import checked_arguments
from ..exceptions import ParameterError
from .components import dc_motor, rack_and_pinion
from .system import System
from .tree import gc_paused
from .arguments import expect_system

__all__ = ["rlc_ladder", "msd_chain", "dc_motor_drive"]


def _check(n, values, seed):
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ParameterError(f"number of sections n must be a positive int, got {n!r}")
    if values not in (None, "random", "unit"):
        raise ParameterError(f"values must be None, 'unit' or 'random', got {values!r}")
    return random.Random(seed)


@checked_arguments
def rlc_ladder(n, *, values="random", seed=0):
    """An ``n``-section RLC ladder: a voltage source ``Vs`` at the input,
    per section ``k`` a series resistor ``Rk`` and inductor ``Lk`` and a
    shunt capacitor ``Ck``.

    Parameters
    ----------
    n : int
        Number of sections (``2 n`` states).
    values : {"random", "unit", None}
        Parameter values: random in [0.5, 2] (seeded), all 1, or none
        (purely symbolic).
    seed : int
        Seed of the random values.

    Returns
    -------
    System

    Examples
    --------
    >>> rlc_ladder(1, values="unit").state_model().A
    Matrix([
    [-R1/L1, -1/L1],
    [  1/C1,     0]])
    """
    rng = _check(n, values, seed)
    with gc_paused():  # many small long-lived objects: the collector's passes would grow as N^2
        return _rlc_ladder(n, values, rng)


def _rlc_ladder(n, values, rng):
    s = System(f"RLC ladder ({n} sections)")
    s.voltage_source("Vs", "n0", value=1.0 if values is not None else None)
    for k in range(1, n + 1):
        vals = [None] * 3 if values is None else (
            [1.0] * 3 if values == "unit" else [rng.uniform(0.5, 2.0) for _ in range(3)])
        s.resistor(f"R{k}", f"n{k - 1}", f"a{k}", vals[0])
        s.inductor(f"L{k}", f"a{k}", f"n{k}", vals[1])
        s.capacitor(f"C{k}", f"n{k}", value=vals[2])
    return s


@checked_arguments
def msd_chain(n, *, values="random", seed=0):
    """An ``n``-mass chain: a force source ``Fs`` on the first mass, each
    mass ``mk`` joined to the previous one (the first to the wall) by a
    spring ``kk`` and a damper ``bk`` in parallel.

    Parameters and returns as :func:`rlc_ladder` (``2 n`` states).

    Parameters
    ----------
    n : int
        Number of masses.
    values : {"random", "unit", None}
        The stored parameter values: random (seeded), all 1, or none (symbolic).
    seed : int
        Seed of the random values.

    Examples
    --------
    >>> msd_chain(1, values="unit").state_model().rhs
    (-F_k1/m1 + Fs/m1 - U_m1*b1/m1, U_m1*k1)
    """
    rng = _check(n, values, seed)
    with gc_paused():
        return _msd_chain(n, values, rng)


def _msd_chain(n, values, rng):
    s = System(f"mass-spring-damper chain ({n} masses)")
    s.force_source("Fs", "v1", value=1.0 if values is not None else None)
    for k in range(1, n + 1):
        vals = [None] * 3 if values is None else (
            [1.0] * 3 if values == "unit" else [rng.uniform(0.5, 2.0) for _ in range(3)])
        prev = "gnd_t" if k == 1 else f"v{k - 1}"
        s.mass(f"m{k}", f"v{k}", value=vals[0])
        s.spring(f"k{k}", f"v{k}", prev, vals[1])
        s.damper(f"b{k}", f"v{k}", prev, vals[2])
    return s


@checked_arguments
def dc_motor_drive(system, rack="v", *, damper_first=False):
    """Declare on ``system`` a DC motor driving a rack through a gear and a
    rack and pinion (thesis chapter 3, the drive of chapters 4 and 6).

    Elements, in this order (parameter symbols are the element names
    unless given):

    ==========  ==============================  ==========================  ========
    element     kind                            nodes                       symbol
    ==========  ==============================  ==========================  ========
    ``Vs``      voltage source                  ``a`` -> ``gnd_e``          ``Vs``
    ``R``       resistor (terminal resistance)  ``a`` -> ``b``              ``R``
    ``L``       inductor (terminal inductance)  ``b`` -> ``c``              ``L``
    ``motor``   transformer, ``V = Kt*Omega``,  ``(c, gnd_e)``,             ``Kt``
                ``T = Kt*i``                    ``(w1, gnd_r)``
    ``J1``      inertia (rotor)                 ``w1``                      ``J1``
    ``B1``      rotational damper (rotor)       ``w1``                      ``B1``
    ``gear``    transformer, ``Omega_1 =        ``(w1, gnd_r)``,            ``n``
                n*Omega_2``                     ``(w2, gnd_r)``
    ``J2``      inertia (pinion)                ``w2``                      ``J2``
    ``B2``      rotational damper (pinion)      ``w2``                      ``B2``
    ``rack``    transformer, ``U = rho*Omega``  ``(rack, gnd_t)``,          ``rho``
                                                ``(w2, gnd_r)``
    ==========  ==============================  ==========================  ========

    The drive is a composition of the component library
    (:mod:`lineargraph.core.components`): the source ``Vs``, a
    :func:`~lineargraph.core.components.dc_motor` included as the group
    ``motor`` (its rotor ``J``, ``B`` renamed ``J1``, ``B1``), the gear, and
    a :func:`~lineargraph.core.components.rack_and_pinion` as the group
    ``pinion`` (``J2``, ``B2``).  The caller adds the load on the rack's
    node (a mass, a spring ...) and the values.  ``B1`` is declared before ``J1`` with ``damper_first``:
    the order of declaration orders the branches, and so the listing of
    the normal tree and of the links (thesis chapter 4 declares ``B1``
    first).

    Parameters
    ----------
    system : System
        The system to declare the drive on (changed in place).
    rack : str
        The translational node of the rack.
    damper_first : bool
        Declare the rotor damper ``B1`` before the rotor inertia ``J1``.

    Returns
    -------
    System
        ``system``.

    Examples
    --------
    The drive with a rack mass ``m`` (thesis chapter 3): the gear and the
    rack and pinion tie the three storage elements to one state.

    >>> from lineargraph import System
    >>> s = dc_motor_drive(System("drive"), rack="v")
    >>> s.mass("m", "v")
    >>> list(s.elements), s.state_model().states
    (['Vs', 'R', 'L', 'motor', 'J1', 'B1', 'gear', 'J2', 'B2', 'rack', 'm'], (i_L, Omega_J2))
    """
    expect_system(system, dc_motor_drive)
    if not isinstance(damper_first, bool):
        raise ParameterError(f"dc_motor_drive: damper_first must be True or False, got {damper_first!r}")
    system.voltage_source("Vs", "a", "gnd_e")
    system.include(dc_motor(damper_first=damper_first), connect={"pos": "a", "shaft": "w1"},
                   rename={"J": "J1", "B": "B1"}, group="motor")
    system.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")  # Omega_1 = n*Omega_2
    system.include(rack_and_pinion(), connect={"shaft": "w2", "rack": rack},
                   rename={"J": "J2", "B": "B2"}, group="pinion")
    return system
