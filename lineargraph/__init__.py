"""lineargraph: linear graphs to state equations and simulators.

The package is layered (see ``docs/architecture.md``): :mod:`lineargraph.core`
derives the symbolic model (sympy and networkx only); :mod:`.numeric`,
:mod:`.sim`, :mod:`.analysis`, :mod:`.units` and :mod:`.teaching` build on
it.  ``import lineargraph`` loads only the package's exceptions; every other
name here (``lg.System`` included) is loaded on first use.

>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> s.state_model().equations
(Eq(dV_C/dt, -V_C/(C*R) + Vs/(C*R)),)
"""

from . import _compat
from ._api import lazy_attributes
from .exceptions import (AnalysisError, ArgumentError, ElementError, LineargraphError,
                         MissingExtraError, ModelError, ParameterError, ParseError,
                         SimulationError, TopologyError, TreeError, UnitError)

__version__ = "0.1.0"  # the one place of the version (pyproject.toml reads it)

# name -> (module, attribute or None for the module itself), loaded on first use:
# ``import lineargraph`` loads no sympy, networkx, scipy or matplotlib (the
# ``lineargraph`` command's parser is built without them)
_LAZY = {
    **{name: ("lineargraph.core", name) for name in (
        "System", "StateModel", "Domain", "DOMAINS", "KINDS", "EnergyType", "t",
        "normal_tree", "variables", "equations", "state_model", "load", "load_model",
        "builtin_models", "save")},
    "simulate": ("lineargraph.sim.driver", "simulate"),
    "numeric_state_space": ("lineargraph.numeric.fastpath", "numeric_state_space"),
    "core": ("lineargraph.core", None),
    "numeric": ("lineargraph.numeric", None),
    "sim": ("lineargraph.sim", None),
    "analysis": ("lineargraph.analysis", None),
    "units": ("lineargraph.units", None),
    "teaching": ("lineargraph.teaching", None),
    "export": ("lineargraph.export", None),
    "codegen": ("lineargraph.numeric.codegen", None),
    "friction": ("lineargraph.sim.friction", None),
    "linear_sim": ("lineargraph.sim.linear", None),
    "controllers": ("lineargraph.analysis.controllers", None),
    "design": ("lineargraph.analysis.design", None),
    "estimation": ("lineargraph.analysis.estimation", None),
    "studies": ("lineargraph.analysis.studies", None),
    "generators": ("lineargraph.core.generators", None),
    "components": ("lineargraph.core.components", None),
}

__all__ = [
    "LineargraphError", "ElementError", "TopologyError", "TreeError", "ParameterError",
    "ParseError", "ModelError", "UnitError", "SimulationError", "AnalysisError",
    "ArgumentError", "MissingExtraError",
    *_LAZY,
]


_load, __dir__ = lazy_attributes(__name__, _LAZY, globals())


def __getattr__(name):
    if name == "control":
        return _compat.deprecated_module("lineargraph.control")
    return _load(name)
