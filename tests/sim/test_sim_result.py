"""The one time-series result: every producer, names, branch(), to_dataframe(), plot()."""

import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

import lineargraph as lg  # noqa: E402
from lineargraph import analysis as an  # noqa: E402
from lineargraph.analysis import studies  # noqa: E402
from lineargraph.core.generators import rlc_ladder  # noqa: E402
from lineargraph.numeric.fastpath import numeric_state_space  # noqa: E402
from lineargraph.sim.linear import simulate_linear  # noqa: E402
from lineargraph.sim.result import SimulationResult  # noqa: E402
from lineargraph.sim.sensitivity import sensitivities  # noqa: E402
import systems  # noqa: E402


def rc(R=2.0, C=0.5):
    return systems.rc(Vs=1.0, R=R, C=C)


T = np.linspace(0.0, 3.0, 31)


def producers():
    """(name, result) of every producer, on the RC circuit (tau = R C = 1 s)."""
    s = rc()
    m = s.state_model(outputs=["V_R"])
    return [
        ("simulate", lg.simulate(s, 3.0, outputs=["V_R"], t_eval=T, rtol=1e-10, atol=1e-12)),
        ("simulate_linear", simulate_linear(s, T, u=1.0, outputs=["V_R"])),
        ("step_response", an.step_response(m, "Vs", t=T)),
        ("impulse_response", an.impulse_response(m, "Vs", t=T)),
        ("sensitivities", sensitivities(m, ["R", "C"], T)),
    ]


@pytest.fixture(scope="module")
def results():
    return dict(producers())


def test_every_producer_returns_the_one_type_with_one_naming_scheme(results):
    assert studies.sensitivities is sensitivities
    for name, r in results.items():
        assert type(r) is SimulationResult, name
        assert r.states == ("V_C",) and r.outputs == ("V_R",) and r.inputs == ("Vs",), name
        assert r.t.shape == (31,) and r.x.shape == (31, 1) and r.y.shape == (31, 1), name
        assert r.u.shape == (31, 1), name
        assert r["t"] is r.t and np.array_equal(r["V_C"], r.x[:, 0]), name
        assert np.array_equal(r["V_R"], r.y[:, 0]) and np.array_equal(r["Vs"], r.u[:, 0]), name
    kinds = {n: r.kind for n, r in results.items()}
    assert kinds == {"simulate": "simulation", "simulate_linear": "linear", "step_response": "step",
                     "impulse_response": "impulse", "sensitivities": "sensitivity"}


