"""Analysis of derived models: operating points and linearization
(:mod:`.linearization`), LTI analysis (:mod:`.lti_analysis`), exports to
python-control and scipy (:mod:`.interop`), parameter studies, controller
design, estimation and the controller builders.

The functions of the first three are available here directly
(``lineargraph.analysis.modes``); studies, design, estimation and the
controller builders are submodules.
"""

from . import controllers, design, estimation, studies
from .interop import to_control, to_scipy, to_sympy
from .linearization import OperatingPoint, linearize, operating_point
from .lti_analysis import (LTI, Controllability, FrequencyResponse, Modes, bode_plot,
                           controllability, eigenvalues, frequency_response, impulse_response, lti,
                           modes, name_index, parameter_values, s, steady_state_gain, step_info,
                           step_response, stiffness_ratio, symbolic_matrices, transfer_function,
                           transfer_matrix)

__all__ = [
    "s", "OperatingPoint", "operating_point", "linearize", "LTI", "lti", "Modes", "modes",
    "eigenvalues", "stiffness_ratio", "transfer_function", "transfer_matrix",
    "step_response", "impulse_response", "FrequencyResponse", "frequency_response",
    "bode_plot", "steady_state_gain", "Controllability", "controllability", "to_control",
    "to_scipy", "to_sympy", "parameter_values", "step_info", "symbolic_matrices", "name_index",
    "controllers", "design", "estimation", "studies",
]
