"""Safe parsing of expression strings into sympy.

``sympy.sympify`` evaluates Python, so a saved model could run code.  This
module parses with :mod:`ast` and builds the sympy expression itself from a
whitelist: numbers, names, ``+ - * / **``, unary minus and calls of a few
mathematical functions.  Anything else is a :class:`ParseError` naming the
field being read.

Examples
--------
>>> from lineargraph.core.parsing import parse_expr
>>> parse_expr("n*Kt/(rho*L)")
Kt*n/(L*rho)
>>> parse_expr("__import__('os')")
Traceback (most recent call last):
...
lineargraph.exceptions.ParseError: expression: '__import__' is not an allowed function (in "__import__('os')")

Every other name is a plain :class:`sympy.Symbol` (``I``, ``N``, ``S``,
``gamma``, ``oo``, ``nan`` ... are symbols, not sympy's objects), except
``pi``, the number, and ``E``, which is refused: sympy reads it as Euler's
number, so a symbol ``E`` would mean one thing here and another wherever
the text is given to sympy.  Write ``exp(1)`` for the number.
:func:`expr_text` writes an expression so that :func:`parse_expr` gives
it back exactly.
"""

import ast
import math
import numbers
import re

import sympy as sp
from sympy.printing.str import StrPrinter

from ..exceptions import ParameterError, ParseError

__all__ = ["parse_expr", "to_expr", "as_expr", "expr_text", "expanded_terms", "expandable",
           "check_size",
           "FUNCTIONS", "IDENTIFIER", "REFUSED_NAMES", "MAX_EXPONENT", "MAX_EXPANDED_TERMS"]

#: Functions an expression string may call.
FUNCTIONS = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "exp": sp.exp, "log": sp.log,
    "sqrt": sp.sqrt, "tanh": sp.tanh, "sinh": sp.sinh, "cosh": sp.cosh,
    "atan": sp.atan, "asin": sp.asin, "acos": sp.acos, "Abs": sp.Abs,
    "abs": sp.Abs, "sign": sp.sign, "Heaviside": sp.Heaviside, "Min": sp.Min,
    "Max": sp.Max, "atan2": sp.atan2,
}
_CONSTANTS = {"pi": sp.pi}

#: Names an expression may not use, with the reason (sympy reads ``E`` as
#: Euler's number; here it is neither that nor a symbol).
REFUSED_NAMES = {
    "E": "it is Euler's number to sympy: write exp(1) for the number, "
         "another name (E_y, Ey ...) for a symbol",
}

#: Names of elements, nodes and symbols: Python identifiers.
IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

_BINOPS = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a ** b,
}


def parse_expr(text, field="expression", symbols=None):
    """Parse ``text`` into a sympy expression without evaluating Python.

    Parameters
    ----------
    text : str
        The expression, in Python syntax (``**`` for powers; ``^`` is
        accepted too).
    field : str
        What is being read, for the error message.
    symbols : dict, optional
        Names mapped to existing sympy objects; other names become plain
        :class:`sympy.Symbol`.

    Returns
    -------
    sympy.Expr

    Raises
    ------
    ParseError
        Naming ``field``, for anything but the whitelist, an exponent above
        :data:`MAX_EXPONENT` or an expression that would expand to more
        than :data:`MAX_EXPANDED_TERMS` terms (:func:`check_size`).

    Examples
    --------
    >>> parse_expr("2*x^2 + sin(t)")
    2*x**2 + sin(t)
    """
    if not isinstance(text, str):
        raise ParseError(f"{field}: expected a string, got {type(text).__name__}")
    src = text.replace("^", "**").strip()
    if not src:
        raise ParseError(f"{field}: empty expression")
    if len(src) > 20000:
        raise ParseError(f"{field}: expression too long ({len(src)} characters)")
    try:
        tree = ast.parse(src, mode="eval")
    except SyntaxError as exc:
        raise ParseError(f"{field}: not a valid expression ({exc.msg}) in {text!r}") from None
    except (RecursionError, MemoryError, ValueError):
        # CPython gives up on deeply nested input ("-"*20000 + "1") this way
        raise ParseError(f"{field}: expression nested too deeply ({len(src)} characters)") from None
    symbols = symbols or {}

    def build(node):
        if isinstance(node, ast.Expression):
            return build(node.body)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ParseError(f"{field}: only numbers are allowed as constants (in {text!r})")
            if isinstance(node.value, float) and not math.isfinite(node.value):
                raise ParseError(f"{field}: number {node.value} is not finite (in {text!r})")
            return sp.Integer(node.value) if isinstance(node.value, int) else sp.Float(node.value)
        if isinstance(node, ast.Name):
            name = node.id
            if name in symbols:
                return symbols[name]
            if name in _CONSTANTS:
                return _CONSTANTS[name]
            if name in REFUSED_NAMES:
                raise ParseError(f"{field}: name {name!r} is not allowed, {REFUSED_NAMES[name]} "
                                 f"(in {text!r})")
            if name in FUNCTIONS:
                raise ParseError(f"{field}: function {name!r} used without arguments (in {text!r})")
            if name.startswith("__"):
                raise ParseError(f"{field}: name {name!r} is not allowed (in {text!r})")
            return sp.Symbol(name)
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            left, right = build(node.left), build(node.right)
            if isinstance(node.op, ast.Pow):
                _check_power(left, right, field, text)
            return _BINOPS[type(node.op)](left, right)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            val = build(node.operand)
            return -val if isinstance(node.op, ast.USub) else val
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                raise ParseError(f"{field}: only calls of named functions are allowed (in {text!r})")
            fname = node.func.id
            if fname not in FUNCTIONS:
                raise ParseError(f"{field}: {fname!r} is not an allowed function (in {text!r})")
            if node.keywords:
                raise ParseError(f"{field}: keyword arguments are not allowed (in {text!r})")
            return FUNCTIONS[fname](*[build(a) for a in node.args])
        raise ParseError(
            f"{field}: {type(node).__name__} is not allowed in an expression (in {text!r})"
        )

    try:
        expr = build(tree)
    except ParseError:
        raise
    except (TypeError, ValueError, ZeroDivisionError, RecursionError) as exc:
        raise ParseError(f"{field}: cannot build {text!r}: {exc}") from None
    return check_size(expr, field, text=text)


