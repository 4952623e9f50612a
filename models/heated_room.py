"""Textbook: a heater in a room that loses heat to the outside air (lesson 06).

States the heater's and the room's temperatures ``Theta_Ch`` and
``Theta_Cr`` (K); the outside air is a temperature source ``T0`` of
278.15 K (5 degC) and the heater gives ``q`` = 1 kW.  A simulation starts
from 0 K unless ``x0`` says otherwise.
"""

import lineargraph as lg

system = lg.System("heated room")
system.heat_source("q", "th1", value=1000.0)                      # W
system.thermal_capacitance("Ch", "th1", value=500.0)              # J/K
system.thermal_resistance("Rw", "th1", "th2", value=0.05)         # K/W
system.thermal_capacitance("Cr", "th2", value=5e4)                # J/K
system.thermal_resistance("Ro", "th2", "th0", value=0.01)         # K/W
system.temperature_source("T0", "th0", value=278.15)              # K
