"""Issue 12, items 10 and 11: the CLI's errors are one line ``error: ...``
with exit status 2 (``--debug`` raises them), and output files are checked
before a simulation runs."""

import pytest

from lineargraph.cli import main
from lineargraph.core.io import load, load_model
from lineargraph.exceptions import ArgumentError, ParseError
from helpers import model_path, one_error_line

MOTOR = model_path("dc_motor_rack_pinion.py")


# ------------------------------------------------------------- item 11
def test_model_file_that_raises_is_one_parse_error(tmp_path, capsys):
    m = tmp_path / "m.py"
    m.write_text('raise ValueError("boom")\n')
    with pytest.raises(ParseError, match=r"m\.py'?, line 1: .*ValueError: boom"):
        load_model(str(m))
    assert main(["equations", str(m)]) == 2
    one_error_line(capsys, "m.py", "line 1", "ValueError", "boom")


def test_build_that_raises_and_syntax_error_name_file_and_line(tmp_path, capsys):
    m = tmp_path / "b.py"
    m.write_text("def build():\n    return 1 / 0\n")
    with pytest.raises(ParseError, match=r"b\.py'?, line 2: build\(\) raised ZeroDivisionError"):
        load_model(str(m))
    bad = tmp_path / "syn.py"
    bad.write_text("def build(:\n")
    assert main(["simulate", str(bad)]) == 2
    one_error_line(capsys, "syn.py", "SyntaxError")


def test_saved_file_not_utf8_is_one_parse_error(tmp_path, capsys):
    f = tmp_path / "bad.json"
    f.write_bytes(b'\xff\xfe{"x": 1}')
    with pytest.raises(ParseError, match=r"bad\.json: not UTF-8"):
        load(str(f))
    assert main(["equations", str(f)]) == 2
    one_error_line(capsys, "bad.json", "UTF-8")
    assert main(["check", str(f)]) == 1  # for check, a model that cannot be read is a finding


def test_debug_flag_raises_with_the_traceback(tmp_path, capsys):
    m = tmp_path / "m.py"
    m.write_text('raise ValueError("boom")\n')
    for argv in (["--debug", "equations", str(m)], ["equations", str(m), "--debug"]):
        with pytest.raises(ParseError) as info:
            main(argv)
        assert isinstance(info.value.__cause__, ValueError)  # the model's own error, chained
    assert main(["equations", str(m)]) == 2  # without the flag: one line
    one_error_line(capsys, "boom")


# ------------------------------------------------------------- item 10
@pytest.mark.parametrize("option, value, names", [
    ("--csv", "no_such_dir/x.csv", ["--csv", "no_such_dir"]),
    ("--csv", "some_dir", ["--csv", "some_dir", "directory"]),
    ("--plot", "out.xyz", ["--plot", "out.xyz", "xyz", ".png"]),
    ("--plot", "some_dir", ["--plot", "some_dir", "directory"]),
    ("--plot", "plain", ["--plot", "plain", "extension"]),
])
def test_output_file_checked_before_simulating(tmp_path, monkeypatch, capsys, option, value,
                                               names):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "some_dir").mkdir()
    import lineargraph.sim.driver as driver

    def no_simulation(*a, **k):
        raise AssertionError("simulated before the output file was checked")

    monkeypatch.setattr(driver, "simulate", no_simulation)
    assert main(["simulate", MOTOR, option, value]) == 2
    one_error_line(capsys, *names)
    assert not (tmp_path / "some_dir.png").exists() and not (tmp_path / "plain.png").exists()


def test_output_check_raises_argument_error():
    from lineargraph.cli import _check_output

    with pytest.raises(ArgumentError, match="--csv 'no_such_dir/x.csv'"):
        _check_output("no_such_dir/x.csv", "--csv")


def test_write_error_is_one_line(capsys):
    import os

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    assert main(["simulate", MOTOR, "--t-end", "0.01", "--csv", "/dev/full"]) == 2
    one_error_line(capsys, "--csv", "/dev/full", "No space left")
