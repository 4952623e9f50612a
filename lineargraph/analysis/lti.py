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
* :class:`LTI` (:mod:`lineargraph.numeric.lti`, the one numeric type, also
  what :func:`lineargraph.numeric_state_space` returns) is the numeric form
  ``(A, B, C, D)`` of a linear model with parameter values substituted
  (:func:`lti`); every numeric function below takes a linear StateModel
  (with ``values=``) or an LTI, and computes its numbers with the batched
  :mod:`lineargraph.numeric.metrics` (one parameter set).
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
>>> an.modes(m, params={"R": 1e3, "C": 1e-6}).time_constants
array([0.001])
"""

from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
import sympy as sp

from .._api import check_kwargs, params_alias, require_extra
from ..exceptions import AnalysisError
from ..core.classification import t as _t
from ..core.reduction import StateModel
from ..core.system import System
from ..numeric import metrics as _metrics
from ..numeric.lti import (LTI, _aslist, _model_name, name_index, _sympy_number,
                           parameter_values, symbolic_matrices)
from ..sim.result import SimulationResult, step_info

__all__ = [
    "s", "OperatingPoint", "operating_point", "linearize", "LTI", "lti", "Modes", "modes",
    "eigenvalues", "stiffness_ratio", "transfer_function", "transfer_matrix",
    "step_response", "impulse_response", "FrequencyResponse", "frequency_response",
    "bode_plot", "steady_state_gain", "Controllability", "controllability", "to_control",
    "to_scipy", "parameter_values", "step_info", "symbolic_matrices",
]

#: The Laplace variable of :func:`transfer_function`.
s = sp.Symbol("s")


# ------------------------------------------------------------------ helpers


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

        Parameters
        ----------
        values : dict
            Parameter (and symbolic input) symbols or names to numbers.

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
    params = params_alias("operating_point", params, values)
    check_kwargs(operating_point, kwargs)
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
    params = params_alias("linearize", params, values)
    check_kwargs(linearize, kwargs)
    name = _model_name(model)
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
            x0 = {snames[str(k)]: sp.sympify(v) for k, v in states.items()}
            point = OperatingPoint(x0, u0, True, name)
    elif not isinstance(point, OperatingPoint):
        raise AnalysisError("point must be an OperatingPoint (or give states= and inputs=)")
    xs, us = list(model.states), list(model.inputs)
    sub = {x: sp.sympify(point.states[x]) for x in xs}
    sub.update({u: sp.sympify(point.inputs.get(u, u)) for u in us})
    f0 = [sp.sympify(f).xreplace(sub) for f in model.rhs]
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
    psyms = set()
    for e in rhs + outs + tuple(observed.values()):
        psyms |= e.free_symbols
    psyms -= set(xs) | set(us) | {_t}
    return replace(model, name=f"{name} (linearized)", rhs=rhs, output_exprs=outs,
                   observed=MappingProxyType(observed),
                   parameters=tuple(sorted(psyms, key=lambda p: p.name)))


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


# ------------------------------------------------------------ numeric LTI
def lti(model, params=None, *, values=None, **kwargs):
    """The numeric LTI form of a linear model: :meth:`LTI.from_model
    <lineargraph.numeric.lti.LTI.from_model>` for a StateModel, the LTI
    itself for an LTI (from here or from
    :func:`~lineargraph.numeric.numeric_state_space`).

    Parameters
    ----------
    model : StateModel or LTI
        A linear model (use :func:`linearize` on a nonlinear one).
    params : dict, optional
        Parameter values overriding the model's (StateModel only).
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    LTI

    Raises
    ------
    AnalysisError
        For a nonlinear model, a parameter without a value, ``params=``
        with an LTI (its numbers are fixed), or something else.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> lti(s.state_model()).A
    array([[-1.]])
    """
    params = params_alias("lti", params, values)
    check_kwargs(lti, kwargs)
    if isinstance(model, LTI):
        if params:
            raise AnalysisError(f"params= cannot be applied to the numeric LTI {model.name!r} "
                                f"(its parameter values are fixed: {dict(model.values)})")
        return model
    if not isinstance(model, StateModel):
        hint = (" (use its state_model(), or lineargraph.numeric_state_space for the numbers)"
                if isinstance(model, System) else "")
        raise AnalysisError(f"expected a linear StateModel or an LTI, got "
                            f"{type(model).__name__}{hint}")
    return LTI.from_model(model, params)


def _sys(model, values, input=None, output=None):
    """The dense LTI of ``model`` from ``input`` to ``output`` (default all)."""
    return lti(model, values).select(input, output).dense()


def _one(sys):
    """The stacks ``(1, ...)`` of one LTI's matrices, for :mod:`~lineargraph.numeric.metrics`."""
    return tuple(np.asarray(M)[None] for M in (sys.A, sys.B, sys.C, sys.D))


