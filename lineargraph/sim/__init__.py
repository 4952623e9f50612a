"""Simulation: the integration driver, hybrid friction modes, linear stepping.
"""

from . import friction
from .driver import SimulationResult, choose_method, simulate, unit_of
from .linear import LinearSimResult, discretize, simulate_linear, sparse_rhs

__all__ = ["simulate", "SimulationResult", "choose_method", "unit_of", "friction",
           "simulate_linear", "LinearSimResult", "discretize", "sparse_rhs"]
