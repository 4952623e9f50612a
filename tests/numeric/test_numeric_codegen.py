"""Generated numpy functions of state models (lineargraph.numeric.codegen)."""

import inspect

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from systems import chapter3, chapter4, rc


def _num(M, values):
    return np.array(M.xreplace({sp.Symbol(k): v for k, v in values.items()}).evalf(), dtype=float)


def test_rhs_and_jacobian_equal_the_symbolic_matrices():
    s = chapter3()
    m = s.state_model()
    g = lg.codegen.generate(m)
    A, B = _num(m.A, s.values), _num(m.B, s.values)
    rng = np.random.default_rng(1)
    for _ in range(5):
        x, u = rng.normal(size=2), rng.normal(size=1) * 10
        np.testing.assert_allclose(g.rhs(0.0, x, u), A @ x + B @ u, rtol=1e-12)
        np.testing.assert_allclose(g.jac(0.0, x, u), A, rtol=1e-12)


def test_parameters_bound_by_name_and_overridable():
    s = chapter3()
    g = lg.codegen.generate(s.state_model())
    assert g.parameter_names == tuple(sorted(g.parameter_names))
    x, u = np.array([1.0, 0.0]), np.array([0.0])
    base = g.rhs(0.0, x, u)
    assert base[0] == pytest.approx(-s.values["R"] / s.values["L"])
    over = g.rhs(0.0, x, u, {"R": 2 * s.values["R"]})
    assert over[0] == pytest.approx(-2 * s.values["R"] / s.values["L"])
    # the vector form is the same
    p = g.parameter_vector({"R": 2 * s.values["R"]})
    np.testing.assert_allclose(g.rhs(0.0, x, u, p), over)


def test_bad_parameters_raise_naming_them():
    g = lg.codegen.generate(chapter3().state_model())
    with pytest.raises(lg.ParameterError, match="'Rx'"):
        g.rhs(0.0, [0, 0], [1.0], {"Rx": 1.0})
    with pytest.raises(lg.ParameterError, match="'L'.*not finite"):
        g.parameter_vector({"L": float("nan")})
    with pytest.raises(lg.ParameterError, match="C, R"):
        lg.codegen.generate(rc().state_model()).parameter_vector()


def test_bound_model_folds_values_and_matches_generic():
    s = chapter4()
    m = s.state_model()
    g = lg.codegen.generate(m)
    b = g.bind(inputs=dict(m.input_values))
    rng = np.random.default_rng(2)
    u = np.array([m.input_values[str(k)] for k in m.inputs], dtype=float)
    for _ in range(5):
        x = rng.normal(size=4)
        np.testing.assert_allclose(b.rhs(0.0, x), g.rhs(0.0, x, u), rtol=1e-12)
        np.testing.assert_allclose(b.jac(0.0, x), g.jac(0.0, x, u), rtol=1e-12)
    # time-varying and callable inputs
    b2 = g.bind(inputs={"Vs": sp.sin(lg.t), "Fc": lambda t: 2.0 * t, "Ps": 1e5})
    x = np.zeros(4)
    np.testing.assert_allclose(b2.rhs(0.3, x), g.rhs(0.3, x, [np.sin(0.3), 0.6, 1e5]), rtol=1e-12)


def test_cse_and_docstring_orderings():
    m = chapter4().state_model()
    g = lg.codegen.generate(m)
    src = inspect.getsource(g._rhs.raw)
    assert "x0 = " in src  # common subexpressions pulled out
    assert "x = [i_L, U_m_ac, F_K, U_m_ge]" in g._rhs.__doc__
    assert "u = [Vs, Fc, Ps]" in g._rhs.__doc__
    assert "p = [A, B1, B2, B3, J1, J2, K, Kt, L, R, Rf, m_ac, m_ge, n, rho]" in g._rhs.__doc__


def test_outputs_function():
    s = chapter3()
    m = s.state_model(outputs=["V_R*i_R"])
    g = lg.codegen.generate(m)
    assert g.outputs(0.0, [2.0, 0.0], [0.0])[0] == pytest.approx(4 * s.values["R"])


def test_a_linear_model_whose_rhs_is_a_bare_state_is_simulated():
    # a tracked position: x' = U_m is a bare symbol, whose value at x = 0 was a
    # Python int (xreplace of an atom), which crashed the affine fast path
    s = lg.System("pushed mass")
    s.force_source("F", "v"); s.mass("m", "v"); s.track("x", of="m")
    m = s.state_model()
    assert m.is_linear and sp.Symbol("U_m") in m.rhs
    r = lg.simulate(m, 2.0, inputs={"F": 1.5}, params={"m": 0.5}, rtol=1e-10, atol=1e-12,
                    t_eval=[0.5, 1.0, 2.0])
    t = np.array([0.5, 1.0, 2.0])
    # from rest: U = F t / m, x = F t^2 / (2 m)
    np.testing.assert_allclose(r.x, np.column_stack([1.5 * t / 0.5, 1.5 * t ** 2 / 1.0]),
                               rtol=1e-8)
