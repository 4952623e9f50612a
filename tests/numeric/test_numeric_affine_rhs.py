"""A linear mode's right-hand side as ``A @ x + b(t)`` (issue 14): the same
numbers as the generated arithmetic, used only where the model is linear."""

import numpy as np
import sympy as sp

import lineargraph as lg
from lineargraph.core.generators import rlc_ladder
from lineargraph.numeric.codegen import AFFINE_FROM, SPARSE_FROM, affine_rhs, generate


def _check_against_generic(model, inputs, times):
    gen = generate(model)
    b = gen.bind(inputs=inputs)
    rng = np.random.default_rng(1)
    for t in times:
        x = rng.normal(size=len(model.states))
        u = [float(sp.sympify(inputs[str(u)]).subs(lg.t, t)) for u in model.inputs]
        ref = gen.rhs(t, x, u)
        got = b.rhs(t, x)
        assert np.allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    return b


def test_a_linear_mode_with_constant_inputs_is_a_matrix_product():
    m = lg.load_model("eversion_robot").state_model()
    b = _check_against_generic(m, dict(m.input_values), [0.0, 0.3])
    assert b.affine
    assert np.array_equal(b.jac_matrix, np.array(m.A.subs(m.values), dtype=float))


def test_inputs_in_time_small_model_keeps_the_generated_form():
    m = lg.load_model("eversion_robot").state_model()
    b = _check_against_generic(m, {**dict(m.input_values), "Vs": 5 * sp.sin(100 * lg.t)}, [0.0, 0.01, 0.02])
    assert not b.affine and len(m.states) < AFFINE_FROM


def test_a_large_linear_mode_with_inputs_in_time():
    m = rlc_ladder(AFFINE_FROM // 2).state_model()
    assert len(m.states) >= AFFINE_FROM
    b = _check_against_generic(m, {"Vs": sp.sin(3 * lg.t) + 2}, [0.0, 0.4, 1.1])
    assert b.affine
    assert np.array_equal(b.jac(0.0, np.zeros(len(m.states))), b.jac_matrix)


def test_a_large_sparse_matrix_is_multiplied_sparse_with_the_same_numbers():
    rng = np.random.default_rng(2)
    n = SPARSE_FROM + 50
    A = np.zeros((n, n))
    idx = rng.integers(0, n, size=(3 * n, 2))
    A[idx[:, 0], idx[:, 1]] = rng.normal(size=3 * n)
    b = [sp.Integer(0)] * n
    b[7] = sp.cos(lg.t)
    f = affine_rhs(A, b)
    x = rng.normal(size=n)
    ref = A @ x
    ref[7] += np.cos(0.3)
    assert np.allclose(f(0.3, x), ref, rtol=1e-13, atol=1e-13)


def test_nonlinear_and_piecewise_models_are_not_matrix_products():
    s = lg.System("diode"); s.voltage_source("Vs", "a", value=1.0)
    s.nonlinear("D", "a", "b", domain="electrical", through="1e-3*(exp(a/0.5) - 1)")
    s.capacitor("C", "b", value=1e-3)
    m = s.state_model()
    assert not _check_against_generic(m, {"Vs": 1.0}, [0.0]).affine
    # a quadratic (orifice-like) resistance: its Jacobian is |a|, not constant
    s = lg.System("orifice"); s.pressure_source("Ps", "p", value=1.0)
    s.nonlinear("Ro", "p", "q", domain="fluid", through="2*a*Abs(a)")
    s.fluid_capacitance("Ct", "q", value=1.0)
    assert not _check_against_generic(s.state_model(), {"Ps": 1.0}, [0.0]).affine
