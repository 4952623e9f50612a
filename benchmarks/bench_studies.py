"""Benchmark: a 10,000-set parameter sweep of the chapter-3 motor model.

Vectorised (:func:`lineargraph.analysis.studies.evaluate`: ``A, B, C, D`` lambdified
once and evaluated on arrays, batched eigenvalues, batched step
responses) against a plain Python loop over the same parameter sets that
does the same numerics set by set (the same lambdified matrices called with
scalars, ``numpy.linalg.eig`` / ``solve``, the same step-response
formula).  Both are timed in the same run and their results compared.
A second baseline, the naive loop over :mod:`lineargraph.analysis` (sympy
substitution per set), is timed on the first ``NAIVE`` sets and
extrapolated (stated as such).

Metrics per set: eigenvalues, DC gain of ``Vs -> (i_L, U_m)``, and the
settling time and overshoot of the 12 V step response on 400 samples.

Run: ``python benchmarks/bench_studies.py [N]``.
"""

import os
import sys
import time

import numpy as np
import sympy as sp

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph import studies

HERE = os.path.dirname(os.path.abspath(__file__))
NAIVE = 100


def samples(model, n, seed=0):
    rng = np.random.default_rng(seed)
    return {p: model.values[p] * rng.uniform(0.8, 1.2, n) for p in ("R", "L", "Kt", "J2", "B")}


def _compiled(model):
    A, B, C, D, _ = an.symbolic_matrices(model)
    params = list(model.parameters)
    f = sp.lambdify(params, [e for M in (A, B, C, D) for e in M], "numpy", cse=True)
    return f, params, [M.shape for M in (A, B, C, D)]


def loop(model, samp, t=None, omega=None):
    """The same computation, one parameter set at a time: the modal metrics
    (eigenvalues, minimum damping, DC gain, frequency response on
    ``omega``) or, with ``t``, the step metrics (settling time, overshoot)."""
    f, params, shapes = _compiled(model)
    base = {p.name: model.values[p.name] for p in params}
    n = len(next(iter(samp.values())))
    out = []
    for i in range(n):
        vals = dict(base)
        for k, v in samp.items():
            vals[k] = v[i]
        flat = f(*[vals[p.name] for p in params])
        mats, k = [], 0
        for r, c in shapes:
            mats.append(np.array(flat[k:k + r * c], float).reshape(r, c))
            k += r * c
        a, b, c, d = mats
        if t is None:
            lam = np.linalg.eigvals(a)
            lam = lam[np.lexsort((lam.imag, np.abs(lam.real)))]
            zeta = np.min(-lam.real / np.abs(lam))
            dc = d - c @ np.linalg.solve(a, b)
            if omega is None:
                out.append((lam, zeta, dc))
                continue
            M = 1j * omega[:, None, None] * np.eye(a.shape[0]) - a
            H = c @ np.linalg.solve(M, np.broadcast_to(b, (omega.size,) + b.shape)) + d
            out.append((lam, zeta, dc, H))
        else:
            lam, V = np.linalg.eig(a)
            w = np.linalg.solve(V, b[:, 0].astype(complex))
            phi = np.expm1(np.outer(t, lam)) / lam
            y = ((phi * w) @ (c @ V).T).real + d[:, 0]
            infos = [an.step_info(t, y[:, j]) for j in range(y.shape[1])]
            out.append(([x["settling_time"] for x in infos], [x["overshoot"] for x in infos]))
    return [np.array(z) for z in zip(*out)]


def naive(model, samp, t, n):
    """What one would write with lineargraph.analysis alone."""
    for i in range(n):
        vals = {k: v[i] for k, v in samp.items()}
        an.modes(model, vals)
        an.steady_state_gain(model, params=vals)
        r = an.step_response(model, "Vs", None, t, params=vals)
        for j in range(r.y.shape[1]):
            an.step_info(t, r.y[:, j])


def main(n=10_000):
    model = lg.load_model(os.path.join(HERE, "..", "models", "dc_motor_rack_pinion.py")) \
        .state_model(outputs=["i_L", "U_m"])
    samp = samples(model, n)
    t = np.linspace(0.0, 0.4, 400)
    omega = np.logspace(0, 5, 50)
    modal = ["eigenvalues", "min_damping", "dc_gain", "frequency_response"]
    step = ["settling_time", "overshoot"]
    studies.evaluate(model, {k: v[:10] for k, v in samp.items()}, modal + step, input="Vs", t=t,
                     omega=omega, progress=False)  # warm-up (imports, lambdify)
    rows = {}
    cases = (("eig", modal[:3], {}), ("modal", modal, dict(omega=omega)),
             ("step", step, dict(t=t)))
    for name, metrics, kw in cases:
        t0 = time.perf_counter()
        r = studies.evaluate(model, samp, metrics, input="Vs", progress=False, **kw)
        t_vec = time.perf_counter() - t0
        t0 = time.perf_counter()
        ref = loop(model, samp, **kw)
        t_loop = time.perf_counter() - t0
        same = all(np.allclose(r[m], x, rtol=1e-9, atol=1e-12) for m, x in zip(metrics, ref))
        rows[name] = (t_vec, t_loop, same)
    m = min(NAIVE, n)
    t0 = time.perf_counter()
    naive(model, samp, t, m)
    t_naive = (time.perf_counter() - t0) * n / m
    print(f"chapter-3 motor, {n} parameter sets (R, L, Kt, J2, B each uniform +-20 %)")
    print(f"{'metrics':<58} {'vectorised':>10} {'loop':>9} {'ratio':>6}  same")
    labels = {"eig": "eigenvalues, min damping, DC gain",
              "modal": "eigenvalues, min damping, DC gain, H(jw) on 50 frequencies",
              "step": f"step settling time and overshoot ({t.size} samples)"}
    for name, (tv, tl, same) in rows.items():
        print(f"{labels[name]:<58} {tv:9.3f}s {tl:8.3f}s {tl / tv:5.1f}x  {same}")
    print(f"naive loop over lineargraph.analysis (all metrics): {t_naive:.1f} s, extrapolated "
          f"from {m} sets; ratio {t_naive / (rows['modal'][0] + rows['step'][0]):.0f}x against "
          "the two vectorised runs")
    return rows, t_naive


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10_000)
