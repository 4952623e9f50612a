"""Operating points and linearization of state models.

* :func:`operating_point` solves ``f(x, u) = 0`` for the states, with sympy
  where it can (parameters and unspecified inputs kept symbolic) and with
  :func:`scipy.optimize.root` otherwise.
* :func:`linearize` gives a new, *linear* :class:`~lineargraph.StateModel`
  about an operating point: ``x' = A (x - x0) + B (u - u0)``, outputs and
  every observed branch variable linearized the same way.  Its states,
  inputs and outputs keep their names and absolute meaning, so its
  ``A, B, C, D`` are the Jacobians at the point and it can be simulated
  like any model.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import analysis as an
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> op = an.operating_point(s.state_model(), {"Vs": 2})
>>> op.states
{V_C: 2}
"""

from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
import sympy as sp

from .._api import expect, check_kwargs, checked_arguments, params_alias
from ..exceptions import AnalysisError
from ..core.classification import t as _t
from ..core.parsing import as_expr
from ..numeric.lti import (model_name, parameter_values)
from ..core.model import StateModel

__all__ = ["OperatingPoint", "operating_point", "linearize"]


# ------------------------------------------------------------------ helpers


def _signal_value(u, value, where):
    v = as_expr(value, f"{where}: input {u}")
    if v.free_symbols & {_t}:
        raise AnalysisError(f"{where}: input {u} = {value} depends on time; an operating point "
                            "needs constant inputs (give inputs={...})")
    return v


# --------------------------------------------------------- operating points
@dataclass(frozen=True)
class OperatingPoint:
    """An equilibrium ``f(x0, u0) = 0`` of a state model.

    Attributes
    ----------
    states : dict
        State symbol to its value (a number or a sympy expression of the
        parameters and of the inputs left symbolic).
    inputs : dict
        Input symbol to its value (number, expression or the symbol itself
        when left symbolic).
    symbolic : bool
        Whether the point was solved symbolically.
    """

    states: dict
    inputs: dict
    symbolic: bool
    model_name: str = ""

    @checked_arguments
    def evalf(self, values):
        """The point as floats, ``values`` mapping parameter (and symbolic
        input) symbols or names to numbers.

        Parameters
        ----------
        values : dict
            Parameter (and symbolic input) symbols or names to numbers.

        Returns
        -------
        (dict, dict)
            States and inputs, symbol to float.
        """
        sub = {sp.Symbol(str(k)): as_expr(v, f"evalf: value of {k}")
               for k, v in dict(values).items()}
        out = []
        for d in (self.states, self.inputs):
            o = {}
            for k, e in d.items():
                v = as_expr(e, f"operating point of {self.model_name!r}: {k}").xreplace(sub)
                try:
                    o[k] = float(v)
                except TypeError:
                    raise AnalysisError(
                        f"operating point of {self.model_name!r}: {k} = {e} has no numeric value; "
                        f"missing value(s) for {', '.join(sorted(map(str, v.free_symbols)))}") \
                        from None
            out.append(o)
        return tuple(out)


def _polynomial(exprs, xs):
    """Whether every expression is a polynomial in ``xs``."""
    try:
        for e in exprs:
            sp.Poly(e, *xs)
        return True
    except (sp.PolynomialError, sp.GeneratorsNeeded):
        return False


