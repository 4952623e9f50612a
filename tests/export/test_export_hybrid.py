"""The description every exporter reads (lineargraph.export.hybrid): its
modes, held states and event logic integrate to lineargraph's own
stick-slip simulation."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import lineargraph as lg
from lineargraph.core.io import load_simulation
from lineargraph.exceptions import ArgumentError, ModelError, ParameterError
from lineargraph.export.hybrid import MAX_FRICTION_ELEMENTS, describe


def integrate(d, t_end, rtol=1e-10, atol=1e-12):
    """Integrate a description the way an exporter's driver does: one state
    vector, the mode's derivatives, its events, ``settle`` at each event."""
    xs = [q.symbol for q in d.states]
    us = [q.symbol for q in d.inputs]
    t = lg.t
    pv = {p.symbol: p.value for p in d.parameters}
    u_of = [sp.lambdify(t, sp.sympify(q.signal).xreplace(pv)) if q.signal is not None
            else (lambda _t, v=q.value: v) for q in d.inputs]

    def fn(exprs, dirs):
        sub = dict(pv)
        sub.update({f.direction: float(dirs.get(f.name, 1.0)) for f in d.friction})
        return sp.lambdify([t, xs, us], [sp.sympify(e).xreplace(sub) for e in exprs])

    def u(tt):
        return [float(g(tt)) for g in u_of]

    x = np.array([q.value for q in d.states], dtype=float)
    stuck, dirs = set(), {}
    if d.is_hybrid:
        m0 = d.mode()
        for f in d.friction:
            v = float(fn([m0.velocity[f.name]], {})(0.0, x, u(0.0))[0])
            if v == 0.0:
                stuck.add(f.name)
            else:
                dirs[f.name] = math.copysign(1.0, v)
        stuck, dirs, x = d.settle(0.0, x, u(0.0), stuck, dirs)
    T, X, events, t0 = [0.0], [np.array(x)], [], 0.0
    while t0 < t_end:
        mode = d.mode(stuck)
        f = fn(mode.derivatives, dirs)
        evs = []
        for ev in d.events(stuck, dirs):
            g = fn([ev.indicator], dirs)

            def e(tt, y, g=g):
                return g(tt, y, u(tt))[0]
            e.terminal, e.direction = True, ev.direction
            evs.append((e, ev))
        sol = solve_ivp(lambda tt, y: f(tt, y, u(tt)), (t0, t_end), x, method="Radau",
                        rtol=rtol, atol=atol, events=[e for e, _ in evs] or None,
                        dense_output=True)
        T.extend(sol.t[1:])
        X.extend(sol.y.T[1:])
        hit = [(te[0], i) for i, te in enumerate(sol.t_events or []) if len(te)]
        if not hit:
            break
        te, i = min(hit)
        ev = evs[i][1]
        events.append((float(te), ev.element, ev.kind))
        new_stuck, new_dirs = set(stuck), dict(dirs)
        if ev.kind == "stop":
            new_stuck.add(ev.element)
        else:
            new_stuck.discard(ev.element)
            new_dirs[ev.element] = 1.0 if ev.kind == "break+" else -1.0
        stuck, dirs, x = d.settle(te, sol.sol(te), u(te), new_stuck, new_dirs)
        t0 = float(te)
        x = np.array(x)
    return np.array(T), np.array(X), events


def test_the_thesis_robot_description_integrates_to_lineargraphs_stick_slip():
    obj = load_simulation("eversion_robot")
    d = describe(obj)
    assert [q.name for q in d.states] == ["i_L", "U_m_ac", "F_K", "U_m_ge"]
    assert [f.name for f in d.friction] == ["Fc"]
    stuck = d.mode({"Fc"})
    assert dict(stuck.held) == {sp.Symbol("U_m_ge"): 0}
    A, Ps, F_K, Fc_static = sp.symbols("A Ps F_K Fc_static")
    assert stuck.force["Fc"] == A * Ps + F_K
    ev = {e.kind: e for e in d.events({"Fc"})}
    assert ev["break+"].indicator == A * Ps + F_K - Fc_static and ev["break+"].direction == 1
    assert ev["break-"].indicator == A * Ps + F_K + Fc_static and ev["break-"].direction == -1
    assert ev["break+"].guard == Fc_static - A * Ps - F_K and ev["break-"].guard == ev["break-"].indicator
    # a held state's derivative is zero, the others the stuck model's
    assert stuck.derivatives[3] == 0
    t_end = 0.05
    T, X, events = integrate(d, t_end)
    r = lg.simulate(obj, t_end, rtol=1e-10, atol=1e-12, method="Radau")
    ours = [(tt, lab) for tt, lab in r.events]
    assert len(events) == len(ours) > 0
    for (te, _, kind), (tr, lab) in zip(events, ours):
        assert abs(te - tr) < 1e-7, (te, tr, lab)
        assert ("stops" in lab) == (kind == "stop")
    for j, name in enumerate(q.name for q in d.states):
        ref = np.interp(T, r.t, r[name])
        scale = max(np.ptp(r[name]), 1e-300)
        assert np.max(np.abs(X[:, j] - ref)) / scale < 1e-4, name


