"""Derivation traces and checking a student's state equation.

:func:`derivation` retraces, for one state variable, the substitutions a
student makes by hand (thesis sections 3.2.8-3.2.9 and 4.2.7-4.2.8): start
from the state's elemental equation (``dU_m/dt = F_m/m``), replace the
secondary variables by the continuity and compatibility equations
(``F_m = -F_B - F_rack_1``), the remaining primary variables by the elemental
equations that give them (``F_B = B*U_B``), the sources by their inputs, and
derivatives of dependent storage variables by the derivative of their
compatibility/continuity equations, until only states, inputs and
parameters are left; if the state's own derivative reappears (dependent
storage, thesis eq. 3.82) the equation is solved for it.  Every step is a
:class:`sympy.Eq` with the reason (the equations substituted).  The last
step equals the model's state equation.

:func:`check_equation` compares a student's right-hand side with the
derived one and names the terms that differ.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> m = s.state_model()
>>> print(derivation(s, "V_C"))
dV_C/dt = i_C/C    [elemental equation of C]
        = i_R/C    [continuity (cut-set of C): i_C = i_R]
        = V_R/(C*R)    [elemental equation of R: i_R = V_R/R]
        = (-V_C + V_Vs)/(C*R)    [compatibility (loop of R): V_R = -V_C + V_Vs]
        = (-V_C + Vs)/(C*R)    [source Vs: V_Vs = Vs]
        = -V_C/(C*R) + Vs/(C*R)    [collect terms in the states and inputs]
>>> check_equation(m, "V_C", "(Vs - V_C)/(R*C)").equivalent
True
"""

import re
from dataclasses import dataclass

import sympy as sp

from ..core.formulation import EquationSet, equations
from ..core.model import StateModel
from ..core.parsing import parse_expr
from ..core.printing import latex
from ..core.system import System
from .._api import check_kwargs, checked_arguments
from ..exceptions import ArgumentError, ModelError, ParseError
from ..core.classification import derivative_symbol

__all__ = ["Step", "Derivation", "derivation", "derivations", "EquationCheck", "TermDifference",
           "check_equation", "branch_equation", "WHAT"]


@dataclass(frozen=True)
class Step:
    """One step of a derivation: ``eq`` and why it follows from the previous one."""

    eq: sp.Eq
    reason: str


@dataclass(frozen=True)
class Derivation:
    """The chain of steps for one state equation.

    Attributes
    ----------
    state : sympy.Symbol
    steps : tuple of Step
        ``steps[0]`` is the elemental equation; ``steps[-1].eq.rhs`` equals
        the model's right-hand side for ``state``.
    """

    state: sp.Symbol
    steps: tuple

    @property
    def final(self):
        """The last equation."""
        return self.steps[-1].eq

    def to_text(self):
        """One line per step, ``= rhs    [reason]``."""
        lhs = sp.sstr(self.steps[0].eq.lhs)
        out = []
        for i, st in enumerate(self.steps):
            head = lhs if i == 0 else " " * len(lhs)
            out.append(f"{head} = {sp.sstr(st.eq.rhs)}    [{st.reason}]")
        return "\n".join(out)

    def to_latex(self):
        """An ``aligned`` block, one step per row with the reason as ``\\text``."""
        rows = []
        for i, st in enumerate(self.steps):
            left = latex(st.eq.lhs) if i == 0 else ""
            reason = st.reason.replace("_", r"\_")
            rows.append(f"{left} &= {latex(st.eq.rhs)} && \\text{{{reason}}}")
        return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"

    def __str__(self):
        return self.to_text()

    def _repr_latex_(self):
        return "$\\displaystyle " + self.to_latex() + "$"


def _state_index(model, state):
    if isinstance(state, str):
        names = [s.name for s in model.states]
        if state in names:
            return names.index(state)
        if state in model.state_branches:
            return list(model.state_branches).index(state)
        raise ModelError(f"{state!r} is not a state of model {model.name!r}; states: "
                         + ", ".join(names))
    if state in model.states:
        return list(model.states).index(state)
    raise ModelError(f"{state!r} is not a state of model {model.name!r}; states: "
                     + ", ".join(map(str, model.states)))


