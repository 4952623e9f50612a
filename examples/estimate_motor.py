"""Parameter estimation on the thesis models (issue 7).

1. Chapter 3: the DC motor, gear, rack and pinion.  A noisy, unevenly
   sampled step response (motor current ``i_L`` and rack velocity ``U_m``,
   12 V applied at t = 0, some samples lost) is simulated with the
   thesis' parameters and written to a CSV file; the motor's terminal
   resistance ``R``, torque constant ``Kt`` and the rack damping ``B`` are
   then fitted to it from a wrong initial guess.
2. Chapter 4: the growing element's friction, its viscous coefficient
   ``B3`` and its Coulomb force ``Fc`` (a constant force source, fitted
   like a parameter), from a noisy velocity trace ``U_m_ge`` of the
   complete robot.  Then a pair the data cannot separate (``B3`` and the
   tank's fluid resistance ``Rf``, which enter only as ``A^2 Rf + B3``),
   for which lineargraph warns.

Run: ``python examples/estimate_motor.py [output-folder]`` (a few seconds).
"""

import os
import sys
import tempfile
import warnings

import numpy as np

import lineargraph as lg
from lineargraph import estimation
from lineargraph.analysis.estimation import IdentifiabilityWarning

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = os.path.join(HERE, "..", "models")


def simulated_csv(model, t, noise, path, seed, gaps=0):
    """Simulate ``model`` (lineargraph.sim.driver), add noise and gaps, write a CSV."""
    rng = np.random.default_rng(seed)
    res = lg.simulate(model, float(t[-1]), t_eval=t, rtol=1e-10, atol=1e-12)
    data = {}
    for j, name in enumerate(res.outputs):
        col = res.y[:, j] + noise[name] * rng.standard_normal(t.size)
        if gaps:
            col[rng.choice(t.size, gaps, replace=False)] = np.nan
        data[name] = col
    estimation.write_measurements(path, t, data)
    return path


def report(title, fit, true):
    print(f"\n== {title}")
    print(fit.summary())
    for p, v in true.items():
        z = (fit.values[p] - v) / fit.stderr[p]
        print(f"  {p}: true {v:.6g}, estimate {fit.values[p]:.6g} ({z:+.2f} standard errors)")


def main(out=None):
    out = out or tempfile.mkdtemp(prefix="lineargraph-estimation-")
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(0)

    # -- chapter 3: R, Kt, B of the motor from a step response
    motor = lg.load_model(os.path.join(MODELS, "dc_motor_rack_pinion.py")).state_model(
        outputs=["i_L", "U_m"])
    t = np.sort(rng.uniform(0.0, 0.3, 200))
    t[0] = 0.0
    noise = {"i_L": 1.5, "U_m": 1e-3}  # A, m/s (1 % and 0.1 % of the peaks)
    csv_path = simulated_csv(motor, t, noise, os.path.join(out, "motor_step.csv"), 1, gaps=15)
    true = {p: motor.values[p] for p in ("R", "Kt", "B")}
    fit = estimation.estimate(motor, csv_path, ["R", "Kt", "B"], sigma=noise,
                              initial={"R": 0.12, "Kt": 0.01, "B": 0.35})
    report("chapter 3 motor: R, Kt, B from a noisy 12 V step response", fit, true)
    motor_fit = fit

    # -- chapter 4: the growing element's friction from its velocity trace
    robot = lg.load_model(os.path.join(MODELS, "eversion_robot.py")).state_model(
        outputs=["U_m_ge"])
    t = np.sort(rng.uniform(0.0, 0.06, 300))
    t[0] = 0.0
    csv_path = simulated_csv(robot, t, {"U_m_ge": 0.4}, os.path.join(out, "robot_velocity.csv"),
                             2)
    true = {"B3": robot.values["B3"], "Fc": robot.input_values["Fc"]}
    fit = estimation.estimate(robot, csv_path, ["B3", "Fc"], initial={"B3": 1e-3, "Fc": 8.0})
    report("chapter 4 growing element: friction B3 and Fc from the velocity U_m_ge", fit, true)
    robot_fit = fit

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", IdentifiabilityWarning)
        estimation.estimate(robot, csv_path, ["B3", "Rf"])
    print("\n== B3 together with Rf:")
    for w in caught:
        print(f"  {w.category.__name__}: {w.message}")
    return motor_fit, robot_fit, caught


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
