"""Elimination: from the equations to explicit state equations.

:func:`state_model` reads the result of the equations stage
(:func:`lineargraph.core.formulation.equations`): the primary variables are
the unknowns; the continuity and compatibility equations express every
secondary variable in them, and the causal elemental equations
(:attr:`EquationSet.causal`, written once per law in
:mod:`lineargraph.core.laws`) give each non-source, non-state element's
own primary variable.  Those equations are ordered by their dependencies (strongly
connected components of a directed graph); a variable that depends only on
solved ones is substituted directly, and only the coupled blocks (algebraic
loops among D-type elements and two-ports) are solved, linearly where they
are linear.

Dependent storage (an A-type link or a T-type tree branch) enters through
the derivative of its energy variable, a symbol ``D`` held unknown at
first.  Its energy variable is tied to the states by a compatibility or
continuity equation ``e = g(x, u)``; differentiating gives
``D = dg/dx * x' + dg/du * u'`` with ``x' = h(x, u, D)``, which is solved for
the ``D``.  This is exactly how the reflected inertia of thesis eq. 3.82
arises.

Every eliminated variable is kept as an expression of the states and
inputs in :attr:`StateModel.observed`, so any branch variable can be
recomputed after a simulation.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("series RLC")
>>> s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
>>> m = s.state_model(outputs=["V_R"])
>>> m.states, m.inputs
((i_L, V_C), (Vs,))
>>> m.A
Matrix([
[-R/L, -1/L],
[ 1/C,    0]])
>>> m.C, m.D
(Matrix([[R, 0]]), Matrix([[0]]))
"""

import random
from types import MappingProxyType

import networkx as nx
import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.matrices.exceptions import DMNonInvertibleMatrixError
from sympy.polys.polyerrors import CoercionFailed

from .._api import checked_arguments
from .elements import EnergyType
from .formulation import equations
from ..exceptions import ModelError
from .tree import gc_paused
from .classification import derivative_symbol, t
from .model import (StateModel, TidyOnRead, is_monomial, affine_terms, cancel_coefficient,
                    remember_affine_terms, cancellable, free_symbols, CANCEL_TERMS)
from .parsing import expandable
from .arguments import expect_system
from .laws import add_terms

__all__ = ["state_model", "dependency_blocks"]


def source_values(system, names, values):
    """The default signal of each source in ``names``: ``values[name]``, else
    the element's own value (a float, or an expression of ``t``); sources
    with neither are left out."""
    out = {}
    for name in names:
        if name in values:  # (before the element view: it is built only when needed)
            out[name] = values[name]
            continue
        el = system.elements[name]
        if el.value is not None:
            out[name] = float(el.value) if el.value.is_number else el.value
    return out


# ------------------------------------------------- shared with the numeric path
def dependency_blocks(needs, key=None):
    """The unknowns in solving order: blocks of mutually dependent ones.

    One implementation for the symbolic elimination and the numeric fast
    path (:mod:`lineargraph.numeric.fastpath`).

    Parameters
    ----------
    needs : mapping
        Each unknown to the unknowns its equation contains (itself
        included when it occurs on both sides).
    key : callable, optional
        Sort key of the members of a block (default: their order in ``needs``).

    Returns
    -------
    list of (list, bool)
        The strongly connected components in topological order (each after
        every block it needs), each with ``True`` when it must be solved as
        a system (more than one member, or one that needs itself).

    Examples
    --------
    >>> dependency_blocks({"x": [], "y": ["x", "z"], "z": ["y"]})
    [(['x'], False), (['y', 'z'], True)]
    """
    g = nx.DiGraph()
    g.add_nodes_from(needs)
    for z, deps in needs.items():
        g.add_edges_from((s, z) for s in deps)  # z needs s
    if key is None:
        rank = {z: i for i, z in enumerate(needs)}
        key = rank.__getitem__
    cond = nx.condensation(g)
    out = []
    for c in nx.topological_sort(cond):
        block = sorted(cond.nodes[c]["members"], key=key)
        out.append((block, len(block) > 1 or g.has_edge(block[0], block[0])))
    return out


def loop_label(elements):
    """How an error names a coupled block: ``algebraic loop among R1, R2``."""
    return "algebraic loop among " + ", ".join(sorted(set(elements)))


