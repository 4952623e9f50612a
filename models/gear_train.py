"""Textbook: two inertias joined by an ideal gear, dependent storage (lesson 04).

The gear (a transformer of ratio ``n``: the input shaft turns ``n`` times
as fast as the output shaft) ties the two speeds, so the two inertias
store energy in one state, the output speed ``Omega_J2``: order 1, with
the inertia reflected to the output shaft, ``J2 + n**2*J1``, in the state
equation.  The gear and its two shafts are the component
:func:`lineargraph.components.gearbox` (elements ``J1``, ``B1``, ``gear``,
``J2``, ``B2``; nodes ``w1``, ``w2``), driven by the torque source ``Ts``.
"""

import lineargraph as lg

system = lg.System("two inertias through a gear")
system.torque_source("Ts", "w1", value=0.1)                          # N m
system.include(lg.components.gearbox(n=5.0,                          # input/output speed
                                     J1=0.01, B1=0.001,              # kg m^2, N m s/rad
                                     J2=0.2, B2=0.05),               # kg m^2, N m s/rad
               connect={"input": "w1"}, group="gearbox")