def operating_point(model, inputs=None, *, params=None, method="auto", guess=None, values=None,
                    **kwargs):
    """An equilibrium of ``model`` for constant inputs.

    Parameters
    ----------
    model : StateModel
    inputs : dict, optional
        Input name to a constant value (number, expression or string).
        Symbolic solution (``"symbolic"``, and ``"auto"`` when sympy
        succeeds): inputs not given stay symbolic.  Numeric: inputs not
        given take the model's default ``input_values``.
    params : dict, optional
        Parameter values (numeric method, and to choose among several
        symbolic solutions); default the model's own.
    method : {"auto", "symbolic", "numeric"}
        ``auto`` tries sympy for linear and polynomial models, then
        :func:`scipy.optimize.root`.
    guess : dict, optional
        State name to initial guess for the numeric solver (default 0),
        also used to pick among several symbolic solutions (the nearest).
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    AnalysisError
        When no equilibrium is found, or it is not unique (linear models
        with a singular ``A``).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
    >>> s.nonlinear("drag", "v", domain="translational", through="c*a**3")
    >>> m = s.state_model()
    >>> operating_point(m, {"F": 8}, params={"c": 1.0, "m": 1.0}).states
    {U_m: 2*(1/c)**(1/3)}
    """
    expect(model, StateModel, operating_point, "model")
    params = params_alias("operating_point", params, values)
    check_kwargs(operating_point, kwargs)
    parameter_values(model, params, allow_missing=True)  # names, numbers and ranges checked
    if method not in ("auto", "symbolic", "numeric"):
        raise AnalysisError(f"operating_point: unknown method {method!r} "
                            "(use 'auto', 'symbolic' or 'numeric')")
    name = model_name(model)
    inputs = dict(inputs or {})
    in_names = {u.name: u for u in model.inputs}
    bad = sorted(k for k in inputs if str(k) not in in_names)
    if bad:
        raise AnalysisError(f"model {name!r} has no input(s) {', '.join(map(str, bad))}; "
                            f"its inputs are {', '.join(in_names) or '(none)'}")
    given = {in_names[str(k)]: _signal_value(k, v, f"model {name!r}") for k, v in inputs.items()}
    guess = {str(k): float(v) for k, v in (guess or {}).items()}
    bad = sorted(set(guess) - {x.name for x in model.states})
    if bad:
        raise AnalysisError(f"guess: model {name!r} has no state(s) {', '.join(bad)}")
    xs = list(model.states)
    if method in ("auto", "symbolic"):
        u_sym = {u: given.get(u, u) for u in model.inputs}
        rhs = [as_expr(f, "model expression").xreplace(u_sym) for f in model.rhs]
        sol = None
        if not xs:
            sol = {}
        elif method == "symbolic" or _polynomial(rhs, xs):
            sol = _solve_symbolic(model, rhs, xs, params, guess, method)
        if sol is not None:
            return OperatingPoint({x: _simplify(sol[x]) for x in xs}, u_sym, True, name)
    # numeric
    pv = parameter_values(model, params)
    u_num = {}
    for u in model.inputs:
        v = given.get(u, model.input_values.get(u.name))
        if v is None:
            raise AnalysisError(f"operating point of {name!r}: input {u.name!r} has no value; "
                                "give it in inputs=")
        v = as_expr(v, f"model {name!r}: input {u}").xreplace(pv)
        try:
            u_num[u] = float(_signal_value(u, v, f"model {name!r}"))
        except TypeError:
            raise AnalysisError(f"operating point of {name!r}: input {u.name} = {v} is not a "
                                "number (numeric solution)") from None
    sub = dict(pv)
    sub.update(u_num)
    F = sp.Matrix([as_expr(f, "model expression").xreplace(sub) for f in model.rhs])
    fun = sp.lambdify([xs], list(F), "numpy")
    jac = sp.lambdify([xs], F.jacobian(xs).tolist(), "numpy")
    from scipy.optimize import root

    x0 = np.array([guess.get(x.name, 0.0) for x in xs], dtype=float)
    with np.errstate(all="ignore"):
        r = root(lambda x: np.asarray(fun(x), dtype=float),
                 x0, jac=lambda x: np.asarray(jac(x), dtype=float), method="hybr")
    res = np.asarray(fun(r.x), dtype=float)
    if not (r.success or np.all(np.abs(res) < 1e-9)) or not np.all(np.isfinite(r.x)):
        raise AnalysisError(f"operating point of {name!r}: the numeric solver found no "
                            f"equilibrium from guess {dict(zip(map(str, xs), x0))} ({r.message}); "
                            "give a better guess=")
    return OperatingPoint({x: float(v) for x, v in zip(xs, r.x)}, u_num, False, name)


def _simplify(e):
    e = as_expr(e, "expression")
    try:
        return sp.factor(sp.cancel(e)) if e.count_ops() < 300 else e
    except (sp.PolynomialError, TypeError, ValueError):
        return e