def storage_label(elements):
    """How an error names the dependent storage: ``dependent storage J1, m1``."""
    return "dependent storage " + ", ".join(elements)


def singular_error(what, detail=True):
    """The error for a singular block (``what`` from :func:`loop_label` or
    :func:`storage_label`)."""
    more = (" (the elements over- or under-determine each other's variables)"
            if detail else "")
    return ModelError(f"{what}: the equations are singular{more}")


def higher_index_error(element):
    """The error for dependent storage whose energy variable depends on
    another storage element's derivative."""
    return ModelError(
        f"dependent storage element {element!r}: its energy variable depends on "
        "another storage element's derivative (higher-index model); add a small "
        "dissipative element to decouple them"
    )


def input_derivative_error(state, source, elements, system=None):
    """The error for a state equation that needs the derivative of input
    ``source``, dependent storage ``elements`` being driven by it: directly,
    or through the modulus of a modulated two-port of ``system`` that
    depends on ``source`` (then named)."""
    src = sp.Symbol(str(source))
    modulated = [] if system is None else sorted(
        e.name for e in system.elements.values()
        if e.modulated and src in sp.sympify(e.param).free_symbols)
    if modulated:
        how = (f"is coupled to the rest of the network through the modulus of the modulated "
               f"two-port {', '.join(map(repr, modulated))}, which depends on input {source}, "
               "so its energy changes with the input's rate; add a series dissipator, make "
               "the storage independent, or let the modulus depend on a state")
    else:
        how = (f"is driven directly by source {source}; add a series resistance or make it an "
               "independent storage")
    return ModelError(
        f"the state equation of {state} needs the derivative of input {source}: a dependent "
        f"storage element ({', '.join(elements)}) {how}"
    )


def _affine_coeffs(e, xs):
    """``{x: cancelled coefficient}`` of the ``xs`` in ``e`` when ``e`` is
    structurally affine in them with no constant term; None otherwise."""
    d = affine_terms(e, set(xs))
    if d is None:
        return None
    if 1 in d and sp.Add(*d.pop(1)) != 0:
        return None
    out = {}
    for x in xs:
        if x in d:
            c = cancel_coefficient(add_terms(d[x]))
            if c != 0:
                out[x] = c
    return out


def _collect(e, xs):
    """Write ``e`` as a sum of cancelled coefficients times ``xs`` when it is
    affine in them (one fraction per coefficient, as the thesis writes
    eq. 3.84); otherwise a light :func:`_tidy`."""
    fast = _collect_affine(e, xs)
    if fast is not None:
        return fast
    if not cancellable(e):
        return e
    try:
        num, den = sp.fraction(sp.cancel(e))
    except (sp.PolynomialError, TypeError, ValueError):
        return e
    if den.free_symbols & set(xs):
        return num / den
    try:
        p = sp.Poly(num, *xs) if xs else None
    except sp.PolynomialError:
        return num / den
    if p is None or p.total_degree() > 1:
        return num / den
    terms = []
    for x in xs:
        c = p.coeff_monomial(x)
        if c != 0:
            terms.append(sp.cancel(c / den) * x)
    c0 = p.coeff_monomial(1)
    if c0 != 0:
        terms.append(sp.cancel(c0 / den))
    return sp.Add(*terms)


class _Ordered(tuple):
    """A tuple of symbols with their positions, so that picking the few of
    them in an expression costs the expression's size, not the tuple's
    (the state equations of an N-section network are each met with all 2N
    states and inputs)."""

    def __new__(cls, items):
        self = super().__new__(cls, items)
        self.position = {x: i for i, x in enumerate(self)}
        return self


def _in_order(fs, xs):
    """The symbols of ``xs`` that are in the set ``fs``, in the order of ``xs``."""
    position = getattr(xs, "position", None)
    if position is None:
        return [x for x in xs if x in fs]
    return sorted((x for x in fs if x in position), key=position.__getitem__)


