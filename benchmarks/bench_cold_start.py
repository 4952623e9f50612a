"""Benchmark: cold start (issue 14).  Every number is a median over fresh
processes, all in one run, as ratios to a hand-written baseline measured
in the same run.

Run: ``python benchmarks/bench_cold_start.py [--root DIR] [--runs N]``
(``--root``: the lineargraph source tree to measure, default this one; a
checkout of the previous version gives the "before" column).  Prints a
markdown table.

1. First ``lg.simulate()`` of the chapter-4 robot (``models/eversion_robot.py``,
   5 s, stick-slip friction) on a new System, the whole call, in a fresh
   process, against the hand-written scipy stick-slip integration of
   ``benchmarks/bench_hybrid_hand.py`` (same method Radau, tolerances
   rtol 1e-6 / atol 1e-9, the same events) timed in its own fresh process:
   without a cache entry (``LINEARGRAPH_CACHE=0``) and with one (the
   cache directory primed by a previous process).
2. Whole process: ``lineargraph simulate models/eversion_robot.py`` (the
   CLI's ``main``) against ``python hand.py``, a script that imports numpy
   and scipy and runs the same hand-written integration (the source of
   ``bench_hybrid_hand.hand_hybrid`` with the thesis values written in).
3. Symbolic path, ``rlc_ladder(N).state_model()`` and its ``A``, ``B``
   (``benchmarks/_lg_worker.py``) at N = 200 and 1000.

Every process reads the compiled bytecode of the measured tree and of the
libraries, as an installed package has it (written by the warm-up processes
to a folder of the run's own, ``PYTHONPYCACHEPREFIX``; a
``PYTHONDONTWRITEBYTECODE`` of the caller's environment is dropped, which
would make each process compile the package again).
"""

import argparse
import inspect
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

_LG_FIRST = r"""
import sys, time, json
sys.path.insert(0, {models!r})
import lineargraph as lg
import eversion_robot as ch4
s = ch4.build("thesis")
t0 = time.perf_counter()
r = lg.simulate(s, 5.0)
dt = time.perf_counter() - t0
print(json.dumps({{"seconds": dt, "events": r.n_events, "x": [float(v) for v in r.x[-1]]}}))
"""

_HAND_FIRST = r"""
import sys, time, json
sys.path.insert(0, {here!r})
import numpy as np
from scipy.integrate import solve_ivp
{source}
p = {values!r}
t0 = time.perf_counter()
x, events, steps, nfev = hand_hybrid(p, {fs!r})
dt = time.perf_counter() - t0
print(json.dumps({{"seconds": dt, "events": events, "x": [float(v) for v in x]}}))
"""

_HAND_SCRIPT = r"""
import numpy as np
from scipy.integrate import solve_ivp
RTOL, ATOL = 1e-6, 1e-9
{source}
x, events, steps, nfev = hand_hybrid({values!r}, {fs!r})
print(x, events)
"""


def _hand_source():
    sys.path.insert(0, HERE)
    sys.path.insert(0, os.path.join(ROOT, "models"))
    import bench_hybrid_hand as bh
    import eversion_robot as ch4
    return ("RTOL, ATOL = 1e-6, 1e-9\n" + inspect.getsource(bh.hand_hybrid),
            dict(ch4.THESIS), ch4.FR_STATIC)


def _run(code_or_argv, env, timeout=600):
    argv = code_or_argv if isinstance(code_or_argv, list) else [sys.executable, "-c", code_or_argv]
    t0 = time.perf_counter()
    # run in the measured tree (``python -c`` puts the working directory first on sys.path)
    p = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=timeout,
                       cwd=env["PYTHONPATH"])
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"{argv[:3]} failed: {p.stderr[-2000:]}")
    return wall, p.stdout


