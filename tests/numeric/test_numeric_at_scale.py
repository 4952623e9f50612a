"""The numeric path at scale (issue 14): the fast path agrees with the
symbolic path where that is quick, a 100,000-section ladder agrees with
its analytic state matrices (20,000 sections in the quick run, 100,000
with ``LINEARGRAPH_FULL=1``), and the per-element cost of ``System`` makes
no sympy object for a plain-symbol parameter (counted, not timed)."""

import os

import numpy as np
import pytest
import scipy.sparse as sps
import sympy as sp

import lineargraph as lg
import lineargraph.core.system as system_mod
from lineargraph.core.generators import msd_chain, rlc_ladder
from lineargraph.exceptions import ElementError, TopologyError
from lineargraph.numeric import numeric_state_space


def ladder_reference(system, n):
    """A and B of the n-section RLC ladder written down from its physics
    (states i_L1, V_C1, i_L2, V_C2 ...): L_k di_k/dt = V_C(k-1) - R_k i_k -
    V_Ck with V_C0 = Vs, C_k dV_Ck/dt = i_k - i_(k+1); built with numpy
    arrays, independently of the package's graph code."""
    v = system.values
    k = np.arange(1, n + 1)
    R = np.array([v[f"R{j}"] for j in k])
    L = np.array([v[f"L{j}"] for j in k])
    C = np.array([v[f"C{j}"] for j in k])
    i, V = 2 * (k - 1), 2 * (k - 1) + 1  # rows of i_Lk and V_Ck
    rows = [i, i, i[1:], V, V[:-1]]
    cols = [i, V, V[:-1], i, i[1:]]
    vals = [-R / L, -1 / L, 1 / L[1:], 1 / C, -1 / C[:-1]]
    A = sps.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(2 * n, 2 * n))
    B = np.zeros((2 * n, 1))
    B[0, 0] = 1 / L[0]
    return A, B


def test_ladder_of_60_sections_agrees_with_the_symbolic_path():
    s = rlc_ladder(60, seed=3)
    m = s.state_model(outputs=["V_C60", "i_R30"])
    vals = {sp.Symbol(k): sp.Float(x, 30) for k, x in s.values.items()}
    ss = numeric_state_space(s, outputs=["V_C60", "i_R30"], sparse=False)
    assert ss.states == tuple(x.name for x in m.states)
    assert ss.inputs == ("Vs",) and ss.outputs == ("V_C60", "i_R30")
    for name in "ABCD":
        ref = np.array(getattr(m, name).xreplace(vals), dtype=float)
        np.testing.assert_allclose(getattr(ss, name), ref, rtol=1e-12, atol=1e-14, err_msg=name)


def test_chain_of_40_masses_agrees_with_the_symbolic_path():
    s = msd_chain(40, seed=5)
    m = s.state_model()
    vals = {sp.Symbol(k): sp.Float(x, 30) for k, x in s.values.items()}
    ss = numeric_state_space(s, sparse=False)
    assert ss.states == tuple(x.name for x in m.states)
    np.testing.assert_allclose(ss.A, np.array(m.A.xreplace(vals), dtype=float), rtol=1e-12)
    np.testing.assert_allclose(ss.B, np.array(m.B.xreplace(vals), dtype=float), rtol=1e-12)


def test_small_ladder_reference_is_the_symbolic_one():
    """The analytic reference itself, checked where the symbolic path is quick."""
    s = rlc_ladder(7, seed=1)
    A, B = ladder_reference(s, 7)
    m = s.state_model()
    vals = {sp.Symbol(k): x for k, x in s.values.items()}
    np.testing.assert_allclose(A.toarray(), np.array(m.A.xreplace(vals), dtype=float), rtol=1e-14)
    np.testing.assert_allclose(B, np.array(m.B.xreplace(vals), dtype=float), rtol=1e-14)


#: Sections of the large ladder: 20,000 in the quick run, 100,000 with LINEARGRAPH_FULL=1
#: (about 20 s and 1.7 GB on this machine; documented in the README's test paragraph).
LARGE = 100_000 if os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0") else 20_000


def test_large_ladder_matches_its_analytic_matrices():
    n = LARGE
    s = rlc_ladder(n, seed=11)
    ss = numeric_state_space(s, outputs=[f"V_C{n}"])
    assert ss.states[:4] == ("i_L1", "V_C1", "i_L2", "V_C2")
    assert ss.states[-1] == f"V_C{n}" and len(ss.states) == 2 * n
    A, B = ladder_reference(s, n)
    assert sps.issparse(ss.A) and ss.A.nnz == A.nnz  # no spurious entries
    diff = abs(ss.A - A)
    assert diff.max() <= 1e-12 * abs(A).max()
    np.testing.assert_allclose(ss.B.toarray(), B, rtol=1e-14)
    C = ss.C.toarray()
    assert C.shape == (1, 2 * n) and C[0, -1] == 1.0 and np.count_nonzero(C) == 1


def test_plain_symbol_parameters_make_no_sympy_object_on_add(monkeypatch):
    """System.add's name index reads a plain-symbol parameter without
    parsing it (the per-element cost at scale): count the parses."""
    calls = []
    real = system_mod._parsed

    def counting(text):
        calls.append(text)
        return real(text)

    monkeypatch.setattr(system_mod, "_parsed", counting)
    s = lg.System()
    s.voltage_source("Vs", "n0", value=1.0)  # a source's value string is parsed
    calls.clear()
    for k in range(1, 51):
        s.resistor(f"R{k}", f"n{k - 1}", f"n{k}", 1.0)
    assert calls == []
    s.resistor("Rx", "n50", "gnd_e", symbol="Rx")
    s.set_values(Vs="V0*sin(w*t)")  # an expression is still parsed and its symbols claimed
    assert any("sin" in c for c in calls)
    assert {"V0", "w", "Rx"} <= s.parameter_names()
    with pytest.raises(ElementError, match=r"V_R7.*'R7'"):
        s.capacitor("C9", "n3", symbol="V_R7")  # one claim, held by R7: still checked


def test_name_clash_checks_still_hold_with_the_fast_path():
    s = lg.System()
    s.resistor("R1", "a", "b")
    with pytest.raises(ElementError, match=r"duplicate element name 'R1'"):
        s.inductor("R1", "b", "c")
    s2 = lg.System()
    s2.resistor("V_R2", "a", "b")
    with pytest.raises(ElementError, match=r"V_R2.*'R2'|'R2'.*V_R2"):
        s2.resistor("R2", "b", "c")


def test_parameter_names_follow_changes():
    s = rlc_ladder(3)
    assert "R2" in s.parameter_names()
    s.set_values(Vs="Ra*sin(Rb*t)")
    names = s.parameter_names()
    assert {"Ra", "Rb"} <= names
    names.add("junk")  # the caller's copy: the cached set is not changed
    assert "junk" not in s.parameter_names()
    s.remove("C3")
    assert "C3" not in s.parameter_names()


def test_validation_in_one_pass_still_names_the_dangling_node():
    s = rlc_ladder(5)
    s.resistor("Rdangle", "n5", "nowhere", 1.0)
    with pytest.raises(TopologyError, match=r"node 'nowhere' is touched only by branch 'Rdangle'"):
        numeric_state_space(s)
    with pytest.raises(TopologyError, match=r"has no elements"):
        lg.System("empty").validate()
