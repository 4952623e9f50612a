"""A saved JSON system is data: loading one never runs anything.

* expressions such as ``__import__('os').system(...)`` in any expression
  field are rejected, and a marker file proves the command never ran;
* malformed JSON, unknown element kinds, expressions outside the
  whitelist, wrong field types are the package's own errors naming the
  field;
* inputs that would make the parser or pint compute for ever (``9**9**9``)
  or overflow the interpreter's stack are refused quickly;
* a hypothesis fuzz (60 examples by default, 1000 with
  ``LINEARGRAPH_FULL=1``; ``derandomize=True``) replaces random fields of a
  saved system with random JSON values: loading raises a LineargraphError
  or succeeds, nothing else.
"""

import copy
import json
import os
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lineargraph as lg
from lineargraph.exceptions import ElementError, LineargraphError, ParseError, UnitError
from systems import rc

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")


def base_system():
    s = lg.System("safe")
    s.voltage_source("Vs", "a", "gnd_e", "12*sin(2*t)")
    s.resistor("R", "a", "b", 10.0)
    s.capacitor("C", "b", value=1e-3)
    s.transformer("motor", ("b", "gnd_e"), ("w", "gnd_r"), "Kt", value=0.1)
    s.inertia("J", "w", value=1e-4)
    s.nonlinear("fr", "w", domain="rotational", through="c*tanh(a/w0)", values={"c": 1.0, "w0": 0.1})
    return s


def base_dict():
    return json.loads(base_system().to_json())


def link(d, element, port=None):
    for e in d["links"]:
        if e["element"] == element and (port is None or e["port"] == port):
            return e
    raise KeyError(element)


@pytest.fixture
def marker(tmp_path):
    path = tmp_path / "pwned"
    yield path
    assert not path.exists(), "an expression in a saved system was executed"


@pytest.mark.parametrize("element,field", [("Vs", "value"), ("motor", "param"),
                                           ("fr", "law_expr"), ("R", "param")])
@pytest.mark.parametrize("payload", [
    "__import__('os').system('touch {m}')",
    "().__class__.__base__.__subclasses__()",
    "open('{m}', 'w')",
    "exec(\"open('{m}','w')\")",
    "eval(\"__import__('os').system('touch {m}')\")",
    "lambda: __import__('os').system('touch {m}')",
    "[x for x in ().__class__.__bases__]",
    "sin.__globals__",
    "R if __import__('os').system('touch {m}') else R",
])
def test_code_in_an_expression_is_rejected_and_never_run(marker, element, field, payload):
    d = base_dict()
    link(d, element)[field] = payload.format(m=marker)
    with pytest.raises((ParseError, ElementError)) as info:
        lg.System.from_json(json.dumps(d))
    assert element in str(info.value)
    assert not marker.exists()


def test_load_of_a_json_file_with_code_never_runs_it(marker, tmp_path):
    d = base_dict()
    link(d, "Vs")["value"] = f"__import__('os').system('touch {marker}')"
    path = tmp_path / "evil.json"
    path.write_text(json.dumps(d))
    with pytest.raises(ParseError, match=r"element 'Vs' field 'value'"):
        lg.load_model(str(path))
    from lineargraph.cli import main

    assert main(["equations", str(path)]) == 2
    assert not marker.exists()


def test_round_trip_still_works():
    s = base_system()
    s2 = lg.System.from_json(s.to_json())
    assert s2.state_model().rhs == s.state_model().rhs
    assert s2.values == s.values


@pytest.mark.parametrize("text,match", [
    ("{not json", "not valid JSON"),
    ("[1, 2]", "expected a JSON object"),
    ('{"graph": {"format": "other"}}', "graph.format"),
    ("[" * 100000, "not valid JSON"),
    ("1" * 5000, "not valid JSON"),
    ("", "not valid JSON"),
])
def test_malformed_json_is_a_parse_error(text, match):
    with pytest.raises(ParseError, match=match):
        lg.System.from_json(text)


def test_unknown_element_kind_names_the_field():
    d = base_dict()
    link(d, "R")["kind"] = "resistr"
    with pytest.raises(ElementError, match=r"element 'R': field 'kind'.*'resistr'.*'resistor'"):
        lg.System.from_json(json.dumps(d))


