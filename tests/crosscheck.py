"""An independent second derivation path, for tests only.

It shares nothing with the engine's normal-tree elimination: it reads the
system graph's edge attributes (``kind``, ``etype``, ``port``, ``param``,
``domain``, ``element``) and writes, over ALL branch variables and node
potentials, one linear descriptor system in the Laplace domain::

    (s E - A) X(s) = B U(s),   X = (a_b, f_b for every branch; e_n for every node)

with

* one compatibility equation per branch through node potentials,
  ``a_b = e(n1) - e(n2)`` (every loop law at once),
* one continuity equation per node (the incidence matrix; one node per
  connected component left out, its potential fixed to zero instead),
* one elemental equation per one-port and two per two-port, from this
  module's own table of laws (not :mod:`lineargraph.core.elements`).

:func:`compare` then evaluates, at random complex frequencies and random
positive parameter values, the transfer function from every input to
every branch variable both ways (solving the descriptor system, and
``C (sI - A)^-1 B + D`` of the engine's StateModel with ``C, D`` from its
``observed`` map) and compares the characteristic polynomials
(``det(sE - A) / det(sI - A_model)`` must not depend on ``s``).

Nonlinear storage, tracked states, modulated two-ports and nonlinear
dissipators (issue 17) are compared at an operating point instead
(:func:`compare` with ``point=``): the descriptor system is then this
module's own linearization of the laws there (``phi'(e0)`` of a storage
law, the product rule ``N0 da2 + a2_0 dN`` of a modulated ratio, written
from the edge attributes ``law_expr``, ``state`` and ``modulated`` and the
graph attribute ``tracked``), every unknown of the descriptor gaining the
energy variables and tracked states; :func:`check_equilibrium` first
verifies that the point is an equilibrium of the nonlinear descriptor
equations (every law, Kirchhoff's laws through a least-squares fit of the
node potentials, every derivative zero), so the engine's operating values
are checked, not trusted.  :func:`check_point` is the same check away from
equilibrium: at any state and input, the engine's branch values with
their time derivatives (:func:`engine_rates`, from the engine's rhs or
from finite differences of a trajectory) must satisfy every nonlinear
descriptor equation, a storage law with its derivative and a modulated
two-port's full law (trajectories of both derivations agree).

Nothing here imports :mod:`lineargraph.core.tree`,
:mod:`lineargraph.core.reduction`, :mod:`lineargraph.core.formulation` or
:mod:`lineargraph.core.classification` (the domains of undeclared branches
come from :func:`lineargraph.core.validation.branch_domains`, for the names).
"""

import numpy as np
import sympy as sp

from lineargraph.core.parsing import parse_expr
from lineargraph.core.validation import branch_domains

# own copy of the conventions (names only used to match the engine's symbols)
LETTERS = {"electrical": ("V", "i"), "translational": ("U", "F"), "rotational": ("Omega", "T"),
           "fluid": ("P", "Q"), "thermal": ("Theta", "q")}

# kind -> law: "C" f = p s a;  "L" a = p s f;  "K" s f = p a;  "R" a = p f;  "G" f = p a
LAWS = {
    "capacitor": "C", "mass": "C", "inertia": "C", "fluid_capacitance": "C",
    "thermal_capacitance": "C",
    "inductor": "L", "fluid_inertance": "L",
    "spring": "K", "torsional_spring": "K",
    "resistor": "R", "fluid_resistance": "R", "thermal_resistance": "R",
    "damper": "G", "rot_damper": "G",
}


class NotLinear(Exception):
    """The system has an element the cross-check does not model."""


def branch_names(domain, key):
    a, f = LETTERS[domain]
    return f"{a}_{key}", f"{f}_{key}"


