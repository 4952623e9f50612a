"""Forward sensitivities of a state model along a trajectory.

The sensitivity equations ``dS/dt = df/dx S + df/dp`` (``S = dx/dp``) are
derived symbolically from the model (linear or not) and integrated with
the state by the simulator's driver (:mod:`lineargraph.sim.driver`), with
its step and wall-time budgets; the outputs' sensitivities are
``dy/dp = dg/dx S + dg/dp``.  A parameter may also be a constant input
(e.g. a Coulomb friction force).  :func:`sensitivities` returns a
:class:`~lineargraph.sim.result.SimulationResult` whose ``S`` holds
``dy/dp`` (also the signals ``"dy/dp"``); :func:`lineargraph.analysis.estimation.estimate`
uses the same integration for its Jacobian.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
>>> r = sensitivities(s.state_model(), ["R"], [0.0, 1.0])
>>> round(float(r["dV_C/dR"][1]), 5)  # d/dR (1 - exp(-t/R)) = -t/R^2 exp(-t/R)
-0.36788
"""

import numpy as np
import sympy as sp

from .._api import expect, check_kwargs, params_alias
from ..core.parameters import resolve_parameters
from ..exceptions import AnalysisError, ParameterError
from ..core.classification import t as _t
from ..core.parsing import as_expr
from ..numeric.codegen import jacobian, lambdify
from .driver import integrate_ode
from .result import SimulationResult
from ..core.model import StateModel

__all__ = ["sensitivities"]


