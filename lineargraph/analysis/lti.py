"""Operating points, linearization and LTI analysis of state models.

* :func:`operating_point` solves ``f(x, u) = 0`` for the states, with sympy
  where it can (parameters and unspecified inputs kept symbolic) and with
  :func:`scipy.optimize.root` otherwise.
* :func:`linearize` gives a new, *linear* :class:`~lineargraph.StateModel`
  about an operating point: ``x' = A (x - x0) + B (u - u0)``, outputs and
  every observed branch variable linearized the same way.  Its states,
  inputs and outputs keep their names and absolute meaning, so its
  ``A, B, C, D`` are the Jacobians at the point and it can be simulated
  like any model.
* :class:`LTI` is the numeric form ``(A, B, C, D)`` of a linear model with
  parameter values substituted (:func:`lti`); every numeric function below
  takes a linear StateModel or an LTI.
* :func:`modes` (eigenvalues, natural frequencies, damping ratios, time
  constants, stiffness ratio), :func:`transfer_function` (symbolic
  ``C (sI - A)^-1 B + D``), :func:`step_response`, :func:`impulse_response`,
  :func:`frequency_response` and :func:`bode_plot`,
  :func:`steady_state_gain`, :func:`controllability`.
* :func:`to_control` (python-control ``StateSpace`` / ``TransferFunction``,
  the ``control`` extra) and :func:`to_scipy` (``scipy.signal.StateSpace``).

A model without outputs is analysed with its states as outputs.  Responses
are of deviations from the operating point for a linearized model.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import analysis as an
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> m = s.state_model(outputs=["V_C"])
>>> an.transfer_function(m, "Vs", "V_C")
1/(C*R*s + 1)
>>> op = an.operating_point(m, {"Vs": 2})
>>> op.states
{V_C: 2}
>>> an.modes(m, values={"R": 1e3, "C": 1e-6}).time_constants
array([0.001])
"""

from dataclasses import dataclass, replace
from types import MappingProxyType
import numbers

import numpy as np
import sympy as sp

from ..exceptions import AnalysisError, ModelError
from ..core.classification import t as _t

__all__ = [
    "s", "OperatingPoint", "operating_point", "linearize", "LTI", "lti", "Modes", "modes",
    "eigenvalues", "stiffness_ratio", "transfer_function", "transfer_matrix", "Response",
    "step_response", "impulse_response", "FrequencyResponse", "frequency_response",
    "bode_plot", "steady_state_gain", "Controllability", "controllability", "to_control",
    "to_scipy", "parameter_values", "step_info", "symbolic_matrices",
]

#: The Laplace variable of :func:`transfer_function`.
s = sp.Symbol("s")


# ------------------------------------------------------------------ helpers
def _check_kwargs(func, kwargs):
    if kwargs:
        raise TypeError(f"{func}() got unexpected keyword argument(s): {', '.join(sorted(kwargs))}")


def _model_name(model):
    return getattr(model, "name", "model")


def parameter_values(model, values=None, *, allow_missing=False):
    """The numeric value of every parameter of ``model``: its own
    ``values`` updated with ``values``.

    Raises
    ------
    AnalysisError
        When ``values`` names something that is not a parameter of the
        model, or a parameter has no value (unless ``allow_missing``).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=1e-3)
    >>> parameter_values(s.state_model(), {"R": 5})
    {C: 0.001, R: 5.0}
    """
    params = {p.name: p for p in model.parameters}
    values = dict(values or {})
    unknown = sorted(k for k in values if str(k) not in params)
    if unknown:
        raise AnalysisError(
            f"model {_model_name(model)!r} has no parameter(s) {', '.join(map(str, unknown))}; "
            f"its parameters are {', '.join(params) or '(none)'}")
    out = {}
    for name, p in params.items():
        if str(name) in {str(k) for k in values}:
            v = values[next(k for k in values if str(k) == name)]
        elif name in model.values:
            v = model.values[name]
        elif allow_missing:
            continue
        else:
            raise AnalysisError(
                f"parameter {name!r} of model {_model_name(model)!r} has no value; give it in values=")
        try:
            out[p] = float(v)
        except (TypeError, ValueError):
            raise AnalysisError(f"parameter {name!r}: value {v!r} is not a number") from None
    return out