@pytest.mark.parametrize("element,field,value,match", [
    ("Vs", "value", "12*foo(t)", r"element 'Vs' field 'value'.*'foo' is not an allowed function"),
    ("Vs", "value", "t.real", r"element 'Vs' field 'value'.*Attribute"),
    ("Vs", "value", "'a string'", r"element 'Vs' field 'value'"),
    ("motor", "param", "Kt[0]", r"element 'motor' field 'param'.*Subscript"),
    ("fr", "law_expr", "a if a else 1", r"element 'fr' field 'law_expr'.*IfExp"),
    ("fr", "law_expr", "9**9**9", r"element 'fr' field 'law_expr'.*too large"),
    ("Vs", "value", "2**-99999999*t", r"element 'Vs' field 'value'.*too large"),
    ("Vs", "value", "-" * 19000 + "t", r"element 'Vs' field 'value'.*nested too deeply"),
    ("Vs", "value", "1e999*t", r"element 'Vs' field 'value'.*not finite"),
    ("R", "param", "R + 1", r"element 'R'.*field 'param' must be a symbol name"),
    ("R", "kind", 7, r"element 'R': field 'kind'"),
    ("R", "order", "first", r"field 'order' must be an integer"),
    ("fr", "law", "sideways", r"element 'fr': field 'law'"),
])
def test_bad_fields_are_own_errors_naming_the_field(element, field, value, match):
    d = base_dict()
    link(d, element)[field] = value
    t0 = time.perf_counter()
    with pytest.raises(LineargraphError, match=match):
        lg.System.from_json(json.dumps(d))
    assert time.perf_counter() - t0 < 5.0


@pytest.mark.parametrize("field,value,match", [
    ("values", {"R": "10"}, r"graph.values: value of 'R'"),
    ("values", {"R": -1.0}, r"element 'R'.*positive"),
    ("values", {"nope": 1.0}, r"unknown parameter 'nope'"),
    ("keep_in_tree", [[1]], r"graph.keep_in_tree"),
    ("grounds", [["x"]], r"graph.grounds"),
    ("units", {"R": 5}, r"graph.units"),
    ("units", {"R": "m**9**9**9"}, r"chained powers"),
    ("units", {"R": "blorps"}, r"parameter 'R'"),
    ("name", 5, r"field 'name'"),
])
def test_bad_graph_fields_are_own_errors(field, value, match):
    d = base_dict()
    d["graph"][field] = value
    with pytest.raises(LineargraphError, match=match):
        lg.System.from_json(json.dumps(d))


def test_declared_units_round_trip():
    s = base_system()
    lg.units.declare(s, J="g*m^2")
    s2 = lg.System.from_json(s.to_json())
    assert lg.units.declared_units(s2) == {"J": "g*m^2"}


def test_unit_strings_cannot_hang_pint():
    t0 = time.perf_counter()
    for text in ["9**9**9 m", "2**99999 m", "1 m**9**9", "1 " + "m*" * 300 + "m"]:
        with pytest.raises(UnitError):
            lg.units.to_si(text, element="x", expected="m")
    assert time.perf_counter() - t0 < 5.0


MODEL_FILE = """
import pathlib
import lineargraph as lg

pathlib.Path({marker!r}).write_text("ran")


def build():
    s = lg.System("from code")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b", value=0.5)
    return s
"""


def test_a_model_file_is_code_run_on_load(tmp_path):
    marker = tmp_path / "ran"
    path = tmp_path / "model.py"
    path.write_text(MODEL_FILE.format(marker=str(marker)))
    s = lg.load_model(str(path))
    assert marker.read_text() == "ran"
    assert s.name == "from code" and list(s.elements) == ["Vs", "R", "C"]


def test_a_saved_system_is_parsed_never_run(tmp_path, marker):
    # the same system saved as JSON, with code where only data may be
    code = f"__import__('os').system('touch {marker}')"
    s = rc(Vs=1.0, R=2.0, C=0.5, name=code)
    path = tmp_path / "saved.json"
    lg.save(s, str(path))
    loaded = lg.load_model(str(path))
    assert loaded.name == code  # a name is a string, kept as it is
    assert loaded.state_model().rhs == s.state_model().rhs
    d = json.loads(path.read_text())
    link(d, "Vs")["value"] = code
    path.write_text(json.dumps(d))
    with pytest.raises(ParseError, match="Vs"):
        lg.load_model(str(path))
    # a model file's code saved under a .json name is not run either
    path.write_text(MODEL_FILE.format(marker=str(marker)))
    with pytest.raises(ParseError, match="not valid JSON"):
        lg.load_model(str(path))


# ---------------------------------------------------------------- fuzzing
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True)
    | st.text(max_size=20) | st.sampled_from(["R", "gnd_e", "a", "1/Kt", "t", "__import__('os')",
                                              "9**9**9", "transformer", "TF", "SA"]),
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=5), children,
                                                                     max_size=3),
    max_leaves=6)


@settings(max_examples=1000 if FULL else 60, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.integers(0, 1000), st.sampled_from(
    ["source", "target", "kind", "domain", "etype", "port", "param", "value", "law",
     "law_expr", "order", "element", "piston_area", "key", "<drop>"]), json_values),
    min_size=1, max_size=4))
def test_fuzzed_saved_systems_raise_only_own_errors(edits):
    d = base_dict()
    for i, field, value in edits:
        e = d["links"][i % len(d["links"])]
        if field == "<drop>":
            e.pop(sorted(e)[i % len(e)], None) if e else None
        else:
            e[field] = value
    try:
        s = lg.System.from_json(json.dumps(d))
        s.state_model()
    except LineargraphError:
        pass