def _is_collected(e, xset):
    """True when ``e`` is already what :func:`_collect_affine` returns: a
    sum of monomials (:func:`~lineargraph.core.model.is_monomial`) each of
    which is one distinct ``x`` of ``xset`` (to the first power) times a
    coefficient free of ``xset``, no constant term.  The coefficients of
    such a sum are monomials (which cancelling leaves as they are), so
    collecting would rebuild ``e`` as it is."""
    seen = set()
    for term in (e.args if e.is_Add else (e,)):
        if term in xset:
            x = term
        elif term.is_Mul and is_monomial(term):
            xs = [a for a in term.args if a in xset]
            if len(xs) != 1 or any(a.is_Pow and a.base in xset for a in term.args):
                return False
            x = xs[0]
        else:
            return False
        if x in seen:
            return False
        seen.add(x)
    return True


def _visibly_nonlinear(e, xset):
    """True when a symbol of ``xset`` sits inside a function, a radical or
    a negative power in ``e``: then ``e`` is not affine in ``xset``, and
    :func:`_collect_affine` need not differentiate it (which costs several
    times the size of a nested radical for each symbol)."""
    for node in sp.preorder_traversal(e):
        if (node.is_Function or (node.is_Pow and not (node.exp.is_Integer and node.exp > 0))) \
                and node.free_symbols & xset:
            return True
    return False


def _collect_affine(e, xs):
    """:func:`_collect` without cancelling or expanding all of ``e``: when
    ``e`` is affine in ``xs`` with no constant term, the coefficient of
    ``x`` is ``de/dx``, and cancelling it gives the same canonical fraction
    as the polynomial route.  None when that does not apply."""
    if not xs:
        return None
    fs = e.free_symbols
    present = _in_order(fs, xs)
    if not present:
        return None
    if _is_collected(e, set(present)):
        return e
    coeffs = _affine_coeffs(e, present)
    if coeffs is None:
        if _visibly_nonlinear(e, set(present)) or e.xreplace({x: 0 for x in present}) != 0:
            return None
        xset = set(xs)
        coeffs = {}
        for x in present:
            d = sp.diff(e, x)
            if d.free_symbols & xset:
                return None
            d = cancel_coefficient(d)
            if d != 0:
                coeffs[x] = d
    return _affine_sum(coeffs, present)


def _affine_sum(coeffs, present):
    """``sum(c * x)`` of the coefficients ``coeffs`` (variable -> nonzero
    coefficient, in the order of the sum), remembered as affine in them
    (:func:`~lineargraph.core.model.remember_affine_terms`) when no other
    of the variables ``present`` hides in a coefficient."""
    out = add_terms([c * x for x, c in coeffs.items()])
    if coeffs and set(coeffs) == free_symbols(out) & set(present):
        remember_affine_terms(out, coeffs)
    return out


@checked_arguments
def state_model(system, tree=None, outputs=None, *, equation_set=None, constant_inputs=()):
    """Derive the state model of ``system``.

    Parameters
    ----------
    system : lineargraph.System
    tree : NormalTree, optional
        Default: ``system.normal_tree()``.
    outputs : sequence, optional
        Output names or expressions (strings or sympy) of branch
        variables, e.g. ``["U_m", "V_R*i_R"]``.
    equation_set : EquationSet, optional
        The equations stage's result to eliminate (default:
        ``equations(system, tree)``).
    constant_inputs : iterable of str, optional
        Inputs that hold one constant value, whatever is simulated: their
        derivatives are zero, so dependent storage driven by them is no
        error (a stuck friction element, an across source of value 0
        between two moving bodies, :mod:`lineargraph.sim.friction`).

    Returns
    -------
    StateModel

    Raises
    ------
    ModelError
        When an algebraic loop is singular or has no unique solution, or
        dependent storage is of higher index.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.resistor("R", "a"); s.capacitor("C", "a")
    >>> state_model(s, equation_set=s.equations()).rhs
    (Is/C - V_C/(C*R),)
    """
    expect_system(system, state_model)
    with gc_paused():
        if equation_set is None:
            equation_set = equations(system, tree if tree is not None else system.normal_tree())
        return _derive(system, equation_set, outputs, frozenset(map(str, constant_inputs)))


