r"""Generated code as data: the source of a generated function and the
function again from it, without sympy.

:func:`function_source` reads back what :mod:`lineargraph.numeric.codegen`
generated (the source sympy's ``lambdify`` wrote, and where each name it
reads comes from); :func:`function_from_source` executes that source in a
namespace of numpy, math, functools and builtins only.  The cache of
generated code (:mod:`lineargraph.numeric.cache`, used by
:func:`lineargraph.simulate`) stores the one and makes the other: a cache
hit needs no sympy and gives the very same functions (the same source in
the same namespace), so the same numbers to the last bit.

Examples
--------
>>> import numpy as np
>>> src = {"source": "def _lambdifygenerated(t):\n    return array([sin(t), 2*t])\n",
...        "name": "_lambdifygenerated", "globals": {"array": "numpy.array", "sin": "numpy.sin"},
...        "wrap": "none"}
>>> function_from_source(src)(0.5)
array([0.47942554, 1.        ])
"""

import builtins
import functools
import inspect
import math

import numpy as np

from .._api import checked_arguments

__all__ = ["function_source", "function_from_source", "affine_from_parts", "linear_function",
           "constant_function"]

#: From this many states on, a constant matrix with at most :data:`SPARSE_DENSITY`
#: of its entries nonzero is multiplied as a sparse (CSR) matrix
SPARSE_FROM = 200
SPARSE_DENSITY = 0.05


def np_heaviside(z):
    return np.heaviside(z, 0.5)


def float_array_function(raw, what):
    """``raw`` (a generated function returning a list) as a function
    returning a float array (``fn.raw`` is ``raw``)."""
    def fn(*a):
        return np.array(raw(*a), dtype=float)

    fn.raw = raw
    fn.__doc__ = what
    return fn


#: where the names a generated function reads may come from (a cached
#: function's namespace is rebuilt from these, by name)
_SOURCES = {"numpy": np, "math": math, "functools": functools, "builtins": builtins}


def _names_read(code):
    """The global (and attribute) names a code object and its nested code read."""
    out = set(code.co_names)
    for c in code.co_consts:
        if inspect.iscode(c):
            out |= _names_read(c)
    return out


@checked_arguments
def function_source(fn):
    """``{"source", "name", "globals", "wrap"}``: the source of a function
    made by :func:`lambdify` or :func:`lambdify_array` (or None for another
    function or an empty one) with where each global name it reads comes
    from (``"numpy.sin"``, ``"codegen._heaviside"``), so that
    :func:`function_from_source` makes the same function without sympy
    (what :mod:`lineargraph.numeric.cache` stores of generated code).
    None too when a name comes from anywhere else.

    Parameters
    ----------
    fn : callable
        A generated function.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> from lineargraph.numeric.codegen import lambdify_array
    >>> f = lambdify_array((x,), [sp.sin(x), 2 * x])
    >>> d = function_source(f)
    >>> d["globals"]["sin"], d["wrap"]
    ('numpy.sin', 'none')
    >>> bool(np.all(function_from_source(d)(0.5) == f(0.5)))
    True
    """
    if getattr(fn, "zeros", None) is not None:  # a function of no expressions: zeros
        return {"zeros": [int(n) for n in fn.zeros]}
    if getattr(fn, "linear", None) is not None:  # linear_function: its matrix and offset
        C, d = fn.linear
        return {"linear": [C.tolist(), d.tolist()]}
    if getattr(fn, "constant", None) is not None:  # constant_function
        return {"constant": fn.constant.tolist()}
    wrap = "float_array" if hasattr(fn, "raw") else "none"
    raw = getattr(fn, "raw", fn)
    code = getattr(raw, "__code__", None)
    if code is None or not raw.__name__.startswith("_lambdifygenerated"):
        return None
    try:
        source = inspect.getsource(raw)
    except (OSError, TypeError):
        return None
    names = {}
    g = raw.__globals__
    for n in sorted(_names_read(code)):
        if n not in g:
            continue  # an attribute or a builtin: the same in any namespace
        v = g[n]
        if v is np_heaviside:
            names[n] = "codegen._heaviside"
            continue
        for mod_name, mod in _SOURCES.items():
            if v is mod:
                names[n] = mod_name
                break
            if getattr(mod, n, None) is v:
                names[n] = f"{mod_name}.{n}"
                break
        else:
            return None
    return {"source": source, "name": raw.__name__, "globals": names, "wrap": wrap,
            "doc": fn.__doc__ or ""}


