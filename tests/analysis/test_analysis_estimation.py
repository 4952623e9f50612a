"""Parameter estimation from measured trajectories (issue 7)."""

import io
import os
import warnings

import numpy as np
import pandas as pd
import pytest

import lineargraph as lg
from lineargraph import estimation, studies
from lineargraph.analysis.estimation import IdentifiabilityWarning
from lineargraph.exceptions import AnalysisError, ParameterError

from conftest import MODELS
from systems import rc


@pytest.fixture(scope="module")
def motor():
    return lg.load_model(os.path.join(MODELS, "dc_motor_rack_pinion.py")).state_model(
        outputs=["i_L", "U_m"])


@pytest.fixture(scope="module")
def robot():
    return lg.load_model(os.path.join(MODELS, "eversion_robot.py")).state_model(
        outputs=["U_m_ge"])


def synthetic(model, params, t, noise, seed, gaps=0):
    rng = np.random.default_rng(seed)
    y = studies.sensitivities(model, params, t).y
    data = {"t": t}
    for j, o in enumerate(model.outputs):
        col = y[:, j] + noise[str(o)] * rng.standard_normal(t.size)
        if gaps:
            col[rng.choice(t.size, gaps, replace=False)] = np.nan
        data[str(o)] = col
    return data


def test_motor_parameters_recovered_within_standard_errors(motor, tmp_path):
    rng = np.random.default_rng(5)
    t = np.sort(rng.uniform(0.0, 0.3, 150))  # uneven sampling
    noise = {"i_L": 1.5, "U_m": 1e-3}
    data = synthetic(motor, ["R", "Kt", "B"], t, noise, seed=6, gaps=10)
    path = tmp_path / "step.csv"
    estimation.write_measurements(path, t, {k: v for k, v in data.items() if k != "t"})
    assert ",," in path.read_text() or ",\n" in path.read_text()  # gaps written as empty cells
    fit = estimation.estimate(motor, path, ["R", "Kt", "B"], sigma=noise,
                              initial={"R": 0.12, "Kt": 0.01, "B": 0.35})
    assert fit.success and fit.identifiable
    for p in ("R", "Kt", "B"):
        assert abs(fit.values[p] - motor.values[p]) < 3.5 * fit.stderr[p], p
        assert fit.stderr[p] < 0.3 * motor.values[p]
    assert fit.correlation.shape == (3, 3) and np.allclose(np.diag(fit.correlation), 1)
    assert fit.dof == np.isfinite([data["i_L"], data["U_m"]]).sum() - 3
    assert "std. error" in fit.summary()


def test_robot_friction_from_velocity_trace(robot):
    rng = np.random.default_rng(7)
    t = np.sort(rng.uniform(0.0, 0.06, 300))
    data = synthetic(robot, ["B3", "Fc"], t, {"U_m_ge": 0.4}, seed=8)
    fit = estimation.estimate(robot, data, ["B3", "Fc"], initial={"B3": 1e-3, "Fc": 8.0})
    true = {"B3": robot.values["B3"], "Fc": robot.input_values["Fc"]}
    for p in ("B3", "Fc"):
        assert abs(fit.values[p] - true[p]) < 3.5 * fit.stderr[p], p


