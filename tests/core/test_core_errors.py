"""Bad input raises the package's own errors, naming the element or node."""

import pytest

import lineargraph as lg
from systems import free_mass, rc


def test_loop_of_across_sources():
    s = lg.System()
    s.voltage_source("V1", "a"); s.voltage_source("V2", "a"); s.resistor("R", "a")
    with pytest.raises(lg.TreeError, match="across sources form a loop: V1, V2"):
        s.state_model()


def test_cut_set_of_through_sources():
    s = lg.System()
    s.current_source("I1", "a"); s.current_source("I2", "a", "b")
    s.resistor("R", "b"); s.capacitor("C", "b")
    with pytest.raises(lg.TreeError, match="through sources form a cut-set: I1, I2"):
        s.state_model()


def test_element_of_one_domain_joined_to_node_of_another():
    s = lg.System(); s.resistor("R", "a", "b")
    with pytest.raises(lg.TopologyError) as e:
        s.mass("m", "b")
    assert "'m'" in str(e.value) and "'b'" in str(e.value) and "electrical" in str(e.value)


def test_unknown_element_kind_with_suggestion():
    with pytest.raises(lg.ElementError, match="unknown element kind 'resistr'; did you mean 'resistor'"):
        lg.System().add("resistr", "R", "a", "b")


@pytest.mark.parametrize("value", [0, -1.0, float("nan"), float("inf")])
def test_non_positive_or_non_finite_parameter(value):
    with pytest.raises(lg.ParameterError, match="'R'"):
        lg.System().resistor("R", "a", "b", value)


def test_non_positive_value_via_set_values():
    s = rc()
    with pytest.raises(lg.ParameterError, match="'C'.*positive"):
        s.set_values(C=-2)
    with pytest.raises(lg.ParameterError, match="unknown parameter 'Rx'; did you mean 'R'"):
        s.set_values(Rx=1)


def test_missing_parameter_value_when_numbers_are_needed():
    m = rc().state_model()
    with pytest.raises(lg.ParameterError, match="R, C|C, R"):
        m.numeric_values()


def test_duplicate_element_name():
    s = rc()
    with pytest.raises(lg.ElementError, match="duplicate element name 'R'"):
        s.inductor("R", "b", "c")


def test_branch_name_clash_with_two_port_port():
    s = lg.System(); s.resistor("tf_1", "a", "b")
    with pytest.raises(lg.ElementError, match="'tf_1'"):
        s.transformer("tf", ("a", "b"), ("c", "d"))


def test_dangling_node_suggests_nearest_name():
    s = lg.System()
    s.voltage_source("Vs", "node1"); s.resistor("R", "node1", "node2")
    s.capacitor("C", "nodee2")
    with pytest.raises(lg.TopologyError) as e:
        s.state_model()
    msg = str(e.value)
    assert "'node2'" in msg and "'R'" in msg and "did you mean 'nodee2'" in msg


def test_two_port_joined_to_itself():
    with pytest.raises(lg.TopologyError, match="'tf'.*joined to itself"):
        lg.System().transformer("tf", ("a", "b"), ("b", "a"))


def test_one_port_joined_to_itself():
    with pytest.raises(lg.TopologyError, match="'R' joins node 'a' to itself"):
        lg.System().resistor("R", "a", "a")


def test_mass_must_connect_to_reference():
    with pytest.raises(lg.TopologyError, match="'m'.*reference"):
        lg.System().mass("m", "v1", "v2")


def test_unknown_keyword_rejected():
    with pytest.raises(lg.ArgumentError, match="unknown keyword argument.*resistance"):
        lg.System().resistor("R", "a", "b", resistance=3)


def test_bad_names():
    with pytest.raises(lg.ElementError, match="not valid"):
        lg.System().resistor("R 1", "a", "b")
    with pytest.raises(lg.ElementError, match="reserved"):
        lg.System().resistor("t", "a", "b")
    # the message says "starting with a letter": an underscore first is refused too
    # (found by the full property run)
    for name in ("__x", "_R", "1R"):
        with pytest.raises(lg.ElementError, match="starting with a letter"):
            lg.System().resistor(name, "a", "b")
    lg.System().resistor("R_1", "a", "b")  # underscores inside are fine


def test_domain_cannot_be_inferred():
    s = lg.System(); s.across_source("Vx", "p", "q"); s.across_source("Vy", "q", "p2")
    s.across_source("Vz", "p2", "p")
    with pytest.raises(lg.TopologyError, match="'V.'.*domain"):
        s.validate()


def test_singular_algebraic_loop_is_a_model_error():
    # two unit transformers in a loop: their currents are not determined
    s = lg.System()
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    s.transformer("T1", ("b", "gnd_e"), ("c", "gnd_e"), 1)
    s.transformer("T2", ("c", "gnd_e"), ("b", "gnd_e"), 1)
    s.capacitor("C", "c")
    with pytest.raises(lg.ModelError, match="singular"):
        s.state_model()


def test_outputs_with_unknown_names():
    with pytest.raises(lg.ModelError, match="unknown name.*V_X"):
        rc().state_model(outputs=["V_X"])


def test_nonlinear_model_has_no_A():
    s = free_mass()
    s.nonlinear("d", "v", domain="translational", through="c*a**3")
    with pytest.raises(lg.ModelError, match="nonlinear"):
        s.state_model().A


def test_all_errors_are_builtin_subclasses():
    assert issubclass(lg.TreeError, ValueError) and issubclass(lg.ModelError, RuntimeError)
    assert all(issubclass(e, lg.LineargraphError) for e in (
        lg.ElementError, lg.TopologyError, lg.TreeError, lg.ParameterError, lg.ParseError,
        lg.ModelError, lg.UnitError, lg.SimulationError, lg.AnalysisError))
