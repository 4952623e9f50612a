"""Live parameters: sliders that re-simulate a model and redraw its response.

:func:`live` returns a Jupyter widget (ipywidgets, the optional extra
``lineargraph[live]``) with a slider for each parameter and each constant
input of a model; moving one re-simulates (:func:`lineargraph.simulate`)
and redraws the response, one axis per signal, and shows the state
equations with the numbers in.  The computation is :class:`Live`, a plain
object without widgets: ``Live(system, t_end).set(K=500.0)`` returns the
new :class:`LiveState` (the simulation result and the equations), which is
what the widget shows.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 1000.0); s.capacitor("C", "b", value=1e-3)
>>> lv = Live(s, 5.0)
>>> lv.names, lv.units["C"]
(('C', 'R', 'Vs'), 'F')
>>> st = lv.set(R=500.0)
>>> round(float(st.result["V_C"][-1]), 4)   # 1 - exp(-5/0.5)
1.0
>>> print(st.equations_text())
dV_C/dt = -2.0*V_C + 2.0*Vs    (Vs = 1)
"""

import io
import math
from dataclasses import dataclass

import sympy as sp

from .._api import checked_arguments, require_extra, suggest
from ..core.classification import derivative_symbol
from ..core.io import load_model
from ..core.model import StateModel
from ..core.printing import latex
from ..core.system import System
from ..exceptions import ArgumentError, LineargraphError, ParameterError
from ..sim.friction import elements as friction_elements
from ..sim.driver import simulate
from .tables import element_table

__all__ = ["Live", "LiveState", "live"]

#: Significant digits of the numbers in the equations shown.
DIGITS = 4


@dataclass(frozen=True)
class LiveState:
    """One re-simulation of :class:`Live`.

    Attributes
    ----------
    values : dict
        Every slider's value (parameters and constant inputs).
    result : SimulationResult
        ``lg.simulate`` with those values.
    equations : tuple of sympy.Eq
        The state equations with the parameter values in (``DIGITS``
        significant digits), the inputs kept as symbols.
    inputs : dict
        The constant inputs' values.
    """

    values: dict
    result: object
    equations: tuple
    inputs: dict

    def equations_text(self):
        """One line per state equation, the constant inputs' values after it."""
        tail = ", ".join(f"{k} = {_num(v)}" for k, v in self.inputs.items())
        return "\n".join(f"{eq.lhs} = {sp.sstr(eq.rhs)}" + (f"    ({tail})" if tail else "")
                         if i == 0 else f"{eq.lhs} = {sp.sstr(eq.rhs)}"
                         for i, eq in enumerate(self.equations))

    def equations_latex(self):
        """The state equations as a LaTeX ``aligned`` block."""
        rows = [latex(eq.lhs) + " &= " + latex(eq.rhs) for eq in self.equations]
        return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"


def _num(v):
    return f"{v:.{DIGITS}g}"


def _units(system):
    """Parameter or input name -> its SI unit, from the element table."""
    out = {}
    if not isinstance(system, System):
        return out
    for row in element_table(system).rows:
        name, par, unit = row[0], row[5], row[7]
        if unit and par.isidentifier():
            out[par] = unit
        if name in friction_elements(system):
            for p in friction_elements(system)[name].parameter_values():
                if p.endswith("_static"):
                    out[p] = unit
    return out