# ------------------------------------------------------------------- modes
@dataclass(frozen=True)
class Modes:
    """The modes of a linear model, in the order of
    :func:`lineargraph.numeric.metrics.eigenvalues` (increasing ``|Re|``,
    ties by increasing ``Im``).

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
        return float(_metrics.stiffness_ratio(self.eigenvalues[None])[0])

    def table(self):
        """A text table of the modes."""
        rows = ["eigenvalue                      wn [rad/s]   zeta      tau [s]"]
        for lam, w, z, tau in zip(self.eigenvalues, self.natural_frequencies,
                                  self.damping_ratios, self.time_constants):
            rows.append(f"{lam.real:13.6g} {lam.imag:+13.6g}j  {w:11.5g} {z:8.4f} {tau:12.5g}")
        return "\n".join(rows)


def eigenvalues(model, params=None, *, values=None):
    """Eigenvalues of the state matrix, sorted by increasing ``|Re|``.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> eigenvalues(s.state_model())
    array([-1.+0.j])
    """
    params = params_alias("eigenvalues", params, values)
    return modes(model, params).eigenvalues


def modes(model, params=None, *, values=None):
    """Eigenvalues, natural frequencies, damping ratios and time constants.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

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
    params = params_alias("modes", params, values)
    lam = _metrics.eigenvalues(_one(_sys(model, params))[0])
    return Modes(lam[0], _metrics.natural_frequencies(lam)[0], _metrics.damping_ratios(lam)[0],
                 _metrics.time_constants(lam)[0])


def stiffness_ratio(model, params=None, *, values=None):
    """``max |Re lambda| / min |Re lambda|`` of the state matrix.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 1.0)
    >>> s.capacitor("C1", "b", value=1.0); s.resistor("R2", "b", "c", 1e3)
    >>> s.capacitor("C2", "c", value=1.0)
    >>> round(stiffness_ratio(s.state_model()))
    1002
    """
    params = params_alias("stiffness_ratio", params, values)
    return modes(model, params).stiffness_ratio


