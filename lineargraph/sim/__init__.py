"""Simulation: the integration driver, hybrid friction modes, linear stepping,
forward sensitivities, and their one time-series result.
"""

from . import friction
from .driver import SimulationResult, choose_method, simulate, unit_of
from .linear import discretize, simulate_linear, sparse_rhs
from .sensitivity import sensitivities

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "friction",
           "simulate_linear", "discretize", "sparse_rhs", "sensitivities"]
