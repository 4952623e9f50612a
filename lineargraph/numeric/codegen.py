"""Code generation: numpy functions from a symbolic state model.

:func:`generate` lambdifies the right-hand side ``f(x, u)``, the outputs
``g(x, u)`` and the Jacobian ``df/dx`` of a :class:`~lineargraph.StateModel`
into plain numpy functions of the signature ``(t, x, u, p)``:

``t``  time (float), ``x`` the state vector (model order), ``u`` the input
vector (one entry per model input), ``p`` the parameter vector (one entry
per model parameter, sorted by name).

Common subexpressions are eliminated (``sympy.lambdify(cse=True)``).  The
parameters are bound by name: ``p`` defaults to the model's own values,
and :meth:`GeneratedModel.parameter_vector` builds a vector with some of
them overridden.  :meth:`GeneratedModel.bind` goes one step further for a
simulation: it substitutes the parameter values (and constant or
time-expression inputs) into the expressions before lambdifying, so the
numeric coefficients are folded once and every call only does the
arithmetic on the states.

Nothing here is written per model: every function is generated from the
model's expressions, and its docstring lists the orderings.

Examples
--------
>>> import numpy as np, lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 2.0); s.capacitor("C", "b", value=0.5)
>>> g = lg.codegen.generate(s.state_model())
>>> g.rhs(0.0, np.array([0.0]), np.array([1.0]))
array([1.])
>>> g.rhs(0.0, [0.0], [1.0], {"R": 4.0})
array([0.5])
>>> g.jac(0.0, [0.0], [1.0])
array([[-1.]])
"""

import math
import weakref

import numpy as np
import sympy as sp

from .._api import expect, checked_arguments, require_extra
from ..core.parameters import check_not_singular, resolve_parameters
from ..exceptions import ParameterError, SimulationError
from ..core.classification import t as T_SYMBOL
from ..core.parsing import as_expr
from ..core.model import StateModel
from .compiled import (SPARSE_DENSITY, SPARSE_FROM, affine_from_parts, affine_function,
                       float_array_function, function_from_source, function_source,
                       matrix_operator, np_heaviside)

__all__ = ["GeneratedModel", "BoundModel", "generate", "lambdify", "lambdify_array", "affine_rhs",
           "function_source", "function_from_source", "affine_from_parts"]


@checked_arguments
def lambdify(args, exprs, what="function"):
    """``sympy.lambdify`` of a list of expressions with CSE, returning a
    function that gives a float numpy array.

    Parameters
    ----------
    args : tuple
        The arguments (symbols or lists of symbols).
    exprs : sequence of sympy expressions
        The expressions.
    what : str
        Description, for the docstring.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> f = lambdify((x, y), [x + y, (x + y)**2])
    >>> f(1.0, 2.0)
    array([3., 9.])
    """
    exprs = [_no_heaviside(as_expr(e, what)) for e in exprs]
    if not exprs:
        def empty(*a):
            return np.zeros(0)
        empty.__doc__ = f"{what} (no expressions)"
        empty.zeros = (0,)  # what function_source records of it
        return empty
    raw = sp.lambdify(args, exprs, modules=[{"_heaviside": np_heaviside}, "numpy"], cse=True)
    return float_array_function(raw, what)


_H = sp.Function("_heaviside")


def _no_heaviside(e):
    """Heaviside (from differentiating Min/Max) as numpy.heaviside: sympy
    would print it as a Piecewise, slowly and with a logic simplification."""
    if not e.has(sp.Heaviside):
        return e
    return e.replace(lambda a: isinstance(a, sp.Heaviside), lambda a: _H(a.args[0]))


