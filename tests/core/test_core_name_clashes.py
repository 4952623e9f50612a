"""Issue 12, item 1: every name a model uses has one owner and one role.

A parameter symbol that is also a branch variable, an input, another
element's name or a friction parameter would be merged with it by sympy
(a silently wrong model); the declaration that comes second is an
``ElementError`` naming both owners, whichever order they come in, and
also on ``set_values``, ``set_friction`` and on load.  One parameter
symbol shared by several elements stays allowed.
"""

import json

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core import system as system_module
from lineargraph.exceptions import ElementError, ParameterError, UnitError


def _source_rc():
    s = lg.System()
    s.voltage_source("Vs", "a", value=1.0)
    return s


def test_a_resistance_named_like_the_capacitor_voltage_is_refused():
    s = _source_rc()
    s.resistor("V_C", "a", "b", 2.0)
    with pytest.raises(ElementError, match=r"capacitor 'C': its across variable V_C is the "
                                           r"parameter symbol of resistor 'V_C'"):
        s.capacitor("C", "b", value=1.0)
    assert list(s.elements) == ["Vs", "V_C"]  # the refused element left nothing behind
    assert "b" in s.graph and s.graph.degree("b") == 1


def test_a_resistance_named_like_the_capacitor_voltage_is_refused_in_either_order():
    s = _source_rc()
    s.capacitor("C", "b", value=1.0)
    with pytest.raises(ElementError, match=r"resistor 'V_C': its parameter symbol V_C is the "
                                           r"across variable of capacitor 'C'"):
        s.resistor("V_C", "a", "b", 2.0)
    assert list(s.elements) == ["Vs", "C"] and "a" in s.graph
    with pytest.raises(ElementError, match=r"resistor 'R': its parameter symbol i_C is the "
                                           r"through variable of capacitor 'C'"):
        s.resistor("R", "a", "b", 2.0, symbol="i_C")


@pytest.mark.parametrize("first", ["source", "transformer"])
def test_a_ratio_named_like_an_input_is_refused(first):
    s = lg.System()
    declare = {
        "source": lambda: s.voltage_source("Kt", "c", value=1.0),
        "transformer": lambda: s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt"),
    }
    declare[first]()
    second = "transformer" if first == "source" else "source"
    with pytest.raises(ElementError) as err:
        declare[second]()
    msg = str(err.value)
    assert msg.startswith({"source": "transformer 'motor': its parameter symbol Kt is the input "
                                     "of across source 'Kt'",
                           "transformer": "across source 'Kt': its input Kt is the parameter "
                                          "symbol of transformer 'motor'"}[first])


def test_a_two_port_port_variable_is_a_name_of_its_own():
    s = lg.System()
    s.transformer("tf", ("a", "gnd_e"), ("w", "gnd_r"), "n")
    with pytest.raises(ElementError, match=r"resistor 'R': its parameter symbol Omega_tf_2 is "
                                           r"the across variable \(port tf_2\) of transformer 'tf'"):
        s.resistor("R", "a", "b", symbol="Omega_tf_2")
    with pytest.raises(ElementError, match=r"gyrator 'gy': its parameter symbol i_tf_1 is the "
                                           r"through variable \(port tf_1\) of transformer 'tf'"):
        s.gyrator("gy", ("a", "gnd_e"), ("b", "gnd_e"), "i_tf_1")


def test_law_symbols_and_source_values_take_part():
    s = _source_rc()
    s.capacitor("C", "a", value=1.0)
    with pytest.raises(ElementError, match=r"nonlinear 'd': its parameter symbol Vs is the "
                                           r"input of across source 'Vs'"):
        s.nonlinear("d", "a", domain="electrical", through="Vs*a**3")
    with pytest.raises(ElementError, match=r"current source 'Is'|through source 'Is'"):
        s.current_source("Is", "a", value="V_C*sin(t)")
    # the law's own variable a is no parameter: an element named a is no clash
    s.nonlinear("d", "a", domain="electrical", through="k*a**3", values={"k": 1.0})
    s.resistor("a", "a", "gnd_e", 1.0)
    assert {"k", "a", "C"} <= s.parameter_names()


