"""SI units and dimensions of domain variables, parameters and equations.

Every domain variable has an SI unit (:mod:`lineargraph.core.domains`), every
one-port parameter the unit of its kind (:data:`lineargraph.core.elements.KINDS`)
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
from dataclasses import dataclass

import sympy as sp

from ..core.arguments import expect_system
from ..core.domains import DOMAINS
from ..core.elements import ENERGY_VARIABLES, EnergyType
from .._api import checked_arguments, suggest
from ..core.parsing import expandable, to_expr
from ..exceptions import LineargraphError, ParameterError, UnitError

__all__ = ["declare", "declared_units", "Finding", "unit_table",
           "check_dimensions"]

from ..core.quantities import (ChainedTable, UnknownDimension, dimension, expression_dimension,
                               energy_unit, infer_dimensions, lookup_dimension,
                               parameter_dimension,
                               port_domains, time_dimension, unit_names, ureg)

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
    expect_system(system, declare)
    table = dict(units or {}, **kwargs)
    known = system.parameter_names() | system.input_names()
    out = dict(system.graph.graph.get("units") or {})
    for name, unit in table.items():
        if name not in known:
            raise ParameterError(f"cannot declare the unit of {name!r}: no such parameter or "
                                 f"input{suggest(name, known)}")
        if not isinstance(unit, str):
            raise UnitError(f"parameter {name!r}: a declared unit must be a string, got {unit!r}")
        try:
            dimension(unit)
        except UnitError as exc:
            raise UnitError(f"parameter {name!r}: {exc}") from None
        out[name] = unit
    system.graph.graph["units"] = out


@checked_arguments
def declared_units(system):
    """The declared units of ``system`` (name to unit string).

    Parameters
    ----------
    system : System
        The system.
    """
    expect_system(system, declared_units)
    return dict(system.graph.graph.get("units") or {})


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
    if el.area is not None:  # a piston: the modulus is 1/A, so the area is at fault
        return f" The area {el.area} of piston {el.name!r} must be in m^2."
    if set(doms) == {"translational", "fluid"}:
        if el.etype is EnergyType.GYRATOR:
            return (" A piston of area A is a gyrator of modulus 1/A (flow Q = A*U, force "
                    "F = A*P); a modulus A means Q = U/A, which is not a flow. Use System.piston.")
        return (" A piston couples velocity to flow and force to pressure: it is a gyrator "
                "(use System.piston), not a transformer.")
    return ""


@checked_arguments
def unit_table(system):
    """Units of every parameter, by symbol name, and the findings met
    while building the table.

    Parameters
    ----------
    system : System
        The system.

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
    expect_system(system, unit_table)
    table, origin, findings = {}, {}, []
    for name, unit in declared_units(system).items():
        try:
            table[name] = dimension(unit)
            origin[name] = f"declared {unit}"
        except UnitError as exc:
            findings.append(Finding("error", name, f"parameter {name!r}: {exc}"))

    states = _state_units(system)
    for el in system.elements.values():
        label = _elem_label(el)
        try:
            doms = port_domains(system, el)
        except LineargraphError:
            doms = [None] * len(el.branches)
        dom = DOMAINS.get(doms[0]) if doms and doms[0] else None
        local = {"t": time_dimension(), **states}  # a modulus or storage law may use states
        if el.law is not None:
            which, expr = el.law
            if dom is None:
                continue
            if which == "storage":  # a = phi(e) (A-type), f = phi(e) (T-type)
                a_type = el.etype is EnergyType.A
                target = dimension(dom.across_unit if a_type else dom.through_unit)
                what = (f"its law {dom.across_name(el.name) if a_type else dom.through_name(el.name)}"
                        f" = {sp.sstr(expr)} ({dom.across if a_type else dom.through} from the "
                        f"{ENERGY_VARIABLES[(dom.name, el.etype.value)][1]} {el.state})")
            elif which == "through":
                local["a"], target, what = dimension(dom.across_unit), dimension(dom.through_unit), \
                    f"its law f = {sp.sstr(expr)} ({dom.through})"
            else:
                local["f"], target, what = dimension(dom.through_unit), dimension(dom.across_unit), \
                    f"its law a = {sp.sstr(expr)} ({dom.across})"
        elif el.etype.is_source:
            if dom is None:
                continue
            across = el.etype is EnergyType.ACROSS_SOURCE
            target = dimension(dom.across_unit if across else dom.through_unit)
            if el.value is None or el.value.is_number:  # its input: check a declared unit
                if el.name not in table:
                    continue
                expr = sp.Symbol(el.name)
                what = f"its input {el.name} ({dom.across if across else dom.through})"
            else:
                expr = el.value
                what = f"its value {sp.sstr(expr)}"
        elif el.param is not None:
            expr = el.param
            target = parameter_dimension(system, el.name)
            if target is None:
                continue
            word = {EnergyType.TRANSFORMER: "ratio", EnergyType.GYRATOR: "modulus"}.get(
                el.etype, "parameter")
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
        both = ChainedTable(table, local)
        found = {}
        infer_dimensions(expr, target, both, found)
        for s, d in found.items():
            table[s.name] = d
            origin[s.name] = f"element {el.name!r}"
        notes = []
        try:
            d = expression_dimension(expr, ChainedTable(table, local), f"{label}, {what}", notes)
        except UnknownDimension as u:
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
            owner = system.owner_of(name)
            el = system.elements.get(owner) if owner else None
            label = _elem_label(el) if el is not None else f"parameter {name!r}"
            v = values[name]
            si_u = unit_names().get(table[name], table[name].si())
            findings.append(Finding(
                "error", owner or name,
                f"{label}: {name} = {v:g} is a plain number, which lineargraph uses as SI "
                f"({v:g} {si_u}), but its unit is declared as {unit}: the number was entered "
                f"in {unit} as if it were {si_u}. If it is in {unit}, give it as "
                f"'{v:g} {unit}' (= {v * factor:g} {si_u})."))
    return table, origin, findings


