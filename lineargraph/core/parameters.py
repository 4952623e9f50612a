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

import sympy as sp

from .._api import suggest
from ..exceptions import ArgumentError, ParameterError

__all__ = ["resolve_parameters", "parameter_number", "checked_range", "check_not_singular",
           "RULES"]

#: the ranges a parameter may be restricted to: a linear one-port's value and a
#: piston's area must be positive, every other parameter nonzero
RULES = ("positive", "nonzero")


def checked_range(symbol, value, element=None, rule="nonzero"):
    """``value`` (a finite float) if it is in the range ``rule`` allows, or
    :class:`ParameterError` naming ``element`` and ``symbol``: the one range
    check of :meth:`System.set_values`, of a declaration and of every
    ``params=`` (``resolve_parameters(..., rules=...)``).

    Parameters
    ----------
    symbol : str
        The parameter.
    value : float
        Its value, already checked to be a finite real number.
    element : str, optional
        The element owning the parameter, for the message.
    rule : {"positive", "nonzero"} or None
        The range (None: any finite value).

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        When ``value`` is out of range.

    Examples
    --------
    >>> checked_range("R", 2.0, "R", "positive")
    2.0
    >>> checked_range("R", -1.0, "R", "positive")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: element 'R': parameter R must be positive, got -1.0
    """
    if rule not in RULES and rule is not None:
        raise ArgumentError(f"checked_range(): rule must be one of {', '.join(RULES)} or None, "
                            f"got {rule!r}")
    where = f"element {element!r}: parameter" if element is not None else "parameter"
    if rule == "positive" and not value > 0:
        raise ParameterError(f"{where} {symbol} must be positive, got {value}")
    if rule == "nonzero" and value == 0:
        raise ParameterError(f"{where} {symbol} must not be zero")
    return value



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
    try:
        v = float(value)
    except OverflowError:  # an int such as 10**400
        raise ParameterError(f"parameter {name!r}: value is not a finite number (too large for "
                             "a float)") from None
    if not math.isfinite(v):
        raise ParameterError(f"parameter {name!r}: value {value!r} is not a finite number "
                             "(nan and inf are not finite)")
    return v


def resolve_parameters(names, own=None, params=None, *, where="model", also=(),
                       allow_missing=False, rules=None):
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
    rules : mapping, optional
        Parameter name to ``(element, rule)``, the range of each value
        (:meth:`System.parameter_rules`, :attr:`StateModel.rules`): every
        value from ``params`` is checked by :func:`checked_range` as
        :meth:`System.set_values` checks it.

    Returns
    -------
    dict
        Parameter name (str) to float, in the order of ``names``.

    Raises
    ------
    ParameterError
        Naming an unknown parameter in ``params`` (with the closest known
        name), the parameters that have no value, a value that is not a
        finite real number, or (with ``rules``) one out of its range, with
        its element.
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
    >>> resolve_parameters(["R"], {}, {"R": 0.0}, rules={"R": ("R1", "positive")})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: element 'R1': parameter R must be positive, got 0.0
    """
    names = [n if type(n) is str else str(n) for n in names]
    given = {}
    if params is not None:
        known = set(names)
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
    stored = own.get
    for n in names:
        if n in given:
            out[n] = parameter_number(n, given[n])
            if rules and n in rules:
                out[n] = checked_range(n, out[n], *rules[n])
            continue
        v = stored(n)
        if v is not None:
            # a finite float as it is (what System.set_values stores), anything else checked
            out[n] = v if type(v) is float and v - v == 0.0 else parameter_number(n, v)
        elif not allow_missing:
            missing.append(n)
    if missing:
        raise ParameterError(f"{where}: no value for parameter(s) {', '.join(missing)}; "
                             "set them on the system or pass params={...}")
    return out


_UNDEFINED = (sp.zoo, sp.oo, -sp.oo, sp.nan)


def check_not_singular(exprs, values, *, rules=None, where="model"):
    """:class:`ParameterError` when the parameter ``values`` make one of
    ``exprs`` infinite or undefined (a ``1/R`` with ``R = 0``, a
    ``1/(N1 - N2)`` with ``N1 = N2``), naming the parameters at fault and
    their elements; nothing otherwise.

    A parameter is at fault when the expression is finite with that one
    parameter left symbolic; when no single one is, every parameter of the
    expression is named.

    Parameters
    ----------
    exprs : iterable of sympy.Expr
        The model's expressions (right-hand sides, matrix entries).
    values : mapping
        Parameter symbol (or name) to number.
    rules : mapping, optional
        Parameter name to ``(element, rule)``, for the elements' names.
    where : str
        The model, for the message.

    Raises
    ------
    ParameterError
        Naming the parameters (with their values and elements) and the
        expression.

    Examples
    --------
    >>> import sympy as sp
    >>> R, x = sp.symbols("R x")
    >>> check_not_singular([x / R], {R: 2.0})
    >>> check_not_singular([x / R], {R: 0.0}, rules={"R": ("R1", "nonzero")})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: model: parameter R = 0.0 (element 'R1') makes the model singular: x/R is not finite there
    """
    subs = {}
    for k, v in dict(values).items():
        subs[k if isinstance(k, sp.Symbol) else sp.Symbol(str(k))] = sp.Float(v)
    for e in exprs:
        e = sp.sympify(e)
        if not e.xreplace(subs).has(*_UNDEFINED):
            continue
        own = sorted((p for p in e.free_symbols if p in subs), key=lambda p: p.name)
        fault = [p for p in own if not e.xreplace(
            {q: v for q, v in subs.items() if q != p}).has(*_UNDEFINED)] or own
        rules = rules or {}
        named = ", ".join(f"{p.name} = {float(subs[p])}" + (
            f" (element {rules[p.name][0]!r})" if rules.get(p.name, (None,))[0] is not None
            else "") for p in fault)
        raise ParameterError(f"{where}: parameter{'s' if len(fault) > 1 else ''} {named} "
                             f"make{'' if len(fault) > 1 else 's'} the model singular: {e} is "
                             "not finite there")
