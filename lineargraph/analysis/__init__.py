"""Analysis of derived models: operating points, linearization, LTI analysis,
parameter studies, controller design, estimation and controllers.

The LTI functions (:mod:`.lti`) are available here directly
(``lineargraph.analysis.modes``); studies, design, estimation and the
controller builders are submodules.
"""

from . import controllers, design, estimation, studies
from .lti import (LTI, Controllability, FrequencyResponse, Modes, OperatingPoint,
                  bode_plot, controllability, eigenvalues, frequency_response, impulse_response,
                  linearize, lti, modes, operating_point, parameter_values, s,
                  steady_state_gain, step_info, step_response, stiffness_ratio,
                  symbolic_matrices, to_control, to_scipy, transfer_function, transfer_matrix)

__all__ = [
    "s", "OperatingPoint", "operating_point", "linearize", "LTI", "lti", "Modes", "modes",
    "eigenvalues", "stiffness_ratio", "transfer_function", "transfer_matrix",
    "step_response", "impulse_response", "FrequencyResponse", "frequency_response",
    "bode_plot", "steady_state_gain", "Controllability", "controllability", "to_control",
    "to_scipy", "parameter_values", "step_info", "symbolic_matrices",
    "controllers", "design", "estimation", "studies",
]
