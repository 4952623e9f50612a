"""Expansion bombs (issue 12 item 5): a small saved file must not make the
derivation expand a multinomial for minutes and gigabytes.

Every expression read is bounded by :func:`lineargraph.core.parsing.expanded_terms`
(an upper bound on its expanded size, read from the tree) and refused above
:data:`~lineargraph.core.parsing.MAX_EXPANDED_TERMS`; inside the elimination
the same bound guards every cancel, polynomial domain and solve.
"""

import itertools
import json
import os
import resource
import subprocess
import sys

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.parsing import (MAX_EXPANDED_TERMS, check_size, expandable,
                                      expanded_terms, parse_expr)
from lineargraph.exceptions import ParseError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# ------------------------------------------------------------ the bound itself
@pytest.mark.parametrize("k, n", [(2, 1), (2, 7), (3, 5), (4, 6), (5, 3), (1, 9)])
def test_the_bound_of_a_power_of_a_sum_is_the_multinomial_count(k, n):
    xs = sp.symbols(f"x0:{k}")
    e = sp.Add(*xs) ** n
    exact = len(sp.Add.make_args(sp.expand(e)))
    assert exact == sp.binomial(n + k - 1, k - 1)
    assert expanded_terms(e) == exact


SMALL = ["(a+b)**3*(c+d)**2", "a/(b+c) + d/(e+f)", "1/(1/R1 + 1/R2 + 1/R3)",
         "((a+b)**2 + c)**3", "(a+b)**4/(a-b)**2 + c/(a-b)", "sin((a+b)**3) + (c+d)**2",
         "R1*R2/(R1+R2) + L/(C*(R1+R2)**2)", "(x - y)**3*(x + 2*y)**2 - 1/(x*y)"]


@pytest.mark.parametrize("text", SMALL)
def test_the_bound_is_above_what_sympy_builds(text):
    e = parse_expr(text)
    bound = expanded_terms(e)
    num, den = sp.fraction(sp.together(e))
    built = len(sp.Add.make_args(sp.expand(num)))
    dterms = len(sp.Add.make_args(sp.expand(den)))
    built += dterms if dterms > 1 else 0
    assert built <= bound
    assert len(sp.Add.make_args(sp.expand(e))) <= max(bound, 1) * max(dterms, 1)
    num, den = sp.fraction(sp.cancel(e))
    assert len(sp.Add.make_args(sp.expand(num))) <= bound


def test_the_bound_is_computed_without_expanding_even_for_huge_powers():
    # ((a+b+c+d)**1000)**1000 would have about 10**15 terms; the bound stops at the cap
    e = sp.Pow(sp.Pow(sp.Add(*sp.symbols("a b c d")), 1000, evaluate=False), 1000, evaluate=False)
    assert expanded_terms(e, cap=100) == 101
    assert not expandable(e)


def test_check_size_names_the_field_and_the_limit():
    with pytest.raises(ParseError, match=r"element 'Rn' law: the expression expands to too many "
                                         rf"terms \(more than {MAX_EXPANDED_TERMS}"):
        check_size(sp.sympify("(a+c1+c2+c3)**30"), "element 'Rn' law")


# ------------------------------------------------------ declarations refuse it
def test_a_law_that_expands_too_far_is_refused_naming_the_element():
    s = lg.System()
    s.voltage_source("Vs", "a", value=1.0)
    with pytest.raises(ParseError, match=r"element 'Rn' law.*too many terms.*\(a\+c1\+c2\+c3\)\*\*1000"):
        s.nonlinear("Rn", "a", "b", domain="electrical", through="(a+c1+c2+c3)**1000")
    # the same law given as a sympy object is bounded too
    a, c1 = sp.symbols("a c1")
    with pytest.raises(ParseError, match="element 'Rn2' law"):
        s.nonlinear("Rn2", "a", "b", domain="electrical", through=(a + c1 + sp.Symbol("c2")) ** 80)


def test_a_ratio_and_a_source_value_that_expand_too_far_are_refused():
    s = lg.System()
    with pytest.raises(ParseError, match=r"source 'Vs' value.*too many terms"):
        s.voltage_source("Vs", "a", value="(t+x+y)**1000")
    with pytest.raises(ParseError, match=r"element 'gear'.*too many terms"):
        s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "((a+b)**20*(c+d)**20)**20")


def test_a_power_just_under_the_bound_still_derives_exactly():
    # (a + c1)**999 has 1000 terms expanded: allowed, and the law is kept as declared
    s = lg.System()
    s.current_source("Is", "a", value=1.0)
    s.nonlinear("Rn", "a", domain="electrical", through="(a + c1)**999", values={"c1": 1.0})
    s.capacitor("C", "a", value=2.0)
    (rhs,) = s.state_model().rhs
    V, Is, C, c1 = sp.symbols("V_C Is C c1")
    point = {V: sp.Rational(1, 3), Is: sp.Rational(5, 4), C: sp.Rational(2, 1), c1: sp.Rational(1, 2)}
    assert rhs.xreplace(point) == ((Is - (V + c1) ** 999) / C).xreplace(point)


