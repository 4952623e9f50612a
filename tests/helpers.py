"""Small helpers shared by the tests (no derivation logic, no systems: those
are in ``systems.py``)."""

import os

import sympy as sp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def model_path(name):
    return os.path.join(ROOT, "models", name)


def model_files():
    """Every model file of ``models/`` (its ``__init__.py`` is no model), sorted."""
    folder = os.path.join(ROOT, "models")
    return sorted(os.path.join(folder, f) for f in os.listdir(folder)
                  if f.endswith(".py") and not f.startswith("_"))


def S(names):
    """Symbols by name, plain (no assumptions) like the engine's."""
    return sp.symbols(names)


def transfer_function(model, s=sp.Symbol("s")):
    """C (sI - A)^-1 B + D, cancelled entry by entry."""
    n = model.order
    G = model.C * (s * sp.eye(n) - model.A).LUsolve(model.B) + model.D
    return G.applyfunc(lambda e: sp.cancel(sp.together(e)))


def charpoly(model, s=sp.Symbol("s")):
    """Monic characteristic polynomial of A."""
    return sp.Poly(model.A.charpoly(s).as_expr(), s).monic()


def one_error_line(capsys, *names):
    """The single stderr line of a failed command; it names each of ``names``."""
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), cap.err
    for n in names:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def same(a, b):
    return sp.simplify(sp.sympify(a) - sp.sympify(b)) == 0


# ------------------------------------------------- Octave (the MATLAB export's tests)
def octave_cli():
    """The ``octave-cli`` program; without it the calling test skips, saying
    so, or fails when ``LINEARGRAPH_REQUIRE_OCTAVE=1`` (``.ci/run``)."""
    import shutil

    import pytest

    exe = shutil.which("octave-cli") or shutil.which("octave")
    if exe is None:
        why = ("Octave is not installed (apt-get install octave): the exported MATLAB folders "
               "are not run")
        if os.environ.get("LINEARGRAPH_REQUIRE_OCTAVE") == "1":
            pytest.fail(why + ", and LINEARGRAPH_REQUIRE_OCTAVE=1")
        pytest.skip(why)
    return exe


def ident(folder):
    """The ``<id>`` of an exported MATLAB folder (its ``<id>_run.m``)."""
    import pathlib

    (run,) = pathlib.Path(folder).glob("*_run.m")
    return run.name[:-len("_run.m")]


def octave_eval(octave, folder, code, timeout=600):
    """Run ``code`` in Octave in ``folder``; its standard output."""
    import subprocess

    r = subprocess.run([octave, "-q", "--no-gui", "--norc", "--no-window-system", "--eval", code],
                       cwd=folder, capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, r.stderr
    return r.stdout


def run_in_octave(octave, folder, t_end, rtol=1e-10, atol=1e-12):
    """The exported driver's trajectory (t, then the states and outputs, one
    column each), events ``[(t, element, kind)]``, solver and stiffness,
    read back from the CSV files the driver writes."""
    import pathlib

    import numpy as np

    i = ident(folder)
    out = octave_eval(octave, folder, f"[t, x, y, ev, info] = {i}_run({t_end!r}, [], [], "
                      f"struct('RelTol', {rtol!r}, 'AbsTol', {atol!r}, 'csv', 'out')); "
                      "printf('%s %d\\n', info.solver, info.stiff);")
    solver, stiff = out.split()[-2:]
    X = np.loadtxt(pathlib.Path(folder) / "out_trajectory.csv", delimiter=",", skiprows=1,
                   ndmin=2)
    rows = (pathlib.Path(folder) / "out_events.csv").read_text().splitlines()
    assert rows[0] == "t [s],element,kind"
    events = [(float(a), b, c) for a, b, c in (r.split(",") for r in rows[1:])]
    return X, events, solver, stiff == "1"
