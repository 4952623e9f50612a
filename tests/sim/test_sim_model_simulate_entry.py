"""A model file says which system ``lineargraph simulate`` integrates
(issue 11): the ``SIMULATE`` entry, read by
:func:`lineargraph.core.io.load_simulation`."""

import os
import textwrap

import pytest

import lineargraph as lg
from lineargraph.core.io import load_model, load_simulation
from lineargraph.exceptions import ParseError

CH6 = os.path.join(os.path.dirname(__file__), "..", "..", "models", "eversion_velocity_control.py")

RC = """
import lineargraph as lg
PARAMETER_SETS = {"a": 1.0, "b": 2.0}
def build(parameter_set="a"):
    s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=PARAMETER_SETS[parameter_set])
    return s
"""


def _file(tmp_path, body, name="m.py"):
    p = tmp_path / name
    p.write_text(RC + textwrap.dedent(body))
    return str(p)


def test_chapter6_file_simulates_the_thesis_loop():
    loop = load_simulation(CH6)
    assert type(loop).__name__ == "ControlledSystem"
    assert loop.controller.kind == "P" and loop.controller.Kp == 5e6
    assert loop.controller.output == "U_m_ac" and loop.controller.setpoint == 3e-3
    assert isinstance(load_model(CH6), lg.System)  # the plant, for `equations`
    corrected = load_simulation(CH6, "corrected")
    assert corrected.system.values["J1"] == pytest.approx(0.0058e-3)
    # the loop closed: the source voltage is the controller's, not an input
    m = loop.state_model()
    assert "Vs" not in [str(u) for u in m.inputs]


def test_a_file_without_simulate_gives_its_system(tmp_path):
    s = load_simulation(_file(tmp_path, ""), "b")
    assert isinstance(s, lg.System) and s.values["C"] == 2.0


def test_simulate_as_a_callable_or_a_name_with_the_parameter_set(tmp_path):
    body = """
    def model(parameter_set="a"):
        return build(parameter_set).state_model()
    SIMULATE = {}
    """
    for entry in ("'model'", "model"):
        m = load_simulation(_file(tmp_path, body.format(entry)), "b")
        assert isinstance(m, lg.StateModel) and m.values["C"] == 2.0
        r = lg.simulate(m, 2.0, rtol=1e-10, atol=1e-12)
        assert r["V_C"][-1] == pytest.approx(1 - 2.718281828459045 ** (-1.0), rel=1e-7)


@pytest.mark.parametrize("body, match", [
    ("SIMULATE = 'modle'\ndef model():\n    return build()\n",
     r"m\.py'?: SIMULATE = 'modle' names no function of the file; did you mean 'model'"),
    ("SIMULATE = 3\n", r"m\.py'?: SIMULATE must be a function of the file or its name, got int"),
    ("def bad():\n    return 1 / 0\nSIMULATE = bad\n",
     r"m\.py', line \d+: SIMULATE raised ZeroDivisionError"),
    ("def odd():\n    return 42\nSIMULATE = 'odd'\n",
     r"SIMULATE \(odd\(\)\) returned int, not a System, a StateModel or a controlled system"),
])
def test_bad_simulate_entry_is_a_parse_error_naming_file_and_entry(tmp_path, body, match):
    with pytest.raises(ParseError, match=match):
        load_simulation(_file(tmp_path, body))


def test_unknown_parameter_set_is_named(tmp_path):
    path = _file(tmp_path, "SIMULATE = build\n")
    with pytest.raises(ParseError, match="no parameter set 'c'; it has: a, b"):
        load_simulation(path, "c")
