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
``system``; :func:`load_model` imports it by path.  A model file may also
say which system ``lineargraph simulate`` integrates, when that is not the
plain System (a closed loop around it, say): a module-level ``SIMULATE``,
either a callable or the name of a function of the file, called like
``build`` (with the parameter set when one is asked for) and returning a
System, a StateModel or a controlled system
(:mod:`lineargraph.analysis.controllers`); :func:`load_simulation` returns
it (and :func:`load_model`'s System for a file without one).  For
example the chapter-6 file sets ``SIMULATE = "thesis_loop"``.  The model files that
ship with the package (the folder ``models/`` of the repository, installed
as ``lineargraph.models``) are reached by name: :func:`builtin_models`
lists them, ``load_model("eversion_robot")`` loads one.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 10.0)
>>> s.capacitor("C", "b")
>>> s2 = lg.System.from_json(s.to_json())
>>> s2.state_model().rhs == s.state_model().rhs, s2.values
(True, {'R': 10.0})
"""

from __future__ import annotations

import importlib.util
import os
import traceback
from collections.abc import Mapping
from typing import Any

from .._api import expect, checked_arguments, suggest
from .._model_files import builtin_model_file, builtin_models, is_model_name as _model_files_name
from ..exceptions import ArgumentError, LineargraphError, ParseError
from .model import StateModel
from .system import System
from .arguments import expect_system

__all__ = [
    "builtin_models",
    "from_dict",
    "from_json",
    "load",
    "load_model",
    "load_simulation",
    "save",
    "to_dict",
    "to_json",
]


def to_dict(system: System) -> dict[str, Any]:
    """The system as a JSON-ready dict (node-link data): :meth:`System.to_dict`.

    >>> import lineargraph as lg
    >>> sorted(to_dict(lg.System("x"))["graph"])[:3]
    ['format', 'grounds', 'keep_in_links']
    """
    return system.to_dict()


def from_dict(data: Mapping[str, Any]) -> System:
    """Rebuild a System from :func:`to_dict` output: :meth:`System.from_dict`.

    >>> import lineargraph as lg
    >>> from_dict(to_dict(lg.System("x"))).name
    'x'
    """
    return System.from_dict(data)


def to_json(system: System, indent: int | None = 1) -> str:
    """The system as a JSON string: :meth:`System.to_json`.

    >>> import lineargraph as lg
    >>> to_json(lg.System("x"), indent=None)[:9]
    '{"directe'
    """
    return system.to_json(indent=indent)


def from_json(text: str) -> System:
    """Read a System from a JSON string: :meth:`System.from_json`.

    >>> from_json("[]")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: saved system: expected a JSON object
    """
    return System.from_json(text)


@checked_arguments
def save(system: System, path: str | os.PathLike[str]) -> None:
    """Write ``system`` to ``path`` as JSON: :meth:`System.save`.

    Parameters
    ----------
    system : System
        The system.
    path : str or path-like
        The JSON file to write.
    """
    expect_system(system, save)
    system.save(path)


@checked_arguments
def load(path: str | os.PathLike[str]) -> System:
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
    expect(path, (str, os.PathLike), load, "path")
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
def load_model(path: str | os.PathLike[str], parameter_set: str | None = None) -> System:
    """Load a model: a Python model file (code, executed) or a saved JSON
    system (data, never executed).

    Parameters
    ----------
    path : str
        ``.py`` model file, ``.json`` saved system, or the name of a model
        that ships with the package (see :func:`builtin_models`), such as
        ``"eversion_robot"``.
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

    Examples
    --------
    >>> s = load_model("dc_motor_rack_pinion", parameter_set="corrected")
    >>> s.state_model().order
    2
    >>> load_model("eversion_robo")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: no model file 'eversion_robo' and no built-in model of that name; did you mean 'eversion_robot'? (built-in models: ...)
    """
    expect(path, (str, os.PathLike), load_model, "path")
    path, mod = _import_model(path, parameter_set)
    if mod is None:
        return load(path)
    return _system_of(path, mod, parameter_set)


def _import_model(path, parameter_set):
    """``(path, module)`` of a model file (the module None for a saved JSON
    system), the name of a built-in model resolved to its file."""
    if parameter_set is not None and not isinstance(parameter_set, str):
        raise ArgumentError(f"parameter_set must be the name of a parameter set "
                            f"(a str), got {type(parameter_set).__name__}; change values "
                            "afterwards with System.set_values(...)")
    path = str(os.fspath(path))
    if _model_files_name(path):
        path = builtin_model_file(path)
    if path.endswith(".json"):
        if parameter_set is not None:
            raise ParseError("a saved JSON system has no named parameter sets")
        return path, None
    if not os.path.exists(path):
        raise ParseError(f"no model file {path!r}")
    name = "lineargraph_model_" + os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ParseError(f"cannot load model file {path!r} (expected a .py or .json file)")
    mod = importlib.util.module_from_spec(spec)
    _run_model_code(path, "running it", spec.loader.exec_module, mod)
    return path, mod


def _check_parameter_set(path, mod, parameter_set):
    sets = getattr(mod, "PARAMETER_SETS", None)
    if parameter_set is not None and sets is not None and parameter_set not in sets:
        raise ParseError(f"model {path!r} has no parameter set {parameter_set!r}; "
                         f"it has: {', '.join(sets)}")


def _system_of(path, mod, parameter_set):
    """The System of an imported model file: ``build()`` or ``system``."""
    if hasattr(mod, "build"):
        _check_parameter_set(path, mod, parameter_set)
        if parameter_set is not None:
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


def _is_simulable(obj):
    """A System, a StateModel or a controlled system (duck-typed: a
    ``system`` that is a System and a ``transform``; the controllers live
    in a layer above this one)."""
    return isinstance(obj, (System, StateModel)) or (
        isinstance(getattr(obj, "system", None), System) and callable(getattr(obj, "transform",
                                                                              None)))


@checked_arguments
def load_simulation(path: str | os.PathLike[str], parameter_set: str | None = None) -> Any:
    """What a model file says to simulate: its ``SIMULATE`` entry, or the
    System of :func:`load_model` when it has none.

    ``SIMULATE`` is a callable of the file or the name of one of its
    functions (``SIMULATE = "thesis_loop"``), called with ``parameter_set``
    when one is given (checked against the file's ``PARAMETER_SETS``) and
    without arguments otherwise, and returning a System, a StateModel or a
    controlled system (a closed loop of
    :mod:`lineargraph.analysis.controllers`); ``lineargraph simulate``
    integrates it.

    Parameters
    ----------
    path : str
        As for :func:`load_model`: a ``.py`` model file, a ``.json`` saved
        system (which has no ``SIMULATE``) or a built-in model's name.
    parameter_set : str, optional
        The parameter set, as for :func:`load_model`.

    Returns
    -------
    System, StateModel or controlled system

    Raises
    ------
    ParseError
        As :func:`load_model`; and naming the file and ``SIMULATE`` when the
        entry is not a callable or a function name of the file, when the
        named function does not exist, when calling it raises (the file's
        line and the exception), or when it returns something that cannot
        be simulated.

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "rc.py")
    >>> with open(path, "w") as fh:
    ...     _ = fh.write(
    ...         "import lineargraph as lg\\n"
    ...         "def build():\\n"
    ...         "    s = lg.System('RC'); s.voltage_source('Vs', 'a', value=1.0)\\n"
    ...         "    s.resistor('R', 'a', 'b', 1.0); s.capacitor('C', 'b', value=1.0)\\n"
    ...         "    return s\\n"
    ...         "def as_model():\\n"
    ...         "    return build().state_model()\\n"
    ...         "SIMULATE = 'as_model'\\n")
    >>> type(load_simulation(path)).__name__, type(load_model(path)).__name__
    ('StateModel', 'System')
    """
    path, mod = _import_model(path, parameter_set)
    if mod is None:
        return load(path)
    if not hasattr(mod, "SIMULATE"):
        return _system_of(path, mod, parameter_set)
    entry = mod.SIMULATE
    what = "SIMULATE"
    if isinstance(entry, str):
        fn = getattr(mod, entry, None)
        if not callable(fn):
            funcs = [k for k, v in vars(mod).items() if callable(v) and not k.startswith("_")
                     and getattr(v, "__module__", None) == mod.__name__]
            raise ParseError(f"model file {path!r}: SIMULATE = {entry!r} names no function of the "
                             f"file{suggest(entry, funcs)}")
        what = f"SIMULATE ({entry}())"
    elif callable(entry):
        fn = entry
    else:
        raise ParseError(f"model file {path!r}: SIMULATE must be a function of the file or its "
                         f"name, got {type(entry).__name__}")
    _check_parameter_set(path, mod, parameter_set)
    args = () if parameter_set is None else (parameter_set,)
    obj = _run_model_code(path, what, fn, *args)
    if not _is_simulable(obj):
        raise ParseError(f"model file {path!r}: {what} returned {type(obj).__name__}, not a "
                         "System, a StateModel or a controlled system")
    return obj
