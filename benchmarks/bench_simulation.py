"""Benchmark: generated right-hand side against a hand-written numpy one, and
the 5-s complete-system simulation with stick-slip friction.

Run: ``python benchmarks/bench_simulation.py``.  Prints a markdown table.

* rhs cost: the chapter-4 model (order 4, plain, all inputs constant).
  ``hand`` is a careful hand-written numpy version of the same equations
  (coefficients precomputed once, one ``np.array`` per call); ``bound`` is
  :meth:`GeneratedModel.bind` (values folded into the expressions, what
  ``simulate`` calls); ``generic`` is ``GeneratedModel.rhs(t, x, u, p)``
  with the parameter vector passed each call.  Median of repeats of
  ``timeit`` loops, all in the same run; the ratio is per-call time over
  the hand-written one's.
* simulation: ``lg.simulate(models/eversion_robot.py system, 5.0)``
  (friction as hybrid stick-slip), total call time (mode derivation and
  code generation included; stuck-mode derivation is cached after the
  first call) and integration time, steps, events, rhs evaluations.
"""

import os
import statistics
import sys
import time
import timeit

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "models"))

import lineargraph as lg  # noqa: E402
import eversion_robot as ch4  # noqa: E402


def hand_rhs_factory(p):
    R, L, Kt, n, rho = p["R"], p["L"], p["Kt"], p["n"], p["rho"]
    J1, J2, B1, B2, m_ac = p["J1"], p["J2"], p["B1"], p["B2"], p["m_ac"]
    K, m_ge, B3, A, Rf, Ps, Fc, Vs = p["K"], p["m_ge"], p["B3"], p["A"], p["Rf"], p["Ps"], \
        p["Fc"], p["Vs"]
    den = J1 * n ** 2 + J2 + m_ac * rho ** 2
    a11, a12, b1 = -R / L, -Kt * n / (L * rho), Vs / L
    a21, a22, a23 = Kt * n * rho / den, -(B1 * n ** 2 + B2) / den, -rho ** 2 / den
    a44, a43, b4 = -(A ** 2 * Rf + B3) / m_ge, 1 / m_ge, (A * Ps - Fc) / m_ge

    def rhs(t, x):
        i, v, F, w = x
        return np.array([a11 * i + a12 * v + b1, a21 * i + a22 * v + a23 * F,
                         K * (v - w), a43 * F + a44 * w + b4])

    return rhs


def per_call(fn, args, number=20000, repeat=7):
    times = timeit.repeat(lambda: fn(*args), number=number, repeat=repeat)
    return statistics.median(times) / number


def main():
    s = ch4.build("thesis")
    m = s.state_model()
    vals = dict(ch4.THESIS)
    g = lg.codegen.generate(m)
    bound = g.bind(inputs=dict(m.input_values))
    hand = hand_rhs_factory(vals)
    x = np.array([1.0, 1e-3, -2.0, 2e-3])
    u = np.array([m.input_values[str(k)] for k in m.inputs], dtype=float)
    pvec = g.parameter_vector()
    assert np.allclose(hand(0.0, x), bound.rhs(0.0, x), rtol=1e-12)
    assert np.allclose(hand(0.0, x), g.rhs(0.0, x, u, pvec), rtol=1e-12)
    th = per_call(hand, (0.0, x))
    tb = per_call(bound.rhs, (0.0, x))
    tg = per_call(g.rhs, (0.0, x, u, pvec))
    tj = per_call(bound.jac, (0.0, x))
    try:
        nb = g.bind(inputs=dict(m.input_values), backend="numba")
        assert np.allclose(hand(0.0, x), nb.rhs(0.0, x), rtol=1e-12)
        tn = per_call(nb.rhs, (0.0, x))
    except lg.SimulationError:  # numba not installed
        tn = None
    print("| right-hand side (chapter 4, order 4) | per call | ratio to hand-written |")
    print("| --- | ---: | ---: |")
    print(f"| hand-written numpy | {th * 1e6:.2f} us | 1.00 |")
    print(f"| generated, bound (used by simulate) | {tb * 1e6:.2f} us | {tb / th:.2f} |")
    print(f"| generated, generic (t, x, u, p) | {tg * 1e6:.2f} us | {tg / th:.2f} |")
    if tn is not None:
        print(f"| generated, bound, backend='numba' | {tn * 1e6:.2f} us | {tn / th:.2f} |")
    print(f"| generated Jacobian, bound | {tj * 1e6:.2f} us | - |")
    print()
    rows = []
    for k in range(3):
        s = ch4.build("thesis")
        t0 = time.perf_counter()
        r = lg.simulate(s, 5.0)
        total = time.perf_counter() - t0
        rows.append((total, r.wall_time, r.n_steps, r.n_events, r.nfev, r.method))
    print("| 5-s complete system with friction | call total | integration | steps | events "
          "| rhs evals | method |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | --- |")
    for k, (tot, w, ns, ne, nf, meth) in enumerate(rows):
        label = "first call (derives the stuck mode)" if k == 0 else f"repeat {k}"
        print(f"| {label} | {tot:.2f} s | {w:.2f} s | {ns} | {ne} | {nf} | {meth} |")
    r = lg.simulate(ch4.build("thesis"), 5.0, method="RK45")
    print(f"| forced RK45 | - | {r.wall_time:.2f} s | {r.n_steps} | {r.n_events} | {r.nfev} "
          "| RK45 |")
    print()
    print(f"load average: {os.getloadavg()[0]:.1f}; numpy {np.__version__}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
