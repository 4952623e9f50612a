"""Issue 14: a linear system with friction, every parameter and input a
number, is simulated with its modes built as matrices from the numeric fast
path (lineargraph.sim.linear_modes): no symbolic derivation, the same
results as the symbolic path to integration noise; anything else falls back
to the symbolic path."""

import os
import sys

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from helpers import count_derivations
from lineargraph.exceptions import ParameterError
from lineargraph.sim import driver

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "models"))

import eversion_robot as ch4  # noqa: E402  (this tree's model files)
import eversion_velocity_control as ch6  # noqa: E402


@pytest.fixture
def derivations(monkeypatch):
    return count_derivations(monkeypatch)


def _block():
    s = lg.System("block")
    s.force_source("F", "v", value=2.5); s.mass("m", "v", value=1.0)
    s.spring("k", "v", value=40.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.1)
    return s


def _two_blocks():
    """Two friction elements (one viscous), a spring and a damper between the blocks."""
    s = lg.System("two blocks")
    s.force_source("F", "v", value=1.5); s.mass("m", "v", value=1.0); s.spring("k", "v", value=3.0)
    lg.friction.attach(s, "Ffr", "v", Fc=1.0, Fs=1.3, Bv=0.2)
    s.mass("m2", "w", value=2.0); s.damper("b2", "v", "w", value=0.5)
    s.spring("k2", "v", "w", value=5.0)
    lg.friction.attach(s, "G", "w", Fc=0.4, Fs=0.6)
    return s


def _rotor():
    s = lg.System("rotor")
    s.torque_source("T", "w", value=1.0); s.inertia("J", "w", value=0.1)
    s.torsional_spring("K", "w", value=2.0)
    lg.friction.attach(s, "Tf", "w", Fc=0.3, Fs=0.5, Bv=0.05)
    return s


def _stuck_together():
    """Friction between two bodies: stuck, the second mass is dependent storage
    driven by the stuck element (an across source of value 0, its derivative 0)."""
    s = lg.System("bodies")
    s.force_source("F", "v", value=4.0); s.mass("m", "v", value=1.0); s.spring("k", "v", value=8.0)
    s.mass("m2", "w", value=0.5); s.damper("b", "w", value=0.3)
    lg.friction.attach(s, "Ffr", "v", "w", Fc=0.5, Fs=0.8)
    return s


def _coasting():
    """A block sliding to rest under a force below the static limit: stuck, no state."""
    s = lg.System("coasting")
    s.force_source("F", "v", value=1.0); s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, Fs=3.0, Bv=0.5)
    return s


SYSTEMS = {
    "chapter 4, thesis": (lambda: ch4.build("thesis"), 5.0, {}),
    "chapter 4, corrected": (lambda: ch4.build("corrected"), 5.0, {}),
    "chapter 6 plant, feasible": (lambda: ch6.build("feasible"), 2.0, {}),
    "chapter 4, params and x0 given": (
        lambda: ch4.build("thesis"), 2.0,
        dict(params={"Ps": 1.2e5, "Fc": 10.0, "Fc_static": 14.0}, x0=[1.0, 0.0, 0.0, 0.0])),
    "block with viscous friction": (_block, 3.0, dict(x0=[0.5, 0.0])),
    "two friction elements": (_two_blocks, 8.0, {}),
    "rotational friction": (_rotor, 6.0, {}),
    "bodies stuck together": (_stuck_together, 6.0, {}),
    "stuck without states": (_coasting, 3.0, {"x0": [2.0]}),
}


def _symbolic(monkeypatch, build, t_end, kw, **more):
    with monkeypatch.context() as m:
        m.setattr(driver, "LINEAR_MODES", False)
        return lg.simulate(build(), t_end, **kw, **more)


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_same_results_as_the_symbolic_path_without_deriving(name, derivations, monkeypatch):
    build, t_end, kw = SYSTEMS[name]
    for grid in ({}, {"dt": t_end / 500}):
        r = lg.simulate(build(), t_end, **kw, **grid)
        assert derivations == []  # nothing derived symbolically
        ref = _symbolic(monkeypatch, build, t_end, kw, **grid)
        assert derivations  # the reference did derive
        derivations.clear()
        assert ref.n_events > 0  # the run switches modes
        assert [e[1] for e in r.events] == [e[1] for e in ref.events]
        np.testing.assert_allclose([e[0] for e in r.events], [e[0] for e in ref.events],
                                   rtol=0, atol=1e-9)
        assert r.n_steps == ref.n_steps and r.method == ref.method
        assert r.states == ref.states and r.inputs == ref.inputs
        scale = np.abs(ref.x).max(axis=0)
        scale = np.maximum(scale, 1e-6 * scale.max())  # a state held at 0 (stuck) to rounding
        np.testing.assert_allclose(r.x[-1], ref.x[-1], rtol=1e-9, atol=1e-12 * scale.max())
        if grid:  # the same times: every sample
            np.testing.assert_allclose(r.t, ref.t, rtol=0, atol=1e-9)  # the events' sides
            assert np.all(np.abs(r.x - ref.x) <= 1e-9 * scale)
        np.testing.assert_allclose(r.u, ref.u, rtol=0, atol=0)


