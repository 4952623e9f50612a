"""Subsystems with ports (``System.port``, ``System.include``) and the
component library (``lineargraph.components``).

The oracle for a composite is the same system declared element by element
by hand (the names it gets written out), and for each motor the textbook
transfer function ``Omega/V = Kt / ((L s + R)(J s + B) + Kt**2)``; the
energy balance of a trajectory is integrated independently (scipy on the
lambdified state equations, with the dissipated and supplied powers as
extra states).
"""

import json

import numpy as np
import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.classification import t as T

from helpers import energy_balance_error, one_error_line, transfer_function

MOTOR = {"R": 1.2, "L": 0.05, "Kt": 0.08, "J": 2e-3, "B": 1e-3}


def two_motors(m2_values=None):
    """Two motors from one definition on one supply: motor 1 with a load
    inertia on its shaft (dependent storage), motor 2 driving a rack mass
    through a rack and pinion (both components)."""
    motor = lg.components.dc_motor(**MOTOR)
    s = lg.System("two motors")
    s.voltage_source("Vs", "a", value=12.0)
    s.include(motor, "m1", connect={"pos": "a", "shaft": "w1"})
    s.inertia("JL", "w1", value=5e-3)
    s.include(motor, "m2", connect={"pos": "a", "shaft": "w2"}, values=m2_values)
    s.include(lg.components.rack_and_pinion(rho=0.02, J=1e-4, B=2e-4), "p2",
              connect={"shaft": "w2", "rack": "x"})
    s.mass("mL", "x", value=3.0)
    return s


def two_motors_flat():
    """The same system typed out element by element."""
    s = lg.System("two motors, flat")
    s.voltage_source("Vs", "a")
    for m in ("m1", "m2"):
        w = "w1" if m == "m1" else "w2"
        s.resistor(f"{m}_R", "a", f"{m}_b")
        s.inductor(f"{m}_L", f"{m}_b", f"{m}_c")
        s.transformer(f"{m}_motor", (f"{m}_c", "gnd_e"), (w, "gnd_r"), f"{m}_Kt")
        s.inertia(f"{m}_J", w)
        s.rot_damper(f"{m}_B", w)
        if m == "m1":
            s.inertia("JL", "w1")
    s.inertia("p2_J", "w2")
    s.rot_damper("p2_B", "w2")
    s.transformer("p2_rack", ("x", "gnd_t"), ("w2", "gnd_r"), "p2_rho")
    s.mass("mL", "x")
    return s


def _same_rhs(m1, m2):
    assert m1.states == m2.states and m1.inputs == m2.inputs
    for f, g in zip(m1.rhs, m2.rhs):
        assert sp.simplify(f - g) == 0, (f, g)


def test_two_motors_equal_the_flat_system():
    s, flat = two_motors(), two_motors_flat()
    assert list(s.elements) == list(flat.elements)
    assert {k: s.branch(k)[:2] for k in s.branches} == {k: flat.branch(k)[:2]
                                                         for k in flat.branches}
    _same_rhs(s.state_model(), flat.state_model())
    assert s.state_model().states == sp.symbols("i_m1_L Omega_m1_J i_m2_L Omega_m2_J")
    # the motors' values came along, prefixed, each with its own symbols
    assert s.values["m1_R"] == s.values["m2_R"] == 1.2 and s.values["p2_rho"] == 0.02
    assert s.groups == {"m1": ("m1_R", "m1_L", "m1_motor", "m1_J", "m1_B"),
                        "m2": ("m2_R", "m2_L", "m2_motor", "m2_J", "m2_B"),
                        "p2": ("p2_J", "p2_B", "p2_rack")}


def test_each_motor_has_the_textbook_transfer_function():
    s = two_motors()
    m = s.state_model(outputs=["Omega_m1_J", "Omega_m2_J"])
    G = transfer_function(m)
    x = sp.Symbol("s")
    sym = {n: sp.Symbol(n) for n in s.parameter_names()}

    def textbook(p, J, B):
        R, L, Kt = sym[f"{p}_R"], sym[f"{p}_L"], sym[f"{p}_Kt"]
        return Kt / ((L * x + R) * (J * x + B) + Kt ** 2)

    # motor 1: its rotor and the load inertia JL on one shaft
    g1 = textbook("m1", sym["m1_J"] + sym["JL"], sym["m1_B"])
    # motor 2: rotor, pinion and the rack mass reflected (mL rho^2) on its shaft
    g2 = textbook("m2", sym["m2_J"] + sym["p2_J"] + sym["mL"] * sym["p2_rho"] ** 2,
                  sym["m2_B"] + sym["p2_B"])
    assert m.inputs == (sp.Symbol("Vs"),)
    assert sp.simplify(G[0, 0] - g1) == 0
    assert sp.simplify(G[1, 0] - g2) == 0