def descriptor(system, point=None):
    """``(E, A, B, xnames, inputs, params)`` as sympy matrices of the
    parameter symbols; ``xnames`` names every unknown, ``inputs`` the
    source names.  With ``point`` (every unknown's and input's operating
    value by name, numbers) the laws are linearized there, and nonlinear
    elements are allowed."""
    g = system.graph
    # a source or two-port declared before the element that fixes its nodes'
    # domain has none stored: its domain (only used for the variable names) is
    # told from its neighbours, as the declaration states them
    domains, _ = branch_domains(system)
    edges = sorted(((u, v, k, dict(d, domain=d["domain"] or domains[k]))
                    for u, v, k, d in g.edges(keys=True, data=True)),
                   key=lambda e: (e[3]["order"], e[3]["port"]))
    nodes = sorted({n for e in edges for n in e[:2]}, key=str)
    keys = [e[2] for e in edges]
    idx = {}
    xnames = []
    for u, v, k, d in edges:
        an, fn = branch_names(d["domain"], k)
        idx[("a", k)] = len(xnames); xnames.append(an)
        idx[("f", k)] = len(xnames); xnames.append(fn)
    for n in nodes:
        idx[("e", n)] = len(xnames); xnames.append(f"e[{n}]")
    tracked = dict(g.graph.get("tracked", {}))
    named = [d["state"] for u, v, k, d in edges if d.get("state")] + list(tracked)
    if named and point is None:
        raise NotLinear(f"states {named} of nonlinear storage or tracking: give point=")
    for x in named:
        idx[("x", x)] = len(xnames); xnames.append(x)
    inputs = [d["element"] for u, v, k, d in edges if d["etype"] in ("SA", "ST")]
    nx_, nu = len(xnames), len(inputs)
    E = sp.zeros(nx_, nx_)
    A = sp.zeros(nx_, nx_)
    B = sp.zeros(nx_, nu)
    row = [0]

    def new():
        r = row[0]
        row[0] += 1
        return r

    params = set()

    def linear_terms(r, expr, own=None):
        """Add the linearization of ``expr`` at ``point`` to row ``r``: its
        derivative by every named state and input (``own``: the row's own
        energy variable, a column too); the rest of its symbols are parameters."""
        op = {sp.Symbol(k): sp.Float(v) for k, v in point.items()}
        if own is not None:  # a dissipator's law in its own a and f
            op.update({sp.Symbol(w): sp.Float(point[xnames[i]]) for w, i in own.items()})
        for y in sorted(expr.free_symbols, key=str):
            dy = sp.diff(expr, y).xreplace(op)
            if y.name in inputs:
                B[r, inputs.index(y.name)] += dy
            elif ("x", y.name) in idx:
                A[r, idx[("x", y.name)]] += dy
            elif y.name in ("a", "f") and own is not None:
                A[r, own[y.name]] += dy
            else:
                params.add(y)
        params.update(s_ for s_ in (expr.free_symbols - {sp.Symbol(k) for k in point})
                      if s_.name not in inputs and s_.name not in ("a", "f"))

    # compatibility through potentials
    for u, v, k, d in edges:
        r = new()
        A[r, idx[("a", k)]] = -1
        A[r, idx[("e", u)]] += 1
        A[r, idx[("e", v)]] -= 1
    # continuity: components by union-find on the edges
    parent = {n: n for n in nodes}

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for u, v, k, d in edges:
        parent[find(u)] = find(v)
    refs = {}
    for n in nodes:
        refs.setdefault(find(n), n)
    ref_nodes = set(refs.values())
    for n in nodes:
        r = new()
        if n in ref_nodes:
            A[r, idx[("e", n)]] = 1  # potential reference: e = 0
            continue
        for u, v, k, d in edges:
            if u == n:
                A[r, idx[("f", k)]] += 1
            if v == n:
                A[r, idx[("f", k)]] -= 1
    # elemental laws
    by_element = {}
    for u, v, k, d in edges:
        by_element.setdefault(d["element"], []).append((u, v, k, d))
    for name, es in by_element.items():
        d0 = es[0][3]
        et = d0["etype"]
        if et == "SA" or et == "ST":
            k = es[0][2]
            r = new()
            A[r, idx[("a" if et == "SA" else "f", k)]] = -1
            B[r, inputs.index(name)] = 1
            continue
        if et in ("TF", "GY") and d0.get("modulated"):
            if point is None:
                raise NotLinear(f"modulated two-port {name!r}: give point=")
            es = sorted(es, key=lambda e: e[3]["port"])
            (k1, k2) = es[0][2], es[1][2]
            p = parse_expr(d0["param"], "crosscheck")
            op = {sp.Symbol(k): sp.Float(v) for k, v in point.items()}
            p0 = p.xreplace(op)
            r1, r2 = new(), new()
            n1, m1 = branch_names(d0["domain"], k1)
            n2, m2 = branch_names(es[1][3]["domain"], k2)
            # TF: a1 = N a2, f2 = -N f1; GY: a1 = G f2, a2 = -G f1; each
            # linearized by the product rule (N0 dx + x0 dN)
            if et == "TF":
                rows = ((r1, ("a", k1), ("a", k2), point[n2], 1), (r2, ("f", k2), ("f", k1),
                                                                    point[m1], -1))
            else:
                rows = ((r1, ("a", k1), ("f", k2), point[m2], 1), (r2, ("a", k2), ("f", k1),
                                                                    point[m1], -1))
            for r, lhs, other, other0, sign in rows:
                A[r, idx[lhs]] = -1
                A[r, idx[other]] += sign * p0
                linear_terms(r, sign * other0 * p)
            continue
        if et in ("TF", "GY"):
            es = sorted(es, key=lambda e: e[3]["port"])
            (k1, k2) = es[0][2], es[1][2]
            p = parse_expr(d0["param"], "crosscheck")
            params |= p.free_symbols
            r1, r2 = new(), new()
            if et == "TF":  # a1 = N a2, f2 = -N f1
                A[r1, idx[("a", k1)]] = -1; A[r1, idx[("a", k2)]] = p
                A[r2, idx[("f", k2)]] = -1; A[r2, idx[("f", k1)]] = -p
            else:  # a1 = G f2, a2 = -G f1
                A[r1, idx[("a", k1)]] = -1; A[r1, idx[("f", k2)]] = p
                A[r2, idx[("a", k2)]] = -1; A[r2, idx[("f", k1)]] = -p
            continue
        if d0["kind"] in ("nonlinear_A", "nonlinear_T", "nonlinear") and point is not None:
            k = es[0][2]
            a, f = idx[("a", k)], idx[("f", k)]
            law = parse_expr(d0["law_expr"], "crosscheck")
            if d0["kind"] == "nonlinear":  # f = g(a) or a = h(f)
                r = new()
                A[r, f if d0["law"] == "through" else a] = -1
                linear_terms(r, law, own={"a": a, "f": f})
                continue
            e = idx[("x", d0["state"])]
            r1, r2 = new(), new()
            own, other = (a, f) if d0["kind"] == "nonlinear_A" else (f, a)
            E[r1, e] = 1; A[r1, other] = 1  # e' = f (A-type), e' = a (T-type)
            A[r2, own] = -1  # a = phi(e) (A-type), f = phi(e) (T-type)
            linear_terms(r2, law)
            continue
        law = LAWS.get(d0["kind"])
        if law is None:
            raise NotLinear(f"element {name!r} of kind {d0['kind']!r}")
        k = es[0][2]
        p = sp.Symbol(d0["param"])
        params.add(p)
        a, f = idx[("a", k)], idx[("f", k)]
        r = new()
        if law == "C":  # p a' = f
            E[r, a] = p; A[r, f] = 1
        elif law == "L":  # p f' = a
            E[r, f] = p; A[r, a] = 1
        elif law == "K":  # f' = p a
            E[r, f] = 1; A[r, a] = p
        elif law == "R":  # 0 = -a + p f
            A[r, a] = -1; A[r, f] = p
        else:  # 0 = -f + p a
            A[r, f] = -1; A[r, a] = p
    for x, b in tracked.items():  # x' = a_b
        r = new()
        E[r, idx[("x", x)]] = 1; A[r, idx[("a", b)]] = 1
    assert row[0] == nx_, (row[0], nx_)
    return E, A, B, xnames, inputs, params


