"""Session 6 (issue 14): independent attacks on the claim "the same results
as before" of the four changes of the session.

* The integration loop's shortcuts (``stepping.EVENT_BOUNDS``,
  ``stepping.DIRECT_LU``): random friction systems (one to three bodies,
  friction to the ground and between bodies, stiff springs, long
  ``max_step``, every solver), flags on against off: the same events, steps,
  times and states (``==``).
* The affine route of the state equations (``reduction._affine_rhs``):
  random networks of every domain with shared symbols (``symbol=``),
  numeric element values, transformers and gyrators with symbolic, rational,
  negative, power and float ratios, sources in series and in parallel,
  ``outputs=`` and ``keep_in_tree`` requests; the ``srepr`` of the state
  equations, A, B, C, D, the outputs and every observed expression against
  the general route's.
* The System's storage and its networkx view: an attribute written to a
  node's dict through ``s.graph`` is the system's (kept when the view is
  built again, copied, pickled), as it was when ``s.graph`` was the storage;
  random DSL mutations, the view read in between, against the system
  loaded back from its JSON.
* A shared parameter has one value: also a nonlinear law's parameter
  (``values=``) and a modulated two-port's modulus, which were silently
  the last value given.
"""

import pickle
import random

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core import reduction
from lineargraph.exceptions import LineargraphError, ParameterError
from lineargraph.sim import stepping


# --------------------------------------------------------------- 1. stepping
def _friction_system(rng):
    """One to three bodies on springs and dampers, friction on most (to the
    ground or to the body before), springs up to 1e3 (stiff for RK)."""
    s = lg.System("random friction")
    n = int(rng.integers(1, 4))
    nodes = [f"v{i}" for i in range(n)]
    s.force_source("F", nodes[0], value=float(rng.uniform(0.5, 5)))
    n_friction = 0
    for i, v in enumerate(nodes):
        s.mass(f"m{i}", v, value=float(10 ** rng.uniform(-1, 0.5)))
        if rng.random() < 0.7:
            s.spring(f"k{i}", v, value=float(10 ** rng.uniform(0, 3 if rng.random() < 0.3 else 1.5)))
        if i:
            s.spring(f"kc{i}", nodes[i - 1], v, value=float(10 ** rng.uniform(0, 2)))
            if rng.random() < 0.5:
                s.damper(f"bc{i}", nodes[i - 1], v, value=float(10 ** rng.uniform(-1, 1)))
    for i, v in enumerate(nodes):
        if rng.random() < 0.7 or (n_friction == 0 and i == n - 1):
            Fc = float(rng.uniform(0.2, 2))
            other = nodes[i - 1] if i and rng.random() < 0.3 else None
            lg.friction.attach(s, f"Ff{i}", v, other, Fc=Fc, Fs=Fc * float(rng.uniform(1, 1.6)),
                               Bv=float(rng.uniform(0, 0.5)) if rng.random() < 0.5 else 0.0)
            n_friction += 1
    return s


def _options(rng):
    kw = {"t_end": float(rng.uniform(1, 6))}
    r = rng.random()
    if r < 0.25:
        kw["max_step"] = float(rng.uniform(0.5, 5))  # fast oscillations inside one step
    elif r < 0.4:
        kw["max_step"] = 1e-2
    kw["method"] = [None, None, "Radau", "RK45", "BDF", "RK23", "LSODA"][int(rng.integers(7))]
    if kw["method"] is None:
        del kw["method"]
    if rng.random() < 0.3:
        kw["dt"] = kw["t_end"] / 97
    if rng.random() < 0.3:
        kw["rtol"], kw["atol"] = 1e-9, 1e-12
    return kw


def test_friction_runs_are_the_same_with_and_without_the_shortcuts(monkeypatch):
    rng = np.random.default_rng(20261215)
    compared = events = 0
    for trial in range(30):
        s = _friction_system(rng)
        kw = _options(rng)
        with monkeypatch.context() as m:
            m.setattr(stepping, "EVENT_BOUNDS", False)
            m.setattr(stepping, "DIRECT_LU", False)
            try:
                ref = lg.simulate(s, **kw)
            except LineargraphError:  # a friction element between two bodies without mass
                continue
        got = lg.simulate(s, **kw)
        assert got.events == ref.events, (trial, kw)
        assert (got.n_steps, got.nfev, got.njev) == (ref.n_steps, ref.nfev, ref.njev), (trial, kw)
        assert np.array_equal(got.t, ref.t) and np.array_equal(got.x, ref.x), (trial, kw)
        compared += 1
        events += len(ref.events)
    assert compared >= 25 and events >= 20, (compared, events)  # not vacuous