def test_two_motors_energy_balance_on_a_trajectory():
    s = two_motors(m2_values={"R": 0.7})
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items() if k != "Vs"}
    worst, least, diss, sup = energy_balance_error(
        s, m, vals, {sp.Symbol("Vs"): 12.0 * sp.sin(3.0 * T) + 4.0}, [0.5, -2.0, 0.1, 3.0], 4.0,
        rtol=1e-10, atol=1e-12)
    assert sup > 1.0 and diss > 1.0 and least >= -1e-12  # supplied and spent
    assert worst < 1e-7, worst


def test_the_included_motors_use_their_own_values():
    s = two_motors(m2_values={"R": 0.7})
    assert s.values["m1_R"] == 1.2 and s.values["m2_R"] == 0.7
    # the steady speed of each motor from Vs: Kt/(R B_total + Kt^2) per volt
    m = s.state_model()
    A = np.array(m.A.subs({sp.Symbol(k): v for k, v in s.values.items()}), dtype=float)
    B = np.array(m.B.subs({sp.Symbol(k): v for k, v in s.values.items()}), dtype=float)
    x_ss = -np.linalg.solve(A, B)[:, 0]
    kt, b = MOTOR["Kt"], MOTOR["B"]
    assert x_ss[1] == pytest.approx(kt / (1.2 * b + kt ** 2), rel=1e-12)
    assert x_ss[3] == pytest.approx(kt / (0.7 * (b + 2e-4) + kt ** 2), rel=1e-12)


def test_the_subsystem_is_unchanged_and_can_be_included_again():
    motor = lg.components.dc_motor(**MOTOR)
    before = motor.to_json()
    two_motors()
    s = lg.System()
    s.include(motor, "m1", connect={"shaft": "w"}, values={"J": 1.0})
    assert motor.to_json() == before and motor.values["J"] == MOTOR["J"]
    assert s.values["m1_J"] == 1.0


def test_friction_and_tree_requests_come_along_prefixed():
    cart = lg.System("cart")
    cart.mass("m", "v", value=2.0)
    cart.spring("k", "v", "w", value=50.0)
    cart.mass("mb", "w", value=1.0)
    cart.friction("Ffr", "v", value=1.5, Fs=2.0, Bv=0.1)
    cart.keep_in_tree = ["mb"]
    cart.keep_in_links = ["k"]
    cart.port("push", "v")
    s = lg.System("pushed cart")
    s.force_source("F", "x")
    s.include(cart, "c1", connect={"push": "x"})
    el = s.elements["c1_Ffr"]
    assert el.kind.name == "friction" and el.friction.static == 2.0 and el.friction.viscous == 0.1
    assert s.coulomb_level("c1_Ffr") == 1.5
    assert s.keep_in_tree == ["c1_mb"] and s.keep_in_links == ["c1_k"]
    assert "c1_Ffr_static" in {n for n in lg.core.elements.Friction.symbol_names("c1_Ffr")}
    assert set(lg.friction.elements(s)) == {"c1_Ffr"}
    # the state model equals the flat one (same tree requests)
    flat = lg.System()
    flat.force_source("F", "x")
    flat.mass("c1_m", "x"); flat.spring("c1_k", "x", "c1_w"); flat.mass("c1_mb", "c1_w")
    flat.friction("c1_Ffr", "x", value=1.5, Fs=2.0, Bv=0.1)
    _same_rhs(s.state_model(), flat.state_model(keep_in_tree=["c1_mb"], keep_in_links=["c1_k"]))


def _crank():
    """A subsystem with nonlinear storage (its law using the parameter name
    ``a``), a tracked angle and a modulated transformer of that angle."""
    c = lg.System("crank")
    c.inertia("J", "w", value=0.5)
    c.rot_damper("B", "w", value=0.2)
    c.track("th", of="J")
    c.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*(2 + sin(th))", modulated=True)
    c.set_values({"L": 0.3})
    c.nonlinear_storage("k", "y", type="T", law="a*sinh(e/b)", var="e", domain="translational",
                        values={"a": 2.0, "b": 0.7})
    c.damper("d", "y", value=0.4)
    c.port("shaft", "w")
    return c


