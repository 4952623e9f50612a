"""The System has one source of truth (its graph); pistons and friction are
element kinds; copy() and JSON keep everything (lineargraph.core.system)."""

import dataclasses
import json
import subprocess
import sys

import pytest
import sympy as sp
import systems
from systems import free_mass

import lineargraph as lg
from lineargraph.core.elements import KINDS, EnergyType, Friction
from lineargraph.exceptions import ElementError, ParameterError, ParseError

t = sp.Symbol("t")


def rc():
    return systems.rc(Vs=1.0, R=2.0, C=0.5)


def block():
    s = free_mass(F=0.0, m=1.0, name="block")
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.1, vs=0.2)
    return s


def snapshot(s):
    """Everything a System holds, as plain comparable data."""
    els = {n: (e.kind.name, e.branches, e.param, e.value, e.law, e.area, e.friction)
           for n, e in s.elements.items()}
    ends = {b: s.branch(b)[:2] for b in s.branches}
    return (s.name, els, ends, dict(s.values), sorted(s.input_names()),
            sorted(s.parameter_names()), sorted(s.grounds), list(s.keep_in_tree),
            list(s.keep_in_links), lg.units.declared_units(s))


# ------------------------------------------------------------ reproductions
def test_input_expression_of_t_survives_json_and_copy():
    s = rc()
    s.set_values(Vs="sin(t)")
    assert s.elements["Vs"].value == sp.sin(t) and "Vs" not in s.values
    for s2 in (lg.System.from_json(s.to_json()), s.copy()):
        assert s2.elements["Vs"].value == sp.sin(t)
        assert "Vs" not in s2.values
        assert s2.state_model().input_values == s.state_model().input_values


def test_values_is_read_only():
    s = rc()
    with pytest.raises(ParameterError, match=r"read-only: use set_values\(R=\.\.\.\)"):
        s.values["R"] = -5
    for attempt in (lambda: s.values.pop("R"), lambda: s.values.update(R=1.0),
                    lambda: s.values.clear(), lambda: s.values.setdefault("R", 1.0)):
        with pytest.raises(ParameterError, match="set_values"):
            attempt()
    with pytest.raises(ParameterError, match="set_values"):
        s.values = {}
    with pytest.raises(ParameterError, match="set_values"):
        del s.values["R"]
    assert s.values == {"R": 2.0, "C": 0.5}


def test_set_values_drops_the_cached_model():
    s = rc()
    m = s.state_model()
    assert m.values["R"] == 2.0
    s.set_values(R=4.0)
    m2 = s.state_model()
    assert m2 is not m and m2.values["R"] == 4.0


def test_set_values_checks_everything_before_setting_anything():
    s = rc()
    with pytest.raises(ParameterError, match="element 'C': parameter C must be positive, got -1.0"):
        s.set_values(R=3.0, C=-1.0)
    assert s.values == {"R": 2.0, "C": 0.5}
    with pytest.raises(ParameterError, match="element 'R': value of R is not finite"):
        s.set_values(R=float("nan"))
    with pytest.raises(ParameterError, match="input 'Vs'"):
        s.set_values(Vs=float("inf"))
    with pytest.raises(ParameterError, match="element 'R'.*not a real number"):
        s.set_values(R=sp.I)


def test_stuck_slip_modes_follow_set_values():
    # a 1 kg block sliding at 1 m/s against Coulomb friction Fc stops at t = m*v0/Fc
    s = lg.System("slide"); s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=3.0)
    r = lg.simulate(s, 2.0, x0=[1.0])
    assert r.events[0][1] == "Ffr stops" and r.events[0][0] == pytest.approx(1.0, rel=1e-9)
    s.set_values(Ffr=2.0)
    r = lg.simulate(s, 2.0, x0=[1.0])
    assert r.events[0][0] == pytest.approx(0.5, rel=1e-9)
    assert lg.friction.elements(s)["Ffr"].coulomb == 2.0
    with pytest.raises(ParameterError,
                       match="friction 'Ffr': static limit Fs=3.0 is below the Coulomb level Fc=4.0"):
        s.set_values(Ffr=4.0)
    with pytest.raises(ParameterError, match="friction 'Ffr': Fc must be non-negative"):
        s.set_values(Ffr=-1.0)
    assert s.values["Ffr"] == 2.0


# ----------------------------------------------------------- element kinds
def test_piston_is_a_kind_with_its_area_as_element_data():
    s = lg.System()
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value=2e-4)
    el = s.elements["pst"]
    assert KINDS["piston"].etype is EnergyType.GYRATOR
    assert KINDS["piston"].domains == ("translational", "fluid")
    assert (el.kind.name, el.param, el.area) == ("piston", 1 / sp.Symbol("A"), sp.Symbol("A"))
    assert s.values == {"A": 2e-4}
    assert [s.branch(b)[2]["domain"] for b in el.branches] == ["translational", "fluid"]
    hash(el)  # frozen all the way down: no mutable field
    assert "extra" not in {f.name for f in dataclasses.fields(el)}
    with pytest.raises(ParameterError, match="element 'pst': parameter A must be positive"):
        s.set_values(A=-1.0)
    with pytest.raises(ParameterError, match="element 'q': parameter B must be positive"):
        s.piston("q", ("v2", "gnd_t"), ("p2", "gnd_f"), "B", value=0.0)
    assert "q" not in s.elements