def test_an_element_name_is_not_another_elements_parameter():
    s = lg.System()
    s.resistor("R", "a", "b", symbol="Rx")
    with pytest.raises(ElementError, match=r"capacitor 'C': its parameter symbol R is the name "
                                           r"of resistor 'R'"):
        s.capacitor("C", "b", symbol="R")
    s.capacitor("C", "b", symbol="Cx")
    with pytest.raises(ElementError, match=r"inductor 'Cx': its name Cx is the parameter symbol "
                                           r"of capacitor 'C'"):
        s.inductor("Cx", "a", "gnd_e", symbol="Lx")


def test_friction_parameters_are_names_of_the_friction_element():
    s = lg.System()
    s.mass("m", "v", value=1.0)
    s.friction("Ffr", "v", value=1.0, Bv=0.1)
    with pytest.raises(ElementError, match=r"damper 'Ffr_viscous': its parameter symbol "
                                           r"Ffr_viscous is the friction parameter of friction "
                                           r"'Ffr'"):
        s.damper("Ffr_viscous", "v", value=1.0)
    s2 = lg.System()
    s2.mass("m", "v", value=1.0)
    s2.damper("F_vs", "v", value=1.0)
    s2.through_source("F", "v", "gnd_t", 1.0)
    with pytest.raises(ElementError, match=r"friction 'F': its friction parameter F_vs is the "
                                           r"parameter symbol of damper 'F_vs'"):
        s2.set_friction("F", vs=0.1)
    assert s2.elements["F"].kind.name == "through_source"


def test_a_new_source_signal_is_checked_and_leaves_the_system_unchanged():
    s = _source_rc()
    s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
    s.current_source("Is", "b", value=0.0)
    with pytest.raises(ElementError, match=r"across source 'Vs': its parameter symbol V_C is "
                                           r"the across variable of capacitor 'C'"):
        s.set_values(Vs="V_C*sin(t)")
    assert float(s.elements["Vs"].value) == 1.0
    s.set_values(Vs="A0*sin(w*t)", Is="A0*cos(w*t)")  # one amplitude shared by two sources
    assert s.parameter_names() == {"R", "C", "A0", "w"}
    with pytest.raises(ElementError, match=r"resistor 'w': its name w is the parameter symbol of"):
        s.resistor("w", "b", "gnd_e", symbol="w2")  # the name w is a parameter of Vs and Is
    s.set_values(Vs="2*sin(t)", Is="3*sin(t)")  # the old signals' names are released
    assert s.parameter_names() == {"R", "C"}
    s.resistor("w", "b", "gnd_e", symbol="w2")


def test_a_shared_parameter_symbol_stays_allowed_and_reaches_every_element():
    s = _source_rc()
    s.resistor("R1", "a", "b", symbol="R")
    s.capacitor("C", "b")
    s.resistor("R2", "b", "gnd_e", symbol="R")
    s.resistor("R", "a", "gnd_e")  # its own parameter is R: the name may be the shared symbol
    s.set_values(R=2.0, C=0.5)
    m = s.state_model()
    assert m.parameters == (sp.Symbol("C"), sp.Symbol("R")) or \
        set(m.rhs[0].free_symbols) - {sp.Symbol("V_C"), sp.Symbol("Vs")} == {sp.Symbol("C"),
                                                                             sp.Symbol("R")}
    # dV_C/dt = (Vs - V_C)/(R C) - V_C/(R C): both resistors are R = 2, C = 0.5
    rhs = m.rhs[0].subs({"R": 2.0, "C": 0.5, "Vs": 1.0, "V_C": 0.0})
    assert float(rhs) == pytest.approx(1.0)


def test_removing_an_element_releases_its_names():
    s = _source_rc()
    s.capacitor("C", "b", value=1.0)
    s.remove("C")
    s.resistor("V_C", "a", "b", 2.0)
    with pytest.raises(ElementError, match=r"capacitor 'C'"):
        s.capacitor("C", "b", value=1.0)


