"""Property-based tests: random networks, derived and cross-checked.

* ``test_valid_networks_match_crosscheck``: random connected multi-domain
  networks (every one-port kind of every domain, transformers, gyrators,
  pistons, dependent storage from parallel capacitors, series inductors
  and storage on both sides of two-ports, several across and through
  sources) are derived by the engine and compared with the independent
  descriptor-system derivation of :mod:`crosscheck` (transfer functions
  from every input to every branch variable and the characteristic
  polynomial, at 3 random complex frequencies and random positive
  parameter values).  When the engine refuses a network (ModelError), the
  cross-check must find it singular or improper (needing an input's
  derivative).
* ``test_malformed_networks_raise_own_errors``: a valid random network
  with one fault injected (across-source loop, through-source cut-set,
  domain mismatch, unknown kind, missing or non-positive value, duplicate
  name, dangling node, two-port joined to itself, bad names, impossible
  tree requests) must raise the expected LineargraphError subclass.
* ``test_wild_networks_never_crash``: graphs built without any care for
  the tree rules (sources anywhere, two-ports anywhere, random edges) must
  either derive a model that the cross-check confirms or raise a
  LineargraphError, and nothing else.

Counts and seed
---------------
Quick default run: 60 valid, 60 malformed and 60 wild examples.  Full
run (``LINEARGRAPH_FULL=1 python -m pytest tests/oracle/test_oracle_properties.py``):
1000 valid, 1000 malformed and 1000 wild examples.  Hypothesis runs with
``derandomize=True`` and no example database, so every run draws the same
examples (hypothesis derives the seed from each test function, so the
examples change only when the test code does); the parameter values and
frequencies of the cross-check come from ``numpy.random.default_rng``
seeded with :data:`SEED` and the example's own size.  The full run does
not shrink failures (each failure prints a DSL reproducer instead), and
every example is bounded by :data:`EXAMPLE_LIMIT` seconds (an engine
that hangs fails the test); examples slower than :data:`SLOW` seconds are
listed in ``STATS["slow"]``, printed by ``test_report_counts`` (run with
``-s``).  ``LINEARGRAPH_PROPLOG=path`` appends each example's time to a file.
"""

import contextlib
import math
import os
import signal
import time

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import crosscheck as cc
import lineargraph as lg
from lineargraph.units import check as units_check
from lineargraph.exceptions import (ArgumentError, ElementError, LineargraphError, ModelError,
                                    ParameterError, TopologyError, TreeError, UnitError)

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")
N_VALID = 1000 if FULL else 60
N_MALFORMED = 1000 if FULL else 60
N_WILD = 1000 if FULL else 60
SEED = 20261213

COMMON = dict(derandomize=True, database=None, deadline=None, print_blob=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.filter_too_much])
if FULL:  # bounded run time: no shrinking (every failure prints its reproducer anyway)
    COMMON["phases"] = (Phase.explicit, Phase.reuse, Phase.generate)

#: a single example taking longer than this (s) is a failure (the engine must not hang)
EXAMPLE_LIMIT = 600
#: examples slower than this (s) are listed in STATS["slow"] (engine performance)
SLOW = 20.0
LOG = os.environ.get("LINEARGRAPH_PROPLOG")


class _Timeout(BaseException):  # not swallowed by a broad ``except Exception``
    pass


@contextlib.contextmanager
def limited(b, what):
    """Fail an example that runs longer than EXAMPLE_LIMIT; log its time."""
    def alarm(signum, frame):
        raise _Timeout()

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(EXAMPLE_LIMIT)
    t0 = time.perf_counter()
    try:
        yield
    except _Timeout:
        raise AssertionError(f"{what}: example took more than {EXAMPLE_LIMIT} s\n{b.code()}") \
            from None
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
        if time.perf_counter() - t0 > SLOW:
            STATS["slow"].append((what, round(time.perf_counter() - t0, 1), len(b.calls)))
        if LOG:
            with open(LOG, "a") as fh:
                fh.write(f"{what} {time.perf_counter() - t0:.3f} {len(b.calls)}\n")

