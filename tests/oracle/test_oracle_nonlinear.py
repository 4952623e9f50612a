"""The independent cross-check (tests/crosscheck.py) on nonlinear storage,
tracked states and modulated two-ports (issue 17), at random equilibria.

For each system a random operating point is drawn (state values and, where
the equilibrium needs them, the inputs that hold it there), the engine's
operating values of every branch variable are verified to be an
equilibrium of the cross-check's own nonlinear descriptor equations
(:func:`crosscheck.check_equilibrium`), and the engine's linearization
there (:func:`lineargraph.analysis.linearization.linearize`) is compared
with the cross-check's own linearization of the laws: every transfer
function from every input to every branch variable and named state, and
the characteristic polynomial.

Trajectories of both derivations: each system is integrated by
:func:`lineargraph.simulate` (rtol 1e-10) from a start away from
equilibrium, and at 20 points of the trajectory the engine's branch values
(``model.observed``) with their derivatives must satisfy every one of the
cross-check's own nonlinear descriptor equations
(:func:`crosscheck.check_point`: storage laws with their derivatives, the
modulated two-ports' full laws, Kirchhoff's laws), to 1e-9 with the
derivatives from the engine's rhs and, at 3 points, to 1e-5 with the
derivatives from central differences of the trajectory itself (the
engine's rhs is not trusted either).  Planted errors (a wrong cubic
coefficient, a modulated ratio frozen at its start value) are caught.
"""

import math

import numpy as np
import pytest
import sympy as sp
from crosscheck import (Mismatch, check_equilibrium, check_point, compare, engine_rates,
                        operating_values)

import lineargraph as lg
from lineargraph.analysis.linearization import linearize


def duffing(rng):
    s = lg.System("Duffing")
    s.force_source("F", "v"); s.mass("m", "v"); s.damper("c", "v")
    s.nonlinear_spring("k", "v", force="k1*x + k3*x**3")
    vals = {"m": 1.3, "c": 0.4, "k1": 2.0, "k3": 0.7}
    x0 = rng.uniform(-1.5, 1.5)
    return s, {"U_m": 0.0, "x_k": x0}, {"F": 2.0 * x0 + 0.7 * x0 ** 3}, vals


def pendulum(rng):
    s = lg.System("damped pendulum")
    s.torque_source("Ts", "w"); s.inertia("J", "w"); s.rot_damper("B", "w")
    s.track("theta", of="J")
    s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
    s.force_source("Fg", "y")
    vals = {"J": 0.5, "B": 0.2, "L": 0.8}
    th = rng.uniform(-1.2, 1.2)
    return s, {"Omega_J": 0.0, "theta": th}, {"Fg": -3.0, "Ts": 3.0 * 0.8 * math.sin(th)}, vals


def bob(rng):
    s = lg.System("pivot with a dependent bob")
    s.torque_source("Ts", "w"); s.inertia("J", "w"); s.rot_damper("B", "w")
    s.track("theta", of="J")
    s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
    s.mass("mb", "y"); s.force_source("Fg", "y")
    vals = {"J": 0.5, "B": 0.2, "L": 0.8, "mb": 1.1}
    th = rng.uniform(-1.2, 1.2)
    return s, {"Omega_J": 0.0, "theta": th}, {"Fg": -2.5, "Ts": 2.5 * 0.8 * math.sin(th)}, vals


def tank(rng):
    s = lg.System("tank with inflow")
    s.flow_source("Qs", "p")
    s.nonlinear_tank("tank", "p", pressure="c0*V**2 + c1*V")
    s.nonlinear("orifice", "p", domain="fluid", through="Cd*sqrt(a)")
    vals = {"c0": 2.0, "c1": 0.5, "Cd": 0.3}
    V0 = rng.uniform(0.5, 2.0)
    P0 = 2.0 * V0 ** 2 + 0.5 * V0
    return s, {"V_tank": V0}, {"Qs": 0.3 * math.sqrt(P0)}, vals


def inductor(rng):
    s = lg.System("saturating inductor")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    s.nonlinear_inductor("L", "b", current="I0*sinh(lambda_L/lam0)")
    vals = {"R": 3.0, "I0": 0.2, "lam0": 0.5}
    lam = rng.uniform(-1.0, 1.0)
    return s, {"lambda_L": lam}, {"Vs": 3.0 * 0.2 * math.sinh(lam / 0.5)}, vals