def _derive(system, eqs, outputs, constant_inputs=frozenset()):
    tree, v = eqs.tree, eqs.variables
    a, f = v.across, v.through
    in_tree = set(tree.tree)
    et = tree.etypes
    sec = eqs.secondary

    # every across / through variable in terms of primaries
    A_expr = {b: a[b] if b in in_tree else sec[a[b]] for b in et}
    F_expr = {b: f[b] if b not in in_tree else sec[f[b]] for b in et}

    def value(var):
        """A variable in primaries; a derivative stays a symbol (held unknown)."""
        w = var.which
        return A_expr[var.branch] if w == "a" else F_expr[var.branch] if w == "f" \
            else eqs.symbol(var)

    # known primaries: sources and states
    known = {}
    elem_of = {}
    for _, _, k, d in system.graph.edges(keys=True, data=True):
        elem_of[k] = d["element"]
    for b in et:
        if et[b] is EnergyType.ACROSS_SOURCE:
            known[a[b]] = sp.Symbol(elem_of[b])
        elif et[b] is EnergyType.THROUGH_SOURCE:
            known[f[b]] = sp.Symbol(elem_of[b])

    # one equation per unknown primary: ("x", rhs) explicit, ("i", expr) implicit (= 0)
    unknown = {}
    dsym = {}  # dependent storage branch -> (D, its energy variable, element)
    state_eqs = {}
    causal_of = {}
    for name, c in eqs.causal:
        if c.role == "state":
            state_eqs[eqs.symbol(c.target.derivative_of)] = c
            continue
        if c.role == "dependent":
            ((_, d),) = c.terms
            dsym[c.target.branch] = (eqs.symbol(d), c, name)
        z = eqs.symbol(c.target)
        causal_of[z] = c
        unknown[z] = ("i" if c.implicit else "x", c.rhs(value), name)

    sol = _solve_algebraic(unknown, known, system)

    def sub(e):
        return e.xreplace(sol).xreplace(known)

    xs = list(v.states)
    us = list(v.inputs)
    rhs = None
    if not dsym and not v.tracked:
        rhs = _affine_rhs(state_eqs, causal_of, sol, known, A_expr, F_expr, xs, _Ordered(xs + us))
    if rhs is None:
        h = {x: sub(state_eqs[x].rhs(value)) for x in xs}
        for x, b in v.tracked:  # a tracked state: the integral of its branch's across variable
            xs.append(x)
            h[x] = sub(A_expr[b])
    _check_states_used(system, v, xs)

    # dependent storage
    if dsym:
        Ds = [D for D, _, _ in dsym.values()]
        owners = [name for _, _, name in dsym.values()]
        udots = {u: sp.Integer(0) if u.name in constant_inputs else derivative_symbol(u)
                 for u in us}
        cons = []
        energies = {}
        for D, c, name in dsym.values():
            # the energy variable in states and inputs; its derivative by the chain
            # rule over every state it depends on (a modulated two-port's modulus
            # brings the tracked states in: the state-dependent term of the
            # reflected storage)
            # (nonlinear storage: its own variable y, and g = phi^-1(y) with
            # dg/dt = rate * dy/dt, rate = 1/phi'(g), the inverse function theorem)
            rate = c.energy_rate_value(value)
            y = sub(c.energy_value(value) if rate is None else value(c.symbols[0][1]))
            for Dk in sorted(y.free_symbols & set(Ds), key=lambda d: d.name):
                # a derivative may appear only in terms that cancel (two parallel
                # ports of a transformer and a gyrator): then g does not depend on it
                if cancel_coefficient(sp.diff(y, Dk)) == 0:
                    y = y.xreplace({Dk: sp.Integer(0)})
            if y.free_symbols & set(Ds):
                raise higher_index_error(name)
            dg = sp.Add(*[sp.diff(y, x) * h[x] for x in xs]) + sp.Add(
                *[sp.diff(y, u) * udots[u] for u in us])
            if rate is not None:  # a nonlinear element's energy variable, observed too
                energies[eqs.symbol(c.terms[0][1].derivative_of)] = sub(c.energy_value(value))
                dg = sub(rate) * dg
            cons.append(D - dg)
        Dsol = _solve_block(cons, Ds, storage_label(owners), system)
        h = {x: e.xreplace(Dsol) for x, e in h.items()}
        for x, e in h.items():
            bad = e.free_symbols & set(udots.values())
            if bad:
                u = next(u for u, d in udots.items() if d in bad)
                raise input_derivative_error(x, u, owners, system)
        sol = {k: e.xreplace(Dsol) for k, e in sol.items()}
        sol.update(Dsol)
    if rhs is None:
        xus = _Ordered(xs + us)
        rhs = tuple(_collect(h[x], xus) for x in xs)

    observed = {}
    for b in et:
        observed[a[b]] = sub(A_expr[b]) if not dsym else sub(A_expr[b]).xreplace(sol)
        observed[f[b]] = sub(F_expr[b]) if not dsym else sub(F_expr[b]).xreplace(sol)
    for D, _, _ in dsym.values():
        observed[D] = sol[D]
    if dsym:
        observed.update(energies)
    observed = TidyOnRead(observed)

    params = set()
    for e in rhs:
        params |= free_symbols(e)
    params = observed.add_free_symbols(params, set(xs) | set(us) | {t})
    params -= set(xs) | set(us) | {t}
    params -= {derivative_symbol(u) for u in us}
    input_values = source_values(system, [u.name for u in us], system.values)
    model = StateModel(
        name=system.name, states=tuple(xs),
        state_branches=tuple(tree.states) + tuple(b for _, b in v.tracked), inputs=tuple(us),
        parameters=tuple(sorted(params, key=lambda s: s.name)), rhs=rhs, outputs=(),
        output_exprs=(), observed=observed,
        values=MappingProxyType({k: val for k, val in system.values.items()
                                 if k not in {u.name for u in us}}),
        input_values=MappingProxyType(input_values), tree=tree, variables=v,
        rules=system.parameter_rules())
    if outputs:
        model = model.with_outputs(outputs)
    return model