def operating_values(system, model, states, inputs, values):
    """Every branch variable's, named state's and input's value by name at
    the engine's state and input values ``states``, ``inputs`` (name to
    number) and parameter ``values``, from ``model.observed``: the point
    :func:`check_equilibrium` verifies and :func:`compare` linearizes at."""
    sub = {sp.Symbol(k): sp.Float(v) for k, v in {**states, **inputs, **values}.items()}
    point = {str(k): float(sp.sympify(e).xreplace(sub)) for k, e in model.observed.items()
             if not str(k).endswith("/dt")}
    point.update(states)
    point.update(inputs)
    # the energy variable of dependent nonlinear storage (no state): its law
    # solved here for the element's operating across or through value
    domains, _ = branch_domains(system)
    for u, v, k, d in system.graph.edges(keys=True, data=True):
        if d.get("state") and d["state"] not in point:
            a_name, f_name = branch_names(d["domain"] or domains[k], k)
            own = point[a_name if d["kind"] == "nonlinear_A" else f_name]
            e = sp.Symbol(d["state"])
            law = parse_expr(d["law_expr"], "crosscheck").xreplace(
                {q: sp.Float(x) for q, x in values.items() for q in [sp.Symbol(q)]})
            point[d["state"]] = float(sp.nsolve(law - own, e, 0.0))
    return point


