"""SI units and dimensions of every domain variable and parameter; values with units.

The vocabulary the core needs to accept a value such as ``"0.0263 mH"``:
the SI dimension algebra (:class:`Dimension`), the unit of each domain
variable and element parameter (a two-port's from its ports' domains) and
:func:`to_si`, which converts a value with a unit through pint (an optional
extra, imported on first use).  The dimension checker that reads derived
models lives in :mod:`lineargraph.units`.

Examples
--------
>>> from lineargraph.core.quantities import dimension, to_si
>>> to_si("99.5 g*cm^2", element="J1", expected="kg*m^2")
9.95e-06
>>> str(dimension("N*m/rad")), str(dimension("V/A"))
('N*m (kg*m^2/s^2)', 'ohm (kg*m^2/(s^3*A^2))')
"""

import math
import re
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from .domains import DOMAINS
from .._api import checked_arguments, require_extra
from .elements import ENERGY_VARIABLES, KINDS
from .parsing import to_expr
from ..exceptions import UnitError
from .arguments import expect_system

__all__ = ["ureg", "Dimension", "dimension", "variable_unit", "energy_unit", "parameter_unit",
           "parameter_dimension", "to_si", "dimension_of"]

_UREG = None


@checked_arguments
def ureg():
    """The shared pint UnitRegistry (pint imported on first use).

    >>> ureg().Quantity("1 mH").to("H").magnitude
    0.001
    """
    global _UREG
    if _UREG is None:
        pint = require_extra("pint", "values with units")
        _UREG = pint.UnitRegistry()
    return _UREG


# ------------------------------------------------------------------ dimensions
_BASE = (("[mass]", "kg"), ("[length]", "m"), ("[time]", "s"), ("[current]", "A"),
         ("[temperature]", "K"), ("[substance]", "mol"), ("[luminosity]", "cd"))
_BASE_NAMES = [b for b, _ in _BASE]


@dataclass(frozen=True)
class Dimension:
    """A physical dimension: exponents of the SI base dimensions.

    Build one with :func:`dimension`; multiply, divide and raise to
    rational powers; ``str`` shows a familiar unit when one fits.

    >>> d = dimension("m/s") / dimension("s")
    >>> str(d), d == dimension("m/s^2"), dimension("1").dimensionless
    ('m/s^2', True, True)
    """

    exps: tuple  # tuple of Fraction, one per entry of _BASE

    def __mul__(self, other):
        return Dimension(tuple(a + b for a, b in zip(self.exps, other.exps)))

    def __truediv__(self, other):
        return Dimension(tuple(a - b for a, b in zip(self.exps, other.exps)))

    def __pow__(self, k):
        k = Fraction(k)
        return Dimension(tuple(a * k for a in self.exps))

    @property
    def dimensionless(self):
        return all(a == 0 for a in self.exps)

    def si(self):
        """The dimension as a product of SI base units, e.g. ``kg*m/s^2``."""
        num, den = [], []
        for (_, u), e in zip(_BASE, self.exps):
            if e == 0:
                continue
            side = num if e > 0 else den
            e = abs(e)
            side.append(u if e == 1 else f"{u}^{e}" if e.denominator == 1 else f"{u}^({e})")
        if not num and not den:
            return "1"
        s = "*".join(num) if num else "1"
        if den:
            s += "/" + (den[0] if len(den) == 1 else "(" + "*".join(den) + ")")
        return s

    def __str__(self):
        si = self.si()
        name = unit_names().get(self)
        if name is None or name.replace(" ", "") == si:
            return si
        return f"{name} ({si})"

    def __repr__(self):
        return f"Dimension({self.si()!r})"


_DIM_CACHE = {}
_NAMED = None


