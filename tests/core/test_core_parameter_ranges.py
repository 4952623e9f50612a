"""Issue 12 item 4: every value that reaches a model (set_values, params= of
simulate and of every analysis and study function, --param) goes through the
range check of set_values, and a value that makes the model singular is a
ParameterError naming the parameter and its element."""

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.cli import main
from lineargraph.core.parameters import check_not_singular, checked_range, resolve_parameters
from lineargraph.exceptions import ParameterError

from tests import systems


def _rc():
    return systems.rc(Vs=1.0, R=2.0, C=0.5)


def _model():
    return _rc().state_model(outputs=["V_C"])


def _difference():
    """A transformer of ratio N1 - N2 (singular when N1 = N2) driving an RC."""
    s = lg.System("diff")
    s.voltage_source("Vs", "a", value=1.0)
    s.transformer("T", ("a", "gnd_e"), ("b", "gnd_e"), "N1-N2")
    s.set_values(N1=3.0, N2=1.0)
    s.resistor("R", "b", "c", 1.0)
    s.capacitor("C", "c", value=1.0)
    return s


# every place a caller's params= reaches the numbers of a model
SITES = {
    "simulate(system)": lambda p: lg.simulate(_rc(), 1.0, params=p),
    "simulate(model)": lambda p: lg.simulate(_model(), 1.0, params=p),
    "numeric_values": lambda p: _model().numeric_values(p),
    "numeric_state_space": lambda p: lg.numeric_state_space(_rc(), params=p),
    "parameter_values": lambda p: lg.analysis.parameter_values(_model(), p),
    "LTI.from_model": lambda p: lg.numeric.LTI.from_model(_model(), p),
    "lti": lambda p: lg.analysis.lti(_model(), p),
    "eigenvalues": lambda p: lg.analysis.eigenvalues(_model(), p),
    "transfer_function": lambda p: lg.analysis.transfer_function(_model(), "Vs", "V_C", params=p),
    "step_response": lambda p: lg.analysis.step_response(_model(), params=p),
    "frequency_response": lambda p: lg.analysis.frequency_response(_model(), [1.0], params=p),
    "to_scipy": lambda p: lg.analysis.to_scipy(_model(), params=p),
    "codegen.generate": lambda p: lg.codegen.generate(_model(), p),
    "parameter_vector": lambda p: lg.codegen.generate(_model()).parameter_vector(p),
    "evaluate": lambda p: lg.studies.evaluate(_model(), {"R": [1.0]}, params=p),
    "sensitivities": lambda p: lg.studies.sensitivities(_model(), ["R"], [0.0, 1.0], params=p),
    "operating_point": lambda p: lg.analysis.operating_point(_model(), params=p),
    "linearize": lambda p: lg.analysis.linearize(_model(), params=p),
    "steady_state_gain": lambda p: lg.analysis.steady_state_gain(_model(), params=p),
    "controllability": lambda p: lg.analysis.controllability(_model(), params=p),
}


@pytest.mark.parametrize("value, why", [(-1.0, "must be positive, got -1.0"),
                                        (0.0, "must be positive, got 0.0")])
@pytest.mark.parametrize("site", sorted(SITES))
def test_every_params_site_checks_the_range_set_values_checks(site, value, why):
    with pytest.raises(ParameterError) as set_values_error:
        _rc().set_values(C=value)
    with pytest.raises(ParameterError) as e:
        SITES[site]({"C": value})
    assert type(e.value) is ParameterError
    assert str(e.value) == str(set_values_error.value) == f"element 'C': parameter C {why}"


def test_a_range_check_names_a_ratio_and_its_two_port():
    s = _difference()
    with pytest.raises(ParameterError, match=r"^element 'T': parameter N1 must not be zero$"):
        lg.simulate(s, 1.0, params={"N1": 0.0})
    assert s.parameter_rules()["N1"] == ("T", "nonzero")
    assert s.parameter_rules()["R"] == ("R", "positive")
    assert s.state_model().rules == s.parameter_rules()


