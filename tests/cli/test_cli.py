"""The `lineargraph simulate` command."""

import csv
import json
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
    # the header names the columns as the equations do, each with its unit
    assert [h.split(" [")[0] for h in rows[0]] == ["t"] + states
    assert rows[0][0] == "t [s]" and rows[0][1 + states.index("U_m_ge")] == "U_m_ge [m/s]"
    assert rows[0][1 + states.index("i_L")] == "i_L [A]"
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
    """``lineargraph equations MODEL | head``: no BrokenPipeError traceback.

    The reader is gone before anything is written (stdout is a pipe whose
    read end is closed), so the write fails every time, not only when the
    output outgrows the pipe's buffer."""
    code = ("import os, sys\n"
            "r, w = os.pipe(); os.close(r); os.dup2(w, 1)\n"
            "from lineargraph.cli import main\n"
            f"sys.exit(main(['equations', {model_path('eversion_robot.py')!r}]))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr, r.stderr


def test_models_lists_the_builtin_models_and_version_prints_the_version(capsys):
    import lineargraph as lg
    import pytest

    assert main(["models"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split()[0] for ln in lines] == list(lg.builtin_models())
    assert any(ln.startswith("eversion_robot ") and "chapter 4" in ln for ln in lines)
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"lineargraph {lg.__version__}"


def test_a_builtin_model_by_name_through_every_subcommand(tmp_path, capsys):
    assert main(["equations", "dc_motor_rack_pinion", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["order"] == 2
    assert main(["simulate", "rlc_series", "--t-end", "0.05", "--csv",
                 str(tmp_path / "rlc.csv")]) == 0
    with open(tmp_path / "rlc.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["t [s]", "i_L [A]", "V_C [V]"]
    assert main(["check", "two_tanks"]) == 0
    capsys.readouterr()
    assert main(["equations", "no_such_builtin"]) == 2
    assert "built-in models: dc_motor_rack_pinion" in capsys.readouterr().err


def test_param_takes_a_value_with_a_unit_like_set_values(tmp_path, capsys):
    # R = 100 mohm in the series RLC: the CSV equals the run with R = 0.1 given in ohm
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["simulate", "rlc_series", "--t-end", "0.02", "--param", "R=100 mohm",
                 "--csv", str(a)]) == 0
    assert main(["simulate", "rlc_series", "--t-end", "0.02", "--param", "R=0.1",
                 "--csv", str(b)]) == 0
    capsys.readouterr()
    assert a.read_text() == b.read_text()
    assert main(["simulate", "rlc_series", "--param", "R=100 mH"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --param R=100 mH: ") and "'R'" in err


def test_grid_flags_are_checked_naming_the_flag(tmp_path, capsys):
    for argv, text in ((["--dt", "-1"], "error: --dt -1.0: the grid step must be a positive"),
                       (["--dt", "nan"], "error: --dt nan:"),
                       (["--n-points", "1"], "error: --n-points 1: the grid needs at least 2")):
        assert main(["simulate", "rlc_series", *argv]) == 2
        assert capsys.readouterr().err.startswith(text)
    out = tmp_path / "g.csv"
    assert main(["simulate", "rlc_series", "--t-end", "0.01", "--n-points", "11",
                 "--csv", str(out)]) == 0
    rows = out.read_text().splitlines()
    assert rows[0].startswith("t [s],") and len(rows) == 12 and rows[-1].startswith("0.01,")
