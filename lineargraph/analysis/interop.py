"""Exports of linear models to other packages: python-control (the
``control`` extra) and scipy.signal.

Examples
--------
>>> import lineargraph as lg
>>> from lineargraph import analysis as an
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
>>> s.capacitor("C", "b", value=0.5)
>>> an.to_scipy(s.state_model()).A
array([[-1.]])
"""



from .._api import check_kwargs, params_alias, require_extra
from ..exceptions import AnalysisError
from .lti_analysis import selected

__all__ = ["to_control", "to_scipy"]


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
    sys = selected(model, params, inputs, outputs)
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

    sys = selected(model, params, inputs, outputs)
    return signal.StateSpace(sys.A, sys.B, sys.C, sys.D)