def test_a_legit_override_gives_the_model_declared_directly():
    r = lg.simulate(_rc(), 1.0, params={"R": 4.0}, t_eval=[1.0])
    direct = lg.simulate(systems.rc(Vs=1.0, R=4.0, C=0.5), 1.0, t_eval=[1.0])
    assert r.x[-1, 0] == pytest.approx(1 - np.exp(-1.0 / 2.0), rel=1e-5)
    assert r.x[-1, 0] == pytest.approx(direct.x[-1, 0], rel=1e-9)


SINGULAR = {
    "simulate": lambda p: lg.simulate(_difference(), 1.0, params=p),
    "LTI.from_model": lambda p: lg.numeric.LTI.from_model(_difference().state_model(), p),
    "numeric_state_space": lambda p: lg.numeric_state_space(_difference(), params=p),
    "lti": lambda p: lg.analysis.lti(_difference().state_model(), p),
    "evaluate params": lambda p: lg.studies.evaluate(_difference().state_model(), {"R": [1.0]},
                                                     params=p),
    "evaluate samples": lambda p: lg.studies.evaluate(_difference().state_model(),
                                                      {"N2": [1.0, p["N2"]]}),
}


@pytest.mark.parametrize("site", sorted(SINGULAR))
def test_a_value_that_makes_the_model_singular_names_the_parameters(site):
    # N1 = N2 is in range for each of them (nonzero), but the ratio N1 - N2 is zero
    with pytest.raises(ParameterError) as e:
        SINGULAR[site]({"N2": 3.0})
    assert type(e.value) is ParameterError
    msg = str(e.value)
    assert "N1 = 3.0 (element 'T')" in msg and "N2 = 3.0 (element 'T')" in msg
    assert "singular" in msg


def test_a_law_constant_that_makes_the_model_singular_is_named_alone():
    s = lg.System("law")
    s.voltage_source("Vs", "a", value=1.0)
    s.nonlinear("Rn", "a", "b", domain="electrical", through="a/(c1-1)", values={"c1": 2.0})
    s.capacitor("C", "b", value=1.0)
    with pytest.raises(ParameterError, match=r"parameter c1 = 1\.0 \(element 'Rn'\) makes the "
                                             r"model singular"):
        lg.simulate(s, 1.0, params={"c1": 1.0})
    r = lg.simulate(s, 1.0, params={"c1": 3.0}, t_eval=[1.0])
    # dV/dt = (1 - V)/(C (c1 - 1)) = (1 - V)/2
    assert r.x[-1, 0] == pytest.approx(1 - np.exp(-0.5), rel=1e-5)


def test_check_not_singular_and_checked_range_directly():
    import sympy as sp
    R, x = sp.symbols("R x")
    assert check_not_singular([x / R], {R: 2.0}) is None
    with pytest.raises(ParameterError, match=r"^m: parameter R = 0\.0 makes the model singular"):
        check_not_singular([x / R], {"R": 0.0}, where="m")
    assert checked_range("k", -2.0, "K", "nonzero") == -2.0
    with pytest.raises(ParameterError, match=r"^parameter k must not be zero$"):
        checked_range("k", 0.0)
    with pytest.raises(ParameterError, match=r"^parameter 'R': value is not a finite number "
                                             r"\(too large for a float\)$"):
        resolve_parameters(["R"], {}, {"R": 10**400})


@pytest.mark.parametrize("value, why", [("0", "must be positive, got 0.0"),
                                        ("-1", "must be positive, got -1.0"),
                                        ("inf", "value of R is not finite (inf)"),
                                        ("1e400", "value of R is not finite (inf)")])
def test_cli_param_is_checked_in_one_line(tmp_path, capsys, value, why):
    f = tmp_path / "rc.json"
    lg.save(_rc(), str(f))
    assert main(["simulate", str(f), "--t-end", "0.1", "--param", f"R={value}"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "'R'" in lines[0], lines
    assert why in lines[0]