def test_piston_equations_Q_equals_A_U():
    # a flow source pushing a piston against a mass: m dU/dt = A*P, Q = A*U
    s = lg.System()
    s.flow_source("Qs", "p")
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.mass("m", "v"); s.fluid_capacitance("Cf", "p")
    m = s.state_model()
    A, mm, Cf, Qs = sp.symbols("A m Cf Qs")
    P, U = sp.Symbol("P_Cf"), sp.Symbol("U_m")
    rhs = dict(zip(m.states, m.rhs))
    assert sp.simplify(rhs[U] - A * P / mm) == 0
    assert sp.simplify(rhs[P] - (Qs - A * U) / Cf) == 0


def test_friction_is_a_kind_with_its_data_as_element_data():
    s = block()
    el = s.elements["Ffr"]
    assert el.kind is KINDS["friction"] and el.etype is EnergyType.THROUGH_SOURCE
    assert el.friction == Friction(3.0, 0.1, 0.2, None)
    assert s.branch("Ffr")[:2] == ("v", "gnd_t")
    assert lg.friction.elements(s)["Ffr"] == lg.friction.FrictionSpec("Ffr", 2.0, 3.0, 0.1, 0.2)
    hash(el)
    # mark converts a through source in place (same branch, same order)
    s2 = lg.System(); s2.mass("m", "v", value=1.0); s2.through_source("Fc", "v", "gnd_t", 2.0)
    s2.resistor("R", "e", "gnd_e")
    lg.friction.mark(s2, "Fc", Fs=2.5)
    assert s2.elements["Fc"].kind.name == "friction" and list(s2.elements) == ["m", "Fc", "R"]
    with pytest.raises(ParameterError, match="Fs=1.0 is below the Coulomb level Fc=2.0"):
        lg.friction.mark(s2, "Fc", Fs=1.0)
    assert s2.elements["Fc"].friction.static == 2.5  # unchanged by the failed mark
    with pytest.raises(ElementError, match="friction: 'R' is not a through source"):
        lg.friction.mark(s2, "R")
    s2.current_source("Ie", "e")
    with pytest.raises(ElementError, match="friction 'Ie': the branch must be mechanical"):
        lg.friction.mark(s2, "Ie")
    with pytest.raises(ElementError, match="element 'Fq': a friction element must be in the "
                                           "translational or rotational domain, not electrical"):
        s2.friction("Fq", "e", value=1.0)
    with pytest.raises(ParameterError, match="friction 'Fb': Bv must be non-negative, got -1.0"):
        s2.friction("Fb", "v", value=1.0, Bv=-1)
    assert "Fq" not in s2.elements and "Fb" not in s2.elements


# ------------------------------------------------------ one source of truth
def test_elements_are_derived_from_the_graph():
    s = rc()
    assert s.elements["R"].param == sp.Symbol("R")
    with pytest.raises(TypeError):
        s.elements["X"] = None  # a read-only view
    s.set_values(Vs="2*sin(3*t)")
    assert s.branch("Vs")[2]["value"] == "2*sin(3*t)"
    assert s.elements["Vs"].value == 2 * sp.sin(3 * t)
    s.remove("C")
    assert list(s.elements) == ["Vs", "R"] and s.branch("R")[2]["order"] == 1


def test_a_value_that_cannot_be_saved_is_refused():
    s = lg.System()
    with pytest.raises(ElementError, match="element 'Vs': value .* cannot be stored"):
        s.voltage_source("Vs", "a", value=sp.Piecewise((1, t > 1), (0, True)))
    assert "Vs" not in s.elements


def test_a_source_value_keeps_every_digit():
    s = lg.System()
    s.voltage_source("Vs", "a", value=1 / 3); s.resistor("R", "a", "gnd_e")
    s.set_values(R=1 / 7)
    for s2 in (s, s.copy(), lg.System.from_json(s.to_json())):
        assert float(s2.elements["Vs"].value) == 1 / 3 and s2.values["R"] == 1 / 7


def test_two_port_parameter_is_stored_once():
    s = lg.System()
    s.transformer("tf", ("a", "gnd_e"), ("w", "gnd_r"), "1/rho")
    assert s.branch("tf_1")[2]["param"] == "1/rho" and "param" not in s.branch("tf_2")[2]


# ------------------------------------------------------------ round trips
@pytest.mark.parametrize("name", list(lg.builtin_models()))
def test_copy_and_json_keep_every_model(name):
    s = lg.load_model(name)
    lg.units.declare(s, {next(iter(sorted(s.parameter_names()))): "kg"})  # any declared unit
    ref = s.state_model()
    for s2 in (s.copy(), lg.System.from_json(s.to_json())):
        assert snapshot(s2) == snapshot(s)
        assert lg.friction.elements(s2) == lg.friction.elements(s)
        m = s2.state_model()
        assert (m.states, m.inputs, m.rhs, m.values, m.input_values) == \
            (ref.states, ref.inputs, ref.rhs, ref.values, ref.input_values)
    assert s.to_json() == s.copy().to_json()


