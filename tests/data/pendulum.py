"""A pendulum and a Duffing oscillator: nonlinear storage, a tracked
angle and a modulated transformer (issue 17; docs/howto/nonlinear.md).

``pendulum``: the bob's inertia ``J = m L^2`` on the pivot, its angle
``theta`` tracked, a modulated transformer from the pivot's angular
velocity to the bob's vertical velocity (ratio ``L*sin(theta)``) and
gravity as a force source on the vertical port.  ``duffing``: a mass on a
hardening spring ``F = k1*x + k3*x**3`` with a damper, driven by
``F0*cos(w*t)``.
"""

import lineargraph as lg

PARAMETER_SETS = {
    "pendulum": {"m": 0.7, "L": 0.9, "g": 9.81},
    "duffing": {"m": 1.5, "c": 0.3, "k1": 2.0, "k3": 0.8},
}


def build(parameter_set="pendulum"):
    v = PARAMETER_SETS[parameter_set]
    if parameter_set == "pendulum":
        s = lg.System("pendulum")
        s.inertia("J", "w", value=v["m"] * v["L"] ** 2)
        s.track("theta", of="J")
        s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
        s.set_values(L=v["L"])
        s.force_source("Fg", "y", value=-v["m"] * v["g"])
        return s
    s = lg.System("Duffing oscillator")
    s.force_source("F", "x", value="1.2*cos(1.3*t)")
    s.mass("m", "x", value=v["m"])
    s.damper("c", "x", value=v["c"])
    s.nonlinear_spring("k", "x", force="k1*x + k3*x**3", values={"k1": v["k1"], "k3": v["k3"]})
    return s
