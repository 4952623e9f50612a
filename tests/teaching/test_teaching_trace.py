"""Derivation traces and the equivalence check (thesis eqs. 3.84 and 4.89)."""

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.parsing import parse_expr
from lineargraph.teaching.trace import check_equation, derivation, derivations

import systems
from systems import chapter3, chapter4, free_mass

EQ_3_84 = ("-U_m*(n**2*B1 + B2 + rho**2*B)/(rho**2*m + n**2*J1 + J2)"
           " + i_L*(n*Kt*rho)/(rho**2*m + n**2*J1 + J2)")
EQ_4_89 = "(F_K - U_m_ge*(B3 + 1) - Fc + Ps*A)/m_ge"


def zero(e):
    return sp.cancel(sp.together(e)) == 0


def test_trace_of_3_84():
    s = chapter3()
    d = derivation(s, "U_m", keep_in_tree=["m"])
    m = s.state_model(keep_in_tree=["m"])
    x = m.symbols()
    first = d.steps[0]
    assert first.eq.lhs == sp.Symbol("dU_m/dt")
    assert first.eq.rhs == x["F_m"] / x["m"] and "elemental equation of m" in first.reason
    # second step: continuity at the mass, as thesis eq. 3.76 -(F_6 + F_B)/m
    assert "continuity" in d.steps[1].reason
    assert zero(d.steps[1].eq.rhs + (x["F_B"] + x["F_rack_1"]) / x["m"])
    reasons = " | ".join(st.reason for st in d.steps)
    for needed in ("elemental equation of J1 (dependent storage)", "compatibility",
                   "elemental equation of rack", "solve for it (dependent storage)"):
        assert needed in reasons
    thesis = parse_expr(EQ_3_84, symbols=m.symbols())
    assert zero(d.final.rhs - thesis)
    assert zero(d.final.rhs - m.rhs[1])
    # every step is a consequence of the previous one: none is empty
    assert len(d.steps) > 6 and all(st.reason for st in d.steps)


def test_every_state_of_both_chapters_traces_to_its_rhs():
    for s in (chapter3(), chapter4()):
        m = s.state_model()
        ds = derivations(s)
        assert [d.state for d in ds] == list(m.states)
        for d, f in zip(ds, m.rhs):
            assert zero(d.final.rhs - f)
            allowed = set(m.states) | set(m.inputs) | set(m.parameters)
            assert d.final.rhs.free_symbols <= allowed


def test_trace_of_4_89_shows_the_piston():
    d = derivation(chapter4(), "U_m_ge")
    text = d.to_text()
    assert "elemental equation of piston" in text and "source Ps" in text
    tex = d.to_latex()
    assert tex.startswith(r"\begin{aligned}") and r"\text{" in tex


def test_check_accepts_3_84():
    m = chapter3().state_model(keep_in_tree=["m"])
    r = check_equation(m, "U_m", EQ_3_84)
    assert r and r.equivalent and r.differences == ()
    # sympy expressions are accepted too; branch variables are expressed in the states
    r2 = check_equation(m, sp.Symbol("U_m"), parse_expr(EQ_3_84, symbols=m.symbols()))
    assert r2.equivalent


def test_check_rejects_4_89_naming_the_term():
    m = chapter4().state_model()
    r = check_equation(m, "U_m_ge", EQ_4_89)
    assert not r
    assert len(r.differences) == 1
    diff = r.differences[0]
    x = m.symbols()
    assert diff.term == x["U_m_ge"] and diff.kind == "wrong"
    assert zero(diff.derived + (x["B3"] + x["A"] ** 2 * x["Rf"]) / x["m_ge"])
    assert zero(diff.student + (x["B3"] + 1) / x["m_ge"])
    assert "U_m_ge" in r.message and "B3" in r.message


def test_check_reports_missing_and_extra_terms():
    m = chapter4().state_model()
    r = check_equation(m, "U_m_ge", "(F_K - U_m_ge*(B3 + A**2*Rf) + Ps*A + i_L)/m_ge")
    kinds = {str(d.term): d.kind for d in r.differences}
    assert kinds == {"Fc": "missing", "i_L": "extra"}


def test_check_errors():
    m = chapter4().state_model()
    with pytest.raises(lg.ParseError, match="F_k"):
        check_equation(m, "U_m_ge", "F_k/m_ge")
    with pytest.raises(lg.ModelError, match="not a state"):
        check_equation(m, "U_x", "0")
    with pytest.raises(TypeError):
        check_equation(m, "U_m_ge", "0", strict=True)
    with pytest.raises(lg.ModelError, match="pass system="):
        derivation(m, "U_m_ge")


def test_trace_with_algebraic_loop_and_dependent_capacitor():
    s = lg.System("loop")
    s.voltage_source("Vs", "a"); s.resistor("R1", "a", "b"); s.resistor("R2", "b")
    s.capacitor("C1", "b"); s.capacitor("C2", "b", "c"); s.resistor("R3", "c")
    for d, f in zip(derivations(s), s.state_model().rhs):
        assert zero(d.final.rhs - f)


def test_traces_of_many_systems_end_in_the_model():
    nl = free_mass(name="drag")
    nl.nonlinear("drag", "v", domain="translational", through="c*a**3")
    cases = [f() for f in systems.CAUSALITY_SYSTEMS.values()] + [nl]
    for s in cases:
        m = s.state_model()
        for d, f in zip(derivations(s), m.rhs):
            assert zero(d.final.rhs - f), (s.name, d.state)
            assert d.steps[0].reason.startswith("elemental equation of")
