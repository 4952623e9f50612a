"""The numeric path at scale (issue 14): generator, System build and
``numeric_state_space`` of the N-section RLC ladder, each timed in a fresh
process, with the peak resident memory of that process.

Usage::

    python benchmarks/bench_scale.py [--sizes 10000,100000,1000000] [--runs 1]
        [--baseline /path/to/other/checkout] [--write]
    python benchmarks/bench_scale.py --breakdown 10000   # bytes per section, by structure

Stages (one fresh process per stage, size and run; the median of ``--runs``):

* ``generator``: ``lineargraph.core.generators.rlc_ladder(N)``;
* ``build``: the same declarations (``voltage_source``, per section
  ``resistor``, ``inductor``, ``capacitor`` with the generator's values)
  replayed on a new ``System``: the cost of ``System`` itself, without the
  generator's loop and random numbers;
* ``numeric``: ``numeric_state_space`` of the built ladder (the system is
  built first in the same process, so the peak includes it; ``rss before``
  is the resident memory when the stage starts).

Peak memory is ``resource.getrusage(RUSAGE_SELF).ru_maxrss`` of the
worker (it counts numpy's allocations, which tracemalloc does not).
``--baseline DIR`` runs the same workers with ``PYTHONPATH=DIR`` too (a
checkout of the code before the change), in the same run, so the table
gives ratios measured together.  ``--write`` replaces the section between
the ``scale:start`` / ``scale:end`` markers of ``benchmarks/README.md``.
"""

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
STAGES = ("generator", "build", "numeric")


def _rss():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def worker(stage, n):
    import lineargraph  # noqa: F401
    from lineargraph import System
    from lineargraph.core.generators import rlc_ladder
    from lineargraph.numeric.fastpath import numeric_state_space

    def declarations():
        s = rlc_ladder(n)
        v = dict(s.values)
        out = [("voltage_source", ("Vs", "n0"), {"value": 1.0})]
        for k in range(1, n + 1):
            out += [("resistor", (f"R{k}", f"n{k - 1}", f"a{k}", v[f"R{k}"]), {}),
                    ("inductor", (f"L{k}", f"a{k}", f"n{k}", v[f"L{k}"]), {}),
                    ("capacitor", (f"C{k}", f"n{k}"), {"value": v[f"C{k}"]})]
        return out

    def build(decl):
        s = System(f"RLC ladder ({n} sections)")
        for method, args, kw in decl:
            getattr(s, method)(*args, **kw)
        return s

    if stage == "generator":
        before = _rss()
        t0 = time.perf_counter()
        rlc_ladder(n)
        dt = time.perf_counter() - t0
    elif stage == "build":
        decl = declarations()
        before = _rss()
        t0 = time.perf_counter()
        build(decl)
        dt = time.perf_counter() - t0
    else:
        s = rlc_ladder(n)
        before = _rss()
        t0 = time.perf_counter()
        ss = numeric_state_space(s)
        dt = time.perf_counter() - t0
        assert ss.A.shape == (2 * n, 2 * n)
    print(json.dumps(dict(stage=stage, n=n, seconds=dt, rss_before_mb=before,
                          peak_mb=_rss())))


def breakdown(n):
    """Bytes per ladder section of each structure a ``System`` holds
    (``sys.getsizeof`` summed over the containers, their keys and values,
    each object counted once), and the total that tracemalloc traces while
    ``rlc_ladder(n)`` is built."""
    import tracemalloc
    from lineargraph.core.generators import rlc_ladder

    tracemalloc.start()
    s = rlc_ladder(n)
    traced = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    seen = set()

    def deep(o):
        if id(o) in seen:
            return 0
        seen.add(id(o))
        size = sys.getsizeof(o)
        if isinstance(o, dict):
            size += sum(deep(k) + deep(v) for k, v in o.items())
        elif isinstance(o, (list, tuple, set, frozenset)):
            size += sum(deep(x) for x in o)
        return size

    parts = [("branch attribute dicts", s._edata), ("nodes -> domain", s._nodes),
             ("name index: names", s._names), ("name index: parameters", s._params),
             ("name index: claims per element", s._claims),
             ("element -> branch keys", s._branch_keys), ("branch -> ends", s._ends),
             ("parameter values", s._values)]
    rows = [(what, deep(obj) / n) for what, obj in parts]
    print(f"| what a System holds (rlc_ladder({n:,})) | bytes per section |")
    print("|---|---:|")
    for what, b in rows:
        print(f"| {what} | {b:,.0f} |")
    print(f"| total of the above | {sum(b for _, b in rows):,.0f} |")
    print(f"| traced by tracemalloc while building | {traced / n:,.0f} |")
    g = s.graph  # the networkx view, built when read (not by the numeric path)
    view = [("networkx view: successor and key dicts", g._succ), ("networkx view: predecessor dicts", g._pred),
            ("networkx view: node dict", g._node)]
    for what, obj in view:
        print(f"| {what} (when s.graph is read) | {deep(obj) / n:,.0f} |")