#: Largest absolute value of a numeric exponent in an expression string.
MAX_EXPONENT = 1000


def _check_power(base, exp, field, text):
    """Refuse powers that would take for ever or eat the memory to build
    (``9**9**9``, ``2**-9999999``): sympy evaluates numeric powers exactly."""
    if not exp.is_Number:
        return
    if abs(exp) > MAX_EXPONENT:
        raise ParseError(f"{field}: exponent {exp} is too large (at most {MAX_EXPONENT}) in {text!r}")
    if base.is_Rational and exp.is_Integer:
        bits = max(int(base.p).bit_length(), int(base.q).bit_length())
        if bits * abs(int(exp)) > 200_000:
            raise ParseError(f"{field}: the number {base}**{exp} is too large in {text!r}")


#: Largest number of terms an expression may expand to (numerator and
#: denominator over a common denominator, :func:`expanded_terms`): a law,
#: ratio or value above it is refused, since expanding or cancelling it (as
#: the derivation does) would take minutes and gigabytes.
MAX_EXPANDED_TERMS = 2000


def expanded_terms(expr, cap=None):
    """An upper bound on the number of terms of ``expr`` written as one
    expanded fraction, computed from its tree without expanding anything.

    Every node is bounded as a fraction: the terms of its numerator, and
    its denominator as factors (bases with exponents).  A symbol, number
    or function call is one term (a call's arguments are bounded on their
    own, and the largest bound met anywhere in the tree is returned); a
    product multiplies the numerators' counts and adds the factors'
    exponents; a sum puts its terms over the least common multiple ``L``
    of their factors, the numerator being ``sum_i N_i * terms(L / D_i)``;
    an integer power ``b**n`` of a base of ``k`` terms expands to at most
    ``C(n + k - 1, k - 1)`` terms (the multinomial count), and a negative
    power puts the base into the denominator.  The result is the sum of the
    two counts (the numerator's alone when the denominator is one term), so it bounds what :func:`sympy.expand`,
    :func:`sympy.together` and :func:`sympy.cancel` build.

    Parameters
    ----------
    expr : sympy.Basic
        The expression.
    cap : int, optional
        Stop counting above this (the bound returned is then ``cap + 1``);
        default :data:`MAX_EXPANDED_TERMS` times 1000.

    Returns
    -------
    int

    Examples
    --------
    >>> expanded_terms(parse_expr("(a + b)**3"))
    4
    >>> import sympy as sp
    >>> expanded_terms(sp.sympify("(a + b + c + d)**1000")) > MAX_EXPANDED_TERMS
    True
    >>> expanded_terms(parse_expr("1/R1 + 1/R2"))
    2
    """
    cap = MAX_EXPANDED_TERMS * 1000 if cap is None else int(cap)
    over = cap + 1
    worst = 0
    memo = {}

    def clip(n):
        return n if n <= cap else over

    def den_terms(den):
        out = 1
        for tk, ek in den.values():
            out = clip(out * _multinomial(tk, ek, cap))
        return out

    def pair(e):
        # (terms of the numerator, {denominator factor: (its terms, exponent)})
        nonlocal worst
        got = memo.get(e)
        if got is not None:
            return got
        if e.is_Atom or not e.args:
            out = (1, {})
        elif e.is_Mul:
            num, den = 1, {}
            for a in e.args:
                n, d = pair(a)
                num = clip(num * n)
                for k, (tk, ek) in d.items():
                    den[k] = (tk, den.get(k, (tk, 0))[1] + ek)
            out = (num, den)
        elif e.is_Add:
            ps = [pair(a) for a in e.args]
            lcm = {}
            for _, d in ps:
                for k, (tk, ek) in d.items():
                    if ek > lcm.get(k, (tk, 0))[1]:
                        lcm[k] = (tk, ek)
            num = 0
            for n, d in ps:
                rest = n
                for k, (tk, ek) in lcm.items():
                    rest = clip(rest * _multinomial(tk, ek - d.get(k, (tk, 0))[1], cap))
                num = clip(num + rest)
            out = (num, lcm)
        elif e.is_Pow and e.exp.is_Integer:
            n, d = pair(e.base)
            k = abs(int(e.exp))
            if e.exp > 0:
                out = (_multinomial(n, k, cap), {b: (tb, eb * k) for b, (tb, eb) in d.items()})
            else:
                dn = den_terms(d)
                out = (_multinomial(dn, k, cap), {e.base: (n, k)})
        else:
            # a function call, a symbolic or fractional power: one term (a
            # generator of the polynomial ring), its arguments bounded apart
            for a in e.args:
                pair(a)
            out = (1, {})
        dt = den_terms(out[1])
        worst = max(worst, clip(out[0] + dt if dt > 1 else out[0]))
        memo[e] = out
        return out

    pair(expr if isinstance(expr, sp.Basic) else sp.sympify(expr, strict=True))
    return worst


