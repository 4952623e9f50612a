"""The numeric fast path (lineargraph.numeric.fastpath) against the symbolic path."""

import os
import random

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.generators import msd_chain, rlc_ladder
from lineargraph.numeric import LTI, numeric_state_space
from helpers import model_files
from systems import gear_two_inertias, rc

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = model_files()


def symbolic_numbers(system, outputs=None):
    """A, B, C, D of the symbolic model at the system's values (as floats)."""
    m = system.state_model(outputs=outputs)
    # exact rational arithmetic: the reference must not lose digits itself
    vals = {sp.Symbol(k): sp.Rational(v) for k, v in system.values.items()
            if isinstance(v, float)}
    mats = []
    for M in (m.A, m.B, m.C, m.D):
        mats.append(np.array(M.xreplace(vals).applyfunc(lambda e: sp.Float(e, 30)),
                             dtype=float).reshape(M.shape))
    return m, mats


def assert_same(system, outputs=None):
    m, (A, B, C, D) = symbolic_numbers(system, outputs)
    ss = numeric_state_space(system, outputs=outputs, sparse=False)
    assert ss.states == tuple(x.name for x in m.states)
    assert ss.inputs == tuple(u.name for u in m.inputs)
    for name, X, Y in (("A", A, ss.A), ("B", B, ss.B), ("C", C, ss.C), ("D", D, ss.D)):
        assert X.shape == Y.shape, name
        scale = max(np.abs(X).max(initial=0.0), 1e-300)
        np.testing.assert_allclose(Y, X, rtol=1e-12, atol=1e-12 * scale, err_msg=name)
    return ss


def _outputs(system, k=4):
    m = system.state_model()
    return [str(s) for s in list(m.observed)[:k]]


@pytest.mark.parametrize("path", MODELS, ids=[os.path.basename(p) for p in MODELS])
def test_every_model(path):
    system = lg.load_model(path)  # the file's build(): the plain system (friction only marked)
    if not system.state_model().is_linear:
        with pytest.raises(lg.ModelError):
            numeric_state_space(system)
        return
    assert_same(system, outputs=_outputs(system))


@pytest.mark.parametrize("seed", range(4))
def test_random_ladders(seed):
    rng = random.Random(seed)
    n = rng.randint(1, 12)
    make = rng.choice([rlc_ladder, msd_chain])
    s = make(n, seed=seed)
    assert_same(s, outputs=_outputs(s, 6))


def gear(values=True):
    s = gear_two_inertias(name="gear")
    s.set_values(J1=0.3, B1=0.2, n=3.0, J2=1.5, B2=0.7)
    return s


def test_dependent_storage_through_a_gear():
    ss = assert_same(gear(), outputs=["Omega_J1", "T_J1", "T_B2"])
    assert ss.states == ("Omega_J2",)


def test_dependent_capacitors_and_inductors():
    s = lg.System("parallel C, series L")
    s.voltage_source("Vs", "a", value=1.0); s.resistor("R", "a", "b", 2.0)
    s.capacitor("C1", "b", value=1.0); s.capacitor("C2", "b", value=3.0)
    s.inductor("L1", "b", "c", 0.5); s.inductor("L2", "c", "d", 0.25); s.resistor("R2", "d", value=1.0)
    ss = assert_same(s, outputs=["i_C2", "V_L2"])
    assert len(ss.states) == 2


def test_gyrator_and_algebraic_loop():
    s = lg.System("bridge + gyrator")
    s.voltage_source("Vs", "a", value=1.0)
    for name, n1, n2, v in [("R1", "a", "b", 1.0), ("R2", "b", "gnd_e", 2.0), ("R3", "a", "c", 3.0),
                            ("R4", "c", "gnd_e", 4.0), ("R5", "b", "c", 5.0)]:
        s.resistor(name, n1, n2, v)
    s.capacitor("C", "b", "c", 0.1)
    s.gyrator("gy", ("c", "gnd_e"), ("m", "gnd_t"), "G", value=0.5)
    s.mass("m1", "m", value=2.0); s.damper("b1", "m", value=0.3)
    assert_same(s, outputs=["V_R5", "i_R1", "U_m1", "Vs"])


def test_chapter3_motor_gear_rack():
    s = lg.load_model(os.path.join(ROOT, "models", "dc_motor_rack_pinion.py"))
    ss = assert_same(s, outputs=["U_m", "i_R"])
    assert ss.order == 2


def test_sparse_and_dense_agree():
    s = rlc_ladder(30)
    a, b = numeric_state_space(s, sparse=True), numeric_state_space(s, sparse=False)
    assert a.is_sparse and not b.is_sparse
    np.testing.assert_array_equal(a.A.toarray(), b.A)
    assert isinstance(a.dense(), LTI) and not a.dense().is_sparse
    assert numeric_state_space(rlc_ladder(150)).is_sparse


def test_values_override():
    s = rlc_ladder(1, values="unit")
    ss = numeric_state_space(s, params={"L1": 2.0})
    assert ss.A[0, 0] == -0.5 and ss.values["L1"] == 2.0


