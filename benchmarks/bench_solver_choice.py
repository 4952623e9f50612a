"""Benchmark: the automatic solver choice of ``lg.simulate`` along the
trajectory (issue 11).

Run: ``python benchmarks/bench_solver_choice.py [--t-end T]``.  Prints a
markdown table.

For every built-in model (:func:`lineargraph.builtin_models`) and each of
its parameter sets, and for the closed loops of
``models/eversion_velocity_control.py`` (``thesis_loop`` on each parameter
set, ``pi_loop`` on ``feasible``), the default run (``method=None``) and
each of RK45, Radau, BDF and LSODA with the same tolerances (the defaults,
``rtol=1e-6, atol=1e-9``) over the CLI's default horizon (5 s), and the
48-hour run of ``heated_room`` (a thermal model's own horizon).  Columns:
solver steps (all modes), events, and for the default run the method it
ended with, its steps over the best method's, and whether its events and
final state agree with the best method's (``rtol=1e-3`` relative to the
largest state magnitude over the run, the same events at the same times within
``1e-5 * t_end``: the methods' own event times differ by a few 1e-6 s at these
tolerances).
The rule checked: the default's steps are at most 1.5x the best method's.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "models"))

import lineargraph as lg  # noqa: E402

METHODS = ("RK45", "Radau", "BDF", "LSODA")
RTOL, ATOL = 1e-6, 1e-9


def cases(t_end):
    """``(label, model, horizon)`` of every built-in model and parameter
    set, the chapter-6 closed loops, and the 48-hour thermal run."""
    import importlib
    out = []
    for name in lg.builtin_models():
        mod = importlib.import_module(name)
        for ps in getattr(mod, "PARAMETER_SETS", {None: None}):
            out.append((f"{name} [{ps}]" if ps else name, lg.load_model(name, parameter_set=ps),
                        t_end))
    ev = importlib.import_module("eversion_velocity_control")
    for ps in ev.PARAMETER_SETS:
        out.append((f"thesis_loop({ps!r})", ev.thesis_loop(ps), t_end))
    out.append(("pi_loop('feasible')", ev.pi_loop("feasible"), t_end))
    out.append(("heated_room, 48 h", lg.load_model("heated_room"), 48 * 3600.0))
    return out


def run(model, method, t_end):
    try:
        return lg.simulate(model, t_end, method=method, rtol=RTOL, atol=ATOL,
                           max_steps=400_000, max_wall_time=300.0)
    except lg.SimulationError as exc:
        return exc


def same(a, b, t_end=5.0):
    """Events and final state of two results agree."""
    if len(a.events) != len(b.events):
        return False
    pairs = zip(a.events, b.events)
    if any(abs(ta - tb) > 1e-5 * t_end or la != lb for (ta, la), (tb, lb) in pairs):
        return False
    scale = np.maximum(np.abs(a.x).max(axis=0), np.abs(b.x).max(axis=0))
    return bool(np.all(np.abs(a.x[-1] - b.x[-1]) <= 1e-3 * scale + 1e-9))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-end", type=float, default=5.0)
    ap.add_argument("--case", default="", help="only the systems whose label contains this")
    args = ap.parse_args(argv)
    print(f"| system | default (method) | {' | '.join(METHODS)} | events | default / best | "
          "same events, final state |")
    print("| --- | --- |" + " ---: |" * len(METHODS) + " ---: | ---: | --- |")
    worst = 0.0
    for label, model, t_end in cases(args.t_end):
        if args.case not in label:
            continue
        res = {m: run(model, m, t_end) for m in METHODS}
        d = run(model, None, t_end)
        ok = {m: r for m, r in res.items() if not isinstance(r, Exception)}
        best = min(ok, key=lambda m: ok[m].n_steps)
        cells = [f"{r.n_steps}" if m in ok else "fails" for m, r in res.items()]
        if isinstance(d, Exception):
            print(f"| {label} | fails: {d} |")
            worst = np.inf
            continue
        ratio = d.n_steps / ok[best].n_steps
        worst = max(worst, ratio)
        print(f"| {label} | {d.n_steps} ({d.method}) | {' | '.join(cells)} | {d.n_events} | "
              f"{ratio:.2f} (best {best}) | {'yes' if same(d, ok[best], t_end) else 'NO'} |")
    print(f"\nworst default / best: {worst:.2f}")


if __name__ == "__main__":
    main()
