"""Textbook: two inertias joined by an ideal gear, dependent storage (lesson 04).

The gear (a transformer of ratio ``n``: the input shaft turns ``n`` times
as fast as the output shaft) ties the two speeds, so the two inertias
store energy in one state, the output speed ``Omega_J2``: order 1, with
the inertia reflected to the output shaft, ``J2 + n**2*J1``, in the state
equation.
"""

import lineargraph as lg

system = lg.System("two inertias through a gear")
system.torque_source("Ts", "w1", value=0.1)                          # N m
system.inertia("J1", "w1", value=0.01)                               # kg m^2
system.rot_damper("B1", "w1", value=0.001)                           # N m s/rad
system.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n", value=5.0)
system.inertia("J2", "w2", value=0.2)                                # kg m^2
system.rot_damper("B2", "w2", value=0.05)                            # N m s/rad
