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
