"""The thesis' piston mistake (eq. 4.20, ``Q_8 = U_7/A``) written in lineargraph.

The growing element is pushed by the tank through a piston, but the piston
is declared as a plain gyrator of modulus ``A`` (so ``U = A*Q``, i.e. the
thesis' ``Q = U/A``) instead of ``System.piston`` (modulus ``1/A``).  The
area is stated as an area, so ``lineargraph check`` reports the element.

Parameter sets: ``declared`` states ``A`` in m^2 with :func:`lineargraph.units.declare`;
``value_with_unit`` gives the area as the string ``"1.4137e-4 m^2"`` (the
model cannot even be built: the modulus must be 1/m^2); ``correct`` uses
``System.piston``.
"""

import math

import lineargraph as lg

VALUES = {"Ps": 150000.0, "Rf": 259352.704259, "m_ge": 1e-4, "B3": 3.76e-4,
          "A": 5 * math.pi * 0.003 ** 2}
PARAMETER_SETS = {"declared": VALUES, "value_with_unit": VALUES, "correct": VALUES}


def build(parameter_set="declared"):
    s = lg.System(f"piston, {parameter_set}")
    s.pressure_source("Ps", "p1", "gnd_f")
    s.fluid_resistance("Rf", "p1", "p8")
    s.mass("m_ge", "v_ge")
    s.damper("B3", "v_ge")
    if parameter_set == "correct":
        s.piston("piston", ("v_ge", "gnd_t"), ("p8", "gnd_f"), "A")
    else:
        s.gyrator("piston", ("v_ge", "gnd_t"), ("p8", "gnd_f"), "A")  # U = A*Q: Q = U/A
    vals = dict(VALUES)
    if parameter_set == "value_with_unit":
        vals["A"] = f"{VALUES['A']:.5g} m^2"
    s.set_values(vals)
    if parameter_set == "declared":
        lg.units.declare(s, A="m^2")
    return s