# --------------------------------------------------------- transfer functions
def transfer_matrix(model, *, params=None, inputs=None, outputs=None, values=None):
    """The symbolic transfer matrix ``C (sI - A)^-1 B + D`` in :data:`s`,
    each entry cancelled.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        An LTI gives rational functions with float coefficients.
    params : dict, optional
        Parameter values to substitute first (numeric coefficients;
        StateModel only).
    inputs, outputs : list, optional
        Names (default all).
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    sympy.Matrix

    Examples
    --------
    >>> import lineargraph as lg
    >>> sy = lg.System("RC"); sy.voltage_source("Vs", "a"); sy.resistor("R", "a", "b", 2.0)
    >>> sy.capacitor("C", "b", value=0.5)
    >>> m = sy.state_model(outputs=["V_C"])
    >>> transfer_matrix(m), transfer_matrix(lti(m))
    (Matrix([[1/(C*R*s + 1)]]), Matrix([[1/(s + 1)]]))
    """
    params = params_alias("transfer_matrix", params, values)
    if isinstance(model, LTI):
        sys = lti(model, params).dense()
        A, B, C, D = (sp.Matrix(*M.shape, [_sympy_number(v) for v in np.ravel(M)])
                      for M in (sys.A, sys.B, sys.C, sys.D))
        outs, ins, numeric = sys.outputs, sys.inputs, True
    else:
        if not isinstance(model, StateModel):
            lti(model)  # the error for anything else
        A, B, C, D, outs = symbolic_matrices(model)
        ins = [str(u) for u in model.inputs]
        numeric = params is not None
        if numeric:
            pv = parameter_values(model, params, allow_missing=True)
            A, B, C, D = (M.xreplace(pv) for M in (A, B, C, D))
    where = repr(_model_name(model))
    ii = list(range(len(ins))) if inputs is None else \
        [name_index(ins, i, "input", where) for i in _aslist(inputs)]
    oo = list(range(len(outs))) if outputs is None else \
        [name_index(outs, o, "output", where) for o in _aslist(outputs)]
    n = A.shape[0]
    M = s * sp.eye(n) - A
    Bs = B[:, ii]
    X = M.LUsolve(Bs) if n else sp.zeros(0, len(ii))
    G = C[oo, :] * X + D[oo, ii]
    return G.applyfunc(lambda e: sp.cancel(sp.together(e)) if numeric
                       else sp.factor(sp.cancel(sp.together(e)), s))


