"""Saved systems (JSON) and printing."""

import json

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.printing import equations_latex, equations_text, model_latex
from systems import rc, rlc_series


def rlc():
    s = rlc_series(Vs="5*sin(t)", R=1.0, C=1e-3, name="RLC")
    s.nonlinear("Dn", "c", domain="electrical", through="g0*a**3", values={"g0": 2.0})
    return s


def test_round_trip_keeps_everything():
    s = rlc()
    d = json.loads(s.to_json())
    assert d["directed"] and d["multigraph"]
    edge = next(e for e in d["links"] if e["key"] == "R")
    for attr in ("element", "kind", "domain", "etype", "port", "param", "order"):
        assert attr in edge
    s2 = lg.System.from_json(s.to_json())
    assert s2.values == s.values
    assert s2.elements["Vs"].value == s.elements["Vs"].value
    assert s2.state_model().rhs == s.state_model().rhs


def test_two_port_round_trip():
    s = lg.System()
    s.voltage_source("Vs", "a"); s.transformer("motor", ("a", "gnd_e"), ("w", "gnd_r"), "Kt")
    s.inertia("J", "w"); s.piston("p", ("v", "gnd_t"), ("q", "gnd_f"), "A")
    s.transformer("rack", ("v", "gnd_t"), ("w", "gnd_r"), "1/rho")
    s.mass("m", "v"); s.fluid_resistance("Rf", "q")
    s2 = lg.System.from_json(s.to_json())
    assert s2.elements["rack"].param == 1 / sp.Symbol("rho")
    assert s2.elements["p"].kind.name == "piston" and s2.elements["p"].area == sp.Symbol("A")
    assert s2.state_model().rhs == s.state_model().rhs


@pytest.mark.parametrize("text, field", [
    ("[]", "expected a JSON object"),
    ('{"graph": {"format": "other"}}', "graph.format"),
    ('{"graph": {"format": "lineargraph-system", "name": "x"}, "links": [{"element": "R"}]}',
     "missing field 'kind'"),
])
def test_malformed_json_names_the_field(text, field):
    with pytest.raises(lg.ParseError, match=field):
        lg.System.from_json(text)


def test_printing():
    s = rlc()
    m = s.state_model()
    txt = str(m)
    assert "di_L/dt" in txt and "dV_C/dt" in txt
    assert "\\frac{d i_{L}}{dt}" in model_latex(m)
    assert m._repr_latex_().startswith("$\\displaystyle")
    eqs = s.equations()
    t = equations_text(eqs)
    assert "Elemental equations (4)" in t and "[R]" in t
    assert "\\begin{aligned}" in equations_latex(eqs)


def test_equation_attribution_and_counts():
    eqs = rlc().equations()
    c = eqs.variables.counts
    assert len(eqs.elemental) == c.n_elemental
    assert len(eqs.continuity) == c.n_continuity
    assert len(eqs.compatibility) == c.n_compatibility
    assert {e.kind for e in eqs.elemental} == {"elemental"}
    assert {e.source for e in eqs.continuity} <= set(eqs.variables.across)


def test_source_expression_of_time_is_default_input():
    m = rlc().state_model()
    assert m.input_values["Vs"] == 5 * sp.sin(lg.t)
    assert m.inputs == (sp.Symbol("Vs"),)


def test_output_that_is_a_state_prints():
    m = rc().state_model(outputs=["V_C"])
    assert "V_C = V_C" in str(m)
    assert m.C == sp.Matrix([[1]])