def _solve_symbolic(model, rhs, xs, values, guess, method):
    name = model_name(model)
    try:
        M, b = sp.linear_eq_to_matrix(rhs, xs)
        linear = True
    except (sp.PolynomialError, ValueError, NotImplementedError):
        linear = False
    if linear:
        if M.det() == 0 if M.shape[0] < 5 else M.rank() < len(xs):
            raise AnalysisError(
                f"operating point of {name!r}: the equilibrium is not unique (the state matrix "
                "is singular: a free integrator, e.g. a position or an unloaded inductor)")
        x = M.LUsolve(b)
        return dict(zip(xs, x))
    try:
        sols = sp.solve(rhs, xs, dict=True)
    except (NotImplementedError, ValueError, TypeError):
        sols = []
    sols = [sl for sl in sols if set(sl) >= set(xs)]
    if not sols:
        if method == "symbolic":
            raise AnalysisError(f"operating point of {name!r}: sympy finds no symbolic "
                                "equilibrium; use method='numeric'")
        return None
    if len(sols) == 1:
        return sols[0]
    # several: the real one nearest the guess, at the parameter values
    pv = parameter_values(model, values, allow_missing=True)
    g = np.array([guess.get(x.name, 0.0) for x in xs])
    best, dist = None, np.inf
    for sl in sols:
        try:
            v = np.array([complex(as_expr(sl[x]).xreplace(pv)) for x in xs])
        except TypeError:
            if method == "symbolic":
                raise AnalysisError(
                    f"operating point of {name!r}: {len(sols)} symbolic equilibria; give "
                    "parameter values (params=) and a guess= to choose one") from None
            return None
        if np.max(np.abs(v.imag), initial=0) > 1e-9 * (1 + np.max(np.abs(v))):
            continue
        d = np.linalg.norm(v.real - g)
        if d < dist:
            best, dist = sl, d
    if best is None:
        return None if method == "auto" else sols[0]
    return best


# ------------------------------------------------------------ linearization
def _delta_zero(e, sub):
    """Replace DiracDelta(arg) by 0 where arg is nonzero at the point."""
    def rep(d):
        arg = d.args[0].xreplace(sub)
        try:
            if abs(complex(arg)) > 0:
                return sp.S.Zero
        except TypeError:
            return d
        raise AnalysisError(f"the model is not differentiable at the operating point: "
                            f"{d.args[0]} = 0 there (e.g. friction at zero slip)")
    return e.replace(lambda z: isinstance(z, sp.DiracDelta), rep)


