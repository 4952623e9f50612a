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


def stored_energy(system, element, model):
    """The energy stored in storage ``element`` of ``system`` as an
    expression of the states and inputs of ``model`` (from its
    ``observed``): ``p a^2/2`` (A-type), ``p f^2/2`` (inductor,
    inertance), ``f^2/(2 k)`` (spring), and for nonlinear storage the
    integral of its law, ``W(e) = int_0^e phi``, at its energy variable
    (its state, or for dependent storage the inverse of its law at its
    across or through variable)."""
    el = system.elements[element]
    (b,) = el.branches
    dom = lg.DOMAINS[system.branch(b)[2]["domain"]]
    a = model.observed[sp.Symbol(dom.across_name(b))]
    f = model.observed[sp.Symbol(dom.through_name(b))]
    if el.state is not None:
        e, z = sp.Symbol(el.state), sp.Dummy("z")
        W = sp.integrate(el.law[1].xreplace({e: z}), (z, 0, e))
        if b in model.tree.dependent:
            x = a if el.kind.name == "nonlinear_A" else f
            W = W.xreplace({e: el.kind.law.inverse(el, z).xreplace({z: x})})
        return W
    p = el.param
    if el.etype.value == "A":
        return p * a ** 2 / 2
    if KINDS[el.kind.name].inverse:  # spring: df/dt = k a
        return f ** 2 / (2 * p)
    return p * f ** 2 / 2


def energy_terms(system, model):
    """(stored, dissipated power, supplied power, total branch power) as
    sympy expressions of states and inputs, from ``model.observed``: the
    stored energy of every storage element (:func:`stored_energy`,
    dependent storage included), the power ``a*f`` of the D-type branches,
    ``-a*f`` of the sources, and the sum of ``a*f`` over every branch."""

    obs = model.observed
    stored, p_diss, p_sup, total = (sp.Integer(0),) * 4
    for u, v, k, d in system.graph.edges(keys=True, data=True):
        dom = lg.DOMAINS[d["domain"]]
        power = obs[sp.Symbol(dom.across_name(k))] * obs[sp.Symbol(dom.through_name(k))]
        total += power
        et = d["etype"]
        if et in ("A", "T"):
            stored += stored_energy(system, d["element"], model)
        elif et == "D":
            p_diss += power
        elif et in ("SA", "ST"):
            p_sup -= power
    return stored, p_diss, p_sup, total


def energy_balance_error(system, model, values, inputs, x0, t_end, n=41, rtol=1e-11,
                         atol=1e-13):
    """The largest ``|stored(t) - stored(0) + dissipated(t) - supplied(t)|``
    (relative to the energies' scale) on a trajectory of ``model``: its
    state equations integrated with the dissipated and supplied powers
    (scipy ``solve_ivp``, DOP853, ``rtol``, ``atol``), ``values`` the parameters
    (symbol to number), ``inputs`` the inputs (symbol to an expression of
    ``t``).  Also returns the smallest dissipated energy seen (never
    negative for a passive system) and the dissipated and supplied energies
    at the end: ``(worst, least, dissipated, supplied)``."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from lineargraph.core.classification import t as T

    stored, p_diss, p_sup, _ = energy_terms(system, model)
    sub = {**values, **inputs}
    xs = list(model.states)
    f_rhs = sp.lambdify((T, xs), [e.xreplace(sub) for e in model.rhs], "numpy")
    f_diss = sp.lambdify((T, xs), p_diss.xreplace(sub), "numpy")
    f_sup = sp.lambdify((T, xs), p_sup.xreplace(sub), "numpy")
    f_stored = sp.lambdify((T, xs), stored.xreplace(sub), "numpy")

    def rhs(t, y):
        x = y[:-2]
        return [*f_rhs(t, x), f_diss(t, x), f_sup(t, x)]

    sol = solve_ivp(rhs, (0.0, t_end), [*x0, 0.0, 0.0], method="DOP853", rtol=rtol,
                    atol=atol, dense_output=True)
    assert sol.success, sol.message
    e0 = float(f_stored(0.0, x0))
    worst, least = 0.0, 0.0
    for t in np.linspace(0, t_end, n):
        y = sol.sol(t)
        e = float(f_stored(t, y[:-2]))
        diss, sup = y[-2], y[-1]
        scale = max(1.0, abs(e0), abs(diss), abs(sup))
        worst = max(worst, abs(e - e0 + diss - sup) / scale)
        least = min(least, diss)
    return worst, least, diss, sup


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


def count_derivations(monkeypatch):
    """The list to which every symbolic derivation of a friction mode
    (``sim.friction.HybridModel._derive``) appends its stuck set, for the
    rest of the test (``monkeypatch``'s)."""
    from lineargraph.sim import friction

    calls = []
    real = friction.HybridModel._derive

    def counted(self, stuck):
        calls.append(stuck)
        return real(self, stuck)
    monkeypatch.setattr(friction.HybridModel, "_derive", counted)
    return calls