@checked_arguments
def dimension(unit):
    """The :class:`Dimension` of a pint unit string (or a Dimension).

    Raises :class:`UnitError` for a string pint cannot read.

    Parameters
    ----------
    unit : str or Dimension
        A pint unit string.

    Examples
    --------
    >>> dimension("Pa*s/m^3") == dimension("kg/(m^4*s)")
    True
    """
    if isinstance(unit, Dimension):
        return unit
    if unit in _DIM_CACHE:
        return _DIM_CACHE[unit]
    if not isinstance(unit, str):
        raise UnitError(f"a unit must be a string, got {unit!r}")
    _guard_quantity_text(unit, "unit")
    d = _si_dimension(unit)
    if d is not None:  # the SI units the package writes itself: no pint needed
        _DIM_CACHE[unit] = d
        return d
    reg = ureg()
    try:
        dims = reg.get_dimensionality(unit.replace("^", "**"))
    except Exception as exc:  # pint raises many types
        raise UnitError(f"cannot read {unit!r} as a unit ({exc})") from None
    unknown = set(dims) - set(_BASE_NAMES)
    if unknown:
        raise UnitError(f"unit {unit!r} has a non-SI base dimension {sorted(unknown)[0]}")
    d = Dimension(tuple(Fraction(dims.get(b, 0)).limit_denominator(1000) for b in _BASE_NAMES))
    _DIM_CACHE[unit] = d
    return d


#: The coherent SI units (no prefix) as exponents of (kg, m, s, A, K, mol, cd):
#: every unit the package writes itself (domains, element kinds) is a
#: product of powers of these, so reading it needs no pint.
_SI_UNITS = {
    "kg": (1,), "m": (0, 1), "s": (0, 0, 1), "A": (0, 0, 0, 1), "K": (0, 0, 0, 0, 1),
    "mol": (0, 0, 0, 0, 0, 1), "cd": (0, 0, 0, 0, 0, 0, 1), "rad": (), "1": (),
    "N": (1, 1, -2), "J": (1, 2, -2), "W": (1, 2, -3), "Pa": (1, -1, -2), "Hz": (0, 0, -1),
    "C": (0, 0, 1, 1), "V": (1, 2, -3, -1), "ohm": (1, 2, -3, -2), "S": (-1, -2, 3, 2),
    "F": (-1, -2, 4, 2), "H": (1, 2, -2, -2), "Wb": (1, 2, -2, -1), "T": (1, 0, -2, -1),
}
_SI_TOKEN = re.compile(r"\s*(\*\*|\^|[*/()]|[A-Za-z]+|-?[0-9]+(?:/[0-9]+)?)")


def _si_dimension(unit):
    """The Dimension of ``unit`` when it is a product, quotient and integer
    powers of :data:`_SI_UNITS` (``"N*m*s/rad"``, ``"(V)/(rad/s)"``,
    ``"kg*m^2"``), else None (pint reads it)."""
    text = unit.replace("**", "^")
    pos, toks = 0, []
    while pos < len(text):
        m = _SI_TOKEN.match(text, pos)
        if m is None:
            return None
        toks.append(m.group(1))
        pos = m.end()
        if text[pos:].strip() == "":
            break
    toks.append(None)
    at = [0]

    def peek():
        return toks[at[0]]

    def take():
        at[0] += 1
        return toks[at[0] - 1]

    def atom():
        tok = take()
        if tok == "(":
            d = product()
            if take() != ")":
                raise ValueError
        elif tok in _SI_UNITS:
            e = _SI_UNITS[tok]
            d = Dimension(tuple(Fraction(e[i] if i < len(e) else 0) for i in range(len(_BASE))))
        else:
            raise ValueError
        if peek() == "^":
            take()
            k = take()
            if k is None or not re.fullmatch(r"-?[0-9]+", k):
                raise ValueError
            d = d ** int(k)
        return d

    def product():
        d = atom()
        while peek() in ("*", "/"):
            d = d * atom() if take() == "*" else d / atom()
        return d

    try:
        d = product()
    except (ValueError, IndexError):
        return None
    return d if peek() is None else None


_ONE = Dimension((Fraction(0),) * len(_BASE))
_TIME = None


def time_dimension():
    """The dimension of time (``s``), made once.

    Returns
    -------
    Dimension

    Examples
    --------
    >>> time_dimension() == dimension("ms")
    True
    """
    global _TIME
    if _TIME is None:
        _TIME = dimension("s")
    return _TIME


