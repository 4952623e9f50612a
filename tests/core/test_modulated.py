"""Modulated two-ports (MTF, MGY) and displacement states (issue 17).

* A pendulum as an inertia ``J = m L^2`` on the pivot whose angle is a
  tracked state, a modulated transformer from the pivot's angular velocity
  to the bob's vertical velocity (ratio ``L sin(theta)``) and gravity as a
  force source: its linearization has the small-amplitude period
  ``2 pi sqrt(L/g)``, and a large swing from ``theta0`` returns after
  ``4 sqrt(L/g) K(sin(theta0/2))`` (complete elliptic integral,
  ``scipy.special.ellipk`` of the parameter ``m = k^2``), to 1e-6.
* Dependent storage through the modulated transformer: a bob mass on the
  vertical port, dependent on the pivot inertia, gives Lagrange's
  ``(J + m N^2) Omega' + m N N_theta Omega^2 = T`` exactly (the
  ``N_theta`` term from the chain rule over the tracked angle).
* Power conservation of MTF and MGY at every state; energy balance along
  trajectories.
* Bad input: a modulus naming a branch variable, a ratio naming a state
  without ``modulated=True``, a modulus on a storage state the tree makes
  dependent.
"""

import math

import numpy as np
import pytest
import sympy as sp
from helpers import energy_balance_error
from scipy.special import ellipk

import lineargraph as lg
from lineargraph.analysis.linearization import linearize
from lineargraph.exceptions import ElementError, ModelError

MB, L, G = 0.7, 0.9, 9.81
theta, Omega = sp.symbols("theta Omega_J")


def pendulum():
    s = lg.System("pendulum")
    s.inertia("J", "w", value=MB * L ** 2)
    s.track("theta", of="J")
    s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
    s.set_values(L=L)
    s.force_source("Fg", "y", value=-MB * G)  # gravity on the bob, y upwards
    return s


def test_pendulum_state_equations_are_the_classical_ones():
    m = pendulum().state_model()
    assert m.states == (Omega, theta)
    J, Lp, Fg = sp.symbols("J L Fg")
    assert sp.simplify(m.rhs[0] - Fg * Lp * sp.sin(theta) / J) == 0
    assert m.rhs[1] == Omega
    # with J = m L^2 and Fg = -m g: Omega' = -(g/L) sin(theta)
    num = m.rhs[0].xreplace({J: MB * L ** 2, Lp: L, Fg: -MB * G, theta: 0.3})
    assert float(num) == pytest.approx(-(G / L) * math.sin(0.3), rel=1e-12)


def test_pendulum_small_amplitude_period():
    s = pendulum()
    m = s.state_model()
    lin = linearize(m, states={"Omega_J": 0, "theta": 0}, params=dict(s.values))
    A = np.asarray(lin.A.xreplace({sp.Symbol(k): v for k, v in s.values.items()}), dtype=float)
    w = np.linalg.eigvals(A)
    assert np.max(np.abs(w.real)) < 1e-12
    period = 2 * np.pi / np.max(np.abs(w.imag))
    assert period == pytest.approx(2 * np.pi * math.sqrt(L / G), rel=1e-12)


@pytest.mark.parametrize("theta0", [0.4, 2.0, 2.9])
def test_pendulum_large_amplitude_period(theta0):
    s = pendulum()
    T = 4 * math.sqrt(L / G) * ellipk(math.sin(theta0 / 2) ** 2)
    r = lg.simulate(s, T, x0={"Omega_J": 0.0, "theta": theta0}, t_eval=[T / 2, T],
                    rtol=1e-12, atol=1e-13, method="DOP853")
    (w_half, th_half), (w_end, th_end) = r.x
    # at T/2 the bob is at rest at -theta0, at T back at rest at theta0: a period
    # off by dT leaves Omega = Omega' dT/2 with |Omega'| = (g/L) sin(theta0)
    rate = (G / L) * math.sin(theta0)
    assert abs(w_half) / rate < 1e-6 * T and abs(w_end) / rate < 1e-6 * T
    assert th_half == pytest.approx(-theta0, abs=1e-6) and th_end == pytest.approx(theta0,
                                                                                   abs=1e-6)
    # and it is not the small-amplitude period
    assert abs(T - 2 * math.pi * math.sqrt(L / G)) > 1e-3 * T


