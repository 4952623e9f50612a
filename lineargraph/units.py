"""SI units and dimensions of domain variables, parameters and equations.

Every domain variable has an SI unit (:mod:`lineargraph.domains`), every
one-port parameter the unit of its kind (:data:`lineargraph.elements.KINDS`)
and a two-port parameter the unit its ports' domains give it: a
transformer's ratio is ``across1/across2``, a gyrator's modulus
``across1/through2`` (so the modulus ``1/A`` of :meth:`System.piston
<lineargraph.System.piston>` makes ``A`` an area).  From these, the
dimension of any sympy expression of branch variables, states, inputs,
parameters and time can be computed (:func:`dimension_of`), and a whole
system checked (:func:`check_dimensions`, used by ``lineargraph check``).

Units come from pint (``pip install lineargraph[units]``), imported on
first use.  Dimensions are small exact objects (:class:`Dimension`, a
product of powers of the SI base dimensions); pint only reads unit
strings.  pint treats the radian as dimensionless, so ``rad/s`` has the
dimension ``1/s`` and a torsional stiffness ``N*m/rad`` that of ``N*m``.

How unit mistakes are caught
----------------------------
A plain number is a value in SI units, always.  The user can state units
in three ways, and each is checked:

1. **A value with its unit** (``"0.0058 g*m^2"``, ``"0.0263 mH"``,
   ``"8130 rpm"``) is converted to SI by :func:`to_si`; a unit that does not
   fit the parameter is a :class:`~lineargraph.exceptions.UnitError` naming
   the element, the unit given and the unit expected, raised while the
   model is built (``lineargraph check`` reports it).  A gyrator between a
   translational and a fluid port with modulus ``A`` and the value
   ``"1.41e-4 m^2"`` is such an error: the modulus must be ``1/m^2``.
2. **A declared unit** (:func:`declare`, or ``lineargraph check MODEL
   --unit J1=g*m^2``) says in which unit a parameter's *number* is written,
   the machine-readable form of the thesis' comments (``J1=0.0058;
   %g*m2``).  Its dimension must fit the parameter, and since a plain
   number is used as SI, a declared unit that is not SI-coherent
   (``g*m^2`` has the factor 1e-3 to ``kg*m^2``) beside a plain number is an
   error: the number was entered in g*m^2 as if it were kg*m^2.  Give such
   a value with its unit instead (way 1), which needs no declaration.
3. **Dimensional inference**: a symbol with no declared unit takes the
   dimension its first use requires (a gyrator modulus ``A`` between
   translational and fluid ports becomes ``1/m^2``; a law parameter ``c`` in
   ``through="c*a**3"`` becomes ``N*s^3/m^3``), and every other use must
   agree.  A symbol declared an area (``A: m^2``) used as such a modulus,
   i.e. the thesis' piston flow ``Q = U/A`` (eq. 4.20), is reported with the
   element named.

Then every user-written law, source expression and output expression must
be dimensionally consistent, and so must every derived state equation:
each additive term of each right-hand side has the dimension of the
state's time derivative.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import units
>>> units.to_si("99.5 g*cm^2", element="J1", expected="kg*m^2")
9.95e-06
>>> str(units.dimension("N*m/rad")), str(units.dimension("V/A"))
('N*m (kg*m^2/s^2)', 'ohm (kg*m^2/(s^3*A^2))')
"""

import math
import re
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from .domains import DOMAINS
from .exceptions import LineargraphError, ParameterError, UnitError

__all__ = ["ureg", "Dimension", "dimension", "variable_unit", "parameter_unit",
           "parameter_dimension", "dimension_of", "to_si", "declare", "declared_units",
           "Finding", "unit_table", "check_dimensions"]

_UREG = None


def ureg():
    """The shared pint UnitRegistry (pint imported on first use).

    >>> ureg().Quantity("1 mH").to("H").magnitude
    0.001
    """
    global _UREG
    if _UREG is None:
        try:
            import pint
        except ImportError:
            raise UnitError(
                "values with units need pint: pip install 'lineargraph[units]'"
            ) from None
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
        name = _named().get(self)
        if name is None or name.replace(" ", "") == si:
            return si
        return f"{name} ({si})"

    def __repr__(self):
        return f"Dimension({self.si()!r})"


