"""Numerical robustness: every case simulates or fails with a clear error,
and never hangs.

Cases: a stiff model (time constants 1e-7 s and 1 s), a model whose
parameters span twelve orders of magnitude, near-singular dependent
storage (a gear ratio near zero, and exactly zero), a Coulomb friction
element started exactly at zero velocity (hybrid stick-slip, and the
same friction as a plain ``sign`` law, which chatters), plus the user's
bounds on steps and wall time: each :class:`SimulationError` must say
which bound was hit.  Every test also measures its own wall time.
"""

import time

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.exceptions import ParameterError, SimulationError
from systems import free_mass, gear_two_inertias, mass_damper

WALL = 30.0  # no test case may take longer than this (s)


def timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    try:
        return fn(*args, **kwargs), time.perf_counter() - t0
    finally:
        assert time.perf_counter() - t0 < WALL, "took too long: something nearly hung"


def stiff():
    s = lg.System("stiff RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R1", "a", "b", 1e-3); s.capacitor("C1", "b", value=1e-4)  # tau = 1e-7 s
    s.resistor("R2", "b", "c", 1.0); s.capacitor("C2", "c", value=1.0)    # tau = 1 s
    return s


def test_stiff_model_simulates_with_an_implicit_method():
    r, wall = timed(lg.simulate, stiff(), 5.0, rtol=1e-6, atol=1e-9)
    assert r.status == "finished" and r.method in ("Radau", "BDF", "LSODA")
    assert r["V_C2"][-1] == pytest.approx(1 - np.exp(-5.0), rel=1e-3)


def test_stiff_model_on_an_explicit_method_hits_the_step_bound():
    with pytest.raises(SimulationError, match="max_steps"):
        timed(lg.simulate, stiff(), 5.0, method="RK45", max_steps=2000)


def test_wall_time_bound_is_honoured_and_named():
    t0 = time.perf_counter()
    with pytest.raises(SimulationError, match="max_wall_time"):
        lg.simulate(stiff(), 5.0, method="RK45", max_steps=10**9, max_wall_time=0.3)
    assert time.perf_counter() - t0 < 10.0


def wide_range():
    """Parameters from 1e-6 to 1e6: a light stiff mass on a soft spring."""
    s = lg.System("twelve decades")
    s.force_source("F", "v1", value=1.0)
    s.mass("m1", "v1", value=1e-6); s.spring("k1", "v1", "v2", value=1e6)
    s.damper("b1", "v1", "v2", value=1.0)
    s.mass("m2", "v2", value=1e6 * 1e-3); s.spring("k2", "v2", value=1e-6 * 1e3)
    s.damper("b2", "v2", value=1e-3)
    return s


def test_parameters_spanning_twelve_orders_of_magnitude():
    s = wide_range()
    vals = [v for k, v in s.values.items() if k != "F"]
    assert max(vals) / min(vals) >= 1e12
    m = s.state_model()
    A = np.array(m.A.xreplace({p: s.values[p.name] for p in m.parameters}), dtype=float)
    assert np.all(np.linalg.eigvals(A).real < 0)
    try:
        r, wall = timed(lg.simulate, s, 100.0, rtol=1e-6, atol=1e-12, max_wall_time=3.0)
    except SimulationError as exc:
        assert "max_steps" in str(exc) or "max_wall_time" in str(exc)
    else:
        assert r.status == "finished" and np.all(np.isfinite(r.x))
    r, wall = timed(lg.simulate, s, 100.0, method="Radau", rtol=1e-6, atol=1e-12,
                    max_wall_time=20.0)
    assert r.status == "finished" and np.all(np.isfinite(r.x))
    assert r["U_m2"][-1] == pytest.approx(r.branch("F_b2")[-1] / 1e-3, rel=1e-6)


def test_twelve_decades_get_an_implicit_method_automatically():
    s = wide_range()
    m = s.state_model()
    A = np.array(m.A.xreplace({p: s.values[p.name] for p in m.parameters}), dtype=float)
    from lineargraph.sim.driver import choose_method

    assert choose_method(A, 100.0)[0] in ("Radau", "BDF", "LSODA")


def gear(n):
    return gear_two_inertias(Ts=1.0, J1=1e-3, B1=1e-2, n=n, J2=1e-3, B2=1e-2,
                             name="gear ratio near zero")


@pytest.mark.parametrize("n", [1e-3, 1e-6, 1e-9])
def test_near_singular_dependent_storage(n):
    s = gear(n)
    m = s.state_model()
    assert m.order == 1 and m.tree.dependent  # J1 and J2 tied by the gear
    try:
        r, wall = timed(lg.simulate, s, 1.0, max_wall_time=20.0)
    except SimulationError as exc:
        assert "max_steps" in str(exc) or "max_wall_time" in str(exc) or "solver" in str(exc)
        return
    assert r.status == "finished" and np.all(np.isfinite(r.x))
    # the motor speed Omega_J1 = n * Omega_J2 stays finite
    assert np.all(np.isfinite(r.branch("Omega_J1")))


