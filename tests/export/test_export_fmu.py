"""FMI 2.0 FMUs (lineargraph.export.fmu), checked by running them in FMPy:
the modelDescription validates, Model Exchange and Co-Simulation integrate
to lineargraph's own simulation (states, event times, the number of mode
switches), parameters set at start act as ``simulate(params=...)``."""

import dataclasses
import os
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.io import builtin_models, load_simulation
from lineargraph.exceptions import ArgumentError, ModelError
from lineargraph.export import to_fmu
from lineargraph.export.ccode import c_expression
from lineargraph.export.fmu import (COMPILER_ENV, FMUWarning, find_compiler,
                                    fmu_from_description, platform_tag)
from lineargraph.export.hybrid import describe

fmpy = pytest.importorskip("fmpy", reason="pip install -e '.[test]' (the fmu extra: fmpy)")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from test_export_hybrid import two_blocks  # noqa: E402

needs_cc = pytest.mark.skipif(find_compiler() is None, reason="no C compiler")

#: model -> (its object, simulated time, lineargraph's reference method)
CASES = {
    "dc_motor_rack_pinion": (lambda: load_simulation("dc_motor_rack_pinion"), 0.05, "LSODA"),
    "eversion_robot": (lambda: load_simulation("eversion_robot"), 0.05, "Radau"),
    "eversion_velocity_control": (lambda: load_simulation("eversion_velocity_control"), 0.05,
                                  "LSODA"),
    "two_blocks": (two_blocks, 6.0, "Radau"),
}
N = 500


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Each case exported once (ME and CS) and simulated once by lineargraph."""
    if find_compiler() is None:
        pytest.skip("no C compiler")
    out = {}
    root = tmp_path_factory.mktemp("fmus")
    for name, (make, t_end, method) in CASES.items():
        obj = make()
        d = describe(obj)
        tt = np.linspace(0.0, t_end, N + 1)
        ref = lg.simulate(obj, t_end, rtol=1e-10, atol=1e-12, method=method, t_eval=tt)
        out[name] = dict(obj=obj, desc=d, t_end=t_end, ref=ref, tt=tt,
                         me=to_fmu(obj, root / f"{name}_me.fmu"),
                         cs=to_fmu(obj, root / f"{name}_cs.fmu", interface="cs"))
    return out


def run(path, d, t_end, rtol, n=N, **kw):
    names = [q.name for q in d.states]
    if d.is_hybrid:
        names += ["mode_switches", "last_event_time"] + [f"{f.name}_stuck" for f in d.friction]
    return simulate_fmu(str(path), stop_time=t_end, relative_tolerance=rtol, output=names,
                        output_interval=t_end / n, **kw)


def at(res, tt):
    """The rows of an FMPy result at the times tt (after an event at that time)."""
    idx = [int(np.flatnonzero(np.isclose(res["time"], x, rtol=0, atol=1e-12))[-1]) for x in tt]
    return res[idx]


def fmu_events(res):
    """(time, number of switches) of each event an FMU reports."""
    sw = res["mode_switches"]
    steps = np.flatnonzero(np.diff(sw)) + 1
    return [(float(res["last_event_time"][i]), int(sw[i] - sw[i - 1])) for i in steps]


def assert_states_agree(res, ref, d, tol):
    for q in d.states:
        scale = max(np.ptp(ref[q.name]), 1e-300)
        err = np.max(np.abs(res[q.name] - ref[q.name])) / scale
        assert err < tol, (q.name, err)


# ------------------------------------------------------------ modelDescription
def test_the_model_description_names_every_variable_with_si_units(exported):
    e = exported["eversion_robot"]
    d = e["desc"]
    for kind in ("me", "cs"):
        assert validate_fmu(str(e[kind])) == []
    md = read_model_description(str(e["me"]))
    assert md.fmiVersion == "2.0" and md.numberOfEventIndicators == 2
    assert md.modelExchange.modelIdentifier == "Eversion_robot_complete_system"
    assert read_model_description(str(e["cs"])).coSimulation is not None
    v = {sv.name: sv for sv in md.modelVariables}
    # states: continuous, start values, units and words; their derivatives point back
    for i, q in enumerate(d.states):
        sv = v[q.name]
        assert (sv.causality, sv.variability, float(sv.start)) == ("local", "continuous", q.value)
        assert sv.unit == q.unit and sv.description == q.description
        der = v[f"der({q.name})"]
        assert der.derivative is sv
        assert md.derivatives[i].variable is der
    assert v["i_L"].unit == "A" and v["der(i_L)"].unit == "A/s"
    # inputs with their start values, parameters fixed with the model's values
    assert (v["Ps"].causality, float(v["Ps"].start), v["Ps"].unit) == ("input", 1.5e5, "Pa")
    for p in d.parameters:
        sv = v[p.name]
        assert (sv.causality, sv.variability, float(sv.start)) == ("parameter", "fixed", p.value)
        assert sv.description == p.description
    assert v["Fc_static"].unit == "N" and "static" in v["Fc_static"].description
    # the units as SI base-unit exponents, read independently of the package
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    rf = units["Pa*s/m^3"]  # kg m^-4 s^-1
    assert (rf.kg, rf.m, rf.s, rf.A) == (1, -4, -1, 0)
    ohm = units["ohm"]  # kg m^2 s^-3 A^-2
    assert (ohm.kg, ohm.m, ohm.s, ohm.A) == (1, 2, -3, -2)
    assert v["n"].unit is None  # (rad/s)/(rad/s): dimensionless
    # the discrete outputs and the model structure
    assert [o.variable.name for o in md.outputs] == ["last_event_time", "mode_switches",
                                                      "Fc_stuck"]
    assert v["mode_switches"].type == "Integer" and v["mode_switches"].variability == "discrete"
    dep = {u.variable.name: {x.name for x in u.dependencies} for u in md.derivatives}
    assert dep["der(F_K)"] == {"U_m_ac", "U_m_ge"}  # K*(U_m_ac - U_m_ge)
    assert dep["der(U_m_ge)"] == {"F_K", "U_m_ge", "Ps"}
    assert md.defaultExperiment.tolerance == "1e-08"


def test_the_sources_travel_with_the_fmu(exported):
    names = set(zipfile.ZipFile(exported["eversion_robot"]["me"]).namelist())
    assert {"sources/lg_fmi2.c", "sources/lg_model.h", "sources/fmi2Functions.h",
            "sources/fmi2FunctionTypes.h", "sources/fmi2TypesPlatform.h",
            "sources/buildDescription.xml"} <= names
    assert f"binaries/{platform_tag()}/Eversion_robot_complete_system.so" in names
    bd = ET.fromstring(zipfile.ZipFile(exported["eversion_robot"]["me"]).read(
        "sources/buildDescription.xml"))
    assert [f.get("name") for f in bd.iter("SourceFile")] == ["lg_fmi2.c"]
    # the headers keep the Modelica Association's license notice
    head = zipfile.ZipFile(exported["eversion_robot"]["me"]).read("sources/fmi2Functions.h")
    assert b"2-Clause BSD License" in head


# ------------------------------------------------------------ Model Exchange
@pytest.mark.parametrize("name", list(CASES))
def test_model_exchange_integrates_to_lineargraphs_simulation(exported, name):
    e = exported[name]
    d, ref = e["desc"], e["ref"]
    res = run(e["me"], d, e["t_end"], 1e-10)
    assert_states_agree(at(res, e["tt"]), ref, d, 1e-6)
    if d.is_hybrid:
        events = fmu_events(res)
        assert sum(k for _, k in events) == len(ref.events) == res["mode_switches"][-1] > 0
        assert len(events) == len(ref.events)
        for (te, _), (tr, _) in zip(events, ref.events):
            assert abs(te - tr) < 1e-6, (te, tr)
        # the stuck flag after each event is lineargraph's
        stuck = {f.name: 0 for f in d.friction}
        for (_, label), i in zip(ref.events, np.flatnonzero(np.diff(res["mode_switches"])) + 1):
            el = label.split()[0]
            stuck[el] = int("stops" in label)
            assert res[f"{el}_stuck"][i] == stuck[el] or label.endswith("stops"), label


# ------------------------------------------------------------ Co-Simulation
@pytest.mark.parametrize("name", list(CASES))
def test_co_simulation_integrates_to_lineargraphs_simulation(exported, name):
    """The FMU's own Radau IIA at rtol 1e-8, communication steps of t_end/500:
    the states within 1e-6 of each range, the events in time."""
    e = exported[name]
    d, ref = e["desc"], e["ref"]
    res = run(e["cs"], d, e["t_end"], 1e-8)
    assert np.allclose(res["time"], e["tt"], rtol=0, atol=1e-12)
    assert_states_agree(res, ref, d, 1e-6)
    if d.is_hybrid:
        events = fmu_events(res)
        assert res["mode_switches"][-1] == len(ref.events)
        assert len(events) == len(ref.events)  # one event per communication step here
        for (te, _), (tr, _) in zip(events, ref.events):
            assert abs(te - tr) < 1e-6, (te, tr)


def test_co_simulation_in_one_communication_step_honours_its_tolerance(exported):
    """The whole run as one communication step (the stop event inside it):
    the end state's error is below the relativeTolerance the integrator is
    run at, and shrinks with it; the event time is located inside the step."""
    e = exported["eversion_robot"]
    d, ref, t_end = e["desc"], e["ref"], e["t_end"]
    errs = []
    for rtol in (1e-4, 1e-8):
        res = run(e["cs"], d, t_end, rtol, n=1)
        assert list(res["time"]) == [0.0, t_end] and res["mode_switches"][-1] == 1
        assert abs(res["last_event_time"][-1] - ref.events[0][0]) < 100 * rtol
        errs.append(max(abs(res[q.name][-1] - ref[q.name][-1]) / np.ptp(ref[q.name])
                        for q in d.states))
        assert errs[-1] < rtol, (rtol, errs[-1])
    assert errs[1] < errs[0] / 100


@needs_cc
def test_outputs_are_fmi_outputs_with_their_dependencies(tmp_path):
    """Output expressions (the friction force, a difference, a state) are FMI
    outputs of every mode, named as simulate names them (a state's name
    taken: ``_out``), and integrate to simulate's outputs."""
    obj = load_simulation("eversion_robot")
    outs = ["F_Fc", "U_m_ge - U_m_ac", "i_L"]
    path = to_fmu(obj, tmp_path / "outs.fmu", outputs=outs)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    deps = {o.variable.name: {x.name for x in o.dependencies} for o in md.outputs}
    # F_Fc: Fc*Fc_dir sliding, A*Ps + F_K stuck
    assert deps["F_Fc"] == {"F_K", "Ps"} and deps["U_m_ge - U_m_ac"] == {"U_m_ac", "U_m_ge"}
    assert deps["i_L_out"] == {"i_L"}
    assert {v.name: v.unit for v in md.modelVariables}["F_Fc"] == "N"
    tt = np.linspace(0, 0.05, N + 1)
    ref = lg.simulate(obj, 0.05, outputs=outs, rtol=1e-10, atol=1e-12, method="Radau",
                      t_eval=tt)
    res = at(simulate_fmu(str(path), stop_time=0.05, relative_tolerance=1e-10,
                          output_interval=1e-4), tt)
    for name, expr in zip(["F_Fc", "U_m_ge - U_m_ac", "i_L_out"], outs):
        assert np.max(np.abs(res[name] - ref[expr])) / np.ptp(ref[expr]) < 1e-6, name