def transfer_function(model, input, output, *, params=None, values=None):
    """The symbolic transfer function from ``input`` to ``output``.

    Parameters
    ----------
    model : StateModel (linear)
    input, output : str or int
        An input name, an output name (a state name when the model has no
        outputs).
    params : dict, optional
        Substitute parameter values first.
    values : dict, optional
        Deprecated alias of ``params``.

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
    params = params_alias("transfer_function", params, values)
    return transfer_matrix(model, params=params, inputs=[input], outputs=[output])[0, 0]


# --------------------------------------------------------------- responses
def _response(model, sys, values, kind, t, amplitude):
    """The :class:`~lineargraph.sim.result.SimulationResult` of a step or
    impulse response of the selected ``sys`` (one input) of ``model``: the
    states from :mod:`lineargraph.numeric.metrics` (exact at the samples),
    the outputs from them."""
    A, B, C, D = _one(sys)
    t = _metrics.time_grid(_metrics.eigenvalues(A)[0]) if t is None else np.asarray(t, float)
    eye = np.eye(sys.order)[None]  # the states are the outputs of (A, B, I, 0)
    if kind == "step":
        zero = np.zeros((1, sys.order, 1))
        X = _metrics.step_response(A, B, eye, zero, t)[0, :, :, 0] * amplitude
        Y = _metrics.step_response(A, B, C, D, t)[0, :, :, 0] * amplitude
        U = np.full((t.size, 1), amplitude)
    else:
        X = _metrics.impulse_response(A, B, eye, t)[0, :, :, 0]
        Y = _metrics.impulse_response(A, B, C, t)[0, :, :, 0]
        U = np.zeros((t.size, 1))

    def branch(name):
        one = _sys(model.with_outputs([name]), values, sys.inputs[0])
        return (X @ one.C.T + U @ one.D.T)[:, 0]

    known = isinstance(model, StateModel)
    return SimulationResult(t, X, y=Y, u=U, states=sys.states,
                            outputs=sys.outputs, inputs=sys.inputs, name=sys.name, kind=kind,
                            model=model if known else None, branch=branch if known else None,
                            method="expm")


def step_response(model, input=0, output=None, t=None, *, params=None, amplitude=1.0,
                  values=None, **kwargs):
    """Response of the outputs to a step of one input, from rest.

    Computed exactly (:func:`lineargraph.numeric.metrics.step_response`),
    so any time grid, even uneven, gives samples of the true response.

    Parameters
    ----------
    model : StateModel (linear) or LTI
    input : str or int
    output : str, int or list, optional
        Default all outputs.
    t : array, optional
        Default: 1000 points over 7 slowest time constants.
    params : dict, optional
        Parameter values overriding the model's.
    amplitude : float
        Height of the step.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    SimulationResult
        ``kind="step"``: the states, the outputs and the input (the step);
        :meth:`~lineargraph.sim.result.SimulationResult.info` gives the step
        characteristics.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> r = step_response(s.state_model(), "Vs", t=[0, 1, 2])
    >>> r.y[:, 0].round(4)
    array([0.    , 0.6321, 0.8647])
    """
    params = params_alias("step_response", params, values)
    check_kwargs(step_response, kwargs)
    sys = _sys(model, params, input, output)
    return _response(model, sys, params, "step", t, float(amplitude))


def impulse_response(model, input=0, output=None, t=None, *, params=None, values=None, **kwargs):
    """Response to a unit impulse of one input: ``y = C e^(At) B`` (the
    ``D delta(t)`` term left out, as python-control does).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    input : int or str
        The input.
    output : int or str, optional
        Default all outputs.
    t : array, optional
        Default: 1000 points over 7 slowest time constants.
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    SimulationResult
        ``kind="impulse"``; its input ``u`` is zero (the impulse, at
        ``t = 0-``, has set ``x(0+) = B``).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> impulse_response(s.state_model(), "Vs", t=[0, 1]).y[:, 0].round(4)
    array([1.    , 0.3679])
    """
    params = params_alias("impulse_response", params, values)
    check_kwargs(impulse_response, kwargs)
    sys = _sys(model, params, input, output)
    return _response(model, sys, params, "impulse", t, 1.0)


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
        """``|H(j omega)|`` of one entry.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return np.abs(self._h(output, input))

    def magnitude_db(self, output=0, input=0):
        """``20 log10 |H(j omega)|`` of one entry.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return 20 * np.log10(self.magnitude(output, input))

    def phase_deg(self, output=0, input=0):
        """Unwrapped phase in degrees.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        """
        return np.degrees(np.unwrap(np.angle(self._h(output, input))))

    def _h(self, output, input):
        return self.H[:, name_index(self.outputs, output, "output", "response"),
                      name_index(self.inputs, input, "input", "response")]

    def plot(self, output=0, input=0, axes=None):
        """Bode plot (magnitude in dB and phase in degrees); returns the figure.

        Parameters
        ----------
        output, input : int or str
            The output and input of the entry.
        axes : (Axes, Axes), optional
            Magnitude and phase axes to draw on (default: a new figure).
        """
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


def frequency_response(model, omega=None, *, input=None, output=None, params=None, values=None,
                       **kwargs):
    """``H(j omega) = C (j omega I - A)^-1 B + D`` on a grid (vectorised).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    omega : array, optional
        Angular frequencies in rad/s (default: around the model's modes).
    input, output : int or str, optional
        One input and one output (default all).
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fr = frequency_response(s.state_model(), [1.0])
    >>> round(float(fr.magnitude_db()[0]), 3), round(float(fr.phase_deg()[0]), 1)
    (-3.01, -45.0)
    """
    params = params_alias("frequency_response", params, values)
    check_kwargs(frequency_response, kwargs)
    sys = _sys(model, params, input, output)
    A, B, C, D = _one(sys)
    omega = (_metrics.frequency_grid(_metrics.eigenvalues(A)[0]) if omega is None
             else np.asarray(omega, float))
    return FrequencyResponse(omega, _metrics.frequency_response(A, B, C, D, omega)[0],
                             sys.inputs, sys.outputs)


def bode_plot(model, input=0, output=0, omega=None, *, params=None, axes=None, values=None):
    """Bode plot of one input-output pair; returns the matplotlib figure.

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    input, output : int or str
        The input and output of the pair.
    omega : array, optional
        Angular frequencies in rad/s (default: around the model's modes).
    params : dict, optional
        Parameter values overriding the model's.
    axes : (Axes, Axes), optional
        Magnitude and phase axes to draw on.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> fig = bode_plot(s.state_model(), "Vs", "V_C")
    >>> len(fig.axes)
    2
    """
    params = params_alias("bode_plot", params, values)
    fr = frequency_response(model, omega, input=input, output=output, params=params)
    return fr.plot(axes=axes)


# --------------------------------------------------- gains, controllability
def steady_state_gain(model, *, inputs=None, outputs=None, params=None, values=None):
    """DC gain ``G(0) = D - C A^-1 B`` (outputs x inputs).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    inputs, outputs : list of str or int, optional
        Names or indices (default all).
    params : dict, optional
        Parameter values overriding the model's.
    values : dict, optional
        Deprecated alias of ``params``.

    Raises
    ------
    AnalysisError
        When ``A`` is singular (a pole at zero, a free integrator: no unique
        steady state); the message names the states that integrate freely.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> steady_state_gain(s.state_model())
    array([[1.]])
    """
    params = params_alias("steady_state_gain", params, values)
    sys = _sys(model, params, inputs, outputs)
    return _metrics.dc_gain(*_one(sys), states=sys.states, name=sys.name)[0]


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


def controllability(model, inputs=None, *, params=None, tol=1e-9, values=None):
    """Which modes ``inputs`` can move (PBH test, robust to stiffness).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    inputs : list of str or int, optional
        The inputs (default all).
    params : dict, optional
        Parameter values overriding the model's.
    tol : float
        Relative tolerance of the rank test.
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> controllability(s.state_model()).controllable
    True
    """
    params = params_alias("controllability", params, values)
    sys = _sys(model, params, inputs, None)
    n = sys.order
    lam = _metrics.eigenvalues(sys.A[None])[0]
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
def to_control(model, *, params=None, kind="ss", inputs=None, outputs=None, values=None, **kwargs):
    """Export to python-control (the ``control`` extra).

    Parameters
    ----------
    model : StateModel (linear) or LTI
    kind : {"ss", "tf"}
        ``control.StateSpace`` or ``control.TransferFunction``.
    inputs, outputs : list, optional
        Sub-system (default all).
    values : dict, optional
        Deprecated alias of ``params``.
    params : dict, optional
        Parameter values overriding the model's.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> sys = to_control(s.state_model())
    >>> sys.input_labels, sys.output_labels
    (['Vs'], ['V_C'])
    """
    params = params_alias("to_control", params, values)
    check_kwargs(to_control, kwargs)
    if kind not in ("ss", "tf"):
        raise AnalysisError(f"to_control: kind must be 'ss' or 'tf', not {kind!r}")
    control = require_extra("control", "to_control()")
    sys = _sys(model, params, inputs, outputs)
    ss = control.ss(sys.A, sys.B, sys.C, sys.D, inputs=list(sys.inputs),
                    outputs=list(sys.outputs), states=list(sys.states), name=_clean(sys.name))
    if kind == "ss":
        return ss
    return control.ss2tf(ss, inputs=list(sys.inputs), outputs=list(sys.outputs))


def _clean(name):
    return "".join(c if c.isalnum() else "_" for c in str(name))


def to_scipy(model, *, params=None, inputs=None, outputs=None, values=None, **kwargs):
    """Export to ``scipy.signal.StateSpace`` (an ``lti`` subclass).

    Parameters
    ----------
    model : StateModel (linear) or LTI
        The model.
    params : dict, optional
        Parameter values overriding the model's.
    inputs, outputs : list of str or int, optional
        Sub-system (default all).
    values : dict, optional
        Deprecated alias of ``params``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> to_scipy(s.state_model()).A
    array([[-1.]])
    """
    params = params_alias("to_scipy", params, values)
    check_kwargs(to_scipy, kwargs)
    from scipy import signal

    sys = _sys(model, params, inputs, outputs)
    return signal.StateSpace(sys.A, sys.B, sys.C, sys.D)
