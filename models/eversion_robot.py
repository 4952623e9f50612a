"""Thesis chapter 4: the complete eversion-growing robot (figs. 4.3-4.5).

The chapter-3 drive (motor, gear, pinion) moves the rack and active channel
``m_ac`` through the rack and pinion; a spring ``K`` joins the active channel
to the growing element ``m_ge``, which has viscous friction ``B3``, a
Coulomb friction force ``Fc`` (here a through source drawing ``Fc`` from the
growing element's node, as in thesis eq. 4.28) and is pushed by the
pressurised tank (pressure source ``Ps``, fluid resistance ``Rf``) through a
piston of area ``A`` (a gyrator of modulus ``1/A``: ``Q = A*U``,
``F = A*P``).

This file is Python code: loading it runs it.  ``build(parameter_set)``
returns the System; the normal tree keeps ``m_ac`` in the tree so that the
states are the thesis' state variables (the active channel's velocity, not
the pinion speed), in the derived order ``i_L, U_m_ac, F_K, U_m_ge``: the
order of the thesis' list in section 4.2.3.  Eq. 4.94 and the MATLAB code
(``y(:,1..4)``) order them ``i_L, F_K, U_m_ac, U_m_ge``; the package does
not reorder states, so compare by name (``result["F_K"]``), not position.

Friction: the ``Fc`` through source carries friction metadata
(:func:`lineargraph.sim.friction.mark`): ``lineargraph simulate`` treats it as
Coulomb friction of level ``Fc`` with the static (breakaway) limit
``FR_STATIC`` = 12.999 N of the thesis' code, sticking and slipping as a
hybrid system; ``state_model()`` and ``lineargraph equations`` see the
plain constant source of eq. 4.28 (a model of the sliding-forward phase).
The thesis' own code takes the friction's sign from the net force, not the
velocity (``Fr = -Fc*sign(ForceE - fr_static)``, subtracted in ``dydt4``, so
it pushes forward with ``+Fc`` whenever ``ForceE > fr_static``), and its
band ``abs(U) < DUm = 1e-6 m/s`` is stepped over by ode45, so it never
sticks; here the friction opposes the sliding velocity and sticking is exact
(see ``models/README.md``).

Parameter sets: ``thesis`` as the thesis' ``parameters.m`` of chapter 4
used them (the default), ``corrected`` with each unit error fixed and
noted.
"""

import math

import lineargraph as lg

THESIS = {
    "Vs": 5.0,  # 'Us = 5' volt
    "R": 0.198,
    "L": 0.128e-3,
    "Kt": 1.5,
    "n": 1 / 200,
    "rho": 2e-3,  # 'rd', pinion radius
    "J1": 0.0058,  # commented 'g*m2' but used as kg*m^2
    "J2": 0.0078,  # commented 'g*m2' but used as kg*m^2
    "B1": 0.05,
    "B2": 0.1,
    "m_ac": 4e-4,
    "K": 1e3,
    "m_ge": 1e-4,
    "B3": 320e-3 / (8130 * 2 * math.pi / 60),
    "A": 5 * math.pi * 0.003 ** 2,  # m^2, as written
    "Rf": 259352.704259,  # kg/(m^4 s)
    "Ps": 150000.0,  # Pa
    "Fc": 11.999,  # Coulomb friction, N
}

CORRECTED = dict(THESIS)
CORRECTED["J1"] = 0.0058e-3  # 0.0058 g*m^2 = 5.8e-6 kg*m^2
CORRECTED["J2"] = 0.0078e-3  # 0.0078 g*m^2 = 7.8e-6 kg*m^2

#: Static (breakaway) friction limit of the thesis' code (``fr_static``), N.
FR_STATIC = 12.999

PARAMETER_SETS = {"thesis": THESIS, "corrected": CORRECTED}


def build(parameter_set="thesis"):
    """The chapter-4 system with the named parameter set (or a dict)."""
    values = PARAMETER_SETS[parameter_set] if isinstance(parameter_set, str) else parameter_set
    s = lg.System("Eversion robot (complete system)")
    # Vs, R, L, motor, B1, J1, gear, J2, B2, rack (see lineargraph.core.generators)
    lg.generators.dc_motor_drive(s, rack="v_ac", damper_first=True)
    s.mass("m_ac", "v_ac")
    s.spring("K", "v_ac", "v_ge")
    s.damper("B3", "v_ge")
    s.through_source("Fc", "v_ge", "gnd_t")  # friction drawn from the growing element
    s.mass("m_ge", "v_ge")
    s.piston("piston", ("v_ge", "gnd_t"), ("p8", "gnd_f"), "A")
    s.fluid_resistance("Rf", "p1", "p8")
    s.pressure_source("Ps", "p1", "gnd_f")
    s.set_values({k: v for k, v in values.items()})
    # The Fc source is also a friction element (lineargraph.sim.friction): the plain
    # state_model() keeps it a constant force Fc drawn from the growing element
    # (thesis eq. 4.28, order 4, B=22, N=13, S=3), while lineargraph.sim.driver
    # runs it as Coulomb friction Fc with breakaway limit FR_STATIC (stick-slip).
    lg.friction.mark(s, "Fc", Fs=FR_STATIC)
    s.keep_in_tree = ["m_ac"]
    return s


if __name__ == "__main__":
    print(build().state_model())
