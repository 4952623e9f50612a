"""The thesis' systems: chapter 3 (motor, gear, rack) and chapter 4 (complete robot)."""

import json
import subprocess
import sys

import pytest
import sympy as sp

import lineargraph as lg
from helpers import S, charpoly, model_path, same, transfer_function
from systems import chapter3, chapter4

R, L, Kt, n, rho, J1, J2, B1, B2, m, B, Vs = S("R L Kt n rho J1 J2 B1 B2 m B Vs")
i_L, U_m = S("i_L U_m")

# thesis eqs. 3.83 and 3.84
EQ_383 = (Vs - i_L * R - n * Kt * U_m / rho) / L
DEN = rho**2 * m + n**2 * J1 + J2
EQ_384 = -U_m * (n**2 * B1 + B2 + rho**2 * B) / DEN + i_L * n * Kt * rho / DEN


def test_chapter3_order_2_from_elements_only():
    model = chapter3().state_model()
    assert model.order == 2
    assert model.inputs == (Vs,)
    # two of the three mechanical storage elements are dependent storage
    assert len(model.tree.dependent) == 2


def test_chapter3_with_mass_in_tree_equals_thesis_383_384():
    model = chapter3().state_model(keep_in_tree=["m"])
    assert model.states == (i_L, U_m)
    assert sp.simplify(model.rhs[0] - EQ_383) == 0
    assert sp.simplify(model.rhs[1] - EQ_384) == 0
    # thesis eq. 3.88 / 3.93
    assert same(model.A[1, 0], n * Kt * rho / DEN)
    assert model.B == sp.Matrix([[1 / L], [0]])


def test_chapter3_default_tree_is_equivalent():
    s = chapter3()
    # the model file asks for the thesis' tree (keep_in_tree=["m"]); an empty
    # request gives the package's default tree, with the pinion speed as state
    assert s.keep_in_tree == ["m"]
    default = s.state_model(outputs=["U_m"], keep_in_tree=[])
    thesis = s.state_model(outputs=["U_m"], keep_in_tree=["m"])
    assert s.state_model().states == thesis.states == (i_L, U_m)
    assert [str(x) for x in default.states] == ["i_L", "Omega_J2"]
    assert default.states != thesis.states
    assert (charpoly(default) - charpoly(thesis)).is_zero
    G1, G2 = transfer_function(default), transfer_function(thesis)
    assert sp.simplify(G1[0, 0] - G2[0, 0]) == 0
    # the thesis' U_m output is the state itself
    assert thesis.C == sp.Matrix([[0, 1]])


def test_chapter3_counts_match_thesis():
    c = chapter3().variables().counts
    assert (c.B, c.N, c.S, c.N_d, c.order) == (15, 9, 1, 3, 2)
    assert (c.n_elemental, c.n_continuity, c.n_compatibility) == (14, 5, 9)  # eqs 3.12, 3.28, 3.35


def test_chapter4_order_4_states_and_counts():
    s = chapter4()
    model = s.state_model()
    assert [str(x) for x in model.states] == ["i_L", "U_m_ac", "F_K", "U_m_ge"]
    c = model.variables.counts
    assert (c.B, c.N, c.S, c.S_A, c.S_T, c.N_d, c.order) == (22, 13, 3, 2, 1, 4, 4)
    assert (c.n_elemental, c.n_continuity, c.n_compatibility) == (19, 7, 12)


def test_chapter4_equations_and_thesis_errors():
    model = chapter4().state_model()
    i_L, U_ac, F_K, U_ge = model.states
    m_ac, K, m_ge, B3, A, Rf, Ps, Fc = S("m_ac K m_ge B3 A Rf Ps Fc")
    den = rho**2 * m_ac + n**2 * J1 + J2
    # eq. 4.87 is right
    assert same(model.rhs[0], (Vs - R * i_L - Kt * n * U_ac / rho) / L)
    # eq. 4.88 is right (reflected inertia and the spring force scaled by rho^2)
    assert same(model.rhs[1], (rho * n * Kt * i_L - U_ac * (B1 * n**2 + B2) - F_K * rho**2) / den)
    # eq. 4.90 is right
    assert same(model.rhs[2], K * (U_ac - U_ge))
    # eq. 4.89 is wrong: the piston's damping is Rf*A^2, not 1 (Q = A*U, not U/A)
    good = (F_K - U_ge * (B3 + Rf * A**2) - Fc + Ps * A) / m_ge
    thesis_489 = (F_K - U_ge * (B3 + 1) - Fc + Ps * A) / m_ge
    assert same(model.rhs[3], good)
    assert not same(model.rhs[3], thesis_489)
    # eq. 4.95 row 3 is wrong: a32 is -rho^2/den, not -1/rho^2
    assert same(model.A[1, 2], -rho**2 / den)


@pytest.mark.parametrize("name", ["thesis", "corrected"])
def test_parameter_sets(name):
    s = lg.load_model(model_path("dc_motor_rack_pinion.py"), parameter_set=name)
    model = s.state_model()
    assert all(p.name in model.values for p in model.parameters)


def test_corrected_sets_differ_where_noted():
    sys.path.insert(0, model_path(""))
    import importlib

    ch3 = importlib.import_module("dc_motor_rack_pinion")
    ch4 = importlib.import_module("eversion_robot")
    assert ch3.CORRECTED["B1"] == pytest.approx(ch3.THESIS["B1"] * 3600)
    assert ch4.CORRECTED["J1"] == pytest.approx(ch4.THESIS["J1"] / 1000)
    assert ch4.CORRECTED["J2"] == pytest.approx(ch4.THESIS["J2"] / 1000)


def test_json_round_trip_of_models(tmp_path):
    for s in (chapter3(), chapter4()):
        path = tmp_path / "m.json"
        s.save(path)
        s2 = lg.load(path)
        assert s2.values == s.values
        assert s2.keep_in_tree == s.keep_in_tree
        a, b = s.state_model(), s2.state_model()
        assert a.states == b.states and a.rhs == b.rhs


def test_cli_equations_json():
    out = subprocess.run([sys.executable, "-m", "lineargraph.cli", "equations",
                          model_path("eversion_robot.py"), "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    for key in ("states", "inputs", "parameters", "rhs", "A", "B", "order", "tree", "links"):
        assert key in d
    assert d["order"] == 4 and d["states"] == ["i_L", "U_m_ac", "F_K", "U_m_ge"]
    assert d["parameters"]["Kt"] == 1.5
    # rhs strings parse back to the model's expressions
    model = chapter4().state_model()
    for x, f in zip(model.states, model.rhs):
        assert sp.simplify(sp.sympify(d["rhs"][str(x)]) - f) == 0
    assert len(d["A"]) == 4 and len(d["B"][0]) == 3


@pytest.mark.parametrize("fmt", ["text", "latex"])
def test_cli_equations_formats(fmt):
    out = subprocess.run([sys.executable, "-m", "lineargraph.cli", "equations",
                          model_path("dc_motor_rack_pinion.py"), "--format", fmt],
                         capture_output=True, text=True, check=True).stdout
    assert ("di_L/dt" in out) if fmt == "text" else ("\\frac{d i_{L}}{dt}" in out)


def test_cli_error_is_one_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = subprocess.run([sys.executable, "-m", "lineargraph.cli", "equations", str(bad)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.startswith("error: saved system: not valid JSON")
    assert "Traceback" not in r.stderr