def unit_names():
    """Familiar unit names by dimension (first name wins): the units of the
    domains' variables and of the element kinds' parameters, and a few more.

    Returns
    -------
    dict
        :class:`Dimension` to unit name.

    Examples
    --------
    >>> unit_names()[dimension("kg*m^2/(s^3*A)")]
    'V'
    """
    global _NAMED
    if _NAMED is None:
        names = [d.across_unit for d in DOMAINS.values()] + [d.through_unit for d in DOMAINS.values()]
        names += [k.param_unit for k in KINDS.values() if k.param_unit]
        names += ["W", "J", "kg", "m", "m^2", "1/m^2", "s", "m^3", "N*m/A"]
        table = {}
        for n in names:
            d = dimension(n)
            if d.dimensionless:
                continue
            table.setdefault(d, n)
        _NAMED = table
    return _NAMED


@checked_arguments
def energy_unit(domain, etype):
    """SI unit of the energy variable of a storage element of ``domain``:
    the integral of its through variable (``etype="A"``: charge, momentum,
    volume, heat) or of its across variable (``"T"``: flux linkage,
    displacement, angle; also a tracked state, :meth:`lineargraph.System.track`).

    Parameters
    ----------
    domain : str
        Domain name.
    etype : {"A", "T"}
        The energy type.

    Examples
    --------
    >>> energy_unit("rotational", "T"), energy_unit("fluid", "A"), energy_unit("thermal", "T")
    ('rad', 'm^3', 'K*s')
    """
    entry = ENERGY_VARIABLES.get((domain, etype))
    if entry is not None:
        return entry[2]
    d = DOMAINS.get(domain)
    if d is None or etype not in ("A", "T"):
        raise UnitError(f"no energy variable of type {etype!r} in domain {domain!r}")
    return f"{d.through_unit if etype == 'A' else d.across_unit}*s"


@checked_arguments
def variable_unit(domain, which):
    """SI unit of the ``"across"`` or ``"through"`` variable of ``domain``.

    Parameters
    ----------
    domain : str
        Domain name.
    which : {"across", "through"}
        The variable.

    Examples
    --------
    >>> variable_unit("fluid", "through")
    'm^3/s'
    """
    d = DOMAINS.get(domain)
    if d is None:
        raise UnitError(f"unknown domain {domain!r}")
    if which == "across":
        return d.across_unit
    if which == "through":
        return d.through_unit
    raise UnitError(f"which must be 'across' or 'through', got {which!r}")


def port_domains(system, el):
    """The domain of each port of element ``el`` of ``system`` (told from the
    nodes where the branch has none yet).

    Parameters
    ----------
    system : lineargraph.System
    el : lineargraph.core.elements.Element

    Returns
    -------
    list of str or None

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> port_domains(s, s.elements["motor"])
    ['electrical', 'rotational']
    """
    doms = []
    for b in el.branches:
        u, v, d = system.branch(b)
        dom = d.get("domain")
        if dom is None:  # fixed by validation from the nodes
            dom = system.graph.nodes[u].get("domain") or system.graph.nodes[v].get("domain")
        doms.append(dom)
    return doms


def _two_port_unit(system, el):
    doms = port_domains(system, el)
    if None in doms or any(d not in DOMAINS for d in doms):
        return None
    d1, d2 = DOMAINS[doms[0]], DOMAINS[doms[1]]
    if el.kind.name == "transformer":
        return f"({d1.across_unit})/({d2.across_unit})"
    return f"({d1.across_unit})/({d2.through_unit})"


@checked_arguments
def parameter_dimension(system, element):
    """The :class:`Dimension` the parameter (expression) of ``element`` must
    have, or None when the kind does not fix it (sources, nonlinear laws,
    a two-port whose port domains are not known yet).

    Parameters
    ----------
    system : System
        The system.
    element : str
        Element name.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    >>> str(parameter_dimension(s, "pst"))
    '1/m^2'
    """
    expect_system(system, parameter_dimension)
    el = system.elements.get(element)
    if el is None:
        raise UnitError(f"no element named {element!r}")
    if el.kind.param_unit is not None:
        return dimension(el.kind.param_unit)
    if el.etype.is_two_port:
        u = _two_port_unit(system, el)
        return None if u is None else dimension(u)
    return None


