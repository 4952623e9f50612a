"""Exercises with automatic feedback, and student notebooks made from them.

An :class:`Exercise` asks for one equation of a system: the state equation
of a state, or the elemental, continuity or compatibility equation of a
branch.  Its solution is derived (hidden from the student), and
:meth:`Exercise.check` compares an answer with it by
:func:`lineargraph.teaching.trace.check_equation`, naming the term that is
wrong, missing or extra, or whose sign is wrong.  :func:`exercises` makes
the exercises of any model; :func:`write_notebook` writes them as a
notebook for students (an answer cell and a check cell each) or, with
``solutions=True``, the teacher's copy with the answers filled in.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> ex = exercise(s, "state equation", "V_C")
>>> ex.solution
Eq(dV_C/dt, -V_C/(C*R) + Vs/(C*R))
>>> print(ex.check("(Vs + V_C)/(R*C)"))
wrong: dV_C/dt: not equivalent; the sign of the term in V_C is wrong: derived -1/(C*R), given 1/(C*R)
hint: start from the elemental equation of C: dV_C/dt = i_C/C
>>> bool(ex.check("dV_C/dt = (Vs - V_C)/(R*C)"))
True
"""

import os
from dataclasses import dataclass
from functools import cached_property

import sympy as sp

from .._api import checked_arguments, require_extra
from ..core.classification import derivative_symbol
from ..core.io import load_model
from ..core.parsing import expr_text
from ..core.printing import kind_phrase
from ..core.system import System
from ..exceptions import ArgumentError, ModelError, ParseError
from .tables import element_table
from .trace import WHAT, branch_equation, check_equation, derivation

__all__ = ["Exercise", "Feedback", "exercise", "exercises", "write_notebook", "WHAT"]

#: The text of an answer cell not yet filled in.
PLACEHOLDER = "..."


@dataclass(frozen=True, eq=False)
class Feedback:
    """What :meth:`Exercise.check` says about an answer; truthy when right.

    Attributes
    ----------
    correct : bool
    message : str
        ``right: ...`` or ``wrong: ...`` naming the terms that differ, or why
        the answer could not be read.
    check : EquationCheck or None
        The comparison (None when the answer could not be read).
    hint : str or None
        The exercise's first hint, given with a wrong answer.
    """

    correct: bool
    message: str
    check: object = None
    hint: str = None

    def __bool__(self):
        return self.correct

    def __str__(self):
        return self.message + (f"\nhint: {self.hint}" if self.hint else "")

    __repr__ = __str__

    def _repr_markdown_(self):
        mark = "**right**" if self.correct else "**not yet**"
        text = self.message.split(": ", 1)[-1]
        out = f"{mark}: {_md_escape(text)}"
        if self.hint:
            out += f"\n\n*hint*: {_md_escape(self.hint)}"
        return out


def _md_escape(text):
    return str(text).replace("*", r"\*").replace("_", r"\_")


def _html_escape(text):
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


@dataclass(frozen=True, eq=False)
class Exercise:
    """One equation to derive, with its hidden solution.

    Attributes
    ----------
    title : str
    task : str
        The task, in Markdown.
    system : str or lineargraph.System
        The model: a built-in model's name, a model file, or a System.
    what : str
        One of :data:`WHAT`: ``"state equation"``, ``"elemental"``,
        ``"continuity"``, ``"compatibility"``.
    target : str
        The state (``"V_C"``) or the branch whose equation is asked for.
    solution : sympy.Eq
        The derived equation.
    hints : tuple of str
        Hints, the first given with a wrong answer.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    >>> ex = exercise(s, "continuity", "m")
    >>> ex.solution_text
    'F_m = F_F - F_b'
    >>> print(ex.check("F_m = F_F"))
    wrong: continuity equation of m (F_m = ...): not equivalent; the term in F_b is missing: derived coefficient -1
    hint: the cut-set of tree branch m contains the links F, b
    """

    title: str
    task: str
    system: object
    what: str
    target: str
    solution: sp.Eq
    hints: tuple = ()

    @cached_property
    def _system(self):
        return self.system if isinstance(self.system, System) else load_model(self.system)

    @property
    def solution_text(self):
        """The solution as an answer would be written (``"dV_C/dt = ..."``)."""
        return f"{expr_text(self.solution.lhs)} = {expr_text(self.solution.rhs)}"

    @checked_arguments
    def check(self, answer):
        """Compare ``answer`` with the derived equation.

        Parameters
        ----------
        answer : str or sympy.Expr or sympy.Eq
            The equation (``"dV_C/dt = ..."``, ``"V_R = R*i_R"``) or its
            right-hand side, in the model's names.

        Returns
        -------
        Feedback
            Truthy when the answer is equivalent; otherwise its message
            names the terms that differ (or why the answer could not be
            read: an unknown name, a syntax error), with the first hint.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
        >>> ex = exercise(s, "elemental", "R")
        >>> ex.check("i_R = V_R/R").correct, ex.check("...").message
        (True, 'no answer yet: write the equation in answer = "..."')
        """
        hint = self.hints[0] if self.hints else None
        if isinstance(answer, str) and answer.strip() in ("", PLACEHOLDER):
            return Feedback(False, 'no answer yet: write the equation in answer = "..."')
        try:
            r = check_equation(self._system, self.target, answer, what=self.what)
        except ParseError as exc:
            return Feedback(False, f"your answer could not be read: {exc}", None, hint)
        if r:
            return Feedback(True, f"right: {r.message}", r)
        return Feedback(False, f"wrong: {r.message}", r, hint)

    def to_markdown(self, solution=False):
        """The title, the task and the hints (folded) in Markdown; with
        ``solution``, the solution too."""
        out = [f"### {self.title}", "", self.task]
        for i, h in enumerate(self.hints, 1):
            out += ["", f"<details><summary>hint {i}</summary>\n\n{_md_escape(h)}\n\n</details>"]
        if solution:
            out += ["", f"*solution*: `{self.solution_text}`"]
        return "\n".join(out)

    def _repr_markdown_(self):
        return self.to_markdown()

    def _repr_html_(self):
        hints = "".join(f"<details><summary>hint {i}</summary>{_html_escape(h)}</details>"
                        for i, h in enumerate(self.hints, 1))
        task = _html_escape(self.task).replace("`", "")
        return f"<h3>{_html_escape(self.title)}</h3><p>{task}</p>{hints}"

    def __str__(self):
        return f"{self.title}\n{self.task}"


