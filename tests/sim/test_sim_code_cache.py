"""Issue 14: the cache of generated code (lineargraph.sim.driver.code_entry,
lineargraph.sim.stepping.CodeEngine): a hit runs the cached source of every
function the integration calls, with no derivation and no code generation,
and gives the same numbers to the last bit; a damaged entry is rebuilt,
never executed; the cache off, nothing is read or written."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.numeric import cache
from lineargraph.sim import driver

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CH4 = os.path.join(ROOT, "models", "eversion_robot.py")


@pytest.fixture
def engines(monkeypatch):
    """The engines made that derive or build modes (a hit makes none): the
    symbolic engine, or the matrix route's (a linear system with friction)."""
    made = []
    for cls in (driver._Engine, driver._LinearEngine):
        def counted(self, *a, real=cls.__init__, **k):
            made.append(1)
            real(self, *a, **k)
        monkeypatch.setattr(cls, "__init__", counted)
    return made


def ch4():
    return lg.load_model(CH4)  # this tree's model file (not the installed one)


def rlc():
    """No friction: a series RLC driven by a sine (inputs that vary in time)."""
    s = lg.System("RLC")
    s.voltage_source("Vs", "a", value="2*sin(3*t)")
    s.resistor("R", "a", "b", 0.5); s.inductor("L", "b", "c", 0.2); s.capacitor("C", "c", value=0.1)
    return s


def same(r1, r2):
    return (np.array_equal(r1.t, r2.t) and np.array_equal(r1.x, r2.x)
            and r1.events == r2.events and np.array_equal(r1.y, r2.y)
            and np.array_equal(r1.u, r2.u) and r1.states == r2.states
            and r1.outputs == r2.outputs and r1.inputs == r2.inputs
            and r1.method == r2.method and r1.method_info == r2.method_info)


@pytest.mark.parametrize("build, kw", [
    (ch4, dict(t_end=5.0)),
    (rlc, dict(t_end=2.0, outputs=["i_R", "V_L*i_L"])),
    (rlc, dict(t_end=2.0, params={"R": 0.8}, inputs={"Vs": "1 - exp(-t)"}, dt=0.05)),
])
def test_a_hit_is_the_miss_bit_for_bit_with_no_derivation(on, engines, build, kw):
    t_end = kw.pop("t_end")
    first = lg.simulate(build(), t_end, **kw)
    assert engines == [1] and list(on.glob("*.lgcache"))
    again = lg.simulate(build(), t_end, **kw)  # a new System, a cache hit
    assert engines == [1]  # no symbolic engine: nothing derived, nothing generated
    assert same(first, again)
    for name in first.states + first.outputs + first.inputs:
        assert again.unit(name) == first.unit(name)
    with cache.disabled():
        fresh = lg.simulate(build(), t_end, **kw)
    assert same(first, fresh)


def test_the_chapter_4_events_on_a_hit(on):
    first = lg.simulate(ch4(), 5.0)
    again = lg.simulate(ch4(), 5.0)
    assert first.n_events == 13 and again.events == first.events
    assert [t for t, _ in again.events] == [t for t, _ in first.events]  # times equal, ==


def test_what_the_entry_lacks_comes_from_the_derivation(on, engines):
    """A hit derives the model only when asked for what the entry does not
    hold (a branch variable, the model); the numbers are those of a miss."""
    first = lg.simulate(rlc(), 2.0)
    again = lg.simulate(rlc(), 2.0)
    assert engines == [1]
    assert np.array_equal(again.branch("i_R"), first.branch("i_R"))
    assert engines == [1, 1]  # the derivation, on first use
    assert again.model.states == first.model.states


def test_another_mode_or_horizon_misses_the_entry_and_runs(on, engines):
    """A run that needs what the entry does not hold (another event
    sampling, other modes from another x0) runs without it, with the
    numbers of a run without a cache."""
    lg.simulate(ch4(), 1.0)
    r = lg.simulate(ch4(), 5.0)
    with cache.disabled():
        fresh = lg.simulate(ch4(), 5.0)
    assert same(r, fresh) and len(engines) == 3


@pytest.mark.parametrize("change", ["a value", "a parameter", "an input", "the outputs",
                                    "the package source"])