def test_the_result_reads_the_symbolic_model_when_asked(derivations, monkeypatch):
    build, t_end, kw = SYSTEMS["chapter 4, thesis"]
    r = lg.simulate(build(), t_end, dt=0.01)
    assert derivations == []
    units = [r.unit(n) for n in r.states]  # from the names and the tree: nothing derived
    assert derivations == [] and units == ["A", "m/s", "N", "m/s"]
    ref = _symbolic(monkeypatch, build, t_end, {}, dt=0.01)
    assert units == [ref.unit(n) for n in ref.states]
    force = r.branch("F_Fc")  # the friction force: each sample's mode's observed expression
    assert derivations
    assert r.model.states == ref.model.states and r.model.rhs == ref.model.rhs
    assert "F_Fc" in r.branch_names
    ref_force = ref.branch("F_Fc")
    assert np.all(np.abs(force - ref_force) <= 1e-9 * np.abs(ref_force).max())
    # stuck samples hold the constraint force within the static limit, sliding ones +-Fc
    assert np.all(np.abs(force) <= ch4.FR_STATIC * (1 + 1e-9))
    assert np.isclose(np.abs(force), ch4.THESIS["Fc"]).any()


def _stribeck():
    s = _block()
    s.set_friction("Ffr", Fs=3.0, Bv=0.1, vs=0.05)
    return s


def _smooth():
    s = lg.System("smooth")
    s.force_source("F", "v", value=2.5); s.mass("m", "v", value=1.0)
    lg.friction.attach(s, "Ffr", "v", Fc=2.0, smooth=0.01)
    return s


def _nonlinear():
    s = _block()
    s.nonlinear("drag", "v", domain="translational", through="c*a**3", values={"c": 0.1})
    return s


FALLBACKS = {
    "Stribeck law": (_stribeck, {}),
    "smooth law": (_smooth, {}),
    "nonlinear element": (_nonlinear, {}),
    "input of t": (_block, dict(inputs={"F": "2.5*sin(3*t)"})),
    "input as a function": (_block, dict(inputs={"F": lambda t: 2.5})),
    "outputs asked": (_block, dict(outputs=["F_Ffr"])),
    "a StateModel": (lambda: _block().state_model(), {}),
    "switched off": (_block, "off"),
}


@pytest.mark.parametrize("name", list(FALLBACKS))
def test_anything_not_covered_takes_the_symbolic_path(name, derivations, monkeypatch):
    build, kw = FALLBACKS[name]
    if kw == "off":
        monkeypatch.setattr(driver, "LINEAR_MODES", False)
        kw = {}
    model = build()
    r = lg.simulate(model, 1.0, x0=None if name != "a StateModel" else [0.0, 0.0], **kw)
    if name == "a StateModel":  # no friction modes there: an ordinary model, derived
        assert r.model is model
    else:
        assert derivations
    assert np.all(np.isfinite(r.x))


def test_the_cases_it_covers_are_told_apart():
    s = _block()
    assert isinstance(driver._linear_engine(s, None, None, None, "numpy"), driver._LinearEngine)
    assert driver._linear_engine(s, None, None, None, "numba") is None
    assert driver._linear_engine(s, None, None, {"F": sp.sin(lg.t)}, "numpy") is None
    assert driver._linear_engine(s, ["F_Ffr"], None, None, "numpy") is None
    plain = lg.System(); plain.force_source("F", "v", value=1.0); plain.mass("m", "v", value=1.0)
    assert driver._linear_engine(plain, None, None, None, "numpy") is None  # no friction


@pytest.mark.parametrize("params, match", [
    ({"nope": 1.0}, "nope"),
    ({"Ffr_static": 1.0}, "static limit Ffr_static=1 is below the Coulomb level Ffr=2"),
    ({"m": float("nan")}, "m"),
])
def test_bad_values_are_the_symbolic_paths_errors(params, match, monkeypatch):
    with pytest.raises(ParameterError, match=match) as fast:
        lg.simulate(_block(), 1.0, params=params)
    monkeypatch.setattr(driver, "LINEAR_MODES", False)
    with pytest.raises(ParameterError) as slow:
        lg.simulate(_block(), 1.0, params=params)
    assert str(fast.value) == str(slow.value)


@pytest.mark.parametrize("extra, expected", [
    (0, (2.5, 0.1)),  # the law as friction_law writes it
    (sp.Rational(1, 100), None),  # an offset: not d*Fc + Bv*U
    (sp.Symbol("Ffr") * sp.Symbol("U_dummy") ** 2, None),  # not affine (a symbol the law keeps)
])
def test_the_slip_law_is_read_as_affine_only_when_it_is(extra, expected, monkeypatch):
    """``affine_law`` reads ``(Fc, Bv)`` from friction_law (the one place the
    law is written) when it is exactly ``d*Fc + Bv*U``; anything else,
    however small, is None (the symbolic path)."""
    from lineargraph.sim import linear_modes as lm
    from lineargraph.sim.friction import FrictionSpec, friction_law

    def law(spec, U, d):
        return friction_law(spec, U, d) + extra.xreplace({sp.Symbol("U_dummy"): U}) \
            if extra != 0 else friction_law(spec, U, d)

    monkeypatch.setattr(lm, "friction_law", law)
    lm._law_coefficients.cache_clear()
    try:
        assert lm.affine_law(FrictionSpec("Ffr", 2.0, 3.0, 0.1), {"Ffr": 2.5}) == expected
    finally:
        lm._law_coefficients.cache_clear()
