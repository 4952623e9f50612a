"""lineargraph: linear graphs to state equations and simulators.

>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> s.state_model().equations
(Eq(dV_C/dt, -V_C/(C*R) + Vs/(C*R)),)
"""

from .domains import DOMAINS, Domain
from .elements import KINDS, EnergyType
from .equations import equations
from .exceptions import (AnalysisError, ElementError, LineargraphError, ModelError,
                         ParameterError, ParseError, SimulationError, TopologyError, TreeError,
                         UnitError)
from .io import load, load_model, save
from .normal_tree import normal_tree
from .state_model import StateModel, state_model
from .system import System
from .variables import t, variables
from . import units  # noqa: E402 (pint itself is imported lazily)
from . import codegen, control, friction  # noqa: E402 (simulation issue)
from .simulate import simulate  # noqa: E402 (lg.simulate is the function)
from . import analysis, design, estimation, studies  # noqa: E402 (analysis issue)
from . import generators, linear_sim, numeric  # noqa: E402 (scale issue)
from .numeric import numeric_state_space  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "System", "StateModel", "Domain", "DOMAINS", "KINDS", "EnergyType", "t",
    "normal_tree", "variables", "equations", "state_model", "load", "load_model", "save",
    "LineargraphError", "ElementError", "TopologyError", "TreeError", "ParameterError",
    "ParseError", "ModelError", "UnitError", "SimulationError", "AnalysisError",
    "codegen", "control", "friction", "simulate",
    "analysis", "design", "estimation", "studies",
    "generators", "linear_sim", "numeric", "numeric_state_space",
]
