"""Mutation tests: a sign flipped in the engine is caught by the cross-check.

Two mutants, each installed by a fixture with ``monkeypatch``:

* ``flipped_cutset``: the normal tree's first non-trivial fundamental
  cut-set gets one coefficient negated (a continuity equation with a
  wrong sign), as :mod:`lineargraph.core.reduction` reads it;
* ``flipped_transformer``: the transformer's law object in the law table
  (:data:`lineargraph.core.elements.KINDS`, :mod:`lineargraph.core.laws`)
  gives its through relation as ``f2 = +N f1`` instead of ``f2 = -N f1``
  (in both tree placements).  The symbolic state model and the numeric
  fast path both read that one law.

For each mutant the engine still derives models, and the cross-check
(:func:`crosscheck.compare` for the symbolic model,
:func:`crosscheck.compare_numeric` for the numeric one) must reject them;
without the mutant the same systems pass.  The transformer mutant records
every relation it flipped, and the tests fail when there is none.
"""

import dataclasses
from types import MappingProxyType

import numpy as np
import pytest

import crosscheck as cc
import lineargraph as lg
from lineargraph.core.elements import KINDS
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
    """The transformer law with ``f2 = +N f1``; yields the list of the
    causal equations it flipped."""
    law_class = type(KINDS["transformer"].law)
    original = law_class.causal
    flipped = []

    def mutant(self, branches, in_tree, p, *args, **kwargs):
        out = []
        for c in original(self, branches, in_tree, p, *args, **kwargs):
            if c.target.which == "f":  # f2 = -N f1 (port 1 in the tree) or f1 = -f2/N
                c = dataclasses.replace(c, terms=tuple((-k, v) for k, v in c.terms))
                flipped.append(c)
            out.append(c)
        return tuple(out)

    monkeypatch.setattr(law_class, "causal", mutant)
    return flipped


def numeric_check(s, rng):
    """The numeric fast path of ``s`` at random positive values, with every
    branch variable as an output, against the cross-check."""
    values = {k: float(np.exp(rng.uniform(np.log(0.3), np.log(3.0))))
              for k in sorted(s.parameter_names())}
    names = [x for x in cc.descriptor(s)[3] if not x.startswith("e[")]
    ss = lg.numeric_state_space(s, outputs=names, params=values, sparse=False)
    return cc.compare_numeric(s, ss, values, rng)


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


@pytest.mark.parametrize("build", SYSTEMS, ids=lambda f: f.__name__)
def test_unmutated_numeric_path_passes(build):
    assert numeric_check(build(), np.random.default_rng(1)) > 0


@pytest.mark.parametrize("build", [gear_chain, dc_motor], ids=lambda f: f.__name__)
def test_flipped_transformer_sign_is_caught(flipped_transformer, build):
    s = build()
    model = s.state_model()
    assert flipped_transformer, "the transformer law gave no through relation to mutate"
    assert type(model).__module__ == "lineargraph.core.model"
    with pytest.raises(cc.Mismatch):
        cc.compare(s, model, np.random.default_rng(1))


@pytest.mark.parametrize("build", [gear_chain, dc_motor], ids=lambda f: f.__name__)
def test_flipped_transformer_sign_is_caught_in_the_numeric_path(flipped_transformer, build):
    s = build()
    with pytest.raises(cc.Mismatch):
        numeric_check(s, np.random.default_rng(1))
    assert flipped_transformer, "the transformer law gave no through relation to mutate"
