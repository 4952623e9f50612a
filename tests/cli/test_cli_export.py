"""``lineargraph export``: the model file's SIMULATE entry with the
parameters, inputs, start values and outputs as ``simulate`` takes them,
written by the exporter of ``--to``; bad input is one line ``error: ...``
and exit status 2."""

import numpy as np
import pytest

import lineargraph as lg
from lineargraph.cli import build_parser, main
from lineargraph.core.io import load_simulation
from lineargraph.export import EXPORTERS, to_matlab

from helpers import ident, model_path, octave_cli, one_error_line, run_in_octave


def export(tmp_path, *argv, name="m"):
    out = tmp_path / name
    assert main(["export", *argv, "-o", str(out)]) == 0
    return out


def read(folder, what):
    return (folder / f"{ident(folder)}_{what}.m").read_text()


def test_the_cli_writes_what_to_matlab_writes(tmp_path, capsys):
    out = export(tmp_path, "eversion_robot", "--to", "matlab")
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    ref = to_matlab(load_simulation("eversion_robot"), tmp_path / "ref")
    for f in ref.iterdir():
        assert (out / f.name).read_text() == f.read_text(), f.name


def test_params_inputs_x0_and_outputs_as_simulate_takes_them(tmp_path, capsys):
    out = export(tmp_path, model_path("dc_motor_rack_pinion.py"), "--to", "matlab",
                 "--param", "R=0.1", "--param", "L=0.05 mH", "--input", "Vs=6*sin(50*t)",
                 "--x0", "i_L=2", "--outputs", "i_L*Vs")
    params = read(out, "params")
    assert "p.R = 0.1;" in params and "p.L = 5e-05;" in params  # the unit read, SI written
    assert "u(1) = 6*sin(50*t);  % Vs" in read(out, "inputs")
    assert "x0(1) = 2.0;  % i_L" in read(out, "x0")
    assert "y(1) = Vs*i_L;  % i_L*Vs" in read(out, "outputs")


def test_a_closed_loop_takes_numbers(tmp_path, capsys):
    out = export(tmp_path, "eversion_velocity_control", "--to", "matlab", "--param",
                 "Vs_Kp=1000", "--param", "Vs_ref=0.002")
    assert "p.Vs_Kp = 1000.0;" in read(out, "params")
    assert "u(2) = 0.002;  % Vs_ref" in read(out, "inputs")
    assert main(["export", "eversion_velocity_control", "--to", "matlab", "-o",
                 str(tmp_path / "x"), "--param", "Vs_Kp=1 kohm"]) == 2
    one_error_line(capsys, "--param Vs_Kp", "numbers in SI units")


def test_the_exported_parameters_run_in_octave(tmp_path):
    octave = octave_cli()
    out = export(tmp_path, "rlc_series", "--to", "matlab", "--param", "R=3", "--x0", "V_C=0.5")
    X, _, _, _ = run_in_octave(octave, out, 0.2, rtol=1e-10, atol=1e-12)
    s = lg.load_model("rlc_series")
    s.set_values(R=3.0)
    r = lg.simulate(s, 0.2, x0={"V_C": 0.5}, rtol=1e-10, atol=1e-12, t_eval=X[:, 0])
    for j, n in enumerate(r.states):
        np.testing.assert_allclose(X[:, 1 + j], r[n], atol=1e-7 * np.ptp(r[n]))


def test_an_existing_path_needs_force(tmp_path, capsys):
    out = export(tmp_path, "rlc_series", "--to", "matlab")
    capsys.readouterr()
    assert main(["export", "rlc_series", "--to", "matlab", "-o", str(out)]) == 2
    one_error_line(capsys, "-o", str(out), "exists", "--force")
    assert main(["export", "rlc_series", "--to", "matlab", "-o", str(out), "--force",
                 "--param", "R=7"]) == 0
    assert "p.R = 7.0;" in read(out, "params")


@pytest.mark.parametrize("argv, names", [
    (["--to", "pdf"], ["--to pdf", "fmu, fmu-cs, matlab"]),
    (["--to", "matlab", "--param", "Rx=1"], ["--param Rx", "unknown parameter"]),
    (["--to", "matlab", "--param", "R=abc"], ["--param R", "not a number"]),
    (["--to", "matlab", "--param", "R"], ["--param 'R'", "NAME=VALUE"]),
    (["--to", "matlab", "--x0", "V_X=1"], ["--x0 V_X", "V_C"]),
    (["--to", "matlab", "--input", "Vx=sin(t)"], ["--input Vx", "Vs"]),
    (["--to", "matlab", "--outputs", "i_Q"], ["--outputs", "i_Q"]),
])
def test_bad_flags_are_one_line_naming_the_flag(tmp_path, capsys, argv, names):
    assert main(["export", "rlc_series", *argv, "-o", str(tmp_path / "m")]) == 2
    one_error_line(capsys, *names)
    assert not (tmp_path / "m").exists()


def test_a_missing_directory_is_refused(tmp_path, capsys):
    assert main(["export", "rlc_series", "--to", "matlab", "-o",
                 str(tmp_path / "no" / "m")]) == 2
    one_error_line(capsys, "-o", "no directory")


def test_the_parser_and_the_table():
    a = build_parser().parse_args(["export", "m.py", "--to", "fmu-cs", "-o", "m.fmu", "--force"])
    assert (a.command, a.to, a.out, a.force, a.param, a.outputs) == (
        "export", "fmu-cs", "m.fmu", True, None, [])
    assert set(EXPORTERS) == {"fmu", "fmu-cs", "matlab"}
    assert EXPORTERS["fmu-cs"] == ("lineargraph.export.fmu", "to_fmu", {"interface": "cs"})
    assert EXPORTERS["matlab"][:2] == ("lineargraph.export.matlab", "to_matlab")
    text = build_parser()._subparsers._group_actions[0].choices["export"].format_help()
    assert "fmu, fmu-cs, matlab" in text and "--force" in text