def name_index(names, which, what, model):
    """Index of ``which`` (a name, a symbol or an int) in ``names``.

    Parameters
    ----------
    names : sequence of str or sympy.Symbol
        The names (states, inputs, outputs, parameters ...).
    which : str, sympy.Symbol or int
        A name or a position.
    what : str
        What a name is (``"input"``, ``"output"`` ...), for the message.
    model : str
        Whose names they are, for the message.

    Returns
    -------
    int

    Raises
    ------
    AnalysisError
        Naming ``which`` and listing ``names`` when ``which`` is not one of
        them, or when an index is out of range.

    Examples
    --------
    >>> name_index(["V_C", "i_L"], "i_L", "state", "'RLC'")
    1
    >>> name_index(["V_C", "i_L"], "q", "state", "'RLC'")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.AnalysisError: 'RLC' has no state 'q'; its states are V_C, i_L
    """
    names = [str(n) for n in names]
    if isinstance(which, numbers.Integral) and not isinstance(which, bool):
        if not 0 <= which < len(names):
            raise AnalysisError(f"{what} index {which} out of range for {model} "
                                f"({len(names)} {what}s)")
        return int(which)
    if str(which) not in names:
        raise AnalysisError(f"{model} has no {what} {str(which)!r}; its {what}s are "
                            f"{', '.join(names) or '(none)'}")
    return names.index(str(which))


def _signal_value(u, value, where):
    v = sp.sympify(value)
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

    def evalf(self, values):
        """The point as floats, ``values`` mapping parameter (and symbolic
        input) symbols or names to numbers.

        Returns
        -------
        (dict, dict)
            States and inputs, symbol to float.
        """
        sub = {sp.Symbol(str(k)): v for k, v in dict(values).items()}
        out = []
        for d in (self.states, self.inputs):
            o = {}
            for k, e in d.items():
                v = sp.sympify(e).xreplace(sub)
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


def operating_point(model, inputs=None, *, values=None, method="auto", guess=None, **kwargs):
    """An equilibrium of ``model`` for constant inputs.

    Parameters
    ----------
    model : StateModel
    inputs : dict, optional
        Input name to a constant value (number, expression or string).
        Symbolic solution (``"symbolic"``, and ``"auto"`` when sympy
        succeeds): inputs not given stay symbolic.  Numeric: inputs not
        given take the model's default ``input_values``.
    values : dict, optional
        Parameter values (numeric method, and to choose among several
        symbolic solutions); default the model's own.
    method : {"auto", "symbolic", "numeric"}
        ``auto`` tries sympy for linear and polynomial models, then
        :func:`scipy.optimize.root`.
    guess : dict, optional
        State name to initial guess for the numeric solver (default 0),
        also used to pick among several symbolic solutions (the nearest).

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
    >>> operating_point(m, {"F": 8}, values={"c": 1.0, "m": 1.0}).states
    {U_m: 2*(1/c)**(1/3)}
    """
    _check_kwargs("operating_point", kwargs)
    if method not in ("auto", "symbolic", "numeric"):
        raise AnalysisError(f"operating_point: unknown method {method!r} "
                            "(use 'auto', 'symbolic' or 'numeric')")
    name = _model_name(model)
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
        rhs = [sp.sympify(f).xreplace(u_sym) for f in model.rhs]
        sol = None
        if not xs:
            sol = {}
        elif method == "symbolic" or _polynomial(rhs, xs):
            sol = _solve_symbolic(model, rhs, xs, values, guess, method)
        if sol is not None:
            return OperatingPoint({x: _simplify(sol[x]) for x in xs}, u_sym, True, name)
    # numeric
    pv = parameter_values(model, values)
    u_num = {}
    for u in model.inputs:
        v = given.get(u, model.input_values.get(u.name))
        if v is None:
            raise AnalysisError(f"operating point of {name!r}: input {u.name!r} has no value; "
                                "give it in inputs=")
        v = sp.sympify(v).xreplace(pv)
        try:
            u_num[u] = float(_signal_value(u, v, f"model {name!r}"))
        except TypeError:
            raise AnalysisError(f"operating point of {name!r}: input {u.name} = {v} is not a "
                                "number (numeric solution)") from None
    sub = dict(pv)
    sub.update(u_num)
    F = sp.Matrix([sp.sympify(f).xreplace(sub) for f in model.rhs])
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
    e = sp.sympify(e)
    try:
        return sp.factor(sp.cancel(e)) if e.count_ops() < 300 else e
    except (sp.PolynomialError, TypeError, ValueError):
        return e


