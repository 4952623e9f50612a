"""Regenerate the thesis' figures 3.16-3.17, 4.9-4.11 and 6.1-6.2 from the
derived models, beside a line-by-line Python transcription of the thesis'
MATLAB code (with its errors, and with each error fixed in turn), so that
every difference in ``models/README.md`` is checked by a computation.

Usage::

    python examples/thesis_figures.py [OUTDIR]      # default out/

writes the PNG files and prints the comparison table (markdown).

The transcriptions (``thesis_*_rhs``) are *not* models: they reproduce what
the thesis' programs computed, errors included, to explain its figures.
The models are the derived ones (``models/*.py``).
"""

import os
import sys
import textwrap

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "models"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lineargraph as lg  # noqa: E402
from lineargraph.sim.driver import unit_of  # noqa: E402
import dc_motor_rack_pinion as ch3  # noqa: E402
import eversion_robot as ch4  # noqa: E402
import eversion_velocity_control as ch6  # noqa: E402

# the thesis' ode45 options, as its parameters_integration.m files set them
ODE45_3 = dict(reltol=1e-3, abstol=[1e-2, 1e-2], maxstep=1e-2, initstep=1e-3)  # chapter 3
ODE45_4 = dict(reltol=1e-3, abstol=[1e-5] * 4, maxstep=1e-2, initstep=1e-3)  # chapters 4, 6


class ODEResult:
    """What ``[t, y] = ode45(...)`` returns: ``t`` (k,), ``y`` (n, k)
    (transposed from MATLAB's k x n, as scipy's ``solve_ivp``)."""

    def __init__(self, t, y, n_steps, n_failed):
        self.t, self.y, self.n_steps, self.n_failed = t, y, n_steps, n_failed


