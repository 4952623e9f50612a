"""One resolver of parameter values.

Every function that turns a model's (or a system's) parameters into
numbers -- :meth:`StateModel.numeric_values`, ``numeric_state_space``,
``analysis.lti.parameter_values``, the generated code, ``simulate``, the
studies, estimation and design -- calls :func:`resolve_parameters` with the
names the model knows, its own stored values and the caller's ``params``.

Examples
--------
>>> resolve_parameters(["R", "C"], {"R": 2.0}, {"C": 1e-3}, where="model 'RC'")
{'R': 2.0, 'C': 0.001}
>>> resolve_parameters(["R", "C"], {"R": 2.0}, {"Rx": 1.0}, where="model 'RC'")
Traceback (most recent call last):
...
lineargraph.exceptions.ParameterError: model 'RC': unknown parameter 'Rx'; did you mean 'R'? Its parameters are R, C
"""

import math
import numbers

from .._api import suggest
from ..exceptions import ArgumentError, ParameterError

__all__ = ["resolve_parameters", "parameter_number"]


def parameter_number(name, value):
    """``value`` as a finite float, or :class:`ParameterError` naming ``name``.

    Parameters
    ----------
    name : str
        The parameter, for the message.
    value : real number
        A Python, numpy or sympy real number (not a bool, a string or a
        complex number).

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        When ``value`` is not a real number or is not finite.

    Examples
    --------
    >>> parameter_number("R", 2)
    2.0
    >>> parameter_number("L", float("nan"))
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: parameter 'L': value nan is not a finite number (nan and inf are not finite)
    """
    if isinstance(value, bool):
        raise ParameterError(f"parameter {name!r}: value {value!r} is not a number")
    if not isinstance(value, numbers.Real):
        if getattr(value, "is_number", False) and getattr(value, "is_real", False):
            value = float(value)  # a sympy constant such as pi/2
        elif isinstance(value, numbers.Complex) or getattr(value, "is_number", False):
            raise ParameterError(f"parameter {name!r}: value {value!r} is complex, "
                                 "not a real number")
        else:
            raise ParameterError(f"parameter {name!r}: value {value!r} is not a number")
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(f"parameter {name!r}: value {value!r} is not a finite number "
                             "(nan and inf are not finite)")
    return v


def resolve_parameters(names, own=None, params=None, *, where="model", also=(),
                       allow_missing=False):
    """The numeric value of every parameter in ``names``: ``params``
    overriding ``own``.

    Parameters
    ----------
    names : iterable of str or sympy.Symbol
        The parameters the model knows, in the order of the result.
    own : mapping, optional
        The model's (system's) stored values by name; names not in
        ``names`` are ignored.
    params : mapping, optional
        The caller's values by name (str or symbol); each must be one of
        ``names`` or of ``also``.
    where : str
        The model, for the messages (``"model 'RC'"``).
    also : iterable of str
        Further names ``params`` may hold (inputs a function accepts in the
        same dict); they are checked by the caller and not returned.
    allow_missing : bool
        Leave out parameters without a value instead of raising.

    Returns
    -------
    dict
        Parameter name (str) to float, in the order of ``names``.

    Raises
    ------
    ParameterError
        Naming an unknown parameter in ``params`` (with the closest known
        name), the parameters that have no value, or a value that is not a
        finite real number.
    ArgumentError
        When ``params`` is not a mapping.

    Examples
    --------
    >>> resolve_parameters(["R", "C"], {"R": 2.0}, where="model 'RC'")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: model 'RC': no value for parameter(s) C; set them on the system or pass params={...}
    >>> resolve_parameters(["R", "C"], {"R": 2.0}, allow_missing=True)
    {'R': 2.0}
    """
    names = [str(n) for n in names]
    known = set(names)
    given = {}
    if params is not None:
        if not hasattr(params, "items"):
            raise ArgumentError(f"{where}: params must be a dict of name to value, "
                                f"got {type(params).__name__}")
        extra = {str(a) for a in also}
        for k, v in params.items():
            k = str(k)
            if k in known:
                given[k] = v
            elif k not in extra:
                hint = suggest(k, known | extra)
                raise ParameterError(
                    f"{where}: unknown parameter {k!r}{hint}{' Its' if hint else '; its'} "
                    f"parameters are {', '.join(names) or '(none)'}")
    own = own or {}
    out = {}
    missing = []
    for n in names:
        if n in given:
            out[n] = parameter_number(n, given[n])
        elif n in own and own[n] is not None:
            out[n] = parameter_number(n, own[n])
        elif not allow_missing:
            missing.append(n)
    if missing:
        raise ParameterError(f"{where}: no value for parameter(s) {', '.join(missing)}; "
                             "set them on the system or pass params={...}")
    return out
