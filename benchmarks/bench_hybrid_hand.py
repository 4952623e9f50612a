"""Benchmark: the 5-s complete-system simulation with stick-slip friction,
``lg.simulate`` against the same equations integrated by hand-written scipy
code, as ratios measured in the same run (issue 6).

Run: ``python benchmarks/bench_hybrid_hand.py``.  Prints a markdown table.

The hand-written version is what a careful user would write: the chapter-4
state equations with their coefficients precomputed, a slip mode (friction
``-Fc*dir`` with the direction fixed per mode) and a stick mode (``U_m_ge``
held at exactly 0), ``scipy.integrate.solve_ivp`` with ``Radau``, the
analytic Jacobian, the same tolerances as ``lg.simulate``'s defaults
(``rtol=1e-6, atol=1e-9``) and terminal events for the switches (velocity
crossing zero while slipping; the net force reaching the static limit while
stuck).  Both runs must give the same events and the same final state.
"""

import os
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "models"))

import lineargraph as lg  # noqa: E402
import eversion_robot as ch4  # noqa: E402

RTOL, ATOL = 1e-6, 1e-9


def hand_hybrid(p, Fs, t_end=5.0):
    """Hand-written stick-slip integration; returns (final x, n_events, n_steps, nfev)."""
    R, L, Kt, n, rho = p["R"], p["L"], p["Kt"], p["n"], p["rho"]
    J1, J2, B1, B2, m_ac = p["J1"], p["J2"], p["B1"], p["B2"], p["m_ac"]
    K, m_ge, B3, A, Rf, Ps, Fc, Vs = (p[k] for k in ("K", "m_ge", "B3", "A", "Rf", "Ps", "Fc", "Vs"))
    den = J1 * n ** 2 + J2 + m_ac * rho ** 2
    a11, a12, b1 = -R / L, -Kt * n / (L * rho), Vs / L
    a21, a22, a23 = Kt * n * rho / den, -(B1 * n ** 2 + B2) / den, -rho ** 2 / den
    a44, a43, fh = -(A ** 2 * Rf + B3) / m_ge, 1 / m_ge, A * Ps
    jac_slip = np.array([[a11, a12, 0, 0], [a21, a22, a23, 0], [0, K, 0, -K], [0, 0, a43, a44]])
    jac_stick = jac_slip.copy()
    jac_stick[3, :] = 0.0
    jac_stick[2, 3] = 0.0

    def slip(direction):
        b4 = (fh - Fc * direction) / m_ge

        def f(t, x):
            i, v, F, w = x
            return np.array([a11 * i + a12 * v + b1, a21 * i + a22 * v + a23 * F,
                             K * (v - w), a43 * F + a44 * w + b4])

        def stop(t, x):
            return x[3]
        stop.terminal, stop.direction = True, -direction
        return f, stop

    def stick_f(t, x):
        i, v, F, _ = x
        return np.array([a11 * i + a12 * v + b1, a21 * i + a22 * v + a23 * F, K * v, 0.0])

    def breakaway(t, x):
        return abs(x[2] + fh) - Fs
    breakaway.terminal, breakaway.direction = True, 1

    t, x = 0.0, np.zeros(4)
    events = steps = nfev = 0
    net = x[2] + fh
    mode = ("slip", np.sign(net)) if abs(net) > Fs else ("stick", 0.0)
    while t < t_end:
        if mode[0] == "slip":
            f, ev = slip(mode[1])
            sol = solve_ivp(f, (t, t_end), x, method="Radau", jac=jac_slip, events=ev,
                            rtol=RTOL, atol=ATOL)
        else:
            sol = solve_ivp(stick_f, (t, t_end), x, method="Radau", jac=jac_stick,
                            events=breakaway, rtol=RTOL, atol=ATOL)
        steps += len(sol.t) - 1
        nfev += sol.nfev
        t, x = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:
            break
        events += 1
        if mode[0] == "slip":
            x[3] = 0.0
            net = x[2] + fh
            mode = ("stick", 0.0) if abs(net) <= Fs else ("slip", np.sign(net))
        else:
            mode = ("slip", np.sign(x[2] + fh))
    return x, events, steps, nfev


def main(repeats=5):
    vals = dict(ch4.THESIS)
    Fs = ch4.FR_STATIC
    lg.simulate(ch4.build("thesis"), 5.0)  # warm: derives and caches the stuck mode
    hand_t, lg_t, lg_int, lg_rep, lg_nb = [], [], [], [], []
    same = ch4.build("thesis")
    lg.simulate(same, 5.0)  # derives the modes and generates their code once
    lg.simulate(same, 5.0, backend="numba")
    for _ in range(repeats):
        t0 = time.perf_counter()
        lg.simulate(same, 5.0)
        lg_rep.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        lg.simulate(same, 5.0, backend="numba")
        lg_nb.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        xh, eh, sh, fh_ = hand_hybrid(vals, Fs)
        hand_t.append(time.perf_counter() - t0)
        s = ch4.build("thesis")
        t0 = time.perf_counter()
        r = lg.simulate(s, 5.0)
        lg_t.append(time.perf_counter() - t0)
        lg_int.append(r.wall_time)
    xl = np.asarray(r.x[-1], dtype=float)
    th, tl, ti, tr, tn = (statistics.median(v) for v in (hand_t, lg_t, lg_int, lg_rep, lg_nb))
    print("| 5-s complete system with friction (Radau, rtol 1e-6, atol 1e-9) | wall time "
          "| ratio to hand-written | steps | events | rhs evals |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    print(f"| hand-written scipy (solve_ivp + events) | {th:.3f} s | 1.00 | {sh} | {eh} | {fh_} |")
    print(f"| lg.simulate, same system again (modes and code cached) | {tr:.3f} s | {tr / th:.2f} "
          f"| {r.n_steps} | {r.n_events} | {r.nfev} |")
    print(f"| lg.simulate(backend='numba'), same system again | {tn:.3f} s | {tn / th:.2f} | | | |")
    print(f"| lg.simulate, new system: integration incl. deriving the modes | {ti:.3f} s "
          f"| {ti / th:.2f} | | | |")
    print(f"| lg.simulate, new system: whole call | {tl:.3f} s | {tl / th:.2f} | | | |")
    print()
    print("final state (i_L, U_m_ac, F_K, U_m_ge), hand-written:", np.array2string(xh, precision=6))
    print("final state (i_L, U_m_ac, F_K, U_m_ge), lg.simulate: ", np.array2string(xl, precision=6))
    assert eh == r.n_events and np.allclose(xh, xl, rtol=1e-3, atol=1e-6), "runs disagree"
    print(f"medians of {repeats} alternating runs; load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