DOMAIN_KINDS = {
    "electrical": dict(A="capacitor", T="inductor", D="resistor"),
    "translational": dict(A="mass", T="spring", D="damper"),
    "rotational": dict(A="inertia", T="torsional_spring", D="rot_damper"),
    "fluid": dict(A="fluid_capacitance", T="fluid_inertance", D="fluid_resistance"),
    "thermal": dict(A="thermal_capacitance", D="thermal_resistance"),
}
GROUNDED = {"mass", "inertia", "fluid_capacitance", "thermal_capacitance"}
GROUND = {"electrical": "gnd_e", "translational": "gnd_t", "rotational": "gnd_r",
          "fluid": "gnd_f", "thermal": "gnd_th"}

#: statistics of the last runs (printed by the report helper)
STATS = {"valid_derived": 0, "valid_refused": 0, "wild_derived": 0, "wild_refused": 0,
         "tf_entries": 0, "slow": []}
REFUSALS = {}


class Builder:
    """Records the DSL calls of a generated network (to print a reproducer)."""

    def __init__(self, name="random"):
        self.s = lg.System(name)
        self.calls = []
        self.n = 0

    def name(self, prefix):
        self.n += 1
        return f"{prefix}{self.n}"

    def __call__(self, method, *args, **kwargs):
        self.calls.append(f"s.{method}({', '.join([repr(a) for a in args] + [f'{k}={v!r}' for k, v in kwargs.items()])})")
        return getattr(self.s, method)(*args, **kwargs)

    def code(self):
        return "s = lg.System()\n" + "\n".join(self.calls)


@st.composite
def subnetwork(draw, b, idx, domain):
    """One connected sub-network of ``domain``: returns its node list
    (ground first)."""
    kinds = DOMAIN_KINDS[domain]
    if idx == 0 or draw(st.booleans()):
        gnd = GROUND[domain]  # sub-networks of one domain may share it
    else:
        gnd = f"g{idx}"
    if gnd != GROUND[domain]:
        b("ground", gnd, domain)
    nodes = [gnd]
    k = draw(st.integers(1, 3))
    for j in range(k):
        n = f"n{idx}_{j}"
        other = draw(st.sampled_from(nodes))
        types = sorted(kinds)
        et = draw(st.sampled_from(types))
        kind = kinds[et]
        if kind in GROUNDED and other != gnd:
            kind = kinds["D"] if draw(st.booleans()) or "T" not in kinds else kinds["T"]
        b(kind, b.name(kind[0].upper()), n, other)
        nodes.append(n)
    # extra passive edges (loops, parallel storage -> dependent storage)
    for _ in range(draw(st.integers(0, 2))):
        u, v = draw(st.lists(st.sampled_from(nodes), min_size=2, max_size=2, unique=True))
        et = draw(st.sampled_from(sorted(kinds)))
        kind = kinds[et]
        if kind in GROUNDED:
            if gnd not in (u, v):
                kind = kinds["D"]
            else:
                u, v = (v, u) if u == gnd else (u, v)
        b(kind, b.name(kind[0].upper()), u, v)
    # no node may be touched by a single branch
    for n in nodes:
        while b.s.graph.degree(n) < 2:
            et = draw(st.sampled_from(sorted(kinds)))
            kind = kinds[et]
            other = gnd if n != gnd else nodes[1]
            a_, z = (n, other) if n != gnd else (other, n)
            if kind in GROUNDED and z != gnd:
                kind = kinds["D"]
            b(kind, b.name(kind[0].upper()), a_, z)
    return nodes