def check_equilibrium(system, point, values, tol=1e-9):
    """Verify that ``point`` (:func:`operating_values`) is an equilibrium of
    the nonlinear descriptor equations of ``system`` with parameter
    ``values``: :func:`check_point` with every derivative zero."""
    check_point(system, point, values, None, tol)


def check_point(system, point, values, rates=None, tol=1e-9):
    """Verify that ``point`` (:func:`operating_values`: every branch
    variable's, named state's and input's value) with the time derivatives
    ``rates`` (name to number, :func:`engine_rates`) satisfies the nonlinear
    descriptor equations of ``system`` with parameter ``values``: every
    elemental law from this module's own table (a linear storage law with
    its derivative, ``p a' = f``, ``p f' = a``, ``f' = p a``; a nonlinear
    storage law ``a = phi(e)`` with ``e' = f`` (A-type) or ``f = phi(e)``
    with ``e' = a`` (T-type); a modulated two-port's full law ``a1 = N(x)
    a2``, ``f2 = -N(x) f1`` at the point's states), every tracked state's
    ``x' = a_b``, every node's through variables summing to zero, and node
    potentials existing for the across variables (least squares).  With
    ``rates=None`` every derivative is zero (an equilibrium).  Raise
    :class:`Mismatch` naming the first equation that fails (relative to
    the largest value or rate)."""
    g = system.graph
    domains, _ = branch_domains(system)
    vals = {sp.Symbol(k): sp.Float(v) for k, v in {**point, **values}.items()}
    edges = list(g.edges(keys=True, data=True))
    names = {k: branch_names(d["domain"] or domains[k], k) for _, _, k, d in edges}
    av = {k: point[names[k][0]] for _, _, k, d in edges}
    fv = {k: point[names[k][1]] for _, _, k, d in edges}

    def rate(name):
        if rates is None:
            return 0.0
        if name not in rates:
            raise Mismatch(f"no derivative given for {name}")
        return rates[name]

    scale = max([1.0] + [abs(x) for x in list(av.values()) + list(fv.values())]
                + [abs(x) for x in (rates or {}).values()])
    res = []
    nodes = sorted({n for e in edges for n in e[:2]}, key=str)
    for n in nodes:
        res.append((f"continuity at node {n}", sum(fv[k] for u, _, k, _ in edges if u == n)
                    - sum(fv[k] for _, v, k, _ in edges if v == n)))
    inc = np.zeros((len(edges), len(nodes)))
    for i, (u, v, k, d) in enumerate(edges):
        inc[i, nodes.index(u)], inc[i, nodes.index(v)] = 1, -1
    avec = np.array([av[k] for _, _, k, _ in edges])
    pot = np.linalg.lstsq(inc, avec, rcond=None)[0]
    res.append(("compatibility (node potentials)", float(np.max(np.abs(inc @ pot - avec)))
                if len(edges) else 0.0))
    for u, v, k, d in edges:
        kind, et = d["kind"], d["etype"]
        p = parse_expr(d["param"], "crosscheck").xreplace(vals) if d.get("param") else None
        if et in ("SA", "ST"):
            res.append((f"source {k}", (av if et == "SA" else fv)[k] - point[d["element"]]))
        elif kind in ("nonlinear_A", "nonlinear_T"):
            law = float(parse_expr(d["law_expr"], "crosscheck").xreplace(vals))
            own, other = (av, fv) if kind == "nonlinear_A" else (fv, av)
            res += [(f"law of {k}", own[k] - law),
                    (f"{k}: derivative of its state", other[k] - rate(d["state"]))]
        elif kind == "nonlinear":
            law = parse_expr(d["law_expr"], "crosscheck").xreplace(
                {sp.Symbol("a"): av[k], sp.Symbol("f"): fv[k]}).xreplace(vals)
            res.append((f"law of {k}", (fv if d["law"] == "through" else av)[k] - float(law)))
        elif et in ("TF", "GY") and d["port"] == 1:
            k2 = next(k_ for _, _, k_, d_ in edges if d_["element"] == d["element"] and
                      d_["port"] == 2)
            if et == "TF":
                res += [(f"law of {k}", av[k] - float(p) * av[k2]),
                        (f"law of {k2}", fv[k2] + float(p) * fv[k])]
            else:
                res += [(f"law of {k}", av[k] - float(p) * fv[k2]),
                        (f"law of {k2}", av[k2] + float(p) * fv[k])]
        elif kind in LAWS:
            law = LAWS[kind]
            a_, f_ = names[k]
            r = {"C": lambda: float(p) * rate(a_) - fv[k], "L": lambda: float(p) * rate(f_) - av[k],
                 "K": lambda: rate(f_) - float(p) * av[k],
                 "R": lambda: av[k] - float(p) * fv[k], "G": lambda: fv[k] - float(p) * av[k]}[law]()
            res.append((f"law of {k}" + (" at rest" if rates is None and law in "CLK" else ""), r))
    for x, b in g.graph.get("tracked", {}).items():
        res.append((f"tracked state {x}: derivative", av[b] - rate(x)))
    for what, r in res:
        if abs(r) > tol * scale:
            if rates is None:
                raise Mismatch(f"the operating point is no equilibrium of the descriptor "
                               f"equations: {what} leaves {r:.3g}")
            raise Mismatch(f"the point does not satisfy the descriptor equations: {what} "
                           f"leaves {r:.3g} (scale {scale:.3g})")


