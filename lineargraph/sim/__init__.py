"""Simulation: the integration driver, hybrid friction modes, linear stepping,
forward sensitivities, and their one time-series result.

The result, the solver choice and the stepping (:mod:`.stepping`, numpy and
scipy only) are loaded with the package; the driver, the friction modes,
linear stepping and sensitivities (sympy) on first use, so that a
simulation from a cache entry of generated code loads no sympy.
"""

import importlib

from .result import SimulationResult, unit_of
from .stepping import choose_method

_LAZY = {"simulate": ("driver", "simulate"), "friction": ("friction", None),
         "simulate_linear": ("linear", "simulate_linear"), "discretize": ("linear", "discretize"),
         "sparse_rhs": ("linear", "sparse_rhs"), "sensitivities": ("sensitivity", "sensitivities")}

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "friction",
           "simulate_linear", "discretize", "sparse_rhs", "sensitivities"]


def __getattr__(name):
    try:
        modname, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'lineargraph.sim' has no attribute {name!r}") from None
    mod = importlib.import_module(f"{__name__}.{modname}")
    value = mod if attr is None else getattr(mod, attr)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