# ------------------------------------------------------------ parameters, events
def test_parameters_set_at_start_act_as_simulate_params(exported):
    e = exported["eversion_robot"]
    d = e["desc"]
    new = {"Fc_static": 30.0, "K": 2000.0, "Ps": 1.2e5}
    for kind, rtol in (("me", 1e-10), ("cs", 1e-8)):
        res = run(e[kind], d, e["t_end"], rtol, start_values=new)
        res = at(res, e["tt"]) if kind == "me" else res
        ref = lg.simulate(e["obj"], e["t_end"], params=new, rtol=1e-10, atol=1e-12,
                          method="Radau", t_eval=e["tt"])
        assert_states_agree(res, ref, d, 1e-6)
        assert res["mode_switches"][-1] == len(ref.events)
        # and the result is not the default one
        assert np.max(np.abs(res["F_K"] - e["ref"]["F_K"])) > 0.1 * np.ptp(e["ref"]["F_K"])


def breakaway_block():
    """A block at rest pushed by more than its static friction from t=0: it
    is stuck at the start and released at once (velocity exactly 0, guard 0)."""
    s = lg.System("breakaway")
    s.force_source("F", "v", value="2 + sin(5*t)")
    s.mass("m", "v", value=1.0)
    s.damper("b", "v", value=0.5)
    s.spring("k", "v", value=6.0)
    lg.friction.attach(s, "Ff", "v", Fc=0.6, Fs=1.0)
    return s