def test_what_the_code_depends_on_is_in_the_key(on, engines, monkeypatch, change):
    lg.simulate(rlc(), 1.0)
    s, kw = rlc(), {}
    if change == "a value":
        s.set_values(R=0.7)
    elif change == "a parameter":
        kw["params"] = {"R": 0.7}
    elif change == "an input":
        kw["inputs"] = {"Vs": 1.0}
    elif change == "the outputs":
        kw["outputs"] = ["i_R"]
    else:
        monkeypatch.setattr(cache, "_FINGERPRINT", ["edited"])
    r = lg.simulate(s, 1.0, **kw)
    assert len(engines) == 2  # a miss: derived again
    with cache.disabled():
        assert same(r, lg.simulate(s, 1.0, **kw))


def _entries(d):
    return sorted(d.glob("*.lgcache"))


@pytest.mark.parametrize("damage", ["truncated", "checksum", "edited source"])
def test_a_damaged_entry_is_rebuilt_never_executed(on, engines, damage):
    first = lg.simulate(rlc(), 1.0)
    (path,) = _entries(on)
    raw = path.read_bytes()
    head, _, body = raw.partition(b"\n")
    if damage == "truncated":
        path.write_bytes(raw[: len(raw) // 2])
    elif damage == "checksum":
        path.write_bytes(b"0" * 64 + b"\n" + body)
    else:  # the source of a function edited (the checksum no longer matches)
        entry = json.loads(body)
        f = entry["data"]["functions"][0]
        f["source"] = f["source"].replace("return", "raise SystemExit(3); return", 1)
        path.write_bytes(head + b"\n" + json.dumps(entry, sort_keys=True).encode())
    again = lg.simulate(rlc(), 1.0)
    assert len(engines) == 2  # rebuilt
    assert same(first, again)
    third = lg.simulate(rlc(), 1.0)  # the rebuilt entry is a hit
    assert len(engines) == 2 and same(first, third)


def test_the_cache_off_reads_and_writes_nothing(on, engines, monkeypatch):
    monkeypatch.setenv("LINEARGRAPH_CACHE", "0")
    lg.simulate(rlc(), 1.0)
    lg.simulate(rlc(), 1.0)
    assert len(engines) == 2 and not on.exists()
    monkeypatch.setenv("LINEARGRAPH_CACHE", "1")
    with cache.disabled():
        lg.simulate(rlc(), 1.0)
    assert not on.exists()


def test_not_cached_what_has_no_saved_form(on, engines):
    """A callable input, a StateModel, the numba backend: no entry, no key."""
    lg.simulate(rlc(), 1.0, inputs={"Vs": lambda t: 1.0})
    lg.simulate(rlc().state_model(), 1.0)
    assert not on.exists()
    assert driver.run_key(rlc(), backend="numba") is None
    assert driver.run_key(rlc().state_model()) is None


_WRITER = r"""
import sys
sys.path.insert(0, {root!r})
from lineargraph.numeric import cache
k = "a" * 64
for i in range(150):
    cache.store(k, {{"who": {who!r}, "payload": [{who!r}] * 20000}})
"""


def test_concurrent_writers_never_leave_half_an_entry(on):
    env = dict(os.environ, LINEARGRAPH_CACHE="1", LINEARGRAPH_CACHE_DIR=str(on))
    procs = [subprocess.Popen([sys.executable, "-c", _WRITER.format(root=ROOT, who=w)], env=env)
             for w in ("one", "two")]
    seen = set()
    while any(p.poll() is None for p in procs):
        d = cache.load("a" * 64)
        if d is not None:  # a whole entry of one writer, never a mixture or a torn file
            assert d["payload"] == [d["who"]] * 20000
            seen.add(d["who"])
    assert [p.returncode for p in procs] == [0, 0]
    d = cache.load("a" * 64)
    assert d["who"] in ("one", "two") and d["payload"] == [d["who"]] * 20000
    assert not [p for p in on.iterdir() if p.name.startswith(".tmp-")]  # no half entry left


def test_a_large_network_is_not_cached(on, monkeypatch):
    """Its code is matrices: a model past CACHED_MATRIX_SIZE (or a system past
    CACHED_ELEMENTS) runs as without the cache and stores no code."""
    monkeypatch.setattr(driver, "CACHED_MATRIX_SIZE", 1)
    lg.simulate(rlc(), 0.5)
    assert driver.run_key(rlc()) is not None
    assert not _entries(on)  # no friction: the code was the only entry
    monkeypatch.setattr(driver, "CACHED_ELEMENTS", 3)
    assert driver.run_key(rlc()) is None