def test_nonlinear_storage_tracked_states_and_modulated_two_ports_come_along():
    s = lg.System("two cranks")
    s.torque_source("Ts", "w0", value=1.0)
    s.rot_damper("B0", "w0", "w1", value=3.0)
    s.rot_damper("B1", "w0", "w2", value=2.0)
    c = _crank()
    s.include(c, "c1", connect={"shaft": "w1"})
    s.include(c, "c2", connect={"shaft": "w2"})
    # the state of the default name follows the element (x_k -> x_c1_k, as the DSL
    # names it); tracked states are prefixed
    assert s.elements["c1_k"].state == "x_c1_k" and s.elements["c2_arm"].modulated
    assert dict(s.tracked) == {"c1_th": "c1_J", "c2_th": "c2_J"}
    # the law's own parameter names are parameters (a storage law has no
    # reserved letters), prefixed
    assert {"c1_a", "c1_b", "c2_a", "c2_L"} <= s.parameter_names()
    assert not {"x_c1_k", "c1_x_k"} & s.parameter_names()
    flat = lg.System()
    flat.torque_source("Ts", "w0")
    flat.rot_damper("B0", "w0", "w1"); flat.rot_damper("B1", "w0", "w2")
    for p, w in (("c1", "w1"), ("c2", "w2")):
        flat.inertia(f"{p}_J", w); flat.rot_damper(f"{p}_B", w)
        flat.track(f"{p}_th", of=f"{p}_J")
        flat.transformer(f"{p}_arm", (f"{p}_y", "gnd_t"), (w, "gnd_r"),
                         f"{p}_L*(2 + sin({p}_th))", modulated=True)
        flat.nonlinear_storage(f"{p}_k", f"{p}_y", type="T", law=f"{p}_a*sinh(e/{p}_b)",
                               var="e", domain="translational")
        flat.damper(f"{p}_d", f"{p}_y")
    _same_rhs(s.state_model(), flat.state_model())
    # the same trajectory as one crank driven alone through its damper
    r = lg.simulate(s, 2.0, rtol=1e-10, atol=1e-12)
    assert np.all(np.isfinite(r.x)) and np.ptp(r["c1_th"]) > 0.01
    assert np.ptp(r["c1_th"] - r["c2_th"]) > 1e-3  # different dampers: different motions


def test_rename_and_expressions_are_renamed():
    sub = lg.System("driven")
    sub.voltage_source("V", "a", value="V0*sin(w*t)")
    sub.resistor("R", "a", "b")
    sub.nonlinear("D", "b", domain="electrical", through="g*a**3", values={"g": 0.5})
    sub.port("out", "b")
    s = lg.System()
    s.include(sub, "u", rename={"V0": "Vpeak", "R": "Rs"}, connect={"out": "n"})
    assert str(s.elements["u_V"].value) == "Vpeak*sin(t*u_w)"
    assert str(s.elements["Rs"].param) == "Rs" and s.branch("Rs")[:2] == ("u_a", "n")
    assert str(s.elements["u_D"].law[1]) == "a**3*u_g" and s.values["u_g"] == 0.5


def test_saved_composite_loads_back_identically(tmp_path):
    s = two_motors()
    s.port("supply", "a")
    path = tmp_path / "two.json"
    s.save(path)
    back = lg.load(path)
    assert back.to_json() == s.to_json()
    assert back.groups == s.groups and dict(back.ports) == {"supply": ("a", "electrical")}
    assert back.group_of("m2_L") == "m2" and back.group_of("JL") is None
    _same_rhs(back.state_model(), s.state_model())
    data = json.loads(s.to_json())
    assert data["graph"]["groups"]["m1"]["connect"] == {"pos": "a", "shaft": "w1"}
    # a composite included again keeps working (the ports of the loaded copy)
    outer = lg.System()
    outer.include(back, "top", connect={"supply": "q"})
    assert "top_m1_R" in outer.elements


def test_files_without_ports_or_groups_load_and_bad_groups_are_refused():
    s = two_motors()
    data = s.to_dict()
    old = json.loads(json.dumps(data))
    del old["graph"]["groups"]
    assert lg.System.from_dict(old).groups == {}
    bad = json.loads(json.dumps(data))
    bad["graph"]["groups"]["m1"]["elements"].append("nope")
    with pytest.raises(lg.ParseError, match="group 'm1'.*'nope' is no element"):
        lg.System.from_dict(bad)
    bad = json.loads(json.dumps(data))
    bad["graph"]["ports"] = {"p": "zz"}
    with pytest.raises(lg.ParseError, match="port 'p': node 'zz'"):
        lg.System.from_dict(bad)


