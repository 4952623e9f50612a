"""The printed wording (issue 15): the field's words, articles, explained tags,
one name for a source's variable, and dependent storage said in words."""

import re

import sympy as sp

import lineargraph as lg
from lineargraph.cli import main
from lineargraph.core.printing import (TAG_LEGEND, dependent_storage_text, equations_text,
                                       model_latex, model_text)
from lineargraph.teaching.tables import counts_table

from systems import chapter3, rc


def _current_source_inductor():
    s = lg.System("Is-L-R")
    s.current_source("Is", "a")
    s.inductor("L", "a", "b")
    s.resistor("R", "b")
    return s


def test_counts_table_note_uses_the_fields_words():
    note = dict(zip(counts_table(rc()).column("quantity"), counts_table(rc()).column("note")))
    assert "thesis" not in note["separate graphs"]
    assert note["separate graphs"].startswith("connected parts of the linear graph")


def test_generated_docstrings_have_the_article_and_the_readable_name():
    first = {k: getattr(lg.System, k).__doc__.splitlines()[0]
             for k in ("inductor", "inertia", "rot_damper", "mass", "fluid_inertance")}
    assert first["inductor"].startswith("Add an inductor (T-type, electrical)")
    assert first["inertia"].startswith("Add an inertia (A-type, rotational)")
    assert first["rot_damper"].startswith("Add a rotational damper (D-type, rotational)")
    assert first["mass"].startswith("Add a mass ")
    assert first["fluid_inertance"].startswith("Add a fluid inertance ")
    for k in ("capacitor", "spring", "torsional_spring", "damper", "thermal_capacitance"):
        doc = getattr(lg.System, k).__doc__
        assert not re.match(r"Add a [aeiou]", doc), doc.splitlines()[0]


def test_equation_tags_are_explained_where_printed():
    s = chapter3()
    text = equations_text(s.equations())
    lines = text.splitlines()
    assert lines[0] == TAG_LEGEND
    assert "[name] after an equation" in lines[0] and "two-port port" in lines[0]
    assert "[gear_1]" in text  # a two-port port's tag, explained by the legend
    # the CLI prints the same legend above the equations
    s2 = rc()
    eqs = s2.equations()
    assert equations_text(eqs).splitlines()[0] == TAG_LEGEND
    # in LaTeX the tag says in words what it names
    tex = model_latex(s2.state_model(), eqs)
    assert r"\text{law of R}" in tex and r"\text{cut-set of C}" in tex
    assert r"\text{loop of R}" in tex


def test_cli_equations_prints_the_legend(capsys):
    assert main(["equations", "rlc_series"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == TAG_LEGEND


def test_a_sources_variable_is_stated_once_as_its_input():
    s = rc()
    eqs = s.equations()
    text = equations_text(eqs)
    # the compatibility equation uses V_Vs, the state equation Vs: the text says V_Vs = Vs
    assert "V_R = -V_C + V_Vs    [R]" in text
    head, _, tail = text.partition("Sources (each source's variable is its input")
    assert tail and "V_Vs = Vs    [Vs]" in tail
    assert str(s.state_model().rhs[0]).count("Vs") == 1
    # LaTeX: the row that uses V_Vs says V_Vs = Vs after its tag
    tex = model_latex(s.state_model(), eqs)
    row = next(r for r in tex.split(r" \\ ") if r"\text{loop of R}" in r)
    assert row.endswith(r"\text{loop of R}\quad V_{\mathit{Vs}} = \mathit{Vs}")
    # rows without a source variable carry no such note
    row_c = next(r for r in tex.split(r" \\ ") if r"\text{cut-set of C}" in r)
    assert r"\quad" not in row_c


def test_order_zero_names_the_dependent_storage_and_what_sets_it():
    m = _current_source_inductor().state_model()
    assert m.order == 0 and m.tree.dependent == ("L",)
    first = str(m).splitlines()[0]
    assert "states ," not in first
    assert first == ("State model of 'Is-L-R': order 0: no states (L is dependent storage: "
                     "its current is set by the source Is), inputs Is")
    assert model_text(m) == str(m)
    # what sets it is the model's own relation: i_L = Is
    assert m.observed[sp.Symbol("i_L")] == sp.Symbol("Is")


def test_dependent_storage_with_states_is_named_on_its_own_line():
    s = chapter3()
    m = s.state_model(keep_in_tree=["m"])
    lines = str(m).splitlines()
    assert lines[0].endswith("order 2, states i_L, U_m, inputs Vs")
    assert set(m.tree.dependent) == {"J1", "J2"}
    dep = dependent_storage_text(m)
    assert lines[1] == f"  ({dep})"
    assert dep == ("J1 and J2 are dependent storage: their angular velocities are set by "
                   "the state U_m")
    x = m.symbols()
    # the relations behind the words: Omega_J1 = n U_m / rho, Omega_J2 = U_m / rho
    assert sp.simplify(m.observed[x["Omega_J1"]] - x["n"] * x["U_m"] / x["rho"]) == 0
    assert sp.simplify(m.observed[x["Omega_J2"]] - x["U_m"] / x["rho"]) == 0
    # no dependent storage: nothing said
    assert dependent_storage_text(rc().state_model()) == ""


def test_dependent_storage_set_by_different_things_is_said_per_element():
    s = lg.System("two")
    s.current_source("Is", "a"); s.inductor("L1", "a", "b"); s.resistor("R", "b")
    s.voltage_source("Vs", "c"); s.capacitor("C1", "c"); s.resistor("R2", "c")
    s.gyrator("g", ("b", "gnd_e"), ("d", "gnd_e"), 2.0)
    s.capacitor("C2", "d")
    m = s.state_model()
    dep = dependent_storage_text(m)
    assert set(m.tree.dependent) == {"L1", "C1"}
    assert "L1 is dependent storage: its current is set by the source Is" in dep
    assert "C1 is dependent storage: its voltage is set by the source Vs" in dep


def test_markdown_tables_escape_units_and_print_numbers():
    from lineargraph.teaching.tables import element_table

    s = lg.System("shaft")
    s.torque_source("Ts", "w", value=0.1)
    s.rot_damper("B", "w", value=0.5)
    t = element_table(s)
    assert t.rows[0][6] == "0.1"   # a source's number, not sympy's 0.100000000000000
    md = t.to_markdown()
    assert r"| B | rot\_damper" not in md and r"N\*m\*s/rad" in md and r"| N\*m |" in md
    # rendered, the unit reads N*m*s/rad (no emphasis)
    from markdown_it import MarkdownIt

    html = MarkdownIt("commonmark").enable("table").render(md)
    assert "N*m*s/rad" in html and "<em>" not in html


def test_equations_latex_states_the_sources_too():
    from lineargraph.core.printing import equations_latex

    blocks = equations_latex(rc().equations()).splitlines()
    assert len(blocks) == 4 and blocks[2].count("V_{\\mathit{Vs}}") == 1
    assert blocks[3] == r"\begin{aligned}V_{\mathit{Vs}} &= \mathit{Vs}\end{aligned}"
