"""Property test: expressions near the size limits (issue 12 items 5 and the fuzzing).

Hypothesis draws laws, transformer ratios and source values built near
the parser's limits (:data:`~lineargraph.core.parsing.MAX_EXPONENT`) and
the expansion bound (:data:`~lineargraph.core.parsing.MAX_EXPANDED_TERMS`,
counted by :func:`~lineargraph.core.parsing.expanded_terms`): powers of
sums, products of such powers and sums of fractions, each just under or
just over the limit.  Just under, the system derives and the model agrees
numerically with the declared expression evaluated directly; just over,
declaring it (and loading it from a saved file) raises the package's
``ParseError`` naming the element.

Same conventions as ``test_oracle_properties.py``: ``derandomize=True``,
no example database; 25 examples by default, 300 with
``LINEARGRAPH_FULL=1``.  The work of an example is bounded by
construction (every expression is at most one step past a limit, and
the derivation never expands above the bound); an alarm of
:data:`EXAMPLE_LIMIT` seconds is only a guard against a hang.
"""

import contextlib
import json
import math
import os
import signal

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lineargraph as lg
from lineargraph.core.parsing import MAX_EXPANDED_TERMS, MAX_EXPONENT, expanded_terms
from lineargraph.exceptions import ParseError

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")
N = 300 if FULL else 25
EXAMPLE_LIMIT = 300

COMMON = dict(derandomize=True, database=None, deadline=None, max_examples=N,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


class _Timeout(BaseException):
    pass


@contextlib.contextmanager
def _guard():
    def alarm(signum, frame):
        raise _Timeout()
    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(EXAMPLE_LIMIT)
    try:
        yield
    except _Timeout:
        pytest.fail(f"an example ran longer than {EXAMPLE_LIMIT} s")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _count(k, n):
    return math.comb(n + k - 1, k - 1)


def _edge_exponent(k, over):
    """The largest n with C(n+k-1, k-1) <= limit (under), or that plus one
    (over), within the exponent limit."""
    n = 1
    while n < MAX_EXPONENT and _count(k, n + 1) <= MAX_EXPANDED_TERMS:
        n += 1
    return n + 1 if over else n


@st.composite
def near_limit(draw, var):
    """``(text, over, names)``: an expression of ``var`` and parameters
    ``c0, c1, ...`` whose expanded size is just under or just over the
    bound, or whose exponent is at the parser's limit."""
    over = draw(st.booleans())
    family = draw(st.sampled_from(["power", "product", "fraction", "exponent"]))
    if family == "exponent":
        n = MAX_EXPONENT + (1 if over else 0)
        return f"c0*{var}**{n} + c1", over, ["c0", "c1"]
    if family == "power":
        k = draw(st.integers(2, 5))
        names = [f"c{i}" for i in range(k - 1)]
        n = _edge_exponent(k, over)
        if n > MAX_EXPONENT:  # k = 2: only the exponent limit is reachable
            return f"({var} + c0)**{MAX_EXPONENT + (1 if over else 0)}", over, ["c0"]
        return f"({' + '.join([var] + names)})**{n}", over, names
    if family == "product":
        # (var + c0)**n1 * (var + c1 + c2)**n2: (n1 + 1) * C(n2 + 2, 2) terms
        n2 = draw(st.integers(2, 12))
        per = _count(3, n2)
        n1 = MAX_EXPANDED_TERMS // per - 1 + (1 if over else 0)
        if n1 < 1:
            n1, over = 1, (2 * per > MAX_EXPANDED_TERMS)
        text = f"(({var} + c0)**{n1})*(({var} + c1 + c2)**{n2})"
        return text, over, ["c0", "c1", "c2"]
    # fraction: a sum of m fractions with distinct two-term denominators:
    # numerator m * 2**(m-1) terms, denominator 2**m
    m = 1
    while (m + 1) * 2 ** m + 2 ** (m + 1) <= MAX_EXPANDED_TERMS:
        m += 1
    m = m + 1 if over else m
    names = [f"c{i}" for i in range(m)]
    text = " + ".join(f"{var}/({var} + {c})" for c in names) + " + " + var
    return text, over, names


def _check_bound(text, over):
    """The drawn expression is on the side of the limit it was drawn for."""
    e = sp.sympify(text)
    exps = [abs(int(p.exp)) for p in e.atoms(sp.Pow) if p.exp.is_Integer]
    past = max(exps, default=0) > MAX_EXPONENT or expanded_terms(e) > MAX_EXPANDED_TERMS
    assert past == over, (text, expanded_terms(e))
    return e


def _values(names):
    return {c: 0.05 + 0.01 * i for i, c in enumerate(names)}


def _law_system(law, names):
    s = lg.System("law")
    s.current_source("Is", "a", value=1.0)
    s.nonlinear("Rn", "a", domain="electrical", through=law, values=_values(names))
    s.capacitor("C", "a", value=2.0)
    return s


def _ratio_system(ratio, names):
    s = lg.System("ratio")
    s.torque_source("Ts", "w1", value=1.0)
    s.inertia("J1", "w1", value=1.0)
    s.rot_damper("B1", "w1", value=1.0)
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), ratio)
    s.set_values(**_values(names))
    s.inertia("J2", "w2", value=1.0)
    s.rot_damper("B2", "w2", value=0.5)
    return s