def test_removing_an_element_leaves_its_group():
    s = two_motors()
    s.remove("m1_B")
    assert "m1_B" not in s.groups["m1"]
    assert s.copy().groups == s.groups


def test_cli_param_takes_the_prefixed_name(tmp_path, capsys):
    from lineargraph.cli import main
    s = two_motors()
    path = tmp_path / "two.json"
    s.save(path)
    main(["simulate", str(path), "--t-end", "0.01", "--param", "m2_R=2.5",
          "--csv", str(tmp_path / "r.csv")])
    head = (tmp_path / "r.csv").read_text().splitlines()[0]
    assert "i_m2_L" in head and "Omega_m2_J" in head
    assert main(["simulate", str(path), "--param", "m2.R=2.5"]) == 2
    one_error_line(capsys, "m2.R")


# ------------------------------------------------------------------ bad input
def test_a_port_that_does_not_exist():
    s = lg.System()
    with pytest.raises(lg.ElementError, match="prefix 'm1': the subsystem has no port 'shft' "
                                              r"\(its ports: pos, neg, shaft, gnd_r\); did you "
                                              "mean 'shaft'"):
        s.include(lg.components.dc_motor(), "m1", connect={"shft": "w"})


def test_a_prefix_that_collides():
    motor = lg.components.dc_motor()
    s = lg.System()
    s.include(motor, "m1", connect={"shaft": "w"})
    with pytest.raises(lg.ElementError, match="group 'm1' is already an inclusion"):
        s.include(motor, "m1")
    s.resistor("q_R", "a", "gnd_e")  # an element the prefix q would make again
    with pytest.raises(lg.ElementError, match="prefix 'q'.*'q_R'"):
        s.include(motor, "q", connect={"pos": "a"})
    s.resistor("z1", "z_b", "gnd_e")  # a node the prefix z would make again
    with pytest.raises(lg.ElementError, match="prefix 'z': node 'z_b' of the subsystem is "
                                              "already a node"):
        s.include(motor, "z")
    s.capacitor("C", "y", value=1.0)
    s.set_values(C=1.0)
    s2 = lg.System(); s2.voltage_source("Vs", "a", value="y_Kt*t")  # a symbol y_Kt
    with pytest.raises(lg.ElementError, match="prefix 'y': the subsystem's parameter 'Kt' would "
                                              "be 'y_Kt', already a parameter of element 'Vs'"):
        s2.include(motor, "y", connect={"pos": "a"})
    s2.include(motor, "y", connect={"pos": "a"}, rename={"Kt": "y_Kt"})  # shared on purpose
    assert s2.owner_of("y_Kt") == "y_motor" and "y_Kt" in s2.parameter_names()
    with pytest.raises(lg.ElementError, match="prefix name '1x' is not valid"):
        s.include(motor, "1x")


def test_ports_of_different_domains():
    s = lg.System(); s.voltage_source("Vs", "a")
    with pytest.raises(lg.TopologyError, match="port 'shaft' \\(rotational\\) is connected to "
                                               "node 'a', which belongs to the electrical"):
        s.include(lg.components.dc_motor(), "m1", connect={"pos": "a", "shaft": "a"})


def test_including_a_system_into_itself():
    s = two_motors()
    with pytest.raises(lg.ElementError, match="system 'two motors' cannot include itself"):
        s.include(s, "again")


def test_a_failed_inclusion_changes_nothing():
    s = two_motors()
    before = s.to_json()
    motor = lg.components.dc_motor()
    with pytest.raises(lg.ParameterError, match="values: 'Rx' is no parameter"):
        s.include(motor, "m3", values={"Rx": 1.0})
    with pytest.raises(lg.ParameterError, match="prefix 'm3'.*m3_R.*positive"):
        s.include(motor, "m3", values={"R": -1.0})
    with pytest.raises(lg.ElementError, match="rename: 'Q' is no element or symbol"):
        s.include(motor, "m3", rename={"Q": "x"})
    with pytest.raises(lg.ArgumentError):
        s.include(motor, "m3", conect={})
    assert s.to_json() == before


