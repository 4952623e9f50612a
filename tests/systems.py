"""The small systems the tests share, in one place.

Every builder declares its elements in a fixed order on fixed nodes and
returns a fresh :class:`lineargraph.System`.  Parameter values are
keyword-only and default to ``None`` (symbolic): a test passes the numbers
it needs, e.g. ``rlc_series(R=10.0, L=0.1, C=1e-3)``.  A source's value is
its input's value (a number or an expression in ``t``).

``chapter3`` and ``chapter4`` load the thesis models from ``models/``;
``lineargraph.core.generators`` has the parametric ladders and chains and
the drive train those models share.  Systems built to test one unusual
thing stay in their test module.
"""

from functools import partial

import lineargraph as lg
from helpers import model_path


# ------------------------------------------------------------- electrical
def rc(*, Vs=None, R=None, C=None, name="RC"):
    """``Vs`` on ``a``, ``R`` from ``a`` to ``b``, ``C`` from ``b`` to ground."""
    s = lg.System(name)
    s.voltage_source("Vs", "a", value=Vs); s.resistor("R", "a", "b", R)
    s.capacitor("C", "b", value=C)
    return s


def rlc_series(*, Vs=None, R=None, L=None, C=None, name="series RLC"):
    """``Vs`` on ``a``, then ``R`` (a-b), ``L`` (b-c) and ``C`` (c-ground) in series."""
    s = lg.System(name)
    s.voltage_source("Vs", "a", value=Vs); s.resistor("R", "a", "b", R)
    s.inductor("L", "b", "c", value=L); s.capacitor("C", "c", value=C)
    return s


def rlc_parallel(*, Is=None, R=None, L=None, C=None, name="parallel RLC"):
    """``Is`` into node ``a``; ``R``, ``L`` and ``C`` from ``a`` to ground."""
    s = lg.System(name)
    s.current_source("Is", "a", value=Is); s.resistor("R", "a", value=R)
    s.inductor("L", "a", value=L); s.capacitor("C", "a", value=C)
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


# ---------------------------------------------------------- translational
def free_mass(*, F=None, m=None, name="free mass"):
    """A force source ``F`` on a mass ``m`` at node ``v`` (add the load: a
    damper, a drag law, friction ...)."""
    s = lg.System(name)
    s.force_source("F", "v", value=F); s.mass("m", "v", value=m)
    return s


def mass_damper(*, F=None, m=None, b=None, name="mass-damper"):
    """:func:`free_mass` with a damper ``b`` to the wall."""
    s = free_mass(F=F, m=m, name=name)
    s.damper("b", "v", value=b)
    return s


def mass_spring_damper(*, F=None, m=None, k=None, b=None, name="mass-spring-damper"):
    """:func:`free_mass` with a spring ``k`` and a damper ``b`` to the wall."""
    s = free_mass(F=F, m=m, name=name)
    s.spring("k", "v", value=k); s.damper("b", "v", value=b)
    return s


def two_masses():
    s = lg.System("two masses")
    s.force_source("F", "v1"); s.mass("m1", "v1", value=1.0)
    s.spring("k", "v1", "v2", value=50.0); s.mass("m2", "v2", value=2.0)
    s.damper("b", "v2", value=1.0)
    return s


def piston_system():
    s = lg.System("piston")
    s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.fluid_capacitance("Cf", "p"); s.fluid_resistance("Rf", "p")
    return s


# --------------------------------------------------------------- rotational
def gear_two_inertias(*, Ts=None, J1=None, B1=None, n=None, J2=None, B2=None,
                      rotor_damper=True, name="two inertias through a gear"):
    """A torque source ``Ts`` on ``J1`` (with the damper ``B1`` unless
    ``rotor_damper`` is false), a gear ``Omega_1 = n*Omega_2`` and ``J2``
    with the damper ``B2``: ``J1`` is dependent storage."""
    s = lg.System(name)
    s.torque_source("Ts", "w1", value=Ts); s.inertia("J1", "w1", value=J1)
    if rotor_damper:
        s.rot_damper("B1", "w1", value=B1)
    elif B1 is not None:
        raise ValueError("gear_two_inertias: B1 given without the rotor damper")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=n)
    s.inertia("J2", "w2", value=J2); s.rot_damper("B2", "w2", value=B2)
    return s


def shaft():
    s = lg.System("flexible shaft")
    s.torque_source("Ts", "w1"); s.inertia("J1", "w1", value=0.01)
    s.torsional_spring("Ks", "w1", "w2", value=20.0)
    s.inertia("J2", "w2", value=0.05); s.rot_damper("B", "w2", value=0.02)
    return s


def motor():
    s = lg.System("DC motor")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b"); s.inductor("L", "b", "c")
    s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
    s.inertia("J", "w"); s.rot_damper("B", "w")
    return s


# ------------------------------------------------------- fluid and thermal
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


# ------------------------------------------------------------ thesis models
def chapter3():
    """The DC motor, gear and rack-and-pinion model of thesis chapter 3."""
    return lg.load_model(model_path("dc_motor_rack_pinion.py"))


def chapter4():
    """The eversion-robot model of thesis chapter 4."""
    return lg.load_model(model_path("eversion_robot.py"))


# the notebooks' systems, with the notebooks' values
NOTEBOOK_SYSTEMS = {
    "rlc_series": partial(rlc_series, R=10.0, L=0.1, C=1e-3),
    "rlc_parallel": partial(rlc_parallel, R=10.0, L=0.1, C=1e-3),
    "mass_spring_damper": partial(mass_spring_damper, m=1.0, k=100.0, b=2.0),
    "two_masses": two_masses,
    "gear_two_inertias": partial(gear_two_inertias, J1=0.01, B1=0.001, n=5.0, J2=0.2, B2=0.05),
    "shaft": shaft, "tank": tank, "thermal": thermal,
}

CAUSALITY_SYSTEMS = dict(NOTEBOOK_SYSTEMS, capacitor_loop=capacitor_loop,
                         inductor_cutset=inductor_cutset, piston=piston_system, motor=motor)