@st.composite
def valid_network(draw, builder=None):
    """A random valid network; ``builder(draw)`` makes the :class:`Builder`
    that records (and may rewrite) its DSL calls (default :class:`Builder`)."""
    b = Builder() if builder is None else builder(draw)
    n_sub = draw(st.integers(1, 3))
    domains = [draw(st.sampled_from(sorted(DOMAIN_KINDS))) for _ in range(n_sub)]
    subs = [draw(subnetwork(b, i, d)) for i, d in enumerate(domains)]
    n_sources = 0
    for i, (d, nodes) in enumerate(zip(domains, subs)):
        for _ in range(draw(st.integers(0, 2))):
            at = draw(st.sampled_from(nodes[1:]))
            if draw(st.booleans()):  # Thevenin: across source in series with a resistor
                ns = b.name("s")
                b("across_source", b.name("Va"), ns, nodes[0], domain=d)
                b(DOMAIN_KINDS[d]["D"], b.name("Rs"), ns, at)
            else:  # Norton: through source with a resistor in parallel
                b("through_source", b.name("Ft"), nodes[0], at, domain=d)
                if draw(st.booleans()):
                    b(DOMAIN_KINDS[d]["D"], b.name("Rp"), at, nodes[0])
            n_sources += 1
    if n_sources == 0:
        d, nodes = domains[0], subs[0]
        b("through_source", b.name("Ft"), nodes[0], nodes[1], domain=d)
    # chain the sub-networks with two-ports
    for i in range(1, n_sub):
        j = draw(st.integers(0, i - 1))
        p1 = (draw(st.sampled_from(subs[j][1:])), subs[j][0])
        p2 = (draw(st.sampled_from(subs[i][1:])), subs[i][0])
        if draw(st.booleans()):
            p1 = p1[::-1]
        which = draw(st.sampled_from(["transformer", "gyrator", "piston"]))
        if which == "piston" and {domains[j], domains[i]} == {"translational", "fluid"}:
            mech, fl = (p1, p2) if domains[j] == "translational" else (p2, p1)
            b("piston", b.name("pst"), mech, fl, b.name("A"))
        elif which == "gyrator":
            b("gyrator", b.name("GY"), p1, p2)
        else:
            b("transformer", b.name("TF"), p1, p2)
    return b


def _rng(b):
    return np.random.default_rng([SEED, len(b.calls), b.n])


@settings(max_examples=N_VALID, **COMMON)
@given(valid_network())
def test_valid_networks_match_crosscheck(b):
    with limited(b, "valid"):
        _valid(b)


def _valid(b):
    try:
        model = b.s.state_model()
    except ModelError as exc:
        kind = cc.classify(b.s, _rng(b))
        assert kind in ("singular", "improper"), (
            f"engine refused a network the cross-check finds regular: {exc}\n{b.code()}")
        STATS["valid_refused"] += 1
        return
    assert model.is_linear
    try:
        STATS["tf_entries"] += cc.compare(b.s, model, _rng(b))
    except cc.Mismatch as exc:
        raise AssertionError(f"{exc}\nreproducer:\n{b.code()}") from None
    STATS["valid_derived"] += 1


# ----------------------------------------------------------------- malformed
FAULTS = ["across_loop", "through_cutset", "domain_mismatch", "unknown_kind", "bad_value",
          "duplicate_name", "dangling_node", "two_port_self", "bad_name", "bad_node",
          "tree_request", "unknown_kwarg", "unknown_parameter", "two_port_domain"]


