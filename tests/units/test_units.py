"""Units and dimensions: conversion of values with units, dimension analysis,
``lineargraph check`` and the thesis' unit mistakes."""

import dataclasses
import math
import os

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph import units
from lineargraph.units.report import check
from lineargraph.cli import main
from lineargraph.core.elements import KINDS
from lineargraph.exceptions import ArgumentError, ParameterError, UnitError
from systems import free_mass, rc

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # tests/
DATA = os.path.join(HERE, "data")
MODELS = os.path.join(os.path.dirname(HERE), "models")


# --------------------------------------------------------------- dimensions
def test_every_domain_variable_has_an_si_unit():
    for name, d in lg.DOMAINS.items():
        a = units.dimension(units.variable_unit(name, "across"))
        f = units.dimension(units.variable_unit(name, "through"))
        power = a * f
        if name == "thermal":  # temperature * heat flow is not a power
            assert power == units.dimension("K*W")
        else:
            assert power == units.dimension("W"), name
    with pytest.raises(UnitError):
        units.variable_unit("magnetic", "across")


@pytest.mark.parametrize("kind", [k for k, v in KINDS.items() if v.param_unit])
def test_every_one_port_parameter_has_the_dimension_of_its_law(kind):
    k = KINDS[kind]
    d = lg.DOMAINS[k.domain]
    a, f, s = (units.dimension(d.across_unit), units.dimension(d.through_unit),
               units.dimension("s"))
    law = {  # the parameter's dimension from its law
        ("A", False): f * s / a, ("T", False): a * s / f, ("T", True): f / (a * s),
        ("D", False): a / f, ("D", True): f / a,
    }[(k.etype.value, k.inverse)]
    assert units.dimension(k.param_unit) == law, kind
    sys_ = lg.System()
    sys_.add(kind, "X", "n1", d.ground)
    assert units.parameter_unit(sys_, "X") == k.param_unit
    assert units.parameter_dimension(sys_, "X") == law


def test_two_port_parameter_dimension_comes_from_its_ports():
    s = lg.System()
    s.transformer("motor", ("c", "gnd_e"), ("w1", "gnd_r"), "Kt")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    s.transformer("rack", ("v", "gnd_t"), ("w2", "gnd_r"), "rho")
    s.transformer("rack2", ("w3", "gnd_r"), ("v3", "gnd_t"), "1/r2")
    s.gyrator("gy", ("e1", "gnd_e"), ("w4", "gnd_r"), "G")
    s.piston("pst", ("v5", "gnd_t"), ("p5", "gnd_f"), "A")
    dim = lambda n: units.parameter_dimension(s, n)  # noqa: E731
    assert dim("motor") == units.dimension("V*s")
    assert dim("gear").dimensionless
    assert dim("rack") == units.dimension("m")
    assert dim("rack2") == units.dimension("1/m")
    assert dim("gy") == units.dimension("V/(N*m)")
    assert dim("pst") == units.dimension("1/m^2")
    # the unit of the value given for the element: the symbol's
    assert units.parameter_unit(s, "rack2") == "m"
    assert units.parameter_unit(s, "pst") == "m^2"
    table, origin, findings = units.unit_table(s)
    assert findings == []
    assert table["A"] == units.dimension("m^2") and table["r2"] == units.dimension("m")
    assert table["Kt"] == units.dimension("N*m/A")


# ------------------------------------------------------------- conversions
@pytest.mark.parametrize("text,expected,si", [
    ("0.0263 mH", "H", 2.63e-5),
    ("99.5 g*cm^2", "kg*m^2", 9.95e-6),
    ("8130 rpm", "rad/s", 8130 * 2 * math.pi / 60),
    ("0.0058 g*m^2", "kg*m^2", 5.8e-6),
    ("13.7 mN*m/A", "(V)/(rad/s)", 13.7e-3),
    ("1.5 bar", "Pa", 1.5e5),
    ("2.5", "ohm", 2.5),  # no unit: a plain number, SI
    ("5 cm", None, 0.05),
])
def test_to_si(text, expected, si):
    assert units.to_si(text, element="x", expected=expected) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize("text", ["3 kg", "1 m/s", "2 V"])
