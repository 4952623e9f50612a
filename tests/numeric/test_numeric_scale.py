"""Scale: the fast symbolic routes give exactly what the reference routes
give, and the numeric fast path stays near-linear (a 2000-section ladder is
derived in the default run, so a regression to quadratic shows as a slow
suite; no timing is asserted)."""

import os

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
import importlib
smod = importlib.import_module("lineargraph.core.reduction")  # the module, not lg.state_model
mmod = importlib.import_module("lineargraph.core.model")  # StateModel and its views
from lineargraph.core.generators import msd_chain, rlc_ladder
from lineargraph.numeric.fastpath import numeric_state_space
from helpers import model_files
from systems import gear_two_inertias, rc

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _small_systems():
    out = {os.path.basename(p): lg.load_model(p)
           for p in model_files()}
    out["rlc4"] = rlc_ladder(4)
    out["rlc3-symbolic"] = rlc_ladder(3, values=None)
    out["msd4"] = msd_chain(4)
    out["gear"] = gear_two_inertias(rotor_damper=False, name="gear")
    s = lg.System("bridge")
    s.voltage_source("Vs", "a"); s.resistor("R1", "a", "b"); s.resistor("R2", "b", "gnd_e")
    s.resistor("R3", "a", "c"); s.resistor("R4", "c", "gnd_e"); s.resistor("R5", "b", "c")
    s.capacitor("C", "b", "c"); s.inductor("L", "a", "d"); s.resistor("R6", "d", "gnd_e")
    out["bridge"] = s
    s = rc(name="cubic")
    s.nonlinear("NL", "b", domain="electrical", through=sp.Symbol("g") * sp.Symbol("a") ** 3)
    out["cubic"] = s
    return out


def _snapshot(model):
    d = dict(rhs=[sp.srepr(e) for e in model.rhs], params=[p.name for p in model.parameters],
             observed={str(k): sp.srepr(v) for k, v in model.observed.items()},
             outs=[sp.srepr(e) for e in model.output_exprs], linear=model.is_linear)
    if model.is_linear:
        d.update({k: sp.srepr(getattr(model, k)) for k in "ABCD"})
    return d


class _EagerObserved(dict):
    def add_free_symbols(self, known, skip):
        known = set(known)
        for e in self.values():
            known |= e.free_symbols
        return known


@pytest.fixture
def reference_routes(monkeypatch):
    """The plain routes: polynomial collection, dense Jacobian by
    differentiation, sympy.cancel everywhere, observed tidied up front."""
    def build():
        monkeypatch.setattr(smod, "_collect_affine", lambda e, xs: None)
        for mod in (smod, mmod):
            monkeypatch.setattr(mod, "affine_terms", lambda e, xset: None)
            monkeypatch.setattr(mod, "cancel_coefficient", sp.cancel)
        monkeypatch.setattr(smod, "TidyOnRead",
                            lambda raw: _EagerObserved({k: mmod._tidy(e) for k, e in raw.items()}))
    return build


def test_fast_symbolic_routes_match_reference(reference_routes):
    systems = _small_systems()
    fast = {}
    for name, s in systems.items():
        m = smod.state_model(s, s.normal_tree())
        outs = [str(k) for k in list(m.observed)[:3]]
        fast[name] = (_snapshot(m), _snapshot(m.with_outputs(outs + [f"{outs[0]}*{outs[1]}"])))
    mmod._CANCELLED.clear()
    reference_routes()
    for name, s in systems.items():
        m = smod.state_model(s, s.normal_tree())
        outs = [str(k) for k in list(m.observed)[:3]]
        ref = (_snapshot(m), _snapshot(m.with_outputs(outs + [f"{outs[0]}*{outs[1]}"])))
        assert fast[name] == ref, name


def test_observed_is_a_read_only_mapping():
    m = rlc_ladder(3).state_model()
    assert len(m.observed) == len(dict(m.observed)) == 2 * 10
    assert sp.Symbol("i_R2") in m.observed and sp.Symbol("nope") not in m.observed
    with pytest.raises(KeyError):
        m.observed[sp.Symbol("nope")]
    with pytest.raises(TypeError):
        m.observed[sp.Symbol("i_R2")] = 0


def test_branch_lookup_follows_graph_edits():
    s = rlc_ladder(3)
    assert s.branch("L2")[:2] == ("a2", "n2")
    s.remove("C3"); s.capacitor("C3", "n3", "n1")
    assert s.branch("C3")[:2] == ("n3", "n1")
    with pytest.raises(lg.ElementError, match="C9"):
        s.branch("C9")


def test_duplicate_names_still_rejected_after_remove():
    s = rlc_ladder(2)
    with pytest.raises(lg.ElementError, match="R1"):
        s.resistor("R1", "n0", "x")
    s.remove("C2")
    s.capacitor("C2", "n2")
    with pytest.raises(lg.ElementError, match="C2"):
        s.capacitor("C2", "n1")


def test_symbolic_ladder_matches_known_structure():
    m = rlc_ladder(30, values=None).state_model()
    A = m.A
    assert A.shape == (60, 60)
    assert A[0, 0] == -sp.Symbol("R1") / sp.Symbol("L1")
    assert A[59, 58] == 1 / sp.Symbol("C30")


@pytest.mark.parametrize("make", [rlc_ladder, msd_chain])
def test_numeric_2000_sections(make):
    n = 2000
    ss = numeric_state_space(make(n))
    assert ss.A.shape == (2 * n, 2 * n) and ss.B.shape == (2 * n, 1)
    assert ss.A.nnz < 10 * n  # sparse: a few entries per row
    # steady state of a ladder driven by 1 V: every capacitor at 1 V
    import scipy.sparse.linalg as spla

    x = -spla.spsolve(ss.A.tocsc(), ss.B.toarray().ravel())
    if make is rlc_ladder:  # steady state under 1 V: no current, every capacitor at 1 V
        assert np.allclose(x[1::2], 1.0) and np.allclose(x[0::2], 0.0)
