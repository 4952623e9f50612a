"""Energy checks on simulated trajectories of passive systems.

For an RLC ladder, a mass-spring-damper chain with a gear (and so a
dependent inertia) and a fluid-mechanical system with a piston:

* Tellegen: the powers ``a*f`` of all branches, from ``model.observed``,
  sum to zero at random states and inputs;
* balance: integrating the state equations together with the dissipated
  power (``a*f`` of the D-type branches) and the supplied power (``-a*f``
  of the sources) gives ``stored(t) - stored(0) + dissipated(t) =
  supplied(t)`` to the solver tolerance (scipy ``solve_ivp`` on the
  lambdified right-hand side, rtol 1e-10);
* with every source at zero the stored energy of a trajectory of
  :func:`lineargraph.sim.driver` never increases (to its tolerance).

Stored energy: ``p a^2/2`` for an A-type branch, ``p f^2/2`` for an
inductor or inertance, ``f^2/(2 k)`` for a spring, evaluated on every
storage branch (dependent storage included) from ``model.observed``.
"""

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.classification import t as T

from helpers import energy_balance_error, energy_terms


def rlc_ladder(n=3):
    s = lg.System("RLC ladder")
    s.voltage_source("Vs", "n0")
    for k in range(1, n + 1):
        s.resistor(f"R{k}", f"n{k - 1}", f"m{k}")
        s.inductor(f"L{k}", f"m{k}", f"n{k}")
        s.capacitor(f"C{k}", f"n{k}")
    s.resistor("Rload", f"n{n}")
    return s


def gear_chain():
    s = lg.System("mass-spring-damper chain with a gear")
    s.torque_source("Ts", "w1"); s.inertia("J1", "w1"); s.rot_damper("B1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    s.inertia("J2", "w2")  # dependent: rigidly tied to J1 through the gear
    s.transformer("rack", ("v1", "gnd_t"), ("w2", "gnd_r"), "rho")
    s.mass("m1", "v1"); s.damper("b1", "v1")
    s.spring("k1", "v1", "v2"); s.mass("m2", "v2"); s.damper("b2", "v2", "v3")
    s.spring("k2", "v2", "v3"); s.mass("m3", "v3"); s.spring("k3", "v3")
    s.force_source("Fd", "v3")
    return s


def piston_system():
    s = lg.System("fluid-mechanical system with a piston")
    s.pressure_source("Ps", "p0"); s.fluid_resistance("Rf", "p0", "p1")
    s.fluid_inertance("If", "p1", "p2"); s.fluid_capacitance("Cf", "p2")
    s.piston("pst", ("v", "gnd_t"), ("p2", "gnd_f"), "A")
    s.mass("m", "v"); s.spring("k", "v", "v2"); s.damper("b", "v2"); s.mass("m2", "v2")
    return s


SYSTEMS = [rlc_ladder, gear_chain, piston_system]
IDS = [f.__name__ for f in SYSTEMS]


def _values(s, rng):
    names = sorted(s.parameter_names())
    return {sp.Symbol(n): float(rng.uniform(0.5, 2.0)) for n in names}


@pytest.mark.parametrize("build", SYSTEMS, ids=IDS)
def test_tellegen_branch_powers_sum_to_zero(build):
    s = build()
    m = s.state_model()
    stored, p_diss, p_sup, total = energy_terms(s, m)
    rng = np.random.default_rng(3)
    syms = sorted(total.free_symbols, key=str)
    for _ in range(5):
        point = {x: sp.Float(rng.normal()) for x in syms}
        point.update({p: sp.Float(rng.uniform(0.5, 2)) for p in m.parameters})
        assert abs(float(total.xreplace(point))) < 1e-9
    # and the stored energy changes by exactly supplied minus dissipated power
    dstored = sum(sp.diff(stored, x) * f for x, f in zip(m.states, m.rhs))
    for _ in range(5):
        point = {x: sp.Float(rng.normal()) for x in list(m.states) + list(m.inputs)}
        point.update({p: sp.Float(rng.uniform(0.5, 2)) for p in m.parameters})
        lhs = float(dstored.xreplace(point))
        rhs = float((p_sup - p_diss).xreplace(point))
        assert lhs == pytest.approx(rhs, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("build", SYSTEMS, ids=IDS)
def test_energy_balance_along_a_trajectory(build):
    s = build()
    m = s.state_model()
    rng = np.random.default_rng(7)
    vals = _values(s, rng)
    u_of_t = {u: (1.0 + k) * sp.sin((1.3 + 0.7 * k) * T) + 0.5 for k, u in enumerate(m.inputs)}
    x0 = rng.normal(size=len(m.states))
    worst, least, *_ = energy_balance_error(s, m, vals, u_of_t, x0, 8.0, rtol=1e-10, atol=1e-12)
    assert least >= -1e-12  # passive: dissipation never negative
    assert worst < 1e-7, worst


@pytest.mark.parametrize("build", SYSTEMS, ids=IDS)
def test_without_sources_stored_energy_never_increases(build):
    s = build()
    m = s.state_model()
    rng = np.random.default_rng(11)
    vals = {p.name: v for p, v in _values(s, rng).items()}
    zero = {u.name: 0.0 for u in m.inputs}
    x0 = list(rng.normal(size=m.order))
    r = lg.simulate(m, 10.0, x0=x0, inputs=zero, params=vals, rtol=1e-9, atol=1e-12,
                    max_wall_time=60.0)
    stored, _, _, _ = energy_terms(s, m)
    f = sp.lambdify([list(m.states)], stored.xreplace({sp.Symbol(k): v for k, v in vals.items()})
                    .xreplace({u: 0 for u in m.inputs}), "numpy")
    e = np.array([float(f(r.x[i])) for i in range(len(r.t))])
    assert e[0] > 0
    increase = np.diff(e)
    assert increase.max() <= 1e-7 * e[0], increase.max()
    assert e[-1] < e[0]  # and it does dissipate
