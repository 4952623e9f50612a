"""The one numeric LTI type (lineargraph.numeric.lti) and the batched metrics
(lineargraph.numeric.metrics): every way of making an LTI gives the same
numbers, and every consumer takes every one of them."""

import os
import warnings

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph import studies
from lineargraph.core.generators import rlc_ladder
from lineargraph.exceptions import AnalysisError, ParameterError, SimulationError
from lineargraph.numeric import LTI, metrics, numeric_state_space
from lineargraph.sim.driver import SimulationResult
from lineargraph.sim.linear import simulate_linear
import systems
from helpers import model_files
from systems import rlc_series

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = model_files()


def rc(R=2.0, C=0.5):
    return systems.rc(Vs=1.0, R=R, C=C)


def free_mass():
    return systems.free_mass(F=1.0, m=2.0)


def rlc_system(R=1.0, L=0.5, C=0.2):
    return rlc_series(Vs=1.0, R=R, L=L, C=C, name="RLC")


# ------------------------------------------------------- the reproductions
def test_modes_and_step_response_take_the_fast_path_result():
    s = rc()
    ss = numeric_state_space(s, outputs=["V_C"])
    md = an.modes(ss)
    assert md.eigenvalues.tolist() == [-1.0 + 0j] and md.time_constants.tolist() == [1.0]
    t = np.linspace(0, 3, 31)
    r = an.step_response(ss, "Vs", t=t)
    assert np.allclose(r.y[:, 0], 1 - np.exp(-t), atol=1e-14)
    assert r.outputs == ("V_C",) and r.inputs == ("Vs",)


def test_simulate_linear_takes_a_state_model_and_an_lti():
    s = rc()
    t = np.linspace(0, 2, 21)
    ref = simulate_linear(s, t, u=1.0, outputs=["V_C"])
    m = s.state_model(outputs=["V_C"])
    for model in (m, an.lti(m), numeric_state_space(s, outputs=["V_C"])):
        r = simulate_linear(model, t, u=1.0)
        assert r.states == ("V_C",) and r.outputs == ("V_C",)
        assert np.allclose(r.y[:, 0], 1 - np.exp(-t), atol=1e-13)
        assert np.allclose(r.x, ref.x, atol=1e-14)
    # a StateModel takes outputs= too
    r = simulate_linear(s.state_model(), t, u=1.0, outputs=["i_R"])
    assert np.allclose(r["i_R"], np.exp(-t) / 2.0, atol=1e-13)
    with pytest.raises(SimulationError, match=r"LTI 'RC' has its outputs: V_C"):
        simulate_linear(an.lti(m), t, outputs=["i_R"])
    with pytest.raises(ParameterError, match=r"model 'RC': no value for parameter\(s\) C"):
        simulate_linear(systems.rc(R=1.0).state_model(), t)
    with pytest.raises(SimulationError, match="got int"):
        simulate_linear(3, t)


def test_lg_simulate_takes_an_lti_and_gives_the_same_result_type():
    s = rlc_system()
    t_eval = np.linspace(0, 3, 31)
    ref = lg.simulate(s, 3.0, outputs=["V_C"], t_eval=t_eval, rtol=1e-10, atol=1e-12)
    ss = numeric_state_space(s, outputs=["V_C"])
    for sys in (ss, an.lti(s.state_model(outputs=["V_C"]))):
        r = lg.simulate(sys, 3.0, t_eval=t_eval, rtol=1e-10, atol=1e-12)
        assert type(r) is SimulationResult is type(ref)
        assert r.states == ref.states and r.outputs == ("V_C",)
        assert np.allclose(r.x, ref.x, atol=1e-8)
        assert np.allclose(r["V_C"], ref["V_C"], atol=1e-8)
    # the source's own value is the default input, and inputs= overrides it
    r2 = lg.simulate(ss, 3.0, inputs={"Vs": 2.0}, t_eval=t_eval, rtol=1e-10, atol=1e-12)
    assert np.allclose(r2["V_C"], 2 * ref["V_C"], atol=1e-8)
    with pytest.raises(lg.ParameterError, match="unknown parameter 'R'"):
        lg.simulate(ss, 1.0, params={"R": 2.0})


