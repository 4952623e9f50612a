"""Tables of variables, counts and elements (issue 4: thesis' counts)."""

import pytest

import lineargraph as lg
from lineargraph.teaching.tables import Table, counts_table, element_table, variables_table

from systems import chapter3, chapter4


def counts(system, **kw):
    t = counts_table(system, **kw)
    return {q: t.value(q) for q in t.column("quantity")}


def test_chapter3_counts_match_thesis():
    c = counts(chapter3(), keep_in_tree=["m"])
    assert c["order"] == 2
    assert (c["branches"], c["nodes"], c["sources"]) == (15, 9, 1)
    assert c["elemental equations"] == 14
    assert c["continuity equations"] == 5
    assert c["compatibility equations"] == 9
    assert c["separate graphs"] == 3
    # the numbers of equations follow from B, N, N_d, S
    assert c["tree branches"] + c["links"] == c["branches"]


def test_chapter4_counts_match_thesis():
    c = counts(chapter4())
    assert c["order"] == 4
    assert (c["branches"], c["nodes"], c["sources"]) == (22, 13, 3)
    assert c["elemental equations"] == 19
    assert c["continuity equations"] == 7
    assert c["compatibility equations"] == 12
    assert (c["across sources"], c["through sources"]) == (2, 1)


def test_counts_table_agrees_with_variables_counts():
    s = chapter4()
    v = s.variables()
    t = counts_table(s)
    assert t.value("order") == v.counts.order == len(v.states)
    assert t.value("separate graphs") == v.counts.N_d


def test_variables_table_chapter3():
    s = chapter3()
    t = variables_table(s, keep_in_tree=["m"])
    assert len(t.rows) == 15
    rows = {r[0]: r for r in t.rows}
    assert rows["m"][3:] == ("tree", "U_m", "F_m", "U_m")
    assert rows["L"][3:] == ("link", "i_L", "V_L", "i_L")
    assert rows["J1"][6] == rows["J2"][6] == "dependent"
    states = [r[6] for r in t.rows if r[6] not in ("", "dependent")]
    assert states == ["i_L", "U_m"]
    # primary = across of tree branches, through of links
    for r in t.rows:
        assert r[4].startswith(("V_", "U_", "Omega_", "P_")) == (r[3] == "tree")


def test_variables_table_from_state_model():
    m = chapter4().state_model()
    t = variables_table(m)
    assert [r[6] for r in t.rows if r[6] not in ("", "dependent")] == [str(x) for x in m.states]
    with pytest.raises(lg.LineargraphError):
        variables_table(m, keep_in_tree=["m_ac"])


def test_element_table_values_and_units():
    t = element_table(chapter3())
    rows = {r[0]: r for r in t.rows}
    assert rows["R"][6:] == ("0.0788", "ohm")
    assert rows["L"][6:] == ("2.63e-05", "H")
    assert rows["m"][7] == "kg"
    assert rows["J1"][7] == "kg*m^2"
    assert rows["Vs"][6:] == ("12", "V")
    assert rows["motor"][7] == "(V)/(rad/s)"
    t4 = {r[0]: r for r in element_table(chapter4()).rows}
    assert t4["piston"][5:] == ("A", f"{5 * 3.141592653589793 * 0.003 ** 2:.6g}", "m^2")
    assert t4["Fc"][7] == "N" and t4["Ps"][7] == "Pa"


def test_formats():
    t = counts_table(chapter3())
    text, md, tex, html = t.to_text(), t.to_markdown(), t.to_latex(), t._repr_html_()
    assert "compatibility equations" in text and "15" in text
    assert md.splitlines()[2].startswith("| quantity |") and "| branches | B | 15 |" in md
    assert tex.count(r"\\") == len(t.rows) + 1 and r"\begin{tabular}" in tex
    assert html.startswith("<table>") and html.count("<tr>") == len(t.rows) + 1
    assert t._repr_markdown_() == md
    v = variables_table(chapter3()).to_latex()
    assert "$U_{m}$" in v and r"motor\_1" in v


def test_errors():
    s = chapter3()
    with pytest.raises(TypeError, match="bogus"):
        counts_table(s, bogus=1)
    with pytest.raises(lg.LineargraphError, match="no column 'x'"):
        counts_table(s).column("x")
    with pytest.raises(lg.LineargraphError, match="no row 'x'"):
        counts_table(s).value("x")
    assert isinstance(element_table(s), Table)


def test_tracked_states_are_in_the_counts_and_variables_tables():
    # a mass on a spring with its displacement tracked: order 2 (two storage
    # elements), and the model has 3 states
    s = lg.System()
    s.force_source("F", "v"); s.mass("m", "v"); s.spring("k", "v"); s.track("x_m", of="m")
    c = counts_table(s)
    assert (c.value("order"), c.value("tracked states"), c.value("states of the model")) == (2, 1, 3)
    assert c.value("states of the model") == s.state_model().order
    assert variables_table(s).column("state") == ("", "U_m, x_m (tracked)", "F_k")
    # without tracked states the table is as before
    s2 = lg.System(); s2.force_source("F", "v"); s2.mass("m", "v"); s2.spring("k", "v")
    assert "tracked states" not in counts_table(s2).column("quantity")
