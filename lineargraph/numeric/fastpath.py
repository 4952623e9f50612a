"""Numeric fast path: A, B, C, D straight from the normal tree, no sympy algebra.

When every parameter has a number, the state-space matrices of a linear
system follow from the normal tree by sparse linear algebra alone:

* every secondary variable is a signed sum of primaries (the fundamental
  cut-sets and loops, kept as sparse rows);
* every non-state, non-source primary (D-type elements, two-port ports,
  dependent storage) has one elemental equation, the causal form of its law
  (:func:`lineargraph.core.formulation.causal_equations`, the laws of
  :mod:`lineargraph.core.laws` with numbers for the coefficients); those are
  ordered by their dependencies (strongly connected components,
  :func:`lineargraph.core.reduction.dependency_blocks`) and
  substituted in order, so only the coupled blocks (algebraic loops among
  D-type elements and two-ports) are solved: dense up to
  :data:`DENSE_BLOCK` unknowns, sparse LU above (a chain of 100,000
  resistors closed by a capacitor is one such loop);
* dependent storage is handled as in :mod:`lineargraph.core.reduction` (with
  the same checks and error messages): the
  derivative ``D`` of each dependent energy variable ``g(x, u)`` satisfies
  ``D = dg/dx x' + dg/du u'`` with ``x' = h(x, u, D)``, one small linear
  system for all the ``D``.

The states, inputs and their order are those of the symbolic
:meth:`lineargraph.System.state_model`, so the matrices agree with
``model.A`` etc. evaluated at the same values.  The cost grows about
linearly with the size of a network whose algebraic loops stay small.

Examples
--------
>>> from lineargraph.core.generators import rlc_ladder
>>> ss = numeric_state_space(rlc_ladder(1, values="unit"), outputs=["V_C1"])
>>> ss.states, ss.inputs, ss.outputs
(('i_L1', 'V_C1'), ('Vs',), ('V_C1',))
>>> ss.A
array([[-1., -1.],
       [ 1.,  0.]])
>>> ss.C, ss.D
(array([[0., 1.]]), array([[0.]]))
"""

import math
import warnings

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla
import sympy as sp

from ..core.domains import DOMAINS
from ..core.elements import EnergyType
from ..core.formulation import causal_equations
from ..core.reduction import (dependency_blocks, higher_index_error, input_derivative_error,
                              loop_label, singular_error, source_values, storage_label)
from .._api import checked_arguments, params_alias
from ..core.parameters import check_not_singular, resolve_parameters
from ..core.system import System
from ..exceptions import ArgumentError, ModelError, ParameterError
from ..core.tree import gc_paused
from .graph_arrays import BranchArrays, state_rows, tree_and_laws
from .lti import LTI

__all__ = ["numeric_state_space", "DENSE_LIMIT", "DENSE_BLOCK"]

#: Largest order for which ``sparse=None`` returns dense numpy arrays.
DENSE_LIMIT = 200

# relative size below which a numeric coefficient counts as zero
_TOL = 1e-12




def _param_value(p, vals, element):
    """The number of parameter expression ``p`` of ``element``."""
    if p.is_Symbol:
        try:
            return float(vals[p.name])
        except KeyError:
            raise ParameterError(
                f"element {element!r}: parameter {p.name} has no value; pass params= or "
                "System.set_values, or use the symbolic state_model"
            ) from None
    missing = sorted(s.name for s in p.free_symbols if s.name not in vals)
    if missing:
        raise ParameterError(
            f"element {element!r}: parameter {missing[0]} has no value; pass params= or "
            "System.set_values, or use the symbolic state_model"
        )
    return float(p.xreplace({s: sp.Float(vals[s.name]) for s in p.free_symbols}))


def _combine(out, row, c):
    for k, v in row.items():
        out[k] = out.get(k, 0.0) + c * v