def test_port_declaration_errors():
    s = lg.System(); s.inertia("J", "w")
    s.port("shaft", "w")
    with pytest.raises(lg.ElementError, match="port 'shaft' is already declared"):
        s.port("shaft", "w")
    with pytest.raises(lg.TopologyError, match="port 'p': node 'nowhere' is not a node"):
        s.port("p", "nowhere")
    with pytest.raises(lg.TopologyError, match="'w'.*rotational"):
        s.port("e", "w", domain="electrical")
    s.port("e", "k", domain="electrical")
    assert dict(s.ports)["e"] == ("k", "electrical")


def test_a_grounded_element_whose_reference_port_leaves_the_ground():
    s = lg.System(); s.ground("case", "rotational"); s.voltage_source("Vs", "a")
    s.include(lg.components.dc_motor(), "m", connect={"pos": "a", "gnd_r": "case"})
    assert s.branch("m_J")[:2] == ("m_w", "case")
    s2 = lg.System(); s2.voltage_source("Vs", "a")
    with pytest.raises(lg.TopologyError, match="element 'm_J'.*inertia.*'plate'"):
        s2.include(lg.components.dc_motor(), "m", connect={"pos": "a", "gnd_r": "plate"})


# --------------------------------------------------------------- components
def _sym(names):
    return sp.symbols(names)


def test_components_against_their_documented_equations():
    c = lg.components
    # gearbox: reflected inertia and friction on the output shaft
    s = lg.System(); s.torque_source("T", "w")
    s.include(c.gearbox(), "g", connect={"input": "w"})
    n, J1, J2, B1, B2, T_, W = _sym("g_n g_J1 g_J2 g_B1 g_B2 T Omega_g_J2")
    (f,) = s.state_model().rhs
    assert sp.simplify(f - (n * T_ - (B2 + n ** 2 * B1) * W) / (J2 + n ** 2 * J1)) == 0
    # tank with orifice: time constant Ro*C
    s = lg.System(); s.flow_source("Qin", "p")
    s.include(c.pressurised_tank(C=2e-4, Ro=5e4), "t", connect={"tank": "p", "out": "gnd_f"})
    ev = np.linalg.eigvals(lg.numeric_state_space(s).A)
    assert ev[0] == pytest.approx(-1 / (2e-4 * 5e4))
    # hydraulic line: P = Lf dQ/dt + Rf Q
    s = lg.System(); s.pressure_source("Ps", "p0")
    s.include(c.hydraulic_line(Lf=3.0, Rf=6.0), "h", connect={"inlet": "p0", "outlet": "gnd_f"})
    assert np.linalg.eigvals(lg.numeric_state_space(s).A)[0] == pytest.approx(-2.0)
    # voice coil: the electromechanical coupling Bl both ways, Bl**2/R damping at DC
    s = lg.System(); s.voltage_source("V", "a"); s.damper("b", "x")
    s.include(c.voice_coil(), "vc", connect={"pos": "a", "rod": "x"})
    G = transfer_function(s.state_model(outputs=["U_vc_m"]))
    R, L, Bl, m, b, x = _sym("vc_R vc_L vc_Bl vc_m b s")
    assert sp.simplify(G[0, 0] - Bl / ((L * x + R) * (m * x + b) + Bl ** 2)) == 0
    # thermal wall: steady heat flow (Ti - To)/(Ra + Rb)
    s = lg.System(); s.temperature_source("Ti", "h"); s.temperature_source("To", "c")
    s.include(c.thermal_wall(Ra=0.1, C=1e4, Rb=0.3), "w", connect={"inside": "h", "outside": "c"})
    ss = lg.numeric_state_space(s, outputs=["q_w_Ra"])
    gain = ss.D - ss.C @ np.linalg.solve(ss.A, ss.B)
    assert gain[0] == pytest.approx([1 / 0.4, -1 / 0.4])
    # piston and chamber: Q = A U, F = A P
    s = lg.System(); s.flow_source("Qs", "p"); s.mass("mr", "v")
    s.include(c.piston_chamber(), "pc", connect={"rod": "v", "fluid": "p"})
    Ap, Cc, mr, U, P, Qs = _sym("pc_A pc_C mr U_mr P_pc_C Qs")
    assert s.state_model().rhs == (Ap * P / mr, -Ap * U / Cc + Qs / Cc)


