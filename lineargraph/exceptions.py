"""The package's exceptions: one base class, one subclass per stage.

Every exception also derives from the builtin a caller would expect
(``ValueError`` for bad input, ``RuntimeError`` for a derivation or a
simulation that cannot go on), so ``except ValueError`` keeps working.
Messages name the element, node, parameter or field at fault.
"""

__all__ = [
    "LineargraphError",
    "ElementError",
    "TopologyError",
    "TreeError",
    "ParameterError",
    "ParseError",
    "ModelError",
    "UnitError",
    "SimulationError",
    "AnalysisError",
]


class LineargraphError(Exception):
    """Base class of every error raised by lineargraph."""


class ElementError(LineargraphError, ValueError):
    """An element is ill-defined: unknown kind, bad name, duplicate name,
    unknown keyword argument."""


class TopologyError(LineargraphError, ValueError):
    """The graph is ill-formed: a node joined by elements of two domains,
    a node only one branch touches, a two-port joined to itself."""


class TreeError(LineargraphError, ValueError):
    """No normal tree exists: a loop of across sources, a cut-set of
    through sources, or an impossible request to keep a branch in the tree
    or in the links."""


class ParameterError(LineargraphError, ValueError):
    """A parameter value is missing, non-finite or out of range."""


class ParseError(LineargraphError, ValueError):
    """An expression string or a saved system could not be read."""


class ModelError(LineargraphError, RuntimeError):
    """The state model cannot be derived (singular algebraic loop,
    higher-index dependent storage, no unique solution)."""


class UnitError(LineargraphError, ValueError):
    """A unit or a dimension does not fit."""


class SimulationError(LineargraphError, RuntimeError):
    """A simulation cannot be set up or did not finish."""


class AnalysisError(LineargraphError, ValueError):
    """Bad input to an analysis (operating point, estimation, study)."""
