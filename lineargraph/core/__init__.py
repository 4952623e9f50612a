"""The derivation: from declared elements to the symbolic state model.

sympy and networkx only.  The stages, each a function of the previous
stage's result:

``System`` (:mod:`.system`) -> :func:`validate` (:mod:`.validation`) ->
:func:`normal_tree` (:mod:`.tree`) -> :func:`variables`
(:mod:`.classification`) -> :func:`equations` (:mod:`.formulation`) ->
:func:`state_model` (:mod:`.reduction`), which returns a :class:`StateModel`.

Examples
--------
>>> from lineargraph.core import System
>>> s = System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> s.state_model().equations
(Eq(dV_C/dt, -V_C/(C*R) + Vs/(C*R)),)
"""

from .domains import DOMAINS, Domain
from .elements import KINDS, Element, ElementKind, EnergyType
from .classification import Counts, Variables, t, variables
from .formulation import Equation, EquationSet, equations
from .io import builtin_models, load, load_model, save
from .model import StateModel
from .reduction import state_model
from .system import System
from .tree import NormalTree, normal_tree
from .validation import validate

__all__ = [
    "System", "StateModel", "NormalTree", "Variables", "Counts", "Equation", "EquationSet",
    "Domain", "DOMAINS", "KINDS", "Element", "ElementKind", "EnergyType", "t",
    "validate", "normal_tree", "variables", "equations", "state_model",
    "load", "load_model", "builtin_models", "save",
]