@checked_arguments
def numeric_state_space(system, outputs=None, params=None, *, keep_in_tree=None,
                        keep_in_links=None, sparse=None, values=None, constant_inputs=()):
    """The numeric state-space matrices of a linear ``system``.

    Parameters
    ----------
    system : lineargraph.System
    outputs : sequence of str, optional
        Names of branch variables (``"V_R1"``, ``"i_L2"``), states or
        inputs; default none (``C`` and ``D`` have no rows).
    params : dict, optional
        Parameter values by name, overriding ``system.values``.
    keep_in_tree, keep_in_links : sequence of str, optional
        Tree requests as for :meth:`lineargraph.System.state_model`
        (default: the system's own).
    sparse : bool, optional
        scipy.sparse CSR matrices (True), dense numpy arrays (False) or
        by size (None: sparse above :data:`DENSE_LIMIT` states).
    values : dict, optional
        Deprecated alias of ``params``.
    constant_inputs : iterable of str, optional
        Inputs that hold one value whatever is simulated: their
        derivatives are zero, so dependent storage driven by them is no
        error (as for :func:`lineargraph.core.reduction.state_model`: a
        stuck friction element, an across source of value 0).

    Returns
    -------
    lineargraph.numeric.lti.LTI

    Raises
    ------
    ModelError
        For a nonlinear element (named), a singular algebraic loop, a
        higher-index dependent storage or a model that needs the
        derivative of an input.
    ParameterError
        For a parameter without a value or an unknown name in ``params``.

    Examples
    --------
    Two inertias through a gear: ``J1`` is dependent storage, reflected
    onto ``J2`` (``J2 + n**2 J1 = 5``).

    >>> import lineargraph as lg
    >>> s = lg.System()
    >>> s.torque_source("Ts", "w1"); s.inertia("J1", "w1", value=1.0)
    >>> s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=2.0)
    >>> s.inertia("J2", "w2", value=1.0); s.rot_damper("B2", "w2", value=0.5)
    >>> ss = numeric_state_space(s)
    >>> ss.states, ss.A, ss.B
    (('Omega_J2',), array([[-0.1]]), array([[0.4]]))
    """
    params = params_alias("numeric_state_space", params, values)
    if not isinstance(system, System):
        raise ArgumentError(
            f"numeric_state_space() reads the graph of a System, got {type(system).__name__}"
            "; for a StateModel or a closed loop use LTI.from_model(model.state_model() "
            "or model)")
    with gc_paused():
        return _numeric_state_space(system, outputs, params, keep_in_tree, keep_in_links, sparse,
                                    constant_inputs)


def _numeric_state_space(system, outputs, params, keep_in_tree, keep_in_links, sparse,
                         constant_inputs=()):
    if system.tracked:  # states the normal tree does not give: the symbolic path has them
        raise ModelError(
            f"system {system.name!r}: tracked state {next(iter(system.tracked))} "
            "(System.track): the numeric fast path derives the normal tree's states only; use "
            "System.state_model (and LTI.from_model when it is linear)")
    if any(d.get("modulated") for d in system._first_data()):  # (the elements' stored data)
        for el in system.elements.values():
            if el.modulated:
                raise ModelError(
                    f"element {el.name!r} is a modulated two-port (its modulus depends on "
                    "states or inputs); the numeric fast path handles linear systems only (use "
                    "System.state_model and linearize it)")
    vals = resolve_parameters(sorted(system.parameter_names()), system.values, params,
                              where=f"system {system.name!r}", also=system.input_names(),
                              allow_missing=True, rules=system.parameter_rules())
    if sparse not in (None, True, False):
        raise ParameterError(f"sparse must be None, True or False, got {sparse!r}")
    out_names = tuple(str(o) for o in outputs) if outputs is not None else ()
    rows = None
    requests = (system.keep_in_tree if keep_in_tree is None else keep_in_tree,
                system.keep_in_links if keep_in_links is None else keep_in_links)
    if not any(len(r) for r in requests):  # the arrays (graph_arrays): the same tree and laws, no objects
        rows = _array_rows(system, vals, out_names)
    if rows is None:
        rows = _dict_rows(system, vals, keep_in_tree, keep_in_links, out_names)
    return _assemble(system, *rows, out_names, vals, params, sparse, constant_inputs)