class Live:
    """The computation of :func:`live`: re-simulate with new values.

    Parameters
    ----------
    system : lineargraph.System, StateModel or str
        The model (a System, its StateModel, a model file or a built-in
        model's name).
    t_end : float
        End time of each simulation, s.
    params : sequence of str or dict, optional
        The parameters and constant inputs that get a slider (default:
        every parameter with a value, every constant input and the friction
        elements' static limits), or a dict of them to their starting values.
    outputs : sequence of str, optional
        Signals to simulate and plot (branch variables, states or
        expressions); default the states.
    ranges : dict, optional
        Name to ``(low, high)``; default a decade either side of the value
        (log-scaled), ``(-1, 1)`` for a value 0.

    Raises
    ------
    ParameterError
        For a name that is not a parameter or constant input of the model.
    ArgumentError
        For a range that does not hold its value, or ``t_end <= 0``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v", value=1.0); s.mass("m", "v", value=2.0)
    >>> s.damper("b", "v", value=0.5)
    >>> lv = Live(s, 1.0, params=["b"])
    >>> lv.names, lv.ranges["b"]
    (('b',), (0.05, 5.0))
    """

    @checked_arguments
    def __init__(self, system, t_end, *, params=None, outputs=None, ranges=None):
        if isinstance(system, str) or hasattr(system, "__fspath__"):
            system = load_model(system)
        if not isinstance(system, (System, StateModel)):
            raise ArgumentError(f"live(): expected a System, StateModel, model file or model "
                                f"name, got {type(system).__name__}")
        if not isinstance(t_end, (int, float)) or not math.isfinite(t_end) or t_end <= 0:
            raise ArgumentError(f"live(): t_end must be a positive number of seconds, got "
                                f"{t_end!r}")
        self.system, self.t_end = system, float(t_end)
        self.model = system.state_model() if isinstance(system, System) else system
        self.outputs = None if outputs is None else list(outputs)
        known = self._known()
        if params is None:
            start = dict(known)
        else:
            given = dict(params) if isinstance(params, dict) else {p: None for p in params}
            for p in given:
                if p not in known:
                    raise ParameterError(f"live(): {p!r} is not a parameter or constant input "
                                         f"of {self.model.name!r} with a value"
                                         f"{suggest(p, known)}; they are: " + ", ".join(known))
            start = {p: float(v) if v is not None else known[p] for p, v in given.items()}
        self.names = tuple(start)
        self.units = _units(system)
        self.ranges = {}
        for p, v in start.items():
            lo, hi = (ranges or {}).get(p, _default_range(v))
            if not lo <= v <= hi:
                raise ArgumentError(f"live(): the range ({lo}, {hi}) of {p!r} does not hold "
                                    f"its value {v}")
            self.ranges[p] = (float(lo), float(hi))
        for p in ranges or {}:
            if p not in start:
                raise ArgumentError(f"live(): ranges names {p!r}, which has no slider; the "
                                    "sliders: " + ", ".join(self.names))
        self.values = dict(start)
        self.state = None

    def _known(self):
        """Every name a slider may set, to its current value."""
        m = self.model
        out = {p.name: float(m.values[p.name]) for p in m.parameters if p.name in m.values}
        out.update({k: float(v) for k, v in m.input_values.items() if isinstance(v, float)})
        if isinstance(self.system, System):
            for spec in friction_elements(self.system).values():
                out[f"{spec.name}_static"] = float(spec.static)
        return dict(sorted(out.items(), key=lambda kv: kv[0].lower()))

    def set(self, **values):
        """Set slider values, re-simulate and return the new :class:`LiveState`.

        Parameters
        ----------
        **values
            Slider name to its new value (the others keep theirs).

        Returns
        -------
        LiveState

        Raises
        ------
        ParameterError
            For a name without a slider, or a value the model refuses
            (:func:`lineargraph.simulate` checks it).
        """
        for k in values:
            if k not in self.values:
                raise ParameterError(f"live: {k!r} has no slider; the sliders: "
                                     + ", ".join(self.names))
        new = dict(self.values, **{k: float(v) for k, v in values.items()})
        result = simulate(self.system, self.t_end, params=new, outputs=self.outputs)
        given = self.model.input_values
        inputs = {str(u): new.get(str(u), given.get(str(u))) for u in self.model.inputs
                  if str(u) in new or isinstance(given.get(str(u)), float)}
        subs = {p: sp.Float(new.get(p.name, self.model.values.get(p.name)), DIGITS)
                for p in self.model.parameters
                if p.name in new or p.name in self.model.values}
        eqs = tuple(sp.Eq(derivative_symbol(x), sp.N(sp.expand(f.xreplace(subs)), DIGITS),
                          evaluate=False)
                    for x, f in zip(self.model.states, self.model.rhs))
        self.values = new
        self.state = LiveState(dict(new), result, eqs, inputs)
        return self.state

    def figure(self, state=None):
        """The response of ``state`` (default the last), one axis per signal."""
        from matplotlib.figure import Figure

        st = state or self.state or self.set()
        names = self.outputs or [str(x) for x in self.model.states]
        fig = Figure(figsize=(7, 1.6 + 1.5 * len(names)), layout="constrained")
        axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
        st.result.plot(names, ax=list(axes))
        for ax in axes[:-1]:
            ax.set_xlabel("")
        fig.suptitle(self.model.name)
        return fig


