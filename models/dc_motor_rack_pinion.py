"""Thesis chapter 3: DC motor, gear, rack and pinion (figs. 3.10-3.12).

A maxon DCX 35 L motor (voltage source ``Vs``, terminal resistance ``R`` and
inductance ``L``, torque constant ``Kt`` as a transformer from the
electrical to the rotational domain) drives the motor inertia ``J1`` with
viscous friction ``B1``, a gear of ratio ``n`` (motor speed = ``n`` x pinion
speed), the pinion ``J2``, ``B2``, and through a rack and pinion of radius
``rho`` (rack velocity = ``rho`` x pinion speed) the rack mass ``m`` with
damping ``B``.

This file is Python code: loading it runs it.  ``build(parameter_set)``
returns the System with one of the named parameter sets.  As in the thesis
(eq. 3.87), the states are the coil current and the rack velocity,
``i_L, U_m``: the System asks the normal tree to keep the rack mass ``m``
(``keep_in_tree = ["m"]``), so the motor and pinion inertias ``J1``, ``J2``
are the dependent storage.  ``state_model(keep_in_tree=[])`` gives the
equivalent model with the pinion speed ``Omega_J2`` as the state.

Parameter sets:

``thesis``
    The values exactly as the thesis' MATLAB file ``maxon_parameters_DCX_35.m``
    used them (the default, to reproduce its results).
``corrected``
    The same with unit errors fixed; every change is noted beside it.
"""

import math

import lineargraph as lg

_i_nl = 320e-3  # no-load current, A
_Kt = 13.7e-3  # torque constant, N*m/A
_n_nl_rpm = 8130.0  # no-load speed, rpm

THESIS = {
    "Vs": 12.0,
    "R": 0.0788,
    "L": 0.0263e-3,
    "Kt": _Kt,
    "n": 1.0,
    "rho": 5e-2,
    "J1": 9.95e-6,  # rotor inertia 99.5 g*cm^2 = 9.95e-6 kg*m^2 (correct in the thesis)
    "J2": 0.5 * 200e-3 * (5e-2) ** 2,  # (1/2) m r^2 of a 200 g pinion of radius 5 cm
    "B1": _i_nl / (_n_nl_rpm * 2 * math.pi * 60) * _Kt,  # thesis: w_nl = 8130*2*pi*60 (sic)
    "B2": 0.1,
    "m": 200e-2,  # thesis: 200*10^(-2) = 2 kg
    "B": 0.2,
}

CORRECTED = dict(THESIS)
# 8130 rpm is 8130*2*pi/60 rad/s, not 8130*2*pi*60 (rad per minute * 60): B1 is 3600x larger.
CORRECTED["B1"] = _i_nl / (_n_nl_rpm * 2 * math.pi / 60) * _Kt

PARAMETER_SETS = {"thesis": THESIS, "corrected": CORRECTED}


def build(parameter_set="thesis"):
    """The chapter-3 system with the named parameter set (or a dict)."""
    values = PARAMETER_SETS[parameter_set] if isinstance(parameter_set, str) else parameter_set
    s = lg.System("DC motor, gear, rack and pinion")
    # Vs, R, L, motor, J1, B1, gear, J2, B2, rack (see lineargraph.core.generators)
    lg.generators.dc_motor_drive(s, rack="v")
    s.mass("m", "v")
    s.damper("B", "v")
    s.set_values(values)
    s.keep_in_tree = ["m"]  # the thesis' state U_m (eq. 3.87), not the pinion speed
    return s


if __name__ == "__main__":
    print(build().state_model())