def _multinomial(k, n, cap):
    """Terms of ``(sum of k terms)**n`` expanded, ``C(n + k - 1, k - 1)``,
    or ``cap + 1`` when that is above ``cap``."""
    if k <= 1 or n <= 1:
        return k if n == 1 else 1
    if k > cap or n > cap:
        return cap + 1
    r = 1
    # C(n + k - 1, m) with m = min(n, k - 1), computed stepwise so it stops at the cap
    m = min(n, k - 1)
    top = n + k - 1
    for i in range(1, m + 1):
        r = r * (top - m + i) // i
        if r > cap:
            return cap + 1
    return r


def expandable(*exprs, limit=None):
    """True when each of ``exprs`` expands to at most
    :data:`MAX_EXPANDED_TERMS` terms (:func:`expanded_terms`).

    The guard before every ``cancel``, polynomial domain or ``solve`` of
    the derivation (:mod:`lineargraph.core.reduction`,
    :mod:`lineargraph.core.model`): an expression built there from laws and
    ratios that passed :func:`check_size` one by one can still be large,
    and it is then kept as it is (exact, not cancelled) or refused.

    Parameters
    ----------
    *exprs : sympy.Basic
        The expressions.
    limit : int, optional
        Default :data:`MAX_EXPANDED_TERMS`.

    Returns
    -------
    bool

    Examples
    --------
    >>> expandable(parse_expr("(x + y)**3"), parse_expr("1/(a + b)"))
    True
    >>> expandable(parse_expr("(x + y)**999") * parse_expr("(x + z)**999"))
    False
    """
    limit = MAX_EXPANDED_TERMS if limit is None else limit
    return all(expanded_terms(e, cap=limit) <= limit for e in exprs)


def check_size(expr, field, limit=None, text=None):
    """Refuse ``expr`` when it would expand to more than ``limit`` terms.

    Parameters
    ----------
    expr : sympy.Basic
        The expression.
    field : str
        What is being read, for the error message (the element and its
        field).
    limit : int, optional
        Default :data:`MAX_EXPANDED_TERMS`.
    text : str, optional
        The text it was read from, quoted in the message.

    Returns
    -------
    sympy.Basic
        ``expr``.

    Raises
    ------
    ParseError
        Naming ``field``, the bound and the limit.

    Examples
    --------
    >>> check_size(parse_expr("(a + b)**2"), "element 'R1', value")
    (a + b)**2
    >>> import sympy as sp
    >>> check_size(sp.sympify("(a + b + c)**500"), "element 'R1', value")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: element 'R1', value: the expression expands to too many terms (more than 2000, the limit) in '(a + b + c)**500'
    """
    limit = MAX_EXPANDED_TERMS if limit is None else limit
    n = expanded_terms(expr, cap=limit)
    if n > limit:
        shown = text if text is not None else str(expr)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        raise ParseError(f"{field}: the expression expands to too many terms (more than "
                         f"{limit}, the limit) in {shown!r}")
    return expr


