"""Parametric test systems of any size: RLC ladders and mass-spring-damper chains.

Used by the scale tests and the derivation benchmarks, and handy to try the
numeric fast path (:mod:`lineargraph.numeric.fastpath`) on large networks.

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

from ..exceptions import ParameterError
from .system import System

__all__ = ["rlc_ladder", "msd_chain"]


def _check(n, values, seed):
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ParameterError(f"number of sections n must be a positive int, got {n!r}")
    if values not in (None, "random", "unit"):
        raise ParameterError(f"values must be None, 'unit' or 'random', got {values!r}")
    return random.Random(seed)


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
    s = System(f"RLC ladder ({n} sections)")
    s.voltage_source("Vs", "n0", value=1.0 if values is not None else None)
    for k in range(1, n + 1):
        vals = [None] * 3 if values is None else (
            [1.0] * 3 if values == "unit" else [rng.uniform(0.5, 2.0) for _ in range(3)])
        s.resistor(f"R{k}", f"n{k - 1}", f"a{k}", vals[0])
        s.inductor(f"L{k}", f"a{k}", f"n{k}", vals[1])
        s.capacitor(f"C{k}", f"n{k}", value=vals[2])
    return s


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
