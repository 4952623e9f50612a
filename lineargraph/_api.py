"""The package's argument contract: unknown keywords, optional extras and
the deprecated ``values=`` keyword.

Every public function that takes ``**kwargs`` passes what is left of them
to :func:`check_kwargs`; every public function checks the type of the
object it works on (a system, a model, a result) with :func:`expect`; every other public function is decorated with
:func:`checked_arguments`, which turns a call that does not fit its
signature into the same error; every import of an optional dependency goes
through :func:`require_extra`; every function that took ``values=`` for
parameter overrides resolves it with :func:`params_alias`.  The errors
come from :mod:`lineargraph.exceptions`.
"""

from __future__ import annotations

import difflib
import functools
import importlib
import inspect
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, TypeVar, Union

from .exceptions import ArgumentError, LineargraphError, MissingExtraError

if TYPE_CHECKING:
    import sympy

__all__ = ["check_kwargs", "checked_arguments", "expect", "require_extra", "params_alias",
           "suggest", "EXTRAS", "Node", "Port", "Value", "Names", "Params"]

# The type aliases of the public API's annotations (checked by mypy in the test run).
#: A node of a linear graph.
Node = Union[str, int]
#: A two-port's port: its two nodes.
Port = tuple[Node, Node]
#: A value: a number (SI), a string (an expression, or a number with a unit) or a
#: sympy expression.
Value = Union[float, int, str, "sympy.Basic"]
#: Names of elements, branches or variables.
Names = Sequence[str]
#: Parameter values by name (the ``params=`` keyword).
Params = Mapping[str, Any]

F = TypeVar("F", bound=Callable[..., Any])

#: Top-level module of an optional dependency -> its extra in ``pyproject.toml``.
EXTRAS = {
    "pint": "units",
    "control": "control",
    "pandas": "dataframe",
    "dask": "dask",
    "distributed": "dask",
    "tqdm": "progress",
    "numba": "numba",
    "nbformat": "teaching",
    "ipywidgets": "live",
}


