"""Issue 14: ``lineargraph simulate MODEL.py`` from the cache of its run
(lineargraph.sim.runcache): a second run of the same command on the same
files runs the cached code without running the model file and without
sympy, printing and writing what the first run did; any change of the
model file, of a module it imports, of a file it reads, of an argument or
of the package is a miss; ``lineargraph cache info|clear``."""

import os
import subprocess
import sys

import pytest

from lineargraph import cli
from lineargraph.numeric import cache

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CH4 = os.path.join(ROOT, "models", "eversion_robot.py")

MODEL = '''
import os, sys
sys.path.insert(0, os.path.dirname(__file__))
sys.modules.pop("lg_cache_helper", None)
import lg_cache_helper
import lineargraph as lg

def build():
    with open(os.path.join(os.path.dirname(__file__), "mass.txt")) as fh:
        m = float(fh.read())
    s = lg.System("block")
    s.force_source("F", "v", value=lg_cache_helper.FORCE)
    s.mass("m", "v", value=m); s.spring("k", "v", value=40.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.1)
    return s
'''


@pytest.fixture
def model(tmp_path):
    d = tmp_path / "model"
    d.mkdir()
    (d / "block.py").write_text(MODEL)
    (d / "lg_cache_helper.py").write_text("FORCE = 3.5\n")
    (d / "mass.txt").write_text("1.0")
    return d


@pytest.fixture
def loads(monkeypatch):
    """The model files run (a hit runs none)."""
    calls = []
    real = cli._run_model

    def counted(args):
        calls.append(args.model)
        return real(args)
    monkeypatch.setattr(cli, "_run_model", counted)
    return calls


def simulate(capsys, *argv):
    assert cli.main(["simulate", *argv]) == 0
    return capsys.readouterr().out


def test_a_second_run_is_the_first_without_running_the_model(on, model, loads, capsys, tmp_path):
    path = str(model / "block.py")
    csv1, csv2 = tmp_path / "a.csv", tmp_path / "b.csv"
    out1 = simulate(capsys, path, "--t-end", "2", "--csv", str(csv1), "--outputs", "F_k")
    out2 = simulate(capsys, path, "--t-end", "2", "--csv", str(csv2), "--outputs", "F_k")
    assert loads == [path]  # the second run ran no model file
    assert "events" in out1 and out2.replace("b.csv", "a.csv") == out1
    assert csv1.read_bytes() == csv2.read_bytes()


@pytest.mark.parametrize("change", ["the model file", "an imported module", "a file it reads",
                                    "a --param", "the end time", "the package source"])
def test_every_change_is_a_miss(on, model, loads, capsys, monkeypatch, change):
    path = str(model / "block.py")
    argv = [path, "--t-end", "1"]
    first = simulate(capsys, *argv)
    assert simulate(capsys, *argv) == first and len(loads) == 1
    if change == "the model file":
        (model / "block.py").write_text(MODEL.replace("value=40.0", "value=30.0"))
    elif change == "an imported module":
        (model / "lg_cache_helper.py").write_text("FORCE = 3.6\n")
    elif change == "a file it reads":
        (model / "mass.txt").write_text("1.5")
    elif change == "a --param":
        argv += ["--param", "k=30"]
    elif change == "the end time":
        argv[2] = "1.5"
    else:
        monkeypatch.setattr(cache, "_FINGERPRINT", ["edited"])
    changed = simulate(capsys, *argv)
    assert len(loads) == 2  # run again
    if change != "the package source":
        assert changed != first  # the change shows (the miss is not a stale hit)
    assert simulate(capsys, *argv) == changed and len(loads) == 2  # and cached in turn


def test_the_cache_off_runs_the_model_every_time(on, model, loads, capsys, monkeypatch):
    monkeypatch.setenv("LINEARGRAPH_CACHE", "0")
    path = str(model / "block.py")
    simulate(capsys, path, "--t-end", "1")
    simulate(capsys, path, "--t-end", "1")
    assert len(loads) == 2 and not on.exists()


_PROBE = ("import sys\nfrom lineargraph.cli import main\nrc = main(sys.argv[1:])\n"
          "print('sympy loaded:', 'sympy' in sys.modules, 'networkx' in sys.modules)\n"
          "sys.exit(rc)\n")


@pytest.mark.parametrize("model", [CH4, "eversion_robot"], ids=["path", "built-in name"])
def test_a_hit_loads_no_sympy(tmp_path, model):
    """The whole process of a hit: no model file run, no sympy, no networkx;
    a built-in model named as in the README's first command too (before: a
    name was never a hit, its file was not looked up)."""
    env = dict(os.environ, LINEARGRAPH_CACHE="1", LINEARGRAPH_CACHE_DIR=str(tmp_path / "c"),
               PYTHONPATH=ROOT)
    argv = [sys.executable, "-c", _PROBE, "simulate", model, "--t-end", "5", "--csv"]
    first = subprocess.run(argv + [str(tmp_path / "a.csv")], env=env, capture_output=True,
                           text=True, cwd=ROOT)
    second = subprocess.run(argv + [str(tmp_path / "b.csv")], env=env, capture_output=True,
                            text=True, cwd=ROOT)
    assert first.returncode == second.returncode == 0, first.stderr + second.stderr
    assert first.stdout.splitlines()[-1] == "sympy loaded: True True"
    assert second.stdout.splitlines()[-1] == "sympy loaded: False False"
    assert (second.stdout.replace("b.csv", "a.csv").splitlines()[:-1]
            == first.stdout.splitlines()[:-1])
    assert "13 events" in first.stdout
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


def test_cache_info_and_clear(on, model, capsys):
    assert cli.main(["cache", "info"]) == 0
    out = capsys.readouterr().out
    assert f"directory: {on}" in out and "entries: 0" in out and "enabled: yes" in out
    simulate(capsys, str(model / "block.py"), "--t-end", "1")
    assert cli.main(["cache", "info"]) == 0
    n = len(list(on.glob("*.lgcache")))
    assert n >= 2 and f"entries: {n} (" in capsys.readouterr().out
    assert cli.main(["cache", "clear"]) == 0
    assert capsys.readouterr().out.startswith(f"removed {n} entries")
    assert not list(on.glob("*.lgcache"))


def test_models_lists_the_files_without_loading_the_core():
    env = dict(os.environ, PYTHONPATH=ROOT)
    out = subprocess.run([sys.executable, "-c", "import sys\nfrom lineargraph.cli import main\n"
                          "main(['models'])\nprint(sorted(m for m in ('sympy', 'networkx', "
                          "'numpy', 'lineargraph.core') if m in sys.modules))"],
                         env=env, capture_output=True, text=True, cwd=ROOT, check=True).stdout
    lines = out.splitlines()
    assert lines[-1] == "[]"
    assert any(l.startswith("eversion_robot ") and "chapter 4" in l for l in lines)
    names = [l.split()[0] for l in lines[:-1]]
    assert names == sorted(f[:-3] for f in os.listdir(os.path.join(ROOT, "models"))
                           if f.endswith(".py") and not f.startswith("_"))
