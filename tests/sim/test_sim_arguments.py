"""The numeric arguments of :func:`lineargraph.simulate` are checked
(issue 12, item 14): a time, a tolerance or an initial state that is not
a finite real number raises :class:`SimulationError` naming the argument,
never a foreign error and never a silently cut or ignored value."""

import re
import warnings

import numpy as np
import pytest

import lineargraph as lg
import systems
from lineargraph.exceptions import SimulationError


@pytest.fixture
def rc():
    return systems.rc(Vs=1.0, R=1.0, C=1.0)


def _refused(s, name, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning: the value is refused, not cut
        with pytest.raises(SimulationError) as e:
            lg.simulate(s, 2.0, **kw)
    assert type(e.value) is SimulationError
    assert re.match(re.escape(name), str(e.value)), str(e.value)
    return str(e.value)


@pytest.mark.parametrize("t_eval", [[np.nan], [0.5, np.nan], [np.inf], [0.0, -np.inf]])
def test_t_eval_non_finite_refused(rc, t_eval):
    assert "non-finite" in _refused(rc, "t_eval", t_eval=t_eval)


@pytest.mark.parametrize("t_eval", [[1 + 1j], np.array([0.5, 1 + 1j]), ["a"], [None], "1"])
def test_t_eval_not_real_refused(rc, t_eval):
    assert "real numbers" in _refused(rc, "t_eval", t_eval=t_eval)


@pytest.mark.parametrize("x0", [np.complex128(1 + 1j), np.array([1 + 1j]), [1j], ["1"], "1",
                                [True], [None]])
def test_x0_not_real_refused(rc, x0):
    assert "real numbers" in _refused(rc, "x0", x0=x0)


@pytest.mark.parametrize("v", [np.complex128(1 + 0j), 2j, "abc", None, [1.0, 2.0]])
def test_x0_by_name_not_real_refused(rc, v):
    assert "real number" in _refused(rc, "x0['V_C']", x0={"V_C": v})


@pytest.mark.parametrize("name", ["rtol", "atol", "max_step", "first_step", "max_wall_time"])
@pytest.mark.parametrize("v", [np.nan, np.inf, -1.0, 0.0, np.complex128(1e-3), 1e-3j, "1e-3",
                               np.array([1e-3]), True])
def test_tolerances_and_steps_refused(rc, name, v):
    assert "positive finite number" in _refused(rc, name, **{name: v})


@pytest.mark.parametrize("v", [np.nan, np.inf, np.complex128(2.0), "2", np.array([2.0]), -1.0])
def test_t_end_refused(rc, v):
    with pytest.raises(SimulationError, match=r"^t_end must be a positive finite number"):
        lg.simulate(rc, v)


def test_good_numeric_arguments_still_accepted(rc):
    r = lg.simulate(rc, np.float32(2.0), x0=np.array([np.float64(0.5)]),
                    t_eval=np.array([0.0, 1, 2]), rtol=np.float64(1e-8), atol=1e-10,
                    max_step=np.int64(1), first_step=1e-3)
    assert list(r.t) == [0.0, 1.0, 2.0]
    assert abs(r["V_C"][-1] - (1 - 0.5 * np.exp(-2.0))) < 1e-6
    r = lg.simulate(rc, 1.0, x0={"V_C": np.float64(0.25)}, t_eval=[1.0])
    assert abs(r["V_C"][0] - (1 - 0.75 * np.exp(-1.0))) < 1e-6


@pytest.mark.parametrize("name", ["w", "I", "N", "nan"])
def test_a_parameter_only_a_source_expression_uses_is_set_and_overridden(name):
    # V' = A sin(t) - V, V(0) = 0 (R = C = 1): V(1) = A/2 (sin 1 - cos 1 + e^-1)
    s = lg.System()
    s.voltage_source("Vs", "a", value=f"{name}*sin(t)")
    s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
    with pytest.raises(lg.ParameterError, match=rf"input 'Vs': no value for parameter\(s\) "
                                                rf"{name} of its expression"):
        lg.simulate(s, 1.0)
    s.set_values(**{name: 2.0})

    def exact(a):
        return a / 2 * (np.sin(1) - np.cos(1) + np.exp(-1))

    r = lg.simulate(s, 1.0, t_eval=[1.0], rtol=1e-10, atol=1e-12)
    assert r["V_C"][-1] == pytest.approx(exact(2.0), rel=1e-7)
    r = lg.simulate(s, 1.0, params={name: 3.0}, t_eval=[1.0], rtol=1e-10, atol=1e-12)
    assert r["V_C"][-1] == pytest.approx(exact(3.0), rel=1e-7)
    with pytest.raises(lg.ParameterError, match=f"parameter {name} must not be zero"):
        lg.simulate(s, 1.0, params={name: 0.0})