def _array_rows(system, vals, out_names):
    """The rows of :func:`_dict_rows` from the arrays of
    :mod:`lineargraph.numeric.graph_arrays` (no tree requests), or None where
    they leave the system to the reference path."""
    ba = BranchArrays(system)
    if not ba.settled():  # the full validation: its errors, and the domains it tells
        system.validate()
        ba = BranchArrays(system)
    laws = tree_and_laws(system, ba, vals)
    if laws is None:
        return None
    index = {b: i for i, b in enumerate(ba.keys)}
    src = [ba.keys[i] for i in ba.sources()]
    wanted = [(w, index[b]) for w, b in _output_targets(system, ba.keys, src, out_names)]
    arrays = state_rows(ba, *laws, wanted)
    if arrays is None:
        return None
    st, sr, dp, H, G, C = arrays
    keys = ba.keys
    return ([keys[i] for i in st], [keys[i] for i in sr], [keys[i] for i in dp],
            {keys[i]: keys[i] for i in dp}, H, G, C, ba.energy_names(st))


def _output_targets(system, order, src, out_names):
    """``(which, branch)`` of every output name: ``"a"``/``"f"`` for a branch
    variable, ``"u"`` for an input (``src``: the source branches)."""
    if not out_names:
        return []
    lookup = {}
    for b in order:
        dom = DOMAINS[system.branch(b)[2]["domain"]]
        lookup[dom.across_name(b)] = ("a", b)
        lookup[dom.through_name(b)] = ("f", b)
    for b in src:
        lookup.setdefault(system.branch(b)[2]["element"], ("u", b))
    out = []
    for o in out_names:
        if o not in lookup:
            raise ModelError(
                f"output {o!r}: the numeric fast path takes names of branch variables, states "
                "or inputs (e.g. " + ", ".join(list(lookup)[:4]) + " ...)"
            )
        out.append(lookup[o])
    return out