def test_to_si_error_names_element_given_and_expected(text):
    with pytest.raises(UnitError) as info:
        units.to_si(text, element="J1", expected="kg*m^2")
    msg = str(info.value)
    assert "'J1'" in msg and text.split()[1] in msg.replace("**", "^") and "kg*m^2" in msg


def test_to_si_rejects_junk():
    for text in ["", "12 blorps", "kg kg kg 3", "1 m ** 99"]:
        with pytest.raises(UnitError, match="'x'"):
            units.to_si(text, element="x", expected="m")
    with pytest.raises(UnitError):
        units.to_si(3.0, element="x")


def test_values_with_units_for_every_kind_of_element():
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R", "a", "b", "0.0788 ohm")
    s.inductor("L", "b", "c", "0.0263 mH")
    s.transformer("motor", ("c", "gnd_e"), ("w1", "gnd_r"), "Kt", value="13.7 mN*m/A")
    s.inertia("J1", "w1", value="99.5 g*cm^2")
    s.rot_damper("B1", "w1", value="1e-6 N*m*s/rad")
    s.torsional_spring("Ks", "w1", "w2", value="2 N*m/rad")
    s.inertia("J2", "w2", value="1 kg*m^2")
    s.transformer("rack", ("v", "gnd_t"), ("w2", "gnd_r"), "rho", value="5 cm")
    s.mass("m", "v", value="200 g")
    s.spring("k", "v", "v2", value="1 kN/m")
    s.damper("B", "v2", value="0.2 N*s/m")
    s.piston("pst", ("v2", "gnd_t"), ("p", "gnd_f"), "A", value="1.41 cm^2")
    s.fluid_capacitance("Cf", "p", value="1e-9 m^3/Pa")
    s.fluid_inertance("If", "p", "p2", value="1e6 Pa*s^2/m^3")
    s.fluid_resistance("Rf", "p2", value="2.6e5 Pa*s/m^3")
    s.gyrator("gy", ("p2", "gnd_f"), ("e", "gnd_e"), "G", value="3 V*s/m^3")
    s.capacitor("C", "e", value="10 uF")
    s.thermal_capacitance("Ct", "h", value="5 J/K")
    s.thermal_resistance("Rt", "h", value="2 K/W")
    s.heat_source("qs", "h")
    s.nonlinear("drag", "v", domain="translational", through="c*a*Abs(a)",
                values={"c": "0.5 N*s^2/m^2"})
    v = s.values
    assert v["L"] == pytest.approx(2.63e-5) and v["J1"] == pytest.approx(9.95e-6)
    assert v["Kt"] == pytest.approx(0.0137) and v["rho"] == pytest.approx(0.05)
    assert v["m"] == pytest.approx(0.2) and v["k"] == pytest.approx(1000)
    assert v["A"] == pytest.approx(1.41e-4) and v["C"] == pytest.approx(1e-5)
    assert v["c"] == pytest.approx(0.5) and v["G"] == pytest.approx(3.0)
    report = check(s)
    assert report.ok, str(report)
    assert report.warnings == ()


@pytest.mark.parametrize("build,match", [
    (lambda s: s.inertia("J1", "w", value="0.0058 g*m"), r"element 'J1'.*g\*m.*kg\*m\^2"),
    (lambda s: s.transformer("rack", ("v", "gnd_t"), ("w", "gnd_r"), "rho", value="5 s"),
     r"element 'rack'.*s.*m"),
    (lambda s: s.gyrator("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value="1.41e-4 m^2"),
     r"element 'pst'.*m\^2.*1/m\^2"),
    (lambda s: s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value="1.41e-4 m"),
     r"element 'pst'.*m.*m\^2"),
    (lambda s: s.resistor("R", "a", "b", "3 H"), r"element 'R'.*H.*ohm"),
])
def test_a_unit_that_does_not_fit_is_an_error_naming_the_element(build, match):
    with pytest.raises(UnitError, match=match):
        build(lg.System())