def test_pendulum_energy_balance():
    s = pendulum()
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items()}
    err, *_ = energy_balance_error(s, m, vals, {sp.Symbol("Fg"): sp.Float(-MB * G)}, [0.0, 2.5],
                                  6.0)
    assert err < 1e-9


def dependent_bob():
    s = lg.System("pivot inertia with a bob mass")
    s.torque_source("Ts", "w")
    s.inertia("J", "w")
    s.track("theta", of="J")
    s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
    s.mass("mb", "y")
    return s


def test_dependent_storage_through_a_modulated_transformer_is_lagrange():
    s = dependent_bob()
    tree = s.normal_tree()
    assert tree.dependent == ("mb",)
    m = s.state_model()
    J, mb, Lp, Ts = sp.symbols("J mb L Ts")
    N = Lp * sp.sin(theta)
    # Lagrange, kinetic energy (J + mb N^2) Omega^2 / 2:
    # (J + mb N^2) Omega' + mb N dN/dtheta Omega^2 = Ts
    hand = (Ts - mb * N * sp.diff(N, theta) * Omega ** 2) / (J + mb * N ** 2)
    assert sp.simplify(m.rhs[0] - hand) == 0
    assert m.rhs[1] == Omega


def test_dependent_bob_energy_balance():
    s = dependent_bob()
    m = s.state_model()
    vals = {sp.Symbol("J"): 0.3, sp.Symbol("mb"): 1.1, sp.Symbol("L"): 0.8}
    err, *_ = energy_balance_error(s, m, vals, {sp.Symbol("Ts"): sp.sin(2 * lg.t)}, [0.4, 1.0],
                                  8.0)
    assert err < 1e-8


def test_modulated_two_ports_conserve_power_at_every_state():
    s = dependent_bob()
    s.voltage_source("Vs", "e")
    s.resistor("R", "e", "e2")
    s.gyrator("coil", ("e2", "gnd_e"), ("z", "gnd_t"), "G0*(1 + theta**2)", modulated=True)
    s.mass("mz", "z")
    m = s.state_model()
    obs = m.observed
    for name in ("arm", "coil"):
        el = s.elements[name]
        power = 0
        for b in el.branches:
            dom = lg.DOMAINS[s.branch(b)[2]["domain"]]
            power += obs[sp.Symbol(dom.across_name(b))] * obs[sp.Symbol(dom.through_name(b))]
        assert sp.simplify(power) == 0, name


def test_mgy_velocity_follows_the_modulated_law():
    # a current source through a modulated gyrator sets the damper's velocity
    s = lg.System("MGY")
    s.current_source("Is", "e")
    s.gyrator("coil", ("e", "gnd_e"), ("z", "gnd_t"), "G0*(1 + x_d**2)", modulated=True)
    s.damper("d", "z")
    s.track("x_d", of="d")
    m = s.state_model(outputs=["U_d", "F_d"])
    x, Is, G0, d = sp.symbols("x_d Is G0 d")
    Gx = G0 * (1 + x ** 2)
    # by hand, node e: the source current Is (from the reference into e) flows
    # through port 1, f1 = Is; port 2: a2 = -G f1 = -G Is, the damper's U_d = a2
    assert sp.simplify(m.output_exprs[0] + Gx * Is) == 0
    assert sp.simplify(m.rhs[0] + Gx * Is) == 0 and m.states == (x,)
    assert sp.simplify(m.output_exprs[1] + d * Gx * Is) == 0


