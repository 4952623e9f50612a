"""The core's check of the system a public function works on.

:mod:`lineargraph.core.system` imports the modules whose functions take a
system (the tree, the classification, the formulation, the reduction, the
validation, the quantities), so those modules cannot import
:class:`~lineargraph.core.system.System`; this check knows the class by its
module and name (a subclass passes, as with ``isinstance``).
"""

from __future__ import annotations

from typing import Any, Callable

from .._api import expect

__all__ = ["expect_system"]


def expect_system(value: Any, func: Callable[..., Any] | str, arg: str = "system") -> None:
    """Raise :class:`~lineargraph.exceptions.ArgumentError` unless ``value``
    is a :class:`~lineargraph.System` (see :func:`lineargraph._api.expect`).

    Parameters
    ----------
    value : object
        The argument.
    func : callable or str
        The public function that got it.
    arg : str, optional
        The argument's name.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C", "b", value=1.0)
    >>> lg.normal_tree(s.state_model())
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: normal_tree(): system must be a System, got StateModel (pass the System the model was derived from)
    """
    if not any(c.__name__ == "System" and c.__module__ == _SYSTEM_MODULE
               for c in type(value).__mro__):
        expect(value, (), func, arg, names=("System",))


#: the module of :class:`~lineargraph.core.system.System`
_SYSTEM_MODULE = __name__.rpartition(".")[0] + ".system"