def test_an_event_at_t0_and_one_at_t_end_are_the_same_with_and_without_the_shortcuts(monkeypatch):
    """A block starting stuck exactly at its static limit (the break-away
    level reached at t0) and one whose sliding stops near t_end."""
    def block(F):
        s = lg.System("block")
        s.force_source("F", "v", value=F); s.mass("m", "v", value=1.0)
        lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=1.5)
        return s

    # F = Fs: at the limit from t0; F < Fc from 1 m/s: decelerates at 0.5 m/s^2, stops at 2 s
    for s, t_end, kw in ((block(1.5), 1.0, {"x0": [0.0]}), (block(0.5), 2.0, {"x0": [1.0]}),
                         (block(0.5), 2.0 + 1e-9, {"x0": [1.0], "method": "Radau"})):
        with monkeypatch.context() as m:
            m.setattr(stepping, "EVENT_BOUNDS", False)
            m.setattr(stepping, "DIRECT_LU", False)
            ref = lg.simulate(s, t_end, **kw)
        got = lg.simulate(s, t_end, **kw)
        assert got.events == ref.events and np.array_equal(got.x, ref.x)
        assert np.array_equal(got.t, ref.t)


def _grazing(Fs):
    """A block held by friction, a second body oscillating on a spring
    against it: the stuck force oscillates, with its peak about Fs."""
    s = lg.System("graze")
    s.force_source("F", "v", value=1.0); s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ff", "v", Fc=0.9 * Fs, Fs=Fs)
    s.spring("kc", "v", "w", value=20.0); s.mass("m2", "w", value=0.3)
    s.spring("k2", "w", value=5.0)
    return s


def test_a_stuck_force_grazing_its_limit_is_the_same_with_and_without_the_shortcuts(monkeypatch):
    """The peak of the stuck force (m2 started at 0.2 m/s) read from a run
    that never breaks away; limits within 1e-3 and 1e-12 of it, long and
    short steps, the implicit and explicit solvers."""
    x0 = [0.0, 0.0, 0.2, 0.0]  # (U_m, F_kc, U_m2, F_k2)
    r = lg.simulate(_grazing(1e6), 5.0, x0=x0, dt=1e-3)
    peak = float(np.max(np.abs(r.branch("F_Ff"))))
    assert 1.0 < peak < 2.0  # F = 1 plus the spring's oscillation
    breaks = 0
    for Fs in peak * (1 + np.array([-1e-3, -1e-6, -1e-12, 0.0, 1e-12, 1e-3])):
        for kw in ({}, {"max_step": 2.0}, {"method": "Radau"}, {"method": "RK45", "max_step": 1.0}):
            with monkeypatch.context() as m:
                m.setattr(stepping, "EVENT_BOUNDS", False)
                m.setattr(stepping, "DIRECT_LU", False)
                ref = lg.simulate(_grazing(Fs), 5.0, x0=x0, **kw)
            got = lg.simulate(_grazing(Fs), 5.0, x0=x0, **kw)
            assert got.events == ref.events, (Fs, kw)
            assert np.array_equal(got.t, ref.t) and np.array_equal(got.x, ref.x), (Fs, kw)
            breaks += bool(ref.events)
    assert breaks >= 4  # the limits below the peak break away


# ----------------------------------------------------------- 2. affine route
KINDS = {
    "electrical": dict(A="capacitor", T="inductor", D="resistor", Sa="voltage_source",
                       St="current_source"),
    "translational": dict(A="mass", T="spring", D="damper", Sa="velocity_source",
                          St="force_source"),
    "rotational": dict(A="inertia", T="torsional_spring", D="rot_damper",
                       Sa="angular_velocity_source", St="torque_source"),
    "fluid": dict(A="fluid_capacitance", T="fluid_inertance", D="fluid_resistance",
                  Sa="pressure_source", St="flow_source"),
    "thermal": dict(A="thermal_capacitance", D="thermal_resistance", Sa="temperature_source",
                    St="heat_source"),
}
GROUNDED = {"mass", "inertia", "fluid_capacitance", "thermal_capacitance"}
RATIOS = ["N", "M", "2", "N/M", "2*N", "-N", "1/N", "N**2", "3/2", "N*M", None, "0.5", "-3"]


