"""Exports of models to other packages: python-control (the ``control``
extra: ``nlsys``, ``StateSpace``, the exact ``TransferFunction``),
scipy.signal and sympy.physics.control.

Every function takes a linear or nonlinear :class:`~lineargraph.StateModel`,
an :class:`~lineargraph.LTI`, or what has a ``state_model()`` (a
:class:`~lineargraph.System`, a controlled system).  A System with friction
elements exports as its plain state model, the friction force a constant
through source (an input, as the analysis functions take it); its stick and
slip modes are the MATLAB and FMU exports' (:mod:`lineargraph.export`).

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import analysis as an
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
>>> s.capacitor("C", "b", value=0.5)
>>> an.to_scipy(s.state_model()).A
array([[-1.]])
"""

import importlib

import numpy as np
import sympy as sp

from .._api import check_kwargs, checked_arguments, params_alias, require_extra
from ..exceptions import AnalysisError
from ..core.model import StateModel
from ..numeric.codegen import generate
from ..numeric.lti import (LTI, aslist, model_name, name_index, parameter_values,
                           symbolic_matrices)
from .lti_analysis import s as S_SYMBOL
from .lti_analysis import selected, transfer_matrix

__all__ = ["to_control", "to_scipy", "to_sympy"]

_CONTROL_KINDS = ("nlsys", "ss", "tf")


def _model(model, where):
    """A StateModel or an LTI from what the exports take."""
    if isinstance(model, (StateModel, LTI)):
        return model
    state_model = getattr(model, "state_model", None)
    if callable(state_model):
        return state_model()
    raise AnalysisError(f"{where}: expected a StateModel, an LTI, a System or a controlled "
                        f"system, got {type(model).__name__}")


def _linear(model):
    return isinstance(model, LTI) or model.is_linear


# ------------------------------------------------------------------ python-control
def to_control(model, *, params=None, kind=None, inputs=None, outputs=None, values=None,
               **kwargs):
    """Export to python-control (the ``control`` extra).

    Parameters
    ----------
    model : StateModel, LTI, System or controlled system
        A System with friction elements exports its plain state model (the
        friction force a constant input, as the analysis functions take
        it), not its stick-slip modes.
    params : dict, optional
        Parameter values overriding the model's.
    kind : {"ss", "tf", "nlsys"}, optional
        ``control.StateSpace``; ``control.TransferFunction`` with the exact
        transfer function of the symbolic model (the coefficients of its
        numerator and denominator evaluated; denominators monic); or
        ``control.NonlinearIOSystem`` with the generated ``(t, x, u,
        params)`` right-hand side (:mod:`lineargraph.numeric.codegen`) and
        the parameters as its ``params`` (by name; override them in
        python-control's simulation calls).  Default: ``"ss"`` for a linear
        model, ``"nlsys"`` for a nonlinear one.
    inputs, outputs : list, optional
        Sub-system (default all).  With ``"nlsys"``, ``outputs`` are output
        expressions (as in ``simulate``) and every input is kept.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    control.StateSpace, control.TransferFunction or control.NonlinearIOSystem
        Named after the model, with its state, input and output names.

    Raises
    ------
    AnalysisError
        An unknown ``kind``, ``"ss"``/``"tf"`` of a nonlinear model,
        ``inputs=`` with ``"nlsys"``, a transfer-function coefficient that
        is not a number (a parameter without a value).
    MissingExtraError
        python-control is not installed.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> sys = to_control(s.state_model())
    >>> sys.input_labels, sys.output_labels, sys.name
    (['Vs'], ['V_C'], 'RC')
    >>> g = to_control(s, kind="tf")
    >>> g.num_array[0, 0], g.den_array[0, 0], g.name
    (array([1.]), array([1., 1.]), 'RC')
    >>> nl = to_control(s, kind="nlsys")
    >>> nl.params, nl.dynamics(0.0, [0.0], [2.0])
    ({'C': 0.5, 'R': 2.0}, array([2.]))
    """
    params = params_alias("to_control", params, values)
    check_kwargs(to_control, kwargs)
    if kind is not None and kind not in _CONTROL_KINDS:
        raise AnalysisError(f"to_control: kind must be one of {', '.join(map(repr, _CONTROL_KINDS))}"
                            f", not {kind!r}")
    m = _model(model, "to_control")
    if kind is None:
        kind = "ss" if _linear(m) else "nlsys"
    control = require_extra("control", "to_control()")
    if kind == "nlsys":
        return _nlsys(control, m, params, inputs, outputs)
    sys = selected(m, params, inputs, outputs)
    name = _clean(sys.name)
    if kind == "ss":
        return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=list(sys.inputs),
                          outputs=list(sys.outputs), states=list(sys.states), name=name)
    num, den = _tf_coefficients(m, params, list(sys.inputs), list(sys.outputs))
    return control.tf(num, den, inputs=list(sys.inputs), outputs=list(sys.outputs), name=name)


