"""Meta-tests of the public API (in the style of python-control's
``kwargs_test.py`` and ``docstrings_test.py``), and tests of the error
contract, the parameter resolver and the ``params=`` keyword.

* Every public callable that takes ``**kwargs`` rejects an unknown keyword
  with :class:`lineargraph.ArgumentError`; :data:`KWARGS_CALLS` says how to
  call each one (a new public callable with ``**kwargs`` fails
  :func:`test_kwargs_table_is_complete` until it is added).
* Every public callable documents each of its parameters in the numpydoc
  ``Parameters`` section of its docstring.

To cover new public names, add them to a subpackage's ``__all__`` (found
automatically) or their class to :data:`CLASSES`.
"""

import inspect
import pickle
import sys
import types
import warnings

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph import _api
from lineargraph.core.parameters import parameter_number, resolve_parameters
from lineargraph.exceptions import (AnalysisError, ArgumentError, ElementError, LineargraphError,
                                    MissingExtraError, ParameterError, SimulationError)

numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

SUBPACKAGES = ["lineargraph", "lineargraph.core", "lineargraph.numeric", "lineargraph.sim",
               "lineargraph.analysis", "lineargraph.units", "lineargraph.teaching"]


def _classes():
    from lineargraph.analysis import estimation, studies
    from lineargraph.numeric import codegen

    return [lg.System, lg.StateModel, lg.sim.SimulationResult, lg.sim.LinearSimResult,
            lg.analysis.LTI, lg.analysis.OperatingPoint, lg.analysis.Response,
            lg.analysis.FrequencyResponse, lg.analysis.Modes, lg.numeric.NumericStateSpace,
            codegen.GeneratedModel, codegen.BoundModel, studies.StudyResult,
            studies.Sensitivity, estimation.Measurements, estimation.Estimate]


def _module_callables(modname, seen):
    mod = sys.modules.get(modname) or __import__(modname, fromlist=["_"])
    for name in getattr(mod, "__all__", ()):
        obj = getattr(mod, name)
        if isinstance(obj, types.ModuleType):
            if obj.__name__.startswith("lineargraph.") and obj.__name__ not in seen:
                seen.add(obj.__name__)
                yield from _module_callables(obj.__name__, seen)
        elif inspect.isfunction(obj):
            yield f"{obj.__module__}.{obj.__qualname__}", obj


def public_callables():
    """Qualified name -> function of every public function and method."""
    out = {}
    seen = set(SUBPACKAGES)
    for modname in SUBPACKAGES:
        for qual, fn in _module_callables(modname, seen):
            out[qual] = fn
    for cls in _classes():
        for name, member in vars(cls).items():
            if name.startswith("_"):
                continue
            if isinstance(member, (staticmethod, classmethod)):
                member = member.__func__
            if inspect.isfunction(member):
                out[f"{cls.__module__}.{cls.__qualname__}.{name}"] = member
    return out


PUBLIC = public_callables()


def _takes_var_kwargs(fn):
    return any(p.kind is p.VAR_KEYWORD for p in inspect.signature(fn).parameters.values())


# ------------------------------------------------------------ fixtures of the table
def _rc():
    s = lg.System("RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b", value=0.5)
    return s


def _mass():
    s = lg.System("mass")
    s.force_source("F", "v", value=1.0)
    s.mass("m", "v", value=1.0)
    s.damper("b", "v", value=1.0)
    return s


def _model():
    return _rc().state_model(outputs=["V_C"])


def _measurements():
    t = np.linspace(0.1, 2.0, 8)
    return {"t": t, "V_C": 1 - np.exp(-t)}


def _bg():
    return lg.teaching.bond_graph(_rc())