def test_a_copy_has_its_own_name_index():
    s = _source_rc()
    s.capacitor("C", "b", value=1.0)
    c = s.copy()
    with pytest.raises(ElementError, match=r"resistor 'V_C'.*capacitor 'C'"):
        c.resistor("V_C", "a", "b", 2.0)
    c.remove("C")
    c.resistor("V_C", "a", "b", 2.0)
    with pytest.raises(ElementError, match=r"resistor 'V_C'.*capacitor 'C'"):
        s.resistor("V_C", "a", "b", 2.0)


def test_a_branch_of_unknown_domain_claims_every_variable_name_it_may_get():
    s = lg.System()
    s.across_source("u", "x", "y")
    with pytest.raises(ElementError, match=r"resistor 'R': its parameter symbol P_u is the "
                                           r"branch variable name of across source 'u'"):
        s.resistor("R", "a", "b", symbol="P_u")


def test_a_saved_system_with_a_clash_is_refused_by_the_same_check():
    s = _source_rc()
    s.resistor("R", "a", "b", 2.0); s.capacitor("C", "b", value=1.0)
    d = s.to_dict()
    next(e for e in d["links"] if e["element"] == "R")["param"] = "V_C"
    d["graph"]["values"] = {"V_C": 2.0, "C": 1.0}
    with pytest.raises(ElementError, match=r"saved system, element 'C' \(field 'element'\): capacitor 'C': its across variable "
                                           r"V_C is the parameter symbol of resistor 'R'"):
        lg.System.from_json(json.dumps(d))
    loaded = lg.System.from_json(s.to_json())
    with pytest.raises(ElementError, match=r"resistor 'V_C'.*capacitor 'C'"):
        loaded.resistor("V_C", "a", "b", 2.0)  # the loaded system has the index too


def test_the_check_is_constant_per_declaration_however_many_share_a_parameter(monkeypatch):
    calls = []
    real = system_module._shareable
    monkeypatch.setattr(system_module, "_shareable",
                        lambda *a: calls.append(1) or real(*a))

    def build(n):
        calls.clear()
        s = lg.System()
        s.voltage_source("Vs", "n0", value=1.0)
        for k in range(1, n + 1):
            s.resistor(f"R{k}", f"n{k - 1}", f"n{k}", symbol="R")
            s.capacitor(f"C{k}", f"n{k}", symbol="C")
        s.set_values(R=1.0, C=1.0)
        lg.System.from_json(s.to_json()).copy()
        return len(calls)

    small, large = build(50), build(500)
    assert large <= 10 * small + 50  # linear, not quadratic, in the number of elements


def test_a_law_uses_only_its_own_variable_and_a_refused_value_keeps_nothing():
    s = lg.System()
    s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    with pytest.raises(ElementError, match=r"element 'd': a through= law is a function of a; "
                                           r"f is the through variable it gives"):
        s.nonlinear("d", "v", domain="translational", through="c*a + f")
    with pytest.raises(ElementError, match=r"element 'd': an?.*across= law is a function of f; "
                                           r"a is the across variable"):
        s.nonlinear("d", "v", domain="translational", across="c*f + a")
    s.nonlinear("d", "v", domain="translational", through="c*a**3", values={"c": 2.0})
    assert s.state_model().values["c"] == 2.0
    with pytest.raises(lg.ParameterError, match=r"element 'd2': parameter k must not be zero"):
        s.nonlinear("d2", "v", domain="translational", through="k*a + c*a**3",
                    values={"c": 5.0, "k": 0})
    assert "d2" not in s.elements and s.values["c"] == 2.0  # nothing of it was kept