def _value_system(value, names):
    s = lg.System("value")
    s.voltage_source("Vs", "a", value=value)
    s.resistor("R", "a", "b", 1.0)
    s.capacitor("C", "b", value=1.0)
    s.set_values(**_values(names))
    return s


def _saved_refused(build_ok, field, text, element):
    """The same expression written into a saved file is refused on load."""
    d = json.loads(build_ok.to_json())
    for link in d["links"]:
        if link["element"] == element and field in link:
            link[field] = text
    with pytest.raises(ParseError, match=rf"element {element!r}"):
        lg.System.from_json(json.dumps(d))


@settings(**COMMON)
@given(near_limit("a"))
def test_laws_near_the_limits(case):
    text, over, names = case
    e = _check_bound(text, over)
    with _guard():
        if over:
            with pytest.raises(ParseError, match=r"element 'Rn' law"):
                _law_system(text, names)
            _saved_refused(_law_system("a*c0", ["c0"]), "law_expr", text, "Rn")
            return
        m = _law_system(text, names).state_model()
        (rhs,) = m.rhs
        V = sp.Symbol("V_C")
        vals = {sp.Symbol(k): v for k, v in _values(names).items()}
        for v in (0.1, 0.2):
            # dV/dt = (Is - f(V)) / C with f the declared law evaluated directly
            want = (1.0 - float(e.xreplace({sp.Symbol("a"): v, **vals}))) / 2.0
            got = float(rhs.xreplace({V: v, sp.Symbol("Is"): 1.0, sp.Symbol("C"): 2.0, **vals}))
            assert got == pytest.approx(want, rel=1e-9, abs=1e-12)


@settings(**COMMON)
@given(near_limit("x"))
def test_ratios_near_the_limits(case):
    text, over, names = case
    e = _check_bound(text, over)
    with _guard():
        if over:
            with pytest.raises(ParseError, match=r"element 'gear'"):
                _ratio_system(text, names)
            ok = _ratio_system("x*c0", ["c0"])
            _saved_refused(ok, "param", text, "gear")
            return
        m = _ratio_system(text, names).state_model()
        # reference: the same system with a plain ratio n, n the declared ratio's value
        ref = _ratio_system("n", [])
        ref.set_values(n=1.0)
        (r,) = ref.state_model().rhs
        (rhs,) = m.rhs
        x = 0.3
        vals = {sp.Symbol(k): v for k, v in _values(names).items()}
        n = float(e.xreplace({sp.Symbol("x"): x, **vals}))
        point = {sp.Symbol("J1"): 1.0, sp.Symbol("J2"): 1.0, sp.Symbol("B1"): 1.0,
                 sp.Symbol("B2"): 0.5, sp.Symbol("Omega_J2"): 0.7, sp.Symbol("Ts"): 1.0}
        want = float(r.xreplace({**point, sp.Symbol("n"): n}))
        got = float(rhs.xreplace({**point, sp.Symbol("x"): x, **vals}))
        assert got == pytest.approx(want, rel=1e-9, abs=1e-12)


@settings(**COMMON)
@given(near_limit("t"))
def test_source_values_near_the_limits(case):
    text, over, names = case
    e = _check_bound(text, over)
    with _guard():
        if over:
            with pytest.raises(ParseError, match=r"source 'Vs' value"):
                _value_system(text, names)
            _saved_refused(_value_system("t*c0", ["c0"]), "value", text, "Vs")
            return
        s = _value_system(text, names)
        m = s.state_model()
        vals = {sp.Symbol(k): v for k, v in _values(names).items()}
        got = m.input_values["Vs"]
        for tv in (0.1, 0.2):
            assert float(sp.sympify(got).xreplace({lg.t: tv, **vals})) == pytest.approx(
                float(e.xreplace({sp.Symbol("t"): tv, **vals})), rel=1e-12)