@needs_cc
def test_a_release_with_the_velocity_at_zero_is_no_stop(tmp_path):
    """Released at t=0 with v=0 (its stop guard d*v is 0 there): the FMU
    reports +1 for that guard at the release instant, so neither FMPy's
    CVode nor its Euler solver sees a crossing, and the element slides."""
    s = breakaway_block()
    d = describe(s)
    path = to_fmu(s, tmp_path / "b.fmu")
    from fmpy import extract
    from fmpy.fmi2 import FMU2Model
    md = read_model_description(str(path))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path)),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="b")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert fmu.getInteger([vr["Ff_stuck"]]) == [0]  # released at the start
    assert fmu.getReal([vr["U_m"]]) == [0.0]
    z = np.zeros(2)
    fmu.getEventIndicators(z.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.fmi2Real)), 2)
    assert z[0] == 1.0 and z[1] == 1.0  # the stop guard (0 in truth) and the padding
    # the importer's event iteration after initialization stops nothing
    info = fmu.newDiscreteStates()
    assert not info[0] and not info[3]  # no new discrete states, no state values changed
    assert fmu.getInteger([vr["Ff_stuck"], vr["mode_switches"]]) == [0, 0]
    fmu.terminate()
    fmu.freeInstance()
    t_end = 3.0
    tt = np.linspace(0, t_end, N + 1)
    ref = lg.simulate(s, t_end, rtol=1e-10, atol=1e-12, method="Radau", t_eval=tt)
    res = run(path, d, t_end, 1e-10)
    assert_states_agree(at(res, tt), ref, d, 1e-6)
    assert res["mode_switches"][-1] == len(ref.events)
    assert res["Ff_stuck"][1] == 0 and res["U_m"][1] > 0
    euler = run(path, d, 0.2, None, n=20, solver="Euler", step_size=1e-5)
    assert euler["mode_switches"][-1] == 0 and np.all(euler["U_m"][1:] > 0)