def test_components_refuse_bad_values_naming_them():
    with pytest.raises(lg.ParameterError, match="'R'.*positive"):
        lg.components.dc_motor(R=-1.0)
    with pytest.raises(lg.ParameterError, match="dc_motor: damper_first must be True or False"):
        lg.components.dc_motor(damper_first=1)
    with pytest.raises(lg.ArgumentError):
        lg.components.gearbox(ratio=2.0)


def test_drive_is_the_components_composition():
    s = lg.generators.dc_motor_drive(lg.System("drive"), rack="v")
    assert s.groups == {"motor": ("R", "L", "motor", "J1", "B1"),
                        "pinion": ("J2", "B2", "rack")}


# ------------------------------------------------------- the rebuilt models
def _gear_train_before():
    """models/gear_train.py as it was before the component library."""
    system = lg.System("two inertias through a gear")
    system.torque_source("Ts", "w1", value=0.1)
    system.inertia("J1", "w1", value=0.01)
    system.rot_damper("B1", "w1", value=0.001)
    system.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=5.0)
    system.inertia("J2", "w2", value=0.2)
    system.rot_damper("B2", "w2", value=0.05)
    return system


def test_gear_train_model_builds_what_it_built_before():
    from helpers import model_path
    now = lg.load_model(model_path("gear_train.py"))  # this checkout's file, not the installed one
    before = _gear_train_before()
    assert list(now.elements) == list(before.elements)
    assert {k: now.branch(k)[:2] for k in now.branches} == {
        k: before.branch(k)[:2] for k in before.branches}
    assert dict(now.values) == dict(before.values) and now.name == before.name
    for kt in ([], ["J1"]):
        a, b = now.state_model(keep_in_tree=kt), before.state_model(keep_in_tree=kt)
        _same_rhs(a, b)
        assert a.A == b.A and a.B == b.B
    assert now.groups == {"gearbox": ("J1", "B1", "gear", "J2", "B2")}


def test_a_port_on_a_node_no_element_touches_round_trips():
    s = lg.System(); s.inertia("J", "w")
    s.port("shaft", "w"); s.port("e", "k", domain="electrical")
    back = lg.System.from_json(s.to_json())
    assert dict(back.ports) == dict(s.ports) == {"shaft": ("w", "rotational"),
                                                 "e": ("k", "electrical")}
    assert back.to_json() == s.to_json()


def test_declared_units_come_along_prefixed():
    pytest.importorskip("pint")
    sub = lg.components.dc_motor()
    lg.units.declare(sub, R="ohm", Kt="V*s/rad")
    s = lg.System(); s.voltage_source("Vs", "a")
    s.include(sub, "m1", connect={"pos": "a"})
    assert s.graph.graph["units"] == {"m1_R": "ohm", "m1_Kt": "V*s/rad"}


@pytest.mark.parametrize("name", lg.components.__all__)
def test_each_component_in_a_circuit_passes_the_independent_crosscheck(name):
    """Each component, driven at its first port by a source of its domain
    (and loaded at its other ports by a damper or resistor), against the
    descriptor-system derivation of tests/crosscheck.py."""
    import crosscheck as cc
    comp = getattr(lg.components, name)()
    s = lg.System(f"{name} in a circuit")
    sources = {"electrical": "voltage_source", "rotational": "torque_source",
               "translational": "force_source", "fluid": "flow_source",
               "thermal": "heat_source"}
    loads = {"electrical": "resistor", "rotational": "rot_damper", "translational": "damper",
             "fluid": "fluid_resistance", "thermal": "thermal_resistance"}
    connect = {}
    outer = [(p, n, d) for p, (n, d) in comp.ports.items() if not p.startswith("gnd_")
             and p != "neg"]
    for i, (p, _, dom) in enumerate(outer):
        node = f"n{i}"
        connect[p] = node
        if i == 0:
            getattr(s, sources[dom])("U0", node)
        getattr(s, loads[dom])(f"Z{i}", node)
    s.include(comp, "c", connect=connect)
    model = s.state_model()
    assert model.order >= 1
    assert cc.compare(s, model, np.random.default_rng(5)) > 0


def test_removing_the_elements_of_a_port_keeps_its_node():
    s = lg.System(); s.inertia("J", "w"); s.rot_damper("B", "q"); s.port("shaft", "w")
    s.remove("J")
    assert dict(s.ports) == {"shaft": ("w", "rotational")} and "w" in s.graph
    assert dict(lg.System.from_json(s.to_json()).ports) == {"shaft": ("w", "rotational")}
