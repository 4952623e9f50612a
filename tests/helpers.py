"""Small helpers shared by the tests (no derivation logic, no systems: those
are in ``systems.py``)."""

import os

import sympy as sp

import lineargraph as lg
from lineargraph.core.elements import KINDS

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


def energy_terms(system, model):
    """(stored, dissipated power, supplied power, total branch power) as
    sympy expressions of states and inputs."""
    obs = model.observed
    stored, p_diss, p_sup, total = 0, 0, 0, 0
    for u, v, k, d in system.graph.edges(keys=True, data=True):
        dom = lg.DOMAINS[d["domain"]]
        a = obs[sp.Symbol(dom.across_name(k))]
        f = obs[sp.Symbol(dom.through_name(k))]
        power = a * f
        total += power
        et = d["etype"]
        if et in ("A", "T"):
            p = sp.Symbol(d["param"])
            if et == "A":
                stored += p * a ** 2 / 2
            elif KINDS[d["kind"]].inverse:  # spring: df/dt = k a
                stored += f ** 2 / (2 * p)
            else:
                stored += p * f ** 2 / 2
        elif et == "D":
            p_diss += power
        elif et in ("SA", "ST"):
            p_sup -= power
    return stored, p_diss, p_sup, total


def energy_balance(system, model, subs, x0, t_end, samples=41):
    """Integrate ``model``'s state equations from ``x0`` with the
    dissipated and supplied powers (:func:`energy_terms`) as two extra
    states (scipy DOP853, rtol 1e-10), ``subs`` giving the parameter values
    and the inputs as expressions of ``t``.  Returns ``(worst, diss, sup)``:
    the largest ``|stored(t) - stored(0) + dissipated(t) - supplied(t)|``
    over ``samples`` times (relative to the largest of the terms, or 1),
    and the dissipated and supplied energies at those times (arrays)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from lineargraph.core.classification import t as T

    stored, p_diss, p_sup, _ = energy_terms(system, model)
    xs = list(model.states)
    f_rhs = sp.lambdify((T, xs), [e.xreplace(subs) for e in model.rhs], "numpy")
    f_pow = sp.lambdify((T, xs), [p_diss.xreplace(subs), p_sup.xreplace(subs)], "numpy")
    f_stored = sp.lambdify((T, xs), stored.xreplace(subs), "numpy")
    sol = solve_ivp(lambda t, y: [*f_rhs(t, y[:-2]), *f_pow(t, y[:-2])], (0.0, t_end),
                    [*x0, 0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12,
                    dense_output=True)
    assert sol.success, sol.message
    e0 = float(f_stored(0.0, x0))
    worst, diss, sup = 0.0, [], []
    for t in np.linspace(0.0, t_end, samples):
        y = sol.sol(t)
        e = float(f_stored(t, y[:-2]))
        diss.append(y[-2])
        sup.append(y[-1])
        worst = max(worst, abs(e - e0 + y[-2] - y[-1]) / max(1.0, abs(e0), abs(y[-2]),
                                                               abs(y[-1])))
    return worst, np.array(diss), np.array(sup)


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