@needs_cc
def test_co_simulation_breaks_away_when_the_importer_steps_an_input(tmp_path):
    """A stuck block whose force input the importer raises above the static
    limit at a communication point: the FMU breaks it away right there (the
    guard is <= 0 at the step's start, not crossed inside it), then it stops
    where lineargraph says."""
    s = lg.System("pushed")
    s.force_source("F", "v", value=0.5)
    s.mass("m", "v", value=1.0); s.damper("b", "v", value=0.5); s.spring("k", "v", value=6.0)
    lg.friction.attach(s, "Ff", "v", Fc=0.6, Fs=1.0)
    d = describe(s)
    signal = np.array([(0.0, 0.5), (1.0, 0.5), (1.0, 2.0), (3.0, 2.0)],
                      dtype=[("time", float), ("F", float)])
    tt = np.linspace(0, 3.0, 301)
    ref = lg.simulate(s, 3.0, inputs={"F": "0.5 + 1.5*Heaviside(t - 1)"}, rtol=1e-10,
                      atol=1e-12, method="Radau", t_eval=tt)
    assert [lab for _, lab in ref.events] == ["Ff breaks away (+)", "Ff stops"]
    res = run(to_fmu(s, tmp_path / "pushed.fmu", interface="cs"), d, 3.0, 1e-8, n=300,
              input=signal)
    events = fmu_events(res)
    assert [k for _, k in events] == [1, 1]
    for (te, _), (tr, _) in zip(events, ref.events):
        assert abs(te - tr) < 1e-6, (te, tr)
    assert_states_agree(res, ref, d, 1e-6)