def _substitutions(eqs):
    """Symbol -> (expression, reason) for every non-state branch variable."""
    sub = {}
    for e in eqs.continuity:
        sub[e.eq.lhs] = (e.eq.rhs, f"continuity (cut-set of {e.source}): {_s(e.eq)}")
    for e in eqs.compatibility:
        sub[e.eq.lhs] = (e.eq.rhs, f"compatibility (loop of {e.source}): {_s(e.eq)}")
    for e in eqs.sources:
        sub[e.eq.lhs] = (e.eq.rhs, f"source {e.source}: {_s(e.eq)}")
    for name, c in eqs.causal:
        if c.role == "state" or c.implicit:
            continue
        z, e = eqs.symbol(c.target), c.rhs(eqs.symbol)
        tag = " (dependent storage)" if c.role == "dependent" else ""
        sub[z] = (e, f"elemental equation of {name}{tag}: {_s(sp.Eq(z, e, evaluate=False))}")
        if c.role == "dependent" and c.energy is not None:  # nonlinear: its law inverted
            ((_, d),) = c.terms
            z, e = eqs.symbol(d.derivative_of), c.energy_value(eqs.symbol)
            sub[z] = (e, f"elemental equation of {name} inverted (its energy variable): "
                         f"{_s(sp.Eq(z, e, evaluate=False))}")
    return sub


def _modulated_terms(system, g, states):
    """Why the derivative of ``g`` has terms in the states: the moduli of
    the modulated two-ports that ``g`` holds, as a phrase (or "")."""
    notes = []
    for name, el in system.elements.items():
        if el.modulated:
            used = sorted(el.param.free_symbols & g.free_symbols & states, key=str)
            if used and el.param.free_symbols & g.free_symbols:
                notes.append(f"the terms in d{', d'.join(map(str, used))}/dt come from the "
                             f"modulus {sp.sstr(el.param)} of modulated two-port {name}, "
                             "which depends on the state")
    return (" (" + "; ".join(notes) + ")") if notes else ""


def _s(eq):
    return f"{sp.sstr(eq.lhs)} = {sp.sstr(eq.rhs)}"


def _elemental_step(model, eqs, i):
    b = model.state_branches[i]
    x = model.states[i]
    if x in {y for y, _ in eqs.variables.tracked}:
        a = eqs.variables.across[b]
        return Step(sp.Eq(derivative_symbol(x), a, evaluate=False),
                    f"tracked state: the integral of the across variable of {b}")
    for name, c in eqs.causal:
        if c.role == "state" and c.target.branch == b:
            return Step(sp.Eq(derivative_symbol(x), c.rhs(eqs.symbol), evaluate=False),
                        f"elemental equation of {name}")
    raise ModelError(f"state {x} of model {model.name!r}: no elemental equation for branch {b!r}")


