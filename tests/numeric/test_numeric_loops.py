"""Long algebraic loops (issue 12 item 7).

A chain of resistors between a source and a capacitor is one coupled
algebraic block (every tree resistor's voltage needs the link's current,
which needs all of them).  The numeric path factorises such a block sparse
(a dense one of 100,000 unknowns asks for 74.5 GiB); the symbolic path
tears it at the link, so one equation is solved instead of an ``n x n``
exact system over the rational functions.
"""

import os
import random
import resource
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
import lineargraph.core.reduction as reduction
import lineargraph.numeric.fastpath as fastpath
from lineargraph.exceptions import ModelError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FULL = os.environ.get("LINEARGRAPH_FULL") == "1"


def chain(n, values=True):
    """Source Vs, resistors R1..Rn in series, capacitor C at the end."""
    s = lg.System(f"chain of {n}")
    s.voltage_source("Vs", "n0", value=1.0 if values else None)
    for k in range(1, n + 1):
        s.resistor(f"R{k}", f"n{k - 1}", f"n{k}", value=(1.0 + (k % 7) / 10) if values else None)
    s.capacitor("C", f"n{n}", value=2.0 if values else None)
    return s


def ladder(n):
    """Resistive ladder: series Sk between nodes, shunt Pk to ground, one capacitor."""
    s = lg.System(f"ladder of {n}")
    s.voltage_source("Vs", "n0")
    for k in range(1, n + 1):
        s.resistor(f"S{k}", f"n{k - 1}", f"n{k}")
        s.resistor(f"P{k}", f"n{k}")
    s.capacitor("C", f"n{n}")
    return s


def _blocks(monkeypatch):
    sizes = []
    solve = fastpath._solve_loop

    def spy(M, Rhs, what):
        sizes.append(M.shape[0])
        return solve(M, Rhs, what)
    monkeypatch.setattr(fastpath, "_solve_loop", spy)
    return sizes


def test_a_resistor_chain_is_one_coupled_block(monkeypatch):
    sizes = _blocks(monkeypatch)
    lg.numeric_state_space(chain(300))
    assert sizes == [300]


def test_the_sparse_block_solve_gives_the_analytic_chain():
    n = 2000  # above DENSE_BLOCK: the sparse factorisation
    assert n > fastpath.DENSE_BLOCK
    ss = lg.numeric_state_space(chain(n), outputs=["V_R1", "i_C"])
    r_total = sum(1.0 + (k % 7) / 10 for k in range(1, n + 1))
    assert ss.A[0, 0] == pytest.approx(-1 / (r_total * 2.0), rel=1e-12)
    assert ss.B[0, 0] == pytest.approx(1 / (r_total * 2.0), rel=1e-12)
    # V_R1 = R1 (Vs - V_C) / R_total, i_C = (Vs - V_C) / R_total
    assert ss.C[0] == pytest.approx([-1.1 / r_total]) and ss.D[0] == pytest.approx([1.1 / r_total])
    assert ss.C[1] == pytest.approx([-1 / r_total]) and ss.D[1] == pytest.approx([1 / r_total])


def test_sparse_and_dense_block_solves_agree_on_a_ladder(monkeypatch):
    s = ladder(40)
    s.set_values(Vs=1.0, C=1e-3, **{f"S{k}": 1.0 + k / 40 for k in range(1, 41)},
                 **{f"P{k}": 50.0 + k for k in range(1, 41)})
    sizes = _blocks(monkeypatch)
    sparse = lg.numeric_state_space(s, outputs=["V_P7", "i_S40"])
    assert max(sizes) > fastpath.DENSE_BLOCK
    monkeypatch.setattr(fastpath, "DENSE_BLOCK", 10 ** 6)
    dense = lg.numeric_state_space(s, outputs=["V_P7", "i_S40"])
    for a, b in zip((sparse.A, sparse.B, sparse.C, sparse.D), (dense.A, dense.B, dense.C, dense.D)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-15)
    # independent reference: nodal analysis of the ladder with V_C held (the capacitor a source)
    n = 40
    G = np.zeros((n, n))
    for k in range(1, n + 1):
        gs, gp = 1 / (1.0 + k / 40), 1 / (50.0 + k)
        G[k - 1, k - 1] += gs + gp
        if k > 1:
            G[k - 1, k - 2] -= gs
            G[k - 2, k - 1] -= gs
            G[k - 2, k - 2] += gs
    # node n is the capacitor's: i_C = current into node n from the ladder
    free = list(range(n - 1))
    for vs, vc in ((1.0, 0.0), (0.0, 1.0)):
        b = np.zeros(n - 1)
        b[0] += vs / (1.0 + 1 / 40)
        b[n - 2] += vc / (1.0 + n / 40)
        v = np.linalg.solve(G[np.ix_(free, free)], b)
        i_series_last = (v[n - 2] - vc) / (1.0 + n / 40)
        i_c = i_series_last - vc / (50.0 + n)
        dvc = i_c / 1e-3
        got = sparse.A[0, 0] * vc + sparse.B[0, 0] * vs
        assert got == pytest.approx(dvc, rel=1e-10)