def test_errors_name_the_culprit():
    s = rc(Vs=1.0, R=1.0, C=1.0, name="nl")
    s.nonlinear("diode", "b", domain="electrical", through=sp.Symbol("a") ** 3)
    with pytest.raises(lg.ModelError, match="diode"):
        numeric_state_space(s)
    with pytest.raises(lg.ParameterError, match="R7"):
        numeric_state_space(rlc_ladder(2), params={"R7": 1.0})
    with pytest.raises(lg.ParameterError, match="L2"):
        numeric_state_space(rlc_ladder(2, values=None).__class__ and _missing_L2())
    with pytest.raises(lg.ModelError, match="V_nope"):
        numeric_state_space(rlc_ladder(2), outputs=["V_nope"])
    with pytest.raises(TypeError):
        numeric_state_space(rlc_ladder(2), bogus=1)


def _missing_L2():
    s = rlc_ladder(2, values=None)
    s.set_values({p: 1.0 for p in s.parameter_names() if p != "L2"}, Vs=1.0)
    return s


def test_input_derivative_only_where_needed():
    # C1 across the source is dependent storage whose current needs dVs/dt:
    # the states do not, the source current does
    s = lg.System("C across a source")
    s.voltage_source("Vs", "a", value=1.0); s.capacitor("C1", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0); s.capacitor("C2", "b", value=1.0)
    assert_same(s, outputs=["V_R"])
    with pytest.raises(lg.ModelError, match="derivative"):
        numeric_state_space(s, outputs=["i_C1"])


def test_constant_inputs_have_no_derivative():
    # two bodies held together by an across source of value 0 (a stuck friction
    # element): m2 is dependent storage driven by it; with the source constant the
    # numbers are those of the symbolic model with constant_inputs
    s = lg.System("held")
    s.force_source("F", "v", value=2.0); s.mass("m", "v", value=1.0); s.spring("k", "v", value=8.0)
    s.mass("m2", "w", value=0.5); s.damper("b", "w", value=0.3)
    s.across_source("H", "v", "w", 0.0, domain="translational")
    with pytest.raises(lg.ModelError, match="derivative"):
        numeric_state_space(s, outputs=["F_H"])
    ss = numeric_state_space(s, outputs=["F_H", "U_m2"], sparse=False, constant_inputs=["H"])
    m = lg.core.reduction.state_model(s, outputs=["F_H", "U_m2"], constant_inputs=["H"])
    ref = LTI.from_model(m)
    assert ss.states == ref.states == ("U_m", "F_k") and ss.inputs == ref.inputs
    for X, Y in ((ss.A, ref.A), (ss.B, ref.B), (ss.C, ref.C), (ss.D, ref.D)):
        np.testing.assert_allclose(X, Y, rtol=1e-12, atol=1e-14)
    # m + m2 accelerate together: U_m' = (F - F_k - b U_m) / (m + m2), F_k' = k U_m
    np.testing.assert_allclose(ss.A, [[-0.3 / 1.5, -1 / 1.5], [8.0, 0.0]], rtol=1e-12)


# ---------------------------------------------------------------- linear_sim
from lineargraph.sim.linear import discretize, simulate_linear, sparse_rhs  # noqa: E402


def test_exact_discretisation_matches_solve_ivp():
    from scipy.integrate import solve_ivp

    s = rlc_ladder(4)
    ss = numeric_state_space(s, outputs=["V_C4"])
    t = np.linspace(0, 5, 51)
    r = simulate_linear(s, t, u=1.0, outputs=["V_C4"])
    fun, jac = sparse_rhs(s, u=1.0)
    sol = solve_ivp(fun, (0, 5), np.zeros(ss.order), t_eval=t, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r.x, sol.y.T, atol=1e-8)
    np.testing.assert_allclose(r["V_C4"], sol.y[-1], atol=1e-8)
    assert r["V_C4"] is not None and r.x.shape == (51, 8)


def test_sparse_and_dense_simulation_agree_with_varying_input():
    s = msd_chain(5)
    t = np.linspace(0, 3, 31)
    u = lambda tk: np.sin(2 * tk)  # noqa: E731
    a = simulate_linear(s, t, u=u, method="dense")
    b = simulate_linear(s, t, u=u, method="sparse")
    np.testing.assert_allclose(a.x, b.x, atol=1e-10)
    U = np.sin(2 * t)[:, None]
    c = simulate_linear(s, t, u=U)
    np.testing.assert_allclose(a.x, c.x, atol=1e-12)


def test_large_ladder_uses_sparse_expm_multiply():
    s = rlc_ladder(300)
    t = np.linspace(0, 2, 5)
    r = simulate_linear(s, t, u=1.0)
    assert r.x.shape == (5, 600) and np.all(np.isfinite(r.x))


def test_discretize_one_state():
    Ad, Bd = discretize(numeric_state_space(rc(Vs=1.0, R=2.0, C=0.5)), 0.3)
    assert np.isclose(Ad[0, 0], np.exp(-0.3)) and np.isclose(Bd[0, 0], 1 - np.exp(-0.3))


def test_linear_sim_errors():
    s = rlc_ladder(2)
    with pytest.raises(lg.SimulationError, match="uniform"):
        simulate_linear(s, [0, 1, 3])
    with pytest.raises(lg.SimulationError, match="x0"):
        simulate_linear(s, [0, 1], x0=[1.0])
    with pytest.raises(lg.SimulationError, match="method"):
        simulate_linear(s, [0, 1], method="rk4")
    with pytest.raises(lg.SimulationError, match="dt"):
        discretize(numeric_state_space(s), 0.0)
    with pytest.raises(lg.SimulationError, match="inputs"):
        simulate_linear(s, [0, 1, 2], u=np.zeros((2, 3)))