def two_blocks():
    """Two masses coupled by a damper, each with friction to the ground,
    driven by a sine: four modes."""
    s = lg.System("two blocks")
    s.force_source("F", "v1", value="3*sin(2*t)")
    s.mass("m1", "v1", value=1.0)
    s.mass("m2", "v2", value=0.5)
    s.spring("k", "v1", value=4.0)
    s.damper("b", "v1", "v2", value=0.3)
    lg.friction.attach(s, "Fg", "v1", Fc=0.5, Fs=0.8)
    lg.friction.attach(s, "Fr", "v2", Fc=0.2, Fs=0.3)
    return s


def test_two_friction_elements_four_modes():
    s = two_blocks()
    d = describe(s)
    assert sorted(map(sorted, d.modes)) == [[], ["Fg"], ["Fg", "Fr"], ["Fr"]]
    U1, U2 = sp.symbols("U_m1 U_m2")
    assert dict(d.mode({"Fr"}).held) == {U2: 0}
    assert dict(d.mode({"Fg", "Fr"}).held) == {U1: 0, U2: 0}
    ev = d.events({"Fg"}, {"Fr": -1.0})
    assert [(e.element, e.kind, e.direction) for e in ev] == [
        ("Fg", "break+", 1), ("Fg", "break-", -1), ("Fr", "stop", 1)]
    # the description integrates to lineargraph's simulation, events and all
    t_end = 6.0
    T, X, events = integrate(d, t_end)
    r = lg.simulate(s, t_end, rtol=1e-10, atol=1e-12, method="Radau")
    assert len(events) == len(r.events) >= 4
    for (te, _, _), (tr, _) in zip(events, r.events):
        assert abs(te - tr) < 1e-6
    for jx, q in enumerate(d.states):
        ref = np.interp(T, r.t, r[q.name])
        assert np.max(np.abs(X[:, jx] - ref)) / max(np.ptp(r[q.name]), 1e-300) < 1e-4, q.name


def test_a_held_state_that_moves_follows_the_chain_rule():
    """Friction between two moving bodies: stuck, block 2 moves with block 1,
    so its held velocity is block 1's, and its derivative is block 1's."""
    s = lg.System("carried block")
    s.force_source("F", "v1", value="3*sin(2*t)")
    s.mass("m1", "v1", value=1.0)
    s.mass("m2", "v2", value=0.5)
    s.damper("b", "v1", value=0.3)
    lg.friction.attach(s, "Fr", "v2", "v1", Fc=0.4, Fs=0.6)
    d = describe(s)
    stuck = d.mode({"Fr"})
    (h, g), = stuck.held.items()
    names = [q.symbol for q in d.states]
    assert {h, g} == set(sp.symbols("U_m1 U_m2"))
    assert sp.simplify(stuck.derivatives[names.index(h)] - stuck.derivatives[names.index(g)]) == 0
    t_end = 6.0
    T, X, events = integrate(d, t_end)
    r = lg.simulate(s, t_end, rtol=1e-10, atol=1e-12, method="Radau")
    assert len(events) == len(r.events) >= 3
    for (te, _, _), (tr, _) in zip(events, r.events):
        assert abs(te - tr) < 1e-6


