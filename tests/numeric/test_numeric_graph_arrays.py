"""The array path of the numeric fast path (lineargraph.numeric.graph_arrays)
against the reference dict path (core.tree.normal_tree, core.formulation's
causal equations, substituted per branch): on random networks of every
domain with two-ports and dependent storage, the same normal tree, the same
states, inputs and dependent storage in the same order, and the same rows
of the state equations, energy variables and outputs (allclose 1e-12)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lineargraph as lg
from lineargraph.core.generators import msd_chain, rlc_ladder
from lineargraph.numeric import fastpath as fp
from lineargraph.numeric.graph_arrays import (BranchArrays, loop_matrix, normal_tree_mask,
                                              state_rows, tree_and_laws)

import systems
from oracle.test_oracle_properties import COMMON, valid_network


def _values(s, seed):
    rng = np.random.default_rng(seed)
    return {k: float(np.exp(rng.uniform(np.log(0.3), np.log(3.0))))
            for k in sorted(s.parameter_names())}


def _outputs(s):
    """Every branch variable and every input as an output."""
    out = []
    for b in s.branches:
        d = s.branch(b)[2]
        dom = lg.core.domains.DOMAINS[d["domain"]]
        out += [dom.across_name(b), dom.through_name(b)]
    return out + sorted(s.input_names())


def compare(s, seed=0):
    """Both paths on ``s``; returns whether the array path took it (and then
    asserts it agrees with the dict path), or raises AssertionError."""
    s.validate()
    vals = _values(s, seed)
    ba = BranchArrays(s)
    mask = normal_tree_mask(ba)
    tree = s.normal_tree()
    if mask is not None:
        assert tuple(k for k, x in zip(ba.keys, mask) if x) == tree.tree
        assert tuple(k for k, x in zip(ba.keys, mask) if not x) == tree.links
        L = loop_matrix(ba, mask)
        for l in tree.links:
            row = L[ba.keys.index(l)]
            assert {ba.keys[j]: c for j, c in zip(row.indices, row.data)} == dict(tree.loops[l])
    outs = tuple(_outputs(s))
    arr = fp._array_rows(s, vals, outs)
    if arr is None:
        return False
    ref = fp._dict_rows(s, vals, None, None, outs)
    assert arr[0] == list(tree.states) == list(ref[0])  # states, in order
    assert list(arr[1]) == list(ref[1])  # inputs
    assert list(arr[2]) == list(ref[2])  # dependent storage
    assert {b: arr[3][b] for b in arr[2]} == {b: ref[3][b] for b in ref[2]}
    assert arr[7] == ref[7]  # the states' names
    for a, r in zip(arr[4:7], ref[4:7]):
        assert a.shape == r.shape
        np.testing.assert_allclose(a.toarray(), r.toarray(), rtol=1e-12, atol=1e-12)
    # and the whole fast path, as users call it, on the reference's tree requests path
    ss = lg.numeric_state_space(s, outputs=outs, params=vals, sparse=False)
    ref_ss = lg.numeric_state_space(s, outputs=outs, params=vals, sparse=False,
                                    keep_in_tree=list(tree.tree))  # a request: the dict path
    assert ss.states == ref_ss.states and ss.inputs == ref_ss.inputs
    for a, r in zip((ss.A, ss.B, ss.C, ss.D), (ref_ss.A, ref_ss.B, ref_ss.C, ref_ss.D)):
        np.testing.assert_allclose(a, r, rtol=1e-12, atol=1e-12)
    return True


TAKEN = {"array": 0, "dict": 0, "dependent": 0, "two_port": 0}


@settings(max_examples=80, **COMMON)
@given(valid_network())
def test_random_networks_array_path_equals_dict_path(b):
    s = b.s
    try:
        s.state_model()
    except lg.exceptions.ModelError:
        return  # singular or improper: the paths' refusals are tested elsewhere
    took = compare(s)
    TAKEN["array" if took else "dict"] += 1
    if took and s.normal_tree().dependent:
        TAKEN["dependent"] += 1
    if took and any(e.etype.is_two_port for e in s.elements.values()):
        TAKEN["two_port"] += 1


def test_random_networks_mostly_take_the_array_path():
    """The property test above compared the paths on networks the array path
    takes, among them networks with dependent storage and with two-ports
    (not only fallbacks)."""
    if TAKEN["array"] + TAKEN["dict"] == 0:
        test_random_networks_array_path_equals_dict_path()
    assert TAKEN["array"] >= 30, TAKEN
    assert TAKEN["dependent"] >= 10, TAKEN
    assert TAKEN["two_port"] >= 10, TAKEN


@pytest.mark.parametrize("build", [
    systems.gear_two_inertias, systems.piston_system, systems.capacitor_loop,
    systems.inductor_cutset, systems.thermal, systems.tank, systems.two_masses,
    systems.shaft, systems.rlc_parallel, lambda: rlc_ladder(30), lambda: msd_chain(30)],
    ids=["gear", "piston", "capacitor_loop", "inductor_cutset", "thermal", "tank",
         "two_masses", "shaft", "rlc_parallel", "rlc30", "msd30"])
def test_named_systems_take_the_array_path_and_agree(build):
    assert compare(build()) is True


@pytest.mark.parametrize("seed", range(12))
def test_parallel_storage_every_domain(seed):
    """Random ladders in each domain with capacitors in parallel (A-type
    dependent storage) and springs/inductors in series (T-type): the array
    path takes them and agrees, dependent storage included."""
    rng = np.random.default_rng(seed)
    kinds = [("capacitor", "inductor", "resistor", "voltage_source", "gnd_e"),
             ("mass", "spring", "damper", "velocity_source", "gnd_t"),
             ("inertia", "torsional_spring", "rot_damper", "angular_velocity_source", "gnd_r"),
             ("fluid_capacitance", "fluid_inertance", "fluid_resistance", "pressure_source",
              "gnd_f")]
    A, T, D, src, gnd = kinds[seed % 4]
    s = lg.System()
    getattr(s, src)("Src", "n0")
    getattr(s, D)("Rs", "n0", "n1")
    prev = "n1"
    for k in range(int(rng.integers(2, 6))):
        node = f"n{k + 2}"
        getattr(s, A)(f"A{k}", prev)
        if k == 0 or rng.random() < 0.5:
            getattr(s, A)(f"Ap{k}", prev)  # parallel storage: dependent
        getattr(s, T)(f"T{k}", prev, node)
        getattr(s, D)(f"D{k}", node, gnd)
        prev = node
    getattr(s, A)("Aend", prev)
    assert "Ap0" in s.normal_tree().dependent  # the later-declared of a parallel pair
    assert compare(s, seed) is True


def test_array_tree_same_as_reference_with_transformers_and_gyrators():
    """Two-ports: the array Kruskal tries the same port choices in the same
    order and keeps the same best tree (ties to the earlier choice)."""
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R1", "a", "b")
    s.transformer("T1", ("b", "gnd_e"), ("w", "gnd_r"), "N1")
    s.inertia("J1", "w")
    s.gyrator("G1", ("w", "gnd_r"), ("c", "gnd_e"), "K")
    s.capacitor("C1", "c")
    s.inductor("L1", "c", "d")
    s.resistor("R2", "d", "gnd_e")
    s.transformer("T2", ("d", "gnd_e"), ("v", "gnd_t"), "N2")
    s.mass("m", "v")
    assert compare(s) is True


def test_fallbacks_are_the_reference_path():
    """Tree requests, algebraic loops and missing values go to the dict path
    (the same results and the same errors)."""
    s = lg.System()
    s.voltage_source("Vs", "a")
    s.resistor("R1", "a", "b", 1.0)
    s.resistor("R2", "b", "gnd_e", 2.0)
    s.resistor("R3", "b", "c", 3.0)
    s.capacitor("C", "c", value=1.0)
    s.resistor("R4", "c", "gnd_e", 4.0)
    vals = dict(s.values)
    assert tree_and_laws(s, BranchArrays(s), vals) is not None  # tree and laws in arrays,
    assert fp._array_rows(s, vals, ()) is None  # but R1, R2, R3 form an algebraic loop
    ss = lg.numeric_state_space(s)
    # by hand: C dV/dt = (V_b - V)/R3 - V/R4, V_b the divider of R1, R2 and R3
    g = 1 / 1.0 + 1 / 2.0 + 1 / 3.0
    a = (1 / 3.0 * (1 / 3.0) / g - 1 / 3.0 - 1 / 4.0) / 1.0
    b_ = (1 / 3.0) * (1 / 1.0) / g / 1.0
    np.testing.assert_allclose(ss.A, [[a]], rtol=1e-12)
    np.testing.assert_allclose(ss.B, [[b_]], rtol=1e-12)
    assert fp._array_rows(s, vals, ()) is None
    with pytest.raises(lg.exceptions.ParameterError, match="R9"):
        t = lg.System()
        t.voltage_source("Vs", "a")
        t.resistor("R9", "a", "b")
        t.capacitor("C", "b", value=1.0)
        lg.numeric_state_space(t)