def _dict_rows(system, vals, keep_in_tree, keep_in_links, out_names):
    """The reference path: the normal tree (:func:`lineargraph.core.tree.normal_tree`)
    and the causal equations (:func:`lineargraph.core.formulation.causal_equations`)
    substituted in dependency order, each unknown a dict of columns.  Returns
    ``(states, sources, dependent, owner, H, G, C, state names)`` as
    :func:`_assemble` takes them (``owner``: dependent storage branch -> its
    element)."""
    tree = system.normal_tree(keep_in_tree, keep_in_links)
    et = tree.etypes
    in_tree = tree.tree_set
    order = sorted(et, key={b: i for i, b in enumerate(system.branches)}.get)

    # columns: states, then inputs, then derivatives of dependent storage
    states = tuple(tree.states)
    xcol = {b: i for i, b in enumerate(states)}
    src = [b for b in order if et[b].is_source]
    nx, nu = len(states), len(src)
    ucol = {b: nx + j for j, b in enumerate(src)}
    known_col = dict(xcol)
    known_col.update(ucol)

    def across(b):
        return ((b, 1.0),) if b in in_tree else tree.loops[b]

    def through(b):
        return ((b, 1.0),) if b not in in_tree else tree.cutsets[b]

    def expand(var):
        """A variable as ``[(primary or (branch, "D"), coef)]``."""
        if var.is_derivative:
            return (((var.branch, "D"), 1.0),)
        return across(var.branch) if var.which == "a" else through(var.branch)

    def number(el):
        if not el.kind.law.linear:
            raise ModelError(
                f"element {el.name!r} is nonlinear; the numeric fast path handles linear systems "
                "only (use System.state_model and linearize it)"
            )
        v = _param_value(el.param, vals, el.name)
        if v == 0 or not math.isfinite(v):  # a law divides by it for some placements
            check_not_singular([1 / el.param], vals, rules=system.parameter_rules(),
                               where=f"system {system.name!r}")
        return v

    # one equation per unknown primary: z_b = sum(c * primary) + sum(c * D)
    eqs = {}
    owner = {}
    state_eq = {}
    dep = []  # dependent storage branches, in declaration order of their elements
    energy = {}  # dependent storage branch -> its energy variable
    for name, c in causal_equations(system, tree, param=number):
        b = c.target.branch
        owner[b] = name
        terms = [(x, k * cc) for k, var in c.terms for x, cc in expand(var)]
        if c.role == "state":
            state_eq[b] = terms
            continue
        if c.role == "dependent":
            dep.append(b)
            energy[b] = c.terms[0][1].derivative_of
        eqs[b] = terms
    nD = len(dep)
    dcol = {b: nx + nu + j for j, b in enumerate(dep)}

    # dependency order of the unknowns (strongly connected components)
    blocks = dependency_blocks({b: [x for x, c in terms if x in eqs] for b, terms in eqs.items()})

    R = {}  # unknown branch -> {column: value}

    def resolve(terms, skip=()):
        out = {}
        for x, c in terms:
            if isinstance(x, tuple):  # ("branch", "D")
                out[dcol[x[0]]] = out.get(dcol[x[0]], 0.0) + c
                continue
            col = known_col.get(x)
            if col is not None:
                out[col] = out.get(col, 0.0) + c
            elif x not in skip:
                _combine(out, R[x], c)
        return out

    for block, coupled in blocks:
        if not coupled:
            b = block[0]
            R[b] = resolve(eqs[b])
            continue
        bset = set(block)
        pos = {b: i for i, b in enumerate(block)}
        m = len(block)
        rows, cols, vals_ = list(range(m)), list(range(m)), [1.0] * m
        rhs_rows = []
        for i, b in enumerate(block):
            for x, c in eqs[b]:
                if not isinstance(x, tuple) and x in bset:
                    rows.append(i)
                    cols.append(pos[x])
                    vals_.append(-c)
            rhs_rows.append(resolve(eqs[b], skip=bset))
        used = sorted({k for r in rhs_rows for k in r})
        cidx = {k: j for j, k in enumerate(used)}
        M = sps.csc_matrix((vals_, (rows, cols)), shape=(m, m))  # duplicates summed
        what = loop_label(owner[b] for b in block)
        Rr, Rc, Rv = [], [], []
        for i, r in enumerate(rhs_rows):
            for k, v in r.items():
                Rr.append(i)
                Rc.append(cidx[k])
                Rv.append(v)
        Rhs = sps.csc_matrix((Rv, (Rr, Rc)), shape=(m, len(used)))
        for b, row in zip(block, _solve_loop(M, Rhs, what)):
            R[b] = {used[j]: v for j, v in row.items()}

    K = nx + nu + nD
    H = _to_matrix([resolve(state_eq[b]) for b in states], K)
    G = _to_matrix([resolve(expand(energy[b])) for b in dep], K)
    crows = []
    for which, b in _output_targets(system, order, src, out_names):
        crows.append({ucol[b]: 1.0} if which == "u" else
                     resolve(across(b) if which == "a" else through(b)))
    return (list(states), src, dep, owner, H, G, _to_matrix(crows, K),
            [_name(system, b) for b in states])


def _to_matrix(row_dicts, ncols):
    """Rows ``{column: value}`` as a CSR matrix (exact zeros left out)."""
    r, c, v = [], [], []
    for i, row in enumerate(row_dicts):
        for k, val in row.items():
            if val != 0.0:
                r.append(i)
                c.append(k)
                v.append(val)
    return sps.csr_matrix((v, (r, c)), shape=(len(row_dicts), ncols))


