"""The optional numba backend gives the numpy backend's numbers."""

import numpy as np
import pytest

import lineargraph as lg
from systems import chapter4, free_mass

import numba  # noqa: F401  (in the test extra; the backend is optional for users)


def test_numba_rhs_and_jacobian_equal_numpy():
    m = chapter4().state_model()
    g = lg.codegen.generate(m)
    a = g.bind(inputs=dict(m.input_values))
    b = g.bind(inputs=dict(m.input_values), backend="numba")
    rng = np.random.default_rng(1)
    for _ in range(5):
        x = rng.normal(size=4)
        np.testing.assert_allclose(b.rhs(0.3, x), a.rhs(0.3, x), rtol=1e-13, atol=0)
        np.testing.assert_allclose(b.jac(0.3, x), a.jac(0.3, x), rtol=1e-13, atol=0)


def test_numba_nonlinear_law_and_time_input():
    s = free_mass(F="2*sin(3*t)", m=0.5)
    s.nonlinear("d", "v", domain="translational", through="c*a*Abs(a)", values={"c": 0.7})
    m = s.state_model()
    g = lg.codegen.generate(m)
    a = g.bind(inputs=dict(m.input_values))
    b = g.bind(inputs=dict(m.input_values), backend="numba")
    for t, x in ((0.1, [0.4]), (1.3, [-2.0])):
        np.testing.assert_allclose(b.rhs(t, np.array(x)), a.rhs(t, np.array(x)), rtol=1e-13)
        np.testing.assert_allclose(b.jac(t, np.array(x)), a.jac(t, np.array(x)), rtol=1e-13)


def test_numba_simulation_equals_numpy_with_friction():
    s = chapter4()
    r1 = lg.simulate(s, 1.0)
    r2 = lg.simulate(s, 1.0, backend="numba")
    assert r1.n_events == r2.n_events
    np.testing.assert_allclose(r2.x[-1], r1.x[-1], rtol=1e-9, atol=1e-12)


def test_backend_errors_are_ours():
    s = chapter4()
    with pytest.raises(lg.SimulationError, match="unknown backend 'fortran'"):
        lg.simulate(s, 0.1, backend="fortran")
    with pytest.raises(lg.SimulationError, match="numba.*callables"):
        lg.simulate(s, 0.1, inputs={"Vs": lambda t: 5.0}, backend="numba")
