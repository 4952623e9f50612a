"""Exports of a derived model to the tools engineers already use.

Every exporter reads one plain description of the model
(:mod:`lineargraph.export.hybrid`: its states, inputs, outputs, parameters
with values and units, and for a system with friction every stick/slip
mode with its event indicators) and writes it in another tool's terms;
none of them derives anything itself.

The entry points load their module on first use, so ``import
lineargraph.export`` stays light.
"""

import importlib

#: entry point -> the module that defines it (each exporter adds its entry here)
_LAZY = {"to_fmu": "lineargraph.export.fmu"}

__all__: list = sorted(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'lineargraph.export' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