def _assemble(system, states, src, dep, owner, H, G, C, state_names, out_names, vals, params,
              sparse, constant_inputs=()):
    """The LTI from the state rows ``H``, the dependent storage's energy rows
    ``G`` and the output rows ``C``, all over ``[states, inputs, D]``
    (``state_names``: the states' variable names; ``constant_inputs``: the
    elements whose inputs have no derivative)."""
    nx, nu, nD = len(states), len(src), len(dep)
    Hx, Hu, HD = H[:, :nx], H[:, nx:nx + nu], H[:, nx + nu:]
    A, B = Hx, Hu
    Dx = Du = None
    if nD:
        # energy variables of the dependent storage as functions of x and u
        G = G.tocsr()
        for i, b in enumerate(dep):
            g = G.data[G.indptr[i]:G.indptr[i + 1]]
            k = G.indices[G.indptr[i]:G.indptr[i + 1]]
            scale = np.abs(g).max() if g.size else 0.0
            if np.any((k >= nx + nu) & (np.abs(g) > _TOL * max(scale, 1.0))):
                raise higher_index_error(owner[b])
        Gx, Gu = G[:, :nx].tocsr(), G[:, nx:nx + nu].tocsr()
        # D = Gx x' + Gu u' and x' = Hx x + Hu u + HD D, so
        # (I - HD Gx) x' = Hx x + Hu u + HD Gu u'.  Solving this (rather than
        # forming Hx + HD (I - Gx HD)^-1 Gx Hx) avoids the cancellation of
        # large terms when the reflected storage dwarfs the state's own.
        A, B, Bud = _solve_push_through(HD.tocsr(), Gx, Hx.tocsr(), Hu.tocsr(),
                                        (HD @ Gu).tocsr(), dep, owner)
        held = [j for j, b in enumerate(src)
                if system.branch(b)[2]["element"] in set(constant_inputs)]
        if held:  # their derivatives are zero
            Bud[:, held] = 0.0
        big = np.abs(Bud) > _TOL * max(1.0, abs(B).max() if B.nnz else 1.0)
        if np.any(big):
            i, j = np.argwhere(big)[0]
            u = system.branch(src[j])[2]["element"]
            raise input_derivative_error(_name(system, states[i]), u, [owner[b] for b in dep])
        Dx = (Gx @ A).tocsr()
        Du = (Gx @ B).tocsr()
        Dud = Gx @ Bud + Gu.toarray()
        Dud[:, held] = 0.0

    # outputs
    if out_names:
        if nD:
            Crows_D = C[:, nx + nu:]
            Cx = (C[:, :nx] + Crows_D @ Dx).tocsr()
            Cu = (C[:, nx:nx + nu] + Crows_D @ Du).tocsr()
            if np.any(np.abs(Crows_D @ Dud) > _TOL):
                raise ModelError("an output needs the derivative of an input (dependent storage "
                                 "driven directly by a source)")
        else:
            Cx, Cu = C[:, :nx], C[:, nx:nx + nu]
    else:
        Cx, Cu = sps.csr_matrix((0, nx)), sps.csr_matrix((0, nu))

    use_sparse = sparse if sparse is not None else nx > DENSE_LIMIT
    mats = [sps.csr_matrix(M) for M in (A, B, Cx, Cu)]
    for M in mats:
        M.eliminate_zeros()
    if not use_sparse:
        mats = [M.toarray() for M in mats]
    inputs = tuple(system.branch(b)[2]["element"] for b in src)
    used = {k: v for k, v in vals.items() if k not in set(inputs)}
    return LTI(*mats, tuple(state_names), inputs, out_names,
               state_branches=tuple(states), values=used,
               input_values=source_values(system, inputs, {**system.values, **dict(params or {})}),
               name=system.name)


#: Largest coupled block (algebraic loop) solved as a dense matrix; larger
#: ones are factorised sparse (scipy's SuperLU), so a loop through 100,000
#: resistors costs memory and time proportional to its entries.
DENSE_BLOCK = 64

# columns of the right-hand side solved at once by a sparse factorisation
_CHUNK = 256