@checked_arguments
def parameter_unit(system, element):
    """The SI unit (pint syntax) of the value given for ``element`` (its
    ``value=`` or ``set_values`` entry), or None when not fixed.

    For a one-port it is the unit of its kind; for a two-port whose
    parameter is one symbol, the unit of the ratio or modulus; when the
    parameter is an expression of one symbol (``"1/rho"``, a piston's
    ``1/A``), the unit of that symbol.

    Parameters
    ----------
    system : System
        The system.
    element : str
        Element name.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> parameter_unit(s, "motor")
    '(V)/(rad/s)'
    >>> s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A"); parameter_unit(s, "pst")
    'm^2'
    """
    expect_system(system, parameter_unit)
    el = system.elements.get(element)
    if el is None:
        return None
    if el.kind.param_unit is not None:
        return el.kind.param_unit
    if el.area is not None:
        return "m^2"
    if el.etype.is_two_port:
        unit = _two_port_unit(system, el)
        if unit is None or el.param is None or el.param.is_Symbol:
            return unit
        syms = list(el.param.free_symbols)
        if len(syms) != 1:
            return None
        found = {}
        try:
            infer_dimensions(el.param, dimension(unit), {}, found)
        except UnitError:
            return None
        d = found.get(syms[0])
        return None if d is None else d.si()
    return None


# ------------------------------------------------------------ unit strings
_POW_NUMBER = re.compile(r"(\*\*|\^)\s*\(?\s*[-+]?\s*(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?")


#: Two numbers with only spaces between them (``"10 6"``).
_SIDE_BY_SIDE = re.compile(r"(\d|\d\.)\s+[+-]?(\d|\.\d)")


def _guard_quantity_text(text, where):
    """Refuse quantity strings that could make pint compute for ever
    (``9**9**9``) or are absurdly long; ``where`` prefixes the message."""
    if len(text) > 200:
        raise UnitError(f"{where}: {text[:40]!r}... is too long to be a quantity")
    odd = next((c for c in text if ord(c) > 127), None)
    if odd is not None:  # a typographic minus or times sign would be read as something else
        hint = " (write '-' for the minus sign)" if odd in "\u2212\u2012\u2013\u2014" else ""
        raise UnitError(f"{where}: character {odd!r} (U+{ord(odd):04X}) in {text!r} is not "
                        f"allowed in a quantity{hint}")
    if _SIDE_BY_SIDE.search(text):  # pint multiplies them: '10 6' would be 60
        raise UnitError(f"{where}: two numbers side by side in {text!r} (pint would multiply "
                        "them): write one number, such as 10e-6, or an explicit '*'")
    for m in _POW_NUMBER.finditer(text):
        try:
            big = abs(float(m.group(0).lstrip("*^ (").replace(" ", ""))) > 64
        except ValueError:
            big = True
        if big:
            raise UnitError(f"{where}: exponent too large in {text!r}")
    if re.search(r"(\*\*|\^)[^*^+/-]*(\*\*|\^)", text.replace(" ", "")):
        raise UnitError(f"{where}: chained powers are not allowed in {text!r}")