def test_set_values_with_units():
    s = lg.System(); s.torque_source("Ts", "w"); s.inertia("J1", "w"); s.rot_damper("B1", "w")
    s.set_values(J1="0.0058 g*m^2", B1="0.05 N*m*s/rad")
    assert s.values["J1"] == pytest.approx(5.8e-6)
    with pytest.raises(UnitError, match="'J1'"):
        s.set_values(J1="0.0058 g")


# -------------------------------------------------------- dimension_of
def test_dimension_of_expressions():
    u = {"R": "ohm", "i": "A", "L": "H", "V": "V", "w": "rad/s", "x": "m"}
    assert units.dimension_of("R*i + V", u) == units.dimension("V")
    assert units.dimension_of("sqrt(L/R**2*V/i)", u) == units.dimension("s") ** sp.Rational(1, 2)
    assert units.dimension_of("V*sin(w*t)", u) == units.dimension("V")
    assert units.dimension_of("2 + 3", {}).dimensionless
    assert units.dimension_of("Abs(V) + Max(V, R*i)", u) == units.dimension("V")
    assert units.dimension_of("x*sign(V)", u) == units.dimension("m")
    for bad in ["R*i + L", "sin(V)", "exp(t)", "V**x", "Max(V, i)", "log(x) + i"]:
        with pytest.raises(UnitError):
            units.dimension_of(bad, u)
    with pytest.raises(UnitError, match="unit of q"):
        units.dimension_of("q + V", u)


def test_declare_checks_names_and_units():
    s = lg.System(); s.torque_source("Ts", "w"); s.inertia("J1", "w", value=1.0)
    with pytest.raises(ParameterError, match="'J'.*'J1'"):
        units.declare(s, J="kg*m^2")
    with pytest.raises(UnitError, match="'J1'"):
        units.declare(s, J1="blorps")
    units.declare(s, {"J1": "kg*m^2"}, Ts="N*m")
    assert units.declared_units(s) == {"J1": "kg*m^2", "Ts": "N*m"}
    assert check(s).ok


# ------------------------------------------------------------ the checks
def test_nonlinear_law_inconsistent_is_reported():
    s = free_mass(name="drag")
    s.nonlinear("drag", "v", domain="translational", through="c*a**3 + a")
    r = check(s)
    assert not r.ok and r.elements() == ["drag"]
    assert "different dimensions" in str(r)


def test_nonlinear_law_parameters_are_inferred_and_checked_across_uses():
    s = lg.System("two laws"); s.force_source("F", "v"); s.mass("m", "v")
    s.nonlinear("d1", "v", domain="translational", through="c*a**3")
    s.nonlinear("d2", "v", "v2", domain="translational", through="c*a")  # same c, other dim
    s.spring("k", "v2")
    table, origin, findings = units.unit_table(s)
    assert table["c"] == units.dimension("N*s^3/m^3") and origin["c"] == "element 'd1'"
    r = check(s)
    assert [f.element for f in r.errors] == ["d2"]
    assert "c: kg*s/m^2 from element 'd1'" in str(r)


def test_friction_law_with_a_speed_in_rpm():
    s = lg.System("friction"); s.torque_source("Ts", "w"); s.inertia("J", "w", value=1e-3)
    s.nonlinear("fr", "w", domain="rotational", through="Tc*tanh(a/w0)",
                values={"Tc": "10 mN*m", "w0": "60 rpm"})
    assert s.values["w0"] == pytest.approx(2 * math.pi)
    assert check(s).ok, str(check(s))


