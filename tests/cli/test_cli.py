"""The `lineargraph simulate` command."""

import csv
import json
import shlex
import subprocess
import sys

import numpy as np

from lineargraph.cli import main
from helpers import model_path


def test_csv_header_matches_equations_json_and_plot(tmp_path, capsys):
    model = model_path("eversion_robot.py")
    assert main(["equations", model, "--format", "json"]) == 0
    states = json.loads(capsys.readouterr().out)["states"]
    out_csv, out_png = tmp_path / "r.csv", tmp_path / "r.png"
    assert main(["simulate", model, "--t-end", "0.5", "--csv", str(out_csv),
                 "--plot", str(out_png)]) == 0
    text = capsys.readouterr().out
    assert "events" in text and "wrote" in text
    with open(out_csv) as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t"] + states
    data = np.array(rows[1:], dtype=float)
    assert data[0, 0] == 0.0 and data[-1, 0] == 0.5
    # every stick and slip shows: rows where the growing element is exactly at rest and moving
    u_ge = data[:, 1 + states.index("U_m_ge")]
    assert (u_ge == 0).any() and (u_ge > 0).any()
    assert out_png.stat().st_size > 1000


def test_param_override_and_errors(tmp_path, capsys):
    model = model_path("dc_motor_rack_pinion.py")
    assert main(["simulate", model, "--t-end", "0.2", "--param", "Vs=6",
                 "--parameter-set", "corrected"]) == 0
    capsys.readouterr()
    assert main(["simulate", model, "--param", "Rx=1"]) == 2
    assert "unknown parameter 'Rx'" in capsys.readouterr().err
    assert main(["simulate", model, "--param", "R=abc"]) == 2
    assert "not a number" in capsys.readouterr().err
    assert main(["simulate", model, "--t-end", "-1"]) == 2
    assert "t_end" in capsys.readouterr().err


def test_piping_into_head_ends_quietly():
    """``lineargraph equations MODEL | head -3``: no BrokenPipeError traceback."""
    cmd = (f"{shlex.quote(sys.executable)} -m lineargraph.cli equations "
           f"{shlex.quote(model_path('eversion_robot.py'))} | head -3")
    r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=120)
    assert r.stdout.splitlines()[0].startswith("Elemental equations")
    assert len(r.stdout.splitlines()) == 3
    assert "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr, r.stderr
