"""Derivation benchmark: symbolic and numeric, RLC ladder and mass-spring-damper chain.

Run: ``python benchmarks/bench_derivation.py`` (about 10 minutes on a small
machine; ``--quick`` for a smaller grid).  Every figure is the median over
repeated runs, each in a fresh process (``_lg_worker.py``); a run is stopped
after ``--timeout`` seconds.  Writes its table into ``benchmarks/README.md``
between ``<!-- derivation:start -->`` and ``<!-- derivation:end -->``.
"""

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SYMBOLIC_N = [5, 10, 20, 50, 100, 200, 500, 1000]
NUMERIC_N = SYMBOLIC_N + [2000, 5000, 10000]
START, END = "<!-- derivation:start -->", "<!-- derivation:end -->"


def run(kind, mode, n, timeout):
    try:
        p = subprocess.run([sys.executable, os.path.join(HERE, "_lg_worker.py"), kind, mode, str(n)],
                           capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode != 0:
        raise RuntimeError(f"{kind} {mode} {n} failed:\n{p.stderr[-2000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def slope(points):
    """Least-squares slope of log(seconds) on log(n)."""
    pts = [(math.log(n), math.log(s)) for n, s in points if s and s > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    import numpy
    import scipy
    import sympy

    return (f"{cpu}, {os.cpu_count()} cores (shared with other jobs), Python "
            f"{platform.python_version()}, sympy {sympy.__version__}, numpy {numpy.__version__}, "
            f"scipy {scipy.__version__}, {platform.system()} {platform.release()}")


def fmt(x):
    if x is None:
        return "timeout"
    return f"{x:.3g}" if x < 100 else f"{x:.0f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=180.0)
    ap.add_argument("--quick", action="store_true", help="N up to 200 (symbolic) / 2000 (numeric)")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args(argv)
    sym_n = [n for n in SYMBOLIC_N if not args.quick or n <= 200]
    num_n = [n for n in NUMERIC_N if not args.quick or n <= 2000]
    results = {}
    for kind in ("rlc", "msd"):
        for mode, ns in (("symbolic", sym_n), ("numeric", num_n)):
            for n in ns:
                reps = args.repeats if (mode == "numeric" or n <= 200) else 1
                runs = []
                for _ in range(reps):
                    r = run(kind, mode, n, args.timeout)
                    if r is None:
                        runs = None
                        break
                    runs.append(r)
                if runs is None:
                    results[(kind, mode, n)] = None
                    print(f"{kind:4s} {mode:9s} N={n:6d}  timeout ({args.timeout:.0f} s)", flush=True)
                    break  # larger N would time out too
                med = {k: statistics.median(r[k] for r in runs) for k in ("seconds", "build", "maxrss_mb")}
                med["runs"] = len(runs)
                results[(kind, mode, n)] = med
                print(f"{kind:4s} {mode:9s} N={n:6d}  {med['seconds']:.4f} s  (build {med['build']:.3f} s, "
                      f"{med['maxrss_mb']:.0f} MB, {len(runs)} runs)", flush=True)
    table = render(results, sym_n, num_n)
    print(table)
    if not args.no_write:
        write_section(os.path.join(HERE, "README.md"), table)


def render(results, sym_n, num_n):
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = [START, "## Derivation time (lineargraph)", "",
             f"Produced by `python benchmarks/bench_derivation.py` on {now}.  Machine: {machine()}.",
             "",
             "Seconds, median over fresh processes (3 runs; 1 run for symbolic N >= 500), the "
             "system already built (its build time is the last columns).  *Symbolic*: "
             "`System.state_model()` and its `A`, `B` (parameters kept as symbols); *numeric*: "
             "`lineargraph.numeric.fastpath.numeric_state_space` (scipy.sparse, every parameter a number).  "
             "RLC ladder: voltage source, per section series R and L, shunt C (2N states).  "
             "MSD chain: force source on the first of N masses, each joined to the previous one "
             "(the first to the wall) by a spring and a damper (2N states).  Peak memory: "
             "maximum resident set size of the worker process (MB, includes the ~150 MB of the "
             "imports).",
             "",
             "| N | RLC symbolic | RLC numeric | MSD symbolic | MSD numeric | RLC build | peak MB (RLC sym / num) |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    def get(kind, mode, n, key="seconds"):
        r = results.get((kind, mode, n), "n/a")
        if r == "n/a":
            return "–"
        return fmt(r[key] if r else None)
    for n in num_n:
        build = results.get(("rlc", "numeric", n))
        lines.append(
            f"| {n} | {get('rlc', 'symbolic', n)} | {get('rlc', 'numeric', n)} | "
            f"{get('msd', 'symbolic', n)} | {get('msd', 'numeric', n)} | "
            f"{fmt(build['build']) if build else '–'} | "
            f"{get('rlc', 'symbolic', n, 'maxrss_mb')} / {get('rlc', 'numeric', n, 'maxrss_mb')} |")
    lines.append("")
    fits = []
    for kind in ("rlc", "msd"):
        for mode, ns in (("symbolic", sym_n), ("numeric", num_n)):
            pts = [(n, results[(kind, mode, n)]["seconds"]) for n in ns
                   if results.get((kind, mode, n)) and n >= 50]
            fits.append(f"{kind.upper()} {mode}: N^{slope(pts):.2f}")
    lines.append("Growth exponent (least-squares slope of log time on log N, N >= 50): "
                 + "; ".join(fits) + ".")
    lines.append("")
    t = lambda k, m, n: (results.get((k, m, n)) or {}).get("seconds")  # noqa: E731
    checks = [("symbolic 50-section ladder < 0.5 s", t("rlc", "symbolic", 50), 0.5),
              ("symbolic 200-section ladder < 5 s", t("rlc", "symbolic", 200), 5.0),
              ("numeric 1000-section ladder < 1 s", t("rlc", "numeric", 1000), 1.0),
              ("numeric 10000-section ladder < 10 s", t("rlc", "numeric", 10000), 10.0)]
    lines.append("Targets (issue 6): " + "; ".join(
        f"{name}: {'not measured' if v is None else ('met' if v < lim else 'NOT met')}"
        + ("" if v is None else f" ({v:.3g} s)") for name, v, lim in checks) + ".")
    lines.append(END)
    return "\n".join(lines)


def write_section(path, table, start=START, end=END):
    text = open(path).read() if os.path.exists(path) else "# Benchmarks\n"
    if start in text and end in text:
        a, b = text.index(start), text.index(end) + len(end)
        text = text[:a] + table + text[b:]
    else:
        text = text.rstrip("\n") + "\n\n" + table + "\n"
    with open(path, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