def _network(rng):
    """A random network: one to three sub-networks of random domains (one to
    three nodes, one or two elements on each, so parallel elements), a
    symbol shared by elements of one kind, numeric values, across sources
    in series with a resistor and through sources between any two nodes,
    joined by transformers and gyrators."""
    s = lg.System("random")
    count = [0]

    def name(p):
        count[0] += 1
        return f"{p}{count[0]}"

    shared = {}
    subs = []
    for i in range(int(rng.integers(1, 4))):
        d = str(rng.choice(sorted(KINDS)))
        K = KINDS[d]
        gnd = f"g{i}"
        s.ground(gnd, d)
        nodes = [gnd]
        for j in range(int(rng.integers(1, 4))):
            n = f"n{i}_{j}"
            other = nodes[int(rng.integers(len(nodes)))]
            nodes.append(n)
            for _ in range(int(rng.integers(1, 3))):
                et = str(rng.choice([k for k in ("A", "T", "D") if k in K]))
                kind = K[et]
                a, b = (n, gnd) if kind in GROUNDED else (n, other)
                kw = {}
                if rng.random() < 0.35:
                    kw["symbol"] = shared.setdefault(kind, name("P"))
                elif rng.random() < 0.4:
                    kw["value"] = float(rng.choice([1.0, 2.5, 0.1, 3.0]))
                getattr(s, kind)(name(et), a, b, **kw)
        for _ in range(int(rng.integers(1 if i == 0 else 0, 3))):
            x, y = rng.choice(len(nodes), 2, replace=False)
            if rng.random() < 0.5:
                mid = name("m")
                getattr(s, K["Sa"])(name("Va"), mid, nodes[y])
                getattr(s, K["D"])(name("Rs"), mid, nodes[x])
            else:
                getattr(s, K["St"])(name("Ft"), nodes[y], nodes[x])
        subs.append(nodes)
    for i in range(1, len(subs)):
        j = int(rng.integers(i))
        p1 = (subs[j][int(rng.integers(1, len(subs[j])))], subs[j][0])
        p2 = (subs[i][int(rng.integers(1, len(subs[i])))], subs[i][0])
        if rng.random() < 0.3:
            p1 = p1[::-1]
        if rng.random() < 0.3:
            p2 = p2[::-1]
        r = RATIOS[int(rng.integers(len(RATIOS)))]
        kw = {"value": 2.0} if r in ("N", "M") and rng.random() < 0.5 else {}
        getattr(s, str(rng.choice(["transformer", "gyrator"])))(name("TP"), p1, p2, r, **kw)
    return s


def _model_key(m):
    d = {"rhs": [sp.srepr(e) for e in m.rhs], "text": str(m), "params": m.parameters,
         "observed": sorted((str(k), sp.srepr(v)) for k, v in dict(m.observed).items()),
         "outputs": [sp.srepr(e) for e in m.output_exprs]}
    if m.is_linear:
        for which in "ABCD":
            M = getattr(m, which)
            d[which] = (sp.srepr(M), str(M._rep.domain))
    return d


def _routes(s, tree, outputs, monkeypatch):
    real = reduction._affine_rhs
    taken = []

    def spy(*args):
        out = real(*args)
        taken.append(out is not None)
        return out

    out = []
    for route in (spy, lambda *args: None):
        monkeypatch.setattr(reduction, "_affine_rhs", route)
        try:
            out.append(_model_key(reduction.state_model(s, tree, outputs=outputs)))
        except LineargraphError as exc:
            out.append(f"{type(exc).__name__}: {exc}")
    monkeypatch.setattr(reduction, "_affine_rhs", real)
    return out, any(taken)


