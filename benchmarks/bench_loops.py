"""Long algebraic loops (issue 12 item 7): a voltage source, ``n`` series
resistors and a capacitor make one coupled algebraic block of ``n``
unknowns.

Run: ``python benchmarks/bench_loops.py [N_NUMERIC N_SYMBOLIC]`` (default
2000 and 30).  In one run it measures, each against its baseline:

* the numeric fast path with the sparse block solve, against the dense
  block solve it replaced (``fastpath.DENSE_BLOCK`` raised above ``n``), at
  ``N_NUMERIC`` resistors, and the sparse path alone at 10x and 50x that
  (linear time gives ratios near 10 and 50);
* the symbolic elimination with tearing, against the whole-block exact
  solve it replaced (``reduction.TEAR_MIN`` raised above ``n``), at
  ``N_SYMBOLIC`` resistors, and the torn path alone at 100 and 200.

Every result is checked against the analytic one, ``A = -1/(C sum R)``.
"""

import sys
import time

import sympy as sp

import lineargraph as lg
import lineargraph.core.reduction as reduction
import lineargraph.numeric.fastpath as fastpath


def chain(n, values=True):
    s = lg.System(f"chain of {n}")
    s.voltage_source("Vs", "n0", value=1.0 if values else None)
    for k in range(1, n + 1):
        s.resistor(f"R{k}", f"n{k - 1}", f"n{k}", value=(1.0 + (k % 7) / 10) if values else None)
    s.capacitor("C", f"n{n}", value=2.0 if values else None)
    return s


def numeric(n, dense=False):
    s = chain(n)
    s.normal_tree()  # the tree is the same for both; time the derivation
    saved = fastpath.DENSE_BLOCK
    if dense:
        fastpath.DENSE_BLOCK = n + 1
    try:
        t0 = time.perf_counter()
        ss = lg.numeric_state_space(s)
        dt = time.perf_counter() - t0
    finally:
        fastpath.DENSE_BLOCK = saved
    r_total = sum(1.0 + (k % 7) / 10 for k in range(1, n + 1))
    assert abs(ss.A[0, 0] * r_total * 2.0 + 1) < 1e-9
    return dt


def symbolic(n, whole=False):
    s = chain(n, values=False)
    s.equations()
    saved = reduction.TEAR_MIN
    if whole:
        reduction.TEAR_MIN = n + 1
    try:
        t0 = time.perf_counter()
        (rhs,) = s.state_model().rhs
        dt = time.perf_counter() - t0
    finally:
        reduction.TEAR_MIN = saved
    V, Vs, C = sp.symbols("V_C Vs C")
    R = sp.Add(*sp.symbols(f"R1:{n + 1}"))
    assert sp.cancel(rhs - (Vs - V) / (C * R)) == 0
    return dt


def main(argv):
    nn, ns = (int(a) for a in argv) if argv else (2000, 30)
    print(f"numeric fast path, chain of {nn} resistors (one block of {nn} unknowns)")
    d, s_ = numeric(nn, dense=True), numeric(nn)
    print(f"  dense block solve (before) {d:8.3f} s   sparse (after) {s_:8.3f} s   "
          f"ratio {d / s_:6.1f}x")
    for k in (10, 50):
        t = numeric(nn * k)
        print(f"  sparse, {nn * k:>7} resistors {t:8.3f} s   ratio to {nn}: {t / s_:6.1f} "
              f"(linear: {k})")
    print(f"symbolic elimination, chain of {ns} resistors")
    w, tt = symbolic(ns, whole=True), symbolic(ns)
    print(f"  whole block (before) {w:8.3f} s   torn (after) {tt:8.3f} s   ratio {w / tt:6.1f}x")
    for n in (100, 200):
        t = symbolic(n)
        print(f"  torn, {n} resistors {t:8.3f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
