"""No caller string runs Python (issue 12, item 8): every place where a
caller value may be a string reads it with the package's safe parser
(:func:`lineargraph.core.parsing.as_expr`), never ``sympy.sympify``.
Each entry point is given a string that would create a marker file if it
were evaluated; the call must raise the package's :class:`ParseError`
naming the argument at fault, and the file must not exist."""

import re

import pytest

import lineargraph as lg
import systems
from lineargraph import analysis as an
from lineargraph.analysis import design
from lineargraph.exceptions import ParseError


def payload(marker):
    return f"__import__('os').system('touch {marker}') or 1"


@pytest.fixture
def rc():
    return systems.rc(Vs=1.0, R=1.0, C=1.0).state_model()


def _no_code(marker, fn, *names):
    with pytest.raises(ParseError) as e:
        fn()
    assert type(e.value) is ParseError
    for n in names:
        assert n in str(e.value), str(e.value)
    assert not marker.exists(), "the string was run as Python"


def test_operating_point_inputs(rc, tmp_path):
    m = tmp_path / "marker"
    for method in ("auto", "symbolic", "numeric"):
        _no_code(m, lambda: an.operating_point(rc, inputs={"Vs": payload(m)}, method=method),
                 "input Vs", "'RC'")


def test_linearize_inputs_and_states(rc, tmp_path):
    m = tmp_path / "marker"
    _no_code(m, lambda: an.linearize(rc, inputs={"Vs": payload(m)}), "input Vs")
    _no_code(m, lambda: an.linearize(rc, states={"V_C": 1.0}, inputs={"Vs": payload(m)}),
             "input Vs")
    _no_code(m, lambda: an.linearize(rc, states={"V_C": payload(m)}, inputs={"Vs": 1.0}),
             "state V_C")


def test_operating_point_built_by_the_caller(rc, tmp_path):
    m = tmp_path / "marker"
    V_C, Vs = rc.states[0], rc.inputs[0]
    op = an.OperatingPoint({V_C: payload(m)}, {Vs: 1}, True, "RC")
    _no_code(m, lambda: op.evalf({}), "V_C")
    _no_code(m, lambda: an.linearize(rc, op), "V_C")
    good = an.OperatingPoint({V_C: "Vs"}, {Vs: "Vs"}, True, "RC")
    _no_code(m, lambda: good.evalf({"Vs": payload(m)}), "evalf", "Vs")
    assert good.evalf({"Vs": 2}) == ({V_C: 2.0}, {Vs: 2.0})
    assert good.evalf({"Vs": "2*3"}) == ({V_C: 6.0}, {Vs: 6.0})


def test_steady_state_inputs(tmp_path):
    s = lg.System("RC2")
    s.voltage_source("Vs", "a", value=1.0)
    s.voltage_source("Vb", "c", value=0.0)
    s.resistor("R", "a", "b", 1.0)
    s.resistor("R2", "c", "b", 1.0)
    s.capacitor("C", "b", value=1.0)
    model = s.state_model()
    m = tmp_path / "marker"
    _no_code(m, lambda: design.steady_state_inputs(model, {"V_C": 3.0}, ["Vs"],
                                                   fixed={"Vb": payload(m)}), "fixed", "Vb")
    _no_code(m, lambda: design.steady_state_inputs(model, {"V_C": payload(m)}, ["Vs"]),
             "targets", "V_C")
    r = design.steady_state_inputs(model, {"V_C": "3"}, ["Vs"], fixed={"Vb": "1"})
    assert r["inputs"]["Vs"] == pytest.approx(5.0)


def test_sensitivities_inputs(rc, tmp_path):
    m = tmp_path / "marker"
    _no_code(m, lambda: lg.sim.sensitivity.sensitivities(rc, ["R"], [0.0, 1.0],
                                                         inputs={"Vs": payload(m)}), "Vs")


def test_codegen_bind_inputs(rc, tmp_path):
    from lineargraph.numeric.codegen import generate
    m = tmp_path / "marker"
    gen = generate(rc)
    _no_code(m, lambda: gen.bind({"R": 1.0, "C": 1.0}, {"Vs": payload(m)}), "Vs")
    b = gen.bind({"R": 1.0, "C": 1.0}, {"Vs": 1.0})
    _no_code(m, lambda: b.function([payload(m)], "probe"), "probe")


def test_latex_of_a_string(tmp_path):
    from lineargraph.core.printing import latex
    m = tmp_path / "marker"
    _no_code(m, lambda: latex(payload(m)), "latex")
    assert re.search(r"R", latex("2*R"))
