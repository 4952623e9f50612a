"""The model files that ship with lineargraph: the folder ``models/`` of
the repository, installed as the package ``lineargraph.models``.

Where they are, their names and summary lines, and a model's name resolved
to its file, read without running them and without loading the core (no
sympy, networkx or numpy): ``lineargraph models`` lists them, and
``lineargraph simulate NAME`` finds the file that keys its cached run, with
these alone.  :mod:`lineargraph.core.io` loads a model by name through
:func:`builtin_model_file`.
"""

from __future__ import annotations

import ast
import importlib.util
import os

from ._api import checked_arguments, suggest
from .exceptions import ParseError

__all__ = ["builtin_models", "builtin_model_file", "is_model_name", "models_folder"]


def models_folder() -> str | None:
    """The folder of the built-in model files: the installed package
    ``lineargraph.models`` (a wheel, or an editable install mapping it to
    the checkout's ``models/``), else the ``models/`` beside the package
    in a checkout used without installing; None if neither exists."""
    try:
        spec = importlib.util.find_spec("lineargraph.models")
    except (ImportError, ValueError):
        spec = None
    if spec is not None and spec.submodule_search_locations:
        for folder in spec.submodule_search_locations:
            if os.path.isdir(folder):
                return folder
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    folder = os.path.join(here, "models")
    return folder if os.path.isfile(os.path.join(folder, "__init__.py")) else None


def _first_docstring_line(path):
    """The summary line of a model file's docstring, read without running it."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = ast.get_docstring(ast.parse(fh.read(), filename=path))
    except (OSError, SyntaxError, UnicodeDecodeError, ValueError):
        return ""
    return doc.strip().splitlines()[0].strip() if doc else ""


@checked_arguments
def builtin_models() -> dict[str, str]:
    """The model files that ship with lineargraph.

    Returns
    -------
    dict
        Model name (the file name without ``.py``, as ``load_model`` and the
        CLI take it) -> the summary line of the file's docstring, sorted by
        name.  The files are read, never run.

    Examples
    --------
    >>> models = builtin_models()
    >>> "eversion_robot" in models and "dc_motor_rack_pinion" in models
    True
    >>> models["eversion_robot"]
    'Thesis chapter 4: the complete eversion-growing robot (figs. 4.3-4.5).'
    """
    folder = models_folder()
    return {n: _first_docstring_line(os.path.join(folder, n + ".py")) for n in _names(folder)}


def _names(folder):
    """The model names of the files in ``folder`` (None: none), sorted."""
    if folder is None:
        return []
    return sorted(f[:-3] for f in os.listdir(folder) if f.endswith(".py") and not f.startswith("_"))


def is_model_name(path: str) -> bool:
    """Whether ``path`` is read as the name of a built-in model: no
    ``.py`` or ``.json`` suffix, no folder, and no such file or folder.

    >>> is_model_name("eversion_robot"), is_model_name("models/eversion_robot.py")
    (True, False)
    """
    return (not path.endswith((".py", ".json")) and os.sep not in path and "/" not in path
            and not os.path.exists(path))


def builtin_model_file(name: str) -> str:
    """The file of the built-in model ``name``.

    Raises
    ------
    ParseError
        Naming the built-in models when there is none of that name.

    >>> os.path.basename(builtin_model_file("eversion_robot"))
    'eversion_robot.py'
    """
    folder = models_folder()
    known = _names(folder)  # (the files listed, not read: this is on the command's cache path)
    if name not in known:
        listing = ", ".join(known) if known else "none are installed"
        raise ParseError(f"no model file {name!r} and no built-in model of that name"
                         f"{suggest(name, known)} (built-in models: {listing})")
    return os.path.join(folder, name + ".py")