@checked_arguments
def lambdify_array(args, exprs, what="function", shape=None):
    """Like :func:`lambdify`, but the generated function itself builds and
    returns the float array (one Python call per evaluation: what the
    simulator's inner loop calls).  ``shape`` (rows, cols) gives a 2-D array.

    Parameters
    ----------
    args : tuple
        The arguments (symbols or lists of symbols).
    exprs : sequence of sympy expressions
        The expressions.
    what : str
        Description, for the docstring.
    shape : tuple, optional
        Shape of the returned array.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> f = lambdify_array((x, y), [x + y, 2])
    >>> f(1.0, 2.0)
    array([3., 2.])
    """
    exprs = [_no_heaviside(as_expr(e, what)) for e in exprs]
    exprs = [sp.Float(e) if e.is_Number else e for e in exprs]
    if not exprs:
        z = np.zeros(shape if shape is not None else 0)

        def empty(*a):
            return z.copy()
        empty.zeros = z.shape  # what function_source records of it
        return empty
    arr = sp.Matrix(shape[0], shape[1], exprs) if shape is not None else sp.Array(exprs)
    fn = sp.lambdify(args, arr, modules=[{"_heaviside": np_heaviside}, "numpy"], cse=True)
    fn.__doc__ = what
    return fn


#: SPARSE_FROM, SPARSE_DENSITY: when a constant matrix is multiplied as a sparse (CSR) one
#: (:mod:`lineargraph.numeric.compiled`, which makes it)
#: from this many states on, a linear mode whose inputs vary in time is
#: ``A @ x + b(t)`` too (below it, the generated arithmetic is as fast;
#: benchmarks/bench_linear_modes.py)
AFFINE_FROM = 20


@checked_arguments
def affine_rhs(A, b, what="function"):
    """``f(t, x) = A @ x + b(t)``: the right-hand side of a linear mode as a
    matrix product, ``A`` a constant array (sparse CSR when large and
    sparse, :data:`SPARSE_FROM`), ``b`` expressions of ``t`` (numbers
    folded once when constant).

    Parameters
    ----------
    A : ndarray
        The constant ``(n, n)`` matrix.
    b : sequence of sympy expressions
        The ``n`` terms free of the states (inputs and constants), in ``t``.
    what : str
        Description, for the docstring.

    Examples
    --------
    >>> import numpy as np, sympy as sp
    >>> f = affine_rhs(np.array([[0.0, 1.0], [-4.0, -0.5]]), [0, sp.sin(sp.Symbol("t"))])
    >>> f(0.0, np.array([1.0, 0.0]))
    array([ 0., -4.])
    """
    A = matrix_operator(A)
    b = [as_expr(e, what) for e in b]
    if all(e.is_number for e in b):
        f = affine_function(A, np.array([float(e) for e in b], dtype=float), None, None)
    else:
        # the constant part once, only the entries that vary computed at each call
        vary = [i for i, e in enumerate(b) if not e.is_number]
        b0 = np.array([0.0 if i in vary else float(e) for i, e in enumerate(b)])
        bf = lambdify_array((T_SYMBOL,), [b[i] for i in vary], what)
        f = affine_function(A, b0, np.array(vary), bf)
    f.__doc__ = what
    return f


#: Names of the code-generation backends: ``numpy`` (always available) and
#: ``numba`` (optional extra ``lineargraph[numba]``).
BACKENDS = ("numpy", "numba")