_DIM_CACHE = {}
_NAMED = None


def dimension(unit):
    """The :class:`Dimension` of a pint unit string (or a Dimension).

    Raises :class:`UnitError` for a string pint cannot read.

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


_ONE = Dimension((Fraction(0),) * len(_BASE))
_TIME = None


def _time():
    global _TIME
    if _TIME is None:
        _TIME = dimension("s")
    return _TIME


def _named():
    """Familiar unit names by dimension (first name wins)."""
    global _NAMED
    if _NAMED is None:
        from .elements import KINDS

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


def variable_unit(domain, which):
    """SI unit of the ``"across"`` or ``"through"`` variable of ``domain``.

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


def _port_domains(system, el):
    doms = []
    for b in el.branches:
        u, v, d = system.branch(b)
        dom = d.get("domain")
        if dom is None:  # fixed by validation from the nodes
            dom = system.graph.nodes[u].get("domain") or system.graph.nodes[v].get("domain")
        doms.append(dom)
    return doms


def _two_port_unit(system, el):
    doms = _port_domains(system, el)
    if None in doms or any(d not in DOMAINS for d in doms):
        return None
    d1, d2 = DOMAINS[doms[0]], DOMAINS[doms[1]]
    if el.kind.name == "transformer":
        return f"({d1.across_unit})/({d2.across_unit})"
    return f"({d1.across_unit})/({d2.through_unit})"


def parameter_dimension(system, element):
    """The :class:`Dimension` the parameter (expression) of ``element`` must
    have, or None when the kind does not fix it (sources, nonlinear laws,
    a two-port whose port domains are not known yet).

    >>> import lineargraph as lg
    >>> s = lg.System(); s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    >>> str(parameter_dimension(s, "pst"))
    '1/m^2'
    """
    el = system.elements.get(element)
    if el is None:
        raise UnitError(f"no element named {element!r}")
    if el.kind.param_unit is not None:
        return dimension(el.kind.param_unit)
    if el.etype.is_two_port:
        u = _two_port_unit(system, el)
        return None if u is None else dimension(u)
    return None


def parameter_unit(system, element):
    """The SI unit (pint syntax) of the value given for ``element`` (its
    ``value=`` or ``set_values`` entry), or None when not fixed.

    For a one-port it is the unit of its kind; for a two-port whose
    parameter is one symbol, the unit of the ratio or modulus; when the
    parameter is an expression of one symbol (``"1/rho"``, a piston's
    ``1/A``), the unit of that symbol.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> parameter_unit(s, "motor")
    '(V)/(rad/s)'
    >>> s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A"); parameter_unit(s, "pst")
    'm^2'
    """
    el = system.elements.get(element)
    if el is None:
        return None
    if el.kind.param_unit is not None:
        return el.kind.param_unit
    if el.extra.get("piston_area"):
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
            _infer(el.param, dimension(unit), {}, found)
        except UnitError:
            return None
        d = found.get(syms[0])
        return None if d is None else d.si()
    return None


# ------------------------------------------------------------ unit strings
_POW_NUMBER = re.compile(r"(\*\*|\^)\s*\(?\s*[-+]?\s*(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?")


def _guard_quantity_text(text, where):
    """Refuse quantity strings that could make pint compute for ever
    (``9**9**9``) or are absurdly long; ``where`` prefixes the message."""
    if len(text) > 200:
        raise UnitError(f"{where}: {text[:40]!r}... is too long to be a quantity")
    for m in _POW_NUMBER.finditer(text):
        try:
            big = abs(float(m.group(0).lstrip("*^ (").replace(" ", ""))) > 64
        except ValueError:
            big = True
        if big:
            raise UnitError(f"{where}: exponent too large in {text!r}")
    if re.search(r"(\*\*|\^)[^*^+/-]*(\*\*|\^)", text.replace(" ", "")):
        raise UnitError(f"{where}: chained powers are not allowed in {text!r}")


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