@needs_cc
def test_an_unavailable_mode_is_an_fmi_error_with_the_message(tmp_path):
    """A friction element on a velocity-driven node cannot stick (a loop of
    across sources): entering that mode (here at the start, the velocity
    sin(t) being 0) is fmi2Error, with the reason through the logger."""
    s = lg.System("driven")
    s.velocity_source("Vd", "v", value="sin(t)")
    s.damper("b", "v", "w", value=1.0)
    s.mass("m", "w", value=1.0)
    lg.friction.attach(s, "Ff", "v", Fc=0.5, Fs=0.8)
    path = to_fmu(s, tmp_path / "driven.fmu")
    messages = []
    from fmpy.fmi2 import fmi2CallbackLoggerTYPE  # noqa: F401  (the logger's signature)

    def logger(env, name, status, category, message):
        messages.append(message.decode())
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        simulate_fmu(str(path), stop_time=1.0, logger=logger)
    assert any("across sources form a loop" in m and "Ff" in m for m in messages), messages


# ------------------------------------------------------------ every model
@needs_cc
@pytest.mark.parametrize("name", sorted(builtin_models()))
def test_every_model_exports_validates_and_runs(tmp_path, name):
    obj = load_simulation(name)
    d = describe(obj)
    for kind in ("me", "cs"):
        path = to_fmu(obj, tmp_path / f"{name}_{kind}.fmu", interface=kind)
        assert validate_fmu(str(path)) == [], (name, kind)
        res = simulate_fmu(str(path), stop_time=1e-3, output_interval=1e-4)
        assert np.all(np.isfinite(res[res.dtype.names[1]])) if len(res.dtype.names) > 1 \
            else len(res) == 11
    md = read_model_description(str(path))
    assert {v.name for v in md.modelVariables if v.causality == "parameter"} == \
        {p.name for p in d.parameters}


@needs_cc
def test_a_nonlinear_law_with_the_package_functions_prints_and_runs(tmp_path):
    """Min, Max, Abs, sign, Heaviside, exp, tanh, atan2 in a law: the FMU's C
    and lineargraph integrate the same model."""
    s = lg.System("nonlinear RC")
    s.voltage_source("Vs", "n", value="2*sin(3*t)")
    s.nonlinear("D", "n", "c", domain="electrical", values={"R0": 10.0},
                through="Max(a, 0)/R0 + 0.01*tanh(a)*sign(a) + 0.01*Heaviside(a)*exp(-Abs(a))"
                        " + 0.02*Min(a, 0.5) + 0.001*atan2(a, 1)")
    s.capacitor("C", "c", value=1e-2)
    d = describe(s)
    t_end = 2.0
    tt = np.linspace(0, t_end, N + 1)
    ref = lg.simulate(s, t_end, rtol=1e-10, atol=1e-12, t_eval=tt)
    for kind, rtol in (("me", 1e-10), ("cs", 1e-8)):
        res = run(to_fmu(s, tmp_path / f"nl_{kind}.fmu", interface=kind), d, t_end, rtol)
        assert_states_agree(at(res, tt) if kind == "me" else res, ref, d, 1e-6)