@pytest.mark.parametrize("value,level", [("V0*sin(w*t)", None), ("V0*(1 - exp(-t/tau))", None),
                                         ("V0*sin(t)", "error"), ("12*sin(100*t)", "warning"),
                                         ("V0*t", None)])
def test_source_expressions(value, level):
    s = rc(Vs=value, name="src")
    r = check(s)
    if level is None:
        assert r.findings == (), str(r)
    else:
        assert [f.level for f in r.findings] == [level] and r.findings[0].element == "Vs", str(r)
    if value == "V0*t":
        assert units.unit_table(s)[0]["V0"] == units.dimension("V/s")


def test_output_expressions_are_checked():
    s = rc()
    assert check(s, outputs=["V_R*i_R", "V_C + V_R", "C*V_C"]).ok
    r = check(s, outputs=["V_C + i_R"])
    assert not r.ok and r.errors[0].element == "output V_C + i_R"


def test_every_derived_state_equation_is_dimensionally_consistent():
    for path in ["dc_motor_rack_pinion.py", "eversion_robot.py"]:
        s = lg.load_model(os.path.join(MODELS, path))  # a model that does not load fails
        r = check(s)
        assert r.ok and not r.warnings, str(r)
        assert r.n_equations == s.state_model().order


def test_a_wrong_term_in_a_state_equation_is_reported():
    s = lg.System("RL"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    s.inductor("L", "b")
    m = s.state_model()
    (iL,) = m.states
    bad = dataclasses.replace(m, rhs=(m.rhs[0] + iL / sp.Symbol("L"),))  # A/H is not A/s
    findings = units.check_dimensions(s, model=bad)
    assert [f.element for f in findings] == ["L"]
    assert "i_L/L" in findings[0].message



def test_check_rejects_unknown_keywords():
    s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
    with pytest.raises(ArgumentError, match="colour"):
        check(s, colour="red")


# ----------------------------------------------- the thesis' mistakes, CLI
def test_thesis_piston_flow_over_area_is_reported(capsys):
    path = os.path.join(DATA, "piston_flow_over_area.py")
    assert main(["check", path, "--parameter-set", "declared"]) == 1
    out = capsys.readouterr().out
    assert "element 'piston' (gyrator)" in out and "Q = U/A" in out and "1/m^2" in out
    # the same mistake with the area given as a value with its unit
    assert main(["check", path, "--parameter-set", "value_with_unit"]) == 1
    out = capsys.readouterr().out
    assert "element 'piston'" in out and "m^2" in out and "1/m^2" in out
    # written with System.piston it is fine
    assert main(["check", path, "--parameter-set", "correct"]) == 0
    assert "no unit or dimension problems" in capsys.readouterr().out


def test_thesis_piston_as_a_transformer_is_reported():
    s = lg.System("piston as a transformer")
    s.pressure_source("Ps", "p1"); s.fluid_resistance("Rf", "p1", "p8")
    s.mass("m", "v"); s.damper("B", "v")
    s.transformer("piston", ("v", "gnd_t"), ("p8", "gnd_f"), "1/A")
    r = check(s, units={"A": "m^2"})
    assert r.elements() == ["piston"] and "gyrator" in str(r)


def test_thesis_inertia_in_g_m2_used_as_kg_m2_is_reported(capsys):
    path = os.path.join(DATA, "inertia_g_m2.py")
    assert main(["check", path]) == 1
    out = capsys.readouterr().out
    assert "element 'J1' (inertia)" in out and "element 'J2' (inertia)" in out
    assert "g*m^2 as if it were kg*m^2" in out and "5.8e-06 kg*m^2" in out
    assert main(["check", path, "--parameter-set", "with_units"]) == 0
    capsys.readouterr()


def test_thesis_model_with_its_comment_units_declared_on_the_command_line(capsys):
    path = os.path.join(MODELS, "eversion_robot.py")
    assert main(["check", path]) == 0
    capsys.readouterr()
    assert main(["check", path, "--unit", "J1=g*m^2", "--unit", "J2=g*m^2"]) == 1
    out = capsys.readouterr().out
    assert out.count("as if it were kg*m^2") == 2
    assert main(["check", path, "--parameter-set", "corrected", "--unit", "J1=kg*m^2"]) == 0
    capsys.readouterr()


def test_rpm_declared_for_a_plain_number_is_reported():
    s = lg.System(); s.angular_velocity_source("Ws", "w", "gnd_r", "w_nl")
    s.rot_damper("B", "w", value=0.1)
    s.set_values(Ws=8130.0)
    r = check(s, units={"w_nl": "rpm"})
    # w_nl is a source-value parameter with no number: nothing to flag
    assert r.ok
    s2 = lg.System(); s2.torque_source("Ts", "w"); s2.inertia("J", "w", value=1.0)
    s2.nonlinear("fr", "w", domain="rotational", through="Tc*tanh(a/w0)",
                 values={"Tc": 0.1, "w0": 8130.0})
    r2 = check(s2, units={"w0": "rpm"})
    assert r2.elements() == ["fr"] and "rpm" in str(r2)


def test_cli_unit_option_is_checked(capsys):
    path = os.path.join(DATA, "inertia_g_m2.py")
    assert main(["check", path, "--parameter-set", "with_units", "--unit", "J1"]) == 2
    assert "NAME=UNIT" in capsys.readouterr().err


def test_load_error_is_reported_by_check(capsys, tmp_path):
    p = tmp_path / "bad.json"
    p.write_text("{nope")
    assert main(["check", str(p)]) == 1
    assert "not valid JSON" in capsys.readouterr().out


# ----------------------------------------------- the piston and friction kinds
def test_a_piston_area_in_the_wrong_unit_blames_the_area():
    s = lg.System("piston"); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value=0.5)
    s.fluid_capacitance("Cf", "p", value=1.0)
    r = check(s, units={"A": "m"})
    assert r.elements() == ["pst"]
    assert str(r.errors[0]) == (
        "error: element 'pst' (piston): its modulus 1/A has dimension 1/m, but it must be "
        "across1/through2 = (m/s)/(m^3/s) = 1/m^2 (translational port 1, fluid port 2) "
        "[A: m from declared m]. The area A of piston 'pst' must be in m^2.")
    assert check(s, units={"A": "m^2"}).ok