def test_copy_is_independent():
    s = block()
    lg.units.declare(s, m="kg")
    c = s.copy()
    c.set_values(m=5.0, Ffr=1.0)
    lg.friction.mark(c, "Ffr", Fs=1.5)
    lg.units.declare(c, m="g")
    c.keep_in_tree.append("m")
    assert s.values == {"m": 1.0} and lg.friction.elements(s)["Ffr"].static == 3.0
    assert lg.units.declared_units(s) == {"m": "kg"} and s.keep_in_tree == []


def test_everything_round_trips_through_json():
    s = block()
    s.ground("floor", "translational")
    s.set_values(F="0.5*sin(t)")
    s.piston("pst", ("v", "floor"), ("p", "gnd_f"), "A", value=1e-4)
    s.fluid_capacitance("Cf", "p", value=1e-9)
    lg.units.declare(s, A="cm^2")
    s.keep_in_tree = ["m"]
    s2 = lg.System.from_json(s.to_json())
    assert snapshot(s2) == snapshot(s)
    assert s2.elements["Ffr"].friction == Friction(3.0, 0.1, 0.2, None)


def old_format(s):
    """``s`` saved the way the previous version wrote it: friction as a
    ``friction`` branch attribute of a through source, a piston as a gyrator
    with ``piston_area`` on both ports, two-port ``param`` on both ports."""
    d = json.loads(s.to_json())
    first = {}
    for e in d["links"]:
        first.setdefault(e["element"], dict(e))
    for e in d["links"]:
        e.setdefault("param", None); e.setdefault("value", None)
        if e["kind"] == "friction":
            e["kind"] = "through_source"
        if e["kind"] == "piston":
            f = first[e["element"]]
            e["kind"], e["piston_area"], e["param"] = "gyrator", f["area"], f["param"]
            e.pop("area", None)
    return d


def test_files_of_the_previous_version_load_into_the_new_kinds():
    s = block()
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value=1e-4)
    s.fluid_capacitance("Cf", "p", value=1e-9)
    d = old_format(s)
    assert {e["kind"] for e in d["links"]} >= {"gyrator", "through_source"}
    s2 = lg.System.from_dict(d)
    assert snapshot(s2) == snapshot(s)
    assert s2.elements["pst"].kind.name == "piston" and s2.elements["Ffr"].kind.name == "friction"


@pytest.mark.parametrize("edit, match", [
    (lambda d: link(d, "pst_1").update(param="A"),
     r"element 'pst': field 'param' is 'A', but a piston of area A has the modulus 1/A"),
    (lambda d: link(d, "pst_2").update(param="2/A"),
     r"element 'pst': field 'param' differs between the two ports"),
    (lambda d: link(d, "pst_2").update(kind="transformer"),
     r"element 'pst': field 'kind' is 'transformer' on one branch"),
    (lambda d: link(d, "m").update(etype="T"), r"element 'm': field 'etype' is 'T'"),
    (lambda d: link(d, "m").update(friction={"Fs": 1.0}),
     r"element 'm': field 'friction' belongs to a friction element, not a mass"),
    (lambda d: link(d, "m").update(area="A"), r"element 'm': field 'area' belongs to a piston"),
    (lambda d: link(d, "pst_1").update(piston_area="B"),
     r"element 'pst': fields 'area' and 'piston_area' differ"),
    (lambda d: link(d, "Ffr").pop("friction"), r"element 'Ffr': missing field 'friction'"),
    (lambda d: link(d, "Ffr").update(friction={"mu": 1.0}),
     r"element 'Ffr': field 'friction' must be an object with keys Fs, Bv, vs, smooth"),
    (lambda d: link(d, "Ffr").update(friction={"Fs": "x"}), r"friction 'Ffr': Fs must be a finite"),
    (lambda d: link(d, "Ffr").update(friction={"Fs": 1.0}),
     r"friction 'Ffr': static limit Fs=1.0 is below the Coulomb level Fc=2.0"),
    (lambda d: d["graph"].update(units={"m": "blorps"}), r"graph.units: parameter 'm'"),
    (lambda d: d["graph"].update(units={"nope": "kg"}), r"graph.units: 'nope' is no parameter"),
])
def test_contradictory_saved_data_is_refused(edit, match):
    s = block()
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.fluid_capacitance("Cf", "p")
    d = json.loads(s.to_json())
    edit(d)
    with pytest.raises(lg.LineargraphError, match=match) as info:
        lg.System.from_dict(d)
    if "friction '" not in match:
        assert info.type is ParseError


def link(d, key):
    return next(e for e in d["links"] if e["key"] == key)


def test_io_imports_neither_sim_nor_units():
    code = ("import sys, lineargraph.core.io; "
            "print(sorted(m for m in sys.modules if m.startswith(('lineargraph.sim', "
            "'lineargraph.units', 'scipy', 'matplotlib'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
