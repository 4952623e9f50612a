"""Issue 14 (derive only what is asked): the structural pass over the state
equations runs once, its results are those of a fresh pass, and picking
the variables of an equation does not scan all 2N states and inputs."""

import sympy as sp

import lineargraph as lg
from lineargraph.core import model as mmod
from lineargraph.core import reduction as smod
from lineargraph.core.generators import rlc_ladder


def test_is_linear_and_matrices_do_not_repeat_the_structural_pass(monkeypatch):
    m = rlc_ladder(12).state_model()
    calls = []
    real = mmod.affine_terms
    monkeypatch.setattr(mmod, "affine_terms", lambda e, xset: calls.append(e) or real(e, xset))
    assert m.is_linear
    # the elimination found the terms of every state equation it collected;
    # only those it kept as they were (already collected) are passed over
    assert len(calls) <= 2
    calls.clear()
    A, B = m.A, m.B
    assert calls == []  # A and B reuse the pass of is_linear
    assert A.shape == (24, 24) and B.shape == (24, 1)


def test_remembered_structure_is_a_fresh_structural_pass():
    systems = [rlc_ladder(6), lg.load_model("eversion_robot"), lg.load_model("gear_train"),
               lg.load_model("dc_motor_rack_pinion")]
    for s in systems:
        m = s.state_model()
        xu = set(m.states) | set(m.inputs)
        for e, terms in m._structure.items():
            fresh = mmod.affine_terms(e, xu)
            assert terms == fresh, (s.name, e)


def test_matrices_are_the_jacobian():
    s = rlc_ladder(5)
    m = s.state_model()
    J = sp.Matrix(m.rhs).jacobian(list(m.states))
    assert (m.A - J).applyfunc(sp.cancel) == sp.zeros(10, 10)
    Jb = sp.Matrix(m.rhs).jacobian(list(m.inputs))
    assert (m.B - Jb).applyfunc(sp.cancel) == sp.zeros(10, 1)


class _NoScan(smod._Ordered):
    armed = False

    def __iter__(self):
        if self.armed:
            raise AssertionError("scanned every variable")
        return super().__iter__()


def test_variables_of_an_equation_are_picked_without_a_scan():
    xs = sp.symbols("x0:5000")
    ordered = _NoScan(xs)
    ordered.armed = True
    assert smod._in_order({xs[4001], xs[7], sp.Symbol("p")}, ordered) == [xs[7], xs[4001]]
    assert smod._in_order({xs[3]}, list(xs[:5])) == [xs[3]]  # a plain sequence still works


def test_collected_sum_is_kept_and_other_forms_are_collected():
    x, y, a, b = sp.symbols("x y a b")
    assert smod._is_collected(a * x / b - y, {x, y})
    assert not smod._is_collected(a * x + b * x * y, {x, y})  # x*y: not affine
    assert not smod._is_collected((a + b) * x, {x})  # coefficient not a monomial
    assert not smod._is_collected(a * x + 1, {x})  # constant term
    assert not smod._is_collected(a * x ** 2, {x})
    e = (x - y) / a
    assert smod._collect(e, smod._Ordered([x, y])) == x / a - y / a
