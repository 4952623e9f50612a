"""SI units of domain variables and element parameters.

The unit of a one-port's parameter comes from its kind
(:data:`lineargraph.elements.KINDS`); a two-port's from the domains of its
ports (a transformer's ratio is ``across1/across2``, a gyrator's modulus
``across1/through2``).  Values given as strings with units (``"0.0263 mH"``,
``"99.5 g*cm^2"``, ``"8130 rpm"``) are converted to SI with pint, an
optional dependency (``pip install lineargraph[units]``).
"""

from .domains import DOMAINS
from .exceptions import UnitError

__all__ = ["parameter_unit", "to_si", "ureg"]

_UREG = None


def ureg():
    """The shared pint UnitRegistry (pint imported on first use)."""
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


def parameter_unit(system, element):
    """The SI unit (pint syntax) of the parameter of ``element``, or None.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    >>> parameter_unit(s, "motor")
    '(V)/(rad/s)'
    """
    el = system.elements.get(element)
    if el is None:
        return None
    if el.kind.param_unit is not None:
        return el.kind.param_unit
    if el.extra.get("piston_area"):
        return "m^2"
    if el.etype.is_two_port:
        doms = [system.graph.edges[(*system.branch(b)[:2], b)]["domain"] for b in el.branches]
        if None in doms:
            return None
        d1, d2 = DOMAINS[doms[0]], DOMAINS[doms[1]]
        if el.kind.name == "transformer":
            return f"({d1.across_unit})/({d2.across_unit})"
        return f"({d1.across_unit})/({d2.through_unit})"
    return None


def to_si(text, element=None, expected=None):
    """Convert a value string with a unit to an SI float.

    Raises :class:`UnitError` naming the element, the unit given and the
    unit expected when they do not fit.
    """
    reg = ureg()
    try:
        q = reg.Quantity(text)
    except Exception as exc:  # pint raises many types
        raise UnitError(f"element {element!r}: cannot read {text!r} as a quantity ({exc})") from None
    if expected is None:
        return float(q.to_base_units().magnitude)
    try:
        return float(q.to(reg.parse_units(expected.replace("^", "**"))).magnitude)
    except Exception:
        raise UnitError(
            f"element {element!r}: value {text!r} has unit {q.units:~}, "
            f"which does not fit the expected {expected}"
        ) from None
