"""Saving and loading systems.

A saved system is networkx node-link JSON of the system graph (edge
attributes as documented in :mod:`lineargraph.core.system`), with graph
attributes ``name``, ``values``, ``grounds``, ``keep_in_tree``,
``keep_in_links`` and the declared ``units``, and
``format: "lineargraph-system"``, ``version: 1``.  The schema is the
system's own (:meth:`System.to_dict`, :meth:`System.from_dict`); this
module is the file layer on top of it.  Loading one never executes
anything: expressions are read with
:func:`lineargraph.core.parsing.parse_expr` (a whitelist grammar).

A model file is Python (code, run when loaded): it defines
``build(parameter_set=...)`` returning a System, or a module-level
``system``; :func:`load_model` imports it by path.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 10.0)
>>> s.capacitor("C", "b")
>>> s2 = lg.System.from_json(s.to_json())
>>> s2.state_model().rhs == s.state_model().rhs, s2.values
(True, {'R': 10.0})
"""

import importlib.util
import os
import traceback

from .._api import checked_arguments
from ..exceptions import LineargraphError, ParseError
from .system import System

__all__ = ["to_dict", "from_dict", "to_json", "from_json", "save", "load", "load_model"]


def to_dict(system):
    """The system as a JSON-ready dict (node-link data): :meth:`System.to_dict`.

    >>> import lineargraph as lg
    >>> sorted(to_dict(lg.System("x"))["graph"])[:3]
    ['format', 'grounds', 'keep_in_links']
    """
    return system.to_dict()


def from_dict(data):
    """Rebuild a System from :func:`to_dict` output: :meth:`System.from_dict`.

    >>> import lineargraph as lg
    >>> from_dict(to_dict(lg.System("x"))).name
    'x'
    """
    return System.from_dict(data)


def to_json(system, indent=1):
    """The system as a JSON string: :meth:`System.to_json`.

    >>> import lineargraph as lg
    >>> to_json(lg.System("x"), indent=None)[:9]
    '{"directe'
    """
    return system.to_json(indent=indent)


def from_json(text):
    """Read a System from a JSON string: :meth:`System.from_json`.

    >>> from_json("[]")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: saved system: expected a JSON object
    """
    return System.from_json(text)


@checked_arguments
def save(system, path):
    """Write ``system`` to ``path`` as JSON: :meth:`System.save`.

    Parameters
    ----------
    system : System
        The system.
    path : str or path-like
        The JSON file to write.
    """
    system.save(path)


@checked_arguments
def load(path):
    """Read a System from a JSON file written by :func:`save`.

    Parameters
    ----------
    path : str or path-like
        The JSON file.

    Examples
    --------
    >>> load("/nonexistent.json")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: cannot read /nonexistent.json: [Errno 2] No such file or directory: '/nonexistent.json'
    """
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise ParseError(f"cannot read {path}: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ParseError(f"cannot read {path}: not UTF-8 text (byte {exc.start}: {exc.reason})") \
            from None
    return System.from_json(text)


def _run_model_code(path, what, fn, *args):
    """``fn(*args)``, code of the model file ``path``: an exception that is
    not the package's own becomes a :class:`ParseError` naming the file,
    the line of the file where it was raised and the exception (chained, so
    ``lineargraph --debug`` shows its traceback)."""
    try:
        return fn(*args)
    except LineargraphError:
        raise
    except Exception as exc:
        line = getattr(exc, "lineno", None) if isinstance(exc, SyntaxError) else None
        if line is None:
            here = os.path.abspath(path)
            lines = [fr.lineno for fr in traceback.extract_tb(exc.__traceback__)
                     if os.path.abspath(fr.filename) == here]
            line = lines[-1] if lines else None
        at = f", line {line}" if line is not None else ""
        raise ParseError(f"model file {path!r}{at}: {what} raised "
                         f"{type(exc).__name__}: {exc}") from exc


@checked_arguments
def load_model(path, parameter_set=None):
    """Load a model: a Python model file (code, executed) or a saved JSON
    system (data, never executed).

    Parameters
    ----------
    path : str
        ``.py`` model file or ``.json`` saved system.
    parameter_set : str, optional
        For a model file with named parameter sets, the one to use
        (default: the file's own default).

    Returns
    -------
    System

    Raises
    ------
    ParseError
        When the file is missing, not UTF-8 or not a saved system, or when
        the model file's code raises an exception that is not the
        package's own (the message names the file, its line and the
        exception).
    """
    if str(path).endswith(".json"):
        if parameter_set is not None:
            raise ParseError("a saved JSON system has no named parameter sets")
        return load(path)
    if not os.path.exists(path):
        raise ParseError(f"no model file {path!r}")
    name = "lineargraph_model_" + os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ParseError(f"cannot load model file {path!r} (expected a .py or .json file)")
    mod = importlib.util.module_from_spec(spec)
    _run_model_code(path, "running it", spec.loader.exec_module, mod)
    if hasattr(mod, "build"):
        sets = getattr(mod, "PARAMETER_SETS", None)
        if parameter_set is not None:
            if sets is not None and parameter_set not in sets:
                raise ParseError(
                    f"model {path!r} has no parameter set {parameter_set!r}; "
                    f"it has: {', '.join(sets)}")
            system = _run_model_code(path, "build()", mod.build, parameter_set)
        else:
            system = _run_model_code(path, "build()", mod.build)
    elif isinstance(getattr(mod, "system", None), System):
        if parameter_set is not None:
            raise ParseError(f"model {path!r} has no named parameter sets")
        system = mod.system
    else:
        raise ParseError(f"model file {path!r} defines neither build() nor a System named 'system'")
    if not isinstance(system, System):
        raise ParseError(f"model file {path!r}: build() did not return a System")
    return system