@st.composite
def malformed(draw):
    b = draw(valid_network())
    fault = draw(st.sampled_from(FAULTS))
    s = b.s
    edges = list(s.graph.edges(keys=True, data=True))
    nodes = sorted(s.graph.nodes)
    u, v, k, d = draw(st.sampled_from(edges))
    dom = d["domain"] or s.graph.nodes[u].get("domain")
    other_dom = draw(st.sampled_from(sorted(set(DOMAIN_KINDS) - {dom})))
    bad_kind = draw(st.sampled_from(["resistr", "capacitance", "diode", "", "Mass"]))
    val = draw(st.sampled_from([0, 0.0, -1.0, -1e-9, float("nan"), float("inf"), True, [1.0],
                                "1.0 furlongs", "3 kg", "-2 ohm", "abc def"]))
    passive = [e for e in edges if e[3]["etype"] in ("A", "T", "D")]
    passive_el = draw(st.sampled_from(passive))[3]["element"]
    which = draw(st.sampled_from(["transformer", "gyrator"]))
    flip = draw(st.booleans())
    bad_name = draw(st.sampled_from(["1R", "R-1", "t", "S", "", "a b", None, 3, "__x",
                                     d["element"]]))
    bad_node = draw(st.sampled_from([1.5, True, ("x",), u, b"x", 2j]))
    srcs = [e for e in edges if e[3]["etype"] in ("SA", "ST")]
    src = draw(st.sampled_from(srcs))

    def act():
        if fault == "across_loop":
            if d["etype"] == "SA":
                s.across_source("extra_sa", u, v, domain=dom)
            else:
                s.across_source("extra_sa1", u, v, domain=dom)
                s.across_source("extra_sa2", v, u, domain=dom)
            s.state_model()
        elif fault == "through_cutset":
            n = "cut_node"
            s.through_source("ts1", u, n, domain=dom)
            s.through_source("ts2", n, v, domain=dom)
            s.state_model()
        elif fault == "domain_mismatch":
            kind = DOMAIN_KINDS[other_dom]["D"]
            s.add(kind, "bad_dom", u, v)
        elif fault == "unknown_kind":
            s.add(bad_kind, "bad_kind", u, v)
        elif fault == "bad_value":
            param = str(s.elements[passive_el].param)
            s.set_values({param: val})
        elif fault == "duplicate_name":
            kind = DOMAIN_KINDS[dom]["D"]
            s.add(kind, d["element"], u, v)
        elif fault == "dangling_node":
            kind = DOMAIN_KINDS[dom]["D"]
            s.add(kind, "dangler", u, "nowhere")
            s.state_model()
        elif fault == "two_port_self":
            p = (u, v)
            getattr(s, which)("tp_self", p, p[::-1] if flip else p)
        elif fault == "bad_name":
            s.add(DOMAIN_KINDS[dom]["D"], bad_name, u, v)
        elif fault == "bad_node":
            s.add(DOMAIN_KINDS[dom]["D"], "badnode", u, bad_node)
        elif fault == "tree_request":
            if src[3]["etype"] == "ST":
                s.state_model(keep_in_tree=[src[2]])
            else:
                s.state_model(keep_in_links=[src[2]])
        elif fault == "unknown_kwarg":
            s.add(DOMAIN_KINDS[dom]["D"], "kw", u, v, colour="red")
        elif fault == "unknown_parameter":
            s.set_values({"no_such_parameter": 1.0})
        elif fault == "two_port_domain":
            s.transformer("tpd", (u, v), (u + "_x", v + "_y"), domains=(other_dom, "electrical"))
    return b, fault, act


@settings(max_examples=N_MALFORMED, **COMMON)
@given(malformed())
def test_malformed_networks_raise_own_errors(case):
    b, fault, act = case
    expected = {"across_loop": TreeError, "through_cutset": TreeError,
                "domain_mismatch": TopologyError, "unknown_kind": ElementError,
                "bad_value": (ParameterError, UnitError), "duplicate_name": ElementError,
                "dangling_node": TopologyError, "two_port_self": TopologyError,
                "bad_name": ElementError, "bad_node": TopologyError, "tree_request": TreeError,
                "unknown_kwarg": ArgumentError, "unknown_parameter": ParameterError,
                "two_port_domain": TopologyError}[fault]
    try:
        act()
    except expected as exc:
        assert str(exc), fault
        return
    except LineargraphError as exc:
        raise AssertionError(f"fault {fault}: {type(exc).__name__} ({exc}), expected "
                             f"{expected}\n{b.code()}") from None
    except Exception as exc:  # noqa: BLE001 - the point of the test
        raise AssertionError(f"fault {fault}: foreign exception {type(exc).__name__}: {exc}\n"
                             f"{b.code()}") from None
    raise AssertionError(f"fault {fault}: no error raised\n{b.code()}")


# ---------------------------------------------------------------------- wild
ALL_ONE_PORTS = sorted({k for d in DOMAIN_KINDS.values() for k in d.values()})


