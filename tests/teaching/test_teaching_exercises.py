"""Exercises with automatic feedback (issue 15): each generated exercise accepts
its own solution and names the wrong term of a planted mistake; the student's
and the teacher's notebooks execute clean."""

import os

import nbformat
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.cli import main
from lineargraph.core.parsing import expr_text
from lineargraph.teaching.exercises import (WHAT, Exercise, Feedback, exercise, exercises,
                                            write_notebook)

from helpers import one_error_line
from systems import piston_system

#: RLC, mass-spring-damper, a gear train, the DC motor (built-in model files)
#: and a two-port built here (a piston: a gyrator between two domains).
SYSTEMS = ["rlc_series", "mass_spring_damper", "gear_train", "dc_motor_rack_pinion", "piston"]


def _system(name):
    return piston_system() if name == "piston" else lg.load_model(name)


def _monomials(ex, system):
    """The solution's right-hand side as {monomial in the variables: coefficient},
    collected by sympy (the variables: every symbol that is not a parameter)."""
    params = set(system.state_model().parameters)
    rhs = sp.expand(ex.solution.rhs)
    gens = sorted(rhs.free_symbols - params, key=str)
    parts = sp.collect(rhs, gens, evaluate=False)
    return {m: sp.cancel(c) for m, c in parts.items() if m != 1}, gens


def _answer(ex, rhs):
    return f"{expr_text(ex.solution.lhs)} = {expr_text(rhs)}"


def _inputs_of(system):
    return {e.eq.lhs: e.eq.rhs for e in system.equations().sources}


@pytest.mark.parametrize("name", SYSTEMS)
def test_every_exercise_accepts_its_solution_and_names_a_planted_mistake(name):
    system = _system(name)
    exs = exercises(system)
    model, eqs = system.state_model(), system.equations()
    # one exercise per state, elemental equation, tree branch (but across sources), link
    assert len(exs) == model.order + len(eqs.elemental) + len(eqs.continuity) \
        + len(eqs.compatibility)
    assert {e.what for e in exs} <= set(WHAT)
    src = _inputs_of(system)
    planted = 0
    for ex in exs:
        ok = ex.check(ex.solution_text)
        assert ok and ok.correct and ok.message.startswith("right: "), (ex.title, ok.message)
        assert ex.check(ex.solution) and ex.check(ex.solution.rhs)
        terms, gens = _monomials(ex, system)
        if not terms:
            continue
        rhs = sp.expand(ex.solution.rhs)
        for m, c in terms.items():
            shown = m.xreplace(src)   # a source's variable is read as its input
            # a wrong coefficient (doubled), a missing term, a wrong sign
            for kind, wrong in (("wrong", rhs + c * m), ("missing", rhs - c * m),
                                ("sign", rhs - 2 * c * m)):
                fb = ex.check(_answer(ex, wrong))
                assert not fb and not fb.correct, (ex.title, kind)
                diffs = fb.check.differences
                assert [(d.term, d.kind) for d in diffs] == [(shown, kind)], \
                    (ex.title, kind, fb.message)
                assert str(shown) in fb.message
                word = {"wrong": "the coefficient of", "missing": "is missing",
                        "sign": "the sign of the term in"}[kind]
                assert word in fb.message
                planted += 1
        # an extra term: a variable of the equation set that the solution does not use
        others = sorted(set(eqs.variables.across.values()) - set(gens) - set(src)
                        - {ex.solution.lhs}, key=str)
        if ex.what != "state equation" and others:
            extra = others[0]
            fb = ex.check(_answer(ex, rhs + extra))
            assert [(d.term, d.kind) for d in fb.check.differences] == [(extra, "extra")]
            assert "should not be there" in fb.message and str(extra) in fb.message
    assert planted >= 3 * len(exs) // 2