def _as_system(system):
    if isinstance(system, System):
        return system
    if isinstance(system, (str, os.PathLike)):
        return load_model(system)
    raise ArgumentError(f"exercises(): system must be a System, a model file or a built-in "
                        f"model's name, got {type(system).__name__}")


def _names(items):
    return ", ".join(f"`{x}`" for x in items) or "none"


def _state_exercise(system, model, target):
    d = derivation(system, target)
    x = d.state
    i = list(model.states).index(x)
    b = model.state_branches[i]
    task = (f"Derive the state equation of `{x}`, the state of {b}: write "
            f"`d{x}/dt = ...` in the states ({_names(model.states)}), the inputs "
            f"({_names(model.inputs)}) and the parameters ({_names(model.parameters)}).")
    steps = list(dict.fromkeys(st.reason.split(":", 1)[0] for st in d.steps[1:-1]
                               if not st.reason.startswith(("d/dt", "collect"))))
    hints = [f"start from the {d.steps[0].reason}: {sp.sstr(d.steps[0].eq.lhs)} = "
             f"{sp.sstr(d.steps[0].eq.rhs)}"]
    if steps:
        hints.append("then substitute, in turn: " + "; ".join(steps[:4])
                     + ("; ..." if len(steps) > 4 else ""))
    if any("dependent storage" in st.reason for st in d.steps):
        hints.append(f"dependent storage: d{x}/dt comes back on the right; collect it on the "
                     "left and solve for it")
    return Exercise(f"{system.name}: the state equation of {x}", task, None, "state equation",
                    str(x), model.equations[i], tuple(hints))


def _branch_exercise(system, eqs, what, target):
    e = branch_equation(eqs, what, target)
    subject = e.eq.lhs
    tree = eqs.tree
    if what == "elemental":
        el = system.elements[e.source]
        kind = kind_phrase(el.kind.name)
        port = "" if target == e.source else f"port {target} of "
        task = (f"Write the elemental equation of {port}`{e.source}` ({kind}) that gives "
                f"`{subject}`.")
        ports = ("" if len(el.branches) == 1 else
                 f" with port 1 {el.branches[0]} and port 2 {el.branches[1]}")
        hints = (f"{e.source} is {kind}{ports}: {el.kind.description}",)
    elif what == "continuity":
        links = [b for b, _ in tree.cutsets[target]]
        task = (f"Write the continuity equation of the cut-set of tree branch `{target}`: "
                f"`{subject}` in the through variables of the links it cuts.")
        hints = (f"the cut-set of tree branch {target} contains the links {', '.join(links)}",)
    else:
        branches = [b for b, _ in tree.loops[target]]
        task = (f"Write the compatibility equation of the loop of link `{target}`: "
                f"`{subject}` in the across variables of the tree branches of the loop.")
        hints = (f"the loop of link {target} closes through the tree branches "
                 f"{', '.join(branches)}",)
    sources = [f"{s.eq.lhs} = {s.eq.rhs}" for s in eqs.sources
               if s.eq.lhs in e.eq.rhs.free_symbols]
    if sources:
        task += " A source's variable may be written as its input (" + ", ".join(sources) + ")."
    word = {"elemental": "the elemental equation", "continuity": "the continuity equation",
            "compatibility": "the compatibility equation"}[what]
    return Exercise(f"{system.name}: {word} of {target}", task, None, what, str(target),
                    e.eq, hints)