@st.composite
def wild_network(draw):
    """Anything goes: random elements between random nodes of a few
    domains, sources and two-ports anywhere."""
    b = Builder("wild")
    n_ops = draw(st.integers(1, 12))
    pool = {d: [GROUND[d], f"{d[:2]}1", f"{d[:2]}2"] for d in DOMAIN_KINDS}
    doms = draw(st.lists(st.sampled_from(sorted(DOMAIN_KINDS)), min_size=1, max_size=3,
                         unique=True))
    for _ in range(n_ops):
        d = draw(st.sampled_from(doms))
        u, v = draw(st.lists(st.sampled_from(pool[d]), min_size=2, max_size=2, unique=True))
        op = draw(st.sampled_from(["one", "one", "one", "sa", "st", "tf", "gy"]))
        try:
            if op == "one":
                kind = draw(st.sampled_from(sorted(DOMAIN_KINDS[d].values())))
                b(kind, b.name("x"), u, v)
            elif op == "sa":
                b("across_source", b.name("ua"), u, v, domain=d)
            elif op == "st":
                b("through_source", b.name("ut"), u, v, domain=d)
            else:
                d2 = draw(st.sampled_from(doms))
                u2, v2 = draw(st.lists(st.sampled_from(pool[d2]), min_size=2, max_size=2,
                                       unique=True))
                b("transformer" if op == "tf" else "gyrator", b.name("tp"), (u, v), (u2, v2))
        except LineargraphError:
            b.calls.append("# ^ raised a LineargraphError")
    return b


@settings(max_examples=N_WILD, **COMMON)
@given(wild_network())
def test_wild_networks_never_crash(b):
    with limited(b, "wild"):
        _wild(b)


def _wild(b):
    try:
        model = b.s.state_model()
    except (ModelError, TreeError, TopologyError, ElementError, ParameterError) as exc:
        if isinstance(exc, ModelError):
            kind = cc.classify(b.s, _rng(b))
            assert kind in ("singular", "improper"), (
                f"engine refused a network the cross-check finds regular: {exc}\n{b.code()}")
        STATS["wild_refused"] += 1
        REFUSALS[type(exc).__name__] = REFUSALS.get(type(exc).__name__, 0) + 1
        return
    except Exception as exc:  # noqa: BLE001
        raise AssertionError(f"foreign exception {type(exc).__name__}: {exc}\n{b.code()}") from None
    try:
        STATS["tf_entries"] += cc.compare(b.s, model, _rng(b))
    except cc.Mismatch as exc:
        raise AssertionError(f"{exc}\nreproducer:\n{b.code()}") from None
    STATS["wild_derived"] += 1


def counts_sentence():
    """The figures of a run as README.md states them (for the full run)."""
    return (f"{STATS['valid_derived']} of the {N_VALID} valid networks derived and "
            f"cross-checked, {STATS['valid_refused']} refused and confirmed ill-posed by the "
            f"cross-check; {STATS['wild_derived']} of the {N_WILD} wild networks derived and "
            f"cross-checked, {STATS['wild_refused']} refused with the package's own errors")


def test_report_counts(capsys):
    """Print what the property tests did (visible with ``-s``); after a
    complete full run, README.md must state the figures it printed."""
    with capsys.disabled():
        print(f"\nproperty tests ({'full' if FULL else 'quick'} run): {STATS}; "
              f"wild refusals by error: {REFUSALS}\nfigures: {counts_sentence()}")
    assert math.isfinite(STATS["tf_entries"])
    complete = (STATS["valid_derived"] + STATS["valid_refused"] == N_VALID
                and STATS["wild_derived"] + STATS["wild_refused"] == N_WILD)
    if FULL and complete:
        readme = os.path.join(os.path.dirname(__file__), "..", "..", "README.md")
        with open(readme, encoding="utf-8") as fh:
            text = " ".join(fh.read().split())
        assert counts_sentence() in text, (
            f"README.md does not state the figures of this full run; put them there: "
            f"{counts_sentence()}")