def test_a_shared_parameter_has_one_value():
    s = _source_rc()
    s.resistor("R1", "a", "b", symbol="R", value=1.0)
    # before: the second declaration silently made both resistors 2 ohm
    with pytest.raises(ParameterError, match=r"element 'R2': parameter R is shared with 'R1', "
                                             r"whose value is 1, not 2"):
        s.resistor("R2", "b", "gnd_e", symbol="R", value=2.0)
    assert "R2" not in s.elements and s.values["R"] == 1.0  # the system as it was
    s.resistor("R2", "b", "gnd_e", symbol="R", value=1.0)  # the same value: one parameter
    s.resistor("R3", "b", "gnd_e", symbol="R")  # no value: the shared one
    s.set_values(R=3.0)  # changes it for every element
    assert s.values["R"] == 3.0
    s.capacitor("C", "b", value=1.0)
    m = s.state_model()
    # dV_C/dt = (Vs - V_C)/(R C) - 2 V_C/(R C) with R = 3, C = 1
    rhs = m.rhs[0].subs({"R": 3.0, "C": 1.0, "Vs": 4.0, "V_C": 1.0})
    assert float(rhs) == pytest.approx((4.0 - 1.0) / 3.0 - 2 * 1.0 / 3.0)


def test_a_shared_parameter_has_one_dimension():
    s = _source_rc()
    s.resistor("R", "a", "b", symbol="C")
    # before: accepted, and the model divided by C**2 (ohm and farad in one symbol)
    with pytest.raises(UnitError, match=r"element 'C': its parameter C must be F .* but C is "
                                        r"also the parameter of 'R', where it must be ohm"):
        s.capacitor("C", "b")
    assert "C" not in s.elements
    s.force_source("F", "v")
    s.damper("b1", "v", symbol="B")
    with pytest.raises(UnitError, match=r"element 'b2': its parameter B must be N\*m\*s/rad"):
        s.torque_source("T", "w"); s.rot_damper("b2", "w", symbol="B")
    s.damper("b2", "v", symbol="B")  # two translational dampers share B
    g = lg.System()
    g.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    g.transformer("gear2", ("w2", "gnd_r"), ("w3", "gnd_r"), "n")  # two ratios share n
    with pytest.raises(UnitError, match=r"element 'rack': its parameter n must be m, but n is "
                                        r"also the parameter of 'gear', where it must be 1"):
        g.transformer("rack", ("v", "gnd_t"), ("w3", "gnd_r"), "n")
    assert sorted(g.elements) == ["gear", "gear2"]


def test_an_included_copy_shares_a_parameter_only_with_its_value():
    s = lg.System()
    motor = lg.components.dc_motor
    s.include(motor(R=1.2, L=0.05, Kt=0.08, J=2e-3, B=1e-3), prefix="m1",
              rename={"Kt": "Kt"}, connect={"shaft": "w1"})
    # before: accepted, and the first motor's Kt became 0.09 too
    with pytest.raises(ParameterError, match=r"prefix 'm2': parameter Kt is shared with element "
                                             r"'m1_motor', whose value is 0.08, not 0.09"):
        s.include(motor(R=1.2, L=0.05, Kt=0.09, J=2e-3, B=1e-3), prefix="m2",
                  rename={"Kt": "Kt"}, connect={"shaft": "w2"})
    assert sorted(s.elements) == ["m1_B", "m1_J", "m1_L", "m1_R", "m1_motor"]
    s.include(motor(R=1.2, L=0.05, Kt=0.09, J=2e-3, B=1e-3), prefix="m2",
              rename={"Kt": "Kt"}, connect={"shaft": "w2"}, values={"Kt": 0.08})
    assert s.values["Kt"] == 0.08
    assert {"m1_motor", "m2_motor"} <= set(s.elements)


def test_a_modulus_that_is_an_input_takes_no_parameter_value():
    s = _source_rc()
    s.resistor("R", "a", "gnd_e", value=1.0)
    # before: accepted, and values said Vs = 5 while the source's signal stayed 1
    with pytest.raises(ParameterError, match=r"element 'T': value= would give Vs a parameter "
                                             r"value, but Vs is the input of source 'Vs'"):
        s.transformer("T", ("b", "gnd_t"), ("w", "gnd_r"), "Vs", modulated=True, value=5.0)
    assert sorted(s.elements) == ["R", "Vs"] and "Vs" not in s.values
    assert float(s.elements["Vs"].value) == 1.0