def test_gear_ratio_exactly_zero_is_a_clear_error():
    with pytest.raises(ParameterError, match="'gear'.*zero"):
        gear(0.0)


def friction_block():
    # F = 1 is below the breakaway force: it must stick
    s = mass_damper(F=1.0, m=1.0, b=0.1, name="block with Coulomb friction")
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0)
    return s


def test_friction_started_exactly_at_zero_velocity_sticks():
    r, wall = timed(lg.simulate, friction_block(), 2.0, x0=[0.0], max_wall_time=20.0)
    assert r.status == "finished"
    assert np.max(np.abs(r["U_m"])) == 0.0


def test_friction_started_at_zero_velocity_breaks_away():
    s = friction_block()
    r, wall = timed(lg.simulate, s, 2.0, x0=[0.0], inputs={"F": 5.0}, max_wall_time=20.0)
    assert r.status == "finished" and r["U_m"][-1] > 0


def test_thesis_robot_with_friction_starts_at_rest():
    import os

    path = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "models",
                        "eversion_robot.py")
    s = lg.load_model(path, "corrected")
    try:
        r, wall = timed(lg.simulate, s, 0.05, max_wall_time=20.0, max_steps=200_000)
    except SimulationError as exc:
        assert "max_steps" in str(exc) or "max_wall_time" in str(exc)
        return
    assert r.status == "finished" and np.all(np.isfinite(r.x))


def test_sign_friction_law_at_zero_velocity_fails_clearly_or_finishes():
    """Coulomb friction written as a plain law ``Fc*sign(a)``: the right-hand
    side jumps at zero velocity and an explicit solver chatters.  With a
    small step bound it must stop with an error naming the bound."""
    s = free_mass(F=1.0, m=1.0, name="sign friction")
    s.nonlinear("fr", "v", domain="translational", through="Fc*sign(a)", values={"Fc": 2.0})
    try:
        r, wall = timed(lg.simulate, s, 5.0, x0=[0.0], method="RK45", max_steps=5000,
                        max_wall_time=20.0)
    except SimulationError as exc:
        assert "max_steps" in str(exc) or "max_wall_time" in str(exc)
    else:
        assert r.status == "finished" and np.max(np.abs(r["U_m"])) < 1e-3


@pytest.mark.parametrize("kwargs,match,error", [
    (dict(max_steps=0), "max_steps", SimulationError),
    (dict(max_steps=1.5), "max_steps", SimulationError),
    (dict(max_wall_time=-1.0), "max_wall_time", SimulationError),
    (dict(max_wall_time=float("nan")), "max_wall_time", SimulationError),
    (dict(method="Euler"), "method", SimulationError),
    (dict(colour="red"), "colour", lg.ArgumentError),
])
def test_bad_bounds_are_clear_errors(kwargs, match, error):
    with pytest.raises(error, match=match):
        lg.simulate(stiff(), 1.0, **kwargs)


def test_derivation_of_a_large_random_stiff_network_is_bounded():
    """Derivation itself never hangs on wide parameter ranges: it is symbolic."""
    s = lg.System("ladder")
    s.voltage_source("Vs", "n0", value=1.0)
    for k in range(1, 9):
        s.resistor(f"R{k}", f"n{k - 1}", f"m{k}", 10.0 ** (-6 + (k % 12)))
        s.inductor(f"L{k}", f"m{k}", f"n{k}", 10.0 ** (6 - (k % 12)))
        s.capacitor(f"C{k}", f"n{k}", value=10.0 ** (-3 + k % 5))
    m, wall = timed(s.state_model)
    assert m.order == 16 and wall < WALL


# issue 12, item 11: inputs that cannot be evaluated, and LSODA with a constant Jacobian
def _rc():
    s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
    return s


@pytest.mark.parametrize("method", [None, "RK45", "LSODA", "Radau", "BDF"])
@pytest.mark.parametrize("u", ["1/t", lambda t: 1 / t])
def test_input_undefined_at_t0_is_a_simulation_error_naming_it(method, u):
    with pytest.raises(SimulationError, match=r"input 'Vs' .*t=0 s"):
        timed(lg.simulate, _rc(), 1.0, inputs={"Vs": u}, method=method)


def test_lsoda_on_the_chapter4_robot_and_a_linear_model():
    from lineargraph.core.io import load_model
    from helpers import model_path

    robot = load_model(model_path("eversion_robot.py"))
    r, _ = timed(lg.simulate, robot, 0.05, method="LSODA")
    ref = lg.simulate(robot, 0.05)
    assert r.status == "finished" and r.method == "LSODA"
    assert np.allclose(r.x[-1], ref.x[-1], rtol=1e-3, atol=1e-6)
    lin, _ = timed(lg.simulate, _rc(), 2.0, method="LSODA", rtol=1e-8, atol=1e-10)
    assert abs(lin["V_C"][-1] - (1 - np.exp(-2.0))) < 1e-6
