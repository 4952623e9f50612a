"""Issue 12, items 3 and 9: the name ``E`` and non-finite or complex values."""

import json

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.parsing import expr_text, parse_expr
from lineargraph.exceptions import ElementError, ParameterError, ParseError


# ------------------------------------------------------------------ item 3
def _motor(ratio):
    s = lg.System()
    s.voltage_source("Vs", "a", value=1.0)
    s.transformer("T", ("a", "gnd_e"), ("b", "gnd_e"), ratio)
    s.resistor("R", "b", "c", 1.0); s.capacitor("C", "c", value=1.0)
    return s


def test_E_is_refused_as_a_ratio_naming_the_element():
    with pytest.raises(ParseError, match=r"element 'T' parameter: name 'E' is not allowed.*exp\(1\)"):
        _motor("E")
    with pytest.raises(ParseError, match="element 'T' parameter: name 'E'"):
        _motor("2*E")


def test_E_is_refused_in_a_law_naming_the_element():
    s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    with pytest.raises(ParseError, match="element 'drag' law: name 'E' is not allowed"):
        s.nonlinear("drag", "v", domain="translational", through="E*a")
    assert "drag" not in s.elements


def test_E_is_refused_in_a_source_value_and_an_input():
    s = lg.System()
    with pytest.raises(ParseError, match="source 'Vs' value: name 'E'"):
        s.voltage_source("Vs", "a", value="E*sin(t)")
    s.voltage_source("Vs", "a")
    with pytest.raises(ParseError, match="input 'Vs': name 'E'"):
        s.set_values(Vs="E")


def test_E_is_reserved_consistently_for_element_symbol_and_set_values():
    s = lg.System()
    with pytest.raises(ElementError, match="element name 'E' is reserved"):
        s.resistor("E", "a", "b")
    with pytest.raises(ElementError, match="symbol name 'E' is reserved"):
        s.resistor("R", "a", "b", symbol="E")
    s.resistor("R", "a", "b")
    with pytest.raises(ParameterError, match="parameter name 'E' is reserved"):
        s.set_values(E=2)


def test_eulers_number_is_written_exp_1_and_kept():
    s = _motor("exp(1)*Kt")
    assert s.elements["T"].param == sp.E * sp.Symbol("Kt")
    assert s.branch("T_1")[2]["param"] == "exp(1)*Kt"
    back = lg.System.from_json(s.to_json())
    assert back.elements["T"].param == sp.E * sp.Symbol("Kt")


def test_a_saved_E_is_refused_on_load_naming_the_field():
    data = json.loads(_motor("Kt").to_json())
    for link in data["links"]:
        if link.get("param") == "Kt":
            link["param"] = "E"
    with pytest.raises(ParseError, match="'E'"):
        lg.System.from_dict(data)


def test_function_names_are_reserved_element_names():
    s = lg.System()
    for name in ("sin", "exp", "Heaviside", "abs"):
        with pytest.raises(ElementError, match=f"element name '{name}' is reserved"):
            s.resistor(name, "a", "b")


# ------------------------------------------------------------------ item 9
@pytest.mark.parametrize("value", ["1/0", "log(0)", "sqrt(-1)", "-1/0", "0/0", "2 + sqrt(-4)",
                                   "x/0", "sin(t)/0", "log(-1)*t"])
def test_a_non_finite_or_complex_source_value_is_refused(value):
    s = lg.System()
    with pytest.raises(ParameterError, match="element 'Vs': value .* is not a finite real number"):
        s.voltage_source("Vs", "a", value=value)
    assert "Vs" not in s.elements


@pytest.mark.parametrize("value", ["1/0", "sqrt(-1)"])
def test_a_non_finite_input_through_set_values_is_refused(value):
    s = lg.System(); s.voltage_source("Vs", "a")
    with pytest.raises(ParameterError, match="input 'Vs'"):
        s.set_values(Vs=value)


@pytest.mark.parametrize("ratio", ["0/0", "1/0", "sqrt(-1)", "Kt/0", "0", "0*Kt"])
def test_a_zero_or_non_finite_ratio_is_refused(ratio):
    with pytest.raises(ParameterError, match="element 'T': parameter"):
        _motor(ratio)


def test_a_law_dividing_by_zero_is_refused():
    s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    with pytest.raises(ParameterError, match="element 'drag': law .* not a finite real number"):
        s.nonlinear("drag", "v", domain="translational", through="a/0")


@pytest.mark.parametrize("value", [10**400, -(10**400), sp.Integer(10**400), float("inf"),
                                   float("nan")])
def test_a_value_too_large_for_a_float_is_refused(value):
    s = lg.System()
    with pytest.raises(ParameterError, match="element 'R'.* not finite"):
        s.resistor("R", "a", "b", value)
    s.resistor("R", "a", "b")
    with pytest.raises(ParameterError, match="element 'R'.* not finite"):
        s.set_values(R=value)


def test_non_finite_values_in_a_saved_file_are_refused_naming_the_element():
    s = lg.System(); s.voltage_source("Vs", "a", value=1.0); s.resistor("R", "a", "gnd_e", 2.0)
    good = s.to_json()
    assert lg.System.from_json(good).values["R"] == 2.0
    for text, where in ((good.replace("2.0", "1" + "0" * 400), "element 'R'"),
                        (good.replace("2.0", "1e400"), "element 'R'"),
                        (good.replace("2.0", "NaN"), "element 'R'"),
                        (good.replace('"1.0"', '"1/0"'), "element 'Vs'"),
                        (good.replace('"1.0"', '"sqrt(-1)"'), "element 'Vs'")):
        assert text != good
        with pytest.raises(ParameterError, match=where):
            lg.System.from_json(text)


# ------------------------------------------------------------------ expr_text
def test_expr_text_reads_back_and_refuses_what_no_text_gives_back():
    x = sp.Symbol("x")
    for e in (sp.Float(1 / 3) * x, sp.E * x, sp.pi / 7, sp.Symbol("I") + sp.Symbol("nan"),
              sp.Rational(2, 3) * sp.exp(-x)):
        assert parse_expr(expr_text(e)) == e
    for e in (sp.I * x, sp.oo, sp.zoo, sp.nan):
        with pytest.raises(ParseError, match="not finite and real"):
            expr_text(e)
