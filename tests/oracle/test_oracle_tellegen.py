"""Tellegen's theorem: the sum over all branches of across times through is
identically zero for every derived model (checked symbolically)."""

import pytest
import sympy as sp

import lineargraph as lg
from systems import chapter3, chapter4
from test_core_textbook import gear_pair


def systems():
    out = {"ch3": chapter3(), "ch3_m_in_tree": (chapter3(), ["m"]), "ch4": chapter4(),
           "gear": gear_pair()}
    s = lg.System()
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b"); s.capacitor("C1", "b")
    s.capacitor("C2", "b"); s.inductor("L", "b", "c"); s.resistor("R2", "c")
    out["cap_loop"] = s
    s = lg.System()
    s.pressure_source("Ps", "p1"); s.fluid_resistance("Rf", "p1", "p2")
    s.piston("pst", ("v", "gnd_t"), ("p2", "gnd_f"), "A"); s.mass("m", "v"); s.spring("k", "v")
    s.damper("b", "v")
    out["piston"] = s
    s = lg.System()
    s.current_source("Is", "a"); s.resistor("R", "a")
    s.gyrator("gy", ("a", "gnd_e"), ("w", "gnd_r"), "G"); s.inertia("J", "w")
    s.torsional_spring("K", "w"); s.heat_source("qh", "h"); s.thermal_capacitance("Ct", "h")
    s.thermal_resistance("Rt", "h")
    out["gyrator_thermal"] = s
    return out


@pytest.mark.parametrize("name", list(systems()))
def test_sum_of_branch_powers_is_zero(name):
    s = systems()[name]
    keep = None
    if isinstance(s, tuple):
        s, keep = s
    model = s.state_model(keep_in_tree=keep)
    v = model.variables
    total = sp.Add(*[model.observed[v.across[b]] * model.observed[v.through[b]] for b in v.across])
    assert sp.simplify(total) == 0
