"""The thesis' inertia mistake (chapter 4's ``parameters.m``: ``J1=0.0058; %g*m2``
used as kg*m^2), written in lineargraph.

Parameter sets: ``thesis`` gives the plain numbers and declares their unit
g*m^2 (the machine-readable form of the comment): ``lineargraph check``
reports J1 and J2.  ``with_units`` gives the values as ``"0.0058 g*m^2"``,
which converts correctly (5.8e-6 kg*m^2) and checks clean.
"""

import lineargraph as lg

THESIS = {"Vs": 5.0, "R": 0.198, "L": 0.128e-3, "Kt": 1.5, "n": 1 / 200,
          "J1": 0.0058, "J2": 0.0078, "B1": 0.05, "B2": 0.1}
WITH_UNITS = dict(THESIS, J1="0.0058 g*m^2", J2="0.0078 g*m^2")
PARAMETER_SETS = {"thesis": THESIS, "with_units": WITH_UNITS}


def build(parameter_set="thesis"):
    s = lg.System(f"motor and gear, {parameter_set}")
    s.voltage_source("Vs", "a", "gnd_e")
    s.resistor("R", "a", "b")
    s.inductor("L", "b", "c")
    s.transformer("motor", ("c", "gnd_e"), ("w1", "gnd_r"), "Kt")
    s.rot_damper("B1", "w1")
    s.inertia("J1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")
    s.inertia("J2", "w2")
    s.rot_damper("B2", "w2")
    s.set_values(PARAMETER_SETS[parameter_set])
    if parameter_set == "thesis":
        lg.units.declare(s, J1="g*m^2", J2="g*m^2")  # the thesis' comments
    return s