def test_a_held_state_driven_by_an_input_is_refused():
    # block 1 is moved by a velocity source; block 2 stuck to it would follow the input
    s = lg.System("driven"); s.velocity_source("Vd", "v1", value=1.0)
    s.mass("m2", "v2", value=1.0); s.damper("b2", "v2", value=0.1)
    lg.friction.attach(s, "Fr", "v2", "v1", Fc=0.2, Fs=0.3)
    with pytest.raises(ModelError, match="held at .*Vd.*input"):
        describe(s)


def test_inputs_params_and_start_values():
    s = lg.System("RC"); s.voltage_source("Vs", "a", value="V0*sin(w*t)")
    s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    s.set_values(V0=2.0, w=10.0)
    d = describe(s, params={"R": 500.0}, x0={"V_C": 0.5})
    assert {p.name: p.value for p in d.parameters} == {"C": 1e-6, "R": 500.0, "V0": 2.0, "w": 10.0}
    (vs,) = d.inputs
    assert vs.value is None and vs.signal == sp.Symbol("V0") * sp.sin(sp.Symbol("w") * lg.t)
    assert d.states[0].value == 0.5
    d2 = describe(s, inputs={"Vs": 3.0})
    assert d2.inputs[0].value == 3.0 and d2.inputs[0].signal is None
    assert "V0" not in {p.name for p in d2.parameters}


def test_bad_input_is_named():
    s = lg.System("RC"); s.voltage_source("Vs", "a")
    s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b")
    with pytest.raises(ParameterError, match="C"):
        describe(s, inputs={"Vs": 1.0})  # C has no value
    s.set_values(C=1e-6)
    with pytest.raises(ModelError, match="input 'Vs' has no value"):
        describe(s)
    with pytest.raises(ModelError, match="input 'Vs' is a Python function"):
        describe(s, inputs={"Vs": lambda t: 1.0})
    with pytest.raises(ModelError, match="unknown input.*'Vx'"):
        describe(s, inputs={"Vx": 1.0})
    with pytest.raises(ParameterError, match="Rx"):
        describe(s, inputs={"Vs": 1.0}, params={"Rx": 1.0})
    with pytest.raises(ParameterError, match="'R'"):
        describe(s, inputs={"Vs": 1.0}, params={"R": float("nan")})
    with pytest.raises(ModelError, match="x0 names unknown state.*V_X"):
        describe(s, inputs={"Vs": 1.0}, x0={"V_X": 1.0})
    with pytest.raises(ArgumentError):
        describe("not a model")


def test_too_many_friction_elements_are_refused():
    s = lg.System("many")
    s.force_source("F", "v0", value=1.0)
    for i in range(MAX_FRICTION_ELEMENTS + 1):
        s.mass(f"m{i}", f"v{i}", value=1.0)
        if i:
            s.spring(f"k{i}", f"v{i - 1}", f"v{i}", value=1.0)
        lg.friction.attach(s, f"F{i}", f"v{i}", Fc=0.1, Fs=0.2)
    with pytest.raises(ModelError, match=f"{MAX_FRICTION_ELEMENTS + 1} friction elements"):
        describe(s)


def test_units_of_energy_variable_and_tracked_states_come_from_their_branches():
    # V_tank is a volume (m^3), not a voltage as its name's letter would say;
    # the tracked integral of the tank's pressure is a pressure momentum (Pa*s)
    s = lg.System("tank with inflow")
    s.flow_source("Qs", "p", value=0.3)
    s.nonlinear_tank("tank", "p", pressure="c0*V**2 + c1*V", values={"c0": 2.0, "c1": 0.5})
    s.nonlinear("orifice", "p", domain="fluid", through="Cd*sqrt(a)", values={"Cd": 0.3})
    s.track("Gamma_p", of="tank")
    d = describe(s, outputs=["P_tank"], x0={"V_tank": 1.0})
    assert {q.name: q.unit for q in d.states} == {"V_tank": "m^3", "Gamma_p": "Pa*s"}
    assert {q.name: q.unit for q in d.outputs} == {"P_tank": "Pa"}
    assert {q.name: q.unit for q in d.inputs} == {"Qs": "m^3/s"}
    # the simulation result says the same (one rule: sim.result.signal_unit)
    r = lg.simulate(s, 0.5, x0={"V_tank": 1.0})
    assert [r.unit(q.name) for q in d.states] == ["m^3", "Pa*s"]
