"""Issue 14: the persistent cache of derived friction modes
(lineargraph.numeric.cache): a hit gives the same simulation without
deriving, every change of what the derivation reads misses, a damaged
entry is rebuilt, never trusted."""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import lineargraph as lg
from helpers import count_derivations
from lineargraph.numeric import cache
from lineargraph.sim import driver, friction as fmod

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture
def derivations(monkeypatch):
    # the symbolic path's derivations (a linear system's modes are otherwise built as
    # matrices, lineargraph.sim.linear_modes, which this cache of derived modes does not hold)
    monkeypatch.setattr(driver, "LINEAR_MODES", False)
    return count_derivations(monkeypatch)


def block(m=1.0, Fc=2.0, Fs=3.0):
    s = lg.System("block")
    s.force_source("F", "v", value=2.5); s.mass("m", "v", value=m); s.spring("k", "v", value=40.0)
    lg.friction.attach(s, "Ffr", "v", Fc=Fc, Fs=Fs, Bv=0.1)
    return s


def run(s):
    r = lg.simulate(s, 1.0, x0=[0.5, 0.0], method="Radau")
    return r.t, r.x, [(e.time, e.label) if hasattr(e, "time") else repr(e) for e in r.events]


def same(a, b):
    return (np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2])


def test_a_hit_simulates_the_same_without_deriving(on, derivations):
    first = run(block())
    assert derivations and list(on.glob("*.lgcache"))
    n = len(derivations)
    again = run(block())  # a new System: nothing cached on it
    assert len(derivations) == n  # every mode read from the cache
    assert same(first, again)
    with cache.disabled():
        fresh = run(block())
    assert len(derivations) > n and same(first, fresh)


def test_loaded_mode_is_the_derived_mode(on):
    h = fmod.HybridModel(block())
    derived = {st: h._derive(frozenset(st)) for st in [(), ("Ffr",)]}
    h2 = fmod.HybridModel(block())
    for st, d in derived.items():
        data = json.loads(json.dumps(h2._dump_mode(d)))
        m = h2._load_mode(frozenset(st), data)
        for f in ("name", "states", "state_branches", "inputs", "parameters", "rhs", "outputs",
                  "output_exprs", "tree", "variables"):
            assert getattr(m.model, f) == getattr(d.model, f), f
        assert dict(m.model.values) == dict(d.model.values)
        assert dict(m.model.input_values) == dict(d.model.input_values)
        assert dict(m.model.rules) == dict(d.model.rules)
        assert dict(m.model.observed) == dict(d.model.observed)
        assert m.velocity == d.velocity and m.force == d.force


@pytest.mark.parametrize("change", ["value", "element", "friction", "tree request", "outputs"])
def test_what_the_derivation_reads_is_in_the_key(on, derivations, change):
    s0 = block()
    base = run(s0)
    n = len(derivations)
    s = block()
    if change == "value":
        s.set_values(m=2.0)
    elif change == "element":
        s.damper("b", "v", value=0.3)
    elif change == "friction":
        s = block(Fc=1.5)
    elif change == "tree request":
        s.keep_in_links = ["k"]
        assert cache.key(s, {}) != cache.key(block(), {})
    if change == "outputs":
        r = lg.simulate(s, 1.0, x0=[0.5, 0.0], method="Radau", outputs=["F_Ffr"])
        assert len(derivations) > n
        assert np.array_equal(r.x, base[1])
        return
    try:
        other = run(s)
    except lg.exceptions.LineargraphError:
        other = None  # a tree request the system refuses: still derived, not read
    assert len(derivations) > n, change
    if change in ("value", "element", "friction"):
        assert not same(base, other)
        with cache.disabled():
            assert same(other, run(s.copy()))


def test_key_names_versions_and_request():
    s = block()
    assert cache.key(s, {"stuck": []}) != cache.key(s, {"stuck": ["Ffr"]})
    assert cache.key(s, {"stuck": []}) == cache.key(block(), {"stuck": []})


@pytest.mark.parametrize("damage", ["garbage", "truncated", "checksum ok, wrong content",
                                    "empty", "a directory"])