def numba_array(xs, exprs, what="function", shape=None):
    """Compile ``exprs`` of ``t`` and the states ``xs`` (numbers folded in)
    into a numba ``@njit`` function ``f(t, x)`` returning a float array, with
    common subexpressions shared.

    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> f = numba_array([x, y], [x*y + sp.sin(x), 2*y])   # doctest: +SKIP
    >>> f(0.0, np.array([1.0, 2.0]))                        # doctest: +SKIP
    array([2.84147098, 4.        ])
    """
    numba = require_extra("numba", "backend='numba'")
    xv = [sp.Symbol(f"_x{i}") for i in range(len(xs))]
    exprs = [_no_heaviside(as_expr(e, "expression")).xreplace(dict(zip(xs, xv))) for e in exprs]
    bad = set().union(*(e.free_symbols for e in exprs)) - set(xv) - {T_SYMBOL}
    if bad:
        raise SimulationError(f"backend 'numba': {what} still has symbols "
                              + ", ".join(sorted(map(str, bad))) + " (give every value)")
    reps, red = sp.cse(exprs, symbols=sp.numbered_symbols("_c"))
    code = ["def f(t, x):"] + [f"    {v} = x[{i}]" for i, v in enumerate(xv)]
    code += [f"    {v} = {sp.pycode(e, fully_qualified_modules=True)}" for v, e in reps]
    code.append(f"    out = np.empty({len(red)})")
    code += [f"    out[{i}] = {sp.pycode(e, fully_qualified_modules=True)}" for i, e in enumerate(red)]
    code.append(f"    return out.reshape(({shape[0]}, {shape[1]}))" if shape else "    return out")
    ns = {"np": np, "numpy": np, "math": math, "_heaviside": np_heaviside}
    exec(compile("\n".join(code), f"<lineargraph numba {what}>", "exec"), ns)  # our own code
    fn = numba.njit(cache=False)(ns["f"])
    try:
        fn(0.0, np.zeros(len(xs)))
    except Exception as exc:  # numba's typing errors have many classes
        raise SimulationError(f"backend 'numba' cannot compile the {what}: "
                              f"{str(exc).splitlines()[0]}") from None
    fn.__doc__ = what
    return fn


class GeneratedModel:
    """Numpy functions of a state model (made by :func:`generate`).

    Attributes
    ----------
    model : StateModel
    state_names, input_names, parameter_names, output_names : tuple of str
        The orderings of ``x``, ``u``, ``p`` and of the outputs.
    defaults : dict
        Parameter values used when ``p`` is not given (the model's values).
    rhs, jac, outputs : callable
        ``(t, x, u, p=None)``; ``p`` is a vector, a dict of overrides by
        name, or None for the model's values.
    """

    def __init__(self, model, params=None):
        self.model = model
        self.state_names = tuple(str(x) for x in model.states)
        self.input_names = tuple(str(u) for u in model.inputs)
        self.parameter_names = tuple(str(p) for p in model.parameters)
        self.output_names = tuple(str(y) for y in model.outputs)
        self.defaults = resolve_parameters(self.parameter_names, model.values, params,
                                           where=f"model {model.name!r}", allow_missing=True,
                                           rules=model.rules)
        self._x = list(model.states)
        self._u = list(model.inputs)
        self._ps = list(model.parameters)
        order = (f"x = [{', '.join(self.state_names)}]; u = [{', '.join(self.input_names)}]; "
                 f"p = [{', '.join(self.parameter_names)}]")
        args = (T_SYMBOL, self._x, self._u, self._ps)
        self._rhs = lambdify(args, model.rhs, f"State derivatives of {model.name!r}. {order}")
        J = jacobian(model.rhs, self._x) if self._x else sp.zeros(0, 0)
        self._jac_shape = J.shape
        self._jac = lambdify(args, list(J), f"Jacobian df/dx of {model.name!r}. {order}")
        self._out = lambdify(args, model.output_exprs,
                             f"Outputs [{', '.join(self.output_names)}] of {model.name!r}. {order}")
        self.orderings = order

    # ----------------------------------------------------------- parameters
    @checked_arguments
    def parameter_vector(self, params=None):
        """The parameter vector ``p``: the defaults with ``params`` (a dict by
        name) overriding them.  Raises :class:`ParameterError` naming a
        parameter that is unknown, non-finite or has no value.

        Parameters
        ----------
        params : dict, optional
            Parameter values by name overriding the defaults.
        """
        vals = resolve_parameters(self.parameter_names, self.defaults, params,
                                  where=f"model {self.model.name!r}", rules=self.model.rules)
        return np.array([vals[n] for n in self.parameter_names], dtype=float)

    def _pvec(self, p):
        if p is None:
            return self.parameter_vector()
        if isinstance(p, dict):
            return self.parameter_vector(p)
        p = np.asarray(p, dtype=float)
        if p.shape != (len(self.parameter_names),):
            raise ParameterError(
                f"parameter vector has shape {p.shape}; expected ({len(self.parameter_names)},) "
                f"for {', '.join(self.parameter_names)}")
        return p

    # ------------------------------------------------------------ functions
    def rhs(self, t, x, u, p=None):
        """``dx/dt`` at ``(t, x, u)`` with parameters ``p`` (vector, dict of
        overrides, or None for the model's values).

        Parameters
        ----------
        t : float
            Time.
        x : array
            State vector.
        u : array
            Input vector.
        p : array or dict, optional
            Parameter vector, dict of overrides by name, or None for the model's values.
        """
        return self._rhs(t, x, u, self._pvec(p))

    def jac(self, t, x, u, p=None):
        """The Jacobian ``df/dx`` as an ``(n, n)`` array.

        Parameters
        ----------
        t : float
            Time.
        x : array
            State vector.
        u : array
            Input vector.
        p : array or dict, optional
            Parameter vector, dict of overrides by name, or None for the model's values.
        """
        return self._jac(t, x, u, self._pvec(p)).reshape(self._jac_shape)

    def outputs(self, t, x, u, p=None):
        """The model's outputs ``g(t, x, u)``.

        Parameters
        ----------
        t : float
            Time.
        x : array
            State vector.
        u : array
            Input vector.
        p : array or dict, optional
            Parameter vector, dict of overrides by name, or None for the model's values.
        """
        return self._out(t, x, u, self._pvec(p))

    @checked_arguments
    def function(self, exprs, what="expressions"):
        """A ``(t, x, u, p)`` function of any expressions of the model's
        states, inputs and parameters.

        Parameters
        ----------
        exprs : sequence of sympy expressions
            Expressions of the states, inputs and parameters.
        what : str
            Description, for the docstring and messages.
        """
        return lambdify((T_SYMBOL, self._x, self._u, self._ps), list(exprs), what)

    @checked_arguments
    def bind(self, params=None, inputs=None, backend="numpy"):
        """A :class:`BoundModel`: the functions with the parameter values and
        the non-callable inputs folded into the expressions; ``backend``
        (``"numpy"`` or ``"numba"``) compiles its ``rhs`` and ``jac``.

        Bindings without callable inputs are cached (a model is immutable),
        so repeated simulations of one model do not generate code again.

        Parameters
        ----------
        params : dict, optional
            Parameter values overriding the model's.
        inputs : dict, optional
            Input name to a number, an expression of ``t`` or a callable ``u(t)``.
        backend : {"numpy", "numba"}
            Compiler of ``rhs`` and ``jac``.
        """
        key = _bind_key(params, inputs)
        if key is None:
            return BoundModel(self, params, inputs, backend)
        key = key + (backend,)
        cache = self.__dict__.setdefault("_bind_cache", {})
        if key not in cache:
            cache[key] = BoundModel(self, params, inputs, backend)
        return cache[key]

    def __repr__(self):
        return f"<GeneratedModel of {self.model.name!r}: {self.orderings}>"


