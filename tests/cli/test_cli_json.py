"""Issue 12, item 12: `equations --format json` writes expression strings
that read back exactly with lineargraph.core.parsing.parse_expr, whatever
the names (sympy's own names included)."""

import json
import keyword

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.cli import main, model_json
from lineargraph.core.parsing import IDENTIFIER, parse_expr
from lineargraph.exceptions import ElementError, ParseError

#: Every identifier sympy gives a meaning to, and the names its parser reads as objects.
SYMPY_NAMES = sorted({n for n in dir(sp) if IDENTIFIER.match(n) and n[0].isalpha()
                      and not keyword.iskeyword(n)}
                     | {"I", "oo", "nan", "zoo", "E", "N", "S", "O", "Q", "gamma", "beta", "zeta"})


def _chunks(names, size=20):
    return [names[i:i + size] for i in range(0, len(names), size)]


def _allowed(check, name):
    try:
        check(name)
    except (ElementError, ParseError):
        return False
    return True


def _roundtrip(system, tmp_path, capsys):
    """The JSON of `lineargraph equations` for ``system`` checked against its model."""
    model = system.state_model()
    path = tmp_path / "m.json"
    system.save(str(path))
    assert main(["equations", str(path), "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc == json.loads(json.dumps(model_json(model, system.equations())))
    for x, f in zip(model.states, model.rhs):
        back = parse_expr(doc["rhs"][str(x)])
        assert back == f, (x, doc["rhs"][str(x)])
        assert {s.name for s in back.free_symbols} == {s.name for s in f.free_symbols}
    for key, mat in (("A", model.A), ("B", model.B)):
        if mat is not None:
            assert sp.Matrix([[parse_expr(c) for c in row] for row in doc[key]]) == mat
    return doc


def test_every_allowed_element_name_round_trips(tmp_path, capsys):
    def element(name):
        lg.System().resistor(name, "a", "gnd_e")
    names = [n for n in SYMPY_NAMES if _allowed(element, n)]
    assert {"gamma", "beta", "zeta", "nan", "zoo", "Symbol", "Integer"} <= set(names)
    assert not {"E", "I", "oo", "N", "S", "O", "Q", "pi", "sin"} & set(names)
    for chunk in _chunks(names):
        s = lg.System("names")
        s.current_source("Is", "a", value=1.0); s.capacitor("Cx", "a", value=1.0)
        for n in chunk:  # resistors in parallel
            s.resistor(n, "a", "gnd_e")
        doc = _roundtrip(s, tmp_path, capsys)
        assert set(doc["parameters"]) == set(chunk) | {"Cx"}


def test_every_allowed_ratio_name_round_trips(tmp_path, capsys):
    def ratio(name):
        if not isinstance(parse_expr(name), sp.Symbol):  # pi is the number
            raise ParseError(name)
    names = [n for n in SYMPY_NAMES if _allowed(ratio, n)]
    assert {"N", "S", "O", "Q", "I", "oo", "nan", "zoo", "gamma", "beta", "zeta"} <= set(names)
    assert "E" not in names
    seen = set()
    for chunk in _chunks(names):
        s = lg.System("ratios")
        s.voltage_source("Vs", "a", value=1.0)
        s.transformer("T", ("a", "gnd_e"), ("b", "gnd_e"), " + ".join(chunk))
        s.resistor("R", "b", "c", 1.0); s.capacitor("C", "c", value=1.0)
        doc = _roundtrip(s, tmp_path, capsys)
        back = parse_expr(doc["rhs"]["V_C"])
        assert not back.has(sp.I, sp.oo, sp.zoo, sp.nan)
        seen |= {x.name for x in back.free_symbols}
    assert set(names) <= seen  # I, oo, nan, zoo, N, gamma ... as symbols, never sympy's objects


def test_floats_and_eulers_number_keep_their_value(tmp_path, capsys):
    s = lg.System("exact")
    s.voltage_source("Vs", "a", value="exp(1)*sin(t/3)")
    s.transformer("T", ("a", "gnd_e"), ("b", "gnd_e"), "0.7*exp(1)*N")
    s.resistor("R", "b", "c", 1 / 3); s.capacitor("C", "c", value=1 / 7)
    doc = _roundtrip(s, tmp_path, capsys)
    assert "exp(-1)" in doc["rhs"]["V_C"] and "1.4285714285714286" in doc["rhs"]["V_C"]
    assert parse_expr(doc["input_values"]["Vs"]) == sp.E * sp.sin(sp.Symbol("t") / 3)
    assert doc["parameters"]["R"] == 1 / 3


@pytest.mark.parametrize("name", ["gamma", "N", "I"])
def test_the_json_names_a_symbol_sympify_would_misread(name, tmp_path, capsys):
    s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
    s.transformer("T", ("a", "gnd_e"), ("b", "gnd_e"), name)
    s.resistor("R", "b", "c", 1.0); s.capacitor("C", "c", value=1.0)
    doc = _roundtrip(s, tmp_path, capsys)
    assert sp.Symbol(name) in parse_expr(doc["rhs"]["V_C"]).free_symbols