def derivation(source, state, system=None, keep_in_tree=None, keep_in_links=None, **kwargs):
    """The substitution chain that leads to the state equation of ``state``.

    Parameters
    ----------
    source : lineargraph.System or lineargraph.StateModel
        A System (its state model is derived with the tree requests) or a
        StateModel together with ``system=``, the System it came from.
    state : str or sympy.Symbol
        A state symbol or its name (``"U_m"``), or the state's branch (``"m"``).
    system : lineargraph.System, optional
        Needed when ``source`` is a StateModel.
    keep_in_tree, keep_in_links : sequence of str, optional
        Tree requests when ``source`` is a System.

    Returns
    -------
    Derivation

    Raises
    ------
    ModelError
        If ``state`` is not a state, the system is missing, or the chain
        does not close.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    >>> d = derivation(s, "U_m")
    >>> d.steps[0].eq, d.final
    (Eq(dU_m/dt, F_m/m), Eq(dU_m/dt, F/m - U_m*b/m))
    """
    check_kwargs(derivation, kwargs)
    model, system = _model_and_system(source, system, keep_in_tree, keep_in_links)
    i = _state_index(model, state)
    x = model.states[i]
    dx = derivative_symbol(x)
    eqs = equations(system, model.tree)
    sub = _substitutions(eqs)
    deriv_base = {derivative_symbol(z): z for z in list(sub) + list(model.states)}
    states = set(model.states)
    inputs = set(model.inputs)
    rhs_of = dict(zip(model.states, model.rhs))
    steps = [_elemental_step(model, eqs, i)]
    rhs = steps[0].eq.rhs
    kinds = ("continuity", "compatibility", "elemental", "source")
    guard = 0
    while True:
        guard += 1
        if guard > 6 * (len(sub) + 4):
            raise ModelError(f"derivation of {x} in model {model.name!r} does not close "
                             "(an algebraic loop); see model.observed for the solved variables")
        free = rhs.free_symbols
        plain = [z for z in free if z in sub]
        if plain:
            # substitute all variables of the highest-priority kind present at once
            for k in kinds:
                group = sorted((z for z in plain if sub[z][1].startswith(k)), key=str)
                if group:
                    break
            if guard > 3 * (len(sub) + 4):  # cycling in an algebraic loop: use the solution
                obs = model.observed
                group = sorted(plain, key=str)
                rep = {z: obs[z] for z in group if z in obs}
                reason = "solution of the algebraic loop: " + ", ".join(
                    f"{z} = {sp.sstr(e)}" for z, e in rep.items())
            else:
                rep = {z: sub[z][0] for z in group}
                reason = "; ".join(sub[z][1] for z in group)
            rhs = rhs.xreplace(rep)
            steps.append(Step(sp.Eq(dx, rhs, evaluate=False), reason))
            continue
        derivs = [d for d in free if d in deriv_base and d != dx]
        if derivs:
            rep, why = {}, []
            for d in sorted(derivs, key=str):
                z = deriv_base[d]
                if z in states:
                    rep[d] = rhs_of[z]
                    why.append(f"state equation of {z}")
                else:
                    g = sub[z][0]
                    rep[d] = sp.Add(*[sp.diff(g, y) * derivative_symbol(y)
                                      for y in sorted(g.free_symbols, key=str)
                                      if y in sub or y in states or y in inputs
                                      or derivative_symbol(y) in deriv_base])
                    why.append(f"d/dt of {sp.sstr(z)} = {sp.sstr(g)}"
                               + _modulated_terms(system, g, states))
            rhs = rhs.xreplace(rep)
            steps.append(Step(sp.Eq(dx, rhs, evaluate=False), "; ".join(why)))
            continue
        break
    if dx in rhs.free_symbols:
        sol = sp.solve(sp.Eq(dx, rhs), dx, dict=True)
        if len(sol) != 1:
            raise ModelError(f"derivation of {x}: cannot solve for {dx} (dependent storage)")
        rhs = sol[0][dx]
        steps.append(Step(sp.Eq(dx, rhs, evaluate=False),
                          f"collect {dx} on the left and solve for it (dependent storage)"))
    leftover = rhs.free_symbols & (set(sub) | set(deriv_base))
    if leftover:
        raise ModelError(f"derivation of {x}: variables {sorted(map(str, leftover))} remain")
    final = model.rhs[i]
    diff = sp.cancel(sp.together(rhs - final))
    if diff != 0 and sp.simplify(diff) != 0:  # simplify: identities of a nonlinear law
        raise ModelError(f"derivation of {x} ends in {rhs}, which differs from the model's "
                         f"{final}")
    steps.append(Step(sp.Eq(dx, final, evaluate=False), "collect terms in the states and inputs"))
    return Derivation(x, tuple(steps))


