"""Old module paths of the flat 0.1 layout, kept for one release.

``import lineargraph.teaching.trace`` (and the other flat names) still works and gives
a module that forwards every attribute to its new home, with a
:class:`DeprecationWarning` naming that home.  Names that are now functions
(``simulate``, ``state_model``, ``normal_tree``, ``equations``,
``variables``) are not aliased: ``lineargraph.simulate`` is the function.
"""

import importlib
import importlib.abc
import importlib.machinery
import sys
import types
import warnings

#: Old flat module name -> its new module.
MOVED = {
    "domains": "lineargraph.core.domains", "elements": "lineargraph.core.elements",
    "system": "lineargraph.core.system", "validate": "lineargraph.core.validation",
    "parsing": "lineargraph.core.parsing", "io": "lineargraph.core.io",
    "printing": "lineargraph.core.printing", "generators": "lineargraph.core.generators",
    "numeric": "lineargraph.numeric.fastpath", "codegen": "lineargraph.numeric.codegen",
    "friction": "lineargraph.sim.friction", "linear_sim": "lineargraph.sim.linear",
    "control": "lineargraph.analysis.controllers", "studies": "lineargraph.analysis.studies",
    "design": "lineargraph.analysis.design", "estimation": "lineargraph.analysis.estimation",
    "tables": "lineargraph.teaching.tables", "trace": "lineargraph.teaching.trace",
    "drawing": "lineargraph.teaching.drawing", "bondgraph": "lineargraph.teaching.bondgraph",
    "check": "lineargraph.units.report",
}

# names that are still the same package path (lineargraph.analysis, lineargraph.units,
# lineargraph.numeric) are real packages now; only the rest are proxied
_PROXIED = {k: v for k, v in MOVED.items() if k not in ("numeric",)}


class _Forward(types.ModuleType):
    """A module that forwards attribute access to ``target``."""

    def __init__(self, name, target):
        super().__init__(name, f"Deprecated alias of {target}.")
        self.__dict__["_target"] = target

    def __getattr__(self, attr):
        return getattr(importlib.import_module(self.__dict__["_target"]), attr)

    def __dir__(self):
        return dir(importlib.import_module(self.__dict__["_target"]))


def deprecated_module(fullname):
    """The forwarding module for ``fullname`` (``lineargraph.X``), with a warning."""
    old = fullname.rpartition(".")[2]
    target = _PROXIED[old]
    warnings.warn(f"{fullname} is deprecated; use {target}", DeprecationWarning, stacklevel=3)
    mod = sys.modules.get(fullname)
    if not isinstance(mod, _Forward):
        mod = _Forward(fullname, target)
        sys.modules[fullname] = mod
    return mod


class _Loader(importlib.abc.Loader):
    def create_module(self, spec):
        return _Forward(spec.name, _PROXIED[spec.name.rpartition(".")[2]])

    def exec_module(self, module):
        warnings.warn(f"{module.__name__} is deprecated; use {module.__dict__['_target']}",
                      DeprecationWarning, stacklevel=2)


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        pkg, _, old = fullname.rpartition(".")
        if pkg == "lineargraph" and old in _PROXIED:
            return importlib.machinery.ModuleSpec(fullname, _Loader())
        return None


if not any(isinstance(f, _Finder) for f in sys.meta_path):
    sys.meta_path.insert(0, _Finder())
