"""lineargraph against its peers on the RLC ladder, side by side in one run.

Run: ``python benchmarks/bench_peers.py`` (creates ``benchmarks/.peers-venv``
with lcapy, BondGraphTools and bondgraph from PyPI on first use; they are
never dependencies of lineargraph).  For each N (10, 20, 50) every tool
derives the ladder's state equations in its own fresh process, one process
at a time, each stopped after ``--timeout`` seconds (120).  Where a peer
finishes, its A (at the ladder's values) must have the same characteristic
polynomial as lineargraph's: compared through the sorted eigenvalues.
Writes its table into ``benchmarks/README.md`` between
``<!-- peers:start -->`` and ``<!-- peers:end -->``.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
VENV = os.path.join(HERE, ".peers-venv")
PEERS = {"lcapy": "lcapy", "BondGraphTools": "BondGraphTools", "bondgraph": "bondgraph"}
START, END = "<!-- peers:start -->", "<!-- peers:end -->"
sys.path.insert(0, os.path.dirname(HERE))


def venv_python():
    py = os.path.join(VENV, "bin", "python")
    if not os.path.exists(py):
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
    status = {}
    for mod, pkg in PEERS.items():
        ok = subprocess.run([py, "-c", f"import {mod}"], capture_output=True).returncode == 0
        if not ok:
            r = subprocess.run([py, "-m", "pip", "install", "-q", pkg], capture_output=True, text=True)
            ok = r.returncode == 0 and subprocess.run([py, "-c", f"import {mod}"],
                                                      capture_output=True).returncode == 0
        status[mod] = ok
    return py, status


def versions(py):
    code = ("import importlib.metadata as m, json; print(json.dumps({p: m.version(p) for p in "
            + repr(list(PEERS.values())) + "}))")
    try:
        return json.loads(subprocess.run([py, "-c", code], capture_output=True, text=True).stdout)
    except Exception:
        return {}


def run(cmd, timeout, stdin=""):
    try:
        p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"timeout": True}
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if not lines:
        return {"error": (p.stderr.strip().splitlines() or ["no output"])[-1][:200]}
    return json.loads(lines[-1])


def agree(e1, e2, tol=1e-6):
    import numpy as np

    a = np.array([complex(*e) for e in e1]); b = np.array([complex(*e) for e in e2])
    if a.shape != b.shape:
        return False
    key = lambda z: (round(z.real, 6), round(z.imag, 6))  # noqa: E731
    a, b = np.array(sorted(a, key=key)), np.array(sorted(b, key=key))
    return bool(np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(a))))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 50])
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--lg-repeats", type=int, default=3)
    ap.add_argument("--peer-repeats", type=int, default=3,
                    help="runs per peer and N (median); a peer stopped once is not run again")
    ap.add_argument("--cold-repeats", type=int, default=1,
                    help="runs per tool and N without warming sympy's lazy imports (median)")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    from lineargraph.core.generators import rlc_ladder

    py, status = venv_python()
    vers = versions(py)
    rows = {}
    for n in args.sizes:
        vals = json.dumps(dict(rlc_ladder(n).values))
        lg = [sys.executable, os.path.join(HERE, "_lg_worker.py"), "rlc"]
        lg_runs = [run(lg + ["symbolic", str(n), "--eig"], args.timeout)
                   for _ in range(args.lg_repeats)]
        cold_runs = [run(lg + ["symbolic", str(n), "--cold"], args.timeout)
                     for _ in range(args.cold_repeats)]
        num_runs = [run(lg + ["numeric", str(n), "--eig"], args.timeout)
                    for _ in range(args.lg_repeats)]
        ref = lg_runs[0].get("eig")
        row = {"lineargraph (symbolic)": dict(seconds=statistics.median(r["seconds"] for r in lg_runs),
                                              cold=statistics.median(r["seconds"] for r in cold_runs),
                                              agree=True),
               "lineargraph (numeric)": dict(seconds=statistics.median(r["seconds"] for r in num_runs),
                                             agree=agree(num_runs[0]["eig"], ref))}
        for tool in PEERS:
            if not status[tool]:
                row[tool] = {"error": "could not be installed from PyPI here"}
                continue
            r = peer(py, tool, n, vals, args.peer_repeats, args.timeout)
            if "seconds" in r and args.cold_repeats:
                c = peer(py, tool, n, vals, args.cold_repeats, args.timeout, ["--cold"])
                if "seconds" in c:
                    r["cold"] = c["seconds"]
            if "eig" in r:
                r["agree"] = agree(r["eig"], ref)
            row[tool] = r
            print(n, tool, {k: v for k, v in r.items() if k != "eig"}, flush=True)
        print(n, {k: v.get("seconds") for k, v in row.items()}, flush=True)
        rows[n] = row
    table = render(rows, vers, args)
    print(table)
    if not args.no_write:
        from bench_derivation import write_section

        write_section(os.path.join(HERE, "README.md"), table, START, END)


def peer(py, tool, n, vals, repeats, timeout, extra=()):
    """The median of ``repeats`` fresh runs of a peer (a run stopped or
    failing once is not repeated: it is the answer)."""
    runs = []
    for _ in range(repeats):
        r = run([py, os.path.join(HERE, "_peer_worker.py"), tool, str(n), *extra], timeout, vals)
        runs.append(r)
        if "seconds" not in r:
            return r
    return dict(runs[0], seconds=statistics.median(x["seconds"] for x in runs), runs=len(runs))


def cell(r, timeout):
    if r.get("timeout"):
        return f"> {timeout:.0f} (stopped)"
    if "error" in r:
        return "error: " + r["error"].replace("|", "/")[:80]
    s = f"{r['seconds']:.3g}"
    if "cold" in r:
        s += f" / {r['cold']:.3g}"
    if r.get("agree") is False:
        s += " (A DISAGREES)"
    return s


def render(rows, vers, args):
    from bench_derivation import machine

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    tools = list(next(iter(rows.values())))
    lines = [START, "## Peers: RLC ladder derivation, side by side", "",
             f"Produced by `python benchmarks/bench_peers.py` on {now}.  Machine: {machine()}.  Peers "
             f"in `benchmarks/.peers-venv` (never lineargraph dependencies): "
             + ", ".join(f"{k} {v}" for k, v in vers.items()) + ".",
             "",
             f"Seconds to derive the state matrix of the N-section ladder, each in a fresh process, one at "
             f"a time, stopped after {args.timeout:.0f} s; peers: median of {args.peer_repeats} runs (a peer stopped "
             f"or failing once is not run again).  lineargraph: median of {args.lg_repeats} runs "
             "(symbolic: `state_model()` + `A`, `B` with symbolic R, L, C; numeric: "
             "`numeric_state_space`).  Peers: "
             "lcapy and bondgraph with symbolic R, L, C (`Circuit(...).ss.A`; "
             "`BondGraph.get_state_equations()` + Jacobian), BondGraphTools with numeric values "
             "(`constitutive_relations`, an implicit DAE).  Every finished peer's A, at the ladder's "
             "values, has the same eigenvalues (characteristic polynomial) as lineargraph's unless "
             "marked DISAGREES.  pyBondGraph (Python 3.13 only) is not run.",
             "",
             "*warm / cold*: every worker (`_lg_worker.py`, `_peer_worker.py`) first warms sympy's "
             "own lazy imports, outside the timer, with one `sympy.Add` of three symbols (a "
             "process's first `Add.flatten` imports `sympy.tensor.tensor` and with it "
             "`sympy.combinatorics`, 20-60 ms that every sympy program pays once, inside or "
             "outside its timed window depending on whether it built an `Add` before); nothing "
             "of lineargraph's own runs before the timer.  The figure after the slash is the "
             f"same without the warm-up (`--cold`, median of {args.cold_repeats} runs).  The "
             "ratio columns compare warm with warm and cold with cold.",
             "",
             "| N | " + " | ".join(tools) + " | fastest peer / lineargraph symbolic (warm) | "
             "(cold) |",
             "|---:|" + "---:|" * (len(tools) + 2)]
    for n, row in rows.items():
        lg_r = row["lineargraph (symbolic)"]
        ratios = []
        for key in ("seconds", "cold"):
            peers = [r.get(key) for k, r in row.items()
                     if not k.startswith("lineargraph") and r.get(key)]
            lg_s = lg_r.get(key)
            ratios.append(f"{min(peers) / lg_s:.0f}x" if peers and lg_s else
                          f"> {args.timeout / lg_s:.0f}x (no peer finished)" if lg_s else "-")
        lines.append(f"| {n} | " + " | ".join(cell(row[t], args.timeout) for t in tools)
                     + f" | {ratios[0]} | {ratios[1]} |")
    lines.append("")
    lines.append("Targets: issue 6, at N = 20 at least 10x the fastest peer, at N = 50 at least "
                 "50x; issue 14, at N = 20 at least 30x (warm).")
    lines.append(END)
    return "\n".join(lines)


if __name__ == "__main__":
    main()