def test_free_integrator_dc_gain_is_the_same_analysis_error_in_both_paths():
    m = free_mass().state_model()
    msg = ("model 'free mass': the state matrix is singular: a pole at zero (a free integrator "
           "in U_m), so there is no unique steady state")
    with pytest.raises(AnalysisError) as scalar:
        an.steady_state_gain(m)
    with pytest.raises(AnalysisError) as batched:
        studies.sweep(m, {"m": [2.0]}, ["dc_gain"])
    with pytest.raises(AnalysisError) as fast:
        an.steady_state_gain(numeric_state_space(free_mass()))
    assert str(scalar.value) == str(batched.value) == str(fast.value) == msg
    # in a batch of several sets, the message says which one
    with pytest.raises(AnalysisError, match=r"'free mass' \(parameter set 0\)"):
        studies.sweep(m, {"m": [1.0, 2.0]}, ["dc_gain"])


def test_free_integrator_named_among_several_states():
    # a mass on a damper driven through a spring: the position-like spring force is
    # fine, but the mass alone between a force source and a damper to ground has a
    # decoupled free integrator: the second mass floats
    s = lg.System("two masses")
    s.force_source("F", "v1", value=1.0)
    s.mass("m1", "v1", value=1.0)
    s.damper("b", "v1", value=1.0)
    s.force_source("F2", "v2", value=0.0)
    s.mass("m2", "v2", value=1.0)
    with pytest.raises(AnalysisError, match=r"free integrator in U_m2\)"):
        an.steady_state_gain(s.state_model())


# ---------------------------------------- StateModel and fast path agree
def _linear_models():
    out = []
    for p in MODELS:
        system = lg.load_model(p)
        try:
            numeric_state_space(system)
        except lg.ModelError:  # a nonlinear element: the fast path does not apply
            continue
        out.append(pytest.param(system, id=os.path.basename(p)))
    out.append(pytest.param(rlc_ladder(4), id="rlc_ladder(4)"))
    return out


@pytest.mark.parametrize("system", _linear_models())
def test_lti_from_model_and_from_fast_path_agree(system):
    m = system.state_model()
    outputs = [str(k) for k in list(m.observed)[:3]]
    a = LTI.from_model(m.with_outputs(outputs))
    b = numeric_state_space(system, outputs=outputs, sparse=False)
    for f in ("states", "inputs", "outputs", "state_branches", "name"):
        assert getattr(a, f) == getattr(b, f), f
    assert dict(a.values) == dict(b.values)
    assert dict(a.input_values) == dict(b.input_values)
    for k in "ABCD":
        X, Y = getattr(a, k), getattr(b, k)
        assert X.shape == Y.shape
        scale = max(np.abs(X).max(initial=0.0), 1e-300)
        np.testing.assert_allclose(Y, X, rtol=1e-12, atol=1e-12 * scale, err_msg=k)


def test_models_in_models_dir_are_covered():
    # the agreement test above must not silently test nothing but the ladder
    assert len(_linear_models()) == len(MODELS) + 1


# ------------------------------- every analysis function, three inputs
@pytest.fixture(scope="module")
def three():
    """The RLC circuit with R overridden to 0.8: StateModel + values, LTI from
    the model, LTI from the fast path."""
    s = rlc_system()
    outs = ["V_C", "i_L"]
    m = s.state_model(outputs=outs)
    vals = {"R": 0.8}
    return [(m, vals), (an.lti(m, vals), None),
            (numeric_state_space(s, outputs=outs, params=vals), None)]


def _same(results, close=lambda a, b: np.allclose(a, b, rtol=1e-12, atol=1e-12)):
    for r in results[1:]:
        assert close(results[0], r)


def test_every_analysis_function_agrees_on_the_three_inputs(three):
    t = np.linspace(0, 5, 101)
    w = np.logspace(-1, 2, 25)
    R, L, C = 0.8, 0.5, 0.2
    md = [an.modes(m, v) for m, v in three]
    _same([x.eigenvalues for x in md])
    _same([x.damping_ratios for x in md])
    wn = 1 / np.sqrt(L * C)
    assert np.allclose(md[0].natural_frequencies, wn)
    assert np.allclose(md[0].damping_ratios, R / 2 * np.sqrt(C / L))
    _same([an.eigenvalues(m, v) for m, v in three])
    _same([an.stiffness_ratio(m, v) for m, v in three])
    _same([an.step_response(m, "Vs", None, t, params=v).y for m, v in three])
    _same([an.impulse_response(m, "Vs", "V_C", t, params=v).y for m, v in three])
    _same([an.frequency_response(m, w, params=v).H for m, v in three])
    _same([an.steady_state_gain(m, params=v) for m, v in three])
    assert np.allclose(an.steady_state_gain(three[2][0]), [[1.0], [0.0]], atol=1e-14)
    _same([an.controllability(m, params=v).margins for m, v in three])
    assert all(an.controllability(m, params=v).controllable for m, v in three)
    _same([an.step_response(m, "Vs", "V_C", t, params=v).info()["overshoot"]
           for m, v in three])
    fig_lines = [an.bode_plot(m, "Vs", "V_C", w, params=v).axes[0].lines[0].get_ydata()
                 for m, v in three]
    _same(fig_lines)
    # transfer matrices: symbolic with numbers substituted, or with float coefficients
    G = [an.transfer_matrix(m, params=v) for m, v in three]
    for sv in (0.3j, 2.0 + 1.0j, 7j):
        vals = [complex(g[0, 0].subs(an.s, sv)) for g in G]
        exact = 1 / (L * C * sv**2 + R * C * sv + 1)
        assert all(abs(x - exact) < 1e-12 for x in vals)
    tf = [an.transfer_function(m, "Vs", "i_L", params=v) for m, v in three]
    _same([complex(g.subs(an.s, 1j)) for g in tf], close=lambda a, b: abs(a - b) < 1e-12)
    sc = [an.to_scipy(m, params=v) for m, v in three]
    _same([x.A for x in sc])
    _same([x.D for x in sc])