@pytest.mark.parametrize("exact", [True, False])
def test_a_singular_long_loop_is_the_package_error_naming_its_elements(exact):
    import scipy.sparse as sps
    n = 3 * fastpath.DENSE_BLOCK  # the sparse factorisation
    M = sps.lil_matrix(np.eye(n) + np.diag(np.full(n - 1, 0.5), 1))
    if exact:
        M[n - 1, :] = 0.0  # no pivot at all
    else:
        M[n - 1, :] = M[n - 2, :].toarray() * (1 + 1e-17)  # dependent to machine precision
    with pytest.raises(ModelError, match=r"algebraic loop among R1, R2: the equations are singular"):
        fastpath._solve_loop(M.tocsc(), sps.csc_matrix(np.ones((n, 1))),
                             "algebraic loop among R1, R2")


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (2 * 1024 ** 3, 2 * 1024 ** 3))


def test_a_long_chain_derives_numerically_in_bounded_memory():
    # a dense solve of this block would need n**2 * 8 bytes (3.2 GB for 20,000;
    # 74.5 GiB for 100,000) and fail under the 2 GB address-space limit
    n = 100_000 if FULL else 20_000
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {os.path.join(ROOT, 'tests', 'numeric')!r})
        from test_numeric_loops import chain
        import lineargraph as lg
        ss = lg.numeric_state_space(chain({n}))
        print(repr(float(ss.A[0, 0])), repr(float(ss.B[0, 0])))
    """)
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=900, preexec_fn=_limit_memory, env=env, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
    a, b = map(float, r.stdout.split())
    r_total = sum(1.0 + (k % 7) / 10 for k in range(1, n + 1))
    assert a == pytest.approx(-1 / (r_total * 2.0), rel=1e-9)
    assert b == pytest.approx(1 / (r_total * 2.0), rel=1e-9)


# ---------------------------------------------------------------- symbolic path
def _point(model, seed):
    rng = random.Random(seed)
    syms = set(model.states) | set(model.inputs) | set(model.parameters)
    return {x: sp.Rational(rng.randint(1, 97), rng.randint(1, 13)) for x in syms}


@pytest.mark.parametrize("make, n", [(chain, 12), (ladder, 4)])
def test_tearing_gives_exactly_the_untorn_model(monkeypatch, make, n):
    s = make(n, values=False) if make is chain else make(n)
    monkeypatch.setattr(reduction, "TEAR_MIN", 2)  # the ladder's 8 unknowns torn too
    torn = s.state_model(outputs=["i_C", "V_" + ("R3" if make is chain else "P2")])
    monkeypatch.setattr(reduction, "TEAR_MIN", 10 ** 6)
    whole = lg.System.from_json(s.to_json()).state_model(
        outputs=["i_C", "V_" + ("R3" if make is chain else "P2")])
    for seed in range(3):
        p = _point(torn, seed)
        for a, b in zip(torn.rhs + torn.output_exprs, whole.rhs + whole.output_exprs):
            assert a.xreplace(p) == b.xreplace(p)  # exact rationals
        for k, e in whole.observed.items():
            assert torn.observed[k].xreplace(p) == e.xreplace(p)


def test_a_symbolic_chain_is_the_analytic_one_and_is_torn_at_one_unknown(monkeypatch):
    n = 150
    seen = []
    solve = reduction._solve_block

    def spy(exprs, unknowns, what, system):
        seen.append(len(unknowns))
        return solve(exprs, unknowns, what, system)
    monkeypatch.setattr(reduction, "_solve_block", spy)
    m = chain(n, values=False).state_model()
    assert seen == [1]  # one equation solved, not a 150 x 150 system
    (rhs,) = m.rhs
    Rs = sp.symbols(f"R1:{n + 1}")
    V, Vs, C = sp.symbols("V_C Vs C")
    assert sp.cancel(rhs - (Vs - V) / (C * sp.Add(*Rs))) == 0