def _solve_symbolic(model, rhs, xs, values, guess, method):
    name = _model_name(model)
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
            v = np.array([complex(sp.sympify(sl[x]).xreplace(pv)) for x in xs])
        except TypeError:
            if method == "symbolic":
                raise AnalysisError(
                    f"operating point of {name!r}: {len(sols)} symbolic equilibria; give "
                    "parameter values= and a guess= to choose one") from None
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


def linearize(model, point=None, *, states=None, inputs=None, values=None, tol=1e-8,
              check=True, **kwargs):
    """Linearize ``model`` about an operating point, symbolically.

    Parameters
    ----------
    model : StateModel
    point : OperatingPoint, optional
        Default: ``operating_point(model, inputs, values=values)``, unless
        ``states`` is given.
    states : dict, optional
        A user-supplied operating point: state name to value (number or
        expression); ``inputs`` gives the inputs there (default the model's
        ``input_values``).
    inputs : dict, optional
        Input name to constant value.
    values : dict, optional
        Parameter values used to check a numeric point.
    tol : float
        Relative tolerance of the equilibrium check.
    check : bool
        Verify that the point is an equilibrium (``f(x0, u0) = 0``).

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
    ...           values={"c": 1, "m": 1})
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.AnalysisError: ...is not an equilibrium: dU_m/dt = 2 there, not 0
    """
    _check_kwargs("linearize", kwargs)
    name = _model_name(model)
    user_point = point is None and states is not None
    if point is None:
        if states is None:
            point = operating_point(model, inputs, values=values)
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
            x0 = {snames[str(k)]: sp.sympify(v) for k, v in states.items()}
            point = OperatingPoint(x0, u0, True, name)
    elif not isinstance(point, OperatingPoint):
        raise AnalysisError("point must be an OperatingPoint (or give states= and inputs=)")
    xs, us = list(model.states), list(model.inputs)
    sub = {x: sp.sympify(point.states[x]) for x in xs}
    sub.update({u: sp.sympify(point.inputs.get(u, u)) for u in us})
    f0 = [sp.sympify(f).xreplace(sub) for f in model.rhs]
    if check and (user_point or not point.symbolic):
        _check_equilibrium(model, f0, values, tol, point)
    dx = [x - sub[x] for x in xs]
    du = [u - sub[u] for u in us]

    # differentiate with respect to real stand-ins, so that sign, Abs and
    # Heaviside have derivatives (DiracDelta, sign)
    real = {v: sp.Dummy(v.name, real=True) for v in xs + us}
    back_sub = {real[v]: sub[v] for v in xs + us}
    nsub = _numeric_sub(model, values, sub)

    def lin(e, const=None):
        e = sp.sympify(e)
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
    params = set()
    for e in rhs + outs + tuple(observed.values()):
        params |= e.free_symbols
    params -= set(xs) | set(us) | {_t}
    return replace(model, name=f"{name} (linearized)", rhs=rhs, output_exprs=outs,
                   observed=MappingProxyType(observed),
                   parameters=tuple(sorted(params, key=lambda p: p.name)))


def _numeric_sub(model, values, sub):
    pv = parameter_values(model, values, allow_missing=True)
    return {k: sp.sympify(v).xreplace(pv) for k, v in sub.items()} | dict(pv)


def _check_equilibrium(model, f0, values, tol, point):
    name = _model_name(model)
    pv = parameter_values(model, values, allow_missing=True)
    for x, f in zip(model.states, f0):
        e = sp.sympify(f)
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
                f"give values= for {', '.join(sorted(map(str, v.free_symbols)))}") from None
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