def _default_range(v):
    if v > 0:
        return (v / 10, v * 10)
    if v < 0:
        return (v * 10, v / 10)
    return (-1.0, 1.0)


def _png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    return buf.getvalue()


@checked_arguments
def live(system, t_end, *, params=None, outputs=None, ranges=None):
    """Sliders for a model's parameters and constant inputs, re-simulating live.

    Each slider is log-scaled around its value when the value's range is
    positive (linear otherwise), labelled with the name and its SI unit;
    moving one re-simulates the model with :func:`lineargraph.simulate`
    (friction elements stick and slip as in any simulation), redraws the
    response (one axis per signal, each with its unit) and shows the state
    equations with the numbers in.  A value the model refuses is shown as
    the error's message in place of the plot.

    Parameters
    ----------
    system : lineargraph.System, StateModel or str
        The model (a System, a model file or a built-in model's name).
    t_end : float
        End time of each simulation, s.
    params : sequence of str or dict, optional
        The names that get a slider (default all; see :class:`Live`), or a
        dict of them to their starting values.
    outputs : sequence of str, optional
        Signals to plot; default the states.
    ranges : dict, optional
        Name to ``(low, high)`` of its slider.

    Returns
    -------
    ipywidgets.VBox
        With ``.sliders`` (name to slider), ``.live`` (the :class:`Live`
        behind it: ``.live.state`` is the last :class:`LiveState`),
        ``.plot`` (an Image widget) and ``.equations`` (an HTMLMath widget).

    Raises
    ------
    MissingExtraError
        Without ipywidgets (``pip install 'lineargraph[live]'``).

    Examples
    --------
    >>> import lineargraph as lg
    >>> w = live("eversion_robot", 0.05, params=["Fc", "Fc_static", "K", "Ps"])  # doctest: +SKIP
    >>> w.sliders["K"].value = 500.0   # re-simulates; w.live.state.result is the new run  # doctest: +SKIP
    """
    widgets = require_extra("ipywidgets", "live()")
    lv = Live(system, t_end, params=params, outputs=outputs, ranges=ranges)
    sliders = {}
    for p in lv.names:
        lo, hi = lv.ranges[p]
        unit = lv.units.get(p)
        label = f"{p} [{unit}]" if unit else p
        common = dict(value=lv.values[p], description=label, continuous_update=False,
                      style={"description_width": "10em"},
                      layout=widgets.Layout(width="32em"))
        if lo > 0:
            sliders[p] = widgets.FloatLogSlider(base=10, min=math.log10(lo), max=math.log10(hi),
                                                step=0.01, readout_format=".4g", **common)
        else:
            sliders[p] = widgets.FloatSlider(min=lo, max=hi, step=(hi - lo) / 200,
                                             readout_format=".4g", **common)
    plot = widgets.Image(format="png")
    equations = widgets.HTMLMath()
    message = widgets.HTML()

    def redraw(change=None):
        try:
            st = lv.set(**{p: s.value for p, s in sliders.items()})
        except LineargraphError as exc:
            message.value = f"<b>error</b>: {_escape(str(exc))}"
            return
        message.value = ""
        plot.value = _png(lv.figure(st))
        tail = ", ".join(f"{k} = {_num(v)}" for k, v in st.inputs.items())
        equations.value = ("$$" + st.equations_latex() + "$$"
                           + (f"<p>inputs: {_escape(tail)}</p>" if tail else "") + note)

    fr = friction_elements(lv.system) if isinstance(lv.system, System) else {}
    note = ("" if not fr else
            f"<p>{_escape(', '.join(fr))}: friction, sticking and slipping in the simulation; "
            "the equations are those of sliding, the friction force an input.</p>")

    for s in sliders.values():
        s.observe(redraw, names="value")
    box = widgets.VBox([widgets.VBox(list(sliders.values())), message, plot, equations])
    box.sliders, box.live, box.plot, box.equations, box.message = (sliders, lv, plot,
                                                                   equations, message)
    redraw()
    return box


def _escape(text):
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
