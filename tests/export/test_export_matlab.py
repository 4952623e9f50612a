"""The MATLAB/Octave export (lineargraph.export.matlab), checked by running
the exported folders in Octave: their trajectories, event times and mode
switches agree with lineargraph's own simulation.

Octave (Debian's ``octave`` package) is needed for the runs; without it
these tests skip, saying so, unless ``LINEARGRAPH_REQUIRE_OCTAVE=1`` (set by
``.ci/run``), where they fail."""

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.io import builtin_models, load_simulation
from lineargraph.exceptions import ArgumentError, ModelError
from lineargraph.export import to_matlab
from lineargraph.export.hybrid import describe
from lineargraph.export.matlab import matlab_names

from helpers import ident, octave_cli, octave_eval, run_in_octave
from test_export_hybrid import two_blocks

RTOL, ATOL = 1e-10, 1e-12


@pytest.fixture(scope="module")
def octave():
    return octave_cli()


def agree(octave, folder, obj, t_end, *, outputs=None, rtol=RTOL, atol=ATOL, min_events=0):
    """Export to ``folder``, run in Octave, simulate with lineargraph on
    Octave's times: the states and outputs to 1e-6 of each one's range, the
    event times to 1e-6 s, the same switches."""
    folder = to_matlab(obj, folder, outputs=outputs)
    X, events, solver, stiff = run_in_octave(octave, folder, t_end, rtol, atol)
    t = X[:, 0]
    assert t[0] == 0 and abs(t[-1] - t_end) < 1e-12 and np.all(np.diff(t) >= 0)
    first = np.r_[True, np.diff(t) > 0]  # at an event the driver reports both sides
    r = lg.simulate(obj, t_end, rtol=rtol, atol=atol, method="Radau", t_eval=t[first],
                    outputs=outputs)
    assert len(events) == len(r.events) >= min_events
    for (te, el, kind), (tr, label) in zip(events, r.events):
        assert abs(te - tr) < 1e-6, (te, tr, label)
        assert label.startswith(el) and ("stops" in label) == (kind == "stop"), (kind, label)
        if kind != "stop":
            assert label.endswith("(+)" if kind == "break+" else "(-)"), (kind, label)
    names = list(r.states) + list(r.outputs)
    assert X.shape[1] == 1 + len(names)
    for j, name in enumerate(names):
        ref = r[name]
        err = np.max(np.abs(X[first, 1 + j] - ref)) / max(np.ptp(ref), 1e-300)
        assert err < 1e-6, (name, err)
    return folder, events, solver, stiff


@pytest.mark.parametrize("model, t_end, switches", [
    ("dc_motor_rack_pinion", 0.05, 0),       # chapter 3: the drive
    ("eversion_robot", 0.05, 1),             # chapter 4: the robot, stick-slip
    ("eversion_velocity_control", 0.003, 1),  # chapter 6: the closed loop
])
def test_the_thesis_models_run_in_octave_as_in_lineargraph(octave, tmp_path, model, t_end,
                                                           switches):
    obj = load_simulation(model)
    rtol, atol = (1e-9, 1e-11) if model == "eversion_velocity_control" else (RTOL, ATOL)
    _, events, solver, stiff = agree(octave, tmp_path / "m", obj, t_end, rtol=rtol, atol=atol,
                                     min_events=switches)
    assert len(events) == switches
    # max|Re(eig(J))| * t_end < 1e4: not stiff over so short a run (and Octave runs ode45)
    assert not stiff and solver == "ode45"


