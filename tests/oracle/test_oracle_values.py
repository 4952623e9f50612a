"""Property test of values (issue 12): non-finite, complex, huge, zero and
negative values drawn for the parameters of every linear one-port kind
(R, C, L, m, k, ...) and for a transformer ratio, given through every entry
point -- the declaration, ``set_values``, ``params=`` of ``simulate`` and a
saved JSON system -- must either raise the package's own error naming the
element or the parameter (ParameterError or ElementError; a ParseError for
a non-number in a saved file's values or a ratio that is no expression, a
UnitError for a string that is not a quantity), or (a legitimate value) give the model that
declaring the value directly gives.

Whether a value is legitimate is decided here, independently of the
engine: a real number (Python, numpy or sympy; not a bool) whose float is
finite, positive for a one-port and nonzero for a ratio; a string only
where a value may carry a unit (declaration, ``set_values``).

Conventions of :mod:`test_oracle_properties`: ``derandomize=True``, no
example database; a few examples by default, more with
``LINEARGRAPH_FULL=1``.
"""

import json
import math
import numbers
import os

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lineargraph as lg
from lineargraph.exceptions import (ElementError, LineargraphError, ParameterError, ParseError,
                                    UnitError)

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")
N_EXAMPLES = 1500 if FULL else 150
COMMON = dict(derandomize=True, database=None, deadline=None, print_blob=True,
              suppress_health_check=[HealthCheck.too_slow])

#: one-port kind -> (domain, ground node, a damping kind closing the network)
ONE_PORTS = {
    "resistor": "electrical", "capacitor": "electrical", "inductor": "electrical",
    "mass": "translational", "spring": "translational", "damper": "translational",
    "inertia": "rotational", "torsional_spring": "rotational",
    "fluid_capacitance": "fluid", "fluid_inertance": "fluid", "fluid_resistance": "fluid",
    "thermal_capacitance": "thermal", "thermal_resistance": "thermal",
}
SOURCE = {"electrical": "voltage_source", "translational": "force_source",
          "rotational": "torque_source", "fluid": "pressure_source",
          "thermal": "temperature_source"}
DAMPER = {"electrical": "resistor", "translational": "damper", "rotational": "rot_damper",
          "fluid": "fluid_resistance", "thermal": "thermal_resistance"}
GROUNDED = {"mass", "inertia", "fluid_capacitance", "thermal_capacitance"}

BAD = [float("nan"), float("inf"), -float("inf"), "1/0", "log(0)", "sqrt(-1)", "nan", "inf",
       "1e400", 1 + 2j, np.complex128(1 + 2j), complex(2.0, 0.0), 10**400, -10**400, 0, 0.0,
       -0.0, -1, -2.5, np.float64(-3.0), np.int64(0), sp.zoo, sp.nan, sp.oo, -sp.oo, sp.I,
       sp.Integer(10)**400, True, False, [1.0], "abc", float("1e308") * 10]
GOOD = [2, 2.5, 1e-3, 1e3, np.float64(0.7), np.float32(1.5), np.int64(3), sp.Rational(1, 2),
        sp.pi, sp.Float(1.25), "2.5", "0.5"]
#: JSON texts for a value in ``graph.values`` (a saved file holds numbers only)
JSON_VALUES = ["NaN", "Infinity", "-Infinity", "1e400", "-1e400", "0", "-0.0", "-1", "2.5",
               "0.125", "1e-300", '"1/0"', '"sqrt(-1)"', '"1+2j"', '"2.5"', "null", "true",
               "[1]", "{}"]


def real_value(v):
    """``v`` as a float when it is a real number with a finite float, else None."""
    if isinstance(v, bool):
        return None
    if isinstance(v, sp.Basic):
        if not (v.is_number and v.is_real and v.is_finite):
            return None
    elif not isinstance(v, numbers.Real):
        return None
    try:
        f = float(v)
    except OverflowError:
        return None
    return f if math.isfinite(f) else None


def expected(v, rule, entry):
    """The float the model must hold for value ``v`` given through ``entry``,
    or None when the value must be refused."""
    if isinstance(v, str):
        if entry not in ("declare", "set_values"):
            return None
        try:
            f = float(v)
        except ValueError:
            return None
    else:
        f = real_value(v)
    if f is None or not math.isfinite(f):
        return None
    if rule == "positive" and not f > 0:
        return None
    if rule == "nonzero" and f == 0:
        return None
    return f


def one_port(kind, value):
    """A source, the element ``P`` of ``kind`` with ``value`` and a damper
    closing the network."""
    dom = ONE_PORTS[kind]
    s = lg.System("values")
    getattr(s, SOURCE[dom])("u", "a", value=1.0)
    if kind in GROUNDED:
        getattr(s, DAMPER[dom])("Rd", "a", "b", value=1.0)
        getattr(s, kind)("P", "b", value=value)
    else:
        getattr(s, kind)("P", "a", "b", value)
        getattr(s, DAMPER[dom])("Rd", "b", value=1.0)
    return s


def two_port(ratio):
    """A voltage source, a transformer ``Tn`` of ``ratio`` and an RC."""
    s = lg.System("values")
    s.voltage_source("u", "a", value=1.0)
    s.transformer("Tn", ("a", "gnd_e"), ("b", "gnd_e"), ratio)
    s.resistor("Rd", "b", "c", 1.0)
    s.capacitor("Cd", "c", value=1.0)
    return s