def test_modulated_round_trips_through_json():
    s = dependent_bob()
    back = lg.System.from_json(s.to_json())
    assert back.elements["arm"].modulated
    assert back.to_dict() == s.to_dict()
    assert sp.simplify(back.state_model().rhs[0] - s.state_model().rhs[0]) == 0


# ------------------------------------------------------------------ bad input
def test_a_ratio_naming_a_state_needs_modulated():
    s = lg.System()
    s.inertia("J", "w"); s.track("theta", of="J")
    with pytest.raises(ElementError, match=r"transformer 'arm'.*theta.*tracked state "
                                           r"'theta'.*modulated=True"):
        s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)")


def test_a_modulus_naming_a_branch_variable_is_refused():
    s = lg.System()
    s.inertia("J", "w")
    with pytest.raises(ElementError, match=r"transformer 'arm'.*Omega_J.*inertia 'J'.*"
                                           r"branch variable is none of these"):
        s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*Omega_J", modulated=True)
    # declared the other way round: the element's variable clashes with the modulus
    s = lg.System()
    s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*U_m", modulated=True)
    with pytest.raises(ElementError, match=r"mass 'm'.*U_m.*transformer 'arm'"):
        s.mass("m", "y")


def test_a_modulus_on_a_dependent_storage_state_is_refused():
    s = lg.System()
    s.velocity_source("Us", "a")
    s.spring("k2", "a", "b")
    s.nonlinear_spring("k", "b", force="c*x")
    s.transformer("lever", ("b", "gnd_t"), ("c", "gnd_t"), "1 + x_k**2", modulated=True)
    s.damper("d", "c")
    assert sp.Symbol("x_k") in s.state_model(keep_in_links=["k"]).states
    with pytest.raises(ModelError, match=r"element 'lever': its modulus uses x_k.*'k'.*not a "
                                         r"state"):
        s.state_model(keep_in_tree=["k"])


def test_numeric_fast_path_refuses_a_modulated_two_port():
    s = lg.System()
    s.torque_source("Ts", "w"); s.inertia("J", "w", value=1.0)
    s.transformer("g", ("w", "gnd_r"), ("v", "gnd_t"), "n*Ts", modulated=True)
    s.damper("b", "v", value=1.0); s.set_values(n=2.0)
    with pytest.raises(ModelError, match=r"'g' is a modulated two-port"):
        lg.numeric_state_space(s)


def test_derivation_says_where_the_state_dependent_term_comes_from():
    from lineargraph.teaching.trace import derivation

    s = dependent_bob()
    d = derivation(s, "Omega_J")
    assert sp.simplify(d.final.rhs - s.state_model().rhs[0]) == 0
    why = [st.reason for st in d.steps if "dtheta/dt" in st.reason]
    assert len(why) == 1 and "modulus L*sin(theta) of modulated two-port arm" in why[0]
    t = derivation(s, "theta")
    assert str(t.steps[0].eq) == "Eq(dtheta/dt, Omega_J)"
    assert "tracked state" in t.steps[0].reason


def test_bond_graph_shows_mtf_mgy_and_nonlinear_c():
    s = dependent_bob()
    s.gyrator("gy", ("w", "gnd_r"), ("w2", "gnd_r"), "G0*(1 + theta**2)", modulated=True)
    s.rot_damper("B", "w2")
    s.nonlinear_spring("k", "y", force="k1*x + k3*x**3")
    bg = lg.teaching.bond_graph(s)
    letters = {e.name: e.letter for e in bg.elements.values() if e.source}
    assert letters["arm"] == "MTF" and letters["gy"] == "MGY" and letters["k"] == "C"
    assert bg.elements["C:k"].param == sp.sympify("k1*x_k + k3*x_k**3")
    from lineargraph.teaching.bondgraph import draw_bond_graph

    texts = {t.get_text() for t in draw_bond_graph(bg).axes[0].texts}
    assert {"MTF:arm", "MGY:gy", "C:k"} <= texts