# Dormand-Prince 5(4) tableau, error weights and the 4th-order continuous
# extension, as MATLAB's ode45.m and ntrp45.m tabulate them
_DP_C = np.array([1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_DP_A = [[1 / 5], [3 / 40, 9 / 40], [44 / 45, -56 / 15, 32 / 9],
         [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
         [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
         [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]]
_DP_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
_DP_BI = np.array([[1, -183 / 64, 37 / 12, -145 / 128], [0, 0, 0, 0],
                   [0, 1500 / 371, -1000 / 159, 1000 / 371], [0, -125 / 32, 125 / 12, -375 / 64],
                   [0, 9477 / 3392, -729 / 106, 25515 / 6784], [0, -11 / 7, 11 / 3, -55 / 28],
                   [0, 3 / 2, -4, 5 / 2]])


def ode45(f, tspan, y0, reltol=1e-3, abstol=1e-6, maxstep=None, initstep=None, refine=4):
    """MATLAB's ``ode45`` as ode45.m implements it, for the thesis' calls.

    Dormand-Prince 5(4) with MATLAB's error control, which is not scipy's:
    the error is the *maximum* over the components of
    ``|err_i| / max(|y_i|, |ynew_i|, abstol_i/reltol)``, compared with
    ``reltol`` (scipy's RK45 takes the root mean square of
    ``err_i / (atol + rtol*|y_i|)``, looser by up to sqrt(n)); a rejected
    step shrinks by ``max(0.1, 0.8*(reltol/err)^(1/5))`` (then halves), an
    accepted one grows by ``1/(1.25*(err/reltol)^(1/5))``, at most 5x, and
    not after a rejection; the last step is stretched when within 10% of
    the end.  ``t, y`` hold every step and, as MATLAB's default
    ``Refine = 4``, three interpolated points inside each step.

    Examples
    --------
    >>> r = ode45(lambda t, y: [-y[0]], [0.0, 1.0], [1.0])
    >>> bool(abs(r.y[0, -1] - np.exp(-1.0)) < 1e-3), float(r.t[-1])
    (True, 1.0)
    """
    t0, tf = float(tspan[0]), float(tspan[-1])
    y = np.array(y0, dtype=float)
    thr = np.broadcast_to(np.asarray(abstol, dtype=float) / reltol, y.shape)
    hmax = 0.1 * abs(tf - t0) if maxstep is None else float(maxstep)
    if initstep is None:  # ode45's ntrp-free initial step guess (odearguments / ode45.m)
        f0 = np.asarray(f(t0, y), dtype=float)
        rh = np.max(np.abs(f0) / np.maximum(np.abs(y), thr)) / (0.8 * reltol ** 0.2)
        absh = min(hmax, abs(tf - t0))
        if absh * rh > 1:
            absh = 1 / rh
    else:
        absh = min(hmax, float(initstep))
    t = t0
    K = np.zeros((7, y.size))
    K[0] = f(t, y)
    ts, ys = [t], [y.copy()]
    n_steps = n_failed = 0
    done = False
    while not done:
        hmin = 16 * np.spacing(t)
        absh = min(hmax, max(hmin, absh))
        h = absh
        if 1.1 * absh >= abs(tf - t):
            h = tf - t
            absh = abs(h)
            done = True
        nofailed = True
        while True:
            for i, (c, a) in enumerate(zip(_DP_C[:5], _DP_A[:5])):
                K[i + 1] = f(t + c * h, y + h * np.dot(a, K[:i + 1]))
            tnew = tf if done else t + h
            h = tnew - t
            ynew = y + h * np.dot(_DP_A[5], K[:6])
            K[6] = f(tnew, ynew)
            err = absh * np.max(np.abs(_DP_E @ K) / np.maximum(np.maximum(np.abs(y), np.abs(ynew)),
                                                             thr))
            if err <= reltol:
                break
            n_failed += 1
            if absh <= hmin:
                raise RuntimeError(f"ode45: step size below {hmin:g} at t={t:g}")
            absh = max(hmin, absh * max(0.1, 0.8 * (reltol / err) ** 0.2) if nofailed
                       else 0.5 * absh)
            nofailed = False
            h = absh
            done = False
        n_steps += 1
        for s_ in np.arange(1, refine) / refine:  # ntrp45 at t + h*[1/4 1/2 3/4]
            ts.append(t + s_ * h)
            ys.append(y + h * (K.T @ (_DP_BI @ (s_ ** np.arange(1, 5)))))
        ts.append(tnew)
        ys.append(ynew.copy())
        if nofailed:
            temp = 1.25 * (err / reltol) ** 0.2
            absh = absh / temp if temp > 0.2 else 5.0 * absh
        t, y = tnew, ynew
        K[0] = K[6]
    return ODEResult(np.array(ts), np.array(ys).T, n_steps, n_failed)


# ----------------------------------------------------- thesis transcriptions
def thesis_motor_rhs(fix_precedence=False):
    """motor.m's DCMOTOR: ``dydt1=(-R/L)*y1-(n*Kt/radius*L)*y2+Vs/L`` (sic:
    ``n*Kt/radius*L`` is ``n*Kt*L/radius``, eq. 3.83 has ``n*Kt/(rho*L)``)."""
    p = ch3.THESIS
    R, L, Kt, n, rho, Vs = p["R"], p["L"], p["Kt"], p["n"], p["rho"], p["Vs"]
    J1, J2, B1, B2, m, B = p["J1"], p["J2"], p["B1"], p["B2"], p["m"], p["B"]
    k12 = n * Kt / (rho * L) if fix_precedence else n * Kt / rho * L

    def f(t, y):
        y1, y2 = y
        d1 = (-R / L) * y1 - k12 * y2 + Vs / L
        d2 = ((n * Kt * rho) * y1 - (n ** 2 * B1 + B2 + rho ** 2 * B) * y2) / (
            rho ** 2 * m + n ** 2 * J1 + J2)
        return [d1, d2]

    return f


def thesis_whole_rhs(n, control=None, fix_dydt3=False, fix_B3=False, fix_friction=False):
    """whole_system.m (``control=None``) or active_channel_proportional_control.m
    (``control=(Kp, setpoint)``), transcribed with their errors.

    ``fix_dydt3``: divide by ``m_ac*rd^2 + J1*n^2 + J2`` (eq. 4.88) instead of
    ``/m_ac*(rd^2+J1*n^2+J2)`` (chapter 4) or ``/m_ac*rd^2*(J1*n^2+J2)``
    (chapter 6).  ``fix_B3``: ``B3 + Rf*A^2`` (piston flow ``Q = A*U``)
    instead of ``B3 + 1`` (eq. 4.89).  ``fix_friction``: the Coulomb force
    opposes the sliding velocity (``Fr = Fc*sign(y4)``) instead of
    ``-Fc*sign(ForceE - fr_static)``."""
    p = ch4.THESIS
    A, Rf, Ps, K, Fc = p["A"], p["Rf"], p["Ps"], p["K"], p["Fc"]
    fr_static, DUm = ch4.FR_STATIC, 1e-6
    R, L, Kt, rd = p["R"], p["L"], p["Kt"], p["rho"]
    J1, J2, B1, B2, B3, m_ge, m_ac = p["J1"], p["J2"], p["B1"], p["B2"], p["B3"], p["m_ge"], p["m_ac"]
    Us = p["Vs"]
    visc = B3 + Rf * A ** 2 if fix_B3 else B3 + 1

    def f(t, y):
        y1, y2, y3, y4 = y
        V = Us if control is None else control[0] * (control[1] - y3)
        ForceE = Ps * A + y2
        if -DUm < y4 < DUm:
            y4 = 0.0
            Fr = ForceE if ForceE < fr_static else fr_static * np.sign(ForceE)
        else:
            Fr = Fc * np.sign(y4) if fix_friction else -Fc * np.sign(ForceE - fr_static)
        d1 = (V - R * y1 - Kt * n * (1 / rd) * y3) / L
        d2 = -K * (y4 - y3)
        num = rd * n * Kt * y1 - y3 * (B1 * n ** 2 + B2) - y2 * rd ** 2
        if fix_dydt3:
            d3 = num / (m_ac * rd ** 2 + J1 * n ** 2 + J2)
        elif control is None:
            d3 = num / m_ac * (rd ** 2 + J1 * n ** 2 + J2)
        else:
            d3 = num / m_ac * rd ** 2 * (J1 * n ** 2 + J2)
        d4 = (y2 - y4 * visc - Fr + Ps * A) / m_ge
        return [d1, d2, d3, d4]

    return f


def _fmt_eigs(system):
    """The eigenvalues of the linear state model, 4 digits, upper half plane only."""
    m = system.state_model()
    A = np.array(m.A.subs({sp.Symbol(k): v for k, v in m.values.items()}), dtype=float)
    lam = [z for z in np.linalg.eigvals(A) if z.imag >= 0]
    return ", ".join(f"{z.real:.4g}" + (f" +- {z.imag:.4g}j" if z.imag else "") for z in lam)


def run_thesis(f, t_end, n_states, opts):
    """``ode45(f, [0 t_end], zeros, odeset(opts))`` as the thesis' scripts call it."""
    return ode45(f, [0.0, t_end], [0.0] * n_states, **opts)


def run_scipy_rk45(f, t_end, n_states, opts):
    """The same call under scipy's RK45 with the same tolerances (its RMS error
    norm is looser than ode45's maximum norm): how this script ran the
    programs before, kept to show that their end values depend on the solver."""
    return solve_ivp(f, [0, t_end], [0.0] * n_states, method="RK45", rtol=opts["reltol"],
                     atol=opts["abstol"], max_step=opts["maxstep"], first_step=opts["initstep"])


# ------------------------------------------------------------------ figures
def _fig_number(fname):
    """'fig4_9_complete_system.png' -> '4.9'."""
    a, b = fname.split("_")[:2]
    return f"{a[3:]}.{b}"


#: What each figure draws, by file name, filled by ``_save``: ``axes``, one
#: dict per axis (``ylabel``, ``yscale``, ``ylim`` and ``lines``, label ->
#: ``(x, y)``), and ``texts``, the figure's own texts (the note), so that a
#: test reads what a reader of the figure sees.
DRAWN = {}


def _drawn(fig):
    """``fig`` as ``DRAWN`` records it."""
    axes = []
    for ax in fig.axes:
        lines = {ln.get_label(): (np.asarray(ln.get_xdata(), dtype=float),
                                  np.asarray(ln.get_ydata(), dtype=float))
                 for ln in ax.get_lines()}
        axes.append(dict(ylabel=ax.get_ylabel(), yscale=ax.get_yscale(),
                         ylim=tuple(ax.get_ylim()), lines=lines))
    return dict(axes=axes, texts=[t.get_text() for t in fig.texts])


def _save(fig, outdir, name, note=None):
    """Write ``fig`` as ``outdir/name`` (PNG, 110 dpi) and close it.

    ``note`` (a sentence or two) is written under the axes, in words, what
    the figure shows.  What the figure draws is kept in ``DRAWN[name]``.
    """
    rect = (0, 0, 1, 1)
    if note:
        text = textwrap.fill(note, width=int(15 * fig.get_figwidth()))
        fig.text(0.5, 0.01, text, ha="center", va="bottom", fontsize=8,
                 bbox=dict(boxstyle="round", facecolor="#f4f4f4", edgecolor="#999999"))
        rect = (0, (0.16 * (text.count("\n") + 1) + 0.2) / fig.get_figheight(), 1, 1)
    fig.tight_layout(rect=rect)
    DRAWN[name] = _drawn(fig)
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _zoom(ax, t, y, t_from):
    """Set ``ax``'s y range to what ``y`` does after ``t_from`` (the steady
    part), with a margin, and say on the axis what is off scale."""
    # the samples after t_from, and the line's value at t_from (it is drawn from there)
    late = [np.append(np.asarray(v)[np.asarray(tt) >= t_from], np.interp(t_from, tt, v))
            for tt, v in zip(t, y)]
    lo = min(float(np.min(v)) for v in late)
    hi = max(float(np.max(v)) for v in late)
    # at least +-2% of the level, so that a solver's last digits do not fill the axis
    half = max(0.575 * (hi - lo), 0.02 * max(abs(lo), abs(hi)), 1e-12)
    mid = 0.5 * (lo + hi)
    ax.set_ylim(mid - half, mid + half)
    ax.ticklabel_format(axis="y", useOffset=False)
    peak = max(float(np.max(np.abs(v))) for v in y)
    if peak > max(abs(mid - half), abs(mid + half)):
        ax.text(0.99, 0.95, f"transient to |{peak:.3g}| off scale", transform=ax.transAxes,
                ha="right", va="top", fontsize=7, color="0.35")


def chapter3(outdir):
    s = ch3.build("thesis")
    s.keep_in_tree = ["m"]  # U_m as the state, as in the thesis
    r = lg.simulate(s, 1.0)
    th = run_thesis(thesis_motor_rhs(), 1.0, 2, ODE45_3)
    fx = run_thesis(thesis_motor_rhs(fix_precedence=True), 1.0, 2, ODE45_3)
    rc = lg.simulate(ch3.build("corrected"), 1.0)
    files = []
    # the thesis' y(:,k) in the unit it really has (its labels are swapped)
    thesis_var = {0: "i_L", 1: "U_m"}
    for name, var, thesis_row, label in (("fig3_16_current.png", "i_L", 1, "current [A]"),
                                         ("fig3_17_velocity.png", "U_m", 0,
                                          "linear velocity [m/s]")):
        # two panels, each in its own unit: on one axis the thesis' curve (in
        # the other unit) flattens the derived one
        tv = thesis_var[thesis_row]
        fig, (ax, axt) = plt.subplots(2, 1, sharex=True, figsize=(7, 4.8))
        ax.plot(r.t, r[var], label=f"derived model: {var}")
        ax.set_ylabel(f"{var} [{unit_of(var)}]")
        ax.set_title(f"Fig. {_fig_number(name)}: {label}")
        axt.plot(th.t, th.y[thesis_row], "--", color="C1",
                 label=f"thesis code: y(:,{thesis_row + 1}) = {tv}, plotted as '{label}'")
        axt.set_ylabel(f"{tv} [{unit_of(tv)}]")
        axt.set_xlabel("t [s]")
        for a in (ax, axt):
            a.legend(fontsize=8, loc="lower right")
            a.grid(alpha=0.3)
        files.append(_save(fig, outdir, name, note=(
            f"The thesis' figure draws y(:,{thesis_row + 1}), which is {tv} "
            f"({th.y[thesis_row, -1]:.4g} {unit_of(tv)} at 1 s), labelled '{label}'; "
            f"the derived {var} is {r[var][-1]:.4g} {unit_of(var)}.")))
    rows = [
        ("3.16", "current", "~1 A", f"i_L = {r['i_L'][-1]:.4g} A, U_m = {r['U_m'][-1]:.4g} m/s",
         f"thesis code y(:,2) = U_m = {th.y[1, -1]:.4g} m/s: the plot labels are swapped "
         "(y(:,1) is i_L, y(:,2) is U_m); the '1 A' is the rack velocity in m/s"),
        ("3.17", "linear velocity", "~150 m/s", f"U_m = {r['U_m'][-1]:.4g} m/s",
         f"thesis code y(:,1) = i_L = {th.y[0, -1]:.4g} A = Vs/R = {12 / 0.0788:.4g} A: "
         "labels swapped, and `n*Kt/radius*L` (= n*Kt*L/rho) removes the back-EMF from "
         f"di_L/dt (eq. 3.83 has n*Kt/(rho*L)); with it fixed the code gives "
         f"i_L = {fx.y[0, -1]:.4g} A, U_m = {fx.y[1, -1]:.4g} m/s like the model"),
        ("3.16-17", "B1 (rpm*60)", "-", f"corrected set: i_L = {rc.branch('i_L')[-1]:.5g} A, U_m = {rc.branch('U_m')[-1]:.5g} m/s (thesis set: {r['i_L'][-1]:.5g} A, {r['U_m'][-1]:.5g} m/s)",
         "w_nl = 8130*2*pi*60 should be 8130*2*pi/60 rad/s: B1 3600x too small, but B1 "
         "(5e-6 corrected) is negligible beside B2 = 0.1, so the figures do not change"),
    ]
    return files, rows


def chapter4(outdir):
    s = ch4.build("thesis")
    r = lg.simulate(s, 5.0)
    th = run_thesis(thesis_whole_rhs(ch4.THESIS["n"]), 5.0, 4, ODE45_4)
    names = ["i_L", "F_K", "U_m_ac", "U_m_ge"]  # the thesis' order y(:,1..4)
    # 4.10: the first 0.1 s on a dense grid ending at 0.1 s (the solver's own
    # steps stop short of it), beside the thesis' program run on [0 0.1]
    r10 = lg.simulate(s, 0.1, n_points=2001)
    th10 = run_thesis(thesis_whole_rhs(ch4.THESIS["n"]), 0.1, 4, ODE45_4)
    files = []
    for fname, rr, tt in (("fig4_9_complete_system.png", r, th),
                          ("fig4_10_first_0.1s.png", r10, th10)):
        fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 8))
        for k, (ax, n) in enumerate(zip(axes, names)):
            ax.plot(rr.t, rr[n], label="derived model (stick-slip)")
            ax.plot(tt.t, tt.y[k], "--", lw=0.8, label="thesis code")
            ax.set_ylabel(f"{n} [{unit_of(n)}]")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        if rr is r10:  # the zoom ends where its grid does (4.9 keeps the margins: the start's
            axes[-1].set_xlim(0.0, rr.t[-1])  # spike would sit on the axis)
        fig.suptitle(f"Fig. {_fig_number(fname)}: complete system, Vs = 5 V")
        files.append(_save(fig, outdir, fname))
    # 4.11: the active channel (mm/s) and the growing element (m/s) on panels of their own
    fig, (ax_ac, ax_ge) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    ax_ac.plot(r.t, r["U_m_ac"], label="U_m_ac (derived)")
    ax_ac.plot(th.t, th.y[2], "--", lw=0.8, label="U_m_ac (thesis code)")
    ax_ac.set_ylabel(f"U_m_ac [{unit_of('U_m_ac')}]")
    ax_ge.plot(r.t, r["U_m_ge"], color="C2", label="U_m_ge (derived, sticks and slips)")
    ax_ge.plot(th.t, th.y[3], "--", color="C3", lw=0.8, label="U_m_ge (thesis code)")
    ax_ge.set_ylabel(f"U_m_ge [{unit_of('U_m_ge')}]")
    ax_ge.set_xlabel("t [s]")
    ax_ac.set_title("Fig. 4.11: velocities of active channel and growing element")
    for ax in (ax_ac, ax_ge):
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    k_pk = int(np.argmax(r["U_m_ge"]))
    files.append(_save(fig, outdir, "fig4_11_velocities.png", note=(
        f"The active channel settles near {np.mean(r['U_m_ac'][r.t > 2.0]) * 1e3:.2g} mm/s. "
        f"The growing element shoots to {r['U_m_ge'][k_pk]:.3g} m/s at "
        f"t = {r.t[k_pk] * 1e3:.2g} ms (the tank force on its 0.1 g mass before the spring "
        "catches it), then sticks until the spring's pull breaks it away: each spike is a "
        "slip.")))
    # whole stick-slip cycles: from the second breakaway to the last one
    brk = [t for t, lab in r.events if "breaks away" in lab]
    t0, t1 = brk[1], brk[-1]
    cyc = (r.t >= t0) & (r.t <= t1)
    FK = r["F_K"][cyc]
    U_ge, U_ac = r["U_m_ge"][cyc], r["U_m_ac"][cyc]
    mean_v = np.trapezoid(U_ge, r.t[cyc]) / (t1 - t0)
    mean_ac = np.trapezoid(U_ac, r.t[cyc]) / (t1 - t0)
    fx = run_thesis(thesis_whole_rhs(ch4.THESIS["n"], fix_dydt3=True, fix_B3=True), 5.0, 4,
                    ODE45_4)
    fs = run_thesis(thesis_whole_rhs(ch4.THESIS["n"], fix_friction=True), 5.0, 4, ODE45_4)
    in_band = int(np.sum(np.abs(th.y[3][1:]) < 1e-6))
    rows = [
        ("4.9", "current", "a little over 20 A", f"i_L = {r['i_L'][-1]:.4g} A",
         f"thesis code: {th.y[0, -1]:.4g} A; the same steady state: the errors of dydt3 "
         "(`/m_ac*(rd^2+J1*n^2+J2)`, eq. 4.88 divides by m_ac*rho^2+J1*n^2+J2) change the "
         "transient only"),
        ("4.9", "spring force", "about -10 N",
         f"F_K between {FK.min():.4g} and {FK.max():.4g} N (stick-slip cycles, period "
         f"{np.mean(np.diff(brk[1:])):.3g} s)",
         f"thesis code {th.y[1, -1]:.4g} N, steady sliding: ode45 steps over its band "
         f"abs(U) < DUm = 1e-6 m/s ({in_band} samples inside it in 5 s), so the growing "
         "element never sticks (with the friction sign fixed too: "
         f"{fs.y[1, -1]:.4g} N). With Fs = 12.999 > Fc = 11.999 the spring-driven element "
         "sticks and slips: it breaks away at F_K = Fs - A*Ps = -8.2 N and stops near -10.2 N "
         "(an overshoot of 2*(Fs - Fc) = 2 N)"),
        ("4.9/4.11", "velocities", "5e-3 m/s",
         f"mean over whole cycles: U_m_ac = {mean_ac:.4g}, U_m_ge = {mean_v:.4g} m/s",
         f"thesis code {th.y[2, -1]:.4g} / {th.y[3, -1]:.4g} m/s: the thesis' program "
         "gives 4.1e-3 m/s like the model, not the 5e-3 of the text"),
        ("4.9", "(B3+1)", "-", f"B3 + Rf*A^2 = {ch4.THESIS['B3'] + ch4.THESIS['Rf'] * ch4.THESIS['A'] ** 2:.4g} N*s/m",
         "eq. 4.89 writes P_Rf*A = U*(1) instead of Rf*A^2*U (it used Q = U/A, eq. 4.20: "
         "dimensionally wrong; Q = A*U); the piston damping Rf*A^2 is 5.2e-3, not 1 N*s/m: "
         f"fixing it and dydt3 in the code gives U = {fx.y[2, -1]:.4g} m/s (negligible here)"),
        ("4.9", "friction sign", "-", f"{r.n_events} stick/slip events in 5 s, {r.n_steps} steps",
         "whole_system.m: Fr = -Fc*sign(ForceE - fr_static) is subtracted, so while "
         "ForceE > fr_static the 'friction' pushes forward (+Fc); here it opposes the "
         "sliding velocity"),
    ]
    return files, rows, r


def chapter6(outdir):
    r = lg.simulate(ch6.thesis_loop(), 1.0)
    th = run_thesis(thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT)), 1.0, 4,
                    ODE45_4)
    fx = run_thesis(thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT),
                                     fix_dydt3=True), 1.0, 4, ODE45_4)
    # the same program under scipy's RK45 (RMS error norm), as this script ran it before
    th_scipy = run_scipy_rk45(thesis_whole_rhs(50.0, control=(ch6.KP_THESIS, ch6.SETPOINT)), 1.0,
                              4, ODE45_4).y[0, -1]
    err_th = ch6.SETPOINT - th.y[2]
    late_th = th.t > 0.8
    t_stop = [t for t, lab in r.events if "stops" in lab][0]
    e_ac, e_ge = r["e_Vs"][-1], ch6.SETPOINT - r["U_m_ge"][-1]
    # 6.1: |error| of both channels on one log axis, where 2e-5 and 3e-3 m/s both read
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6.5))
    floor = 1e-9  # |error| is drawn from here (a log axis has no 0)
    for y, style, lab in ((r["e_Vs"], dict(color="C0"), "active channel, derived model"),
                          (err_th, dict(color="C1", ls="--", lw=0.8),
                           "active channel, thesis code"),
                          (ch6.SETPOINT - r["U_m_ge"], dict(color="C2"),
                           "growing element, derived model"),
                          (ch6.SETPOINT - th.y[3], dict(color="C3", ls="--", lw=0.8),
                           "growing element, thesis code")):
        t_ = r.t if "derived" in lab else th.t
        axes[0].plot(t_, np.maximum(np.abs(y), floor), label=lab, **style)
    axes[0].set_yscale("log")
    axes[0].set_ylim(1e-7, 1e2)
    axes[0].set_ylabel("|error of velocity| [m/s]")
    axes[0].legend(fontsize=7, loc="upper right", ncol=2)
    axes[1].plot(r.t, r["Vs"])
    axes[1].plot(th.t, ch6.KP_THESIS * err_th, "--", lw=0.8)
    axes[1].set_ylabel("control Vs [V]")
    axes[1].set_yscale("symlog", linthresh=100)
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("Fig. 6.1: P control (Kp = 5e6), errors and control signal")
    files = [_save(fig, outdir, "fig6_1_errors_control.png", note=(
        f"The active channel's error settles at {e_ac:.3g} m/s (= Vs/Kp, Vs = "
        f"{r['Vs'][-1]:.3g} V). The growing element stops at t = {t_stop * 1e3:.2g} ms and "
        f"stays stuck, so its error is the whole set point, {e_ge:.3g} m/s; in the thesis' "
        "code it never sticks and follows the channel.")),
    ]
    # 6.2: the whole run (left) and the steady part zoomed (right)
    t_zoom = 0.2
    fig, axes = plt.subplots(4, 2, sharex="col", figsize=(11, 8))
    for k, n in enumerate(["i_L", "F_K", "U_m_ac", "U_m_ge"]):
        for ax in axes[k]:
            ax.plot(r.t, r[n], label="derived model", zorder=3)
            ax.plot(th.t, th.y[k], "--", lw=0.8, label="thesis code")
            ax.set_ylabel(f"{n} [{unit_of(n)}]")
            ax.grid(alpha=0.3)
        axes[k, 1].set_xlim(t_zoom, r.t[-1])
        _zoom(axes[k, 1], [r.t, th.t], [r[n], th.y[k]], t_zoom)
    axes[0, 0].legend(fontsize=8)
    axes[0, 0].set_title("whole run")
    axes[0, 1].set_title(f"t >= {t_zoom:g} s, zoomed on the steady part")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("Fig. 6.2: closed loop, current, spring force, velocities")
    files.append(_save(fig, outdir, "fig6_2_closed_loop.png", note=(
        f"Steady current {r['i_L'][-1]:.3g} A. The growing element is at rest after "
        f"{t_stop * 1e3:.2g} ms (U_m_ge = {r['U_m_ge'][-1]:.3g} m/s) while the spring force "
        "ramps; in the thesis' code it slides with the channel at a constant spring force.")))
    # the PI loop, saturated at 12 V, on both parameter sets, with the growing element
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 6.5))
    pis = {}
    for name in ("thesis", "feasible"):
        rp = lg.simulate(ch6.pi_loop(name), 3.0)
        pis[name] = rp
        lab = f"set '{name}' (n={ch6.PARAMETER_SETS[name]['n']:g})"
        axes[0].plot(rp.t, rp["U_m_ac"], label=f"PI, 12 V limit, {lab}")
        axes[1].plot(rp.t, rp["U_m_ge"], label=lab)
        axes[2].plot(rp.t, rp["Vs"])
    axes[0].axhline(ch6.SETPOINT, color="k", lw=0.6, ls=":")
    axes[0].set_ylabel("U_m_ac [m/s]")
    axes[1].set_ylabel("U_m_ge [m/s]")
    axes[1].set_ylim(axes[0].get_ylim())  # the channel's scale: a stuck element reads as 0
    ge_peak = max(float(np.max(p["U_m_ge"])) for p in pis.values())
    ge_stop = max([t for t, lab in p.events if "stops" in lab][0] for p in pis.values())
    axes[1].text(0.99, 0.95, f"first {ge_stop * 1e3:.2g} ms: a spike to {ge_peak:.3g} m/s, "
                 "off scale", transform=axes[1].transAxes, ha="right", va="top", fontsize=7,
                 color="0.35")
    axes[2].set_ylabel("Vs [V]")
    axes[2].set_xlabel("t [s]")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("PI velocity control with actuator saturation")
    files.append(_save(fig, outdir, "pi_saturated_loops.png", note=(
        "With 12 V the thesis' gear (n = 50) holds the channel at "
        f"{pis['thesis']['U_m_ac'][-1]:.2g} m/s; chapter 4's gear reaches the 3 mm/s set "
        "point. In both the growing element stops after its first millisecond and stays "
        f"stuck for the {pis['thesis'].t[-1]:g} s (the loop controls only the channel).")))
    V, i = ch6.required_voltage(ch6.CHAPTER6)
    net_stop = ch4.THESIS["A"] * ch4.THESIS["Ps"] + np.interp(t_stop, r.t, r["F_K"])
    rows = [
        ("6.2", "current", "2.4 A", f"i_L = {r['i_L'][-1]:.4g} A",
         f"thesis code (ode45 as MATLAB runs it) at 1 s: {th.y[0, -1]:.4g} A, but it wanders "
         f"between {th.y[0][late_th].min():.3g} and {th.y[0][late_th].max():.3g} A after 0.8 s "
         f"(mean {np.mean(th.y[0][late_th]):.3g} A): at reltol 1e-3 ode45 does not resolve the "
         "loop's lightly damped modes (eigenvalues "
         f"{_fmt_eigs(ch6.thesis_loop())} 1/s; scipy's RK45, whose error norm is the RMS and "
         f"not the maximum, ends the same program at {th_scipy:.4g} A); the loop is fast but "
         "not stiff at the start: the default run begins with "
         f"{r.method_choices[0]['method']} and "
         + (f"switches to {r.method_choices[-1]['method']} at "
            f"{r.method_choices[-1]['t']:.2g} s, when the explicit steps are held by the "
            "oscillation's stability "
            if len(r.method_choices) > 1 else "keeps it ")
         + f"({r.n_steps} steps in all, the package's default tolerances); dydt3's `/m_ac*rd^2*(J1*n^2+J2)` (eq. 4.88 divides by "
         "m_ac*rho^2+J1*n^2+J2) changes the transient, not the steady state (fixed: mean "
         f"{np.mean(fx.y[0][fx.t > 0.8]):.3g} A)"),
        ("6.1", "error of U_m_ac", "2.2425e-5 m/s", f"e = {r['e_Vs'][-1]:.4g} m/s",
         f"thesis code {err_th[-1]:.4g} m/s; both are Vs/Kp = {r['Vs'][-1]:.4g} V / 5e6 = "
         f"{r['Vs'][-1] / 5e6:.4g}: "
         f"the back-EMF constant n*Kt/rho = {ch6.back_emf_constant(ch6.CHAPTER6):.4g} V/(m/s) "
         "needs 113 V for 3 mm/s"),
        ("6.1", "error of U_m_ge", "2.243e-5 m/s",
         f"e_ge = {ch6.SETPOINT - r['U_m_ge'][-1]:.4g} m/s: the growing element stays stuck "
         f"(U_m_ge = {r['U_m_ge'][-1]:.3g} m/s)",
         f"thesis code {ch6.SETPOINT - th.y[3, -1]:.4g} m/s: in the program the growing element "
         "never sticks (its friction pushes forward while ForceE > fr_static and ode45 steps "
         "over the band), so it slides with the active channel. Here it stops at "
         f"t = {t_stop * 1e3:.3g} ms with A*Ps + F_K = {net_stop:.3g} N, which grows at "
         f"K*U_m_ac = {ch4.THESIS['K'] * ch6.SETPOINT:.3g} N/s and would reach the breakaway "
         f"limit Fs = {ch4.FR_STATIC:.5g} N only at t = "
         f"{t_stop + (ch4.FR_STATIC - net_stop) / (ch4.THESIS['K'] * ch6.SETPOINT):.3g} s: the "
         "loop, which controls only U_m_ac, leaves it at rest for the whole run"),
        ("6.1", "control signal", "(not stated)", f"Vs = {r['Vs'][-1]:.4g} V",
         "ten times the motor's 12 V: unrealisable; with a 12 V limit the PI loop "
         f"saturates and the channel reaches only {pis['thesis']['U_m_ac'][-1]:.3g} m/s"),
        ("-", "PI, feasible set n=1/200", "-",
         f"U_m_ac = {pis['feasible']['U_m_ac'][-1]:.5g} m/s, Vs = {pis['feasible']['Vs'][-1]:.3g} V",
         "chapter 4's gear ratio: 3 mm/s needs "
         f"{ch6.required_voltage(ch6.FEASIBLE)[0]:.3g} V; the PI loop reaches it within "
         "the 12 V limit (no steady-state error against constant loads; the residual "
         f"{ch6.SETPOINT - pis['feasible']['U_m_ac'][-1]:.2g} m/s is the lag behind the spring "
         "force that ramps at K*U while the growing element sticks)"),
    ]
    return files, rows


def table(rows):
    out = ["| fig. | quantity | thesis reports | derived model | reason for the difference |",
           "| --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append("| " + " | ".join(r) + " |")
    return "\n".join(out)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    outdir = argv[0] if argv else "out"
    os.makedirs(outdir, exist_ok=True)
    f3, r3 = chapter3(outdir)
    f4, r4, _ = chapter4(outdir)
    f6, r6 = chapter6(outdir)
    for f in f3 + f4 + f6:
        print("wrote", f)
    print()
    print(table(r3 + r4 + r6))
    return 0


if __name__ == "__main__":
    sys.exit(main())