def test_to_control_takes_every_input(three):
    pytest.importorskip("control")
    ss = [an.to_control(m, params=v) for m, v in three]
    _same([x.A for x in ss])
    assert all(x.input_labels == ["Vs"] and x.output_labels == ["V_C", "i_L"] for x in ss)


def test_values_with_an_lti_and_other_inputs_are_named_errors(three):
    with pytest.raises(AnalysisError, match=r"params= cannot be applied to the numeric LTI 'RLC'"):
        an.modes(three[1][0], {"R": 1.0})
    with pytest.raises(AnalysisError, match="got System .*state_model"):
        an.modes(rlc_system())
    with pytest.raises(AnalysisError, match="got str"):
        an.transfer_matrix("RLC")
    with pytest.raises(AnalysisError, match="LTI 'RLC' has no input 'Ps'; its inputs are Vs"):
        an.step_response(three[2][0], "Ps")


def test_sparse_lti_is_analysed_like_the_dense_one():
    s = rlc_ladder(3)
    a, b = numeric_state_space(s, sparse=True), numeric_state_space(s, sparse=False)
    assert a.is_sparse and not b.is_sparse
    assert np.allclose(an.eigenvalues(a), an.eigenvalues(b), rtol=1e-13)
    t = np.linspace(0, 2, 11)
    assert np.allclose(an.step_response(a, 0, None, t).y, an.step_response(b, 0, None, t).y)
    assert an.step_response(a, 0, None, t).y.shape == (11, 0)  # no outputs asked for


# ---------------------------------------------------------- the type
def test_lti_type_and_deprecated_aliases():
    import lineargraph.numeric.fastpath as fp

    assert an.LTI is LTI
    assert type(numeric_state_space(rc())) is LTI
    with pytest.warns(DeprecationWarning, match="NumericStateSpace is deprecated"):
        assert fp.NumericStateSpace is LTI
    with pytest.warns(DeprecationWarning, match="NumericStateSpace is deprecated"):
        from lineargraph.numeric import NumericStateSpace
    assert NumericStateSpace is LTI
    with pytest.raises(AttributeError):
        fp.NoSuchThing  # noqa: B018


def test_lti_is_immutable_validated_and_has_a_clear_repr():
    ss = numeric_state_space(rc(), outputs=["V_C", "i_R"])
    assert repr(ss) == "<LTI 'RC': order 1, 1 input, 2 outputs (dense)>"
    assert repr(numeric_state_space(rlc_ladder(2), sparse=True)) == \
        "<LTI 'RLC ladder (2 sections)': order 4, 1 input, 0 outputs (sparse)>"
    with pytest.raises(AttributeError):
        ss.A = np.zeros((1, 1))
    with pytest.raises(TypeError):
        ss.values["R"] = 3.0
    assert ss.values == {"R": 2.0, "C": 0.5} and ss.input_values == {"Vs": 1.0}
    sub = ss.select("Vs", "i_R")
    assert sub.outputs == ("i_R",) and np.allclose(sub.C, [[-0.5]]) and np.allclose(sub.D, [[0.5]])
    assert sub.dense() is sub
    with pytest.raises(AnalysisError, match=r"LTI 'bad': matrix B has shape \(2, 1\), expected "
                                            r"\(1, 1\)"):
        LTI(np.eye(1), np.ones((2, 1)), np.ones((1, 1)), np.zeros((1, 1)), ("x",), ("u",),
            ("y",), name="bad")
    with pytest.raises(AnalysisError, match="LTI 'bad': matrix A has non-finite entries"):
        LTI([[np.nan]], [[1.0]], [[1.0]], [[0.0]], ("x",), ("u",), ("y",), name="bad")
    with pytest.raises(AnalysisError, match="LTI 'bad': matrix A is not numeric"):
        LTI([["a"]], [[1.0]], [[1.0]], [[0.0]], ("x",), ("u",), ("y",), name="bad")
    with pytest.raises(AnalysisError, match="2 state branches for 1 states"):
        LTI(np.eye(1), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)), ("x",), ("u",),
            ("y",), state_branches=("a", "b"))


