"""Textbook: a series RLC circuit driven by a 1 V step (lesson 01).

States ``i_L`` and ``V_C``; the characteristic polynomial is
``s**2 + (R/L)*s + 1/(L*C)`` (natural frequency 100 rad/s, damping ratio
0.5 with these values).  Run it: ``lineargraph simulate rlc_series --t-end 0.1``.
"""

import lineargraph as lg

system = lg.System("series RLC")
system.voltage_source("Vs", "a", value=1.0)   # V, from node a to the ground gnd_e
system.resistor("R", "a", "b", 10.0)          # ohm
system.inductor("L", "b", "c", 0.1)           # H
system.capacitor("C", "c", value=1e-3)        # F, to gnd_e