def to_expr(value, field="expression", symbols=None):
    """Turn a number, a string or a sympy object into a sympy expression.

    >>> to_expr(2.5), to_expr("R"), to_expr(None) is None
    (2.50000000000000, R, True)
    """
    if value is None:
        return None
    if isinstance(value, sp.Basic):
        return check_size(value, field)
    if isinstance(value, bool):
        raise ParseError(f"{field}: a boolean is not an expression")
    if isinstance(value, numbers.Integral):  # also numpy integers
        return sp.Integer(int(value))
    if isinstance(value, numbers.Real):  # also numpy floats
        return sp.Float(float(value))
    if isinstance(value, numbers.Complex):
        raise ParameterError(f"{field}: value {value!r} is complex, not a real number")
    if isinstance(value, str):
        return parse_expr(value, field, symbols)
    raise ParseError(f"{field}: cannot use a {type(value).__name__} as an expression")


class _ExactPrinter(StrPrinter):
    """``str`` of an expression that :func:`parse_expr` reads back: every
    double-precision float with all its digits (``0.3333333333333333``),
    Euler's number as ``exp(1)``."""

    def _print_Float(self, expr):
        if expr._prec == 53:
            return repr(float(expr))
        return super()._print_Float(expr)

    def _print_Exp1(self, expr):
        return "exp(1)"


def expr_text(expr):
    """The text of ``expr`` that :func:`parse_expr` reads back as ``expr``.

    Floats keep every digit and Euler's number is written ``exp(1)``; a
    symbol is its name, whatever sympy would make of that name
    (``parse_expr`` reads ``I``, ``N``, ``gamma``, ``nan`` ... as symbols).

    Parameters
    ----------
    expr : sympy.Basic or number
        The expression.

    Returns
    -------
    str

    Raises
    ------
    ParseError
        For an expression holding ``I``, ``oo``, ``zoo`` or ``nan`` (sympy's
        objects, not symbols of those names), which no text reads back as.

    Examples
    --------
    >>> e = parse_expr("gamma*N/3 + exp(1)*x + 0.1")
    >>> expr_text(e)
    'N*gamma/3 + exp(1)*x + 0.1'
    >>> parse_expr(expr_text(e)) == e
    True
    """
    expr = expr if isinstance(expr, sp.Basic) else sp.sympify(expr)
    if expr.has(sp.I, sp.oo, sp.zoo, sp.nan):
        raise ParseError(f"expression {expr} has no text that parse_expr reads back: "
                         "it is not finite and real")
    return _ExactPrinter().doprint(expr)


def as_expr(value, field="expression", symbols=None):
    """A caller's value as a sympy object, never running Python: the
    replacement of ``sympy.sympify`` for anything a caller may give.

    Strings go through :func:`parse_expr`; sympy objects are returned as
    they are; numbers (Python's or numpy's) are converted by sympy's
    strict conversion, which never parses a string.

    Parameters
    ----------
    value : str, number or sympy object
        The value.
    field : str
        What is being read, for the error message.
    symbols : dict, optional
        Names mapped to existing sympy objects, for a string.

    Returns
    -------
    sympy.Basic

    Raises
    ------
    ParseError
        Naming ``field``, for a string that is no safe expression, a
        boolean, ``None`` or any other value that is no number.

    Examples
    --------
    >>> import numpy as np
    >>> as_expr("2*R"), as_expr(np.float64(0.5)), as_expr(3)
    (2*R, 0.500000000000000, 3)
    >>> as_expr("__import__('os').system('true')", "input 'Vs'")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParseError: input 'Vs': only calls of named functions are allowed ...
    """
    if isinstance(value, str):
        return parse_expr(value, field, symbols)
    if isinstance(value, sp.Basic):
        return value
    if not isinstance(value, bool) and type(value).__name__ != "bool_":
        try:
            e = sp.sympify(value, strict=True)
        except (sp.SympifyError, TypeError, ValueError, AttributeError):
            e = None
        if isinstance(e, sp.Basic) and not isinstance(e, sp.logic.boolalg.BooleanAtom):
            return e
    raise ParseError(f"{field}: cannot use {value!r} ({type(value).__name__}) as an expression")
