"""The velocity loop of thesis chapter 6, designed on the model (issue 7).

The thesis closes ``Vs = Kp*(r - U_m_ac)`` with ``Kp = 5e6`` tuned by
trial, and ends unsure whether its parameters are wrong "or the system
might need one more control signal for the pressure".  On the chapter-4
model (``models/eversion_robot.py``, thesis parameters):

1. the closed-loop poles against the proportional gain (root locus data):
   the loop stays stable for every gain, but the steady-state error of a
   P loop only falls as ``1/Kp``;
2. a PI design meeting a 50 ms settling time with at most 5 % overshoot,
   verified by the exact step response;
3. what a second control input, the tank pressure ``Ps``, changes: with
   ``Vs`` alone the steady-state gain matrix onto ``(U_m_ge, F_K)`` has
   rank 1 -- at 3 mm/s the spring is stretched by about -9 N whatever the
   controller does; with ``Vs`` and ``Ps`` it has rank 2, and
   ``Ps = (Fc + (A^2 Rf + B3) U)/A`` unloads the spring at the same speed.

Run: ``python examples/velocity_loop_design.py [output-folder]`` (a few
seconds; writes root_locus.png and pi_step.png).
"""

import os
import sys
import tempfile

import numpy as np

import lineargraph as lg
from lineargraph import analysis as an
from lineargraph import design

HERE = os.path.dirname(os.path.abspath(__file__))


def main(out=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = out or tempfile.mkdtemp(prefix="lineargraph-design-")
    os.makedirs(out, exist_ok=True)
    robot = lg.load_model(os.path.join(HERE, "..", "models", "eversion_robot.py")).state_model()
    print("open loop:\n" + an.modes(robot).table())

    # 1. root locus of the P loop Vs = Kp (r - U_m_ac)
    gains = np.logspace(0, 8, 161)
    rl = design.root_locus(robot, output="U_m_ac", source="Vs", gains=gains)
    print(f"\nP loop stable for every gain of the grid: {bool(rl.stable().all())} "
          f"({gains[0]:g} .. {gains[-1]:g} V/(m/s))")
    g0 = an.steady_state_gain(robot.with_outputs(["U_m_ac"]), inputs=["Vs"])[0, 0]
    for kp in (1e3, 5e6):
        print(f"  Kp = {kp:g}: steady-state error for a step of r: {1 / (1 + kp * g0):.3g} "
              "(fraction of r, before the disturbances Fc and Ps)")
    rl.plot()
    plt.savefig(os.path.join(out, "root_locus.png"), dpi=80)
    plt.close("all")

    # 2. PI design
    d = design.design_pi(robot, output="U_m_ac", source="Vs", settling_time=0.05, overshoot=5.0)
    print(f"\nPI design: Kp = {d.kp:.4g} V/(m/s), Ki = {d.ki:.4g} V/m: settling time "
          f"{d.settling_time * 1e3:.1f} ms, overshoot {d.overshoot:.2f} % "
          f"({d.feasible} grid points met the targets)")
    print("closed-loop poles: " + ", ".join(f"{p:.4g}" for p in d.poles))
    ax = d.response.plot().axes[0]
    ax.axhline(1.02, ls=":", c="k")
    ax.axhline(0.98, ls=":", c="k")
    plt.savefig(os.path.join(out, "pi_step.png"), dpi=80)
    plt.close("all")

    # 3. a second control input for the pressure
    one = design.input_authority(robot, ["Vs"], ["U_m_ge", "F_K"])
    two = design.input_authority(robot, ["Vs", "Ps"], ["U_m_ge", "F_K"])
    print(f"\nsteady-state gain onto (U_m_ge, F_K): Vs alone rank {one.rank}, Vs and Ps rank "
          f"{two.rank}")
    r1 = design.steady_state_inputs(robot, {"U_m_ge": 3e-3}, ["Vs"], report=["F_K"])
    r2 = design.steady_state_inputs(robot, {"U_m_ge": 3e-3, "F_K": 0.0}, ["Vs", "Ps"])
    print(f"  Vs alone for 3 mm/s: Vs = {r1['inputs']['Vs']:.4g} V, spring force "
          f"F_K = {r1['outputs']['F_K']:.4g} N (Ps held at 150 kPa)")
    print(f"  Vs and Ps for 3 mm/s and F_K = 0: Vs = {r2['inputs']['Vs']:.4g} V, "
          f"Ps = {r2['inputs']['Ps'] / 1e3:.4g} kPa")
    return rl, d, one, two, r1, r2


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
