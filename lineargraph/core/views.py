"""Views of a system provided by the layers above the core.

A *view* is a function ``f(system, ...)`` that lives in a higher layer (the
drawing of :meth:`System.draw <lineargraph.core.system.System.draw>` is
:func:`lineargraph.teaching.drawing.draw`, which needs matplotlib).  The core
never imports those layers: it knows a view only by a ``"module:function"``
string (the package's own views are in the table below; other packages may
:func:`register_view` theirs), imported on the first call.  So ``import lineargraph.core`` stays light, the
dependencies point downward, and ``s.draw()`` still works.

Examples
--------
>>> resolve_view("draw")  # doctest: +ELLIPSIS
<function draw at 0x...>
"""

import importlib

from ..exceptions import ArgumentError

__all__ = ["register_view", "resolve_view"]

#: view name -> ``"module:function"`` string, replaced by the function on first use
#: (a string names the higher layer without importing it)
_VIEWS = {"draw": "lineargraph.teaching.drawing:draw"}


def register_view(name, target):
    """Register the view ``name`` as the function ``target``.

    Parameters
    ----------
    name : str
        The view's name (the method of :class:`~lineargraph.core.system.System`
        that calls it, e.g. ``"draw"``).
    target : str or callable
        ``"package.module:function"`` (imported on the first
        :func:`resolve_view`), or the function itself.

    Raises
    ------
    ArgumentError
        ``target`` is neither a callable nor a ``"module:function"`` string.

    Examples
    --------
    >>> register_view("draw", "lineargraph.teaching.drawing:draw")
    >>> register_view("draw", "lineargraph.teaching.drawing")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: view 'draw': target must be a callable or 'module:function', got 'lineargraph.teaching.drawing'
    """
    if not callable(target) and not (isinstance(target, str) and target.count(":") == 1):
        raise ArgumentError(f"view {name!r}: target must be a callable or 'module:function', "
                            f"got {target!r}")
    _VIEWS[name] = target


def resolve_view(name):
    """The function registered as the view ``name`` (its module imported on first use).

    Parameters
    ----------
    name : str
        A name given to :func:`register_view`.

    Returns
    -------
    callable

    Raises
    ------
    ArgumentError
        No view of that name is registered.

    Examples
    --------
    >>> resolve_view("draw").__module__
    'lineargraph.teaching.drawing'
    >>> resolve_view("sketch")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: no view 'sketch' is registered (registered: draw)
    """
    try:
        target = _VIEWS[name]
    except KeyError:
        raise ArgumentError(f"no view {name!r} is registered (registered: "
                            f"{', '.join(sorted(_VIEWS)) or 'none'})") from None
    if isinstance(target, str):
        module, function = target.split(":")
        target = _VIEWS[name] = getattr(importlib.import_module(module), function)
    return target
