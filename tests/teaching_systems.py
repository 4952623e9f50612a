"""Small systems shared by the teaching tests (the notebooks' systems and more)."""

import lineargraph as lg


def rlc_series():
    s = lg.System("series RLC")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 10.0)
    s.inductor("L", "b", "c", 0.1); s.capacitor("C", "c", value=1e-3)
    return s


def rlc_parallel():
    s = lg.System("parallel RLC")
    s.current_source("Is", "a"); s.resistor("R", "a", value=10.0)
    s.inductor("L", "a", value=0.1); s.capacitor("C", "a", value=1e-3)
    return s


def mass_spring_damper():
    s = lg.System("mass-spring-damper")
    s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    s.spring("k", "v", value=100.0); s.damper("b", "v", value=2.0)
    return s


def two_masses():
    s = lg.System("two masses")
    s.force_source("F", "v1"); s.mass("m1", "v1", value=1.0)
    s.spring("k", "v1", "v2", value=50.0); s.mass("m2", "v2", value=2.0)
    s.damper("b", "v2", value=1.0)
    return s


def gear_two_inertias():
    s = lg.System("two inertias through a gear")
    s.torque_source("Ts", "w1"); s.inertia("J1", "w1", value=0.01)
    s.rot_damper("B1", "w1", value=0.001)
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=5.0)
    s.inertia("J2", "w2", value=0.2); s.rot_damper("B2", "w2", value=0.05)
    return s


def shaft():
    s = lg.System("flexible shaft")
    s.torque_source("Ts", "w1"); s.inertia("J1", "w1", value=0.01)
    s.torsional_spring("Ks", "w1", "w2", value=20.0)
    s.inertia("J2", "w2", value=0.05); s.rot_damper("B", "w2", value=0.02)
    return s


def tank():
    s = lg.System("two tanks")
    s.flow_source("Qin", "p1"); s.fluid_capacitance("C1", "p1", value=1e-4)
    s.fluid_resistance("R12", "p1", "p2", value=1e5); s.fluid_capacitance("C2", "p2", value=2e-4)
    s.fluid_resistance("Rout", "p2", value=2e5)
    return s


def thermal():
    s = lg.System("heated room")
    s.heat_source("q", "th1"); s.thermal_capacitance("Ch", "th1", value=500.0)
    s.thermal_resistance("Rw", "th1", "th2", value=0.05)
    s.thermal_capacitance("Cr", "th2", value=5e4)
    s.thermal_resistance("Ro", "th2", "th0", value=0.01)
    s.temperature_source("T0", "th0")
    return s


def capacitor_loop():
    s = lg.System("capacitor loop")
    s.voltage_source("Vs", "a"); s.resistor("R1", "a", "b")
    s.capacitor("C1", "b"); s.capacitor("C2", "b", "c"); s.capacitor("C3", "c")
    s.resistor("R2", "c")
    return s


def inductor_cutset():
    s = lg.System("inductor cut-set")
    s.current_source("Is", "a"); s.resistor("R1", "a")
    s.inductor("L1", "a", "b"); s.inductor("L2", "b", "c"); s.resistor("R2", "c")
    return s


def piston_system():
    s = lg.System("piston")
    s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.fluid_capacitance("Cf", "p"); s.fluid_resistance("Rf", "p")
    return s


def motor():
    s = lg.System("DC motor")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b"); s.inductor("L", "b", "c")
    s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    s.inertia("J", "w"); s.rot_damper("B", "w")
    return s


NOTEBOOK_SYSTEMS = {
    "rlc_series": rlc_series, "rlc_parallel": rlc_parallel,
    "mass_spring_damper": mass_spring_damper, "two_masses": two_masses,
    "gear_two_inertias": gear_two_inertias, "shaft": shaft, "tank": tank, "thermal": thermal,
}

CAUSALITY_SYSTEMS = dict(NOTEBOOK_SYSTEMS, capacitor_loop=capacitor_loop,
                         inductor_cutset=inductor_cutset, piston=piston_system, motor=motor)