def voice_coil(rng):
    # a modulated gyrator whose modulus depends on the coil's tracked position
    s = lg.System("voice coil with position-dependent force constant")
    s.voltage_source("Vs", "e"); s.resistor("R", "e", "e2"); s.inductor("Lc", "e2", "e3")
    s.gyrator("coil", ("e3", "gnd_e"), ("z", "gnd_t"), "G0*(1 + x_d**2)", modulated=True)
    s.mass("mz", "z"); s.spring("kz", "z"); s.damper("d", "z")
    s.track("x_d", of="d")
    vals = {"R": 2.0, "Lc": 0.1, "G0": 1.5, "mz": 0.3, "kz": 4.0, "d": 0.5}
    x0, v0 = rng.uniform(-0.8, 0.8), rng.uniform(-1.0, 1.0)
    # at rest (U = a2 = -G f1 = 0) no current flows, the coil's voltage is Vs
    # and a1 = G f2 makes its force Vs/G(x0), which the spring holds (its force
    # solved from f(x, u) = 0 by _complete)
    return s, {"U_mz": 0.0, "x_d": x0}, {"Vs": v0}, vals


SYSTEMS = [duffing, pendulum, bob, tank, inductor, voice_coil]


def _complete(model, states, inputs, values):
    """The states the draw leaves out (a spring's force), from f(x, u) = 0."""
    missing = [x for x in model.states if x.name not in states]
    if not missing:
        return states
    sub = {sp.Symbol(k): sp.Float(v) for k, v in {**states, **inputs, **values}.items()}
    eqs = [e.xreplace(sub) for e in model.rhs]
    (sol,) = sp.solve([e for e in eqs if e.free_symbols & set(missing)], missing, dict=True)
    return {**states, **{x.name: float(v) for x, v in sol.items()}}


@pytest.mark.parametrize("build", SYSTEMS, ids=[f.__name__ for f in SYSTEMS])
def test_linearization_at_random_equilibria_matches_the_crosscheck(build):
    rng = np.random.default_rng(17)
    for _ in range(3):
        s, states, inputs, vals = build(rng)
        m = s.state_model()
        states = _complete(m, states, inputs, vals)
        point = operating_values(s, m, states, inputs, vals)
        check_equilibrium(s, point, vals)
        lin = linearize(m, states=states, inputs=inputs, params=vals)
        assert compare(s, lin, rng, point=point, values=vals) > 0


def test_the_crosscheck_catches_a_missing_reflected_inertia():
    # the bob's model without the inertia mb N(theta)^2 it reflects onto the pivot
    # (at an equilibrium Omega = 0 the chain-rule term mb N N' Omega^2 linearizes to
    # zero: tests/core/test_modulated.py checks it exactly against Lagrange)
    rng = np.random.default_rng(5)
    s, states, inputs, vals = bob(rng)
    m = s.state_model()
    point = operating_values(s, m, states, inputs, vals)
    states = {**states, "Omega_J": 0.0}
    wrong = m.__class__(**{**m.__dict__, "rhs": (m.rhs[0].xreplace({sp.Symbol("mb"): 0}),
                                                  m.rhs[1])})
    with pytest.raises(Mismatch):
        compare(s, linearize(wrong, states=states, inputs=inputs, params=vals), rng,
                point=point, values=vals)


def test_a_point_that_is_no_equilibrium_is_caught():
    rng = np.random.default_rng(3)
    s, states, inputs, vals = duffing(rng)
    m = s.state_model()
    point = operating_values(s, m, states, {"F": inputs["F"] + 0.5}, vals)
    with pytest.raises(Mismatch, match="no equilibrium"):
        check_equilibrium(s, point, vals)



# ------------------------------------------------------------ trajectories
T_END = 3.0
N_CHECK = 20
#: finite-difference step (s) of the trajectory's own derivative check
H_FD = 1e-3


def _off_equilibrium(build, seed):
    """A system of SYSTEMS with a start away from its equilibrium: the drawn
    state values, each moved by up to 0.3 (the tank's volume stays > 0)."""
    rng = np.random.default_rng(seed)
    s, states, inputs, vals = build(rng)
    m = s.state_model()
    x0 = {k: v + rng.uniform(-0.3, 0.3) for k, v in _complete(m, states, inputs, vals).items()}
    return s, m, x0, inputs, vals