# ------------------------------------------------------------ numeric LTI
@dataclass(frozen=True)
class LTI:
    """A numeric linear time-invariant model ``x' = A x + B u``,
    ``y = C x + D u``.

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
    states, inputs, outputs : tuple of str
    name : str
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple
    inputs: tuple
    outputs: tuple
    name: str = "LTI"

    @property
    def order(self):
        return self.A.shape[0]

    def select(self, inputs=None, outputs=None):
        """The sub-system from ``inputs`` to ``outputs`` (names or indices)."""
        ii = (range(len(self.inputs)) if inputs is None else
              [name_index(self.inputs, i, "input", repr(self.name)) for i in _aslist(inputs)])
        oo = (range(len(self.outputs)) if outputs is None else
              [name_index(self.outputs, o, "output", repr(self.name)) for o in _aslist(outputs)])
        ii, oo = list(ii), list(oo)
        return LTI(self.A, self.B[:, ii], self.C[oo, :], self.D[np.ix_(oo, ii)], self.states,
                   tuple(self.inputs[i] for i in ii), tuple(self.outputs[o] for o in oo),
                   self.name)


def _aslist(x):
    return list(x) if isinstance(x, (list, tuple)) else [x]


def symbolic_matrices(model):
    """``(A, B, C, D)`` of a linear StateModel as sympy matrices (``C = I``,
    ``D = 0`` when it has no outputs) and the output names."""
    try:
        A, B = model.A, model.B
        if model.outputs:
            C, D = model.C, model.D
            outs = tuple(str(o) for o in model.outputs)
        else:
            C, D = sp.eye(model.order), sp.zeros(model.order, len(model.inputs))
            outs = tuple(str(x) for x in model.states)
    except ModelError as exc:
        raise AnalysisError(f"{exc}") from None
    return A, B, C, D, outs


def lti(model, values=None, **kwargs):
    """The numeric LTI form of a linear model.

    Parameters
    ----------
    model : StateModel or LTI
        A linear model (use :func:`linearize` on a nonlinear one).
    values : dict, optional
        Parameter values overriding the model's.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> lti(s.state_model()).A
    array([[-1.]])
    """
    _check_kwargs("lti", kwargs)
    if isinstance(model, LTI):
        if values:
            raise AnalysisError("values= cannot be applied to a numeric LTI")
        return model
    A, B, C, D, outs = symbolic_matrices(model)
    pv = parameter_values(model, values)

    def num(M, what):
        Mn = M.xreplace(pv)
        try:
            return np.array(Mn.tolist(), dtype=float).reshape(M.shape)
        except TypeError:
            free = sorted(map(str, Mn.free_symbols))
            raise AnalysisError(f"matrix {what} of {_model_name(model)!r} is not numeric: "
                                f"no value for {', '.join(free)}") from None

    return LTI(num(A, "A"), num(B, "B"), num(C, "C"), num(D, "D"),
               tuple(str(x) for x in model.states), tuple(str(u) for u in model.inputs), outs,
               _model_name(model))


def _sys(model, values, input=None, output=None):
    sys = lti(model, values)
    return sys.select(None if input is None else input, None if output is None else output)


# ------------------------------------------------------------------- modes
@dataclass(frozen=True)
class Modes:
    """The modes of a linear model, sorted by increasing ``|Re|``.

    Attributes
    ----------
    eigenvalues : ndarray of complex
    natural_frequencies : ndarray
        ``|lambda|``, rad/s.
    damping_ratios : ndarray
        ``-Re(lambda) / |lambda|`` (1 for a real stable pole).
    time_constants : ndarray
        ``-1 / Re(lambda)``; ``inf`` for a pole on the imaginary axis,
        negative for an unstable one.
    """

    eigenvalues: np.ndarray
    natural_frequencies: np.ndarray
    damping_ratios: np.ndarray
    time_constants: np.ndarray

    @property
    def stable(self):
        """All eigenvalues in the open left half plane."""
        return bool(np.all(self.eigenvalues.real < 0))

    @property
    def stiffness_ratio(self):
        """``max |Re lambda| / min |Re lambda|`` over the eigenvalues with
        nonzero real part."""
        re = np.abs(self.eigenvalues.real)
        re = re[re > 0]
        return float(re.max() / re.min()) if re.size else 1.0

    def table(self):
        """A text table of the modes."""
        rows = ["eigenvalue                      wn [rad/s]   zeta      tau [s]"]
        for lam, w, z, tau in zip(self.eigenvalues, self.natural_frequencies,
                                  self.damping_ratios, self.time_constants):
            rows.append(f"{lam.real:13.6g} {lam.imag:+13.6g}j  {w:11.5g} {z:8.4f} {tau:12.5g}")
        return "\n".join(rows)


def _modes_from_eig(lam):
    lam = np.asarray(lam, dtype=complex)
    order = np.lexsort((lam.imag, np.abs(lam.real)))
    lam = lam[order]
    wn = np.abs(lam)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(wn > 0, -lam.real / np.where(wn > 0, wn, 1), 1.0)
        tau = np.where(lam.real != 0, -1.0 / np.where(lam.real != 0, lam.real, 1), np.inf)
    return Modes(lam, wn, zeta, tau)


def eigenvalues(model, values=None):
    """Eigenvalues of the state matrix, sorted by increasing ``|Re|``.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> eigenvalues(s.state_model())
    array([-1.+0.j])
    """
    return modes(model, values).eigenvalues


def modes(model, values=None):
    """Eigenvalues, natural frequencies, damping ratios and time constants.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    values : dict, optional

    Returns
    -------
    Modes

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    >>> s.spring("k", "v", value=4.0); s.damper("b", "v", value=0.4)
    >>> md = modes(s.state_model())
    >>> md.natural_frequencies, md.damping_ratios
    (array([2., 2.]), array([0.1, 0.1]))
    >>> print(md.table().splitlines()[1])
             -0.2      -1.98997j            2   0.1000            5
    """
    A = lti(model, values).A
    return _modes_from_eig(np.linalg.eigvals(A) if A.size else np.zeros(0))


def stiffness_ratio(model, values=None):
    """``max |Re lambda| / min |Re lambda|`` of the state matrix.

    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C1", "b", value=1.0); s.resistor("R2", "b", "c", 1e3)
    >>> s.capacitor("C2", "c", value=1.0)
    >>> round(stiffness_ratio(s.state_model()))
    1002
    """
    return modes(model, values).stiffness_ratio


# --------------------------------------------------------- transfer functions
def transfer_matrix(model, *, values=None, inputs=None, outputs=None):
    """The symbolic transfer matrix ``C (sI - A)^-1 B + D`` in :data:`s`,
    each entry cancelled.

    Parameters
    ----------
    model : StateModel (linear)
    values : dict, optional
        Parameter values to substitute first (numeric coefficients).
    inputs, outputs : list, optional
        Names (default all).

    Returns
    -------
    sympy.Matrix
    """
    A, B, C, D, outs = symbolic_matrices(model)
    ins = [str(u) for u in model.inputs]
    ii = list(range(len(ins))) if inputs is None else \
        [name_index(ins, i, "input", repr(_model_name(model))) for i in _aslist(inputs)]
    oo = list(range(len(outs))) if outputs is None else \
        [name_index(outs, o, "output", repr(_model_name(model))) for o in _aslist(outputs)]
    if values is not None:
        pv = parameter_values(model, values, allow_missing=True)
        A, B, C, D = (M.xreplace(pv) for M in (A, B, C, D))
    n = A.shape[0]
    M = s * sp.eye(n) - A
    Bs = B[:, ii]
    X = M.LUsolve(Bs) if n else sp.zeros(0, len(ii))
    G = C[oo, :] * X + D[oo, ii]
    return G.applyfunc(lambda e: sp.factor(sp.cancel(sp.together(e)), s)
                       if values is None else sp.cancel(sp.together(e)))


def transfer_function(model, input, output, *, values=None):
    """The symbolic transfer function from ``input`` to ``output``.

    Parameters
    ----------
    model : StateModel (linear)
    input, output : str or int
        An input name, an output name (a state name when the model has no
        outputs).
    values : dict, optional
        Substitute parameter values first.

    Returns
    -------
    sympy.Expr
        A cancelled rational function of :data:`s`.

    Examples
    --------
    >>> import lineargraph as lg
    >>> sy = lg.System("RLC"); sy.voltage_source("Vs", "a"); sy.resistor("R", "a", "b")
    >>> sy.inductor("L", "b", "c"); sy.capacitor("C", "c")
    >>> transfer_function(sy.state_model(outputs=["V_C"]), "Vs", "V_C")
    1/(C*L*s**2 + C*R*s + 1)
    """
    return transfer_matrix(model, values=values, inputs=[input], outputs=[output])[0, 0]


# --------------------------------------------------------------- responses
@dataclass(frozen=True)
class Response:
    """A time response.

    Attributes
    ----------
    t : ndarray (nt,)
    y : ndarray (nt, ny)
    outputs : tuple of str
    input : str
    kind : str
        ``"step"`` or ``"impulse"``.
    """

    t: np.ndarray
    y: np.ndarray
    outputs: tuple
    input: str
    kind: str

    def __getitem__(self, output):
        return self.y[:, name_index(self.outputs, output, "output", "response")]

    def info(self, output=0, settling=0.02):
        """Step characteristics of one output: see :func:`step_info`."""
        return step_info(self.t, self[output], settling=settling)

    def plot(self, ax=None, **kwargs):
        """Plot every output against time (matplotlib); returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        for j, o in enumerate(self.outputs):
            ax.plot(self.t, self.y[:, j], label=o, **kwargs)
        ax.set_xlabel("t [s]")
        ax.set_title(f"{self.kind} response to {self.input}")
        ax.legend()
        ax.grid(True)
        return ax