def _targets(system, model, eqs, what):
    if what == "state equation":
        return [str(x) for x in model.states]
    owner = {}
    for b in eqs.variables.across:
        for z in (eqs.variables.across[b], eqs.variables.through[b]):
            owner[z] = owner[derivative_symbol(z)] = b
    group = {"elemental": eqs.elemental, "continuity": eqs.continuity,
             "compatibility": eqs.compatibility}[what]
    if what == "elemental":
        return [owner.get(e.eq.lhs, e.source) for e in group]
    return [e.source for e in group]


@checked_arguments
def exercise(system, what, target):
    """One exercise: the equation of kind ``what`` of ``target``.

    Parameters
    ----------
    system : lineargraph.System or str
        A System, a model file or a built-in model's name.
    what : str
        One of :data:`WHAT`.
    target : str
        The state for ``"state equation"``; an element or a two-port's port
        (``"gear_1"``) for ``"elemental"``; a tree branch for
        ``"continuity"``; a link for ``"compatibility"``.

    Returns
    -------
    Exercise

    Raises
    ------
    ArgumentError
        If ``what`` is not one of :data:`WHAT`.
    ModelError
        If ``target`` has no such equation (the message lists those that do).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
    >>> exercise(s, "compatibility", "R").solution
    Eq(V_R, V_Vs)
    """
    s = _as_system(system)
    if what not in WHAT:
        raise ArgumentError(f"exercise(): what={what!r} is not one of "
                            + ", ".join(map(repr, WHAT)))
    if what == "state equation":
        model = s.state_model()
        names = [str(x) for x in model.states] + list(model.state_branches)
        if str(target) not in names:
            raise ModelError(f"exercise(): {target!r} is not a state of {s.name!r}; states: "
                             + (", ".join(map(str, model.states)) or "none"))
        ex = _state_exercise(s, model, str(target))
    else:
        ex = _branch_exercise(s, s.equations(), what, str(target))
    return _with_system(ex, system, s)


def _with_system(ex, system, loaded):
    """``ex`` for ``system`` (as given: a name, a file or a System), with the
    System already loaded kept (not loaded again by :meth:`Exercise.check`)."""
    out = Exercise(ex.title, ex.task, system, ex.what, ex.target, ex.solution, ex.hints)
    out.__dict__["_system"] = loaded
    return out


@checked_arguments
def exercises(system, what=WHAT, *, targets=None):
    """The exercises of a model: every equation of the kinds ``what``.

    How a teacher makes exercises from any model: one exercise per state
    equation, elemental equation (per element, per port of a two-port),
    continuity equation (per tree branch) and compatibility equation (per
    link), each with its derived solution and hints.

    Parameters
    ----------
    system : lineargraph.System or str
        A System, a model file or a built-in model's name.
    what : str or sequence of str
        Kinds from :data:`WHAT` (default: all, in that order).
    targets : sequence of str, optional
        Only the exercises of these states and branches.

    Returns
    -------
    list of Exercise

    Raises
    ------
    ArgumentError
        If a kind is not one of :data:`WHAT`, or a target has none of the
        equations asked for.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> [(e.what, e.target) for e in exercises(s)]  # doctest: +NORMALIZE_WHITESPACE
    [('state equation', 'V_C'), ('elemental', 'R'), ('elemental', 'C'),
     ('continuity', 'C'), ('compatibility', 'R')]
    >>> [e.target for e in exercises(s, "elemental", targets=["C"])]
    ['C']
    """
    kinds = (what,) if isinstance(what, str) else tuple(what)
    for k in kinds:
        if k not in WHAT:
            raise ArgumentError(f"exercises(): what={k!r} is not one of "
                                + ", ".join(map(repr, WHAT)))
    s = _as_system(system)
    model, eqs = s.state_model(), s.equations()
    wanted = None if targets is None else [str(t) for t in targets]
    out, seen = [], set()
    for k in kinds:
        for t in _targets(s, model, eqs, k):
            if wanted is not None and t not in wanted:
                continue
            seen.add(t)
            out.append(_with_system(exercise(s, k, t), system, s))
    missing = [t for t in wanted or () if t not in seen]
    if missing:
        raise ArgumentError(f"exercises(): {', '.join(map(repr, missing))} has no "
                            f"{' or '.join(kinds)} equation in {s.name!r}")
    return out