def test_affine_route_is_the_general_route_with_shared_symbols_two_ports_and_requests(monkeypatch):
    rng = np.random.default_rng(14)
    taken = models = 0
    for trial in range(70):
        try:  # (a symbol shared by two-ports whose domains give it two dimensions: refused)
            s = _network(rng)
            tree = s.normal_tree()
            m0 = reduction.state_model(s, tree)
        except LineargraphError:
            continue
        outputs = None
        observed = sorted(str(k) for k in dict(m0.observed))
        if rng.random() < 0.5:
            outputs = sorted({observed[int(i)] for i in rng.integers(0, len(observed), 3)})
        if rng.random() < 0.3:
            try:
                tree = s.normal_tree([list(s.elements)[int(rng.integers(len(s.elements)))]], None)
            except LineargraphError:
                pass
        (fast, general), took = _routes(s, tree, outputs, monkeypatch)
        assert fast == general, (trial, s.to_json())
        taken += took
        models += isinstance(fast, dict)
    assert models >= 30 and taken >= 8, (models, taken)  # both routes compared, not vacuous


# ------------------------------------------------------------- 3. the view
def test_a_node_attribute_written_through_the_view_is_the_systems():
    """As when ``s.graph`` was the storage: kept when a change builds the
    view again, in a copy (independent of it) and through pickle."""
    s = lg.System("view")
    s.resistor("R", "a", "b"); s.capacitor("C", "b")
    s.graph.nodes["a"]["note"] = "terminal"
    s.graph.graph["note"] = 1
    s.graph.edges["a", "b", "R"]["note"] = 2
    s.inductor("L", "b", "c")  # a structural change: the view is built again
    assert s.graph.nodes["a"] == {"domain": "electrical", "note": "terminal"}
    assert s.graph.graph["note"] == 1 and s.graph.edges["a", "b", "R"]["note"] == 2
    c = s.copy()
    assert c.graph.nodes["a"] == {"domain": "electrical", "note": "terminal"}
    c.graph.nodes["a"]["note"] = "changed"
    c.resistor("R2", "c", "a")
    assert s.graph.nodes["a"]["note"] == "terminal" and c.graph.nodes["a"]["note"] == "changed"
    p = pickle.loads(pickle.dumps(s))
    assert p.graph.nodes["a"] == {"domain": "electrical", "note": "terminal"}
    assert p.graph.nodes["b"] == {"domain": "electrical"}
    s.remove("R")  # node a goes with its last branch, its attributes with it
    assert "a" not in s.graph and dict(s.graph.nodes["b"]) == {"domain": "electrical"}
    s.resistor("R", "a", "b")
    assert s.graph.nodes["a"] == {"domain": "electrical"}


def _snapshot(s):
    g = s.graph
    return {"nodes": sorted((str(n), sorted(d.items())) for n, d in g.nodes(data=True)),
            "edges": [(u, v, k, sorted((a, repr(b)) for a, b in d.items()))
                      for u, v, k, d in g.edges(keys=True, data=True)],
            "graph": sorted((k, repr(v)) for k, v in g.graph.items()),
            "elements": [(n, e.kind.name, str(e.param), str(e.value))
                         for n, e in s.elements.items()],
            "branches": list(s.branches), "values": sorted(dict(s.values).items())}


def _base():
    s = lg.System("v")
    s.voltage_source("Vs", "a", value=1.0); s.resistor("R1", "a", "b", value=10.0)
    s.capacitor("C1", "b", value=1e-3); s.inductor("L1", "b", "c", value=0.1)
    s.resistor("R2", "c", symbol="R1")
    s.force_source("F", "v", value=2.0); s.mass("m", "v", value=1.0); s.spring("k", "v", value=4.0)
    s.friction("Ffr", "v", value=0.5, Fs=0.8)
    s.gyrator("G", ("c", "gnd_e"), ("w", "gnd_r"), "Kt"); s.inertia("J", "w", value=0.01)
    return s


def _sub():
    p = lg.System("sub")
    p.port("a", "x", domain="electrical")
    p.resistor("R", "x", "y", value=2.0); p.capacitor("C", "y", value=1e-3)
    return p


MUTATIONS = [
    lambda s: s.remove("R2"), lambda s: s.remove("k"), lambda s: s.remove("G"),
    lambda s: s.set_values(R1=3.0, m=2.0), lambda s: s.set_friction("Ffr", Fs=1.2, Bv=0.1),
    lambda s: s.include(_sub(), "s1", connect={"a": "b"}),
    lambda s: s.include(_sub(), "s2", connect={"a": "c"}, values={"R": 5.0}),
    lambda s: s.track("xm", "m"), lambda s: (s.ground("g2", "electrical"),
                                             s.resistor("R9", "b", "g2")),
    lambda s: s.port("p", "b"), lambda s: s.damper("b9", "v", value=0.3),
    lambda s: s.resistor("R8", "c", "z", value=1.0),
]