def engine_rates(model, states, inputs, values, xdot, input_rates=None):
    """The time derivative of every branch variable of ``model.observed``
    and of every state, by the chain rule through the observed expressions,
    at the state and input values ``states``, ``inputs`` and parameter
    ``values`` (name to number), given the states' derivatives ``xdot``
    (name to number: from the engine's rhs, or from finite differences of
    a trajectory) and the inputs' (``input_rates``, default zero)."""
    input_rates = input_rates or {}
    sub = {sp.Symbol(k): sp.Float(v) for k, v in {**states, **inputs, **values}.items()}
    dsub = {sp.Symbol(f"d{u}/dt"): sp.Float(input_rates.get(u, 0.0)) for u in inputs}
    out = {x.name: float(xdot[x.name]) for x in model.states}
    for sym, e in model.observed.items():
        if str(sym).endswith("/dt") or str(sym) in out:
            continue
        e = sp.sympify(e)
        r = sum((sp.diff(e, x).xreplace(sub) * sp.Float(xdot[x.name]) for x in model.states),
                sp.Float(0))
        r += sum((sp.diff(e, sp.Symbol(u)).xreplace(sub) * sp.Float(input_rates.get(u, 0.0))
                  for u in inputs), sp.Float(0))
        out[str(sym)] = float(sp.sympify(r).xreplace(dsub))
    return out


def _num(M, vals):
    if M.shape[0] == 0 or M.shape[1] == 0:
        return np.zeros(M.shape, dtype=complex)
    return np.array(M.xreplace(vals).evalf(), dtype=complex)


class Mismatch(AssertionError):
    """The engine and the cross-check disagree."""


