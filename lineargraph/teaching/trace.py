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

from dataclasses import dataclass

import sympy as sp

from ..core.formulation import equations
from ..core.model import StateModel
from ..core.parsing import parse_expr
from ..core.printing import latex
from ..core.system import System
from .._api import check_kwargs, checked_arguments
from ..exceptions import ModelError, ParseError
from ..core.classification import derivative_symbol

__all__ = ["Step", "Derivation", "derivation", "derivations", "EquationCheck", "TermDifference",
           "check_equation"]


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
@dataclass(frozen=True)
class TermDifference:
    """One term where a student's expression differs from the derived one.

    ``kind`` is ``"missing"`` (derived has it, student not), ``"extra"``
    (student has it, derived not) or ``"wrong"`` (both, other coefficient).
    ``term`` is the monomial in states and inputs (``1`` for a constant term).
    """

    term: sp.Expr
    kind: str
    derived: sp.Expr
    student: sp.Expr

    def __str__(self):
        t = "constant term" if self.term == 1 else f"term in {sp.sstr(self.term)}"
        if self.kind == "missing":
            return f"missing {t}: expected coefficient {sp.sstr(self.derived)}"
        if self.kind == "extra":
            return f"extra {t}: coefficient {sp.sstr(self.student)} should not be there"
        return (f"wrong coefficient of the {t}: derived {sp.sstr(self.derived)}, "
                f"given {sp.sstr(self.student)}")


@dataclass(frozen=True)
class EquationCheck:
    """Result of :func:`check_equation`; truthy when equivalent."""

    state: sp.Symbol
    equivalent: bool
    derived: sp.Expr
    student: sp.Expr
    differences: tuple

    def __bool__(self):
        return self.equivalent

    @property
    def message(self):
        if self.equivalent:
            return f"d{self.state}/dt: equivalent to the derived state equation"
        return f"d{self.state}/dt: not equivalent; " + "; ".join(map(str, self.differences))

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


def check_equation(model, state, student, **kwargs):
    """Is ``student`` an equivalent right-hand side for ``d(state)/dt``?

    Parameters
    ----------
    model : lineargraph.StateModel
    state : str or sympy.Symbol
    student : str or sympy.Expr
        The student's right-hand side.  A string is parsed safely with
        :func:`lineargraph.core.parsing.parse_expr` using the model's symbol
        names (states, inputs, parameters, branch variables).

    Returns
    -------
    EquationCheck
        ``equivalent`` and, if not, ``differences``: the terms in the
        states and inputs whose coefficients differ, by name.

    Raises
    ------
    ParseError
        If the string does not parse or uses a name the model does not know.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    >>> r = check_equation(s.state_model(), "U_m", "(F - U_m)/m")
    >>> r.equivalent, str(r.differences[0])
    (False, 'wrong coefficient of the term in U_m: derived -b/m, given -1/m')
    """
    check_kwargs(check_equation, kwargs)

    i = _state_index(model, state)
    x = model.states[i]
    table = model.symbols()
    if isinstance(student, str):
        expr = parse_expr(student, f"equation for d{x}/dt", symbols=table)
        unknown = sorted(s.name for s in expr.free_symbols
                         if s.name not in table and s.name != "t")
        if unknown:
            import difflib

            hints = []
            for u in unknown:
                close = difflib.get_close_matches(u, sorted(table), n=1)
                hints.append(f"{u!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
            raise ParseError(f"equation for d{x}/dt: unknown name(s) {', '.join(hints)} in "
                             f"{student!r}")
    elif isinstance(student, sp.Basic):
        expr = student
    else:
        raise ParseError(f"equation for d{x}/dt: expected a string or sympy expression, "
                         f"got {type(student).__name__}")
    if isinstance(expr, sp.Equality):
        expr = expr.rhs
    # branch variables the student left in: express them in states and inputs
    obs = model.observed
    expr = expr.xreplace({z: obs[z] for z in expr.free_symbols if z in obs})
    derived = model.rhs[i]
    diff = sp.cancel(sp.together(derived - expr))
    if diff == 0:
        return EquationCheck(x, True, derived, expr, ())
    gens = list(model.states) + list(model.inputs)
    td, ts = _terms(derived, gens), _terms(expr, gens)
    diffs = []
    if td is None or ts is None:
        diffs.append(TermDifference(sp.Integer(1), "wrong", derived, expr))
    else:
        for term in list(td) + [k for k in ts if k not in td]:
            cd, cs = td.get(term, 0), ts.get(term, 0)
            if cd != 0 and cs == 0:
                diffs.append(TermDifference(term, "missing", cd, sp.Integer(0)))
            elif cd == 0 and cs != 0:
                diffs.append(TermDifference(term, "extra", sp.Integer(0), cs))
            elif sp.cancel(cd - cs) != 0:
                diffs.append(TermDifference(term, "wrong", cd, cs))
    return EquationCheck(x, False, derived, expr, tuple(diffs))