def test_the_driver_calls_a_long_run_of_the_drive_stiff(octave, tmp_path):
    """The drive's electrical pole (-R/L, about -3000/s) over 4 s is 1.2e4 time
    constants: stiff (MATLAB takes ode15s; Octave 7's ode15s fails at tight
    tolerances, so it runs ode45 there)."""
    folder = to_matlab(load_simulation("dc_motor_rack_pinion"), tmp_path / "m")
    X, _, solver, stiff = run_in_octave(octave, folder, 4.0, rtol=1e-4, atol=1e-7)
    assert stiff and solver == "ode45"
    # at t_end: lineargraph's values
    r = lg.simulate(load_simulation("dc_motor_rack_pinion"), 4.0, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(X[-1, 1:], [r["i_L"][-1], r["U_m"][-1]], rtol=1e-4)


def test_two_friction_elements_stick_and_slip_in_octave(octave, tmp_path):
    """Four modes, break-away in both directions, outputs in every mode."""
    folder, events, _, _ = agree(octave, tmp_path / "m", two_blocks(), 6.0,
                                 outputs=["U_m1 - U_m2", "F_k*U_m1", "Max(U_m1, U_m2)"],
                                 min_events=8)
    header = (folder / "out_trajectory.csv").read_text().splitlines()[0]
    # units by sim.result.signal_unit, as SimulationResult.unit gives them (U_m1 - U_m2
    # is the spring's velocity U_k; the other expressions have none)
    assert header == ('t [s],U_m1 [m/s],U_m2 [m/s],F_k [N],U_m1 - U_m2 [m/s],F_k*U_m1,'
                      '"Max(U_m1, U_m2)"')
    assert {k for _, _, k in events} == {"stop", "break+", "break-"}
    assert {e for _, e, _ in events} == {"Fg", "Fr"}


@pytest.mark.parametrize("model", sorted(builtin_models()))
def test_every_model_exports_and_its_functions_are_the_descriptions(octave, tmp_path, model):
    """rhs, Jacobian and outputs evaluated in Octave at a point equal the
    description's expressions there; the models without friction run
    in Octave as in lineargraph."""
    obj = load_simulation(model)
    d = describe(obj)
    folder = to_matlab(obj, tmp_path / "m")
    i = ident(folder)
    n = len(d.states)
    rng = np.random.default_rng(7)
    x = rng.uniform(0.5, 1.5, n) * np.array([1.0 + abs(q.value) for q in d.states])
    xs = "[" + "; ".join(repr(float(v)) for v in x) + "]"
    out = octave_eval(octave, folder, f"p = {i}_params(); u = {i}_inputs(0.3, p); "
                      f"[mode, ~] = {i}_settle(0.3, {xs}, u, p); mode.stuck(:) = false; "
                      f"mode.dir(:) = 1; printf('%.17g\\n', {i}_rhs(0.3, {xs}, u, p, mode), "
                      f"{i}_jac(0.3, {xs}, u, p, mode), u);")
    got = np.array(out.split(), dtype=float)
    sub = {q.symbol: float(v) for q, v in zip(d.states, x)}
    sub.update(d.symbol_values())
    sub.update({q.symbol: q.value for q in d.inputs})
    sub.update({f.direction: 1.0 for f in d.friction})
    sub[lg.t] = 0.3
    m = d.mode()
    f = [float(sp.sympify(e).xreplace(sub)) for e in m.derivatives]
    J = np.array(m.jacobian([q.symbol for q in d.states]).xreplace(sub), dtype=float)
    np.testing.assert_allclose(got[:n], f, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(got[n:n + n * n], J.flatten(order="F"), rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(got[n + n * n:], [q.value for q in d.inputs], rtol=0)
    if not d.is_hybrid and model != "dc_motor_rack_pinion":  # that one runs above
        agree(octave, tmp_path / "run", obj, 1.0, rtol=1e-9, atol=1e-11)


def test_the_files_say_what_lineargraph_prints(tmp_path):
    """The equations in lineargraph's form and names, the parameters with
    their thesis names, values, units and descriptions."""
    obj = load_simulation("dc_motor_rack_pinion")
    folder = to_matlab(obj, tmp_path / "drive")
    i = ident(folder)
    assert i == "dc_motor_gear_rack_and_pinion"
    names = sorted(p.name for p in folder.iterdir())
    assert names == sorted(["Contents.m"] + [f"{i}_{k}.m" for k in (
        "params", "x0", "inputs", "rhs", "jac", "outputs", "events", "settle", "run")])
    rhs = (folder / f"{i}_rhs.m").read_text()
    # di_L/dt exactly as lineargraph prints it (with MATLAB's ^ for **)
    printed = {ln.split(" = ")[0].strip(): ln.split(" = ", 1)[1]
               for ln in str(obj.state_model()).splitlines()[1:] if "/dt = " in ln}
    line = printed["di_L/dt"].replace("**", "^")
    assert f"dx(1) = {line};  % di_L/dt" in rhs
    # the effective inertia, repeated three times in dU_m/dt, is named once
    assert "tmp1 = J1*n^2 + J2 + m*rho^2;" in rhs
    assert "i_L = x(1);  % [A] through variable of inductor 'L'" in rhs
    params = (folder / f"{i}_params.m").read_text()
    sm = obj.state_model()
    for name in ("Kt", "L", "R", "rho", "J1"):
        value = float(sm.values[name])
        assert f"p.{name} = {value!r};  % [" in params, name
    assert "p.Kt = 0.0137;  % [(V)/(rad/s)] parameter of transformer 'motor'" in params
    assert "[t, x, y, events] = " + f"{i}_run(0.05);" in (folder / "Contents.m").read_text()


def test_friction_files_have_a_block_per_mode(tmp_path):
    folder = to_matlab(load_simulation("eversion_robot"), tmp_path / "robot")
    i = ident(folder)
    rhs = (folder / f"{i}_rhs.m").read_text()
    assert "case 0  % all friction elements slide" in rhs and "case 1  % stuck: Fc" in rhs
    assert "dx(4) = 0;  % dU_m_ge/dt (held at 0 in this mode)" in rhs
    assert "Fc_dir = mode.dir(1);" in rhs
    ev = (folder / f"{i}_events.m").read_text()
    assert "value(1) = Fc_dir*U_m_ge;  % Fc stops" in ev
    assert "value(1) = -A*Ps - F_K + Fc_static;  % Fc breaks away, sliding in +" in ev
    assert "value(2) = A*Ps + F_K + Fc_static;  % Fc breaks away, sliding in -" in ev
    settle = (folder / f"{i}_settle.m").read_text()
    assert "xs(4) = 0;  % U_m_ge held" in settle and "F(1) = A*Ps + F_K;" in settle


def test_names_become_matlab_identifiers():
    assert matlab_names(["i_L", "U_m_ac", "Fc_static"]) == {
        "i_L": "i_L", "U_m_ac": "U_m_ac", "Fc_static": "Fc_static"}
    got = matlab_names(["dx/dt", "end", "pi", "t", "2k", "a b"])
    assert got == {"dx/dt": "dx_dt", "end": "end_", "pi": "pi_", "t": "t_", "2k": "x_2k",
                   "a b": "a_b"}
    with pytest.raises(ModelError, match="'a.b' and 'a_b' are both 'a_b'"):
        matlab_names(["a.b", "a_b"])
    assert len(matlab_names(["x" * 80])["x" * 80]) == 63


def test_a_reserved_name_is_renamed_in_the_code(tmp_path, octave):
    """A parameter named like a MATLAB function or keyword still runs."""
    s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    s.resistor("eps", "a", "b", 1e3); s.capacitor("x", "b", value=1e-6)
    folder = to_matlab(s, tmp_path / "rc")
    rhs = (folder / "rc_rhs.m").read_text()
    assert "eps_ = p.eps_; x_ = p.x_;" in rhs and "V_x = x(1);" in rhs
    X, _, _, _ = run_in_octave(octave, folder, 5e-3)
    # V_C = 1 - exp(-t / RC)
    np.testing.assert_allclose(X[:, 1], 1 - np.exp(-X[:, 0] / 1e-3), atol=1e-8)


def test_bad_input_is_named(tmp_path):
    s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    out = to_matlab(s, tmp_path / "rc")
    with pytest.raises(ArgumentError, match="rc' exists; give overwrite=True"):
        to_matlab(s, out)
    assert to_matlab(s, out, overwrite=True, params={"R": 10.0}) == out
    assert "p.R = 10.0;" in (out / "rc_params.m").read_text()
    (tmp_path / "file").write_text("x")
    with pytest.raises(ArgumentError, match="exists and is not a folder"):
        to_matlab(s, tmp_path / "file", overwrite=True)
    with pytest.raises(ArgumentError, match="no directory"):
        to_matlab(s, tmp_path / "no" / "rc")
    with pytest.raises(ModelError, match="Python function"):
        to_matlab(s, tmp_path / "f", inputs={"Vs": lambda t: 1.0})
    assert not (tmp_path / "f").exists()  # nothing written on an error


def test_a_step_input_runs_in_octave_and_unknown_functions_are_refused(octave, tmp_path):
    """Heaviside (a MATLAB toolbox function) is written as a comparison."""
    s = lg.System("RC"); s.voltage_source("Vs", "a", value="2*Heaviside(t - 1e-3)")
    s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    folder = to_matlab(s, tmp_path / "rc")
    assert "heaviside" not in (folder / "rc_inputs.m").read_text().lower()
    X, _, _, _ = run_in_octave(octave, folder, 5e-3)
    t = X[:, 0]
    exact = np.where(t > 1e-3, 2 * (1 - np.exp(-(t - 1e-3) / 1e-3)), 0.0)
    np.testing.assert_allclose(X[:, 1], exact, atol=1e-6)
    # a function MATLAB has not (none of lineargraph's own: a StateModel made by hand)
    from lineargraph.export.matlab import _Printer
    with pytest.raises(ModelError, match="'RC'.*the Jacobian = elliptic_k.*function MATLAB"):
        _Printer(describe(s)).expr(sp.elliptic_k(sp.Symbol("V_C")), "the Jacobian")