def test_a_state_equation_mistake_names_the_term_as_the_issue_asks():
    ex = exercise("rlc_series", "state equation", "i_L")
    sol = ex.solution.rhs
    x = {s.name: s for s in sol.free_symbols}
    # the derived equation, written independently: L di/dt = Vs - R i - V_C
    assert sp.simplify(sol - (x["Vs"] - x["R"] * x["i_L"] - x["V_C"]) / x["L"]) == 0
    fb = ex.check("(Vs - R*i_L - V_C)/(2*L) + Vs/(2*L)")
    assert not fb
    msgs = [str(d) for d in fb.check.differences]
    assert "the coefficient of i_L is wrong: derived -R/L, given -R/(2*L)" in msgs
    assert "the coefficient of V_C is wrong: derived -1/L, given -1/(2*L)" in msgs
    assert fb.hint == ex.hints[0] and "hint: " in str(fb)
    # a branch variable left in the answer is expressed in the states
    assert ex.check("(V_Vs - V_R - V_C)/L")


def test_an_answer_that_cannot_be_read_is_feedback_not_a_traceback():
    ex = exercise("rlc_series", "state equation", "i_L")
    fb = ex.check("(Vs - R*iL)/L")
    assert not fb and fb.check is None
    assert "could not be read" in fb.message and "'iL'" in fb.message and "'i_L'" in fb.message
    assert "no answer yet" in ex.check("...").message
    assert "could not be read" in ex.check("di_L/dt = = 1").message
    with pytest.raises(lg.ArgumentError, match="answer"):
        ex.check()


def test_two_port_elemental_exercises_are_per_port():
    s = lg.load_model("gear_train")
    tr = [name for name, el in s.elements.items() if el.kind.name == "transformer"][0]
    ports = s.elements[tr].branches
    exs = exercises(s, "elemental", targets=list(ports))
    assert [e.target for e in exs] == list(ports)
    # port 1: a1 = N a2; port 2: f2 = -N f1 (the transformer's law, thesis' convention)
    n = sp.Symbol(str(s.elements[tr].param))
    v = s.equations().variables
    assert sp.simplify(exs[0].solution.rhs - n * v.across[ports[1]]) == 0
    assert exs[0].solution.lhs == v.across[ports[0]]
    assert sp.simplify(exs[1].solution.rhs + n * v.through[ports[0]]) == 0
    with pytest.raises(lg.ModelError, match=f"one per port: give the port, '{ports[0]}'"):
        exercise(s, "elemental", tr)


def test_exercise_errors_name_what_is_wrong():
    with pytest.raises(lg.ArgumentError, match="'kinetic'"):
        exercises("rlc_series", "kinetic")
    with pytest.raises(lg.ModelError, match="'R' is not a state"):
        exercise("rlc_series", "state equation", "R")
    with pytest.raises(lg.ModelError, match="'Vs' has no continuity equation"):
        exercise("rlc_series", "continuity", "Vs")
    with pytest.raises(lg.ArgumentError, match="'nope'"):
        exercises("rlc_series", targets=["nope"])
    with pytest.raises(lg.ArgumentError, match="System, a model file"):
        exercises(3)
    with pytest.raises(lg.ArgumentError, match="non-empty"):
        write_notebook([], "x.ipynb")


def test_exercise_displays_in_jupyter():
    ex = exercise("mass_spring_damper", "state equation", "U_m")
    md = ex._repr_markdown_()
    assert md.startswith(f"### {ex.title}") and "<details><summary>hint 1</summary>" in md
    assert ex.solution_text not in md   # the solution stays hidden
    assert ex.solution_text in ex.to_markdown(solution=True)
    assert "<h3>" in ex._repr_html_()
    fb = ex.check("0")
    assert isinstance(fb, Feedback) and fb._repr_markdown_().startswith("**not yet**")
    assert ex.check(ex.solution_text)._repr_markdown_().startswith("**right**")
    assert isinstance(ex, Exercise)
    with pytest.raises(Exception):
        ex.title = "changed"   # frozen


def _execute(path):
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": os.path.dirname(path)}}).execute()
    return nb


def _check_outputs(nb):
    out = []
    for c in nb.cells:
        if c.cell_type == "code" and "check" in c.metadata.get("tags", []):
            assert len(c.outputs) == 1 and c.outputs[0].output_type == "execute_result", c.outputs
            out.append(c.outputs[0].data["text/plain"])
    return out