def _trajectory_points(s, m, x0, inputs, vals, fd_at=()):
    """Integrate ``m`` from ``x0`` (rtol 1e-10); at N_CHECK times yield
    ``(t, states, point, rhs_rates)`` and at the times ``fd_at`` also the
    rates from central differences of the trajectory (``fd_rates``)."""
    grid = list(np.linspace(0.1, T_END - 0.1, N_CHECK))
    extra = [t + d for t in fd_at for d in (-H_FD, H_FD)]
    t_eval = sorted(set(grid) | set(fd_at) | set(extra))
    r = lg.simulate(m, T_END, x0=x0, inputs=inputs, params=vals, rtol=1e-10, atol=1e-12,
                    t_eval=t_eval)
    names = [x.name for x in m.states]
    X = {float(t): dict(zip(names, map(float, row))) for t, row in zip(r.t, r.x)}
    sub0 = {sp.Symbol(k): sp.Float(v) for k, v in {**inputs, **vals}.items()}
    f = sp.lambdify(m.states, [e.xreplace(sub0) for e in m.rhs])
    for t in grid + list(fd_at):
        states = X[float(t)]
        xdot = dict(zip(names, map(float, f(*[states[n] for n in names]))))
        point = operating_values(s, m, states, inputs, vals)
        fd = None
        if t in fd_at:
            fd = {n: (X[float(t + H_FD)][n] - X[float(t - H_FD)][n]) / (2 * H_FD) for n in names}
            fd = engine_rates(m, states, inputs, vals, fd)
        yield t, states, point, engine_rates(m, states, inputs, vals, xdot), fd


@pytest.mark.parametrize("build", SYSTEMS, ids=[f.__name__ for f in SYSTEMS])
def test_trajectories_satisfy_the_crosschecks_nonlinear_equations(build):
    s, m, x0, inputs, vals = _off_equilibrium(build, 29)
    n_fd = 0
    for t, states, point, rates, fd in _trajectory_points(s, m, x0, inputs, vals,
                                                          fd_at=(0.75, 1.5, 2.25)):
        check_point(s, point, vals, rates, tol=1e-9)
        if fd is not None:
            # the derivatives of the trajectory itself, not the engine's rhs
            check_point(s, point, vals, fd, tol=1e-5)
            n_fd += 1
    assert n_fd == 3
    # the trajectory does move: the start is no equilibrium
    with pytest.raises(Mismatch, match="no equilibrium"):
        check_equilibrium(s, operating_values(s, m, x0, inputs, vals), vals)


def test_the_trajectory_check_catches_a_wrong_coefficient():
    # the Duffing oscillator's rhs with the cubic coefficient 10 % too large
    s, m, x0, inputs, vals = _off_equilibrium(duffing, 29)
    k3 = sp.Symbol("k3")
    wrong = m.__class__(**{**m.__dict__, "rhs": tuple(e.xreplace({k3: 1.1 * k3}) for e in m.rhs)})
    with pytest.raises(Mismatch, match="law of m"):
        for t, states, point, rates, fd in _trajectory_points(s, wrong, x0, inputs, vals):
            check_point(s, point, vals, rates)


def test_the_trajectory_check_catches_a_frozen_modulated_ratio():
    # the pendulum's model with its ratio L*sin(theta) frozen at the start's value
    s, m, x0, inputs, vals = _off_equilibrium(pendulum, 29)
    th = sp.Symbol("theta")
    freeze = {sp.sin(th): sp.sin(sp.Float(x0["theta"])), sp.cos(th): sp.cos(sp.Float(x0["theta"]))}
    wrong = m.__class__(**{**m.__dict__,
                           "rhs": tuple(e.subs(freeze) for e in m.rhs),
                           "observed": {k: sp.sympify(e).subs(freeze)
                                        for k, e in m.observed.items()}})
    # the frozen model is consistent at the start (theta = theta0) ...
    point0 = operating_values(s, wrong, x0, inputs, vals)
    check_point(s, point0, vals, engine_rates(wrong, x0, inputs, vals, dict(zip(
        [x.name for x in wrong.states], [float(e.xreplace({sp.Symbol(k): v for k, v in
                                                         {**x0, **inputs, **vals}.items()}))
                                         for e in wrong.rhs]))))
    # ... and not along its trajectory: the full law a1 = N(theta) a2 fails
    with pytest.raises(Mismatch, match="law of arm"):
        for t, states, point, rates, fd in _trajectory_points(s, wrong, x0, inputs, vals):
            check_point(s, point, vals, rates)