def _tf_coefficients(model, params, inputs, outputs):
    """The numerator and denominator coefficient lists of every entry of the
    transfer matrix, computed exactly (rational arithmetic on the parameter
    values) and rounded once to floats."""
    if isinstance(model, LTI):
        G = transfer_matrix(model, inputs=inputs, outputs=outputs)
    else:  # every parameter has a value: the exact rational elimination, then floats
        parameter_values(model, params)
        G = transfer_matrix(model, params=params or {}, inputs=inputs, outputs=outputs,
                            exact=True)
    pv = {}
    num, den = [], []
    for i in range(G.rows):
        num.append([]), den.append([])
        for j in range(G.cols):
            n, d = sp.fraction(sp.cancel(sp.together(G[i, j]), S_SYMBOL))
            cn = sp.Poly(sp.expand(n), S_SYMBOL).all_coeffs()
            cd = sp.Poly(sp.expand(d), S_SYMBOL).all_coeffs()
            vals = []
            for c in (*cn, *cd):
                v = sp.sympify(c).xreplace(pv)
                if not v.is_number:
                    raise AnalysisError(f"to_control(kind='tf'): the transfer function "
                                        f"{inputs[j]} -> {outputs[i]} has the coefficient {v}, "
                                        "not a number: give its parameters with params=")
                vals.append(float(v))
            lead = vals[len(cn)]  # the denominator made monic
            num[-1].append([v / lead for v in vals[:len(cn)]])
            den[-1].append([v / lead for v in vals[len(cn):]])
    return num, den


def _nlsys(control, model, params, inputs, outputs):
    if inputs is not None:
        raise AnalysisError("to_control(kind='nlsys'): a nonlinear system keeps every input "
                            f"({', '.join(map(str, getattr(model, 'inputs', ())))}); inputs= "
                            "is for 'ss' and 'tf'")
    if isinstance(model, LTI):
        model = model.to_state_model()
    if outputs:
        model = model.with_outputs(list(outputs))
    gen = generate(model, params)
    p0 = gen.parameter_vector()
    defaults = dict(zip(gen.parameter_names, map(float, p0)))
    last = {}

    def pvec(prm):
        key = tuple(sorted((prm or {}).items()))
        if key not in last:
            last.clear()
            last[key] = gen.parameter_vector(dict(prm)) if prm else p0
        return last[key]

    def update(t, x, u, prm):
        return gen.rhs(t, x, u, pvec(prm))

    def output(t, x, u, prm):
        return gen.outputs(t, x, u, pvec(prm))

    has_outputs = bool(gen.output_names)
    return control.nlsys(update, output if has_outputs else None,
                         states=list(gen.state_names), inputs=list(gen.input_names),
                         outputs=list(gen.output_names or gen.state_names),
                         name=_clean(model.name), params=defaults)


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

    sys = selected(model, params, inputs, outputs)
    return signal.StateSpace(sys.A, sys.B, sys.C, sys.D)


# ------------------------------------------------------------------ sympy
@checked_arguments
def to_sympy(model, kind="ss", params=None, *, inputs=None, outputs=None):
    """The symbolic model as a ``sympy.physics.control`` object, for teaching.

    Parameters
    ----------
    model : StateModel (linear), LTI, System or controlled system
        A System with friction elements: its plain state model (see
        :func:`to_control`).
    kind : {"ss", "tf"}
        ``StateSpace(A, B, C, D)``, or the transfer function:
        ``TransferFunction`` for one input and one output,
        ``TransferFunctionMatrix`` otherwise (entries cancelled, in ``s``,
        :data:`lineargraph.analysis.s`).
    params : dict, optional
        Parameter values: the model's values with these overriding them are
        substituted (numbers); by default the parameters stay symbols.
    inputs, outputs : list, optional
        Sub-system (default all; the states when the model has no outputs).

    Returns
    -------
    sympy.physics.control.StateSpace, TransferFunction or TransferFunctionMatrix

    Raises
    ------
    AnalysisError
        An unknown ``kind``, a nonlinear model.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=0.5)
    >>> to_sympy(s, "tf")
    TransferFunction(1, C*R*s + 1, s)
    >>> to_sympy(s, "tf", params={"C": 0.25}).to_expr()
    2.0/(1.0*s + 2.0)
    >>> to_sympy(s).A
    Matrix([[-1/(C*R)]])
    """
    # sympy.physics.control loads matplotlib.pyplot (2 s): loaded when first asked for
    spc = importlib.import_module("sympy.physics.control")
    StateSpace, TransferFunction = spc.StateSpace, spc.TransferFunction
    if kind not in ("ss", "tf"):
        raise AnalysisError(f"to_sympy: kind must be 'ss' or 'tf', not {kind!r}")
    m = _model(model, "to_sympy")
    if kind == "tf":
        G = transfer_matrix(m, params=params, inputs=inputs, outputs=outputs)
        entries = [[TransferFunction(*sp.fraction(sp.cancel(G[i, j], S_SYMBOL)), S_SYMBOL)
                    for j in range(G.cols)] for i in range(G.rows)]
        return entries[0][0] if G.shape == (1, 1) else spc.TransferFunctionMatrix(entries)
    if isinstance(m, LTI):
        sys = selected(m, None, inputs, outputs)
        mats = [sp.Matrix(np.asarray(M, dtype=float).tolist()) if np.size(M) else
                sp.zeros(*np.shape(M)) for M in (sys.A, sys.B, sys.C, sys.D)]
        return StateSpace(*mats)
    A, B, C, D, outs = symbolic_matrices(m)
    if params is not None:
        pv = parameter_values(m, params)
        A, B, C, D = (M.xreplace(pv) for M in (A, B, C, D))
    ins = [str(u) for u in m.inputs]
    ii = _indices(ins, inputs, "input", m)
    oo = _indices(list(outs), outputs, "output", m)
    return StateSpace(A, B[:, ii], C[oo, :], D[oo, ii])


def _indices(names, chosen, what, model):
    if chosen is None:
        return list(range(len(names)))
    return [name_index(names, c, what, repr(model_name(model))) for c in aslist(chosen)]
