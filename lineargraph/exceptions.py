"""The package's exceptions: one base class, one subclass per stage.

Every exception also derives from the builtin a caller would expect
(``ValueError`` for bad input, ``RuntimeError`` for a derivation or a
simulation that cannot go on, ``TypeError`` for an unknown keyword,
``ImportError`` for a missing optional extra), so ``except ValueError``
keeps working.  Messages name the element, node, parameter, keyword or
field at fault.  :mod:`lineargraph._api` raises :class:`ArgumentError` and
:class:`MissingExtraError`; :mod:`lineargraph.core.parameters` raises
:class:`ParameterError`.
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
    "ArgumentError",
    "MissingExtraError",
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
    """A parameter is unknown to the model, has no value, or its value is
    not a finite real number or out of range.

    Raised by :func:`lineargraph.core.parameters.resolve_parameters`, from
    every stage (a model, a simulation, an analysis) alike.
    """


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


class ArgumentError(LineargraphError, TypeError):
    """A function got an unknown keyword argument, an argument of the wrong
    type, an option outside its choices (``view=``, ``prefer=``) or a name
    the object does not have (a table's column).

    Raised by :func:`lineargraph._api.checked_arguments` (every public
    callable without ``**kwargs``: a call that does not bind, an unknown,
    missing or surplus argument) and :func:`lineargraph._api.check_kwargs`
    (``**kwargs``), from every function alike (an element declaration,
    :func:`lineargraph.simulate`, an analysis); it is not also a stage
    error.
    """


class MissingExtraError(LineargraphError, ImportError):
    """An optional dependency is not installed.

    Attributes
    ----------
    extra : str
        The extra of ``pyproject.toml`` that installs it
        (``pip install 'lineargraph[<extra>]'``).
    """

    def __init__(self, message, *, extra=None, name=None):
        super().__init__(message, name=name)
        self.extra = extra

    def __reduce__(self):
        return (_missing_extra, (str(self), self.extra, self.name))


def _missing_extra(message, extra, name):
    return MissingExtraError(message, extra=extra, name=name)