@checked_arguments
def derivations(source, system=None, keep_in_tree=None, keep_in_links=None):
    """:func:`derivation` of every state, in state order.

    Parameters
    ----------
    source, system, keep_in_tree, keep_in_links
        As for :func:`derivation`.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.spring("k", "v")
    >>> [d.state for d in derivations(s)]
    [U_m, F_k]
    """
    model, system = _model_and_system(source, system, keep_in_tree, keep_in_links)
    return tuple(derivation(model, x, system) for x in model.states)


def _model_and_system(source, system, keep_in_tree, keep_in_links):
    if isinstance(source, System):
        if system is not None:
            raise ModelError("give system= only with a StateModel")
        return source.state_model(keep_in_tree=keep_in_tree, keep_in_links=keep_in_links), source
    if isinstance(source, StateModel):
        if keep_in_tree is not None or keep_in_links is not None:
            raise ModelError("keep_in_tree/keep_in_links apply to a System, not a StateModel "
                             f"(model {source.name!r} already has its tree)")
        if not isinstance(system, System):
            raise ModelError(f"derivation of model {source.name!r}: pass system=, the System "
                             "the model was derived from")
        return source, system
    raise ModelError(f"derivation: expected a System or StateModel, got {type(source).__name__}")


# ---------------------------------------------------------------- checking
#: What :func:`check_equation` checks: the state equation of a state, or the
#: elemental, continuity or compatibility equation of a branch.
WHAT = ("state equation", "elemental", "continuity", "compatibility")


@dataclass(frozen=True)
class TermDifference:
    """One term where a student's expression differs from the derived one.

    ``kind`` is ``"missing"`` (derived has it, student not), ``"extra"``
    (student has it, derived not), ``"sign"`` (both, opposite coefficients),
    ``"wrong"`` (both, other coefficient) or ``"absent"`` (the student's
    equation lacks ``term``, the variable the derived equation gives).  ``term`` is the monomial in
    the variables (states and inputs for a state equation, branch
    variables and inputs for the other equations; ``1`` for a constant
    term).
    """

    term: sp.Expr
    kind: str
    derived: sp.Expr
    student: sp.Expr

    def __str__(self):
        t = "the constant term" if self.term == 1 else f"the term in {sp.sstr(self.term)}"
        if self.kind == "missing":
            return f"{t} is missing: derived coefficient {sp.sstr(self.derived)}"
        if self.kind == "extra":
            return f"{t} should not be there: given coefficient {sp.sstr(self.student)}"
        if self.kind == "absent":
            return (f"{sp.sstr(self.term)} does not appear in the answer: this equation "
                    f"gives {sp.sstr(self.term)}")
        if self.kind == "sign":
            return (f"the sign of {t} is wrong: derived {sp.sstr(self.derived)}, "
                    f"given {sp.sstr(self.student)}")
        c = "the constant term" if self.term == 1 else f"the coefficient of {sp.sstr(self.term)}"
        return f"{c} is wrong: derived {sp.sstr(self.derived)}, given {sp.sstr(self.student)}"


@dataclass(frozen=True)
class EquationCheck:
    """Result of :func:`check_equation`; truthy when equivalent.

    Attributes
    ----------
    state : sympy.Symbol
        The state (``what="state equation"``), or the variable the checked
        equation gives (its left-hand side: ``V_R``, ``dV_C/dt``).
    equivalent : bool
    derived, student : sympy.Expr
        The right-hand sides compared (the student's solved for ``state``).
    differences : tuple of TermDifference
    what : str
        One of :data:`WHAT`.
    target : str or None
        The branch whose equation was checked (None for a state equation).
    """

    state: sp.Symbol
    equivalent: bool
    derived: sp.Expr
    student: sp.Expr
    differences: tuple
    what: str = "state equation"
    target: str = None

    def __bool__(self):
        return self.equivalent

    @property
    def message(self):
        """One line: equivalent, or which terms differ."""
        if self.what == "state equation":
            head = f"d{self.state}/dt"
            if self.equivalent:
                return f"{head}: equivalent to the derived state equation"
        else:
            head = f"{self.what} equation of {self.target} ({self.state} = ...)"
            if self.equivalent:
                return f"{head}: equivalent to the derived one"
        return f"{head}: not equivalent; " + "; ".join(map(str, self.differences))

    def __str__(self):
        return self.message