def test_a_damaged_entry_is_rebuilt(on, derivations, damage):
    first = run(block())
    entries = sorted(on.glob("*.lgcache"))
    assert entries
    for p in entries:
        raw = p.read_bytes()
        if damage == "garbage":
            p.write_bytes(b"\x00\xff" * 50)
        elif damage == "truncated":
            p.write_bytes(raw[: len(raw) // 2])
        elif damage == "empty":
            p.write_bytes(b"")
        elif damage == "a directory":
            p.unlink(); p.mkdir()
        else:  # a valid checksum over content that is not a mode
            body = json.dumps({"format": cache.FORMAT, "key": p.name[:64],
                               "data": {"stuck": [], "rhs": ["__import__('os')"]}}).encode()
            import hashlib
            p.write_bytes(hashlib.sha256(body).hexdigest().encode() + b"\n" + body)
    n = len(derivations)
    again = run(block())
    assert len(derivations) > n  # nothing trusted
    assert same(first, again)
    if damage != "a directory":
        assert all(cache.load(p.name[:64]) is not None for p in entries)  # rebuilt


def test_switched_off(monkeypatch, tmp_path):
    d = tmp_path / "c"
    monkeypatch.setenv("LINEARGRAPH_CACHE_DIR", str(d))
    monkeypatch.setenv("LINEARGRAPH_CACHE", "0")
    run(block())
    assert not d.exists()
    monkeypatch.setenv("LINEARGRAPH_CACHE", "1")
    with cache.disabled():
        assert not cache.enabled()
        run(block())
    assert not d.exists()
    assert cache.store("0" * 64, [1]) and cache.clear() == 1 and cache.clear() == 0


def test_cache_dir_order(monkeypatch, tmp_path):
    monkeypatch.delenv("LINEARGRAPH_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache.cache_dir() == tmp_path / "lineargraph"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_dir() == tmp_path / "home" / ".cache" / "lineargraph"
    monkeypatch.setenv("LINEARGRAPH_CACHE_DIR", str(tmp_path / "x"))
    assert cache.cache_dir() == tmp_path / "x"


def test_unwritable_directory_is_skipped(monkeypatch, tmp_path):
    f = tmp_path / "file"
    f.write_text("not a directory")
    monkeypatch.setenv("LINEARGRAPH_CACHE", "1")
    monkeypatch.setenv("LINEARGRAPH_CACHE_DIR", str(f / "sub"))
    assert cache.store("0" * 64, [1]) is False
    with cache.disabled():
        ref = run(block())
    assert same(run(block()), ref)


def test_concurrent_writers_and_readers_never_see_half_an_entry(on):
    k = "a" * 64
    big = {"x": list(range(20000))}
    seen, errors = [], []

    def guarded(fn):  # an exception in a thread would not fail the test: kept here
        def run():
            try:
                fn()
            except Exception as exc:  # noqa: BLE001
                errors.append(exc)
        return run

    @guarded
    def write():
        for _ in range(30):
            cache.store(k, big)

    @guarded
    def read():
        for _ in range(60):
            v = cache.load(k)
            if v is not None:
                seen.append(v == big)
    threads = [threading.Thread(target=write) for _ in range(2)] + [threading.Thread(target=read)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors and all(seen) and cache.load(k) == big
    assert not [p for p in on.iterdir() if p.name.startswith(".tmp-")]


def test_bad_key_is_refused():
    for f in (cache.load, lambda k: cache.store(k, 1)):
        with pytest.raises(lg.exceptions.ArgumentError, match=r"k must be a key .*etc/passwd"):
            f("../../etc/passwd")


_SECOND = r"""
import sys
import lineargraph as lg
from lineargraph.sim import friction
from lineargraph.core import reduction
def refuse(*a, **k):
    raise SystemExit("derived again")
friction.HybridModel._derive = refuse
reduction._derive = refuse
r = lg.simulate(lg.load_model("eversion_robot"), 5.0)
print(repr(r.x[-1].tolist()), len(r.events))
"""

_FIRST = r"""
import lineargraph as lg
r = lg.simulate(lg.load_model("eversion_robot"), 5.0)
print(repr(r.x[-1].tolist()), len(r.events))
"""


def test_second_process_reads_the_modes_without_deriving(on):
    env = dict(os.environ, PYTHONPATH=ROOT, LINEARGRAPH_CACHE="1", LINEARGRAPH_CACHE_DIR=str(on))
    first = subprocess.run([sys.executable, "-c", _FIRST], env=env, capture_output=True,
                           text=True, timeout=300, cwd=ROOT)
    assert first.returncode == 0, first.stderr
    second = subprocess.run([sys.executable, "-c", _SECOND], env=env, capture_output=True,
                            text=True, timeout=300, cwd=ROOT)
    assert second.returncode == 0, second.stderr
    assert second.stdout == first.stdout


def test_key_changes_with_the_package_source(monkeypatch):
    s = block()
    k = cache.key(s, {})
    monkeypatch.setattr(cache, "_FINGERPRINT", ["edited"])
    assert cache.key(s, {}) != k


def test_the_source_fingerprint_sees_every_change_to_a_source_file(tmp_path):
    """The package's source identity: each .py file's path, size and
    modification time (not its bytes): an edit, an added, removed or renamed
    file changes it; a file touched back to its old time and size does not
    (as Python's own bytecode cache judges); __pycache__ and other files do
    not count."""
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__pycache__").mkdir()
    a, b = pkg / "a.py", pkg / "sub" / "b.py"
    a.write_text("x = 1\n")
    b.write_text("y = 2\n")
    (pkg / "__pycache__" / "c.py").write_text("")
    (pkg / "notes.txt").write_text("")
    seen = {cache._fingerprint_of(str(pkg))}
    st = b.stat()
    assert [r for r, _ in cache._source_files(str(pkg), "")] == ["a.py", "sub/b.py"]
    assert cache._fingerprint_of(str(pkg)) in seen  # the same tree, the same fingerprint
    b.write_text("y = 3\n")  # the same size: its modification time tells
    os.utime(b, ns=(st.st_atime_ns, st.st_mtime_ns + 1))
    seen.add(cache._fingerprint_of(str(pkg)))
    os.utime(b, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert cache._fingerprint_of(str(pkg)) in seen and len(seen) == 2
    b.write_text("y = 30\n")  # another size
    os.utime(b, ns=(st.st_atime_ns, st.st_mtime_ns))
    seen.add(cache._fingerprint_of(str(pkg)))
    (pkg / "sub" / "d.py").write_text("")
    seen.add(cache._fingerprint_of(str(pkg)))
    (pkg / "sub" / "d.py").rename(pkg / "sub" / "e.py")
    seen.add(cache._fingerprint_of(str(pkg)))
    a.unlink()
    seen.add(cache._fingerprint_of(str(pkg)))
    (pkg / "__pycache__" / "c.py").write_text("changed")
    (pkg / "notes.txt").write_text("changed")
    assert cache._fingerprint_of(str(pkg)) in seen
    assert len(seen) == 6
    # the package's own: its folder's
    pkg_dir = os.path.dirname(os.path.dirname(os.path.realpath(cache.__file__)))
    assert cache._code_fingerprint() == cache._fingerprint_of(pkg_dir)