def test_from_model_errors_name_the_parameter():
    s = systems.rc(R=1.0)
    with pytest.raises(ParameterError, match=r"model 'RC': no value for parameter\(s\) C"):
        LTI.from_model(s.state_model())
    with pytest.raises(ParameterError, match="unknown parameter 'Cx'; did you mean 'C'"):
        LTI.from_model(s.state_model(), {"Cx": 1.0})
    nl = systems.free_mass(m=1.0, name="nl")
    nl.nonlinear("drag", "v", domain="translational", through="c*a**2")
    with pytest.raises(AnalysisError, match="nonlinear; linearize"):
        LTI.from_model(nl.state_model(), {"c": 1.0})


def test_to_state_model_is_the_linear_model_of_the_numbers():
    ss = numeric_state_space(rlc_system(), outputs=["V_C"])
    m = ss.to_state_model()
    assert [str(x) for x in m.states] == list(ss.states)
    assert m.is_linear and m.parameters == ()
    assert np.array_equal(np.array(m.A.tolist(), float), ss.A)
    assert np.array_equal(np.array(m.B.tolist(), float), ss.B)
    assert m.output_exprs == (sp.Symbol("V_C"),)  # V_C is a state: no observed entry needed
    assert dict(m.input_values) == {"Vs": 1.0}


# ---------------------------------------------------------- the metrics
def _stack(systems):
    return [np.stack([getattr(x, k) for x in systems]) for k in "ABCD"]


def test_scalar_metrics_are_the_batched_ones_with_one_set():
    systems = [an.lti(rlc_system(R=R).state_model(outputs=["V_C", "i_L"]))
               for R in (0.3, 1.0, 4.0)]  # under-, under- and over-damped
    A, B, C, D = _stack(systems)
    t = np.linspace(0, 6, 301)
    w = np.logspace(-1, 2, 17)
    lam = metrics.eigenvalues(A)
    Y = metrics.step_response(A, B, C, D, t)
    H = metrics.frequency_response(A, B, C, D, w)
    G = metrics.dc_gain(A, B, C, D)
    info = metrics.step_info(t, np.moveaxis(Y[..., 0], 1, -1))
    for i, sys in enumerate(systems):
        md = an.modes(sys)
        assert np.array_equal(md.eigenvalues, lam[i])
        assert np.array_equal(md.damping_ratios, metrics.damping_ratios(lam)[i])
        assert np.array_equal(md.time_constants, metrics.time_constants(lam)[i])
        assert md.stiffness_ratio == metrics.stiffness_ratio(lam)[i]
        assert np.array_equal(an.step_response(sys, "Vs", None, t).y, Y[i, :, :, 0])
        assert np.array_equal(an.frequency_response(sys, w).H, H[i])
        assert np.array_equal(an.steady_state_gain(sys), G[i])
        for j, o in enumerate(sys.outputs):
            one = an.step_response(sys, "Vs", o, t).info()
            assert one == {k: float(v[i, j]) for k, v in info.items()}
        # and the studies path (one parameter set) gives the same numbers
        r = studies.evaluate(rlc_system(R=(0.3, 1.0, 4.0)[i]).state_model(outputs=["V_C", "i_L"]),
                             {"R": [(0.3, 1.0, 4.0)[i]]},
                             ["eigenvalues", "min_damping", "spectral_abscissa", "dc_gain",
                              "frequency_response", "step", "overshoot", "settling_time"],
                             t=t, omega=w, input="Vs")
        assert np.array_equal(r["eigenvalues"][0], lam[i])
        assert r["min_damping"][0] == md.damping_ratios.min()
        assert r["spectral_abscissa"][0] == md.eigenvalues.real.max()
        assert np.array_equal(r["dc_gain"][0], G[i])
        assert np.array_equal(r["frequency_response"][0], H[i])
        assert np.array_equal(r["step"][0], Y[i, :, :, 0])
        assert np.array_equal(r["overshoot"][0], info["overshoot"][i])
        assert np.array_equal(r["settling_time"][0], info["settling_time"][i])