@checked_arguments
def function_from_source(data):
    r"""The function of :func:`function_source` data: its source executed in
    a namespace of the names it records (numpy, math, functools, builtins
    only; no sympy).  The source must be the package's own (the cache
    checksums what it wrote, see :mod:`lineargraph.numeric.cache`).

    Parameters
    ----------
    data : dict
        What :func:`function_source` returned.

    Examples
    --------
    >>> d = {"source": "def _lambdifygenerated(x):\n    return [x, x*x]\n",
    ...      "name": "_lambdifygenerated", "globals": {}, "wrap": "float_array"}
    >>> function_from_source(d)(3.0)
    array([3., 9.])
    """
    if "linear" in data:
        return linear_function(*data["linear"])
    if "constant" in data:
        return constant_function(data["constant"])
    if "zeros" in data:
        shape = tuple(data["zeros"])

        def empty(*a):
            return np.zeros(shape)
        return empty
    ns = {"__builtins__": builtins}
    for n, where in data["globals"].items():
        if where == "codegen._heaviside":
            ns[n] = np_heaviside
            continue
        mod_name, _, attr = where.partition(".")
        mod = _SOURCES[mod_name]
        ns[n] = getattr(mod, attr) if attr else mod
    exec(compile(data["source"], f"<lineargraph cached {data['name']}>", "exec"), ns)  # our own code
    raw = ns[data["name"]]
    if data["wrap"] == "float_array":
        return float_array_function(raw, data.get("doc", ""))
    raw.__doc__ = data.get("doc", "")
    return raw


def linear_function(C, d):
    """``f(t, x, p=()) = C @ x + d`` (rows of branch variables of a linear
    mode, a map between two modes' states); ``f.linear`` keeps ``(C, d)``,
    what the cache of generated code stores of it.

    >>> f = linear_function([[2.0, 0.0]], [1.0])
    >>> f(0.0, np.array([3.0, 5.0])), function_from_source(function_source(f))(0.0, [3.0, 5.0])
    (array([7.]), array([7.]))
    """
    C = np.atleast_2d(np.asarray(C, dtype=float))
    d = np.asarray(d, dtype=float).reshape(C.shape[0])

    def f(t, x, p=()):
        return C @ np.asarray(x, dtype=float) + d
    f.linear = (C, d)
    return f


def constant_function(u):
    """``u(t)``: the constant vector ``u`` (a copy at each call); ``f.constant``
    keeps it, what the cache of generated code stores of it."""
    u = np.asarray(u, dtype=float)

    def f(t):
        return u.copy()
    f.constant = u
    return f


def affine_function(A, b0, idx, bf):
    """``A @ x + b0`` (``bf(t)`` added at ``idx`` when given); ``f.parts``
    keeps ``(A, b0, idx, bf)`` (what the cache of generated code stores)."""
    if idx is not None:
        def f(t, x):
            out = A @ np.asarray(x, dtype=float) + b0
            out[idx] += bf(t)
            return out
    elif not b0.any():
        def f(t, x):
            return A @ np.asarray(x, dtype=float)
    else:
        def f(t, x):
            return A @ np.asarray(x, dtype=float) + b0
    f.parts = (A, b0, idx, bf)
    return f


def matrix_operator(A):
    """The constant matrix ``A`` as multiplied: sparse (CSR) when large and
    sparse (:data:`SPARSE_FROM`, :data:`SPARSE_DENSITY`), else dense."""
    A = np.asarray(A, dtype=float)
    if A.shape[0] >= SPARSE_FROM and np.count_nonzero(A) <= SPARSE_DENSITY * A.size:
        from scipy import sparse  # the numeric layer's own dependency, loaded when needed
        A = sparse.csr_matrix(A)
    return A


@checked_arguments
def affine_from_parts(A, b0, idx=None, bf=None, what="function"):
    """The function of :func:`affine_rhs` from its parts (``f.parts`` of
    one): the same function, made without sympy (the cache of generated
    code rebuilds a linear mode's right-hand side with it).

    Parameters
    ----------
    A : array
        The dense ``(n, n)`` matrix (made sparse as :func:`affine_rhs` does).
    b0 : array
        The constant part of ``b``.
    idx : array of int, optional
        The entries of ``b`` that vary in time (None: ``b`` is constant).
    bf : callable, optional
        ``bf(t)``: those entries.
    what : str
        Description, for the docstring.

    Examples
    --------
    >>> import numpy as np
    >>> from lineargraph.numeric.codegen import affine_rhs
    >>> f = affine_rhs(np.array([[0.0, 1.0], [-4.0, -0.5]]), [0, 1])
    >>> A, b0, idx, bf = f.parts
    >>> affine_from_parts(A, b0)(0.0, np.array([1.0, 0.0]))
    array([ 0., -3.])
    """
    f = affine_function(matrix_operator(A), np.asarray(b0, dtype=float),
                None if idx is None else np.asarray(idx), bf)
    f.__doc__ = what
    return f


