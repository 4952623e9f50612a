"""Issue 14: the friction modes read only the observed variables they need,
and are the same models as when every observed expression is read."""

import sympy as sp
import pytest

import lineargraph as lg
from lineargraph.core import model as mmod
from lineargraph.core.classification import derivative_symbol
from lineargraph.sim.friction import HybridModel


def _block_systems():
    s = lg.System("two blocks")
    s.force_source("F", "v", value=1.0); s.mass("m", "v", value=1.0); s.spring("k", "v", value=3.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.2, vs=0.1)
    s.mass("m2", "w", value=2.0); s.damper("b2", "v", "w", value=0.5)
    lg.friction.attach(s, "G", "w", Fc=1.0, Fs=1.2)
    r = lg.System("rotor")
    r.torque_source("T", "w", value=1.0); r.inertia("J", "w", value=0.1)
    lg.friction.attach(r, "Tf", "w", Fc=0.3, Bv=0.05)
    return {"blocks": s, "rotor": r, "robot": lg.load_model("eversion_robot")}


def _base(s, stuck):
    if not stuck:
        return s.state_model()
    return s.cached(("stuck", tuple(s.keep_in_tree), tuple(s.keep_in_links), frozenset(stuck)),
                    lambda: None)


def _eager_parameters(mode_model, base):
    """The base model's parameters and every free symbol of the mode's rhs
    and of all its observed expressions (read eagerly), less states,
    inputs, t and derivatives."""
    p = set(base.parameters)
    for e in tuple(mode_model.rhs) + tuple(mode_model.observed[k] for k in mode_model.observed):
        p |= e.free_symbols
    p -= set(mode_model.states) | set(mode_model.inputs) | {lg.t}
    return {x for x in p if not x.name.endswith("/dt")}


@pytest.mark.parametrize("name", ["blocks", "rotor", "robot"])
def test_mode_parameters_are_those_of_every_observed_expression(name):
    s = _block_systems()[name]
    h = HybridModel(s)
    names = sorted(h.hybrid)
    for stuck in [(), (names[0],), tuple(names)]:
        m = h.mode(frozenset(stuck)).model
        assert set(m.parameters) == _eager_parameters(m, _base(s, stuck)), (name, stuck)


def test_mode_reads_few_observed_expressions(monkeypatch):
    """The slip mode of the robot simplifies only the variables it needs,
    not all 46 branch variables of the base model."""
    calls = []
    real = mmod._tidy
    monkeypatch.setattr(mmod, "_tidy", lambda e: calls.append(e) or real(e))
    s = lg.load_model("eversion_robot")
    n_obs = len(s.state_model().observed)
    calls.clear()
    HybridModel(s).mode(frozenset())
    assert n_obs > 40 and len(calls) <= 5


def test_mode_observed_values_are_the_substituted_base_values():
    s = _block_systems()["blocks"]
    h = HybridModel(s)
    mode = h.mode(frozenset({"Ffr"}))
    base_obs = _base(s, ("Ffr",)).observed
    obs = mode.model.observed
    assert set(obs) == set(base_obs) and len(obs) == len(base_obs)
    # the stuck element's velocity is exactly 0, its force the constraint force
    assert obs[sp.Symbol("U_Ffr")] == 0
    assert mode.force["Ffr"] == obs[sp.Symbol("F_Ffr")]
    # G slides: its force is its law of its sliding velocity, d*Fc with d = G_dir
    G, d = sp.Symbol("G"), sp.Symbol("G_dir")
    assert obs[sp.Symbol("F_G")] == G * d
    assert mode.velocity["G"] == base_obs[sp.Symbol("U_G")]
    F = sp.Symbol("Ffr")  # stuck: its input (the Coulomb level) and its derivative are 0
    sub = {G: G * d, F: 0, derivative_symbol(F): 0}
    for k in base_obs:
        assert obs[k] == base_obs[k].xreplace(sub)