# ------------------------------------------------------------ declarations
def declare(system, units=None, **kwargs):
    """Declare the unit in which parameters' numbers are written.

    A declaration is the machine-readable form of a unit comment such as
    the thesis' ``J1=0.0058; %g*m2``: it is stored on the system (and
    saved with it) and checked by :func:`check_dimensions` /
    ``lineargraph check``: its dimension must fit the parameter, and a
    declared unit that is not SI-coherent next to a plain number is an
    error (plain numbers are SI; give the value as ``"0.0058 g*m^2"``).

    Parameters
    ----------
    system : lineargraph.System
    units : dict, optional
        Parameter (or input) name to unit string.
    **kwargs
        More name=unit pairs.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.torque_source("Ts", "w"); s.inertia("J1", "w", value=0.0058)
    >>> declare(s, J1="g*m^2"); declared_units(s)
    {'J1': 'g*m^2'}
    """
    table = dict(units or {}, **kwargs)
    known = system.parameter_names() | system.input_names()
    out = dict(system.graph.graph.get("units") or {})
    for name, unit in table.items():
        if name not in known:
            import difflib

            close = difflib.get_close_matches(str(name), sorted(known), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ParameterError(f"cannot declare the unit of {name!r}: no such parameter or input{hint}")
        if not isinstance(unit, str):
            raise UnitError(f"parameter {name!r}: a declared unit must be a string, got {unit!r}")
        try:
            dimension(unit)
        except UnitError as exc:
            raise UnitError(f"parameter {name!r}: {exc}") from None
        out[name] = unit
    system.graph.graph["units"] = out


def declared_units(system):
    """The declared units of ``system`` (name to unit string)."""
    return dict(system.graph.graph.get("units") or {})


# --------------------------------------------------- expression dimensions
_DIMLESS_FUNCS = (sp.sin, sp.cos, sp.tan, sp.exp, sp.log, sp.tanh, sp.sinh, sp.cosh,
                  sp.atan, sp.asin, sp.acos)


class _Unknown(Exception):
    def __init__(self, symbol):
        super().__init__(str(symbol))
        self.symbol = symbol


def _lookup(sym, table):
    d = table.get(sym)
    if d is None:
        d = table.get(sym.name)
    if d is None:
        raise _Unknown(sym)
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


def _dim(expr, table, where, notes):
    """Dimension of ``expr`` (None for a pure number, which takes any
    dimension it is added to); raises UnitError on inconsistency and
    _Unknown on a symbol with no dimension."""
    if expr.is_Number or expr in (sp.pi, sp.E):
        return None
    if expr.is_Symbol:
        return _lookup(expr, table)
    if expr.is_Add:
        parts = []
        for a in expr.args:
            d = _dim(a, table, where, notes)
            if d is not None:
                parts.append((a, d))
        dims = {d for _, d in parts}
        if len(dims) > 1:
            _mismatch(parts, where)
        return dims.pop() if dims else None
    if expr.is_Mul:
        out, wild = _ONE, False
        for a in expr.args:
            d = _dim(a, table, where, notes)
            if d is not None:
                out = out * d
            else:
                wild = True
        # a plain number times dimensionless factors (12*sin(100*t)) is a
        # number in SI units, like a plain number alone
        return None if wild and out.dimensionless else out
    if expr.is_Pow:
        base, e = expr.args
        db = _dim(base, table, where, notes)
        k = _exponent(e, where)
        if k is None:
            de = _dim(e, table, where, notes)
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
        d = _dim(arg, table, where, notes)
        if d is not None and not d.dimensionless:
            msg = (f"{where}: the argument of {type(expr).__name__}() in {sp.sstr(expr)} has "
                   f"dimension {d}; it must be dimensionless")
            if arg.atoms(sp.Float) or any(abs(i) > 1 for i in arg.atoms(sp.Integer)):
                notes.append(msg + " (a plain number in it is taken as SI)")
            else:
                raise UnitError(msg)
        return None if d is None else _ONE
    if isinstance(expr, sp.Abs):
        return _dim(expr.args[0], table, where, notes)
    if isinstance(expr, (sp.sign, sp.Heaviside)):
        _dim(expr.args[0], table, where, notes)
        return _ONE
    if isinstance(expr, (sp.Min, sp.Max)):
        parts = [(a, _dim(a, table, where, notes)) for a in expr.args]
        parts = [(a, d) for a, d in parts if d is not None]
        dims = {d for _, d in parts}
        if len(dims) > 1:
            _mismatch(parts, where)
        return dims.pop() if dims else None
    if isinstance(expr, sp.atan2):
        parts = [(a, _dim(a, table, where, notes)) for a in expr.args]
        parts = [(a, d) for a, d in parts if d is not None]
        if len({d for _, d in parts}) > 1:
            _mismatch(parts, where)
        return _ONE
    raise UnitError(f"{where}: cannot tell the dimension of {sp.sstr(expr)}")


def _infer(expr, target, table, found):
    """Give unknown symbols of ``expr`` the dimensions that make ``expr``
    have dimension ``target``; new ones go into ``found``."""
    both = _Chain(table, found)

    def known_dim(e):
        try:
            return True, _dim(e, both, "", [])
        except _Unknown:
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


class _Chain:
    """Look-up in ``found`` first, then ``table`` (Symbol or name keys)."""

    def __init__(self, table, found):
        self.table, self.found = table, found

    def get(self, key, default=None):
        for t in (self.found, self.table):
            v = t.get(key)
            if v is not None:
                return v
        return default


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
    from .parsing import to_expr

    e = to_expr(expr, where)
    table = {"t": "s"}
    table.update({(k if isinstance(k, str) else k.name): v for k, v in units.items()})
    try:
        d = _dim(e, table, where, [])
    except _Unknown as u:
        raise UnitError(f"{where}: the unit of {u.symbol} is not known") from None
    return _ONE if d is None else d


# --------------------------------------------------------------- checking
@dataclass(frozen=True)
class Finding:
    """One result of a unit check.

    Attributes
    ----------
    level : str
        ``"error"`` or ``"warning"``.
    element : str or None
        The element (or ``"output ..."``) concerned.
    message : str
        A full sentence naming the element.
    """

    level: str
    element: str | None
    message: str

    def __str__(self):
        return f"{self.level}: {self.message}"


def _elem_label(el):
    return f"element {el.name!r} ({el.kind.name})"


def _two_port_hint(system, el, doms):
    if set(doms) == {"translational", "fluid"}:
        if el.kind.name == "gyrator":
            return (" A piston of area A is a gyrator of modulus 1/A (flow Q = A*U, force "
                    "F = A*P); a modulus A means Q = U/A, which is not a flow. Use System.piston.")
        return (" A piston couples velocity to flow and force to pressure: it is a gyrator "
                "(use System.piston), not a transformer.")
    return ""


def unit_table(system):
    """Units of every parameter, by symbol name, and the findings met
    while building the table.

    Returns
    -------
    table : dict
        Name to :class:`Dimension` (declared, then inferred from each
        element in declaration order).
    origin : dict
        Name to where its dimension comes from (``"declared g*m^2"``,
        ``"element 'motor'"``).
    findings : list of Finding

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    >>> table, origin, findings = unit_table(s)
    >>> str(table["A"]), origin["A"], findings
    ('m^2', "element 'pst'", [])
    """
    table, origin, findings = {}, {}, []
    for name, unit in declared_units(system).items():
        try:
            table[name] = dimension(unit)
            origin[name] = f"declared {unit}"
        except UnitError as exc:
            findings.append(Finding("error", name, f"parameter {name!r}: {exc}"))
    g = system.graph
    for el in system.elements.values():
        label = _elem_label(el)
        try:
            doms = _port_domains(system, el)
        except LineargraphError:
            doms = [None] * len(el.branches)
        dom = DOMAINS.get(doms[0]) if doms and doms[0] else None
        local = {"t": _time()}
        if el.law is not None:
            which, expr = el.law
            if dom is None:
                continue
            if which == "through":
                local["a"], target, what = dimension(dom.across_unit), dimension(dom.through_unit), \
                    f"its law f = {sp.sstr(expr)} ({dom.through})"
            else:
                local["f"], target, what = dimension(dom.through_unit), dimension(dom.across_unit), \
                    f"its law a = {sp.sstr(expr)} ({dom.across})"
        elif el.etype.is_source:
            if el.value is None or dom is None or el.value.is_number:
                continue
            expr = el.value
            target = dimension(dom.across_unit if el.kind.name == "across_source" else dom.through_unit)
            what = f"its value {sp.sstr(expr)}"
        elif el.param is not None:
            expr = el.param
            target = parameter_dimension(system, el.name)
            if target is None:
                continue
            word = {"transformer": "ratio", "gyrator": "modulus"}.get(el.kind.name, "parameter")
            what = f"its {word} {sp.sstr(expr)}"
        else:
            continue
        if el.etype.is_two_port and None not in doms and "thermal" in doms and \
                len(set(doms)) > 1:
            findings.append(Finding(
                "error", el.name,
                f"{label} couples the {doms[0]} and {doms[1]} domains: an ideal two-port keeps "
                "a1*f1 + a2*f2 = 0, but temperature times heat flow is not a power (K*W), so its "
                f"{'ratio' if el.kind.name == 'transformer' else 'modulus'} cannot have one "
                "dimension; couple thermal ports with a resistance or a source instead"))
            continue
        both = _Chain(table, local)
        found = {}
        _infer(expr, target, both, found)
        for s, d in found.items():
            table[s.name] = d
            origin[s.name] = f"element {el.name!r}"
        notes = []
        try:
            d = _dim(expr, _Chain(table, local), f"{label}, {what}", notes)
        except _Unknown as u:
            findings.append(Finding(
                "warning", el.name,
                f"{label}: the unit of {u.symbol} in {what} cannot be told; declare it "
                "(lineargraph.units.declare or --unit NAME=UNIT)"))
            continue
        except UnitError as exc:
            findings.append(Finding("error", el.name, str(exc)))
            continue
        findings += [Finding("warning", el.name, n) for n in notes]
        if d is not None and d != target:
            src = [f"{s.name}: {table[s.name].si()} from {origin.get(s.name, '?')}"
                   for s in sorted(expr.free_symbols, key=str) if s.name in table]
            need = target
            if el.etype.is_two_port:
                d1, d2 = DOMAINS[doms[0]], DOMAINS[doms[1]]
                if el.kind.name == "transformer":
                    need_s = (f"across1/across2 = ({d1.across_unit})/({d2.across_unit}) "
                              f"= {target.si()} ({d1.name} port 1, {d2.name} port 2)")
                else:
                    need_s = (f"across1/through2 = ({d1.across_unit})/({d2.through_unit}) "
                              f"= {target.si()} ({d1.name} port 1, {d2.name} port 2)")
                hint = _two_port_hint(system, el, doms)
            else:
                need_s, hint = f"{need}", ""
            findings.append(Finding(
                "error", el.name,
                f"{label}: {what} has dimension {d.si()}, but it must be {need_s}"
                + (f" [{'; '.join(src)}]" if src else "") + "." + hint))
    # declared units against plain (SI) numbers
    values = dict(system.values)
    for name, unit in declared_units(system).items():
        if name not in values or name not in table:
            continue
        try:
            factor = _factor_to_si(unit)
        except UnitError:
            continue
        if not math.isclose(factor, 1.0, rel_tol=1e-9):
            owner = system._owner_of(name)  # noqa: SLF001
            el = system.elements.get(owner) if owner else None
            label = _elem_label(el) if el is not None else f"parameter {name!r}"
            v = values[name]
            si_u = _named().get(table[name], table[name].si())
            findings.append(Finding(
                "error", owner or name,
                f"{label}: {name} = {v:g} is a plain number, which lineargraph uses as SI "
                f"({v:g} {si_u}), but its unit is declared as {unit}: the number was entered "
                f"in {unit} as if it were {si_u}. If it is in {unit}, give it as "
                f"'{v:g} {unit}' (= {v * factor:g} {si_u})."))
    return table, origin, findings


def _tidy_float(x):
    """``x`` rounded to 15 significant digits (drops conversion noise)."""
    x = float(x)
    return float(f"{x:.15g}") if math.isfinite(x) else x


def _factor_to_si(unit):
    """The factor from ``unit`` to the SI-coherent unit of its dimension."""
    reg = ureg()
    try:
        q = reg.Quantity(1.0, reg.parse_units(unit.replace("^", "**")))
        base = q.to_base_units()
    except Exception as exc:
        raise UnitError(f"cannot convert {unit!r} ({exc})") from None
    return float(base.magnitude)  # pint keeps the radian: rpm -> 2*pi/60 rad/s


def _branch_units(system):
    """Across/through symbol name to Dimension for every branch."""
    out = {}
    for u, v, k, d in system.graph.edges(keys=True, data=True):
        dom = DOMAINS.get(d.get("domain"))
        if dom is None:
            continue
        out[dom.across_name(k)] = dimension(dom.across_unit)
        out[dom.through_name(k)] = dimension(dom.through_unit)
        if d["etype"] in ("SA", "ST"):
            out[d["element"]] = dimension(dom.across_unit if d["etype"] == "SA" else dom.through_unit)
    return out


def check_dimensions(system, model=None, outputs=None):
    """Check every unit and dimension of ``system``; return findings.

    Checks, each finding naming its element: declared units (their
    dimension must fit, a non-SI declared unit beside a plain number is an
    error), every parameter expression against its kind or its ports'
    domains, user-written nonlinear laws and source expressions, every
    derived state equation (each additive term of each right-hand side has
    the dimension of the state's derivative) and output expressions (the
    user's and the derived ones).

    Parameters
    ----------
    system : lineargraph.System
    model : StateModel, optional
        Default: ``system.state_model()`` (derivation errors become
        findings).
    outputs : sequence of str, optional
        Output expressions of branch variables to check as well.

    Returns
    -------
    list of Finding

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    >>> s.gyrator("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A"); s.fluid_resistance("Rf", "p")
    >>> declare(s, A="m^2")
    >>> [f.element for f in check_dimensions(s) if f.level == "error"]
    ['pst']
    """
    table, origin, findings = unit_table(system)
    try:
        system.validate()
    except LineargraphError as exc:
        findings.append(Finding("error", None, str(exc)))
        return findings
    full = dict(table)
    full.update(_branch_units(system))
    full["t"] = _time()
    if model is None:
        try:
            model = system.state_model()
        except LineargraphError as exc:
            findings.append(Finding("error", None, f"the state model cannot be derived: {exc}"))
            return findings
    # state equations: only when the elements themselves are consistent
    # (otherwise every equation they enter repeats their error)
    element_errors = [f for f in findings if f.level == "error" and f.element in system.elements]
    elem_of = {k: d["element"] for _, _, k, d in system.graph.edges(keys=True, data=True)}
    for x, f, b in zip(model.states, model.rhs, model.state_branches):
        if element_errors:
            break
        el = elem_of.get(b, b)
        try:
            dx = _lookup(x, full) / _time()
        except _Unknown:
            continue
        where = f"element {el!r}: state equation d{x}/dt = {sp.sstr(f)}"
        for term in sp.Add.make_args(sp.expand(f) if sp.count_ops(f) < 2000 else f):
            notes = []
            try:
                d = _dim(term, full, where, notes)
            except _Unknown:
                continue  # reported with the element that uses the symbol
            except UnitError as exc:
                findings.append(Finding("error", el, str(exc)))
                continue
            if d is not None and d != dx:
                findings.append(Finding(
                    "error", el,
                    f"element {el!r}: in the state equation of {x}, the term {sp.sstr(term)} "
                    f"has dimension {d}, but d{x}/dt has {dx}"))
    # outputs
    outs = list(outputs or [])
    for o in outs:
        where = f"output {o!s}"
        try:
            dy = _dim(_parse_out(o, model), full, where, [])
        except _Unknown as u:
            findings.append(Finding("warning", f"output {o}",
                                    f"{where}: the unit of {u.symbol} cannot be told"))
            continue
        except LineargraphError as exc:
            findings.append(Finding("error", f"output {o}", str(exc)))
            continue
        try:
            y = model.express(o)
        except LineargraphError as exc:
            findings.append(Finding("error", f"output {o}", str(exc)))
            continue
        for term in sp.Add.make_args(sp.expand(y)):
            try:
                d = _dim(term, full, where, [])
            except (_Unknown, UnitError):
                continue
            if dy is not None and d is not None and d != dy:
                findings.append(Finding(
                    "error", f"output {o}",
                    f"{where}: its derived term {sp.sstr(term)} has dimension {d}, not {dy}"))
    for y, e in zip(model.outputs, model.output_exprs):
        if str(y) in outs:
            continue
        where = f"output {y}"
        try:
            _dim(e, full, where, [])
        except _Unknown:
            pass
        except UnitError as exc:
            findings.append(Finding("error", f"output {y}", str(exc)))
    return findings


def _parse_out(o, model):
    from .parsing import to_expr

    return to_expr(o, f"output {o!s}", symbols=model.symbols()) if isinstance(o, str) else o
