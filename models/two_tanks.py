"""Textbook: two tanks joined by a pipe, filled by a constant inflow (lesson 06).

States the tank pressures ``P_C1`` and ``P_C2``; in steady state
``P_C2 = Rout*Qin`` and ``P_C1 = (R12 + Rout)*Qin``.
"""

import lineargraph as lg

system = lg.System("two tanks")
system.flow_source("Qin", "p1", value=1e-4)                 # m^3/s
system.fluid_capacitance("C1", "p1", value=1e-4)            # m^3/Pa
system.fluid_resistance("R12", "p1", "p2", value=1e5)       # Pa s/m^3
system.fluid_capacitance("C2", "p2", value=2e-4)            # m^3/Pa
system.fluid_resistance("Rout", "p2", value=2e5)            # Pa s/m^3