def test_trajectories_are_the_analytic_ones(results):
    step = 1 - np.exp(-T)  # V_C of the charging RC circuit
    for name in ("simulate", "simulate_linear", "step_response", "sensitivities"):
        r = results[name]
        np.testing.assert_allclose(r["V_C"], step, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(r["V_R"], 1 - step, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(r.u[:, 0], 1.0, err_msg=name)
    imp = results["impulse_response"]
    np.testing.assert_allclose(imp["V_C"], np.exp(-T) / (2.0 * 0.5), atol=1e-12)
    np.testing.assert_allclose(imp.u, 0.0)


def test_branch_recomputes_any_branch_variable_from_the_model(results):
    # i_R = (Vs - V_C) / R and i_C = i_R (series circuit)
    for name in ("simulate", "simulate_linear", "step_response", "sensitivities"):
        r = results[name]
        np.testing.assert_allclose(r.branch("i_R"), np.exp(-T) / 2, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(r["i_C"], r.branch("i_R"), atol=1e-12, err_msg=name)
    # the impulse response: u = 0 after the impulse, i_R = -V_C / R
    np.testing.assert_allclose(results["impulse_response"].branch("i_R"), -np.exp(-T) / 2,
                               atol=1e-12)
    assert "i_R" in results["simulate"].branch_names


def test_branch_without_the_model_is_a_clear_error():
    s = rc()
    r = simulate_linear(numeric_state_space(s), T, u=1.0)
    assert r.model is None and r.branch_names == []
    with pytest.raises(lg.SimulationError, match=r"'i_R' is not a signal .* need the model"):
        r.branch("i_R")
    step = an.step_response(an.lti(s.state_model()), "Vs", t=T)
    with pytest.raises(lg.SimulationError, match="'i_R'"):
        step["i_R"]
    with pytest.raises(lg.ModelError, match="nope"):
        lg.simulate(s, 1.0).branch("nope")


def test_solver_report_only_where_there_is_a_solver(results):
    r = results["simulate"]
    assert r.status == "finished" and r.nfev > 0 and r.n_steps > 0 and r.method == "RK45"
    assert r.events == () and r.n_events == 0 and "reached t_end=3" in r.message
    sens = results["sensitivities"]
    assert sens.status == "finished" and sens.method == "LSODA" and sens.nfev > 0
    for name, method in (("simulate_linear", "zoh-dense"), ("step_response", "expm")):
        assert results[name].method == method and results[name].status is None
        assert results[name].nfev is None and results[name].n_steps is None


def test_result_is_immutable(results):
    r = results["simulate"]
    with pytest.raises(AttributeError, match="immutable"):
        r.t = np.zeros(3)
    with pytest.raises(ValueError, match="read-only"):
        r.x[0, 0] = 5.0
    with pytest.raises(ValueError, match="read-only"):
        r["V_C"][0] = 5.0


def test_old_names_are_deprecated_aliases(results):
    r = results["simulate"]
    with pytest.warns(DeprecationWarning, match=r"state_names is deprecated; use \.states"):
        assert r.state_names == ("V_C",)
    with pytest.warns(DeprecationWarning, match=r"output_names is deprecated; use \.outputs"):
        assert r.output_names == ("V_R",)
    with pytest.warns(DeprecationWarning, match=r"input is deprecated; use \.inputs\[0\]"):
        assert results["step_response"].input == "Vs"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        r.nope


def test_inputs_of_a_simulation_are_the_signals_applied():
    r = lg.simulate(rc(), 2.0, inputs={"Vs": sp.sin(lg.t)}, t_eval=T[T <= 2])
    np.testing.assert_allclose(r["Vs"], np.sin(r.t), atol=1e-12)
    r = lg.simulate(rc(), 2.0, inputs={"Vs": lambda t: 2 * t}, t_eval=T[T <= 2])
    np.testing.assert_allclose(r.u[:, 0], 2 * r.t, atol=1e-12)


def test_sensitivity_signals_are_named_and_match_S(results):
    sens = results["sensitivities"]
    assert sens.parameters == ("R", "C") and sens.values == {"R": 2.0, "C": 0.5}
    assert sens.sensitivity_names == ("dV_R/dR", "dV_R/dC")
    assert np.array_equal(sens["dV_R/dC"], sens.S[:, 0, 1])
    assert np.array_equal(sens["V_R", "R"], sens.S[:, 0, 0])
    # V_R = exp(-t/(R C)): dV_R/dR = t C / (R C)^2 exp(-t/(R C))
    np.testing.assert_allclose(sens["dV_R/dR"], T * 0.5 * np.exp(-T), atol=1e-7)
    np.testing.assert_allclose(sens.scaled()[:, 0, 0], 2.0 * T * 0.5 * np.exp(-T), atol=1e-7)
    np.testing.assert_allclose(sens.relative()[:, 0, 0], T / (2.0 * 0.5), atol=1e-6)  # t / (R C)
    with pytest.raises(lg.SimulationError, match="no parameter 'L'; its parameters are R, C"):
        sens["V_R", "L"]
    with pytest.raises(lg.SimulationError, match="has no sensitivities"):
        results["simulate"].scaled()


def test_to_dataframe_and_csv(results, tmp_path):
    pd = pytest.importorskip("pandas")
    df = results["simulate"].to_dataframe(variables=["i_R"])
    assert list(df.columns) == ["V_C", "V_R", "i_R"] and df.index.name == "t"
    np.testing.assert_allclose(df["i_R"], np.exp(-T) / 2, atol=1e-7)
    sdf = results["sensitivities"].to_dataframe()
    assert list(sdf.columns) == ["V_C", "V_R", "dV_R/dR", "dV_R/dC"]
    assert isinstance(results["step_response"].to_dataframe(), pd.DataFrame)
    results["simulate_linear"].to_csv(tmp_path / "r.csv", variables=["i_R"])
    with open(tmp_path / "r.csv") as fh:
        header = fh.readline().strip().split(",")
    assert [h.split(" [")[0] for h in header] == ["t", "V_C", "V_R", "i_R"]
    assert header == ["t [s]", "V_C [V]", "V_R [V]", "i_R [A]"]  # units in the header
    data = np.genfromtxt(tmp_path / "r.csv", delimiter=",", skip_header=1)
    np.testing.assert_allclose(data[:, 3], np.exp(-T) / 2, atol=1e-7)


def test_to_dataframe_without_pandas_names_the_extra(results, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(lg.MissingExtraError, match=r"lineargraph\[dataframe\]"):
        results["simulate"].to_dataframe()


def test_plot_returns_the_figure_with_units_on_every_axis(results, tmp_path):
    for name, r in results.items():
        fig = r.plot()
        assert isinstance(fig, matplotlib.figure.Figure), name
        assert fig.axes[-1].get_xlabel() == "t [s]", name
        assert all(a.get_ylabel() for a in fig.axes), name
        plt.close(fig)
    fig = results["simulate"].plot(["V_C", "i_R", "Vs", "V_R*i_R"], path=tmp_path / "r.png")
    # an expression has no unit of its own: no wrong one from its first name
    assert [a.get_ylabel() for a in fig.axes] == ["V_C [V]", "i_R [A]", "Vs [V]", "V_R*i_R"]
    assert (tmp_path / "r.png").stat().st_size > 1000
    plt.close(fig)
    # the default: states and outputs; a response: its outputs; sensitivities: dy/dp
    assert len(results["simulate_linear"].plot().axes) == 2
    assert [a.get_ylabel() for a in results["step_response"].plot().axes] == ["V_R [V]"]
    labels = [a.get_ylabel() for a in results["sensitivities"].plot().axes]
    assert labels == ["dV_R/dR [V per unit of R]", "dV_R/dC [V per unit of C]"]
    plt.close("all")


def test_plot_on_given_axes(results):
    r = results["simulate"]
    fig, ax = plt.subplots()
    assert r.plot(["V_C", "V_R"], ax=ax, color="k") is fig
    assert len(ax.get_lines()) == 2 and ax.get_ylabel() == "V_C, V_R [V]"
    assert ax.get_xlabel() == "t [s]" and ax.get_legend() is not None
    fig2, axs = plt.subplots(1, 2)
    assert r.plot(["V_C", "i_R"], ax=axs) is fig2
    assert [a.get_ylabel() for a in axs] == ["V_C [V]", "i_R [A]"]
    assert [a.get_xlabel() for a in axs] == ["t [s]", "t [s]"]
    with pytest.raises(lg.SimulationError, match="2 axes given for 3 signals"):
        r.plot(["V_C", "V_R", "i_R"], ax=axs)
    with pytest.raises(lg.SimulationError, match="give the matplotlib Axes as ax="):
        r.plot(axs[0])
    with pytest.raises(lg.ModelError, match="nope"):
        r.plot(["V_C", "nope"], ax=axs)
    fig3 = results["step_response"].plot()
    assert fig3._suptitle.get_text() == "step response of RC to Vs"
    plt.close("all")


def test_unit_of_a_sensitivity_to_a_constant_input():
    sens = sensitivities(rc().state_model(outputs=["V_C"]), ["Vs"], T)
    assert sens.unit("dV_C/dVs") == "(V)/(V)"
    np.testing.assert_allclose(sens["dV_C/dVs"], 1 - np.exp(-T), atol=1e-7)  # V_C is linear in Vs


def test_step_info_of_a_response():
    r = an.step_response(rc().state_model(outputs=["V_C"]), "Vs", t=np.linspace(0, 10, 2001))
    info = r.info("V_C")
    assert info["settling_time"] == pytest.approx(-np.log(0.02), abs=0.01)
    assert info["final_value"] == pytest.approx(1.0, abs=1e-4) and info["overshoot"] == 0.0
    assert r.info(0) == info


def test_sensitivity_run_is_bounded_by_the_driver_budgets():
    m = rlc_ladder(3).state_model()
    t = np.linspace(0, 5, 11)
    with pytest.raises(lg.SimulationError, match="step bound reached: max_steps=3"):
        sensitivities(m, ["R1"], t, max_steps=3)
    with pytest.raises(lg.SimulationError, match="wall-time bound reached: max_wall_time=1e-09"):
        sensitivities(m, ["R1"], t, max_wall_time=1e-9)
    with pytest.raises(lg.SimulationError, match="unknown method 'Euler'"):
        sensitivities(m, ["R1"], t, method="Euler")
    # the bounds of simulate() itself: the same error
    with pytest.raises(lg.SimulationError, match="step bound reached: max_steps=3"):
        lg.simulate(rlc_ladder(3), 5.0, max_steps=3)


def test_sensitivities_with_any_driver_method_agree():
    m = rc().state_model(outputs=["V_C"])
    ref = sensitivities(m, ["R"], T)
    for method in ("RK45", "Radau", "BDF", "DOP853"):
        r = sensitivities(m, ["R"], T, method=method, rtol=1e-10)
        np.testing.assert_allclose(r.S, ref.S, atol=1e-6, err_msg=method)
        assert r.method == method