class SensitivitySystem:
    """The model and its forward sensitivity equations for a fixed set of
    parameters to vary (the others and the inputs folded in); for the
    package: :func:`sensitivities` and :mod:`lineargraph.analysis.estimation`
    integrate it."""

    def __init__(self, model, parameters, *, outputs=None, inputs=None, values=None):
        name = model.name
        if isinstance(parameters, str):
            parameters = [parameters]
        pnames = [str(p) for p in parameters]
        if not pnames:
            raise AnalysisError("give at least one parameter")
        dup = sorted({p for p in pnames if pnames.count(p) > 1})
        if dup:
            raise AnalysisError(f"parameter(s) {', '.join(dup)} given twice")
        params = {p.name: p for p in model.parameters}
        in_syms = {u.name: u for u in model.inputs}
        unknown = [p for p in pnames if p not in params and p not in in_syms]
        if unknown:
            raise ParameterError(
                f"model {name!r} has no parameter {', '.join(map(repr, unknown))}; its parameters "
                f"are {', '.join(params) or '(none)'} (a constant input, "
                f"{', '.join(in_syms) or 'none here'}, may be fitted too)")
        self.parameters = tuple(pnames)
        self.psyms = [params.get(p) or in_syms[p] for p in pnames]
        # outputs
        if outputs is None:
            if model.outputs:
                outs, oexprs = [str(o) for o in model.outputs], list(model.output_exprs)
            else:
                outs, oexprs = [str(x) for x in model.states], list(model.states)
        else:
            outs = [str(o) for o in ([outputs] if isinstance(outputs, str) else outputs)]
            have = {str(o): e for o, e in zip(model.outputs, model.output_exprs)}
            have.update({str(x): x for x in model.states})
            oexprs = []
            for o in outs:
                if o in have:
                    oexprs.append(have[o])
                else:
                    try:
                        oexprs.append(model.express(o))
                    except Exception as exc:  # ModelError / ParseError naming the name
                        raise AnalysisError(
                            f"model {name!r} has no output {o!r}: {exc}") from None
        self.outputs = tuple(outs)
        # values: the parameters not varied (folded in), the nominal varied ones
        vals = {str(k): v for k, v in (values or {}).items()}
        self._where = where = f"model {name!r}"
        fixed = resolve_parameters([p for p in params if p not in pnames], model.values,
                                   {k: v for k, v in vals.items() if k not in pnames},
                                   where=where, also=list(in_syms) + pnames, rules=model.rules)
        sub = {params[p]: sp.Float(v) for p, v in fixed.items()}
        own = {p: model.values.get(p) if p in params else model.input_values.get(p)
               for p in pnames}
        self.nominal = resolve_parameters(pnames, own, {k: vals[k] for k in pnames if k in vals},
                                          where=where, allow_missing=True, rules=model.rules)
        inputs = dict(inputs or {})
        bad = sorted(str(k) for k in inputs if str(k) not in in_syms)
        if bad:
            raise AnalysisError(f"model {name!r} has no input(s) {', '.join(bad)}; its inputs are "
                                f"{', '.join(in_syms) or '(none)'}")
        for u in model.inputs:
            if u.name in pnames:
                continue
            v = inputs.get(u.name, model.input_values.get(u.name))
            if v is None:
                raise AnalysisError(f"input {u.name!r} of model {name!r} has no value; give it in "
                                    "inputs=")
            if callable(v) and not isinstance(v, sp.Basic):
                raise AnalysisError(f"input {u.name!r}: give a number or an expression of t "
                                    "(a string or sympy), not a Python callable")
            e = as_expr(v, f"input {u.name!r}").xreplace(sub)
            if e.free_symbols - {_t}:
                raise AnalysisError(f"input {u.name!r} = {v}: unknown name(s) "
                                    f"{', '.join(sorted(map(str, e.free_symbols - {_t})))}")
            sub[u] = e
        xs = list(model.states)
        self.states = tuple(str(x) for x in xs)
        f = sp.Matrix([as_expr(e, "model expression").xreplace(sub) for e in model.rhs])
        g = sp.Matrix([as_expr(e, "output").xreplace(sub) for e in oexprs])
        P = self.psyms
        fx = jacobian(f, xs)
        fp = jacobian(f, P)
        gx = jacobian(g, xs) if xs else sp.zeros(len(outs), 0)
        gp = jacobian(g, P)
        args = (_t, xs, P)
        self.n, self.np, self.ny = len(xs), len(P), len(outs)
        self._f = lambdify(args, list(f), "rhs")
        self._fx = lambdify(args, list(fx), "df/dx")
        self._fp = lambdify(args, list(fp), "df/dp")
        self._g = lambdify(args, list(g), "outputs")
        self._gx = lambdify(args, list(gx), "dg/dx")
        self._gp = lambdify(args, list(gp), "dg/dp")
        self.input_names = tuple(u.name for u in model.inputs)
        self._u = lambdify((_t, P), [u if u.name in pnames else sub[u] for u in model.inputs],
                           "inputs")
        self._args, self._sub = args, sub
        self.model = model
        self.name = name

    def pvector(self):
        """The nominal values of the varied parameters, in their order."""
        d = resolve_parameters(self.parameters, self.nominal, None, where=self._where)
        return np.array([d[k] for k in self.parameters])

    def solve(self, t, p, x0=None, *, t0=0.0, method="LSODA", rtol=1e-8, atol=None,
              max_steps=200_000, max_wall_time=120.0):
        """States (nt, n), outputs (nt, ny), sensitivities (nt, ny, np) at
        ``t`` and the driver's report (dict), integrating from ``x0`` at
        ``t0`` with the driver (:class:`SimulationError` on a budget
        reached or a solver failure)."""
        n, q = self.n, self.np
        t = np.asarray(t, float)
        x0 = np.zeros(n) if x0 is None else np.asarray(x0, float)
        if x0.shape != (n,):
            raise AnalysisError(f"x0 of {self.name!r}: expected {n} values "
                                f"({', '.join(self.states)}), got shape {x0.shape}")

        def rhs(tt, z):
            x = z[:n]
            S = z[n:].reshape(n, q)
            dS = self._fx(tt, x, p).reshape(n, n) @ S + self._fp(tt, x, p).reshape(n, q)
            return np.concatenate([self._f(tt, x, p), dS.ravel()])

        def jac(tt, z):
            fx = self._fx(tt, z[:n], p).reshape(n, n)
            m = n * (1 + q)
            J = np.zeros((m, m))
            J[:n, :n] = fx
            for k in range(q):  # dS[:, k]/dt = fx S[:, k] + ...
                idx = n + np.arange(n) * q + k
                J[np.ix_(idx, idx)] = fx
            return J

        z0 = np.concatenate([x0, np.zeros(n * q)])
        Z, info = integrate_ode(rhs, z0, t, t0=t0, jac=jac, method=method, rtol=rtol,
                             atol=1e-12 if atol is None else atol, max_steps=max_steps,
                             max_wall_time=max_wall_time)
        X = Z[:, :n]
        Y = np.empty((t.size, self.ny))
        SY = np.empty((t.size, self.ny, q))
        for i, tt in enumerate(t):
            x = X[i]
            Y[i] = self._g(tt, x, p)
            S = Z[i, n:].reshape(n, q)
            SY[i] = self._gx(tt, x, p).reshape(self.ny, n) @ S + \
                self._gp(tt, x, p).reshape(self.ny, q)
        return X, Y, SY, info

    def inputs(self, t, p):
        """The inputs (nt, nu) at ``t``: the given signals, the varied ones
        at ``p``."""
        if not self.input_names:
            return np.zeros((len(t), 0))
        return np.array([self._u(tt, p) for tt in t], dtype=float).reshape(len(t), -1)

    def branch(self, name, t, X, p):
        """Branch variable (or expression) ``name`` at the samples ``(t, X)``."""
        f = lambdify(self._args, [self.model.express(name).xreplace(self._sub)], name)
        return np.array([f(tt, x, p)[0] for tt, x in zip(t, X)])


