"""Parameter sweeps, Monte Carlo, local sensitivities and the Dask backend
(issue 7)."""

import os

import numpy as np
import pytest

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph import studies
from lineargraph.exceptions import AnalysisError, ParameterError

from conftest import MODELS
from systems import free_mass


@pytest.fixture(scope="module")
def motor():
    # the package's default tree (state Omega_J2; the file asks for the thesis' U_m)
    return lg.load_model(os.path.join(MODELS, "dc_motor_rack_pinion.py")).state_model(
        outputs=["i_L", "U_m"], keep_in_tree=[])


def test_sweep_matches_per_set_analysis(motor):
    grid = {"R": np.linspace(0.05, 0.12, 4), "Kt": [0.01, 0.0137, 0.02], "B": [0.1, 0.2]}
    t = np.linspace(0, 0.3, 301)
    r = studies.sweep(motor, grid, ["eigenvalues", "dc_gain", "step", "settling_time",
                                    "overshoot", "min_damping", "frequency_response"],
                      input="Vs", t=t, omega=[1.0, 100.0], chunk_size=5, progress=False)
    assert r.n == 24
    assert r["eigenvalues"].shape == (24, 2) and r["step"].shape == (24, 301, 2)
    for i in (0, 7, 23):
        vals = {k: r.parameters[k][i] for k in grid}
        md = an.modes(motor, vals)
        assert np.allclose(r["eigenvalues"][i], md.eigenvalues)
        assert np.allclose(r["dc_gain"][i], an.steady_state_gain(motor, params=vals))
        step = an.step_response(motor, "Vs", None, t, params=vals)
        assert np.allclose(r["step"][i], step.y, rtol=1e-9, atol=1e-12 * np.abs(step.y).max())
        info = an.step_info(t, step.y[:, 1])
        assert r["settling_time"][i, 1] == pytest.approx(info["settling_time"])
        assert r["overshoot"][i, 1] == pytest.approx(info["overshoot"], abs=1e-9)
        fr = an.frequency_response(motor, [1.0, 100.0], params=vals)
        assert np.allclose(r["frequency_response"][i], fr.H)
    # the first name varies slowest
    assert list(r.parameters["R"][:6]) == [0.05] * 6


def test_batched_metrics_equal_the_scalar_ones_exactly(motor):
    """One implementation: a sweep and the scalar analysis calls give identical numbers."""
    t = np.linspace(0, 0.3, 101)
    w = [1.0, 50.0, 2000.0]
    grid = {"R": [0.05, 0.0788, 0.12]}
    r = studies.sweep(motor, grid, ["eigenvalues", "min_damping", "spectral_abscissa",
                                    "dc_gain", "frequency_response", "step", "final_value",
                                    "rise_time", "settling_time", "overshoot"],
                      input="Vs", t=t, omega=w, progress=False)
    for i, R in enumerate(grid["R"]):
        vals = {"R": R}
        md = an.modes(motor, vals)
        assert np.array_equal(r["eigenvalues"][i], md.eigenvalues)
        assert r["min_damping"][i] == md.damping_ratios.min()
        assert r["spectral_abscissa"][i] == md.eigenvalues.real.max()
        assert np.array_equal(r["dc_gain"][i], an.steady_state_gain(motor, params=vals))
        assert np.array_equal(r["frequency_response"][i],
                              an.frequency_response(motor, w, params=vals).H)
        step = an.step_response(motor, "Vs", None, t, params=vals)
        assert np.array_equal(r["step"][i], step.y)
        for j in range(2):
            info = step.info(j)
            for k in ("final_value", "rise_time", "settling_time", "overshoot"):
                assert r[k][i, j] == info[k], k


def test_sweep_dc_gain_of_a_free_integrator_is_the_analysis_error():
    m = free_mass(F=1.0, m=2.0).state_model()
    with pytest.raises(AnalysisError) as batched:  # was a bare numpy LinAlgError
        studies.sweep(m, {"m": [1.0]}, ["dc_gain"])
    with pytest.raises(AnalysisError) as scalar:
        an.steady_state_gain(m, params={"m": 1.0})
    assert str(batched.value) == str(scalar.value)
    assert "free integrator in U_m" in str(batched.value)
    # the other metrics of that model are fine
    assert studies.sweep(m, {"m": [1.0, 2.0]}, ["spectral_abscissa"])["spectral_abscissa"] \
        .tolist() == [0.0, 0.0]