def _state_units(system):
    """State name to Dimension for the states declared by name: a tracked
    state (the integral of its branch's across variable) and a nonlinear
    storage element's energy variable (:data:`ENERGY_VARIABLES`)."""
    out = {}
    for x, b in system.tracked.items():
        dom = system.branch(b)[2].get("domain")
        if dom is not None:
            out[x] = dimension(energy_unit(dom, "T"))
    for el in system.elements.values():
        if el.state is not None:
            dom = system.branch(el.branches[0])[2].get("domain")
            out[el.state] = dimension(energy_unit(dom, el.etype.value))
    return out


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


@checked_arguments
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
    expect_system(system, check_dimensions)
    table, origin, findings = unit_table(system)
    try:
        system.validate()
    except LineargraphError as exc:
        findings.append(Finding("error", None, str(exc)))
        return findings
    full = dict(table)
    full.update(_branch_units(system))
    full.update(_state_units(system))
    full["t"] = time_dimension()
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
            dx = lookup_dimension(x, full) / time_dimension()
        except UnknownDimension:
            continue
        where = f"element {el!r}: state equation d{x}/dt = {sp.sstr(f)}"
        for term in sp.Add.make_args(sp.expand(f) if sp.count_ops(f) < 2000 and expandable(f) else f):
            notes = []
            try:
                d = expression_dimension(term, full, where, notes)
            except UnknownDimension:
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
            dy = expression_dimension(_parse_out(o, model), full, where, [])
        except UnknownDimension as u:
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
        for term in sp.Add.make_args(sp.expand(y) if expandable(y) else y):
            try:
                d = expression_dimension(term, full, where, [])
            except (UnknownDimension, UnitError):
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
            expression_dimension(e, full, where, [])
        except UnknownDimension:
            pass
        except UnitError as exc:
            findings.append(Finding("error", f"output {y}", str(exc)))
    return findings


def _parse_out(o, model):
    return to_expr(o, f"output {o!s}", symbols=model.symbols()) if isinstance(o, str) else o