#: Most monomial terms :func:`_affine_rhs` keeps for one variable before it
#: leaves a model to :func:`_collect` (a network whose paths multiply).
AFFINE_TERMS = 64


def _affine_rhs(state_eqs, causal_of, sol, known, A_expr, F_expr, xs, xus):
    """The state equations as :func:`_collect` writes them, computed from
    the causal equations as linear forms (each variable a dict from state
    or input to the monomial terms of its coefficient) instead of building,
    substituting and collecting each expression; None where that does not
    apply, and the caller takes the general route.

    It applies when every causal equation that the states need is linear
    with monomial coefficients (:func:`~lineargraph.core.model.is_monomial`:
    rational numbers times parameter symbols) and no algebraic unknown
    depends on itself through others (no coupled block); the caller has
    excluded dependent storage and tracked states.  Then each state
    equation is affine in the states and inputs with no constant term, the
    general route's structural pass (:func:`_collect_affine`) expands each
    coefficient into the same monomials, and the sum of those monomials is
    one canonical sympy ``Add``, so each coefficient (cancelled by
    :func:`~lineargraph.core.model.cancel_coefficient`) and the collected
    sum are the general route's to the last symbol; the tests compare the
    two routes on random networks.

    ``sol`` gives the algebraic unknowns in solving order (each after the
    unknowns it needs); ``causal_of`` each one's causal equation.
    """
    position = xus.position
    one = sp.S.One
    forms = {}

    def product(c, form, out):
        for x, terms in form.items():
            got = out.setdefault(x, [])
            if c is one:
                got.extend(terms)
            else:
                got.extend(c if t is one else c * t for t in terms)
            if len(got) > AFFINE_TERMS:
                return False
        return True

    def form_of(var):
        """The linear form of a variable of a causal equation; None when
        it is not one of a primary or a secondary variable's signed sum."""
        if var.which not in ("a", "f"):
            return None
        e = (A_expr if var.which == "a" else F_expr)[var.branch]
        out = {}
        for term in (e.args if e.is_Add else (e,)):
            sign, z = term.as_coeff_Mul()
            if z in forms:
                form = forms[z]
            elif z in known:
                form = {known[z]: [one]}
            elif z in position:
                form = {z: [one]}
            else:  # an unknown not formed yet (a coupled block), or anything else
                return None
            if not sign.is_Integer or not product(sign, form, out):
                return None
        return out

    def combine(c):
        if c.terms is None or c.implicit:
            return None
        out = {}
        for coef, var in c.terms:
            if not (isinstance(coef, sp.Basic) and is_monomial(coef)):
                return None
            form = form_of(var)
            if form is None or not product(coef, form, out):
                return None
        return out

    for z in sol:
        form = combine(causal_of[z])
        if form is None:
            return None
        forms[z] = form
    rhs = []
    for x in xs:
        form = combine(state_eqs[x])
        if not form:
            return None
        coeffs = {}
        for y in sorted(form, key=position.__getitem__):
            c = cancel_coefficient(add_terms(form[y]))
            if c != 0:
                coeffs[y] = c
        rhs.append(_affine_sum(coeffs, form))
    return tuple(rhs)