class BoundModel:
    """The model's functions for one parameter set and one set of inputs,
    ``rhs(t, x)`` and ``jac(t, x)``, with numbers folded in.

    Inputs given as numbers or sympy expressions of ``t`` are substituted
    into the expressions; inputs given as Python callables ``u(t)`` are
    evaluated at each call.
    """

    def __init__(self, gen, params=None, inputs=None, backend="numpy"):
        if backend not in BACKENDS:
            raise SimulationError(f"unknown backend {backend!r}; backends: {', '.join(BACKENDS)}")
        self.backend = backend
        self.gen = gen
        model = gen.model
        pvec = gen.parameter_vector(params)
        self.p = pvec
        self.param_values = dict(zip(gen.parameter_names, pvec))
        inputs = dict(inputs or {})
        subs = {p: sp.Float(v) for p, v in zip(model.parameters, pvec)}
        self.callables = {}
        self.exprs = {}
        for u in model.inputs:
            v = inputs[str(u)]
            if callable(v) and not isinstance(v, sp.Basic):
                self.callables[u] = v
            else:
                e = as_expr(v, f"input {u}")
                e = e.xreplace({s: subs[s] for s in e.free_symbols if s in subs})
                bad = e.free_symbols - {T_SYMBOL}
                if bad:
                    raise ParameterError(
                        f"input {u}: its value {v} uses unknown name(s) "
                        + ", ".join(sorted(map(str, bad))) + "; an input may use t and parameters")
                subs[u] = e
                self.exprs[u] = e
        self._cu = list(self.callables)
        xs = list(model.states)
        args = (T_SYMBOL, xs, self._cu)
        check_not_singular(list(model.rhs) + list(model.output_exprs), self.param_values,
                           rules=model.rules, where=f"model {model.name!r}")
        rhs = [e.xreplace(subs) for e in model.rhs]
        self._rhs = lambdify(args, rhs, "bound rhs")
        J = jacobian(rhs, xs) if xs else sp.zeros(0, 0)
        self._shape = J.shape
        #: the Jacobian as a constant array when it depends on neither t nor x
        #: (a linear mode): implicit solvers then never re-evaluate it, and no
        #: code is generated for it
        self.jac_matrix = (np.array(J.evalf(), dtype=float).reshape(J.shape)
                           if not J.free_symbols else None)
        if self.jac_matrix is not None:
            const = self.jac_matrix

            def _jac(t, x, u=()):
                return const.copy()
            self._jac = _jac
        else:
            self._jac = lambdify(args, list(J), "bound Jacobian")
        #: True when ``rhs`` is ``A @ x + b(t)`` with the constant matrix
        #: :attr:`jac_matrix` (a linear mode: affine in the states and inputs)
        self.affine = False
        if not self._cu:
            # no callable input: the generated functions are the methods themselves
            doc = f"{gen.orderings} (values bound)"
            b = ([e.xreplace(dict.fromkeys(xs, sp.S.Zero)) for e in rhs]
                 if self.jac_matrix is not None and xs and model.is_linear else None)
            # the matrix form pays where the states' arithmetic dominates: always when
            # b is constant, from AFFINE_FROM states on when it is a function of t
            if b is not None and (len(xs) >= AFFINE_FROM or all(e.is_number for e in b)):
                self.rhs = affine_rhs(self.jac_matrix, b, "dx/dt(t, x); " + doc)
                self.affine = True
            else:
                self.rhs = lambdify_array((T_SYMBOL, xs), rhs, "dx/dt(t, x); " + doc)
            self.jac = (self._jac if self.jac_matrix is not None else
                        lambdify_array((T_SYMBOL, xs), list(J), "df/dx(t, x); " + doc,
                                       shape=J.shape))
        if backend == "numba":
            if self._cu:
                raise SimulationError(
                    "backend 'numba' needs inputs given as numbers or expressions of t, not "
                    "Python callables (" + ", ".join(map(str, self._cu)) + ")")
            self.rhs = numba_array(xs, rhs, "dx/dt(t, x)")
            self.jac = numba_array(xs, list(J), "df/dx(t, x)", shape=J.shape)
        self._subs = subs
        self._ufun = lambdify((T_SYMBOL,), [self.exprs.get(u, sp.Integer(0)) for u in model.inputs],
                              "input values")

    def _cvals(self, t):
        out = []
        for u, f in self.callables.items():
            v = f(t)
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise SimulationError(f"input {u}: callable returned {v!r}, not a number") from None
            if not math.isfinite(v):
                raise SimulationError(f"input {u}: callable returned a non-finite value {v} at t={t}")
            out.append(v)
        return out

    def rhs(self, t, x):
        """``dx/dt`` at ``(t, x)``.

        Parameters
        ----------
        t : float
            Time.
        x : array
            State vector.
        """
        return self._rhs(t, x, self._cvals(t) if self._cu else ())

    def jac(self, t, x):
        """``df/dx`` at ``(t, x)``.

        Parameters
        ----------
        t : float
            Time.
        x : array
            State vector.
        """
        return self._jac(t, x, self._cvals(t) if self._cu else ()).reshape(self._shape)

    def u(self, t):
        """The full input vector at ``t`` (model input order).

        Parameters
        ----------
        t : float
            Time.
        """
        vals = self._ufun(t)
        if self._cu:
            cv = dict(zip(self._cu, self._cvals(t)))
            for i, u in enumerate(self.gen.model.inputs):
                if u in cv:
                    vals[i] = cv[u]
        return vals

    def function(self, exprs, what="expressions"):
        """A ``(t, x)`` function of expressions of states, inputs and
        parameters, with this binding's values folded in (cached per
        expression list).

        Parameters
        ----------
        exprs : sequence of sympy expressions
            Expressions of the states, inputs and parameters.
        what : str
            Description, for the docstring and messages.
        """
        exprs = tuple(as_expr(e, what) for e in exprs)
        cache = self.__dict__.setdefault("_fn_cache", {})
        if exprs not in cache:
            cache[exprs] = self._function(exprs, what)
        return cache[exprs]

    def _function(self, exprs, what):
        xs = list(self.gen.model.states)
        f = lambdify((T_SYMBOL, xs, self._cu), [as_expr(e, what).xreplace(self._subs) for e in exprs],
                     what)

        def g(t, x):
            return f(t, x, self._cvals(t) if self._cu else ())

        g.generated = f  # the generated function (its source: function_source)
        return g


