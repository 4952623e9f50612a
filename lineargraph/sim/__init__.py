"""Simulation: the integration driver, hybrid friction modes, linear stepping,
forward sensitivities, and their one time-series result.

The result, the solver choice and the stepping (:mod:`.stepping`, numpy and
scipy only) are loaded with the package; the driver, the friction modes,
linear stepping and sensitivities (sympy) on first use, so that a
simulation from a cache entry of generated code loads no sympy.
"""

from .._api import lazy_attributes
from .result import SimulationResult, unit_of
from .stepping import choose_method

_LAZY = {"simulate": (".driver", "simulate"), "friction": (".friction", None),
         "simulate_linear": (".linear", "simulate_linear"), "discretize": (".linear", "discretize"),
         "sparse_rhs": (".linear", "sparse_rhs"), "sensitivities": (".sensitivity", "sensitivities")}

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "friction",
           "simulate_linear", "discretize", "sparse_rhs", "sensitivities"]

__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals())