def suggest(name: object, known: Iterable[object]) -> str:
    """``"; did you mean 'x'?"`` for the known name closest to ``name``, or ``""``.

    Examples
    --------
    >>> suggest("tend", ["t_end", "x0"])
    "; did you mean 't_end'?"
    >>> suggest("zzz", ["t_end"])
    ''
    """
    close = difflib.get_close_matches(str(name), sorted(map(str, known)), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _keywords(func, sig=None):
    if sig is None:
        try:
            sig = inspect.signature(func)
        except (TypeError, ValueError):
            return ()
    return [n for n, p in sig.parameters.items()
            if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and n not in ("self", "cls")]


def _unknown_keywords(name, bad, known):
    """The message of an unknown keyword (or several), with the suggestion."""
    bad = sorted(bad)
    words = "argument" if len(bad) == 1 else "arguments"
    return (f"{name}() got unknown keyword {words} "
            f"{', '.join(map(repr, bad))}{suggest(bad[0], known)}")


def check_kwargs(func: Callable[..., Any], kwargs: Mapping[str, Any],
                 known: Iterable[str] | None = None) -> None:
    """Raise :class:`~lineargraph.exceptions.ArgumentError` if ``kwargs`` is
    not empty.

    Parameters
    ----------
    func : callable or str
        The function that got ``kwargs`` (its name is used in the message,
        its keyword parameters for the suggestion), or its name.
    kwargs : dict
        The keyword arguments the function did not take.
    known : iterable of str, optional
        The keywords the function accepts (default: those of ``func``'s
        signature).

    Raises
    ------
    ArgumentError
        Naming the first unknown keyword, with the closest accepted one.

    Examples
    --------
    >>> def simulate(model, t_end, **kwargs):
    ...     check_kwargs(simulate, kwargs)
    >>> simulate(None, 1.0, tend=2.0)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: simulate() got unknown keyword argument 'tend'; did you mean 't_end'?
    """
    if not kwargs:
        return
    name = func if isinstance(func, str) else getattr(func, "__name__", str(func))
    if known is None:
        known = () if isinstance(func, str) else _keywords(func)
    raise ArgumentError(_unknown_keywords(name, kwargs, known))


def checked_arguments(func: F) -> F:
    """Decorate a public function without ``**kwargs`` so that a call that
    does not fit its signature raises
    :class:`~lineargraph.exceptions.ArgumentError` (an unknown keyword, a
    missing argument, too many positional arguments).

    A good call costs one extra frame: the arguments are bound to the
    signature (computed once, here) only when a :class:`TypeError` that is
    not a :class:`~lineargraph.exceptions.LineargraphError` escapes.  When
    they bind, that error came from inside the function and propagates
    unchanged.  ``functools.wraps`` keeps the name, the docstring (and its
    doctests) and, through ``__wrapped__``, the signature.  Decorate
    methods in the class body, under ``staticmethod``/``classmethod``.

    Parameters
    ----------
    func : function
        The public function.

    Returns
    -------
    function
        The checked function.

    Examples
    --------
    >>> @checked_arguments
    ... def modes(model, params=None):
    ...     return model
    >>> modes("RC", param={"R": 1})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: modes() got unknown keyword argument 'param'; did you mean 'params'?
    >>> modes()
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: modes() missing a required argument: 'model'
    >>> str(inspect.signature(modes))
    '(model, params=None)'
    """
    sig = inspect.signature(func)
    name = func.__name__
    known = _keywords(func, sig)
    takes = {n for n, p in sig.parameters.items()
             if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}

    @functools.wraps(func)
    def checked(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except TypeError as exc:
            if isinstance(exc, LineargraphError):
                raise
            try:
                sig.bind(*args, **kwargs)
            except TypeError as bad:
                unknown = [k for k in kwargs if k not in takes]
                if unknown:
                    raise ArgumentError(_unknown_keywords(name, unknown, known)) from None
                what = str(bad)
                raise ArgumentError(f"{name}() {'got ' if what.startswith('multiple') else ''}"
                                    f"{what}") from None
            raise

    checked.__checked_arguments__ = True  # type: ignore[attr-defined]
    return checked  # type: ignore[return-value]


#: What to do instead, for an object of one type given where another is expected.
_INSTEAD = {
    ("System", "StateModel"): "derive the model first: system.state_model()",
    ("StateModel", "System"): "pass the System the model was derived from",
    ("SimulationResult", "System"): "pass the System that was simulated",
    ("SimulationResult", "StateModel"): "pass the model that was simulated",
}


def expect(value: Any, types: type | tuple[type, ...], func: Callable[..., Any] | str,
           arg: str = "system", names: Sequence[str] | None = None) -> None:
    """Raise :class:`~lineargraph.exceptions.ArgumentError` unless ``value``
    is an instance of ``types``.

    Public functions call it on the object they work on before they read
    it, so that a wrong object (a model where a system is expected, a file
    name, ``None``) is named in one line rather than failing inside with an
    ``AttributeError``.

    Parameters
    ----------
    value : object
        The argument.
    types : type or tuple of type
        The accepted types (the caller's layer imports them; this module
        imports none of the package's classes).
    func : callable or str
        The function that got ``value`` (its name is used in the message).
    arg : str, optional
        The argument's name.
    names : sequence of str, optional
        The accepted types' names in the message (default: the names of
        ``types``), for a caller that tells the type without its class.

    Raises
    ------
    ArgumentError
        Naming the function, the argument, the accepted types and the type
        given, and what to do instead where that is known.

    Examples
    --------
    >>> def check(system):
    ...     expect(system, (dict, list), check)
    >>> check("RC")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ArgumentError: check(): system must be a dict or a list, got str 'RC'
    """
    if isinstance(value, types):
        return
    types = types if isinstance(types, tuple) else (types,)
    names = list(names) if names is not None else [t.__name__ for t in types]
    name = func if isinstance(func, str) else getattr(func, "__name__", str(func))
    wanted = names[0] if len(names) == 1 else ", a ".join(names[:-1]) + " or a " + names[-1]
    got = type(value).__name__
    shown = f" {value!r}" if isinstance(value, (str, int, float)) and len(repr(value)) <= 40 else ""
    hints = [_INSTEAD[(c.__name__, n)] for c in type(value).__mro__ for n in names
             if (c.__name__, n) in _INSTEAD]
    raise ArgumentError(f"{name}(): {arg} must be a {wanted}, got {got}{shown}"
                        + (f" ({hints[0]})" if hints else ""))


def require_extra(module: str, feature: str) -> Any:
    """Import the optional dependency ``module`` or raise
    :class:`~lineargraph.exceptions.MissingExtraError` naming the extra that
    installs it.

    Parameters
    ----------
    module : str
        Module to import (``"pandas"``, ``"tqdm.auto"``, ``"distributed"``);
        its top-level package must be a key of :data:`EXTRAS`.
    feature : str
        What needs it, for the message (``"to_dataframe()"``).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtraError
        When the dependency is not installed (an import error inside an
        installed dependency propagates unchanged).

    Examples
    --------
    >>> require_extra("numba", "backend='numba'").__name__   # doctest: +SKIP
    'numba'
    >>> import sys; saved = sys.modules.pop("pint", None)
    >>> sys.modules["pint"] = None   # as if pint were not installed
    >>> require_extra("pint", "values with units")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.MissingExtraError: values with units needs pint: pip install 'lineargraph[units]'
    >>> del sys.modules["pint"]
    >>> if saved is not None: sys.modules["pint"] = saved
    """
    top = module.split(".")[0]
    extra = EXTRAS[top]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        if exc.name is not None and exc.name != top and not exc.name.startswith(top + "."):
            raise
        raise MissingExtraError(f"{feature} needs {top}: pip install 'lineargraph[{extra}]'",
                                extra=extra, name=top) from None


def params_alias(func: str, params: Params | None,
                 values: Params | None) -> Params | None:
    """``params``, or the deprecated ``values=`` given instead.

    Parameters
    ----------
    func : str
        Name of the function, for the messages.
    params : dict or None
        The ``params=`` argument.
    values : dict or None
        The deprecated ``values=`` argument.

    Returns
    -------
    dict or None

    Raises
    ------
    ArgumentError
        When both are given.

    Warns
    -----
    DeprecationWarning
        When ``values=`` is given.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     params_alias("lti", None, {"R": 2.0}), str(w[0].message)
    ({'R': 2.0}, 'lti(values=...) is deprecated; use params=...')
    """
    if values is None:
        return params
    if params is not None:
        raise ArgumentError(f"{func}() got both params= and its deprecated alias values=; "
                            "give params= only")
    warnings.warn(f"{func}(values=...) is deprecated; use params=...", DeprecationWarning,
                  stacklevel=3)
    return values


def lazy_attributes(package: str, table: Mapping[str, tuple[str, str | None]],
                    namespace: dict, uncached: Iterable[str] = ()) -> tuple[Callable, Callable]:
    """The module ``__getattr__`` and ``__dir__`` of ``package`` whose names
    in ``table`` load on first use: ``name -> (module, attribute)``, the
    module absolute or relative to ``package`` (``".lti"``), the attribute
    None for the module itself.  A loaded name is kept in ``namespace`` (the
    package's ``globals()``) unless it is in ``uncached`` (a deprecated alias
    that warns on every use); ``__dir__`` lists them all but those.

    >>> ns = {}
    >>> getattr_, dir_ = lazy_attributes("json", {"dumps": ("json", "dumps")}, ns)
    >>> getattr_("dumps")([1]), "dumps" in ns, dir_()
    ('[1]', True, ['dumps'])
    """
    uncached = frozenset(uncached)

    def __getattr__(name):
        try:
            modname, attr = table[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        mod = importlib.import_module(modname, package if modname.startswith(".") else None)
        value = mod if attr is None else getattr(mod, attr)
        if name not in uncached:
            namespace[name] = value
        return value

    def __dir__():
        return sorted((set(namespace) | set(table)) - uncached)

    return __getattr__, __dir__