def jacobian(exprs, wrt):
    """Jacobian of piecewise-smooth expressions, the derivative almost
    everywhere: every symbol is treated as real (so ``d|x|/dx = sign(x)``)
    and the Dirac deltas of jumps (``sign``, ``Heaviside``) are dropped.

    >>> x, c = sp.symbols("x c")
    >>> jacobian([c*sp.sign(x) + sp.Abs(x)**2], [x])
    Matrix([[2*x]])
    """
    exprs = [as_expr(e, "expression") for e in exprs]
    syms = set().union(*(e.free_symbols for e in exprs)) | set(wrt)
    fwd = {s_: sp.Dummy(s_.name, real=True) for s_ in syms}
    back = {d: s_ for s_, d in fwd.items()}
    M = sp.Matrix([e.xreplace(fwd) for e in exprs]).jacobian([fwd[w] for w in wrt])
    M = M.applyfunc(lambda e: e.replace(lambda z: isinstance(z, sp.DiracDelta),
                                        lambda z: sp.S.Zero) if e.has(sp.DiracDelta) else e)
    return M.xreplace(back)


@checked_arguments
def generate(model, params=None):
    """Generate the numpy functions of ``model``.

    Parameters
    ----------
    model : StateModel
    params : dict, optional
        Parameter values (by name) overriding the model's own defaults.

    Returns
    -------
    GeneratedModel

    Raises
    ------
    ParameterError
        For an unknown parameter name or a non-finite value.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=2.0)
    >>> g = lg.codegen.generate(s.state_model())
    >>> g.state_names, g.input_names, g.parameter_names
    (('U_m',), ('F',), ('m',))
    >>> g.rhs(0.0, [0.0], [4.0])
    array([2.])
    """
    expect(model, StateModel, generate, "model")
    key = _bind_key(params, None)
    if key is None:
        return GeneratedModel(model, params)
    ref, gens = _GENERATED.get(id(model), (None, None))
    if ref is None or ref() is not model:
        gens = {}
        _GENERATED[id(model)] = (weakref.ref(model, _forget(id(model))), gens)
    if key not in gens:
        gens[key] = GeneratedModel(model, params)
    return gens[key]


#: generated code per model (and parameter overrides): a model is immutable,
#: so its generated functions can be shared; an entry goes with its model
_GENERATED = {}


def _forget(model_id):
    def drop(_ref, cache=_GENERATED):
        cache.pop(model_id, None)
    return drop


def _bind_key(params, inputs):
    """A hashable key of parameter and input values, or None when an input is
    a Python callable (those are not cached)."""
    items = []
    for group in (params, inputs):
        for k, v in sorted((group or {}).items(), key=lambda kv: str(kv[0])):
            if callable(v) and not isinstance(v, sp.Basic):
                return None
            try:
                hash(v)
            except TypeError:
                return None
            items.append((str(k), v if isinstance(v, (sp.Basic, str)) else repr(v)))
        items.append("|")
    return tuple(items)