def build(element, value, entry):
    """The system with ``value`` given to ``element`` through ``entry`` and
    the name of the parameter; for ``params`` a simulation result."""
    make = two_port if element == "transformer" else (lambda v: one_port(element, v))
    name = "N" if element == "transformer" else "P"
    if entry == "declare":
        if element == "transformer":
            return two_port(value), name  # the ratio given as a number
        return make(value), name
    s = make("N") if element == "transformer" else make(1.0)
    if entry == "set_values":
        s.set_values(**{name: value})
    elif entry == "json":
        d = s.to_dict()
        d["graph"]["values"][name] = "@value@"
        s = lg.System.from_json(json.dumps(d).replace('"@value@"', value))
    elif entry == "params":
        s.set_values(**{name: 1.0})
        return lg.simulate(s, 0.5, params={name: value}, t_eval=[0.25, 0.5]), name
    return s, name


def direct(element, f):
    """The same system with the float ``f`` declared directly."""
    return two_port(f) if element == "transformer" else one_port(element, f)


ELEMENTS = sorted(ONE_PORTS) + ["transformer"]


@st.composite
def case(draw):
    element = draw(st.sampled_from(ELEMENTS))
    entry = draw(st.sampled_from(["declare", "set_values", "params", "json"]))
    if entry == "json":
        value = draw(st.sampled_from(JSON_VALUES))
    else:
        # legitimate magnitudes within [1e-3, 1e3] (extreme ones are a question of
        # conditioning, not of checking); the special values come from BAD
        value = draw(st.one_of(st.sampled_from(BAD), st.sampled_from(GOOD),
                               st.floats(1e-3, 1e3), st.floats(-1e3, -1e-3),
                               st.complex_numbers(max_magnitude=1e3),
                               st.integers(-10**3, 10**3)))
    return element, entry, value


def _want(element, entry, value):
    """The float the model must hold, or None (refuse), for the case."""
    rule = "nonzero" if element == "transformer" else "positive"
    if entry == "json":
        v = json.loads(value)  # NaN, Infinity and 1e400 read as float nan / inf
        return expected(v, rule, "params") if isinstance(v, (int, float)) else None
    return expected(value, rule, entry)


def _check(element, entry, value):
    if element == "transformer" and entry == "declare" and isinstance(value, str):
        return "skipped"  # a ratio string is an expression (symbols allowed), not a value
    want = _want(element, entry, value)
    named = ("'Tn'", "'N'", " N ") if element == "transformer" else ("'P'", " P ")
    try:
        got, pname = build(element, value, entry)
    except (ParameterError, ElementError) as exc:
        assert want is None, f"{element} {entry} {value!r}: refused a legitimate value: {exc}"
        assert any(n in str(exc) for n in named), f"{value!r}: message names neither: {exc}"
        return "refused"
    except ParseError as exc:
        # only a saved file holding a non-number where a number belongs
        # or a transformer declared with a ratio that is no expression (a bool, a list)
        v = json.loads(value) if entry == "json" else value
        not_number = isinstance(v, bool) or not isinstance(v, (numbers.Number, sp.Basic))
        assert not_number and (entry == "json" or element == "transformer"), (
            f"{element} {entry} {value!r}: ParseError {exc}")
        assert any(n in str(exc) for n in named), f"{value!r}: message names neither: {exc}"
        return "refused"
    except UnitError as exc:
        # a string where a value may carry a unit is read as a quantity
        assert isinstance(value, str) and entry in ("declare", "set_values") and want is None, (
            f"{element} {entry} {value!r}: UnitError {exc}")
        assert any(n in str(exc) for n in named), f"{value!r}: message names neither: {exc}"
        return "refused"
    except LineargraphError as exc:
        raise AssertionError(f"{element} {entry} {value!r}: {type(exc).__name__}: {exc}") \
            from None
    except Exception as exc:  # noqa: BLE001 - the point of the test
        raise AssertionError(f"{element} {entry} {value!r}: foreign {type(exc).__name__}: "
                             f"{exc}") from None
    assert want is not None, f"{element} {entry} {value!r}: accepted a value to refuse"
    ref = direct(element, want)
    if entry == "params":
        r = lg.simulate(ref, 0.5, t_eval=[0.25, 0.5])
        np.testing.assert_allclose(got.x, r.x, rtol=1e-9, atol=1e-12)
        return "derived"
    m, mr = got.state_model(), ref.state_model()
    if pname in m.values or element != "transformer":
        assert m.values[pname] == want, (m.values, want)
    a, b = lg.numeric.LTI.from_model(m), lg.numeric.LTI.from_model(mr)
    assert a.states == b.states and a.inputs == b.inputs
    for x, y in ((a.A, b.A), (a.B, b.B)):
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=0)
    return "derived"


@settings(max_examples=N_EXAMPLES, **COMMON)
@given(case())
def test_values_through_every_entry_point(c):
    _check(*c)


@pytest.mark.parametrize("entry", ["declare", "set_values", "params"])
@pytest.mark.parametrize("value", BAD + GOOD, ids=lambda v: repr(v)[:24])
def test_every_listed_value_through_every_entry_point(entry, value):
    for element in ("resistor", "capacitor", "inductor", "mass", "spring", "transformer"):
        _check(element, entry, value)


@pytest.mark.parametrize("value", JSON_VALUES)
def test_every_listed_json_value(value):
    for element in ("resistor", "capacitor", "inductor", "mass", "spring", "transformer"):
        _check(element, "json", value)


def test_the_oracle_itself():
    assert expected(10**400, "positive", "declare") is None
    assert expected(sp.Rational(1, 2), "positive", "params") == 0.5
    assert expected(-2.0, "nonzero", "params") == -2.0
    assert expected("2.5", "positive", "params") is None
    assert expected("2.5", "positive", "set_values") == 2.5
    assert expected(complex(2.0, 0.0), "positive", "params") is None