def _system_source(system):
    """Python code that makes the system of an exercise in a notebook."""
    if isinstance(system, System):
        return f"lg.System.from_json({system.to_json()!r})"
    text = os.fspath(system)
    if os.path.exists(text):
        text = os.path.abspath(text)
    return f"lg.load_model({text!r})"


@checked_arguments
def write_notebook(exercises, path, *, solutions=False):
    """Write ``exercises`` as a Jupyter notebook.

    The student's notebook has, for each exercise, its task (Markdown, the
    hints folded), an answer cell ``answer = "..."`` to fill in and a check
    cell ``ex.check(answer)`` that shows the feedback.  With
    ``solutions=True`` it is the teacher's copy: each answer cell holds the
    solution, its source hidden (cell metadata ``jupyter.source_hidden``).
    The notebook rebuilds each exercise with :func:`exercise` (the solution
    is derived when it runs, never written into the student's copy).

    Parameters
    ----------
    exercises : sequence of Exercise
    path : str or os.PathLike
        The ``.ipynb`` file to write.
    solutions : bool
        Write the teacher's copy.

    Returns
    -------
    str
        ``path``.

    Raises
    ------
    ArgumentError
        If ``exercises`` is empty or holds something else than Exercise.
    MissingExtraError
        Without nbformat (``pip install 'lineargraph[teaching]'``).

    Examples
    --------
    >>> import os, tempfile, nbformat
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> p = write_notebook(exercises(s, "state equation"),
    ...                    os.path.join(tempfile.mkdtemp(), "rc.ipynb"))
    >>> [c.source for c in nbformat.read(p, 4).cells if c.source.startswith("answer")]
    ['answer = "..."  # dV_C/dt = ...']
    """
    nbf = require_extra("nbformat", "write_notebook()")
    exs = list(exercises)
    if not exs or not all(isinstance(e, Exercise) for e in exs):
        raise ArgumentError("write_notebook(): exercises must be a non-empty sequence of "
                            "Exercise (from lineargraph.teaching.exercises.exercises())")
    systems = []
    for e in exs:
        if not any(e.system is s for s in systems):
            systems.append(e.system)
    cells = []
    first = exs[0]._system
    title = "Exercises" + (" (solutions)" if solutions else "")
    intro = [f"# {title}: {first.name}" if len(systems) == 1 else f"# {title}", "",
             "Each exercise asks for one equation. Write your answer as a string in the "
             "answer cell, in the names of the model (`dV_C/dt` for a derivative, `**` for a "
             "power), and run the check cell below it: it says whether the answer is right "
             "and, if not, which term is wrong, missing or extra."]
    cells.append(nbf.v4.new_markdown_cell("\n".join(intro)))
    setup = ["import lineargraph as lg", "from lineargraph.teaching.exercises import exercise",
             ""]
    for i, s in enumerate(systems):
        setup.append(f"SYSTEM_{i} = {_system_source(s)}")
    cells.append(nbf.v4.new_code_cell("\n".join(setup), metadata={"jupyter":
                                                                  {"source_hidden": True}}))
    for i, s in enumerate(systems):
        sysobj = next(e for e in exs if e.system is s)._system
        tables = [f"## The system {sysobj.name!r}", "", element_table(sysobj).to_markdown()]
        if any(e.what in ("continuity", "compatibility") for e in exs if e.system is s):
            tree = sysobj.normal_tree()
            tables += ["", f"Normal tree: {_names(tree.tree)}; links: {_names(tree.links)}."]
        cells.append(nbf.v4.new_markdown_cell("\n".join(tables)))
        for e in (e for e in exs if e.system is s):
            cells.append(nbf.v4.new_markdown_cell(e.to_markdown()))
            if solutions:
                src = f"answer = {e.solution_text!r}"
                meta = {"jupyter": {"source_hidden": True}, "tags": ["solution"]}
            else:
                lhs = expr_text(e.solution.lhs)
                src = f'answer = "{PLACEHOLDER}"  # {lhs} = ...'
                meta = {"tags": ["answer"]}
            cells.append(nbf.v4.new_code_cell(src, metadata=meta))
            cells.append(nbf.v4.new_code_cell(
                f"ex = exercise(SYSTEM_{i}, {e.what!r}, {e.target!r})\nex.check(answer)",
                metadata={"tags": ["check"]}))
    nb = nbf.v4.new_notebook(cells=cells, metadata={
        "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})
    path = os.fspath(path)
    try:
        with open(path, "w", encoding="utf-8") as fh:
            nbf.write(nb, fh)
    except OSError as exc:
        raise ArgumentError(f"write_notebook(): cannot write {path!r}: {exc.strerror}") from None
    return path
