"""Mutation tests: a sign flipped in the engine is caught by the cross-check.

Two mutants, each installed by a fixture with ``monkeypatch``:

* ``flipped_cutset``: the normal tree's first non-trivial fundamental
  cut-set gets one coefficient negated (a continuity equation with a
  wrong sign), as :mod:`lineargraph.core.reduction` reads it;
* ``flipped_transformer``: the engine's source is recompiled with the
  transformer's through relation ``f2 = -N f1`` turned into ``f2 = +N f1``
  (one character of :mod:`lineargraph.core.reduction`).

For each mutant the engine still derives models, and
:func:`crosscheck.compare` must reject them; without the mutant the same
systems pass.
"""

import dataclasses
import inspect
import sys
import types
from types import MappingProxyType

import numpy as np
import pytest

import crosscheck as cc
import lineargraph as lg
from lineargraph.core.system import System


def rlc():
    s = lg.System("RLC ladder")
    s.voltage_source("Vs", "a"); s.resistor("R1", "a", "b"); s.inductor("L1", "b", "c")
    s.capacitor("C1", "c"); s.resistor("R2", "c", "d"); s.inductor("L2", "d", "e")
    s.capacitor("C2", "e")
    return s


def gear_chain():
    s = lg.System("mass-spring-damper chain with a gear")
    s.torque_source("Ts", "w1"); s.inertia("J1", "w1"); s.rot_damper("B1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    s.inertia("J2", "w2")
    s.transformer("rack", ("v1", "gnd_t"), ("w2", "gnd_r"), "rho")
    s.mass("m1", "v1"); s.spring("k1", "v1", "v2"); s.mass("m2", "v2"); s.damper("b2", "v2")
    return s


def piston():
    s = lg.System("fluid-mechanical piston")
    s.pressure_source("Ps", "p1"); s.fluid_resistance("Rf", "p1", "p2")
    s.fluid_capacitance("Cf", "p2")
    s.piston("pst", ("v", "gnd_t"), ("p2", "gnd_f"), "A")
    s.mass("m", "v"); s.spring("k", "v"); s.damper("b", "v")
    return s


def dc_motor():
    s = lg.System("DC motor and gear (thesis ch. 3)")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b"); s.inductor("L", "b", "c")
    s.transformer("motor", ("c", "gnd_e"), ("w1", "gnd_r"), "Kt")
    s.inertia("J1", "w1"); s.rot_damper("B1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    s.inertia("J2", "w2"); s.rot_damper("B2", "w2")
    return s


SYSTEMS = [rlc, gear_chain, piston, dc_motor]


@pytest.fixture
def flipped_cutset(monkeypatch):
    original = System.normal_tree

    def mutant(self, *args, **kwargs):
        tree = original(self, *args, **kwargs)
        cut = dict(tree.cutsets)
        for b in tree.tree:
            if len(cut.get(b, ())) >= 1 and tree.etypes[b].name != "ACROSS_SOURCE":
                (l0, c0), *rest = cut[b]
                cut[b] = ((l0, -c0), *rest)
                break
        return dataclasses.replace(tree, cutsets=MappingProxyType(cut))

    monkeypatch.setattr(System, "normal_tree", mutant)
    return mutant


@pytest.fixture
def flipped_transformer(monkeypatch):
    sm_module = sys.modules["lineargraph.core.reduction"]  # lg.state_model is the function
    src = inspect.getsource(sm_module)
    old = 'eqs[f[b2]] = ("x", -p * F_expr[b1], name)'
    assert src.count(old) == 1, ("core/reduction.py changed: the transformer relation to mutate "
                                 "is not found exactly once; update this mutation")
    mutated = types.ModuleType("lineargraph.core.reduction")
    mutated.__package__ = "lineargraph.core"
    mutated.__file__ = sm_module.__file__
    exec(compile(src.replace(old, 'eqs[f[b2]] = ("x", +p * F_expr[b1], name)'),
                 sm_module.__file__, "exec"), mutated.__dict__)
    monkeypatch.setitem(sys.modules, "lineargraph.core.reduction", mutated)
    monkeypatch.setattr(lg, "state_model", mutated.state_model, raising=False)
    return mutated


@pytest.mark.parametrize("build", SYSTEMS, ids=lambda f: f.__name__)
def test_unmutated_engine_passes(build):
    s = build()
    assert cc.compare(s, s.state_model(), np.random.default_rng(1)) > 0


@pytest.mark.parametrize("build", SYSTEMS, ids=lambda f: f.__name__)
def test_flipped_cutset_sign_is_caught(flipped_cutset, build):
    s = build()
    model = s.state_model()
    with pytest.raises(cc.Mismatch):
        cc.compare(s, model, np.random.default_rng(1))


@pytest.mark.parametrize("build", [gear_chain, dc_motor], ids=lambda f: f.__name__)
def test_flipped_transformer_sign_is_caught(flipped_transformer, build):
    s = build()
    model = s.state_model()
    assert type(model).__module__ == "lineargraph.core.reduction"
    with pytest.raises(cc.Mismatch):
        cc.compare(s, model, np.random.default_rng(1))
