"""What a System stores per element (issue 14): the name index holds an
owner's name, not a container, for a name with one holder; the element view
makes an Element only when it is read; parameter names, owners and rules
come from the stored strings.  Every public view stays the same."""

import sympy as sp
import pytest

import lineargraph as lg
from lineargraph.core.generators import rlc_ladder
from lineargraph.exceptions import ElementError


def test_element_view_is_a_read_only_mapping_in_declaration_order():
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b")
    view = s.elements
    assert list(view) == ["Vs", "R", "C"] and len(view) == 3
    assert "R" in view and "X" not in view and 3 not in view
    assert view["R"].param == sp.Symbol("R") and view["R"] is view["R"]
    assert dict(view)["C"].kind.name == "capacitor"
    with pytest.raises(KeyError):
        view["X"]
    with pytest.raises(TypeError):
        view["X"] = None
    s.remove("C")
    assert list(s.elements) == ["Vs", "R"]


def test_the_numeric_path_makes_no_element_objects():
    s = rlc_ladder(40)
    ss = lg.numeric_state_space(s)
    assert ss.A.shape == (80, 80)
    view = s.elements  # the cached view: only the source's element was read (its signal)
    assert set(view._made) == {"Vs"}
    assert s.parameter_rules()["R3"] == ("R3", "positive")
    assert s.owner_of("C7") == "C7" and s.owner_of("Vs") == "Vs"


def test_parameter_names_and_rules_from_the_stored_strings():
    s = lg.System()
    s.voltage_source("Vs", "a", value="V0*sin(w*t)")
    s.resistor("R", "a", "b", symbol="Rx")
    s.piston("p", ("v", "gnd_t"), ("q", "gnd_f"), "A")
    s.transformer("T", ("a", "gnd_e"), ("c", "gnd_e"), "N")
    s.capacitor("C", "c")
    assert s.parameter_names() == {"V0", "w", "Rx", "A", "N", "C"}
    rules = dict(s.parameter_rules())
    assert rules["Rx"] == ("R", "positive") and rules["A"] == ("p", "positive")
    assert rules["N"] == ("T", "nonzero") and rules["C"] == ("C", "positive")
    assert rules["V0"] == (None, "nonzero")  # a source value's symbol has no owner
    assert s.owner_of("A") == "p" and s.owner_of("V0") is None
    assert s.input_names() == {"Vs"}


def test_shared_parameter_holders_come_and_go():
    """A parameter shared by several elements: the index turns from one
    owner into several and back as elements are added and removed, and the
    clash checks still name the owners."""
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R1", "a", "b", symbol="R")
    s.resistor("R2", "b", "c", symbol="R")
    s.resistor("R3", "c", "gnd_e", symbol="R")
    assert s._params["R"] == {"R1": None, "R2": None, "R3": None}
    s.remove("R2")
    s.remove("R1")
    assert s._params["R"] == "R3"
    with pytest.raises(ElementError, match="'R3'"):
        s.capacitor("i_R3", "c")  # a branch variable of R3 as an element name
    s.remove("R3")
    assert "R" not in s._params and "V_R3" not in s._names
    s.resistor("R", "a", "gnd_e")  # the name is free again
    c = s.copy()
    c.resistor("R9", "a", "gnd_e", symbol="R")
    assert s._params["R"] == "R" and c._params["R"] == {"R": None, "R9": None}
