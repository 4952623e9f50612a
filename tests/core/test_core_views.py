"""The core's views of a system that live in higher layers (lineargraph.core.views),
the duck-typed printing of a state model, and the names shared across modules."""

import os
import pathlib
import subprocess
import sys

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core import views
from lineargraph.core.elements import friction_number
from lineargraph.core.printing import equations_latex, latex, model_latex, model_text
from lineargraph.exceptions import ArgumentError, ParameterError
import systems

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _rc():
    return systems.rc(Vs=1.0, R=2.0, C=0.5)


def test_core_does_not_load_the_drawing_until_draw_is_called():
    code = ("import sys\nimport lineargraph.core as c\n"
            "print('lineargraph.teaching' in sys.modules)\n"
            "s = c.System('RC'); s.voltage_source('Vs', 'a'); s.resistor('R', 'a', 'b')\n"
            "s.capacitor('C', 'b')\nfig = s.draw()\n"
            "print('lineargraph.teaching.drawing' in sys.modules, len(fig.axes))")
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, cwd=ROOT, check=True).stdout.split()
    # three panels: the graph, the normal tree, the links
    assert out == ["False", "True", "3"]


def test_draw_calls_the_registered_view(monkeypatch):
    calls = []
    monkeypatch.setitem(views._VIEWS, "draw", lambda s, view, **kw: calls.append((s, view, kw)))
    s = _rc()
    s.draw("tree", title="RC")
    assert calls == [(s, "tree", {"title": "RC"})]


def test_a_view_string_is_resolved_once(monkeypatch):
    monkeypatch.setitem(views._VIEWS, "table", "lineargraph.teaching.drawing:draw")
    from lineargraph.teaching.drawing import draw

    assert views.resolve_view("table") is draw
    assert views._VIEWS["table"] is draw  # the string replaced by the function


def test_unknown_view_and_bad_target_raise_argument_error(monkeypatch):
    with pytest.raises(ArgumentError, match=r"^no view 'sketch' is registered \(registered: "
                                            r".*draw.*\)$"):
        views.resolve_view("sketch")
    with pytest.raises(ArgumentError, match="view 'plot': target must be a callable or "
                                            "'module:function', got 'lineargraph.teaching'"):
        views.register_view("plot", "lineargraph.teaching")
    assert "plot" not in views._VIEWS


def test_a_model_prints_through_printing_without_printing_importing_it():
    s = _rc()
    m = s.state_model()
    assert str(m) == model_text(m) == ("State model of 'RC': order 1, states V_C, inputs Vs\n"
                                       "  dV_C/dt = -V_C/(C*R) + Vs/(C*R)")
    assert latex(m) == model_latex(m)
    assert m._repr_latex_() == "$\\displaystyle " + model_latex(m) + "$"
    eqs = s.equations()
    assert latex(eqs) == equations_latex(eqs)
    assert latex(sp.Symbol("Omega_J1")) == r"\Omega_{J1}"


def test_system_cache_is_dropped_when_the_system_changes():
    s = _rc()
    assert s.cached("k", lambda: 1) == 1
    assert s.cached("k", lambda: 2) == 1
    s.inductor("L", "b", "c")
    assert s.cached("k", lambda: 3) == 3


def test_owner_of_names_the_element():
    s = _rc()
    assert s.owner_of("R") == "R"
    assert s.owner_of("Vs") == "Vs"
    assert s.owner_of("nope") is None


def test_friction_number_names_element_and_level():
    assert friction_number("f", "Fc", 1) == 1.0
    with pytest.raises(ParameterError, match=r"^friction 'f': Fs must be non-negative, got -1.0$"):
        friction_number("f", "Fs", -1)
    with pytest.raises(ParameterError, match=r"^friction 'f': Bv must be a finite number, "
                                             r"got True$"):
        friction_number("f", "Bv", True)