def _dependent_pair_beside_two_ports():
    """Issue 12 item 15, reduced by hand from the wild network the full run
    found: a fluid inertance If and an inertia J coupled by a gyrator and a
    transformer whose fluid ports are in parallel; J's velocity is
    ``-Gy*Q_If`` (the two storage elements are a dependent pair)."""
    s = lg.System("pair")
    s.gyrator("Gy", ("ro2", "gnd_r"), ("fl2", "fl1"))
    s.fluid_inertance("If", "gnd_f", "fl1")
    s.transformer("Tn", ("fl2", "fl1"), ("ro2", "ro1"))
    s.fluid_resistance("Rf", "gnd_f", "fl2")
    s.inertia("J", "ro1", "gnd_r")
    s.through_source("Ts", "ro1", "gnd_r", domain="rotational")
    return s


def test_dependent_pair_beside_a_gyrator_and_a_transformer_is_derived():
    s = _dependent_pair_beside_two_ports()
    assert cc.classify(s, np.random.default_rng(SEED)) == "regular"
    m = s.state_model()
    # by hand: Omega_J = -Gy*Q_If, P_fluid = Tn*Omega_Tn = -Gy*Tn*Q_Tn,
    # J*Omega_J' = -Tn*Q_Tn - Ts  =>  (Gy**2*J + If)*Omega_J' = -Rf*Omega_J - Gy**2*Ts
    Gy, If, Rf, J = (sp.Symbol(n) for n in ("Gy", "If", "Rf", "J"))
    assert m.states == (sp.Symbol("Omega_J"),) and s.normal_tree().dependent == ("If",)
    assert sp.simplify(m.A[0, 0] + Rf / (Gy**2 * J + If)) == 0
    assert sp.simplify(m.B[0, 0] + Gy**2 / (Gy**2 * J + If)) == 0
    assert sp.simplify(m.observed[sp.Symbol("Q_If")] + m.states[0] / Gy) == 0
    assert cc.compare(s, m, np.random.default_rng(SEED)) > 0
    # the numeric fast path derives the same model
    vals = dict(Gy=2.0, If=0.5, Rf=1.5, J=0.7, Tn=1.3)
    ss = lg.numeric_state_space(s, params=vals)
    np.testing.assert_allclose(ss.A, [[-1.5 / (4 * 0.7 + 0.5)]], rtol=1e-12)
    np.testing.assert_allclose(ss.B, [[-4.0 / (4 * 0.7 + 0.5)]], rtol=1e-12)


def test_the_wild_network_of_the_full_run_is_derived_and_cross_checked():
    s = lg.System("wild")
    s.gyrator("tp2", ("ro2", "gnd_r"), ("fl2", "fl1"))
    s.fluid_inertance("x3", "gnd_f", "fl1")
    s.transformer("tp4", ("fl2", "fl1"), ("ro2", "ro1"))
    s.fluid_resistance("x5", "gnd_f", "fl2")
    s.fluid_inertance("x6", "gnd_f", "fl2")
    s.inertia("x7", "ro1", "gnd_r")
    s.fluid_inertance("x9", "fl1", "gnd_f")
    s.through_source("ut10", "ro1", "gnd_r", domain="rotational")
    m = s.state_model()
    # four storage elements; the parallel inertances x3, x9 and the inertia x7
    # (tied to them by the two-ports) leave three states
    assert m.order == 3
    assert cc.compare(s, m, np.random.default_rng(SEED)) > 0


def test_random_networks_have_consistent_state_equations():
    """The engine's equations of random networks all pass the dimension check
    (moved here from the units tests: it draws the networks of this module)."""

    @settings(max_examples=25, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(valid_network())
    def run(b):
        try:
            b.s.state_model()
        except lg.ModelError:
            return
        r = units_check(b.s)
        thermal_two_ports = {
            e.name for e in b.s.elements.values() if e.etype.is_two_port
            and len({b.s.branch(x)[2]["domain"] for x in e.branches} | {"thermal"}) == 2
            and "thermal" in {b.s.branch(x)[2]["domain"] for x in e.branches}}
        # the only finding allowed: a two-port between thermal and another domain
        assert set(r.elements()) == thermal_two_ports and not r.warnings, f"{r}\n{b.code()}"

    run()