def sensitivities(model, parameters, t, *, outputs=None, inputs=None, x0=None, params=None,
                  method="LSODA", rtol=1e-8, atol=None, max_steps=200_000,
                  max_wall_time=120.0, values=None, **kwargs):
    """Local sensitivities of outputs to parameters by the forward
    sensitivity equations, derived from the symbolic model.

    Parameters
    ----------
    model : StateModel
        Linear or nonlinear.
    parameters : list of str
        Parameter names (or names of constant inputs).
    t : array
        Output times (increasing; integration starts at 0).
    outputs : list of str, optional
        Output names (model outputs, states, or any expression
        :meth:`StateModel.express` accepts); default the model's outputs,
        or the states.
    inputs : dict, optional
        Input name to a number or an expression of ``t``; default the
        model's ``input_values``.
    x0 : array, optional
        Initial state (default zeros).
    params : dict, optional
        Parameter values overriding the model's.
    method : str
        A method of :func:`lineargraph.simulate` (default ``"LSODA"``,
        given the Jacobian of the augmented system).
    rtol, atol : float
        Tolerances (``atol`` default ``1e-12``).
    max_steps, max_wall_time
        The budgets of :func:`lineargraph.simulate`.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    SimulationResult
        ``kind="sensitivity"``: ``S[i, j, k] = d y_j / d p_k`` at ``t[i]``,
        ``r[output, parameter]`` or ``r["dy/dp"]`` one of them, ``parameters``
        and their ``values``, :meth:`~SimulationResult.scaled` and
        :meth:`~SimulationResult.relative`; the states, outputs and inputs
        along the trajectory and any branch variable (``branch()``).

    Raises
    ------
    ParameterError
        For a parameter the model lacks or a parameter without a value.
    AnalysisError
        For an input or output the model lacks, an input without a value,
        a bad time grid.
    SimulationError
        When ``max_steps`` or ``max_wall_time`` is reached (the message
        names the bound) or the solver fails.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a", value=1.0)
    >>> s.resistor("R", "a", "b", 1.0); s.capacitor("C", "b", value=1.0)
    >>> sens = sensitivities(s.state_model(), ["R"], [0.0, 1.0])
    >>> round(float(sens["V_C", "R"][1]), 5)  # d/dR (1 - exp(-t/R)) = -t/R^2 exp(-t/R)
    -0.36788
    """
    expect(model, StateModel, sensitivities, "model")
    params = params_alias("sensitivities", params, values)
    check_kwargs(sensitivities, kwargs)
    sysm = SensitivitySystem(model, parameters, outputs=outputs, inputs=inputs, values=params)
    p = sysm.pvector()
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) <= 0) or t[0] < 0:
        raise AnalysisError("t must be a 1-D, strictly increasing array of times >= 0")
    X, Y, S, info = sysm.solve(t, p, x0, method=method, rtol=rtol, atol=atol,
                               max_steps=max_steps, max_wall_time=max_wall_time)
    return SimulationResult(
        t, X, states=sysm.states, y=Y, outputs=sysm.outputs, u=lambda: sysm.inputs(t, p),
        inputs=sysm.input_names, name=sysm.name, kind="sensitivity", model=model,
        branch=lambda name: sysm.branch(name, t, X, p), method=method, status="finished",
        message=(f"reached t={t[-1]:.6g} s in {info['n_steps']} steps, {info['nfev']} rhs "
                 f"evaluations ({method})"),
        nfev=info["nfev"], njev=info["njev"], n_steps=info["n_steps"],
        wall_time=info["wall_time"], S=S, parameters=sysm.parameters,
        values=dict(zip(sysm.parameters, map(float, p))))