@checked_arguments
def to_si(text, element=None, expected=None):
    """Convert a value string with a unit to an SI float.

    Parameters
    ----------
    text : str
        A quantity such as ``"0.0263 mH"``, ``"99.5 g*cm^2"``, ``"8130 rpm"``.
        A string without a unit is a plain number, i.e. already SI.
    element : str, optional
        Element the value is for (named in error messages).
    expected : str, optional
        The SI unit the value must have (pint syntax); without it the
        value is converted to SI base units.

    Raises
    ------
    UnitError
        Naming the element, the unit given and the unit expected when they
        do not fit, or when the text is not a quantity.

    Examples
    --------
    >>> to_si("0.0263 mH", element="L", expected="H")
    2.63e-05
    >>> round(to_si("8130 rpm", expected="rad/s"), 3)
    851.372
    >>> to_si("3 kg", element="J1", expected="kg*m^2")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.UnitError: element 'J1': value '3 kg' has unit kg, which does not fit the expected kg*m^2
    """
    if not isinstance(text, str):
        raise UnitError(f"element {element!r}: a value with a unit must be a string, got {text!r}")
    _guard_quantity_text(text, f"element {element!r}: value")
    reg = ureg()
    try:
        q = reg.Quantity(text.replace("^", "**"))
    except Exception as exc:  # pint raises many types
        raise UnitError(f"element {element!r}: cannot read {text!r} as a quantity ({exc})") from None
    if not hasattr(q, "units"):  # pint may return a bare number
        return float(q)
    if q.unitless:
        # no unit written: a plain number, SI by definition
        return float(q.magnitude)
    if expected is None:
        return _tidy_float(q.to_base_units().magnitude)
    try:
        target = reg.parse_units(expected.replace("^", "**"))
    except Exception as exc:
        raise UnitError(f"element {element!r}: cannot read the expected unit {expected!r} ({exc})") \
            from None
    try:
        return _tidy_float(q.to(target).magnitude)
    except Exception:
        exp_s = dimension(expected).si()
        shown = expected if exp_s == expected.replace("**", "^") else f"{expected} (= {exp_s})"
        raise UnitError(
            f"element {element!r}: value {text!r} has unit {format(q.units, '~C').replace('**', '^')}, "
            f"which does not fit the expected {shown}"
        ) from None


def _tidy_float(x):
    """``x`` rounded to 15 significant digits (drops conversion noise)."""
    x = float(x)
    return float(f"{x:.15g}") if math.isfinite(x) else x


# --------------------------------------------------- expression dimensions
_DIMLESS_FUNCS = (sp.sin, sp.cos, sp.tan, sp.exp, sp.log, sp.tanh, sp.sinh, sp.cosh,
                  sp.atan, sp.asin, sp.acos)


class UnknownDimension(Exception):
    """Raised by :func:`expression_dimension` for a symbol with no dimension
    in the table; ``symbol`` is that symbol.  Callers turn it into a
    :class:`~lineargraph.exceptions.UnitError` or a finding naming the element.

    Examples
    --------
    >>> import sympy as sp
    >>> try:
    ...     lookup_dimension(sp.Symbol("q"), {})
    ... except UnknownDimension as u:
    ...     print(u.symbol)
    q
    """

    def __init__(self, symbol):
        super().__init__(str(symbol))
        self.symbol = symbol


def lookup_dimension(sym, table):
    """The dimension of symbol ``sym`` in ``table`` (keys: symbols or names).

    Parameters
    ----------
    sym : sympy.Symbol
    table : mapping
        Symbol or name to a unit string or :class:`Dimension`.

    Returns
    -------
    Dimension

    Raises
    ------
    UnknownDimension
        When ``sym`` is not in ``table``.

    Examples
    --------
    >>> import sympy as sp
    >>> str(lookup_dimension(sp.Symbol("R"), {"R": "ohm"}))
    'ohm (kg*m^2/(s^3*A^2))'
    """
    d = table.get(sym)
    if d is None:
        d = table.get(sym.name)
    if d is None:
        raise UnknownDimension(sym)
    return dimension(d)


def _exponent(e, where):
    if e.is_Rational:
        return Fraction(int(e.p), int(e.q))
    if e.is_Float:
        return Fraction(float(e)).limit_denominator(1000)
    return None


def _mismatch(parts, where):
    raise UnitError(
        f"{where}: terms of different dimensions are added: "
        + "; ".join(f"{sp.sstr(t)} [{d}]" for t, d in parts)
    )


