"""Thesis chapter 6: velocity control of the active channel (figs. 6.1-6.2).

The plant is the complete system of chapter 4 (``models/eversion_robot.py``,
with its Coulomb/static friction on the growing element) with the
chapter-6 ``parameters.m`` values: the same as chapter 4 except the gear
ratio ``n = 50`` (chapter 4: ``n = 1/200``).  The source voltage ``Vs`` is
the control signal, from the error of the active channel's velocity
``U_m_ac`` against the setpoint 3 mm/s.

``thesis_loop(parameter_set)``
    The loop as the thesis wrote it: proportional, ``Kp = 5e6`` V/(m/s),
    no actuator limit.  One line: ``lg.controllers.p(plant, output="U_m_ac",
    source="Vs", setpoint=3e-3, Kp=5e6)``.
``pi_loop(parameter_set)``
    A PI loop saturated at the motor's nominal 12 V (with back-calculation
    anti-windup).

What the parameters allow: the back-EMF constant seen from the active
channel is ``n*Kt/rho``; with the chapter-6 values that is
``50*1.5/2e-3 = 37500`` V/(m/s), so 3 mm/s needs ``112.5`` V of back-EMF
alone (:func:`required_voltage`: about 113 V with the resistive drop).
The thesis' P loop gets there only because its "voltage" is unlimited:
``Kp*e = 113`` V leaves the error ``113/5e6 = 2.25e-5`` m/s the thesis
reports (2.2425e-5).  Saturated at 12 V the channel cannot exceed about
``12/37500 = 3.2e-4`` m/s.  The parameter set ``feasible`` uses chapter 4's
gear ratio ``n = 1/200`` (back-EMF constant 3.75 V/(m/s), about 3.5 V needed),
on which the PI loop reaches 3 mm/s.  ``corrected`` is ``thesis`` with the
J1, J2 unit fix of chapter 4 (it does not change the back-EMF argument).

``build(parameter_set)`` returns the plant System (so ``lineargraph
equations`` works on this file as on any model).  ``SIMULATE =
"thesis_loop"``: what this file says to simulate is the chapter-6 loop as
the thesis ran it (``lineargraph.core.io.load_simulation(this file,
parameter_set)`` returns ``thesis_loop(parameter_set)``).
"""

import os
import sys

import lineargraph as lg

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import eversion_robot as _ch4  # noqa: E402

CHAPTER6 = dict(_ch4.THESIS)
CHAPTER6["n"] = 50.0  # chapter-6 parameters.m: n=50

CORRECTED = dict(_ch4.CORRECTED)  # J1, J2 in kg*m^2 (see eversion_robot.py)
CORRECTED["n"] = 50.0

FEASIBLE = dict(CHAPTER6)
FEASIBLE["n"] = 1 / 200  # chapter 4's gear ratio: 3 mm/s needs about 3.5 V

PARAMETER_SETS = {"thesis": CHAPTER6, "corrected": CORRECTED, "feasible": FEASIBLE}

KP_THESIS = 5e6  # V/(m/s), 'Kp1=5000000'
SETPOINT = 3e-3  # m/s, 'y4_des = 3*10^(-3)'
V_MAX = 12.0  # V, the motor's nominal voltage
PI_GAINS = {"Kp": 1000.0, "Ki": 1e5, "Tt": 0.01}  # V/(m/s), V/m, s

# the system `lineargraph simulate` integrates for this file (lineargraph.core.io.load_simulation)
SIMULATE = "thesis_loop"


def build(parameter_set="thesis"):
    """The plant (chapter-4 system with friction) with the named values."""
    values = PARAMETER_SETS[parameter_set] if isinstance(parameter_set, str) else parameter_set
    s = _ch4.build(values)
    s.graph.graph["name"] = "Eversion robot, chapter-6 plant"
    return s


def thesis_loop(parameter_set="thesis"):
    """The thesis' proportional loop (Kp = 5e6, setpoint 3 mm/s, no limit)."""
    return lg.controllers.p(build(parameter_set), output="U_m_ac", source="Vs", setpoint=SETPOINT,
                        Kp=KP_THESIS)


def pi_loop(parameter_set="feasible", limit=V_MAX):
    """PI loop on the active channel's velocity, saturated at +-``limit`` V."""
    return lg.controllers.pi(build(parameter_set), output="U_m_ac", source="Vs", setpoint=SETPOINT,
                         Kp=PI_GAINS["Kp"], Ki=PI_GAINS["Ki"], Tt=PI_GAINS["Tt"],
                         limits=(-limit, limit))


def back_emf_constant(values):
    """``n*Kt/rho``, V per m/s of active-channel velocity."""
    return values["n"] * values["Kt"] / values["rho"]


def required_voltage(values, v=SETPOINT):
    """Steady-state source voltage (and current) for the active channel and
    the growing element sliding together at ``v``: from the derived state
    equations at rest (``dx/dt = 0``, ``U_m_ac = U_m_ge = v``)."""
    A, Ps, Fc = values["A"], values["Ps"], values["Fc"]
    FK = Fc - A * Ps + (values["B3"] + A ** 2 * values["Rf"]) * v
    n, Kt, rho = values["n"], values["Kt"], values["rho"]
    i = ((values["B1"] * n ** 2 + values["B2"]) * v + FK * rho ** 2) / (rho * n * Kt)
    return values["R"] * i + back_emf_constant(values) * v, i


if __name__ == "__main__":
    for name, vals in PARAMETER_SETS.items():
        V, i = required_voltage(vals)
        print(f"{name}: n*Kt/rho = {back_emf_constant(vals):.6g} V/(m/s); 3 mm/s needs "
              f"{V:.4g} V at {i:.4g} A")
    print(thesis_loop().state_model())