def _check_states_used(system, v, xs):
    """Refuse a modulus or a storage law that uses the energy variable of a
    nonlinear storage element the normal tree makes dependent (so it is no
    state): a :class:`ModelError` naming the element."""
    missing = set(v.energy.values()) - set(xs)
    if not missing:
        return
    owner = {sp.Symbol(el.state): name for name, el in system.elements.items()
             if el.state is not None}
    for name, el in system.elements.items():
        used = set()
        if el.modulated:
            used |= el.param.free_symbols
        if el.state is not None:
            used |= el.law[1].free_symbols - {sp.Symbol(el.state)}
        bad = sorted(used & missing, key=str)
        if bad:
            what = "modulus" if el.modulated else "law"
            raise ModelError(
                f"element {name!r}: its {what} uses {bad[0]}, the energy variable of "
                f"nonlinear storage element {owner[bad[0]]!r}, which the normal tree makes "
                "dependent storage, so it is not a state; keep that element in its state "
                "placement (keep_in_tree / keep_in_links) or track the integral instead")


def _solve_algebraic(eqs, known, system):
    """Solve the per-element equations for the unknown primaries."""
    unknowns = set(eqs)
    needs = {z: [s for s in e.free_symbols if s in unknowns] for z, (_, e, _) in eqs.items()}
    sol = {}
    for block, coupled in dependency_blocks(needs, key=lambda s: s.name):
        if not coupled:
            z = block[0]
            form, e, _ = eqs[z]
            if form == "x":
                sol[z] = e.xreplace(sol).xreplace(known)
                continue
        local = {}
        for z in block:
            form, e, _ = eqs[z]
            local[z] = (form, e.xreplace(sol).xreplace(known))
        what = loop_label(eqs[z][2] for z in block)
        torn = _tear(local, block) if len(block) > TEAR_MIN else None
        if torn is None:
            exprs = [z - e if form == "x" else e for z, (form, e) in local.items()]
            sol.update(_solve_block(exprs, block, what, system))
            continue
        tears, order = torn
        val = {}
        for z in order:  # each torn-off unknown, affine in the tear variables
            val[z] = local[z][1].xreplace(val)
        exprs = []
        for z in tears:
            form, e = local[z]
            e = e.xreplace(val)
            exprs.append(z - e if form == "x" else e)
        tsol = _solve_block(exprs, tears, what, system)
        sol.update(tsol)
        for z in order:
            sol[z] = val[z].xreplace(tsol)
    return sol


#: Coupled blocks of more unknowns than this are torn (:func:`_tear`)
#: before they are solved; smaller ones are solved whole.
TEAR_MIN = 8


def _tear(local, block):
    """Tear a linear coupled block: ``(tears, order)`` such that every
    unknown of ``order`` is given explicitly (``z = e``) by the unknowns
    before it and the tear variables, so only the ``tears`` are solved as
    a system; None when the block is not structurally linear.

    The tear variables are the implicit unknowns, those whose equation
    holds themselves, and, while a cycle is left, the member of a strongly
    connected component with the most dependencies in and out (ties by
    name), a Markowitz-like choice: a loop through a chain of ``n``
    resistors tears at the one link, leaving one equation instead of an
    ``n x n`` exact solve over the rational functions.  The explicit
    equations have the unit coefficient on their unknown, so the torn
    system is singular exactly when the block is (its Schur complement)."""
    bset = set(block)
    deps = {}
    tears = []
    for z in block:
        form, e = local[z]
        if affine_terms(e, bset) is None:
            return None
        d = e.free_symbols & bset
        if form != "x" or z in d:
            tears.append(z)
        deps[z] = d
    g = nx.DiGraph()
    rest = [z for z in block if z not in set(tears)]
    g.add_nodes_from(rest)
    for z in rest:
        g.add_edges_from((s_, z) for s_ in deps[z] if s_ in g)
    while True:
        cyclic = [c for c in nx.strongly_connected_components(g) if len(c) > 1]
        if not cyclic:
            break
        for c in cyclic:
            sub = g.subgraph(c)
            z = max(sorted(c, key=lambda s_: s_.name),
                    key=lambda s_: sub.in_degree(s_) * sub.out_degree(s_))
            tears.append(z)
            g.remove_node(z)
    order = list(nx.lexicographical_topological_sort(g, key=lambda s_: s_.name))
    tears.sort(key=block.index)
    return tears, order