def _solve_loop(M, Rhs, what):
    """Solve the coupled block ``M X = Rhs`` (both scipy.sparse, ``M``
    square); the rows of ``X`` as ``{column: value}`` without the entries
    below :data:`_TOL` relative to the largest.

    Dense (``numpy.linalg``, with a rank test for singularity) up to
    :data:`DENSE_BLOCK` unknowns; above, a sparse LU factorisation
    (``scipy.sparse.linalg.splu``), singular when it fails or when a pivot
    of ``U`` is below machine precision relative to the largest entry of
    ``M``.  Raises the :func:`singular_error` of ``what``."""
    m, k = M.shape[0], Rhs.shape[1]
    if not np.all(np.isfinite(M.data)):
        raise singular_error(what)
    if m <= DENSE_BLOCK:
        Md = M.toarray()
        if np.linalg.matrix_rank(Md) < m:
            raise singular_error(what)
        X = np.linalg.solve(Md, Rhs.toarray()) if k else np.zeros((m, 0))
        chunks = [(0, X)]
    else:
        try:
            lu = spla.splu(M)
        except RuntimeError:  # "Factor is exactly singular"
            raise singular_error(what) from None
        piv = np.abs(lu.U.diagonal())
        big = np.abs(M.data).max() if M.nnz else 0.0
        if piv.size < m or not np.all(np.isfinite(piv)) or piv.min() <= m * np.finfo(float).eps * big:
            raise singular_error(what)
        Rc = Rhs.tocsc()
        chunks = [(j, lu.solve(Rc[:, j:j + _CHUNK].toarray())) for j in range(0, k, _CHUNK)]
    scale = max((np.abs(X).max() for _, X in chunks if X.size), default=0.0)
    if not np.isfinite(scale):
        raise singular_error(what)
    out = [dict() for _ in range(m)]
    for j0, X in chunks:
        ii, jj = np.nonzero(np.abs(X) > _TOL * scale)
        for i, j in zip(ii.tolist(), jj.tolist()):
            out[i][j0 + j] = float(X[i, j])
    return out


def _solve_push_through(HD, Gx, Hx, Hu, HDGu, dep, owner):
    """Solve ``(I - HD Gx) [A, B, Bud] = [Hx, Hu, HD Gu]``.

    ``I - HD Gx`` differs from the identity only in the rows where ``HD``
    has entries (the states driven by dependent storage), so only those
    rows need a solve: with ``r`` those rows and ``o`` the rest,
    ``X_o = Y_o`` and ``M_rr X_r = Y_r - M_ro Y_o``."""
    nx = Hx.shape[0]
    M = (sps.identity(nx, format="csr") - HD @ Gx).tocsr()
    r = np.unique(HD.nonzero()[0])
    o = np.setdiff1d(np.arange(nx), r)
    Y = sps.hstack([Hx, Hu, HDGu]).tocsr()
    Mrr = M[r][:, r].toarray()
    if np.linalg.matrix_rank(Mrr) < len(r):
        raise singular_error(storage_label([owner[b] for b in dep]), detail=False)
    Yr = (Y[r] - M[r][:, o] @ Y[o]).toarray()
    Xr = np.linalg.solve(Mrr, Yr)
    X = Y.tolil()
    for k, i in enumerate(r):
        X[i, :] = Xr[k]
    X = X.tocsr()
    X.eliminate_zeros()
    n1, n2 = Hx.shape[1], Hu.shape[1]
    return X[:, :n1], X[:, n1:n1 + n2], X[:, n1 + n2:].toarray()


def _name(system, b):
    """The name of the energy variable of storage branch ``b``."""
    d = system.branch(b)[2]
    dom = DOMAINS[d["domain"]]
    return dom.across_name(b) if d["etype"] == EnergyType.A.value else dom.through_name(b)


def __getattr__(name):
    if name == "NumericStateSpace":
        warnings.warn("NumericStateSpace is deprecated: it is lineargraph.numeric.LTI now (the "
                      "alias goes in the next release)", DeprecationWarning, stacklevel=2)
        return LTI
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