def expression_dimension(expr, table, where, notes):
    """Dimension of ``expr`` (None for a pure number, which takes any
    dimension it is added to).

    Parameters
    ----------
    expr : sympy.Expr
    table : mapping
        Symbol or name to a unit string or :class:`Dimension`.
    where : str
        Named in error messages.
    notes : list
        Receives the messages of doubtful but accepted terms (a plain
        number in the argument of a function).

    Returns
    -------
    Dimension or None

    Raises
    ------
    UnitError
        On terms of different dimensions added, a dimensioned exponent or
        function argument.
    UnknownDimension
        On a symbol with no dimension in ``table``.

    Examples
    --------
    >>> import sympy as sp
    >>> R, i = sp.symbols("R i")
    >>> str(expression_dimension(R * i, {"R": "ohm", "i": "A"}, "law", []))
    'V (kg*m^2/(s^3*A))'
    """
    if expr.is_Number or expr in (sp.pi, sp.E):
        return None
    if expr.is_Symbol:
        return lookup_dimension(expr, table)
    if expr.is_Add:
        parts = []
        for a in expr.args:
            d = expression_dimension(a, table, where, notes)
            if d is not None:
                parts.append((a, d))
        dims = {d for _, d in parts}
        if len(dims) > 1:
            _mismatch(parts, where)
        return dims.pop() if dims else None
    if expr.is_Mul:
        out, wild = _ONE, False
        for a in expr.args:
            d = expression_dimension(a, table, where, notes)
            if d is not None:
                out = out * d
            else:
                wild = True
        # a plain number times dimensionless factors (12*sin(100*t)) is a
        # number in SI units, like a plain number alone
        return None if wild and out.dimensionless else out
    if expr.is_Pow:
        base, e = expr.args
        db = expression_dimension(base, table, where, notes)
        k = _exponent(e, where)
        if k is None:
            de = expression_dimension(e, table, where, notes)
            if de is not None and not de.dimensionless:
                raise UnitError(f"{where}: the exponent of {sp.sstr(expr)} has dimension {de}")
            if db is not None and not db.dimensionless:
                raise UnitError(
                    f"{where}: {sp.sstr(base)} [{db}] is raised to a non-numeric power in "
                    f"{sp.sstr(expr)}")
            return None if db is None else _ONE
        return None if db is None else db ** k
    if isinstance(expr, _DIMLESS_FUNCS):
        (arg,) = expr.args
        d = expression_dimension(arg, table, where, notes)
        if d is not None and not d.dimensionless:
            msg = (f"{where}: the argument of {type(expr).__name__}() in {sp.sstr(expr)} has "
                   f"dimension {d}; it must be dimensionless")
            if arg.atoms(sp.Float) or any(abs(i) > 1 for i in arg.atoms(sp.Integer)):
                notes.append(msg + " (a plain number in it is taken as SI)")
            else:
                raise UnitError(msg)
        return None if d is None else _ONE
    if isinstance(expr, sp.Abs):
        return expression_dimension(expr.args[0], table, where, notes)
    if isinstance(expr, (sp.sign, sp.Heaviside)):
        expression_dimension(expr.args[0], table, where, notes)
        return _ONE
    if isinstance(expr, (sp.Min, sp.Max)):
        parts = [(a, expression_dimension(a, table, where, notes)) for a in expr.args]
        parts = [(a, d) for a, d in parts if d is not None]
        dims = {d for _, d in parts}
        if len(dims) > 1:
            _mismatch(parts, where)
        return dims.pop() if dims else None
    if isinstance(expr, sp.atan2):
        parts = [(a, expression_dimension(a, table, where, notes)) for a in expr.args]
        parts = [(a, d) for a, d in parts if d is not None]
        if len({d for _, d in parts}) > 1:
            _mismatch(parts, where)
        return _ONE
    raise UnitError(f"{where}: cannot tell the dimension of {sp.sstr(expr)}")