def step_info(t, y, *, settling=0.02):
    """Final value, overshoot (percent), rise time (10-90 %) and settling
    time (last exit from the ``settling`` band) of a step response.

    >>> import numpy as np
    >>> tt = np.linspace(0, 10, 2001)
    >>> info = step_info(tt, 1 - np.exp(-tt))
    >>> round(info["settling_time"], 2), info["overshoot"]
    (3.91, 0.0)
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    yf = y[-1]
    y0 = y[0]
    span = yf - y0
    if span == 0:
        return dict(final_value=yf, overshoot=0.0, rise_time=0.0, settling_time=0.0, peak=yf)
    rel = (y - y0) / span
    over = max(0.0, float(rel.max() - 1.0) * 100.0)
    i10 = np.argmax(rel >= 0.1)
    i90 = np.argmax(rel >= 0.9)
    out = np.nonzero(np.abs(rel - 1.0) > settling)[0]
    ts = 0.0 if out.size == 0 else (t[out[-1] + 1] if out[-1] + 1 < t.size else np.inf)
    return dict(final_value=float(yf), overshoot=over, rise_time=float(t[i90] - t[i10]),
                settling_time=float(ts - t[0]), peak=float(y0 + span * rel.max()))


def default_time(A, n=1000):
    """``n`` times from 0 to seven time constants of the slowest stable mode of ``A``.

    Parameters
    ----------
    A : numpy.ndarray
        The state matrix.
    n : int
        The number of times.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> import numpy as np
    >>> t = default_time(np.array([[-2.0]]), 5)
    >>> float(t[-1]), len(t)
    (3.5, 5)
    """
    lam = np.linalg.eigvals(A) if A.size else np.array([-1.0])
    re = np.abs(lam.real[lam.real < 0])
    slow = re.min() if re.size else max(np.abs(lam).max(), 1.0) / 10
    return np.linspace(0.0, 7.0 / slow, n)


def _propagate(A, B, C, D, t, x0, u):
    """Exact response to a constant input ``u`` from ``x0`` at ``t``."""
    from scipy.linalg import expm

    n, m = B.shape
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) <= 0):
        raise AnalysisError("time vector t must be 1-D and strictly increasing")
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A, B
    xs = np.empty((t.size, n))
    x = np.array(x0, dtype=float)
    if t[0] != 0:
        E = expm(M * t[0])
        x = E[:n, :n] @ x + E[:n, n:] @ u
    xs[0] = x
    dt = np.diff(t)
    uniform = np.allclose(dt, dt[0], rtol=1e-9, atol=0) if dt.size else True
    E = expm(M * dt[0]) if dt.size else None
    for k in range(1, t.size):
        if not uniform:
            E = expm(M * dt[k - 1])
        x = E[:n, :n] @ x + E[:n, n:] @ u
        xs[k] = x
    return xs @ C.T + (D @ u)[None, :]


def step_response(model, input=0, output=None, t=None, *, values=None, amplitude=1.0, **kwargs):
    """Response of the outputs to a step of one input, from rest.

    Computed exactly (matrix exponential of the augmented system), so any
    time grid, even uneven, gives samples of the true response.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    input : str or int
    output : str, int or list, optional
        Default all outputs.
    t : array, optional
        Default: 1000 points over 7 slowest time constants.
    values : dict, optional
    amplitude : float

    Returns
    -------
    Response

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> r = step_response(s.state_model(), "Vs", t=[0, 1, 2])
    >>> r.y[:, 0].round(4)
    array([0.    , 0.6321, 0.8647])
    """
    _check_kwargs("step_response", kwargs)
    sys = _sys(model, values, input, output)
    t = default_time(sys.A) if t is None else np.asarray(t, float)
    u = np.array([float(amplitude)])
    y = _propagate(sys.A, sys.B, sys.C, sys.D, t, np.zeros(sys.order), u)
    return Response(t, y, sys.outputs, sys.inputs[0], "step")


def impulse_response(model, input=0, output=None, t=None, *, values=None, **kwargs):
    """Response to a unit impulse of one input: ``y = C e^(At) B`` (the
    ``D delta(t)`` term left out, as python-control does).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> impulse_response(s.state_model(), "Vs", t=[0, 1]).y[:, 0].round(4)
    array([1.    , 0.3679])
    """
    _check_kwargs("impulse_response", kwargs)
    sys = _sys(model, values, input, output)
    t = default_time(sys.A) if t is None else np.asarray(t, float)
    y = _propagate(sys.A, np.zeros((sys.order, 1)), sys.C, np.zeros((len(sys.outputs), 1)),
                   t, sys.B[:, 0], np.zeros(1))
    return Response(t, y, sys.outputs, sys.inputs[0], "impulse")


@dataclass(frozen=True)
class FrequencyResponse:
    """``H(j omega)`` of a linear model.

    Attributes
    ----------
    omega : ndarray (nw,)
        rad/s.
    H : ndarray (nw, ny, nu) complex
    inputs, outputs : tuple of str
    """

    omega: np.ndarray
    H: np.ndarray
    inputs: tuple
    outputs: tuple

    def magnitude(self, output=0, input=0):
        return np.abs(self._h(output, input))

    def magnitude_db(self, output=0, input=0):
        return 20 * np.log10(self.magnitude(output, input))

    def phase_deg(self, output=0, input=0):
        """Unwrapped phase in degrees."""
        return np.degrees(np.unwrap(np.angle(self._h(output, input))))

    def _h(self, output, input):
        return self.H[:, name_index(self.outputs, output, "output", "response"),
                      name_index(self.inputs, input, "input", "response")]

    def plot(self, output=0, input=0, axes=None):
        """Bode plot (magnitude in dB and phase in degrees); returns the figure."""
        import matplotlib.pyplot as plt

        if axes is None:
            fig, axes = plt.subplots(2, 1, sharex=True)
        else:
            fig = axes[0].figure
        axes[0].semilogx(self.omega, self.magnitude_db(output, input))
        axes[1].semilogx(self.omega, self.phase_deg(output, input))
        axes[0].set_ylabel("|H| [dB]")
        axes[1].set_ylabel("phase [deg]")
        axes[1].set_xlabel("omega [rad/s]")
        o = self.outputs[name_index(self.outputs, output, "output", "response")]
        i = self.inputs[name_index(self.inputs, input, "input", "response")]
        axes[0].set_title(f"Bode: {i} -> {o}")
        for a in axes:
            a.grid(True, which="both")
        return fig


def _freq(A, B, C, D, omega):
    n = A.shape[0]
    jw = 1j * np.asarray(omega, float)
    M = jw[:, None, None] * np.eye(n)[None] - A[None]
    X = np.linalg.solve(M, np.broadcast_to(B, (jw.size,) + B.shape))
    return C[None] @ X + D[None]


def frequency_response(model, omega=None, *, input=None, output=None, values=None, **kwargs):
    """``H(j omega) = C (j omega I - A)^-1 B + D`` on a grid (vectorised).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fr = frequency_response(s.state_model(), [1.0])
    >>> round(float(fr.magnitude_db()[0]), 3), round(float(fr.phase_deg()[0]), 1)
    (-3.01, -45.0)
    """
    _check_kwargs("frequency_response", kwargs)
    sys = _sys(model, values, input, output)
    if omega is None:
        lam = np.abs(np.linalg.eigvals(sys.A)) if sys.order else np.array([1.0])
        lam = lam[lam > 0] if np.any(lam > 0) else np.array([1.0])
        omega = np.logspace(np.log10(lam.min()) - 2, np.log10(lam.max()) + 2, 500)
    omega = np.asarray(omega, float)
    return FrequencyResponse(omega, _freq(sys.A, sys.B, sys.C, sys.D, omega), sys.inputs,
                             sys.outputs)


def bode_plot(model, input=0, output=0, omega=None, *, values=None, axes=None):
    """Bode plot of one input-output pair; returns the matplotlib figure.

    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fig = bode_plot(s.state_model(), "Vs", "V_C")
    >>> len(fig.axes)
    2
    """
    fr = frequency_response(model, omega, input=input, output=output, values=values)
    return fr.plot(axes=axes)


# --------------------------------------------------- gains, controllability
def steady_state_gain(model, *, inputs=None, outputs=None, values=None):
    """DC gain ``G(0) = D - C A^-1 B`` (outputs x inputs).

    Raises
    ------
    AnalysisError
        When ``A`` is singular (a free integrator: no unique steady state).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> steady_state_gain(s.state_model())
    array([[1.]])
    """
    sys = lti(model, values).select(inputs, outputs)
    try:
        if np.linalg.cond(sys.A) > 1e14:
            raise np.linalg.LinAlgError
        X = np.linalg.solve(sys.A, sys.B)
    except np.linalg.LinAlgError:
        raise AnalysisError(f"model {sys.name!r}: the state matrix is singular, so there is no "
                            "unique steady state (a free integrator)") from None
    return sys.D - sys.C @ X


@dataclass(frozen=True)
class Controllability:
    """Controllability of ``(A, B)`` by the PBH test.

    Attributes
    ----------
    controllable : bool
    rank : int
        Number of controllable modes.
    uncontrollable : ndarray
        The eigenvalues no chosen input reaches.
    inputs : tuple of str
    margins : ndarray
        For each eigenvalue, the smallest singular value of
        ``[lambda I - A, B]`` with its rows normalised (0 = uncontrollable;
        a repeated eigenvalue counts as many uncontrollable modes as the
        rank of that matrix falls short of ``n``).
    """

    controllable: bool
    rank: int
    uncontrollable: np.ndarray
    inputs: tuple
    eigenvalues: np.ndarray
    margins: np.ndarray


def controllability(model, inputs=None, *, values=None, tol=1e-9):
    """Which modes ``inputs`` can move (PBH test, robust to stiffness).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> controllability(s.state_model()).controllable
    True
    """
    sys = lti(model, values).select(inputs, None)
    n = sys.order
    lam = np.linalg.eigvals(sys.A) if n else np.zeros(0)
    # balance the scales: columns of A and rows by the state's magnitude
    margins = np.ones(lam.size)
    unc = []
    done = np.zeros(lam.size, bool)
    for i, l in enumerate(lam):
        if done[i]:
            continue
        same = np.abs(lam - l) <= 1e-8 * max(abs(l), 1.0)
        done |= same
        M = np.hstack([l * np.eye(n) - sys.A, sys.B])
        Mn = M / np.maximum(np.linalg.norm(M, axis=1, keepdims=True), 1e-300)
        sv = np.linalg.svd(Mn, compute_uv=False)
        deficiency = int(np.sum(sv < tol))
        margins[same] = sv[-1]
        unc.extend([l] * deficiency)
    unc = np.array(unc, dtype=lam.dtype)
    return Controllability(bool(unc.size == 0), int(n - unc.size), unc, sys.inputs, lam, margins)


# ------------------------------------------------------------------ export
def _import_control():
    try:
        import control
    except ImportError:
        raise ImportError("python-control is needed: pip install 'lineargraph[control]'") \
            from None
    return control


def to_control(model, *, values=None, kind="ss", inputs=None, outputs=None, **kwargs):
    """Export to python-control (the ``control`` extra).

    Parameters
    ----------
    model : StateModel (linear) or LTI
    kind : {"ss", "tf"}
        ``control.StateSpace`` or ``control.TransferFunction``.
    inputs, outputs : list, optional
        Sub-system (default all).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> sys = to_control(s.state_model())
    >>> sys.input_labels, sys.output_labels
    (['Vs'], ['V_C'])
    """
    _check_kwargs("to_control", kwargs)
    if kind not in ("ss", "tf"):
        raise AnalysisError(f"to_control: kind must be 'ss' or 'tf', not {kind!r}")
    control = _import_control()
    sys = lti(model, values).select(inputs, outputs)
    ss = control.ss(sys.A, sys.B, sys.C, sys.D, inputs=list(sys.inputs),
                    outputs=list(sys.outputs), states=list(sys.states), name=_clean(sys.name))
    if kind == "ss":
        return ss
    return control.ss2tf(ss, inputs=list(sys.inputs), outputs=list(sys.outputs))


def _clean(name):
    return "".join(c if c.isalnum() else "_" for c in str(name))


def to_scipy(model, *, values=None, inputs=None, outputs=None, **kwargs):
    """Export to ``scipy.signal.StateSpace`` (an ``lti`` subclass).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> to_scipy(s.state_model()).A
    array([[-1.]])
    """
    _check_kwargs("to_scipy", kwargs)
    from scipy import signal

    sys = lti(model, values).select(inputs, outputs)
    return signal.StateSpace(sys.A, sys.B, sys.C, sys.D)