def engine_matrices(model, vals):
    """Numeric ``A, B`` and, for every branch variable name, its ``(c, d)``
    rows from ``model.observed``."""
    xs, us = list(model.states), list(model.inputs)
    Am = _num(model.A, vals)
    Bm = _num(model.B, vals)
    obs = {}
    for sym, e in model.observed.items():
        if sym.name.startswith("d") and sym.name.endswith("/dt"):
            continue
        e = sp.sympify(e).xreplace(vals)
        c = np.array([complex(sp.diff(e, x)) for x in xs], dtype=complex)
        dd = np.array([complex(sp.diff(e, u)) for u in us], dtype=complex)
        # an observed variable may need an input's derivative (a capacitor
        # straight across a voltage source): d(u)/dt contributes s*U(s)
        ds = np.array([complex(sp.diff(e, sp.Symbol(f"d{u.name}/dt"))) for u in us], dtype=complex)
        rest = e.free_symbols - set(xs) - set(us) - {sp.Symbol(f"d{u.name}/dt") for u in us}
        if rest:
            raise Mismatch(f"observed {sym} = {e} has unexpected symbols {sorted(map(str, rest))}")
        obs[sym.name] = (c, dd, ds)
    for i, x in enumerate(xs):  # a state named by itself (tracked, nonlinear storage)
        if x.name not in obs:
            obs[x.name] = (np.eye(len(xs), dtype=complex)[i], np.zeros(len(us), dtype=complex),
                           np.zeros(len(us), dtype=complex))
    return Am, Bm, obs


def compare(system, model, rng, n_freq=3, rtol=1e-6, point=None, values=None):
    """Compare ``model`` (the engine's) with the descriptor system of
    ``system`` at ``n_freq`` random complex frequencies and one random set
    of positive parameter values; raise :class:`Mismatch` on a difference.
    With ``point`` (:func:`operating_values`, an equilibrium) and the
    parameter ``values`` (name to number), ``model`` is the engine's
    linearization there and the descriptor system this module's own.

    Returns the number of transfer-function entries compared.
    """
    E, A, B, xnames, inputs, params = descriptor(system, point)
    params |= set(model.parameters)
    if values is not None:
        vals = {p: sp.Float(values[p.name]) for p in sorted(params, key=str)}
    else:
        vals = {p: sp.Float(float(np.exp(rng.uniform(np.log(0.3), np.log(3.0))))) for p in
                sorted(params, key=str)}
    En, An, Bn = _num(E, vals), _num(A, vals), _num(B, vals)
    Am, Bm, obs = engine_matrices(model, vals)
    eng_inputs = [u.name for u in model.inputs]
    if sorted(eng_inputs) != sorted(inputs):
        raise Mismatch(f"inputs differ: engine {eng_inputs}, cross-check {inputs}")
    perm = [inputs.index(u) for u in eng_inputs]
    Bn = Bn[:, perm] if Bn.size else Bn
    missing = [x for x in xnames if not x.startswith("e[") and x not in obs]
    if missing:
        raise Mismatch(f"engine model has no observed expression for {missing[:3]}")
    n = model.order
    ratios = []
    count = 0
    for _ in range(n_freq):
        s = complex(rng.uniform(-1.5, 1.5), rng.uniform(0.3, 2.5))
        M = s * En - An
        dM = np.linalg.det(M)
        dm = np.linalg.det(s * np.eye(n) - Am) if n else 1.0
        ratios.append(dM / dm)
        X = np.linalg.solve(M, Bn) if Bn.size else np.zeros((len(xnames), 0))
        R = np.linalg.solve(s * np.eye(n) - Am, Bm) if n else np.zeros((0, len(eng_inputs)))
        H = {}
        for i, name in enumerate(xnames):
            if name.startswith("e["):
                continue
            c, dd, ds = obs[name]
            H[name] = (X[i], (c @ R + dd if n else dd) + s * ds)
        scale = max([1.0] + [float(np.max(np.abs(h))) for h, _ in H.values() if h.size])
        for name, (h_desc, h_eng) in H.items():
            count += h_desc.size
            if not np.allclose(h_desc, h_eng, rtol=rtol, atol=rtol * scale):
                raise Mismatch(
                    f"transfer function to {name} differs at s={s:.4g}: cross-check {h_desc}, "
                    f"engine {h_eng} (parameters {dict((str(k), float(v)) for k, v in vals.items())})")
    r0 = ratios[0]
    if abs(r0) < 1e-300:
        raise Mismatch("the descriptor system is singular but the engine derived a model")
    for r in ratios[1:]:
        if abs(r - r0) > 1e-6 * max(abs(r0), abs(r)):
            raise Mismatch(
                f"characteristic polynomials differ: det(sE-A)/det(sI-A_model) = {ratios} "
                f"is not constant (engine order {n})")
    return count


