"""Textbook: a mass-spring-damper pushed by a 1 N step force (lesson 02).

States ``U_m`` (velocity) and ``F_k`` (spring force); natural frequency
``sqrt(k/m)`` = 10 rad/s, damping ratio ``b/(2*sqrt(k*m))`` = 0.1.
"""

import lineargraph as lg

system = lg.System("mass-spring-damper")
system.force_source("F", "v", value=1.0)   # N
system.mass("m", "v", value=1.0)           # kg
system.spring("k", "v", value=100.0)       # N/m
system.damper("b", "v", value=2.0)         # N s/m