def test_the_view_follows_every_mutation_as_the_json_round_trip_sees_it():
    """Random sequences of DSL changes, the view (and a derived model) read
    between them at random: the view, elements and values equal those of the
    system loaded back from its JSON, and of its copy and pickle."""
    checked = 0
    for seed in range(40):
        r = random.Random(seed)
        s = _base()
        for _ in range(r.randint(2, 6)):
            if r.random() < 0.6:
                _snapshot(s)
            if r.random() < 0.3:
                try:
                    s.state_model()
                except LineargraphError:
                    pass
            try:
                MUTATIONS[r.randrange(len(MUTATIONS))](s)
            except LineargraphError:
                continue
            now = _snapshot(s)
            assert now == _snapshot(lg.System.from_json(s.to_json())), seed
            assert now == _snapshot(s.copy()) == _snapshot(pickle.loads(pickle.dumps(s))), seed
            checked += 1
    assert checked >= 100, checked


def test_a_removed_elements_value_goes_with_it_and_the_json_loads():
    """Before: the value of a removed element's parameter stayed, was
    written to the JSON, and loading it failed (unknown parameter)."""
    s = lg.System()
    s.force_source("F", "v", value=2.0); s.mass("m", "v", value=1.0)
    s.spring("k", "v", value=4.0); s.spring("k2", "v", value=3.0, symbol="K")
    s.damper("b", "v", value=0.5, symbol="K2"); s.damper("b2", "v", symbol="K2")
    s.remove("k"); s.remove("k2"); s.remove("b")
    assert dict(s.values) == {"m": 1.0, "K2": 0.5}  # K2 still b2's
    back = lg.System.from_json(s.to_json())
    assert dict(back.values) == dict(s.values) and str(back.state_model()) == str(s.state_model())
    s.spring("k", "v")  # declared again: no stale value
    assert "k" not in s.values


# --------------------------------------------------- 4. one value per symbol
def test_a_nonlinear_laws_parameter_shared_has_one_value():
    s = lg.System()
    s.voltage_source("V", "a")
    s.nonlinear("d1", "a", domain="electrical", through="c*a**3", values={"c": 2.0})
    with pytest.raises(ParameterError, match=r"'d2'.*parameter c is shared with 'd1'.*2, not 3"):
        s.nonlinear("d2", "a", "b", domain="electrical", through="c*a**3", values={"c": 3.0})
    assert "d2" not in s.elements and s.values["c"] == 2.0  # left as it was
    s.nonlinear("d2", "a", "b", domain="electrical", through="c*a**3", values={"c": 2.0})
    assert s.values["c"] == 2.0 and list(s.elements) == ["V", "d1", "d2"]
    # a linear element's parameter used by a law
    s2 = lg.System()
    s2.voltage_source("V", "a"); s2.resistor("R", "a", "b", value=1.0)
    with pytest.raises(ParameterError, match=r"'d1'.*parameter R is shared with 'R'.*1, not 2"):
        s2.nonlinear("d1", "b", domain="electrical", through="R*a**3", values={"R": 2.0})
    assert s2.values["R"] == 1.0 and "d1" not in s2.elements


def test_a_modulated_two_ports_modulus_shared_has_one_value():
    s = lg.System()
    s.voltage_source("V", "a"); s.resistor("R1", "a", "b"); s.capacitor("C1", "b")
    s.transformer("T", ("b", "gnd_e"), ("c", "gnd_e"), "N", modulated=True, value=2.0)
    with pytest.raises(ParameterError, match=r"'T2'.*parameter N is shared with 'T'.*2, not 3"):
        s.transformer("T2", ("c", "gnd_e"), ("d", "gnd_e"), "N", value=3.0)
    assert s.values["N"] == 2.0 and "T2" not in s.elements
    s.transformer("T2", ("c", "gnd_e"), ("d", "gnd_e"), "N", value=2.0)  # the same value: one
    s.resistor("R3", "d")
    assert s.values["N"] == 2.0
    back = lg.System.from_json(s.to_json())  # a saved system with the shared modulus loads
    assert back.values["N"] == 2.0 and str(back.state_model()) == str(s.state_model())