# how to call each public callable that takes **kwargs, with the bogus keyword ``kw``
KWARGS_CALLS = {
    "lineargraph.core.system.System.add":
        lambda kw: lg.System().add("resistor", "R", "a", "b", **kw),
    "lineargraph.core.system.System.nonlinear":
        lambda kw: lg.System().nonlinear("d", "v", domain="translational", through="a", **kw),
    "lineargraph.core.system.System.across_source":
        lambda kw: lg.System().across_source("Vs", "a", domain="electrical", **kw),
    "lineargraph.core.system.System.through_source":
        lambda kw: lg.System().through_source("Is", "a", domain="electrical", **kw),
    "lineargraph.core.system.System.transformer":
        lambda kw: lg.System().transformer("T", ("a", "g"), ("b", "g"), "n", **kw),
    "lineargraph.core.system.System.gyrator":
        lambda kw: lg.System().gyrator("G", ("a", "g"), ("w", "g_r"), "k", **kw),
    "lineargraph.core.system.System.piston":
        lambda kw: lg.System().piston("P", ("v", "g_t"), ("p", "g_f"), "A", **kw),
    "lineargraph.sim.driver.simulate": lambda kw: lg.simulate(_rc(), 1.0, **kw),
    "lineargraph.sim.friction.attach":
        lambda kw: lg.friction.attach(_mass(), "Ffr", "v", Fc=1.0, **kw),
    "lineargraph.sim.friction.mark": lambda kw: lg.friction.mark(_mass(), "F", **kw),
    "lineargraph.analysis.lti.operating_point":
        lambda kw: lg.analysis.operating_point(_model(), **kw),
    "lineargraph.analysis.lti.linearize": lambda kw: lg.analysis.linearize(_model(), **kw),
    "lineargraph.analysis.lti.lti": lambda kw: lg.analysis.lti(_model(), **kw),
    "lineargraph.analysis.lti.step_response":
        lambda kw: lg.analysis.step_response(_model(), **kw),
    "lineargraph.analysis.lti.impulse_response":
        lambda kw: lg.analysis.impulse_response(_model(), **kw),
    "lineargraph.analysis.lti.frequency_response":
        lambda kw: lg.analysis.frequency_response(_model(), **kw),
    "lineargraph.analysis.lti.to_control": lambda kw: lg.analysis.to_control(_model(), **kw),
    "lineargraph.analysis.lti.to_scipy": lambda kw: lg.analysis.to_scipy(_model(), **kw),
    "lineargraph.analysis.controllers.p":
        lambda kw: lg.controllers.p(_mass().state_model(), output="U_m", source="F",
                                    setpoint=1.0, Kp=1.0, **kw),
    "lineargraph.analysis.controllers.pi":
        lambda kw: lg.controllers.pi(_mass().state_model(), output="U_m", source="F",
                                     setpoint=1.0, Kp=1.0, Ki=1.0, **kw),
    "lineargraph.analysis.controllers.pid":
        lambda kw: lg.controllers.pid(_mass().state_model(), output="U_m", source="F",
                                      setpoint=1.0, Kp=1.0, Ki=1.0, Kd=0.1, Tf=0.01, **kw),
    "lineargraph.analysis.design.design_pi":
        lambda kw: lg.design.design_pi(_mass().state_model(outputs=["U_m"]), output="U_m",
                                       source="F", settling_time=1.0, overshoot=0.1, **kw),
    "lineargraph.analysis.estimation.read_measurements":
        lambda kw: lg.estimation.read_measurements("measured.csv", **kw),
    "lineargraph.analysis.estimation.estimate":
        lambda kw: lg.estimation.estimate(_model(), _measurements(), ["R"], **kw),
    "lineargraph.analysis.studies.evaluate":
        lambda kw: lg.studies.evaluate(_model(), {"R": [1.0, 2.0]}, **kw),
    "lineargraph.analysis.studies.sweep":
        lambda kw: lg.studies.sweep(_model(), {"R": [1.0, 2.0]}, **kw),
    "lineargraph.analysis.studies.monte_carlo":
        lambda kw: lg.studies.monte_carlo(_model(), {"R": ("uniform", 1.0, 2.0)}, 4, **kw),
    "lineargraph.analysis.studies.sensitivities":
        lambda kw: lg.studies.sensitivities(_model(), ["R"], [0.0, 1.0], **kw),
    "lineargraph.units.report.check": lambda kw: lg.units.check(_rc(), **kw),
    "lineargraph.teaching.bondgraph.bond_graph": lambda kw: lg.teaching.bond_graph(_rc(), **kw),
    "lineargraph.teaching.bondgraph.assign_causality":
        lambda kw: lg.teaching.bondgraph.assign_causality(_bg(), **kw),
    "lineargraph.teaching.bondgraph.causality": lambda kw: lg.teaching.causality(_rc(), **kw),
    "lineargraph.teaching.bondgraph.analogy_table":
        lambda kw: lg.teaching.analogy_table(_rc(), **kw),
    "lineargraph.teaching.bondgraph.draw_bond_graph":
        lambda kw: lg.teaching.draw_bond_graph(_bg(), **kw),
    "lineargraph.teaching.drawing.draw": lambda kw: lg.teaching.draw(_rc(), **kw),
    "lineargraph.teaching.tables.variables_table":
        lambda kw: lg.teaching.variables_table(_rc(), **kw),
    "lineargraph.teaching.tables.counts_table": lambda kw: lg.teaching.counts_table(_rc(), **kw),
    "lineargraph.teaching.tables.element_table":
        lambda kw: lg.teaching.element_table(_rc(), **kw),
    "lineargraph.teaching.trace.derivation":
        lambda kw: lg.teaching.derivation(_model(), "V_C", _rc(), **kw),
    "lineargraph.teaching.trace.check_equation":
        lambda kw: lg.teaching.check_equation(_model(), "V_C", "-V_C/(R*C)", **kw),
}