# ------------------------------------------- saved files: bounded time and memory
def _saved(tmp_path, name, system, edit):
    d = json.loads(system.to_json())
    edit(d)
    p = tmp_path / f"{name}.json"
    p.write_text(json.dumps(d))
    assert p.stat().st_size < 2000  # a small file
    return str(p)


def _link(d, element, port=0):
    return next(l for l in d["links"] if l["element"] == element and l.get("port", 0) == port)


def _law_file(tmp_path, law, name):
    s = lg.System("bomb")
    s.voltage_source("Vs", "a", value=1.0)
    s.nonlinear("Rn", "a", "b", domain="electrical", through="a*c1", values={"c1": 1.0})
    s.capacitor("C", "b", value=1.0)
    return _saved(tmp_path, name, s, lambda d: _link(d, "Rn").update(law_expr=law))


def _gear_file(tmp_path, ratio, name):
    s = lg.System("gear")
    s.torque_source("Ts", "w1", value=1.0); s.inertia("J1", "w1", value=1.0)
    s.rot_damper("B1", "w1", value=1.0)
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=2.0)
    s.inertia("J2", "w2", value=1.0); s.rot_damper("B2", "w2", value=0.5)

    def edit(d):
        _link(d, "gear", 1)["param"] = ratio
        d["graph"]["values"].pop("n", None)
    return _saved(tmp_path, name, s, edit)


def _source_file(tmp_path, value, name):
    s = lg.System("src")
    s.voltage_source("Vs", "a", value=1.0); s.resistor("R", "a", "b", 1.0)
    s.capacitor("C", "b", value=1.0)
    return _saved(tmp_path, name, s, lambda d: _link(d, "Vs").update(value=value))


def _limit_memory():  # preexec_fn: at most 2 GB of address space
    resource.setrlimit(resource.RLIMIT_AS, (2 * 1024 ** 3, 2 * 1024 ** 3))


def _cli(*args):
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "lineargraph.cli", *args], capture_output=True,
                          text=True, timeout=120, preexec_fn=_limit_memory, env=env, cwd=ROOT)


BOMBS = [
    ("law", _law_file, "(a+c1+c2+c3)**1000", "Rn"),
    ("law_nested", _law_file, "((a+c1)**30*(c2+c3)**30)**30", "Rn"),
    ("law_product", _law_file, "(a+c1+c2)**60*(a+c2+c3)**60*(a+c1+c3)**60", "Rn"),
    ("ratio_nested", _gear_file, "((x+y)**40*(x+z)**40)**20", "gear"),
    ("value", _source_file, "(t+x+y)**1000", "Vs"),
    ("value_quotient", _source_file, "1/(t+x+y+z)**100 + (x+y)**50", "Vs"),
]


@pytest.mark.parametrize("label, make, expr, element", BOMBS, ids=[b[0] for b in BOMBS])
@pytest.mark.parametrize("command", ["equations", "check"])
def test_a_small_saved_bomb_is_refused_in_bounded_time_and_memory(tmp_path, label, make, expr,
                                                                  element, command):
    path = make(tmp_path, expr, label)
    r = _cli(command, path)
    err = [line for line in r.stderr.splitlines() if line.strip()]
    assert "Traceback" not in r.stderr
    if command == "equations":
        assert r.returncode == 2
        assert len(err) == 1 and err[0].startswith("error: ")
    else:
        assert r.returncode != 0
    text = r.stderr + r.stdout
    assert f"element {element!r}" in text and "too many terms" in text


@pytest.mark.parametrize("command", ["equations", "check"])
def test_a_large_ratio_under_the_bound_derives_in_bounded_time_and_memory(tmp_path, command):
    # (x + y)**1000 expands to 1001 terms: allowed, but the elimination must
    # not multiply it out (n**2 in the reflected inertia would be 2001 terms)
    r = _cli(command, _gear_file(tmp_path, "(x+y)**1000", "ratio"))
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr


def test_the_large_ratio_model_is_the_declared_one():
    # the gear system with ratio (x+y)**1000 equals the one with ratio n, n = (x+y)**1000
    def gear(ratio):
        s = lg.System("gear")
        s.torque_source("Ts", "w1"); s.inertia("J1", "w1", value=1.0)
        s.rot_damper("B1", "w1", value=1.0)
        s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), ratio)
        s.inertia("J2", "w2", value=1.0); s.rot_damper("B2", "w2", value=0.5)
        return s
    big = gear("(x+y)**1000").state_model()
    ref = gear("n").state_model()
    x, y, n = sp.symbols("x y n")
    point = {x: sp.Rational(1, 2), y: sp.Rational(13, 25)}  # x + y = 1.02, n = 1.02**1000
    nval = (point[x] + point[y]) ** 1000
    for sym in ("J1", "J2", "B1", "B2", "Omega_J2", "Ts"):
        point[sp.Symbol(sym)] = sp.Rational(3, 7) + len(sym)
    got = big.rhs[0].xreplace(point)
    want = ref.rhs[0].xreplace({n: nval}).xreplace(point)
    assert sp.simplify(got - want) == 0