@pytest.mark.parametrize("name", ["rlc_series", "piston"])
def test_generated_notebooks_execute_clean(tmp_path, name):
    system = _system(name)
    source = system if name == "piston" else name   # a System is written into the notebook
    exs = exercises(source)
    student = write_notebook(exs, tmp_path / f"{name}.ipynb")
    teacher = write_notebook(exs, tmp_path / f"{name}_solutions.ipynb", solutions=True)
    raw = nbformat.read(student, as_version=4)
    # the student's copy holds no solution
    text = "\n".join(c.source for c in raw.cells)
    for e in exs:
        assert e.solution_text not in text
    answers = [c for c in raw.cells if "answer" in c.metadata.get("tags", [])]
    assert len(answers) == len(exs) and all(c.source.startswith('answer = "..."') for c in answers)
    nb = _execute(student)
    outs = _check_outputs(nb)
    assert len(outs) == len(exs) and all(o.startswith("no answer yet") for o in outs)
    nb = _execute(teacher)
    sols = [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
    assert len(sols) == len(exs)
    assert all(c.metadata["jupyter"]["source_hidden"] is True for c in sols)
    outs = _check_outputs(nb)
    assert len(outs) == len(exs) and all(o.startswith("right: ") for o in outs), outs


def test_cli_exercises_writes_the_notebooks(tmp_path, capsys):
    out = tmp_path / "ex"
    assert main(["exercises", "mass_spring_damper", "-o", str(out), "--solutions",
                 "--what", "state equation", "--what", "elemental"]) == 0
    printed = capsys.readouterr().out.split()
    student = out / "mass_spring_damper_exercises.ipynb"
    teacher = out / "mass_spring_damper_solutions.ipynb"
    assert str(student) in printed and str(teacher) in printed
    nb = nbformat.read(student, as_version=4)
    want = exercises("mass_spring_damper", ("state equation", "elemental"))
    checks = [c.source for c in nb.cells if "check" in c.metadata.get("tags", [])]
    assert checks == [f"ex = exercise(SYSTEM_0, {e.what!r}, {e.target!r})\nex.check(answer)"
                      for e in want]
    assert "lg.load_model('mass_spring_damper')" in nb.cells[1].source
    # without --solutions only the student's copy
    assert main(["exercises", "rlc_series", "-o", str(tmp_path / "s")]) == 0
    assert os.listdir(tmp_path / "s") == ["rlc_series_exercises.ipynb"]


def test_cli_exercises_errors_are_one_line(tmp_path, capsys):
    f = tmp_path / "file.txt"
    f.write_text("x")
    assert main(["exercises", "rlc_series", "-o", str(f)]) == 2
    one_error_line(capsys, "-o", "file.txt")
    assert main(["exercises", "no_such_model", "-o", str(tmp_path)]) == 2
    one_error_line(capsys, "no_such_model")


def test_check_equation_checks_the_other_equations_from_any_source():
    from lineargraph.teaching.trace import check_equation

    s = piston_system()
    m, eqs = s.state_model(), s.equations()
    # the piston's law at port 1 (a gyrator of modulus 1/A): U = Q/A, written Q = A U
    for src, kw in ((s, {}), (eqs, {}), (m, {"system": s})):
        r = check_equation(src, "pst_1", "Q_pst_2 = A*U_pst_1", what="elemental", **kw)
        assert r, r.message
    # port 2: P = -F/A; port 1's law given for it does not contain P_pst_2
    r = check_equation(s, "pst_2", "Q_pst_2 = A*U_pst_1", what="elemental")
    assert [d.kind for d in r.differences] == ["absent"]
    assert "P_pst_2 does not appear in the answer" in r.message
    with pytest.raises(lg.ModelError, match="pass system="):
        check_equation(m, "pst_1", "Q_pst_2 = A*U_pst_1", what="elemental")
    with pytest.raises(lg.ArgumentError, match="'loop'"):
        check_equation(s, "b", "0", what="loop")
    # the damper's law with the mass's velocity for its own: F_b = b U_b
    r = check_equation(s, "b", "U_m = F_b/b", what="elemental")
    assert not r and [(str(d.term), d.kind) for d in r.differences] == [("U_b", "missing"),
                                                                       ("U_m", "extra")]