def _solve_block(exprs, unknowns, what, system):
    """Solve ``exprs == 0`` for ``unknowns``; linear when possible.

    A linear block is solved exactly over the field of rational functions
    of its symbols (sympy's DomainMatrix), which gives each unknown as one
    cancelled fraction and detects a singular block exactly.
    """
    try:
        M, rhs = sp.linear_eq_to_matrix(exprs, unknowns)
        linear = True
    except (sp.polys.polyerrors.PolynomialError, ValueError, NotImplementedError):
        linear = False
    if linear:
        if len(unknowns) == 1:
            if M[0, 0] == 0:
                raise singular_error(what, detail=False)
            x = rhs[0] / M[0, 0]
            return {unknowns[0]: sp.cancel(x) if cancellable(x, count_ops=False) else x}
        params = {sp.Symbol(n) for n in system.parameter_names()}
        if (any(e.free_symbols - params for e in M)
                or not all(cancellable(e, count_ops=False) for e in (*M, *rhs))):
            # coefficients that depend on states or inputs (a modulated two-port's
            # ratio, a nonlinear law's slope: exact rational-function arithmetic over
            # them runs sympy's GCD for minutes), too large, or holding nested radicals
            # (the inverse of a cubic law): the same solution unexpanded (and the
            # regularity checked numerically)
            _check_regular(M, what, system)
            return dict(zip(unknowns, M.LUsolve(rhs)))
        try:
            Md = DomainMatrix.from_Matrix(M)
            bd = DomainMatrix.from_Matrix(rhs)
            Md, bd = Md.unify(bd)
            Md, bd = Md.to_field(), bd.to_field()
            x = Md.lu_solve(bd).to_Matrix()
        except DMNonInvertibleMatrixError:
            raise singular_error(what) from None
        except (CoercionFailed, NotImplementedError, ValueError):
            _check_regular(M, what, system)
            x = M.LUsolve(rhs)
        return {z: xi for z, xi in zip(unknowns, x)}
    if not expandable(*exprs, limit=CANCEL_TERMS):
        raise ModelError(
            f"{what}: the nonlinear equations are too large to solve symbolically (they expand "
            f"to more than {CANCEL_TERMS} terms); give the law in the other causal form "
            "or a smaller expression")
    try:
        sols = sp.solve(exprs, unknowns, dict=True)
    except (NotImplementedError, ValueError, TypeError) as exc:
        raise ModelError(f"{what}: sympy cannot solve the nonlinear equations ({exc})") from None
    if len(sols) != 1 or set(sols[0]) != set(unknowns):
        raise ModelError(
            f"{what}: the nonlinear equations have {len(sols)} solutions for "
            f"{', '.join(map(str, unknowns))}; give the law in the other causal form "
            "(across as a function of through or the reverse)"
        )
    return sols[0]


def _check_regular(M, what, system):
    """Raise ModelError if ``M`` is singular for generic parameter values."""
    syms = sorted(M.free_symbols, key=str)
    rng = random.Random(12345)
    vals = {s: sp.Float(system.values.get(s.name, rng.uniform(0.5, 2.0))) for s in syms}
    import numpy as np

    try:
        Mn = np.array(M.xreplace(vals).evalf(), dtype=float)
    except (TypeError, ValueError):
        return
    if Mn.size and np.linalg.matrix_rank(Mn) < Mn.shape[0]:
        raise singular_error(what)