def classify(system, rng, n_freq=3):
    """Why a network has no explicit state model, as the cross-check sees it:
    ``"singular"`` (det(sE - A) vanishes), ``"improper"`` (some branch
    variable grows with s, i.e. needs an input's derivative) or
    ``"regular"``."""
    E, A, B, xnames, inputs, params = descriptor(system)
    vals = {p: sp.Float(float(np.exp(rng.uniform(np.log(0.3), np.log(3.0))))) for p in params}
    En, An, Bn = _num(E, vals), _num(A, vals), _num(B, vals)
    for _ in range(n_freq):
        s = complex(rng.uniform(-1.5, 1.5), rng.uniform(0.3, 2.5))
        M = s * En - An
        if np.linalg.matrix_rank(M, tol=1e-9 * max(1.0, np.abs(M).max())) < M.shape[0]:
            return "singular"
    if Bn.size:
        growth = []
        for s in (1e3j, 1e5j):
            X = np.linalg.solve(s * En - An, Bn)
            growth.append(np.abs(X).max())
        if growth[1] > 10 * growth[0] and growth[1] > 1e2:
            return "improper"
    return "regular"


def compare_numeric(system, ss, values, rng, n_freq=3, rtol=1e-6):
    """Compare a numeric state space ``ss`` (dense, from
    ``numeric_state_space(system, outputs=..., params=values)``) with the
    descriptor system of ``system`` at the same parameter ``values`` (name
    to float): the transfer function from every input to every output of
    ``ss`` and the characteristic polynomial, at ``n_freq`` random complex
    frequencies; raise :class:`Mismatch` on a difference.

    Returns the number of transfer-function entries compared.
    """
    E, A, B, xnames, inputs, params = descriptor(system)
    vals = {p: sp.Float(float(values[p.name])) for p in params}
    En, An, Bn = _num(E, vals), _num(A, vals), _num(B, vals)
    if sorted(ss.inputs) != sorted(inputs):
        raise Mismatch(f"inputs differ: engine {list(ss.inputs)}, cross-check {inputs}")
    perm = [inputs.index(u) for u in ss.inputs]
    Bn = Bn[:, perm] if Bn.size else Bn
    rows = [xnames.index(o) for o in ss.outputs]
    Am, Bm, Cm, Dm = (np.asarray(M, dtype=complex) for M in (ss.A, ss.B, ss.C, ss.D))
    n = Am.shape[0]
    ratios, count = [], 0
    for _ in range(n_freq):
        s = complex(rng.uniform(-1.5, 1.5), rng.uniform(0.3, 2.5))
        M = s * En - An
        ratios.append(np.linalg.det(M) / (np.linalg.det(s * np.eye(n) - Am) if n else 1.0))
        X = np.linalg.solve(M, Bn)[rows]
        H = Cm @ np.linalg.solve(s * np.eye(n) - Am, Bm) + Dm if n else Dm
        scale = max(1.0, float(np.abs(X).max()) if X.size else 1.0)
        for i, name in enumerate(ss.outputs):
            count += X.shape[1]
            if not np.allclose(X[i], H[i], rtol=rtol, atol=rtol * scale):
                raise Mismatch(f"transfer function to {name} differs at s={s:.4g}: cross-check "
                               f"{X[i]}, numeric engine {H[i]}")
    for r in ratios[1:]:
        if abs(r - ratios[0]) > 1e-6 * max(abs(ratios[0]), abs(r)):
            raise Mismatch(f"characteristic polynomials differ: {ratios} is not constant")
    return count