def test_unidentifiable_pair_warns(robot):
    # B3 and Rf enter only as A^2*Rf + B3: the data cannot separate them
    t = np.linspace(0.0, 0.03, 120)
    data = synthetic(robot, ["B3"], t, {"U_m_ge": 0.0}, seed=1)
    with pytest.warns(IdentifiabilityWarning, match="B3 and Rf|rank 1 < 2"):
        fit = estimation.estimate(robot, data, ["B3", "Rf"])
    assert not fit.identifiable and fit.rank == 1
    # an RC circuit's step response fixes R*C only
    m = rc(Vs=1.0, R=2.0, C=0.5).state_model(outputs=["V_C"])
    tt = np.linspace(0.1, 4, 40)
    with pytest.warns(IdentifiabilityWarning):
        estimation.estimate(m, {"t": tt, "V_C": 1 - np.exp(-tt)}, ["R", "C"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentifiabilityWarning)
        estimation.estimate(m, {"t": tt, "V_C": 1 - np.exp(-tt)}, ["R"])


def test_bad_input_names_the_problem(motor, tmp_path):
    t = np.linspace(0, 0.1, 11)
    with pytest.raises(AnalysisError, match="'omega'.*not outputs"):
        estimation.estimate(motor, {"t": t, "omega": t}, ["R"])
    with pytest.raises(ParameterError, match="no parameter 'Rs'"):
        estimation.estimate(motor, {"t": t, "i_L": t}, ["Rs"])
    bad = tmp_path / "bad.csv"
    bad.write_text("t,i_L\n0,1\n0.2,2\n0.1,3\n")
    with pytest.raises(AnalysisError, match=r"not increasing: t = 0.1 in data row 3"):
        estimation.estimate(motor, bad, ["R"])
    bad.write_text("time,i_L\n0,1\n")
    with pytest.raises(AnalysisError, match="no time column 't'"):
        estimation.read_measurements(bad)
    bad.write_text("t,i_L\n0,1\n1,abc\n")
    with pytest.raises(AnalysisError, match="line 3, column 'i_L'"):
        estimation.read_measurements(bad)
    with pytest.raises(TypeError, match="tolerance"):
        estimation.estimate(motor, {"t": t, "i_L": t}, ["R"], tolerance=1)


def test_branch_variable_column_and_dataframe(motor):
    t = np.linspace(0.005, 0.2, 60)
    m = motor.with_outputs(["V_R"])
    y = studies.sensitivities(m, ["R"], t).y[:, 0]
    df = pd.DataFrame({"t": t, "V_R": y})
    fit = estimation.estimate(motor, df, ["R"], initial={"R": 0.1})
    assert fit.values["R"] == pytest.approx(motor.values["R"], rel=1e-5)


def test_example_script_runs(tmp_path):
    import runpy

    from conftest import EXAMPLES

    mod = runpy.run_path(os.path.join(EXAMPLES, "estimate_motor.py"))
    motor_fit, robot_fit, caught = mod["main"](str(tmp_path))
    assert (tmp_path / "motor_step.csv").exists() and (tmp_path / "robot_velocity.csv").exists()
    assert motor_fit.identifiable and robot_fit.identifiable
    assert abs(motor_fit.values["R"] - 0.0788) < 4 * motor_fit.stderr["R"]
    assert abs(robot_fit.values["Fc"] - 11.999) < 4 * robot_fit.stderr["Fc"]
    assert any(issubclass(w.category, IdentifiabilityWarning) for w in caught)


def test_a_csv_written_by_to_csv_is_read_back_with_its_units(tmp_path):
    # simulate -> to_csv (units in the header) -> read_measurements -> the same numbers
    s = lg.load_model("rlc_series")
    r = lg.simulate(s, 0.02, n_points=41)
    path = tmp_path / "run.csv"
    r.to_csv(str(path))
    assert path.read_text().splitlines()[0] == "t [s],i_L [A],V_C [V]"
    m = estimation.read_measurements(str(path))
    # (the CSV keeps 12 significant digits)
    np.testing.assert_allclose(m.t, r.t, rtol=1e-11, atol=0)
    np.testing.assert_allclose(m.data["V_C"], r["V_C"], rtol=1e-11, atol=1e-15)
    # a unit that is not the variable's SI unit would be read wrongly: refused, named
    bad = tmp_path / "mv.csv"
    bad.write_text("t [s],V_C [mV]\n0,0\n1,500\n")
    with pytest.raises(lg.AnalysisError, match=r"column 'V_C \[mV\]': the values are read in "
                                                r"SI units, so the unit must be its SI unit 'V'"):
        estimation.read_measurements(str(bad))
    with pytest.raises(lg.AnalysisError, match=r"column 't \[ms\]'"):
        estimation.read_measurements(io.StringIO("t [ms],V_C\n0,0\n1,1\n"))
