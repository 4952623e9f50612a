"""Property test (issue 12, item 1): names drawn from the other roles' names.

Small random networks whose element names, parameter symbols (``symbol=``),
two-port ratios, nonlinear-law symbols and source-value symbols are drawn
from the names of the other roles (branch variables of the other elements,
inputs, element names, friction parameters), from sympy's reserved names
(``I E S N O Q pi oo beta gamma zeta lambda``...) and from fresh names.  Each
example either raises the package's own error (never a foreign
exception), or derives a model in which every declared parameter is still
a distinct free symbol:

* the model's parameters (with the symbols of the default input signals)
  are exactly the declared parameter symbols, and none of them is a state,
  an input or a branch variable;
* every declared value reaches the model (``StateModel.values``), and the
  RC part obeys its analytic law ``dV_C/dt = (Vs - V_C)/(R C)`` with the
  declared symbols;
* the saved system loads back (through the same checks) to the same model.

Counts: 80 examples by default, 1500 under ``LINEARGRAPH_FULL=1``;
``derandomize=True`` and no example database, so every run draws the same
examples.
"""

import json
import os

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lineargraph as lg
from lineargraph.exceptions import LineargraphError

FULL = os.environ.get("LINEARGRAPH_FULL", "") not in ("", "0")
N_EXAMPLES = 1500 if FULL else 80

COMMON = dict(derandomize=True, database=None, deadline=None, print_blob=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.filter_too_much])

#: element names of the network's roles (the defaults)
ELEMENTS = ["Vs", "R", "C", "Is", "T", "J", "d"]
#: branch variables those elements may get, inputs, friction-like names
BRANCH = [f"{x}_{b}" for x in ("V", "i", "Omega", "T", "U", "F", "P", "Q", "q", "Theta")
          for b in ("R", "C", "J", "d", "Vs", "Is", "T_1", "T_2")]
RESERVED = ["I", "E", "S", "N", "O", "Q", "pi", "oo", "zoo", "nan", "beta", "gamma", "zeta",
            "lambda", "t", "a", "f", "exp", "sin", "Symbol", "T_1", "J_vs", "J_dir"]
FRESH = ["p1", "p2", "p3", "k1", "w0"]
POOL = ELEMENTS + BRANCH + RESERVED + FRESH

name = st.one_of(st.sampled_from(FRESH), st.sampled_from(POOL))
value = st.sampled_from([0.5, 1.0, 2.0, 3.0])


@st.composite
def networks(draw):
    """A list of declarations ``(method, args, kwargs, declared)``:
    ``declared`` maps each parameter symbol the declaration adds to its
    value (None: symbolic)."""
    n = {k: draw(st.sampled_from([k, k, draw(name)])) for k in ELEMENTS}
    sym = {k: draw(st.sampled_from([None, draw(name)])) for k in ("R", "C", "J")}
    calls = []
    amp, w = draw(name), draw(name)
    signal = draw(st.sampled_from([1.0, f"{amp}*sin({w}*t)"]))
    calls.append(("voltage_source", (n["Vs"], "a"), {"value": signal},
                  {} if signal == 1.0 else {x: None for x in (amp, w) if x != "t"}))
    for k, (method, nodes) in {"R": ("resistor", ("a", "b")),
                               "C": ("capacitor", ("b", "gnd_e"))}.items():
        v = draw(value)
        s = sym[k] if sym[k] is not None else n[k]
        calls.append((method, (n[k], *nodes, v), {"symbol": sym[k]}, {s: v}))
    if draw(st.booleans()):  # a current source driving an inertia through a transformer
        ratio, rv = draw(name), draw(value)
        calls.append(("current_source", (n["Is"], "c"), {"value": 1.0}, {}))
        calls.append(("resistor", ("Rc", "c", "gnd_e", 1.0), {}, {"Rc": 1.0}))
        calls.append(("transformer", (n["T"], ("c", "gnd_e"), ("w", "gnd_r"), ratio),
                      {"value": rv}, {ratio: rv}))
        jv = draw(value)
        js = sym["J"] if sym["J"] is not None else n["J"]
        calls.append(("inertia", (n["J"], "w", "gnd_r", jv), {"symbol": sym["J"]}, {js: jv}))
        if draw(st.booleans()):
            k, kv = draw(name), draw(value)
            calls.append(("nonlinear", (n["d"], "w"),
                          {"domain": "rotational", "through": f"{k}*a**3", "values": {k: kv}},
                          {k: kv}))
    return calls


def declare(calls):
    """The system, or the package's own error (any other exception fails)."""
    s = lg.System("names")
    for method, args, kwargs, _ in calls:
        getattr(s, method)(*args, **kwargs)
    return s


#: outcomes of the last run: derived, refused (by error type)
STATS = {}


@settings(max_examples=N_EXAMPLES, **COMMON)
@given(networks())
def _check_network(calls):
    try:
        s = declare(calls)
        m = s.state_model()
    except LineargraphError as exc:
        STATS[type(exc).__name__] = STATS.get(type(exc).__name__, 0) + 1
        return  # the package's own error; anything else fails the test
    STATS["derived"] = STATS.get("derived", 0) + 1
    declared, values = set(), {}
    for _, _, _, d in calls:
        declared |= set(d)
        values.update({k: v for k, v in d.items() if v is not None})
    declared = {sp.Symbol(x) for x in declared}
    signals = set()
    for u in m.input_values.values():
        signals |= getattr(u, "free_symbols", set())
    t = sp.Symbol("t")
    got = (set(m.parameters) | signals) - {t}
    assert got == declared, (got, declared)
    branch_vars = set(m.observed) | set(m.states)
    assert not declared & (branch_vars | set(m.inputs) | {t})
    assert s.parameter_names() == {x.name for x in declared}
    for k, v in values.items():
        assert m.values[k] == v
    # the RC part: dV_C/dt = (Vs - V_C)/(R C), with the declared symbols
    (R,), (C,) = map(sp.Symbol, calls[1][3]), map(sp.Symbol, calls[2][3])
    vc = sp.Symbol(f"V_{calls[2][1][0]}")
    vs = sp.Symbol(calls[0][1][0])
    rhs = m.rhs[m.states.index(vc)]
    assert sp.simplify(rhs - (vs - vc) / (R * C)) == 0
    # a saved copy loads (through the same checks) into the same model
    back = lg.System.from_json(s.to_json()).state_model()
    assert back.rhs == m.rhs and dict(back.values) == dict(m.values)


def test_names_from_other_roles_are_refused_or_stay_distinct():
    STATS.clear()
    _check_network()
    derived = STATS.get("derived", 0)
    print("name-clash property run:", dict(sorted(STATS.items())))
    # the draws reach both outcomes: many networks derive, many clashes are refused
    assert derived >= N_EXAMPLES // 5, STATS
    assert STATS.get("ElementError", 0) >= N_EXAMPLES // 10, STATS


def test_the_issue_reproduction_is_in_the_pool_and_refused():
    assert {"V_C", "Vs", "C"} <= set(POOL)  # the issue's names are drawn
    calls = [("voltage_source", ("Vs", "a"), {"value": 1.0}, {}),
             ("resistor", ("V_C", "a", "b", 2.0), {"symbol": None}, {"V_C": 2.0}),
             ("capacitor", ("C", "b", "gnd_e", 1.0), {"symbol": None}, {"C": 1.0})]
    with pytest.raises(lg.ElementError, match=r"capacitor 'C'.*resistor 'V_C'"):
        declare(calls)