def test_eigenvalue_order_is_increasing_real_magnitude_then_imaginary():
    A = np.zeros((1, 5, 5))
    A[0, :2, :2] = [[-3, 4], [-4, -3]]  # -3 -+ 4j
    A[0, 2, 2], A[0, 3, 3], A[0, 4, 4] = -10.0, -0.5, 2.0
    lam = metrics.eigenvalues(A)[0]
    assert np.allclose(lam, [-0.5, 2.0, -3 - 4j, -3 + 4j, -10.0])
    assert np.allclose(metrics.natural_frequencies(lam), [0.5, 2.0, 5.0, 5.0, 10.0])
    assert np.allclose(metrics.damping_ratios(lam), [1.0, -1.0, 0.6, 0.6, 1.0])
    assert np.allclose(metrics.time_constants(lam), [2.0, -0.5, 1 / 3, 1 / 3, 0.1])
    assert metrics.spectral_abscissa(lam[None])[0] == pytest.approx(2.0)
    assert metrics.min_damping(lam[None])[0] == pytest.approx(-1.0)
    assert metrics.stiffness_ratio(lam[None])[0] == pytest.approx(20.0)


def test_step_and_impulse_of_a_defective_matrix_are_exact():
    # a double pole at -1 (Jordan block): the modal form cannot be used
    A = np.array([[[-1.0, 1.0], [0.0, -1.0]]])
    B = np.array([[[0.0], [1.0]]])
    C = np.array([[[1.0, 0.0]]])
    D = np.zeros((1, 1, 1))
    for t in (np.linspace(0, 8, 81), np.array([0.0, 0.5, 2.0, 7.0])):  # uniform, uneven
        y = metrics.step_response(A, B, C, D, t)[0, :, 0, 0]
        assert np.allclose(y, 1 - np.exp(-t) * (1 + t), atol=1e-14)
        h = metrics.impulse_response(A, B, C, t)[0, :, 0, 0]
        assert np.allclose(h, t * np.exp(-t), atol=1e-14)


def test_step_of_a_free_integrator_is_a_ramp():
    A, B, C, D = (np.zeros((1, 1, 1)), np.full((1, 1, 1), 0.5), np.ones((1, 1, 1)),
                  np.zeros((1, 1, 1)))
    t = np.linspace(0, 4, 9)
    assert np.allclose(metrics.step_response(A, B, C, D, t)[0, :, 0, 0], 0.5 * t, atol=1e-15)


def test_step_info_of_a_second_order_step_is_the_textbook_one():
    zeta, wn = 0.2, 3.0
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.linspace(0, 40, 400001)  # to y(t_end) = 1 within 1e-10
    y = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))
    info = metrics.step_info(t, y)
    assert float(info["overshoot"]) == pytest.approx(100 * np.exp(-np.pi * zeta /
                                                                  np.sqrt(1 - zeta**2)), rel=1e-6)
    assert float(info["peak"]) == pytest.approx(1 + float(info["overshoot"]) / 100, rel=1e-9)
    # settling: the envelope exp(-zeta wn t)/sqrt(1 - zeta^2) bounds the last exit
    ts = float(info["settling_time"])
    assert ts <= -np.log(0.02 * np.sqrt(1 - zeta**2)) / (zeta * wn)
    assert ts > 0.8 * -np.log(0.02) / (zeta * wn)
    flat = metrics.step_info(t[:3], np.ones(3))
    assert {k: float(v) for k, v in flat.items()} == dict(
        final_value=1.0, overshoot=0.0, rise_time=0.0, settling_time=0.0, peak=1.0)


def test_metric_input_errors_are_analysis_errors():
    A = -np.ones((1, 1, 1))
    with pytest.raises(AnalysisError, match=r"A must be a stack .* got shape \(1, 1\)"):
        metrics.eigenvalues(A[0])
    with pytest.raises(AnalysisError, match="strictly increasing"):
        metrics.step_response(A, A, A, A, [0.0, 1.0, 1.0])
    with pytest.raises(AnalysisError, match="j\\*omega is a pole"):
        metrics.frequency_response(np.zeros((1, 1, 1)), A, A, A, [0.0])
    with pytest.raises(AnalysisError, match="samples along its last axis"):
        metrics.step_info([0.0, 1.0], np.ones(3))
    with pytest.raises(AnalysisError, match="strictly increasing"):
        an.step_response(rc().state_model(), "Vs", t=[1.0, 0.0])


def test_no_deprecated_paths_used_inside():
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        an.modes(numeric_state_space(rc()))
        simulate_linear(rc().state_model(), [0.0, 1.0])