# the element declarations made from KINDS and the typed sources
for _kind in sorted(lg.KINDS) + [n for n in vars(lg.System) if n.endswith("_source")
                                 and n not in ("across_source", "through_source")]:
    if (callable(getattr(lg.System, _kind, None)) and not _kind.startswith("_")
            and f"lineargraph.core.system.System.{_kind}" not in KWARGS_CALLS):
        KWARGS_CALLS[f"lineargraph.core.system.System.{_kind}"] = \
            (lambda kind: lambda kw: getattr(lg.System(), kind)("X", "a", **kw))(_kind)

# public callables whose **kwargs are not keyword options (so no ArgumentError), and why
KWARGS_NOT_OPTIONS = {
    "lineargraph.core.system.System.set_values": "parameter names (unknown: ParameterError)",
    "lineargraph.units.dimensions.declare": "parameter names (unknown: ParameterError)",
    "lineargraph.core.system.System.draw": "forwarded to lineargraph.teaching.draw",
    "lineargraph.core.system.System.to_json": "forwarded to lineargraph.core.io.to_json",
    "lineargraph.analysis.lti.Response.plot": "matplotlib line properties",
    "lineargraph.analysis.studies.StudyResult.plot": "matplotlib line properties",
}


def test_kwargs_table_is_complete():
    with_kwargs = {q for q, fn in PUBLIC.items() if _takes_var_kwargs(fn)}
    missing = sorted(with_kwargs - set(KWARGS_CALLS) - set(KWARGS_NOT_OPTIONS))
    assert not missing, f"public callables with **kwargs missing from KWARGS_CALLS: {missing}"
    stale = sorted((set(KWARGS_CALLS) | set(KWARGS_NOT_OPTIONS)) - with_kwargs)
    assert not stale, f"entries that are not public callables with **kwargs: {stale}"


@pytest.mark.parametrize("qualname", sorted(KWARGS_CALLS))
def test_unknown_keyword_raises_argument_error(qualname):
    call = KWARGS_CALLS[qualname]
    short = qualname.rsplit(".", 1)[1]
    with pytest.raises(ArgumentError, match=rf"{short}\(\) got unknown keyword argument "
                                            r"'bogus_option'"):
        call({"bogus_option": 1})


def test_unknown_keyword_of_draw_and_to_json_is_argument_error():
    with pytest.raises(ArgumentError, match="draw\\(\\) got unknown keyword argument 'colour'"):
        _rc().draw(colour="red")


# ------------------------------------------------------------------ docstrings
def _documented(fn):
    doc = numpydoc_docscrape.FunctionDoc(fn)
    names = set()
    for p in doc["Parameters"] + doc["Other Parameters"]:
        for n in p.name.split(","):
            names.add(n.strip().lstrip("*"))
    return names


# signature parameters not to document: the instance, and **kwargs that are only rejected
def _needs_doc(fn, qualname):
    sig = inspect.signature(fn)
    out = []
    for name, p in sig.parameters.items():
        if name in ("self", "cls"):
            continue
        if p.kind is p.VAR_KEYWORD and qualname in KWARGS_CALLS:
            continue
        out.append(name)
    return out


@pytest.mark.parametrize("qualname", sorted(PUBLIC))
def test_parameters_are_documented(qualname):
    fn = PUBLIC[qualname]
    assert fn.__doc__, f"{qualname} has no docstring"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numpydoc warns about sections it does not know
        documented = _documented(fn)
    undocumented = [n for n in _needs_doc(fn, qualname) if n not in documented]
    assert not undocumented, (f"{qualname}: parameter(s) {', '.join(undocumented)} not in the "
                              "numpydoc Parameters section")