@needs_cc
def test_the_c_printer_against_sympy_on_numbers(tmp_path):
    """Piecewise, Heaviside at 0, sign, Min/Max, Abs, exp, tanh, pi and
    rationals printed to C, compiled and run: the numbers are sympy's."""
    x, y = sp.symbols("x y")
    exprs = [sp.Piecewise((x ** 2, x > 0.5), (-y, x < -1), (sp.Rational(1, 3), True)),
             sp.Heaviside(x), sp.sign(x - y), sp.Min(x, y, 0.25) + sp.Max(x, -y),
             sp.Abs(x) * sp.exp(-y) + sp.tanh(3 * x), sp.pi * x / 7, sp.atan2(y, x),
             x ** -3 + sp.sqrt(sp.Abs(y))]
    names = {x: "x", y: "y"}
    points = [(0.0, 0.4), (0.7, -0.2), (-1.5, 2.0), (0.3, 0.3), (-0.5, 1e-3)]
    body = "\n".join(f'    printf("%.17g\\n", (double)({c_expression(e, names, "e")}));'
                     for e in exprs)
    src = tmp_path / "t.c"
    src.write_text("#include <math.h>\n#include <stdio.h>\n#include <stdlib.h>\n"
                   "#ifndef M_PI\n#define M_PI 3.14159265358979323846\n#endif\n"
                   "int main(int argc, char **argv) {\n"
                   "    double x = atof(argv[1]), y = atof(argv[2]); (void)argc;\n"
                   f"{body}\n    return 0;\n}}\n")
    exe = tmp_path / "t"
    subprocess.run([find_compiler(), "-std=c99", "-o", str(exe), str(src), "-lm"], check=True)
    for px, py in points:
        out = subprocess.run([str(exe), repr(px), repr(py)], capture_output=True, text=True,
                             check=True).stdout.split()
        for e, got in zip(exprs, out):
            want = complex(e.subs({x: px, y: py}).evalf(30))
            if px == 0.0 and e.has(sp.Pow) and e.has(x ** -3):
                continue  # 1/0
            assert float(got) == pytest.approx(want.real, rel=1e-14, abs=1e-300), (e, px, py)


# ------------------------------------------------------------ bad input
def test_an_expression_without_c_is_a_model_error_naming_it(tmp_path):
    s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    sm = s.state_model()
    V_C = sp.Symbol("V_C")
    bad = dataclasses.replace(sm, rhs=(sm.rhs[0] + sp.besselj(0, V_C),))
    with pytest.raises(ModelError, match=r"dV_C/dt.*cannot express.*besselj.*no C equivalent"):
        to_fmu(bad, tmp_path / "bad.fmu")
    assert not (tmp_path / "bad.fmu").exists()


def test_an_existing_path_is_refused_unless_overwrite(tmp_path):
    s = breakaway_block()
    p = tmp_path / "x.fmu"
    p.write_text("not an fmu")
    with pytest.raises(ArgumentError, match=r"x\.fmu.*exists.*overwrite=True"):
        to_fmu(s, p, compile=False)
    assert p.read_text() == "not an fmu"
    to_fmu(s, p, compile=False, overwrite=True)
    assert "modelDescription.xml" in zipfile.ZipFile(p).namelist()
    with pytest.raises(ArgumentError, match="interface must be 'me' or 'cs'"):
        to_fmu(s, tmp_path / "y.fmu", interface="se")
    with pytest.raises(ArgumentError, match=r"'.*y\.zip' must end in '\.fmu'"):
        to_fmu(s, tmp_path / "y.zip")
    with pytest.raises(ArgumentError, match="ModelDescription"):
        fmu_from_description(s, tmp_path / "z.fmu")


def test_no_compiler_writes_a_source_only_fmu_with_a_warning(tmp_path, monkeypatch):
    monkeypatch.setenv(COMPILER_ENV, "")
    assert find_compiler() is None
    s = breakaway_block()
    with pytest.warns(FMUWarning, match="no C compiler found.*source-only FMU"):
        p = to_fmu(s, tmp_path / "src.fmu")
    names = zipfile.ZipFile(p).namelist()
    assert "sources/lg_fmi2.c" in names and not any(n.startswith("binaries/") for n in names)
    assert validate_fmu(str(p)) == []
    # an emptied PATH finds none either
    monkeypatch.delenv(COMPILER_ENV)
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("PATH", "")
    assert find_compiler() is None
    # and the sources compile as they are (the buildDescription's one file)
    monkeypatch.setenv("PATH", os.defpath)
    cc = find_compiler()
    if cc:
        z = zipfile.ZipFile(p)
        z.extractall(tmp_path / "x")
        src = tmp_path / "x" / "sources"
        subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-O2", "-fPIC", "-shared",
                        f"-I{src}", str(src / "lg_fmi2.c"), "-o", str(tmp_path / "x.so"),
                        "-lm"], check=True)
