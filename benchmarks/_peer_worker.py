"""One peer derivation in its own process (run by bench_peers.py in the peers' venv).

Usage: python _peer_worker.py TOOL N [--cold] -> prints one JSON line
{"tool", "n", "cold", "seconds", "eig": [[re, im], ...]} (eigenvalues of A at
the ladder's values, for the agreement check) or {"error": ...}.
Before the timer (and before the tool's own imports) the worker warms sympy's
lazy imports with one ``Add`` of three symbols, as ``_lg_worker.py`` does;
``--cold`` leaves that out.
The ladder: voltage source Vs at the input; per section k a series
resistor Rk and inductor Lk and a shunt capacitor Ck, with the same seeded
values as lineargraph.core.generators.rlc_ladder (passed in as JSON on stdin).
"""

import json
import resource
import sys
import time


def lcapy_ladder(n, vals):
    from lcapy import Circuit

    node = lambda k: k + 1  # n_k  # noqa: E731
    mid = lambda k: n + 1 + k  # a_k  # noqa: E731
    lines = ["Vs 1 0"]
    for k in range(1, n + 1):
        lines += [f"R{k} {node(k - 1)} {mid(k)}", f"L{k} {mid(k)} {node(k)}", f"C{k} {node(k)} 0"]
    t0 = time.perf_counter()
    cct = Circuit("\n".join(lines))
    A = cct.ss.A
    seconds = time.perf_counter() - t0
    import sympy as sp

    M = sp.Matrix(A.sympy if hasattr(A, "sympy") else A)
    subs = {s: vals[s.name] for s in M.free_symbols if s.name in vals}
    return seconds, M.xreplace(subs)


def bondgraph_ladder(n, vals):
    import sympy as sp
    from bondgraph.common import Bond
    from bondgraph.core import BondGraph
    from bondgraph.elements import Element_C, Element_I, Element_R, Source_effort
    from bondgraph.junctions import JunctionEqualEffort, JunctionEqualFlow

    t0 = time.perf_counter()
    g = BondGraph()
    prev = Source_effort("Vs", sp.Symbol("Vs"))
    states = []
    for k in range(1, n + 1):
        j1 = JunctionEqualFlow(f"s{k}")
        j0 = JunctionEqualEffort(f"p{k}")
        R = Element_R(f"R{k}", sp.Symbol(f"R{k}"))
        q, p = sp.Symbol(f"q{k}"), sp.Symbol(f"p{k}")
        states += [p, q]
        I = Element_I(f"L{k}", sp.Symbol(f"L{k}"), p)
        C = Element_C(f"C{k}", sp.Symbol(f"C{k}"), q)
        for a, b in [(prev, j1), (j1, R), (j1, I), (j1, j0), (j0, C)]:
            g.add(Bond(a, b))
        prev = j0
    eqs = g.get_state_equations()
    keys = list(eqs)
    A = sp.Matrix([eqs[x] for x in keys]).jacobian(sp.Matrix(keys))
    seconds = time.perf_counter() - t0
    subs = {s: vals[s.name] for s in A.free_symbols if s.name in vals}
    return seconds, A.xreplace(subs)


def bgt_ladder(n, vals):
    import sympy as sp
    import BondGraphTools as bgt

    t0 = time.perf_counter()
    model = bgt.new(name="ladder")
    Se = bgt.new("Se", name="Vs")
    bgt.add(model, Se)
    prev = Se
    for k in range(1, n + 1):
        j1 = bgt.new("1", name=f"s{k}")
        j0 = bgt.new("0", name=f"p{k}")
        R = bgt.new("R", name=f"R{k}", value=vals[f"R{k}"])
        L = bgt.new("I", name=f"L{k}", value=vals[f"L{k}"])
        C = bgt.new("C", name=f"C{k}", value=vals[f"C{k}"])
        bgt.add(model, j1, j0, R, L, C)
        for a, b in [(prev, j1), (j1, R), (j1, L), (j1, j0), (j0, C)]:
            bgt.connect(a, b)
        prev = j0
    rel = model.constitutive_relations
    seconds = time.perf_counter() - t0
    # relations: dx_i - f_i(x, u) = 0 (implicit); A = df/dx
    xs = sorted({s for r in rel for s in r.free_symbols if s.name.startswith("x_")}, key=lambda s: int(s.name[2:]))
    dxs = [sp.Symbol(f"dx_{x.name[2:]}") for x in xs]
    E, F = sp.linear_eq_to_matrix([sp.expand(r) for r in rel], dxs)
    # E dx = F(x, u): dx = E^-1 F, A = E^-1 dF/dx
    G = sp.Matrix([r.subs({d: 0 for d in dxs}) for r in rel])
    A = -(E.inv() * G.jacobian(xs)) if E.shape[0] == len(xs) else None
    return seconds, A


def main():
    tool, n = sys.argv[1], int(sys.argv[2])
    cold = "--cold" in sys.argv
    vals = json.loads(sys.stdin.read())
    if not cold:  # sympy's own lazy imports (the same in _lg_worker.py)
        import sympy

        sympy.Add(*sympy.symbols("a b c"))
    fn = {"lcapy": lcapy_ladder, "bondgraph": bondgraph_ladder, "BondGraphTools": bgt_ladder}[tool]
    try:
        seconds, A = fn(n, vals)
        import numpy as np

        An = np.array(A.evalf(), dtype=float)
        eig = np.linalg.eigvals(An)
        out = dict(tool=tool, n=n, cold=cold, seconds=seconds, eig=[[float(e.real), float(e.imag)] for e in eig])
    except Exception as exc:  # report, never hide
        out = dict(tool=tool, n=n, cold=cold, error=f"{type(exc).__name__}: {exc}"[:300])
    out["maxrss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(out))


if __name__ == "__main__":
    main()