def _terms(expr, gens):
    """Monomial in ``gens`` -> cancelled coefficient, or None if not polynomial."""
    try:
        p = sp.Poly(sp.expand(expr), *gens)
    except (sp.PolynomialError, sp.GeneratorsNeeded):
        return None
    out = {}
    for monom, c in p.terms():
        term = sp.Mul(*[g ** k for g, k in zip(gens, monom)])
        c = sp.cancel(c)
        if c != 0:
            out[term] = c
    return out


def _differences(derived, given, gens):
    """The :class:`TermDifference` of every term in ``gens`` whose coefficients differ."""
    td, ts = _terms(derived, gens), _terms(given, gens)
    if td is None or ts is None:
        return (TermDifference(sp.Integer(1), "wrong", derived, given),)
    diffs = []
    for term in list(td) + [k for k in ts if k not in td]:
        cd, cs = td.get(term, 0), ts.get(term, 0)
        if cd != 0 and cs == 0:
            diffs.append(TermDifference(term, "missing", cd, sp.Integer(0)))
        elif cd == 0 and cs != 0:
            diffs.append(TermDifference(term, "extra", sp.Integer(0), cs))
        elif sp.cancel(cd + cs) == 0:
            diffs.append(TermDifference(term, "sign", cd, cs))
        elif sp.cancel(cd - cs) != 0:
            diffs.append(TermDifference(term, "wrong", cd, cs))
    return tuple(diffs)


#: ``dX/dt`` in a student's text, ``X`` a name of the model.
_DERIVATIVE = re.compile(r"\bd([A-Za-z_][A-Za-z0-9_]*)\s*/\s*dt\b")


