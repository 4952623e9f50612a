"""Meta-tests of the public API (in the style of python-control's
``kwargs_test.py`` and ``docstrings_test.py``), and tests of the error
contract, the parameter resolver and the ``params=`` keyword.

* Every public callable that takes ``**kwargs`` rejects an unknown keyword
  with :class:`lineargraph.ArgumentError`; :data:`KWARGS_CALLS` says how to
  call each one (a new public callable with ``**kwargs`` fails
  :func:`test_kwargs_table_is_complete` until it is added).
* Every other public callable is decorated with
  :func:`lineargraph._api.checked_arguments`, so that a call that does not
  fit its signature is an :class:`lineargraph.ArgumentError` too (or is in
  :data:`NOT_CHECKED`, with the reason).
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
import systems
from lineargraph import _api
from lineargraph.core.parameters import parameter_number, resolve_parameters
from lineargraph.exceptions import (ArgumentError, ElementError, LineargraphError,
                                    MissingExtraError, ParameterError, SimulationError)

numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

SUBPACKAGES = ["lineargraph", "lineargraph.core", "lineargraph.numeric", "lineargraph.sim",
               "lineargraph.analysis", "lineargraph.units", "lineargraph.teaching"]


def _classes():
    from lineargraph.analysis import estimation, studies
    from lineargraph.numeric import codegen

    return [lg.System, lg.StateModel, lg.sim.SimulationResult, lg.numeric.LTI,
            lg.analysis.OperatingPoint, lg.analysis.FrequencyResponse, lg.analysis.Modes,
            codegen.GeneratedModel, codegen.BoundModel, studies.StudyResult,
            estimation.Measurements, estimation.Estimate]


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
    return systems.rc(Vs=1.0, R=2.0, C=0.5)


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
    "lineargraph.core.system.System.nonlinear_storage":
        lambda kw: lg.System().nonlinear_storage("k", "v", type="T", domain="translational",
                                                 law="x", **kw),
    "lineargraph.core.system.System.nonlinear_spring":
        lambda kw: lg.System().nonlinear_spring("k", "v", force="x", **kw),
    "lineargraph.core.system.System.nonlinear_torsional_spring":
        lambda kw: lg.System().nonlinear_torsional_spring("k", "w", torque="theta", **kw),
    "lineargraph.core.system.System.nonlinear_inductor":
        lambda kw: lg.System().nonlinear_inductor("L", "a", current="lambda_L", **kw),
    "lineargraph.core.system.System.nonlinear_capacitor":
        lambda kw: lg.System().nonlinear_capacitor("C", "a", voltage="q", **kw),
    "lineargraph.core.system.System.nonlinear_tank":
        lambda kw: lg.System().nonlinear_tank("tank", "p", pressure="V", **kw),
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
    "lineargraph.core.system.System.set_friction":
        lambda kw: _mass().set_friction("F", Fs=2.0, **kw),
    "lineargraph.sim.driver.simulate": lambda kw: lg.simulate(_rc(), 1.0, **kw),
    "lineargraph.sim.friction.attach":
        lambda kw: lg.friction.attach(_mass(), "Ffr", "v", Fc=1.0, **kw),
    "lineargraph.sim.friction.mark": lambda kw: lg.friction.mark(_mass(), "F", **kw),
    "lineargraph.analysis.linearization.operating_point":
        lambda kw: lg.analysis.operating_point(_model(), **kw),
    "lineargraph.analysis.linearization.linearize": lambda kw: lg.analysis.linearize(_model(), **kw),
    "lineargraph.analysis.lti_analysis.lti": lambda kw: lg.analysis.lti(_model(), **kw),
    "lineargraph.analysis.lti_analysis.step_response":
        lambda kw: lg.analysis.step_response(_model(), **kw),
    "lineargraph.analysis.lti_analysis.impulse_response":
        lambda kw: lg.analysis.impulse_response(_model(), **kw),
    "lineargraph.analysis.lti_analysis.frequency_response":
        lambda kw: lg.analysis.frequency_response(_model(), **kw),
    "lineargraph.analysis.interop.to_control": lambda kw: lg.analysis.to_control(_model(), **kw),
    "lineargraph.analysis.interop.to_scipy": lambda kw: lg.analysis.to_scipy(_model(), **kw),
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
    "lineargraph.sim.sensitivity.sensitivities":  # also lg.studies.sensitivities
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
    "lineargraph.sim.result.SimulationResult.plot": "matplotlib line properties",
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
                                            r"'bogus_option'") as e:
        call({"bogus_option": 1})
    assert type(e.value) is ArgumentError  # the contract's type, not also a stage error


def test_unknown_keyword_of_draw_and_to_json_is_argument_error():
    with pytest.raises(ArgumentError, match="draw\\(\\) got unknown keyword argument 'colour'"):
        _rc().draw(colour="red")


# ---------------------------------------- public callables without **kwargs
# public callables without **kwargs left undecorated (no ArgumentError), and why
NOT_CHECKED = {
    "lineargraph.numeric.codegen.GeneratedModel.rhs": "per-step right-hand side: no extra frame",
    "lineargraph.numeric.codegen.GeneratedModel.jac": "per-step Jacobian: no extra frame",
    "lineargraph.numeric.codegen.GeneratedModel.outputs": "per-sample outputs: no extra frame",
    "lineargraph.numeric.codegen.BoundModel.rhs": "called by solve_ivp at every step",
    "lineargraph.numeric.codegen.BoundModel.jac": "called by solve_ivp at every Jacobian update",
    "lineargraph.numeric.codegen.BoundModel.u": "called at every output sample",
    "lineargraph.numeric.codegen.BoundModel.function": "called in event functions at every step",
}

BOGUS = "lineargraph_no_such_keyword"


def _checked(fn):
    return getattr(fn, "__checked_arguments__", False)


CHECKED = sorted(q for q, fn in PUBLIC.items() if _checked(fn))


def test_every_public_callable_checks_its_arguments():
    unchecked = sorted(q for q, fn in PUBLIC.items()
                       if not _takes_var_kwargs(fn) and not _checked(fn) and q not in NOT_CHECKED)
    assert not unchecked, ("public callables neither decorated with checked_arguments nor taking "
                           f"**kwargs nor in NOT_CHECKED: {unchecked}")
    stale = sorted(q for q in NOT_CHECKED if q not in PUBLIC or _checked(PUBLIC[q]))
    assert not stale, f"NOT_CHECKED entries that are not undecorated public callables: {stale}"
    both = sorted(q for q in CHECKED if _takes_var_kwargs(PUBLIC[q]))
    assert not both, f"decorated callables with **kwargs (use check_kwargs): {both}"
    assert len(CHECKED) > 100


@pytest.mark.parametrize("qualname", CHECKED)
def test_a_bogus_keyword_raises_argument_error(qualname):
    fn = PUBLIC[qualname]
    short = qualname.rsplit(".", 1)[1]
    with pytest.raises(ArgumentError, match=rf"^{short}\(\) got unknown keyword argument "
                                            rf"'{BOGUS}'") as e:
        fn(**{BOGUS: 1})
    assert type(e.value) is ArgumentError
    assert e.value.__cause__ is None and e.value.__suppress_context__


def test_methods_and_classmethods_raise_argument_error():
    s = _rc()
    with pytest.raises(ArgumentError, match=r"^branch\(\) got unknown keyword argument 'ky'; "
                                            r"did you mean 'key'\?$"):
        s.branch(ky="R")
    with pytest.raises(ArgumentError,
                       match=r"^from_dict\(\) got unknown keyword argument 'strict'"):
        lg.System.from_dict(s.to_dict(), strict=True)
    with pytest.raises(ArgumentError, match=r"^from_model\(\) got unknown keyword argument"):
        lg.numeric.LTI.from_model(_model(), param={"R": 1.0})
    r = lg.simulate(s, 1.0)
    with pytest.raises(ArgumentError, match=r"^branch\(\) missing a required argument: 'name'$"):
        r.branch()


def test_missing_and_surplus_arguments_raise_argument_error():
    with pytest.raises(ArgumentError, match=r"^modes\(\) missing a required argument: 'model'$"):
        lg.analysis.modes()
    with pytest.raises(ArgumentError, match=r"^natural_frequencies\(\) too many positional "
                                            r"arguments$"):
        lg.numeric.metrics.natural_frequencies([-1.0 + 2.0j], 2)
    with pytest.raises(ArgumentError, match=r"^modes\(\) got unknown keyword argument 'param'; "
                                            r"did you mean 'params'\?$"):
        lg.analysis.modes(_model(), param={"R": 4.0})
    with pytest.raises(ArgumentError, match=r"^normal_tree\(\) got unknown keyword arguments "
                                            r"'a', 'b'"):
        lg.core.tree.normal_tree(_rc(), b=1, a=2)
    with pytest.raises(ArgumentError, match=r"^eigenvalues\(\) got multiple values for argument"):
        lg.numeric.metrics.eigenvalues(np.eye(2)[None], A=np.eye(2)[None])
    # and a good call gives what the undecorated function gives
    assert lg.analysis.modes(_model(), params={"R": 4.0}).time_constants[0] == pytest.approx(2.0)


def test_a_type_error_from_inside_is_not_an_argument_error():
    s = _rc()

    def u(t):
        raise TypeError("my own bug")

    with pytest.raises(TypeError, match="^my own bug$") as e:
        lg.sim.simulate_linear(s.state_model(), [0.0, 1.0], u=u)
    assert type(e.value) is TypeError
    # an ArgumentError raised inside keeps its own message
    with pytest.raises(ArgumentError,
                       match="^model 'RC': params must be a dict of name to value, got list$"):
        lg.analysis.modes(_model(), params=[("R", 1.0)])

    @_api.checked_arguments
    def deep(x):
        return sum([x, "a"])

    with pytest.raises(TypeError, match="unsupported operand") as e:
        deep(1)
    assert type(e.value) is TypeError


def test_decorated_functions_keep_signature_docstring_and_doctests():
    import doctest

    from lineargraph.core.system import System
    from lineargraph.numeric import metrics

    fn = metrics.natural_frequencies
    assert _checked(fn) and not _checked(fn.__wrapped__)
    assert inspect.signature(fn) == inspect.signature(fn.__wrapped__)
    assert str(inspect.signature(lg.analysis.modes)) == "(model, params=None, *, values=None)"
    assert str(inspect.signature(System.branch)) == "(self, key: 'str') -> 'tuple[Node, Node, dict[str, Any]]'"
    assert inspect.signature(System.branch) == inspect.signature(System.branch.__wrapped__)
    assert str(inspect.signature(System.from_dict)) == "(data: 'Mapping[str, Any]') -> 'System'"
    assert (fn.__name__, fn.__module__, fn.__doc__) == \
        ("natural_frequencies", "lineargraph.numeric.metrics", fn.__wrapped__.__doc__)
    found = {t.name for t in doctest.DocTestFinder().find(metrics) if t.examples}
    assert "lineargraph.numeric.metrics.natural_frequencies" in found
    assert pickle.loads(pickle.dumps(fn)) is fn  # dask ships it by reference
    # the per-step functions stay plain methods
    from lineargraph.numeric.codegen import BoundModel, GeneratedModel
    assert not hasattr(GeneratedModel.rhs, "__wrapped__")
    assert not hasattr(BoundModel.rhs, "__wrapped__")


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


# ------------------------------------------------- params= across the package
# public callables whose ``values`` is not a parameter override, and why
VALUES_NOT_OVERRIDES = {
    "lineargraph.core.system.System.set_values": "sets the system's own stored values",
    "lineargraph.core.system.System.nonlinear": "the element declaration's values",
    "lineargraph.core.system.System.include": "the included copy's stored values",
    **{f"lineargraph.core.system.System.{m}": "the element declaration's values"
       for m in ("nonlinear_storage", "nonlinear_spring", "nonlinear_torsional_spring",
                 "nonlinear_inductor", "nonlinear_capacitor", "nonlinear_tank")},
    "lineargraph.core.generators.rlc_ladder": "how to choose the stored values",
    "lineargraph.core.generators.msd_chain": "how to choose the stored values",
    "lineargraph.analysis.design.with_values": "the copy's stored values",
    "lineargraph.analysis.linearization.OperatingPoint.evalf": "a substitution of parameters and inputs",
}


def test_every_values_keyword_has_params():
    offenders = sorted(q for q, fn in PUBLIC.items()
                       if "values" in inspect.signature(fn).parameters
                       and "params" not in inspect.signature(fn).parameters
                       and q not in VALUES_NOT_OVERRIDES)
    assert not offenders, f"take values= but not params=: {offenders}"


# the renamed callables, called with the RC model (R = 2, C = 0.5) and R -> 4
RENAMED = {
    "eigenvalues": lambda m, kw: lg.analysis.eigenvalues(m, **kw)[0].real,
    "modes": lambda m, kw: lg.analysis.modes(m, **kw).time_constants[0],
    "lti": lambda m, kw: lg.analysis.lti(m, **kw).A[0, 0],
    "parameter_values": lambda m, kw: lg.analysis.parameter_values(m, **kw)[sp.Symbol("R")],
    "steady_state_gain": lambda m, kw: lg.analysis.steady_state_gain(m, **kw)[0, 0],
    "transfer_function":
        lambda m, kw: lg.analysis.transfer_function(m, "Vs", "V_C", **kw).subs(lg.analysis.s, 0),
    "step_response": lambda m, kw: lg.analysis.step_response(m, "Vs", t=[0.0, 2.0], **kw).y[1, 0],
    "numeric_values": lambda m, kw: m.numeric_values(**kw)["R"],
    "numeric_state_space": lambda m, kw: lg.numeric_state_space(_rc(), **kw).A[0, 0],
    "evaluate":
        lambda m, kw: lg.studies.evaluate(m, {"C": [0.5]}, ["spectral_abscissa"],
                                          **kw)["spectral_abscissa"][0],
}
# R = 4, C = 0.5: time constant R*C = 2, eigenvalue -1/(R*C), DC gain 1
EXPECTED = {"eigenvalues": -0.5, "modes": 2.0, "lti": -0.5, "parameter_values": 4.0,
            "steady_state_gain": 1.0, "transfer_function": 1.0,
            "step_response": 1 - np.exp(-1.0), "numeric_values": 4.0,
            "numeric_state_space": -0.5, "evaluate": -0.5}


@pytest.mark.parametrize("name", sorted(RENAMED))
def test_params_and_deprecated_values_give_the_same_result(name):
    m = _model()
    got = RENAMED[name](m, {"params": {"R": 4.0}})
    assert float(got) == pytest.approx(EXPECTED[name])
    with pytest.warns(DeprecationWarning, match=r"values=\.\.\.\) is deprecated; use params="):
        old = RENAMED[name](m, {"values": {"R": 4.0}})
    assert float(old) == pytest.approx(EXPECTED[name])
    with pytest.raises(ArgumentError, match="both params= and its deprecated alias values="):
        RENAMED[name](m, {"params": {"R": 4.0}, "values": {"R": 4.0}})


# ------------------------------------------------------- the parameter resolver
def test_resolver_overrides_and_orders():
    assert resolve_parameters(["R", "C"], {"R": 2.0, "C": 0.5, "Vs": 1.0}, {"C": 1}) == \
        {"R": 2.0, "C": 1.0}
    assert list(resolve_parameters([sp.Symbol("b"), "a"], {"a": 1, "b": 2})) == ["b", "a"]
    assert resolve_parameters(["R"], None, {sp.Symbol("R"): np.float32(3)}) == {"R": 3.0}
    assert resolve_parameters(["k"], {"k": sp.pi / 2}) == {"k": pytest.approx(np.pi / 2)}


def test_resolver_names_unknown_missing_and_bad_values():
    with pytest.raises(ParameterError, match=r"^model 'RC': unknown parameter 'Rx'; did you mean "
                                             r"'R'\? Its parameters are R, C$"):
        resolve_parameters(["R", "C"], {}, {"Rx": 1.0}, where="model 'RC'")
    with pytest.raises(ParameterError, match=r": unknown parameter 'zz'; its parameters are R$"):
        resolve_parameters(["R"], {}, {"zz": 1.0})
    with pytest.raises(ParameterError, match=r"^model 'RC': no value for parameter\(s\) R, C;"):
        resolve_parameters(["R", "C"], {}, where="model 'RC'")
    assert resolve_parameters(["R", "C"], {"C": 1.0}, allow_missing=True) == {"C": 1.0}
    for bad, what in [(float("nan"), "not a finite number"), (float("inf"), "not a finite number"),
                      (1 + 2j, "is complex"), (sp.I, "is complex"), (True, "not a number"),
                      ("2", "not a number"), ([1.0], "not a number")]:
        with pytest.raises(ParameterError, match=rf"^parameter 'R': value .* {what}"):
            resolve_parameters(["R"], {}, {"R": bad})
    with pytest.raises(ArgumentError, match="params must be a dict"):
        resolve_parameters(["R"], {}, [("R", 1.0)])
    with pytest.raises(ParameterError, match="'L'.*not a finite number"):
        parameter_number("L", float("-inf"))


def test_resolver_accepts_extra_names_without_returning_them():
    assert resolve_parameters(["R"], {"R": 1.0}, {"Vs": 5.0}, also=["Vs"]) == {"R": 1.0}


# every place that turns parameters into numbers, called with the bad params
RESOLVING = {
    "StateModel.numeric_values": lambda p: _model().numeric_values(p),
    "numeric_state_space": lambda p: lg.numeric_state_space(_rc(), params=p),
    "parameter_values": lambda p: lg.analysis.parameter_values(_model(), p),
    "lti": lambda p: lg.analysis.lti(_model(), p),
    "LTI.from_model": lambda p: lg.numeric.LTI.from_model(_model(), p),
    "codegen": lambda p: lg.codegen.generate(_model()).parameter_vector(p),
    "codegen.generate": lambda p: lg.codegen.generate(_model(), p),
    "simulate": lambda p: lg.simulate(_rc(), 1.0, params=p),
    "evaluate": lambda p: lg.studies.evaluate(_model(), {"C": [0.5]}, params=p),
    "sensitivities": lambda p: lg.studies.sensitivities(_model(), ["C"], [0.0, 1.0], params=p),
    "estimate": lambda p: lg.estimation.estimate(_model(), _measurements(), ["R"], params=p),
    "root_locus": lambda p: lg.design.root_locus(_mass().state_model(outputs=["U_m"]),
                                                 output="U_m", source="F", gains=[1.0],
                                                 params={"m" + k[1:] if k == "Rx" else k: v
                                                         for k, v in p.items()}),
}


@pytest.mark.parametrize("where", sorted(RESOLVING))
def test_every_resolver_site_names_an_unknown_parameter(where):
    with pytest.raises(ParameterError, match=r"unknown parameter '(Rx|mx)'; did you mean") as e:
        RESOLVING[where]({"Rx": 1.0})
    assert type(e.value) is ParameterError  # from analysis too: not also an AnalysisError


@pytest.mark.parametrize("where", sorted(set(RESOLVING) - {"root_locus"}))
def test_every_resolver_site_refuses_a_non_finite_value(where):
    with pytest.raises(ParameterError, match=r"parameter 'C': value nan is not a finite number"):
        RESOLVING[where]({"C": float("nan")})


def test_numeric_values_no_longer_ignores_an_unknown_name():
    with pytest.raises(ParameterError, match="model 'RC': unknown parameter 'Cx'; did you mean 'C'"):
        _model().numeric_values({"Cx": 1.0})


def test_simulate_takes_constant_inputs_with_the_parameters():
    # Vs given among params: a step of 3 V into RC (tau = 1): V_C(1) = 3 (1 - 1/e)
    r = lg.simulate(_rc(), 1.0, params={"Vs": 3.0, "R": 2.0})
    assert r["V_C"][-1] == pytest.approx(3 * (1 - np.exp(-1.0)), rel=1e-4)


# --------------------------------------------------------------- error contract
def test_argument_error_is_a_plain_type_error_at_every_stage():
    with pytest.raises(ArgumentError) as e:
        lg.System().resistor("R", "a", "b", resistance=3)
    assert isinstance(e.value, TypeError) and not isinstance(e.value, ElementError)
    assert type(e.value) is ArgumentError
    assert str(e.value) == "resistor() got unknown keyword argument 'resistance'"
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is ArgumentError and back.args == e.value.args
    with pytest.raises(ArgumentError, match=r"simulate\(\) got unknown keyword argument 'tend'; "
                                            r"did you mean 't_end'\?") as e:
        lg.simulate(_rc(), 1.0, tend=2.0)
    assert not isinstance(e.value, SimulationError)
    with pytest.raises(ArgumentError, match=r"p\(\) got unknown keyword argument 'gain'") as e:
        lg.controllers.p(_mass().state_model(), output="U_m", source="F", setpoint=1.0, Kp=1.0,
                         gain=2.0)
    assert not isinstance(e.value, ParameterError)
    with pytest.raises(ArgumentError, match=r"unknown keyword arguments 'a', 'b'"):
        lg.analysis.lti(_model(), b=1, a=2)


def test_no_hybrid_error_classes_are_built():
    # one class per contract error: no run-time (ArgumentError, stage) hybrids
    assert not hasattr(_api, "staged")
    assert "stage" not in inspect.signature(_api.check_kwargs).parameters
    assert "stage" not in inspect.signature(resolve_parameters).parameters
    errors = []
    for call in (lambda: lg.System().capacitor("C", "a", capacitance=1.0),
                 lambda: lg.friction.mark(_mass(), "F", mu=0.3),
                 lambda: lg.units.check(_rc(), colour="red"),
                 lambda: lg.analysis.parameter_values(_model(), {"Rx": 1.0}),
                 lambda: lg.studies.sensitivities(_model(), ["C"], [0.0, 1.0], params={"Cx": 1})):
        with pytest.raises(LineargraphError) as e:
            call()
        errors.append(type(e.value))
    assert errors == [ArgumentError] * 3 + [ParameterError] * 2
    assert ArgumentError.__mro__[1:3] == (LineargraphError, TypeError)
    assert ParameterError.__mro__[1:3] == (LineargraphError, ValueError)


def test_unknown_or_unvalued_study_parameters_are_parameter_errors():
    # a name the model lacks: in the samples, among the varied or the fitted parameters
    with pytest.raises(ParameterError, match=r"model 'RC' has no parameter\(s\) Cx; its "
                                             r"parameters are C, R$") as e:
        lg.studies.evaluate(_model(), {"Cx": [1.0]})
    assert type(e.value) is ParameterError
    with pytest.raises(ParameterError, match=r"model 'RC' has no parameter 'L'; its parameters "
                                             r"are C, R \(a constant input, Vs, may be fitted") as e:
        lg.studies.sensitivities(_model(), ["L"], [0.0, 1.0])
    assert type(e.value) is ParameterError
    with pytest.raises(ParameterError, match=r"model 'RC' has no parameter 'Rs'") as e:
        lg.estimation.estimate(_model(), _measurements(), ["Rs"])
    assert type(e.value) is ParameterError
    # C has no value: neither stored, nor in params=, nor sampled
    s = lg.System("RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b")
    with pytest.raises(ParameterError, match=r"parameter\(s\) C of model 'RC' have no value; "
                                             r"give them in params= or samples"):
        lg.studies.evaluate(s.state_model(outputs=["V_C"]), {"R": [1.0, 2.0]})


def test_coulomb_level_names_an_unknown_element():
    s = _mass()
    s.set_friction("F", Fs=2.0)
    assert s.coulomb_level("F") == 1.0  # the source value is the Coulomb level
    with pytest.raises(ElementError, match=r"no element named 'FF'; did you mean 'F'\?"):
        s.coulomb_level("FF")


def test_set_friction_rejects_a_bad_static_limit_and_leaves_the_source():
    s = _mass()
    with pytest.raises(ParameterError, match=r"friction 'F': static limit Fs=0.5 is below"):
        s.set_friction("F", Fs=0.5)
    assert s.elements["F"].kind.name == "through_source" and s.elements["F"].friction is None
    with pytest.raises(ElementError, match=r"friction: 'm' is not a through source"):
        s.set_friction("m")


def test_no_bare_lineargraph_error_for_bad_options():
    with pytest.raises(ArgumentError, match="unknown view 'side'"):
        lg.teaching.draw(_rc(), view="side")
    with pytest.raises(ArgumentError, match="prefer='sideways'"):
        lg.teaching.causality(_rc(), prefer="sideways")
    with pytest.raises(ElementError, match="no element named 'x'"):
        lg.teaching.causality(_rc(), prefer=["x"])
    with pytest.raises(ArgumentError, match="no column 'x'"):
        lg.teaching.counts_table(_rc()).column("x")
    with pytest.raises(ArgumentError, match=r"element_table\(\): system must be a System, got "
                                            r"StateModel \(pass the System"):
        lg.teaching.element_table(_model())


def _hide(monkeypatch, *modules):
    for m in modules:
        for k in [k for k in sys.modules if k == m or k.startswith(m + ".")]:
            monkeypatch.delitem(sys.modules, k)
        monkeypatch.setitem(sys.modules, m, None)


MISSING = {
    "pandas": ("dataframe", lambda: lg.simulate(_rc(), 1.0).to_dataframe()),
    "control": ("control", lambda: lg.analysis.to_control(_model())),
    "tqdm": ("progress", lambda: lg.studies.evaluate(_model(), {"C": [0.5, 1.0]}, progress=True,
                                                     chunk_size=1)),
    "distributed": ("dask", lambda: lg.studies.evaluate(_model(), {"C": [0.5]}, dask=True)),
    "numba": ("numba", lambda: lg.simulate(_mass(), 1.0, backend="numba")),
    "pint": ("units", lambda: lg.System().inductor("L", "a", "b", "1 mH")),
}


@pytest.mark.parametrize("module", sorted(MISSING))
def test_a_missing_extra_names_what_to_install(monkeypatch, module):
    extra, call = MISSING[module]
    if module == "pint":
        from lineargraph.core import quantities
        monkeypatch.setattr(quantities, "_UREG", None)
    _hide(monkeypatch, module)
    with pytest.raises(MissingExtraError, match=rf"needs {module}: pip install "
                                                rf"'lineargraph\[{extra}\]'") as e:
        call()
    assert isinstance(e.value, ImportError) and isinstance(e.value, LineargraphError)
    assert e.value.extra == extra and e.value.name == module
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is MissingExtraError and back.extra == extra


def test_progress_left_to_default_does_not_need_tqdm(monkeypatch):
    _hide(monkeypatch, "tqdm")
    r = lg.studies.evaluate(_model(), {"C": [0.5, 1.0]}, ["spectral_abscissa"])
    assert r["spectral_abscissa"] == pytest.approx([-1.0, -0.5])


def test_an_import_error_inside_an_installed_extra_is_not_masked(monkeypatch):
    def broken(name):
        raise ImportError("No module named 'pytz'", name="pytz")

    monkeypatch.setattr(_api.importlib, "import_module", broken)
    with pytest.raises(ImportError, match="pytz") as e:
        _api.require_extra("pandas", "to_dataframe()")
    assert not isinstance(e.value, MissingExtraError)


def test_simulate_refuses_params_that_are_not_a_mapping():
    with pytest.raises(ArgumentError, match="params must be a dict of name to value, got list"):
        lg.simulate(_rc(), 1.0, params=[("R", 1.0)])


# ------------------------------------------------------------ the object a function works on
_WORKS_ON = ("System", "StateModel", "LTI", "NumericStateSpace", "BondGraph", "FrictionSpec",
             "controlled system")


def _first_parameter_type(fn):
    """The first parameter's name, its documented type, and the number of
    required positional parameters, of a module-level public function."""
    params = [p for p in inspect.signature(fn).parameters.values()
              if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if not params:
        return None, "", 0
    doc = numpydoc_docscrape.FunctionDoc(fn)
    kinds = {p.name: p.type for p in doc["Parameters"]}
    required = sum(p.default is p.empty for p in params)
    return params[0].name, kinds.get(params[0].name, ""), required


def _required_keywords(fn):
    return [p.name for p in inspect.signature(fn).parameters.values()
            if p.kind is p.KEYWORD_ONLY and p.default is p.empty]


WORKS_ON = sorted(q for q, fn in PUBLIC.items()
                  if "." not in fn.__qualname__  # module-level functions
                  and any(w in _first_parameter_type(fn)[1] for w in _WORKS_ON))


def test_the_functions_that_work_on_a_system_or_model_are_found():
    # not vacuous: the core's, the units', the analysis', the teaching's and the sim's
    for q in ("lineargraph.core.tree.normal_tree", "lineargraph.units.report.check",
              "lineargraph.analysis.linearization.linearize", "lineargraph.teaching.drawing.draw",
              "lineargraph.sim.driver.simulate", "lineargraph.numeric.codegen.generate"):
        assert q in WORKS_ON
    assert len(WORKS_ON) >= 40


@pytest.mark.parametrize("qualname", WORKS_ON)
def test_a_wrong_object_is_named_in_the_package_s_error(qualname):
    """Every public function that works on a system, a model or an LTI
    refuses an object of another type with the package's own exception,
    naming the type it got (never an AttributeError from inside), before it
    looks at its other arguments (here all 1.0)."""
    fn = PUBLIC[qualname]
    _, _, required = _first_parameter_type(fn)

    class Stranger:
        pass

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(LineargraphError, match="Stranger"):
            fn(Stranger(), *[1.0] * (required - 1), **dict.fromkeys(_required_keywords(fn), 1.0))


@pytest.mark.parametrize("func, arg, message", [
    (lambda m: lg.normal_tree(m), "model", r"normal_tree\(\): system must be a System, got "
                                            r"StateModel \(pass the System the model was "
                                            r"derived from\)"),
    (lambda m: lg.units.check(m), "model", r"check\(\): system must be a System, got StateModel"),
    (lambda s: lg.analysis.linearize(s), "system", r"linearize\(\): model must be a StateModel, "
                                                   r"got System \(derive the model first"),
    (lambda s: lg.teaching.draw(None), "system", r"draw\(\): system must be a System, got "
                                                 r"NoneType"),
    (lambda s: lg.load(s), "system", r"load\(\): path must be a str or a PathLike, got System"),
    (lambda s: lg.teaching.counts_table("RC"), "system",
     r"counts_table\(\): system must be a System or a StateModel, got str 'RC'"),
])
def test_the_wrong_object_error_says_what_to_pass(func, arg, message):
    s = _rc()
    with pytest.raises(ArgumentError, match=message):
        func(s.state_model() if arg == "model" else s)


def test_a_result_is_indexed_by_name_and_is_not_iterable():
    r = lg.simulate(_rc(), 0.1)
    np.testing.assert_array_equal(r[sp.Symbol("V_C")], r["V_C"])
    assert r["2*V_C"][-1] == pytest.approx(2 * r["V_C"][-1])  # an expression is a signal
    for key in (0, 1.5, np.int64(2)):
        # before: r[0] read "0" as an expression and gave a signal of zeros
        with pytest.raises(ArgumentError, match="indexed by a signal's name"):
            r[key]
    with pytest.raises(ArgumentError, match="not iterable"):
        list(r)  # before: Python iterated r[0], r[1], ... for ever
