"""The light algebra the derivation shares (issue 14's faster derivation):
each helper against the sympy operation it stands for."""

import random

import pytest
import sympy as sp

from lineargraph.core import laws, model

x, y, z, a, b, c = sp.symbols("x y z a b c")


def _random_expr(rng, depth=3):
    atoms = [x, y, z, a, b, c, sp.Integer(2), sp.Rational(-1, 3)]
    if depth == 0:
        return rng.choice(atoms)
    op = rng.choice(["add", "mul", "pow", "atom", "fn"])
    if op == "add":
        return sp.Add(*[_random_expr(rng, depth - 1) for _ in range(rng.randint(2, 3))])
    if op == "mul":
        return sp.Mul(*[_random_expr(rng, depth - 1) for _ in range(rng.randint(2, 3))])
    if op == "pow":
        return sp.Pow(_random_expr(rng, depth - 1), rng.choice([-1, 2, sp.Rational(1, 2)]))
    if op == "fn":
        return sp.sin(_random_expr(rng, depth - 1))
    return rng.choice(atoms)


def test_affine_terms_reconstructs_the_expression_or_refuses_a_nonaffine_one():
    rng = random.Random(14)
    xset = {x, y}
    seen = {"affine": 0, "refused": 0}
    for _ in range(400):
        e = _random_expr(rng)
        d = model.affine_terms(e, xset)
        # refused exactly where e is not affine by the plain structural definition
        assert (d is None) == (not _structural(e, xset)), e
        if d is None:
            seen["refused"] += 1
            continue
        seen["affine"] += 1
        assert set(d) <= xset | {1}
        for k, terms in d.items():
            for term in terms:
                assert not (term.free_symbols & xset), (e, k, term)
        rebuilt = sum((sp.Add(*t) * (1 if k == 1 else k) for k, t in d.items()), sp.S.Zero)
        assert sp.expand(rebuilt - e) == 0, e
    assert seen["affine"] > 50 and seen["refused"] > 50, seen


def _structural(e, xset):
    """Affine by structure (a plain definition: sums of affine terms,
    products with one affine factor holding the symbols)."""
    if e in xset or not (e.free_symbols & xset):
        return True
    if e.is_Add:
        return all(_structural(t, xset) for t in e.args)
    if e.is_Mul:
        dep = [t for t in e.args if t.free_symbols & xset]
        return len(dep) == 1 and _structural(dep[0], xset)
    return False


def test_affine_terms_keeps_a_free_sum_as_one_term():
    assert model.affine_terms(a + b, {x}) == {1: [a + b]}
    assert model.affine_terms((a + b) * x, {x}) == {x: [a + b]}
    assert model.affine_terms(x * y, {x, y}) is None
    assert model.affine_terms(sp.sin(x), {x}) is None
    assert model.affine_terms(sp.sin(a) * x - 2 * y, {x, y}) == {x: [sp.sin(a)], y: [-2]}


def test_free_symbols_memo_is_free_symbols():
    rng = random.Random(3)
    for _ in range(100):
        e = _random_expr(rng)
        assert model.free_symbols(e) == e.free_symbols
        assert model.free_symbols(e) == e.free_symbols  # the memoised answer


@pytest.mark.parametrize("entries", [
    {0: {1: x, 0: a / b}, 2: {2: sp.sin(c)}},          # symbolic: EXRAW
    {0: {0: sp.Rational(1, 2)}, 1: {1: sp.Integer(3)}},  # rational: QQ
    {0: {0: sp.Integer(2)}, 2: {0: sp.Integer(-1)}},     # integer: ZZ
    {1: {0: sp.S.Zero, 1: x}},                           # an explicit zero
    {},                                                  # all zero
])
def test_matrix_is_what_item_assignment_builds(entries):
    M = model._matrix(entries, (3, 3))
    ref = sp.zeros(3, 3)
    for i, row in entries.items():
        for j, v in row.items():
            ref[i, j] = v
    assert M == ref
    assert type(M) is type(ref)
    assert M._rep.domain == ref._rep.domain
    assert M._rep.to_sdm() == ref._rep.to_sdm()


def test_has_symbol_outside_is_the_free_symbols_difference():
    rng = random.Random(5)
    known = {a, b}
    skip = {x}
    for _ in range(200):
        e = _random_expr(rng)
        assert model._has_symbol_outside(e, known, skip) == bool(e.free_symbols - known - skip), e
    # an object that binds its variable: its own free symbols
    assert not model._has_symbol_outside(sp.Integral(z * a, (z, 0, 1)), known, skip)
    assert model._has_symbol_outside(sp.Integral(z * c, (z, 0, 1)), known, skip)
    assert not model._has_symbol_outside(sp.Lambda(z, z + a), known, skip)


def test_scaled_is_the_laws_arithmetic():
    R = sp.Symbol("R")
    assert laws.scaled(R, -1) == 1 / R and laws.scaled(R, -1, -1) == -1 / R
    assert laws.scaled(R, 1, -1) == -R and laws.scaled(R, 1) is R
    assert laws.scaled(2.0, -1) == 0.5 and laws.scaled(2.0, -1, -1) == -0.5
    # an exact 2 and a float 2.0 are different parameters (sympy: not equal)
    assert laws.scaled(sp.Integer(2), -1) == sp.Rational(1, 2)
    assert isinstance(laws.scaled(sp.Float(2.0), -1), sp.Float)


def test_add_terms_is_add():
    for terms in ([x], [x, y], [x, -x], [], [2 * x, x], [sp.Integer(3)]):
        assert laws.add_terms(list(terms)) == sp.Add(*terms)