def linearize(model, point=None, *, states=None, inputs=None, params=None, tol=1e-8,
              check=True, values=None, **kwargs):
    """Linearize ``model`` about an operating point, symbolically.

    Parameters
    ----------
    model : StateModel
    point : OperatingPoint, optional
        Default: ``operating_point(model, inputs, params=params)``, unless
        ``states`` is given.
    states : dict, optional
        A user-supplied operating point: state name to value (number or
        expression); ``inputs`` gives the inputs there (default the model's
        ``input_values``).
    inputs : dict, optional
        Input name to constant value.
    params : dict, optional
        Parameter values used to check a numeric point.
    tol : float
        Relative tolerance of the equilibrium check.
    check : bool
        Verify that the point is an equilibrium (``f(x0, u0) = 0``).
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    StateModel
        Linear (affine) model ``x' = A (x - x0) + B (u - u0)``, outputs
        ``y = y0 + C (x - x0) + D (u - u0)``; named ``"<name> (linearized)"``.

    Raises
    ------
    AnalysisError
        When the given point is no equilibrium (the message names the
        state whose derivative is not zero), or the model cannot be
        differentiated there.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
    >>> s.nonlinear("drag", "v", domain="translational", through="c*a**2")
    >>> lin = linearize(s.state_model(), states={"U_m": 2}, inputs={"F": "4*c"})
    >>> lin.A, lin.B
    (Matrix([[-4*c/m]]), Matrix([[1/m]]))
    >>> linearize(s.state_model(), states={"U_m": 1}, inputs={"F": 3},
    ...           params={"c": 1, "m": 1})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.AnalysisError: ...is not an equilibrium: dU_m/dt = 2 there, not 0
    """
    expect(model, StateModel, linearize, "model")
    params = params_alias("linearize", params, values)
    check_kwargs(linearize, kwargs)
    name = model_name(model)
    user_point = point is None and states is not None
    if point is None:
        if states is None:
            point = operating_point(model, inputs, params=params)
        else:
            snames = {x.name: x for x in model.states}
            bad = sorted(str(k) for k in states if str(k) not in snames)
            missing = sorted(set(snames) - {str(k) for k in states})
            if bad or missing:
                raise AnalysisError(
                    f"operating point of {name!r}: " +
                    (f"no state(s) {', '.join(bad)}; " if bad else "") +
                    (f"missing state(s) {', '.join(missing)}; " if missing else "") +
                    f"the states are {', '.join(snames)}")
            in_names = {u.name: u for u in model.inputs}
            bad = sorted(str(k) for k in (inputs or {}) if str(k) not in in_names)
            if bad:
                raise AnalysisError(f"model {name!r} has no input(s) {', '.join(bad)}")
            u0 = {}
            for u in model.inputs:
                key = next((k for k in (inputs or {}) if str(k) == u.name), None)
                v = inputs[key] if key is not None else model.input_values.get(u.name, u)
                u0[u] = _signal_value(u, v, f"model {name!r}")
            x0 = {snames[str(k)]: as_expr(v, f"model {name!r}: state {k}")
                  for k, v in states.items()}
            point = OperatingPoint(x0, u0, True, name)
    elif not isinstance(point, OperatingPoint):
        raise AnalysisError("point must be an OperatingPoint (or give states= and inputs=)")
    xs, us = list(model.states), list(model.inputs)
    where = f"operating point of {name!r}"
    sub = {x: as_expr(point.states[x], f"{where}: state {x}") for x in xs}
    sub.update({u: as_expr(point.inputs.get(u, u), f"{where}: input {u}") for u in us})
    f0 = [as_expr(f, "model expression").xreplace(sub) for f in model.rhs]
    if check and (user_point or not point.symbolic):
        _check_equilibrium(model, f0, params, tol, point)
    dx = [x - sub[x] for x in xs]
    du = [u - sub[u] for u in us]

    # differentiate with respect to real stand-ins, so that sign, Abs and
    # Heaviside have derivatives (DiracDelta, sign)
    real = {v: sp.Dummy(v.name, real=True) for v in xs + us}
    back_sub = {real[v]: sub[v] for v in xs + us}
    nsub = _numeric_sub(model, params, sub)

    def lin(e, const=None):
        e = as_expr(e, "expression")
        c = e.xreplace(sub) if const is None else const
        terms = [c]
        er = e.xreplace(real)
        for v, d in zip(xs + us, dx + du):
            g = sp.diff(er, real[v])
            if g != 0:
                g = _delta_zero(g.xreplace(back_sub), nsub)
                terms.append(sp.cancel(g) * d if g.count_ops() < 300 else g * d)
        return sp.Add(*terms)

    rhs = tuple(lin(f, sp.S.Zero if check else None) for f in model.rhs)
    outs = tuple(lin(g) for g in model.output_exprs)
    observed = {k: lin(v) for k, v in model.observed.items()}
    psyms = set()
    for e in rhs + outs + tuple(observed.values()):
        psyms |= e.free_symbols
    psyms -= set(xs) | set(us) | {_t}
    return replace(model, name=f"{name} (linearized)", rhs=rhs, output_exprs=outs,
                   observed=MappingProxyType(observed),
                   parameters=tuple(sorted(psyms, key=lambda p: p.name)))


def _numeric_sub(model, values, sub):
    pv = parameter_values(model, values, allow_missing=True)
    return {k: as_expr(v).xreplace(pv) for k, v in sub.items()} | dict(pv)


def _check_equilibrium(model, f0, values, tol, point):
    name = model_name(model)
    pv = parameter_values(model, values, allow_missing=True)
    for x, f in zip(model.states, f0):
        e = as_expr(f, "model expression")
        if e == 0:
            continue
        v = e.xreplace(pv)
        try:
            val = float(v)
        except TypeError:
            if sp.simplify(e) == 0:
                continue
            raise AnalysisError(
                f"operating point of {name!r}: cannot decide whether d{x}/dt = {e} is zero; "
                f"give params= for {', '.join(sorted(map(str, v.free_symbols)))}") from None
        # scale: the size of the terms of f at the point
        scale = 0.0
        for a in sp.Add.make_args(sp.expand(e)):
            try:
                scale = max(scale, abs(float(a.xreplace(pv))))
            except TypeError:
                pass
        if abs(val) > tol * max(scale, 1.0) and abs(val) > 1e-12:
            pt = ", ".join(f"{k}={point.states[k]}" for k in model.states)
            raise AnalysisError(
                f"operating point of {name!r} ({pt}) is not an equilibrium: d{x}/dt = {val:.6g} "
                "there, not 0")
