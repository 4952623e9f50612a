"""Benchmark (issue 14): a linear mode's right-hand side as ``A @ x + b(t)``
against the generated arithmetic (``lambdify_array`` of the folded
expressions, what ``simulate`` called before), per call and inside
``scipy.integrate.solve_ivp``.

Run: ``python benchmarks/bench_linear_modes.py``.  Prints a markdown table.

Both forms are built from the same bound model (values folded in) in the
same run; each figure is the median of repeats, and the ratio is the matrix
form's time over the generated form's.  Models: the chapter-4 robot's
sliding mode (order 4, constant inputs), the chapter-4 robot driven by a
sine voltage (``b`` a function of ``t``), and RLC ladders of 50 and 500
sections (100 and 1,000 states; the latter's matrix is sparse CSR).
"""

import statistics
import time
import timeit

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

import lineargraph as lg
from lineargraph.core.generators import rlc_ladder
from lineargraph.numeric.codegen import affine_rhs, generate, lambdify_array


def forms(model, inputs):
    b = generate(model).bind(inputs={**dict(model.input_values), **(inputs or {})})
    xs = list(model.states)
    folded = [e.xreplace(b._subs) for e in model.rhs]  # noqa: SLF001 (the same folding)
    generated = lambdify_array((lg.t, xs), folded, "generated")
    matrix = affine_rhs(b.jac_matrix, [e.xreplace(dict.fromkeys(xs, 0)) for e in folded])
    return generated, matrix, b.jac_matrix, b.affine


def per_call(fn, x, number):
    return statistics.median(timeit.repeat(lambda: fn(0.1, x), number=number, repeat=7)) / number


def in_solver(fn, jac, x0, t_end, method):
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        kw = {"jac": jac} if method == "Radau" else {}
        sol = solve_ivp(fn, (0.0, t_end), x0, method=method, rtol=1e-6, atol=1e-9, **kw)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), sol.nfev


def main():
    robot = lg.load_model("eversion_robot")
    cases = [
        ("chapter 4, plain (order 4)", robot.state_model(), None, 0.05, 4000),
        ("chapter 4, Vs = 5 sin(100 t)", robot.state_model(), {"Vs": 5 * sp.sin(100 * lg.t)}, 0.05,
         4000),
        ("RLC ladder, 50 sections (100 states)", rlc_ladder(50).state_model(), None, 5.0, 2000),
        ("RLC ladder, 50 sections, Vs = sin(3 t)", rlc_ladder(50).state_model(),
         {"Vs": sp.sin(3 * lg.t)}, 5.0, 2000),
        ("RLC ladder, 500 sections (1,000 states, sparse)",
         lg.numeric_state_space(rlc_ladder(500)).to_state_model(), None, 5.0, 200),
    ]
    print("| model | per call: generated | per call: A @ x + b | ratio | solve_ivp RK45: "
          "generated | A @ x + b | ratio | same result | simulate uses |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |")
    for name, model, inputs, t_end, number in cases:
        gen, mat, A, used = forms(model, inputs)
        x = np.linspace(0.1, 1.0, len(model.states))
        same = np.allclose(gen(0.1, x), mat(0.1, x), rtol=1e-12, atol=1e-12 * np.abs(gen(0.1, x)).max())
        pg, pm = per_call(gen, x, number), per_call(mat, x, number)
        x0 = np.zeros(len(model.states))
        sg, _ = in_solver(gen, A, x0, t_end, "RK45")
        sm, _ = in_solver(mat, A, x0, t_end, "RK45")
        print(f"| {name} | {pg * 1e6:.2f} us | {pm * 1e6:.2f} us | {pm / pg:.2f} | {sg:.3f} s | "
              f"{sm:.3f} s | {sm / sg:.2f} | {'yes' if same else 'NO'} | "
              f"{'A @ x + b' if used else 'generated'} |")


if __name__ == "__main__":
    main()