def infer_dimensions(expr, target, table, found):
    """Give unknown symbols of ``expr`` the dimensions that make ``expr``
    have dimension ``target``.

    Parameters
    ----------
    expr : sympy.Expr
    target : str or Dimension
        The dimension ``expr`` must have.
    table : mapping
        The known dimensions (symbol or name to unit or :class:`Dimension`).
    found : dict
        Receives symbol to :class:`Dimension` for the symbols inferred.

    Returns
    -------
    dict
        ``found``.

    Examples
    --------
    >>> import sympy as sp
    >>> c, w = sp.symbols("c w")
    >>> found = infer_dimensions(c * sp.tanh(w), "N*m", {"w": "rad/s"}, {})
    >>> str(found[c])
    'N*m (kg*m^2/s^2)'
    """
    both = ChainedTable(table, found)

    def known_dim(e):
        try:
            return True, expression_dimension(e, both, "", [])
        except UnknownDimension:
            return False, None
        except UnitError:
            return True, None

    def go(e, tgt):
        if tgt is None:
            return
        if e.is_Symbol:
            if both.get(e) is None and both.get(e.name) is None:
                found[e] = tgt
            return
        if e.is_Number:
            return
        if e.is_Add or isinstance(e, (sp.Min, sp.Max)):
            for a in e.args:
                go(a, tgt)
            return
        if e.is_Mul:
            rest, unknown = _ONE, []
            for a in e.args:
                if isinstance(a, _DIMLESS_FUNCS):
                    continue  # dimensionless whatever its argument
                ok, d = known_dim(a)
                if ok:
                    rest = rest * d if d is not None else rest
                else:
                    unknown.append(a)
            if len(unknown) == 1:
                go(unknown[0], tgt / rest)
            return
        if e.is_Pow:
            base, ex = e.args
            k = _exponent(ex, "")
            if k is not None and k != 0:
                go(base, tgt ** (1 / k))
            return
        if isinstance(e, _DIMLESS_FUNCS):
            go(e.args[0], _ONE)
            return
        if isinstance(e, sp.Abs):
            go(e.args[0], tgt)

    def args_of_functions(e):
        for node in sp.preorder_traversal(e):
            if isinstance(node, _DIMLESS_FUNCS):
                go(node.args[0], _ONE)

    for _ in range(4):
        before = len(found)
        args_of_functions(expr)
        go(expr, dimension(target))
        if len(found) == before:
            break
    return found


class ChainedTable:
    """Look-up in ``found`` first, then ``table`` (Symbol or name keys).

    Examples
    --------
    >>> ChainedTable({"R": "ohm"}, {"R": "kohm", "C": "F"}).get("R")
    'kohm'
    """

    def __init__(self, table, found):
        self.table, self.found = table, found

    def get(self, key, default=None):
        for t in (self.found, self.table):
            v = t.get(key)
            if v is not None:
                return v
        return default


@checked_arguments
def dimension_of(expr, units, where="expression"):
    """The dimension of ``expr`` given the units of its symbols.

    Parameters
    ----------
    expr : sympy.Expr or str
        A string is parsed with the safe parser.
    units : dict
        Symbol (or its name) to a unit string or :class:`Dimension`; ``t``
        is time unless given.
    where : str
        Named in error messages.

    Returns
    -------
    Dimension
        (the dimensionless one for a pure number).

    Raises
    ------
    UnitError
        When terms of different dimensions are added, a function's argument
        is not dimensionless, or a symbol has no unit in ``units``.

    Examples
    --------
    >>> str(dimension_of("R*i_L + L*di", {"R": "ohm", "i_L": "A", "L": "H", "di": "A/s"}))
    'V (kg*m^2/(s^3*A))'
    >>> dimension_of("U/A + Q", {"U": "m/s", "A": "m^2", "Q": "m^3/s"})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.UnitError: expression: terms of different dimensions are added: Q [m^3/s]; U/A [1/(m*s)]
    """
    e = to_expr(expr, where)
    table = {"t": "s"}
    table.update({(k if isinstance(k, str) else k.name): v for k, v in units.items()})
    try:
        d = expression_dimension(e, table, where, [])
    except UnknownDimension as u:
        raise UnitError(f"{where}: the unit of {u.symbol} is not known") from None
    return _ONE if d is None else d