@pytest.mark.parametrize("domain, right, wrong", [("translational", "N", "N*m"),
                                                  ("rotational", "N*m", "N")])
def test_a_friction_level_is_a_force_or_a_torque(domain, right, wrong):
    s = lg.System("friction")
    node = "v" if domain == "translational" else "w"
    (s.mass if domain == "translational" else s.inertia)("J", node, value=1.0)
    s.friction("Ffr", node, value=2.0, Fs=3.0)
    assert s.elements["Ffr"].kind is KINDS["friction"]
    assert check(s, units={"Ffr": right}).ok
    r = check(s, units={"Ffr": wrong})
    assert r.elements() == ["Ffr"]
    what = "force" if domain == "translational" else "torque"
    assert f"element 'Ffr' (friction): its input Ffr ({what}) has dimension" in str(r)
    assert f"but it must be {right} (" in str(r) and f"from declared {wrong}]" in str(r)


def test_a_source_input_declared_in_another_domain_s_unit_is_an_error(capsys):
    path = os.path.join(HERE, "..", "models", "eversion_robot.py")
    assert main(["check", path, "--unit", "Vs=A"]) == 1
    out = capsys.readouterr().out
    assert "element 'Vs' (across_source): its input Vs (voltage) has dimension A, but it " \
           "must be V" in out
    assert main(["check", path, "--unit", "Fc=N", "--unit", "Vs=V"]) == 0
    capsys.readouterr()
