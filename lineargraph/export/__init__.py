"""Exports of a derived model to the tools engineers already use.

Every exporter reads one plain description of the model
(:mod:`lineargraph.export.hybrid`: its states, inputs, outputs, parameters
with values and units, and for a system with friction every stick/slip
mode with its event indicators) and writes it in another tool's terms;
none of them derives anything itself.

:data:`EXPORTERS` is the table the ``lineargraph export --to FORMAT``
command dispatches through: format -> (module, function, fixed keywords).
The modules are imported when an export runs (``import lineargraph.export``
stays light: no sympy).
"""

from functools import partial, update_wrapper
import importlib

from .._api import checked_arguments, lazy_attributes
from ..exceptions import ArgumentError

__all__ = ["EXPORTERS", "exporter", "to_fmu", "to_matlab"]

#: entry point -> the module that defines it, loaded on first use
_LAZY = {"to_fmu": (".fmu", "to_fmu"), "to_matlab": (".matlab", "to_matlab")}

#: format -> (module, function, keywords it is called with); every function is
#: ``fn(model, path, *, params=None, inputs=None, outputs=None, x0=None,
#: overwrite=False, **keywords)``
EXPORTERS = {
    "fmu": ("lineargraph.export.fmu", "to_fmu", {"interface": "me"}),
    "fmu-cs": ("lineargraph.export.fmu", "to_fmu", {"interface": "cs"}),
    "matlab": ("lineargraph.export.matlab", "to_matlab", {}),
}


@checked_arguments
def exporter(fmt):
    """The export function of a format of :data:`EXPORTERS`, with its fixed
    keywords bound.

    Parameters
    ----------
    fmt : str
        ``"fmu"``, ``"fmu-cs"`` or ``"matlab"``.

    Returns
    -------
    callable
        ``fn(model, path, **kwargs)``.

    Raises
    ------
    ArgumentError
        An unknown format, naming the known ones.

    Examples
    --------
    >>> exporter("matlab").__name__
    'to_matlab'
    >>> exporter("pdf")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: unknown export format 'pdf'; the formats are fmu, fmu-cs, matlab
    """
    if fmt not in EXPORTERS:
        raise ArgumentError(f"unknown export format {fmt!r}; the formats are "
                            + ", ".join(EXPORTERS))
    module, name, fixed = EXPORTERS[fmt]
    try:
        fn = getattr(importlib.import_module(module), name)
    except ModuleNotFoundError as exc:
        if exc.name != module:
            raise
        raise ArgumentError(f"export format {fmt!r} needs {module}, which is not in this "
                            "installation of lineargraph") from None
    return update_wrapper(partial(fn, **fixed), fn) if fixed else fn


#: loaded on first use: the package import stays light
__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals())