def test_monte_carlo_reproducible_and_distributions(motor):
    from scipy import stats

    dist = {"R": ("normal", 0.0788, 0.005), "Kt": ("uniform", 0.012, 0.015),
            "B": stats.lognorm(0.2, scale=0.2), "J2": lambda rng, n: rng.uniform(2e-4, 3e-4, n)}
    a = studies.monte_carlo(motor, dist, 500, ["spectral_abscissa"], seed=3)
    b = studies.monte_carlo(motor, dist, 500, ["spectral_abscissa"], seed=3)
    assert np.array_equal(a["spectral_abscissa"], b["spectral_abscissa"])
    assert np.all((a.parameters["Kt"] >= 0.012) & (a.parameters["Kt"] <= 0.015))
    assert np.all(a["spectral_abscissa"] < 0)
    with pytest.raises(AnalysisError, match="unknown distribution"):
        studies.monte_carlo(motor, {"R": ("cauchy", 1, 2)}, 10)


def test_bad_study_input_is_named(motor):
    with pytest.raises(ParameterError, match="no parameter.*Rx"):
        studies.sweep(motor, {"Rx": [1.0]})
    with pytest.raises(AnalysisError, match="unknown metric 'poles'"):
        studies.sweep(motor, {"R": [1.0]}, ["poles"])
    with pytest.raises(AnalysisError, match="needs omega"):
        studies.sweep(motor, {"R": [1.0]}, ["frequency_response"])
    with pytest.raises(TypeError, match="bogus"):
        studies.sweep(motor, {"R": [1.0]}, bogus=1)


def test_progress_bar_runs(motor, capsys):
    r = studies.sweep(motor, {"R": np.linspace(0.05, 0.1, 50)}, ["dc_gain"], chunk_size=5,
                      progress=True)
    assert r["dc_gain"].shape == (50, 2, 1)
    assert "lineargraph study" in capsys.readouterr().err


def test_dask_run_gives_the_same_numbers(motor):
    rng = np.random.default_rng(0)
    samples = {"R": 0.0788 * rng.uniform(0.8, 1.2, 300), "B": rng.uniform(0.1, 0.3, 300)}
    metrics = ["eigenvalues", "dc_gain", "settling_time"]
    t = np.linspace(0, 0.3, 101)
    local = studies.evaluate(motor, samples, metrics, input="Vs", t=t, chunk_size=64,
                             progress=False)
    remote = studies.evaluate(motor, samples, metrics, input="Vs", t=t, chunk_size=64,
                              progress=False, dask=True,
                              dask_options=dict(processes=False, n_workers=1,
                                                threads_per_worker=1, dashboard_address=None))
    for k in metrics:
        assert np.array_equal(local[k], remote[k]), k


def test_sensitivities_match_finite_differences(motor):
    t = np.linspace(0, 0.2, 41)
    sens = studies.sensitivities(motor, ["R", "Kt", "B"], t)
    assert sens.S.shape == (41, 2, 3)
    for k, p in enumerate(["R", "Kt", "B"]):
        h = 1e-2 * motor.values[p]  # central: O(h^2), above the integration noise
        up = studies.sensitivities(motor, [p], t, params={p: motor.values[p] + h}).y
        dn = studies.sensitivities(motor, [p], t, params={p: motor.values[p] - h}).y
        fd = (up - dn) / (2 * h)
        assert np.allclose(sens.S[:, :, k], fd, rtol=2e-3, atol=2e-3 * np.abs(fd).max()), p


def test_sensitivity_of_nonlinear_model_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    s = free_mass(F=4.0, m=1.0, name="drag")
    s.nonlinear("drag", "v", domain="translational", through="c*a**2", values={"c": 1.0})
    m = s.state_model(outputs=["U_m"])
    t = np.linspace(0, 10, 21)
    sens = studies.sensitivities(m, ["c", "F"], t)  # F: a constant input
    # at steady state U = sqrt(F/c): dU/dc = -U/(2c), dU/dF = U/(2F)
    assert sens.y[-1, 0] == pytest.approx(2.0, rel=1e-6)
    assert sens["U_m", "c"][-1] == pytest.approx(-1.0, rel=1e-5)
    assert sens["U_m", "F"][-1] == pytest.approx(0.25, rel=1e-5)
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    fig = sens.plot(["dU_m/dc", "dU_m/dF"], ax=ax)
    assert fig is ax.figure and len(ax.get_lines()) == 2
    plt.close(fig)
    with pytest.raises(ParameterError, match="no parameter 'k'"):
        studies.sensitivities(m, ["k"], t)