def run(stage, n, path, timeout):
    env = dict(os.environ, PYTHONPATH=path)
    try:
        p = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker", stage, str(n)],
                           env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode:
        sys.stderr.write(p.stderr)
        return None
    return json.loads(p.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--worker", nargs=2)
    ap.add_argument("--sizes", default="10000,100000,1000000")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--baseline")
    ap.add_argument("--timeout", type=float, default=3600)
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--stages", default=",".join(STAGES))
    ap.add_argument("--breakdown", type=int, metavar="N",
                    help="print the bytes per section of each structure of rlc_ladder(N)")
    a = ap.parse_args()
    if a.breakdown:
        return breakdown(a.breakdown)
    if a.worker:
        return worker(a.worker[0], int(a.worker[1]))
    sizes = [int(x) for x in a.sizes.split(",")]
    trees = [("after", ROOT)] + ([("before", a.baseline)] if a.baseline else [])
    rows = []
    for n in sizes:
        for label, path in trees:
            if label == "before" and n > 100_000:
                continue  # the old code's 1M run is not attempted
            for stage in a.stages.split(","):
                res = [r for r in (run(stage, n, path, a.timeout) for _ in range(a.runs)) if r]
                if not res:
                    rows.append((label, n, stage, None, None, None))
                    continue
                rows.append((label, n, stage, statistics.median(r["seconds"] for r in res),
                             max(r["peak_mb"] for r in res),
                             statistics.median(r["rss_before_mb"] for r in res)))
                print(rows[-1], flush=True)
    table = ["| code | N | stage | seconds | peak RSS MB | RSS at stage start MB |",
             "|---|---:|---|---:|---:|---:|"]
    for label, n, stage, sec, peak, before in rows:
        table.append(f"| {label} | {n:,} | {stage} | "
                     + ("not finished |  |  |" if sec is None else
                        f"{sec:.3g} | {peak:.0f} | {before:.0f} |"))
    sec = {(l, n, s): t for l, n, s, t, _, _ in rows}
    ratios = []
    for label, _ in trees:
        for stage in STAGES:
            t1, t2 = sec.get((label, sizes[0], stage)), sec.get((label, sizes[min(1, len(sizes) - 1)], stage))
            if t1 and t2 and len(sizes) > 1:
                ratios.append(f"{label} {stage}: {sizes[1]:,} / {sizes[0]:,} sections = {t2 / t1:.1f}x")
    text = "\n".join(table) + "\n\nRatios in this run: " + "; ".join(ratios) + "."
    print(text)
    if a.write:
        readme = os.path.join(HERE, "README.md")
        with open(readme) as f:
            doc = f.read()
        head = (f"Produced by `python benchmarks/bench_scale.py` on "
                f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, Python "
                f"{platform.python_version()}, {os.cpu_count()} cores shared with other jobs.\n\n")
        start, end = "<!-- scale:start -->", "<!-- scale:end -->"
        if start in doc:
            i, j = doc.index(start), doc.index(end) + len(end)
            body = doc[i:j]
            marker = "<!-- scale:table -->"
            k = body.index(marker) + len(marker)
            l = body.index("<!-- scale:table-end -->")
            body = body[:k] + "\n" + head + text + "\n" + body[l:]
            doc = doc[:i] + body + doc[j:]
            with open(readme, "w") as f:
                f.write(doc)


if __name__ == "__main__":
    main()
