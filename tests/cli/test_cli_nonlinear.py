"""`lineargraph equations` / `simulate` / `check` on a model file with
nonlinear storage, a tracked angle and a modulated transformer
(tests/data/pendulum.py)."""

import csv
import json
import math
import os

import numpy as np
from helpers import ROOT
from scipy.special import ellipk

from lineargraph.cli import main

MODEL = os.path.join(ROOT, "tests", "data", "pendulum.py")


def test_equations_of_the_pendulum_and_the_duffing_oscillator(capsys):
    assert main(["equations", MODEL]) == 0
    out = capsys.readouterr().out
    assert "dOmega_J/dt = Fg*L*sin(theta)/J" in out and "dtheta/dt = Omega_J" in out
    assert main(["equations", MODEL, "--parameter-set", "duffing", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["states"] == ["U_m", "x_k"] and d["A"] is None
    assert d["rhs"]["U_m"] == "(F - U_m*c - k1*x_k - k3*x_k**3)/m"
    # the state is the spring's displacement, in derivative form in the elemental equations
    assert {"lhs": "x_k", "derivative": True, "rhs": "U_k", "source": "k"} in \
        d["equations"]["elemental"]


def test_simulate_a_large_swing_returns_after_the_elliptic_period(tmp_path, capsys):
    theta0, L, g = 2.0, 0.9, 9.81
    T = 4 * math.sqrt(L / g) * ellipk(math.sin(theta0 / 2) ** 2)
    out = tmp_path / "p.csv"
    assert main(["simulate", MODEL, "--x0", f"theta={theta0}", "--t-end", f"{T}",
                 "--n-points", "5", "--csv", str(out)]) == 0
    text = capsys.readouterr().out
    assert "theta(t_end) = " in text and text.split("theta(t_end) = ")[1].split()[1] == "rad"
    with open(out) as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t [s]", "Omega_J [rad/s]", "theta [rad]"]
    data = np.array(rows[1:], dtype=float)
    # default tolerances (rtol 1e-6): back at theta0 after one period
    assert abs(data[-1, 2] - theta0) < 1e-3 and abs(data[2, 2] + theta0) < 1e-3


def test_check_finds_the_units_consistent(capsys):
    assert main(["check", MODEL]) == 0
    assert "no unit or dimension problems" in capsys.readouterr().out
    assert main(["check", MODEL, "--parameter-set", "duffing"]) == 0
    capsys.readouterr()