def _read(student, field, table):
    """A student's answer (text or sympy) as an expression or an ``Eq``.

    A text may be ``lhs = rhs``; ``dX/dt`` of a name ``X`` of ``table`` is
    the derivative symbol.  Unknown names are a :class:`ParseError` naming
    the closest known name."""
    if isinstance(student, sp.Basic):
        return student
    if not isinstance(student, str):
        raise ParseError(f"{field}: expected a string or sympy expression, "
                         f"got {type(student).__name__}")
    table = dict(table)

    def deriv(m):
        name = m.group(1)
        if name not in table:
            return m.group(0)
        key = f"_d_dt_{name}"
        table[key] = derivative_symbol(table[name])
        return key

    text = _DERIVATIVE.sub(deriv, student)
    sides = re.split(r"(?<![<>=!])=(?!=)", text)
    if len(sides) > 2:
        raise ParseError(f"{field}: more than one '=' in {student!r}")
    parts = [parse_expr(x, field, symbols=table) for x in sides]
    known = set(table.values())
    unknown = sorted({z.name for e in parts for z in e.free_symbols
                      if z not in known and z.name != "t"})
    if unknown:
        import difflib

        hints = []
        names = sorted(n for n in table if not n.startswith("_d_dt_") and "/" not in n)
        for u in unknown:
            close = difflib.get_close_matches(u, names, n=1)
            hints.append(f"{u!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
        raise ParseError(f"{field}: unknown name(s) {', '.join(hints)} in {student!r}")
    return sp.Eq(*parts, evaluate=False) if len(parts) == 2 else parts[0]


def check_equation(model, state, student, *, what="state equation", system=None, **kwargs):
    """Is ``student`` equivalent to the derived equation?

    By default the state equation of ``state``: the student gives the
    right-hand side of ``d(state)/dt``.  With ``what="elemental"``,
    ``"continuity"`` or ``"compatibility"``, the elemental equation of a
    branch, the continuity equation of a tree branch's cut-set or the
    compatibility equation of a link's loop: the student gives the
    equation (``"V_R = R*i_R"``, in any arrangement: it is solved for the
    variable the derived equation gives) or its right-hand side.

    Parameters
    ----------
    model : lineargraph.StateModel, lineargraph.System or EquationSet
        What the equation is derived from.  The elemental, continuity and
        compatibility equations need the System (``model`` or
        ``system=``) or its EquationSet.
    state : str or sympy.Symbol
        The state (``"V_C"``, or its branch ``"C"``) for a state equation;
        otherwise the branch whose equation is checked: an element, or a
        two-port's port (``"gear_1"``) for an elemental equation, a tree
        branch for continuity, a link for compatibility.
    student : str or sympy.Expr or sympy.Eq
        The student's answer.  A string is parsed safely with
        :func:`lineargraph.core.parsing.parse_expr` using the model's
        symbol names (states, inputs, parameters, branch variables); it may
        be ``lhs = rhs``, and ``dV_C/dt`` is the derivative of ``V_C``.
    what : str
        One of :data:`WHAT` (default ``"state equation"``).
    system : lineargraph.System, optional
        The System ``model`` (a StateModel) was derived from, for the
        elemental, continuity and compatibility equations.

    Returns
    -------
    EquationCheck
        ``equivalent`` and, if not, ``differences``: the terms whose
        coefficients differ (missing, extra, wrong sign, wrong
        coefficient), by name.

    Raises
    ------
    ParseError
        If the string does not parse or uses a name the model does not know.
    ModelError
        If ``state`` is not a state (a branch of the right kind), or the
        System is missing.
    ArgumentError
        If ``what`` is not one of :data:`WHAT`.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    >>> r = check_equation(s.state_model(), "U_m", "(F - U_m)/m")
    >>> r.equivalent, str(r.differences[0])
    (False, 'the coefficient of U_m is wrong: derived -b/m, given -1/m')
    >>> print(check_equation(s, "m", "F_m = F_b - F_F", what="continuity"))
    continuity equation of m (F_m = ...): not equivalent; the sign of the term in F is wrong: derived 1, given -1; the sign of the term in F_b is wrong: derived -1, given 1
    >>> check_equation(s, "b", "U_b = F_b/b", what="elemental").equivalent
    True
    """
    check_kwargs(check_equation, kwargs)
    if what not in WHAT:
        raise ArgumentError(f"check_equation(): what={what!r} is not one of "
                            + ", ".join(map(repr, WHAT)))
    if what != "state equation":
        return _check_branch_equation(model, state, student, what, system)
    if isinstance(model, System):
        model = model.state_model()
    if not isinstance(model, StateModel):
        raise ModelError("check_equation(): a state equation is checked against a StateModel "
                         f"or System, got {type(model).__name__}")
    i = _state_index(model, state)
    x = model.states[i]
    expr = _read(student, f"equation for d{x}/dt", model.symbols())
    if isinstance(expr, sp.Equality):
        if expr.lhs != derivative_symbol(x) and expr.lhs != x:
            raise ParseError(f"equation for d{x}/dt: the left-hand side is {expr.lhs}, "
                             f"expected d{x}/dt")
        expr = expr.rhs
    # branch variables the student left in: express them in states and inputs
    obs = model.observed
    expr = expr.xreplace({z: obs[z] for z in expr.free_symbols if z in obs})
    derived = model.rhs[i]
    if sp.cancel(sp.together(derived - expr)) == 0:
        return EquationCheck(x, True, derived, expr, ())
    gens = list(model.states) + list(model.inputs)
    return EquationCheck(x, False, derived, expr, _differences(derived, expr, gens))


def _equation_set(model, system):
    if isinstance(model, EquationSet):
        return model
    if isinstance(model, System):
        return model.equations()
    if isinstance(model, StateModel):
        if not isinstance(system, System):
            raise ModelError(f"check_equation() of model {model.name!r}: the elemental, "
                             "continuity and compatibility equations need the System: pass "
                             "system=, the System the model was derived from")
        return equations(system, model.tree)
    raise ModelError("check_equation(): expected a StateModel, System or EquationSet, got "
                     f"{type(model).__name__}")


def _variable_branches(eqs):
    """Branch variable (and its derivative symbol) -> its branch."""
    out = {}
    for b in eqs.variables.across:
        for z in (eqs.variables.across[b], eqs.variables.through[b]):
            out[z] = b
            out[derivative_symbol(z)] = b
    return out


@checked_arguments
def branch_equation(eqs, what, target):
    """The :class:`~lineargraph.core.formulation.Equation` of ``target`` of kind ``what``.

    Parameters
    ----------
    eqs : EquationSet
    what : str
        ``"elemental"``, ``"continuity"`` or ``"compatibility"``.
    target : str
        A branch (element, two-port port), a tree branch or a link.

    Returns
    -------
    lineargraph.core.formulation.Equation

    Raises
    ------
    ModelError
        Naming ``target`` and the branches that have such an equation.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
    >>> str(branch_equation(s.equations(), "compatibility", "R"))
    'V_R = V_Vs'
    """
    groups = {"elemental": eqs.elemental, "continuity": eqs.continuity,
              "compatibility": eqs.compatibility}
    if what not in groups:
        raise ArgumentError(f"branch_equation(): what={what!r} is not one of "
                            + ", ".join(map(repr, groups)))
    owner = _variable_branches(eqs)
    keyed = {}
    for e in groups[what]:
        key = owner.get(e.eq.lhs, e.source) if what == "elemental" else e.source
        keyed[key] = e
    target = str(target)
    if target in keyed:
        return keyed[target]
    ports = [k for k, e in keyed.items() if e.source == target]
    where = {"elemental": "branches with an elemental equation",
             "continuity": "tree branches (but across sources)",
             "compatibility": "links (but through sources)"}[what]
    if ports:
        raise ModelError(f"{target!r} has {len(ports)} {what} equations, one per port: give the "
                         "port, " + " or ".join(map(repr, ports)))
    raise ModelError(f"{target!r} has no {what} equation; the {where}: " + ", ".join(keyed))


def _check_branch_equation(model, target, student, what, system):
    eqs = _equation_set(model, system)
    eq = branch_equation(eqs, what, target)
    subject, derived = eq.eq.lhs, eq.eq.rhs
    field = f"{what} equation of {target}"
    table = {z.name: z for e in eqs.elemental + eqs.continuity + eqs.compatibility + eqs.sources
             for z in e.eq.free_symbols}
    v = eqs.variables
    table.update({z.name: z for z in list(v.across.values()) + list(v.through.values())
                  + list(v.inputs)})
    given = _read(student, field, table)
    if isinstance(given, sp.Equality):
        rel = sp.expand(given.lhs - given.rhs)
        if subject not in rel.free_symbols:
            diff = TermDifference(subject, "absent", sp.Integer(1), sp.Integer(0))
            return EquationCheck(subject, False, derived, given.rhs, (diff,), what, str(target))
        c = sp.diff(rel, subject)
        if subject in c.free_symbols:
            raise ParseError(f"{field}: {subject} appears nonlinearly in {student!r}")
        given = sp.cancel(-(rel - c * subject) / c)
    # a source's variable is its input (V_Vs = Vs): either name is right
    inputs = {e.eq.lhs: e.eq.rhs for e in eqs.sources}
    derived, given = derived.xreplace(inputs), given.xreplace(inputs)
    if sp.cancel(sp.together(derived - given)) == 0:
        return EquationCheck(subject, True, derived, given, (), what, str(target))
    gens = sorted((z for z in (derived.free_symbols | given.free_symbols)
                   if z in set(_variable_branches(eqs)) | set(v.inputs)), key=str)
    return EquationCheck(subject, False, derived, given, _differences(derived, given, gens),
                         what, str(target))