def _median_json(code, env, runs):
    out = [json.loads(_run(code, env)[1].strip().splitlines()[-1]) for _ in range(runs)]
    return statistics.median(o["seconds"] for o in out), out[-1]


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", default=ROOT)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--no-symbolic", action="store_true")
    a = ap.parse_args(argv)
    root = os.path.abspath(a.root)
    source, values, fs = _hand_source()
    cache_dir = tempfile.mkdtemp(prefix="lg-bench-cache-")
    # bytecode as an installed package has it: written by the warm-up processes (to a
    # folder of this run's own, not into the measured tree) and read by the measured ones;
    # with PYTHONDONTWRITEBYTECODE set, every process would compile the package again
    pycache = tempfile.mkdtemp(prefix="lg-bench-pyc-")
    base_env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    base_env.update(PYTHONPATH=root, LINEARGRAPH_CACHE_DIR=cache_dir, PYTHONPYCACHEPREFIX=pycache)
    off = dict(base_env, LINEARGRAPH_CACHE="0")
    on = dict(base_env, LINEARGRAPH_CACHE="1")
    lg_code = _LG_FIRST.format(models=os.path.join(ROOT, "models"))
    hand_code = _HAND_FIRST.format(here=HERE, source=source, values=values, fs=fs)

    rows, notes = [], []
    _run(lg_code, off)  # discarded: compiles the tree's bytecode, warms the file cache
    _run(hand_code, off)
    _run(lg_code, on)  # primes the cache
    # interleaved round by round (the machine is shared): each ratio is the
    # median of the ratios of one round, each time the median of its seconds
    rounds = []
    for _ in range(a.runs):
        rounds.append([json.loads(_run(code, env)[1].strip().splitlines()[-1])
                       for code, env in ((hand_code, off), (lg_code, off), (lg_code, on))])
    hres, cres, wres = rounds[-1]
    assert cres["events"] == hres["events"] == wres["events"], (cres, hres, wres)
    assert all(r[1]["x"] == r[2]["x"] for r in rounds), "a cache hit changed the result"
    sec = [statistics.median(r[i]["seconds"] for r in rounds) for i in range(3)]
    ratio = [statistics.median(r[i]["seconds"] / r[0]["seconds"] for r in rounds)
             for i in range(3)]
    rows.append(("first `simulate()` of chapter 4, new System, whole call: hand-written scipy",
                 sec[0], 1.0))
    rows.append(("... lg.simulate, no cache entry", sec[1], ratio[1]))
    rows.append(("... lg.simulate, with a cache entry", sec[2], ratio[2]))

    with tempfile.TemporaryDirectory() as d:
        script = os.path.join(d, "hand.py")
        with open(script, "w") as fh:
            fh.write(_HAND_SCRIPT.format(source=source, values=values, fs=fs))
        cli = [sys.executable, "-c", "import sys; from lineargraph.cli import main; "
               "sys.exit(main(sys.argv[1:]))", "simulate",
               os.path.join(ROOT, "models", "eversion_robot.py"), "--t-end", "5"]
        miss_out = _run(cli, on)[1]  # primes the cache (same entries as above)
        _run([sys.executable, script], off)
        rounds = [[_run(argv, env)[0] for argv, env in (([sys.executable, script], off),
                                                         (cli, off), (cli, on))]
                  for _ in range(a.runs)]
        hp, cp_off, cp_on = (statistics.median(r[i] for r in rounds) for i in range(3))
        r_off, r_on = (statistics.median(r[i] / r[0] for r in rounds) for i in (1, 2))
        # not timed: a hit prints what the miss printed, and what it loaded
        probe = [sys.executable, "-c", "import sys; from lineargraph.cli import main; "
                 "main(sys.argv[1:]); print('sympy' in sys.modules)"] + cli[3:]
        hit_out = _run(probe, on)[1].splitlines()
        assert hit_out[:-1] == miss_out.splitlines(), "a cache hit printed another result"
        notes.append(f"CLI run with a cache entry: sympy imported: {hit_out[-1]}")
    rows.append(("whole process: `python hand.py` (numpy/scipy)", hp, 1.0))
    rows.append(("... `lineargraph simulate models/eversion_robot.py`, no cache entry", cp_off,
                 r_off))
    rows.append(("... `lineargraph simulate models/eversion_robot.py`, with a cache entry", cp_on,
                 r_on))

    if not a.no_symbolic:
        worker = os.path.join(root, "benchmarks", "_lg_worker.py")
        sym = {}
        for n in (200, 1000):
            vals = []
            for _ in range(3):
                out = _run([sys.executable, worker, "rlc", "symbolic", str(n)], off)[1]
                vals.append(json.loads(out.strip().splitlines()[-1])["seconds"])
            sym[n] = statistics.median(vals)
        rows.append(("symbolic path, rlc_ladder(200): state_model + A, B", sym[200], 1.0))
        rows.append(("symbolic path, rlc_ladder(1000)", sym[1000], sym[1000] / sym[200]))

    print(f"root: {root}; medians of {a.runs} rounds of fresh processes, interleaved, ratios "
          f"per round (symbolic: 3); bytecode read from {pycache}; "
          f"load average {os.getloadavg()[0]:.1f}")
    print("| what | seconds | ratio |")
    print("| --- | ---: | ---: |")
    for what, sec, ratio in rows:
        print(f"| {what} | {sec:.3f} | {ratio:.2f}x |")
    for n in notes:
        print(n)
    return 0


if __name__ == "__main__":
    sys.exit(main())
