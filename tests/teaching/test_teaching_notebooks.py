"""The lessons of examples/: stored without outputs, written with the
package's public API only, executed top to bottom here (nbclient, a kernel
running this checkout), and the numbers they show checked against
references computed independently in this file (hand-derived state
matrices, analytic formulas, hand-written steady states).

Each lesson is executed once; a last cell, added here and not stored in the
notebook, prints the lesson's variables as JSON (``PROBES``).  The
documentation build (``tests/test_docs.py``) executes the lessons as well.
"""

import ast
import functools
import json
import os
import re
import sys

import nbformat
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "examples")
NOTEBOOKS = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".ipynb"))

#: The course, in its order: lessons 1-7 without the thesis, 8-10 the capstone.
COURSE = ["01_rlc_circuit.ipynb", "02_mechanics.ipynb", "03_your_own_model.ipynb",
          "04_two_ports.ipynb", "05_transducers.ipynb", "06_fluid_thermal.ipynb",
          "07_frequency_response_modes.ipynb", "08_dc_motor_rack_pinion.ipynb",
          "09_eversion_robot.ipynb", "10_velocity_control.ipynb"]


def sources(name, kind="code"):
    nb = nbformat.read(os.path.join(EXAMPLES, name), as_version=4)
    return [c.source for c in nb.cells if c.cell_type == kind]


# ---------------------------------------------------------------- the files
def test_there_are_notebooks():
    names = set(NOTEBOOKS)
    assert {"01_rlc_circuit.ipynb", "02_mechanics.ipynb"} <= names
    assert NOTEBOOKS == COURSE


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_notebook_is_stored_without_outputs(path):
    nb = nbformat.read(os.path.join(EXAMPLES, path), as_version=4)
    assert nb.nbformat == 4
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, \
                f"{os.path.basename(path)}: stored with outputs"


def code_tree(src):
    """The AST of a code cell (IPython magics blanked)."""
    return ast.parse("\n".join("" if line.lstrip().startswith(("%", "!")) else line
                               for line in src.splitlines()))


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_lessons_use_the_public_api_only(name):
    for src in sources(name):
        tree = code_tree(src)
        for node in ast.walk(tree):
            assert not isinstance(node, ast.Assert), f"{name}: an assert (checks go in the tests)"
            if isinstance(node, ast.Attribute):
                assert not node.attr.startswith("_"), f"{name}: private name .{node.attr}"
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                mods = [a.name for a in node.names] if isinstance(node, ast.Import) \
                    else [node.module or ""]
                for mod in mods:
                    assert not any(p.startswith("_") for p in mod.split(".")), f"{name}: {mod}"
                    assert mod.split(".")[0] != "scipy", f"{name}: {mod} (use lg.analysis)"
                    assert not mod.startswith("lineargraph.models"), name
                if isinstance(node, ast.ImportFrom):
                    assert not any(a.name.startswith("_") for a in node.names), name
        for bad in ("sys.path", "lg.friction.sp", "np.linalg.eig", ".subs(vals)", "lsim"):
            assert bad not in src, f"{name}: {bad}"


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_lessons_teach(name):
    md = "\n".join(sources(name, "markdown"))
    assert md.lstrip().startswith(f"# {int(name[:2])}. ")
    assert "## Try it" in md
    code = "\n".join(sources(name))
    assert "lg.analysis." in code, f"{name}: analyses with the package's tools"
    assert "lg.simulate(" in code


# --------------------------------------------------------------- execution
PROBES = {
    "01_rlc_circuit.ipynb": """
_probe = dict(eig=md.eigenvalues, gap=gap, overshoot=info["overshoot"],
    settling=info["settling_time"], ok=str(check_equation(model, "i_L", "(Vs - R*i_L - V_C)/L")),
    slip=str(check_equation(model, "i_L", "(Vs - R*i_L + V_C)/L")), integral=c.integral,
    states=s.normal_tree().states, values=dict(model.values))""",
    "02_mechanics.ipynb": """
_probe = dict(eig1=md1.eigenvalues, wn1=md1.natural_frequencies, zeta1=md1.damping_ratios,
    Fk_end=r["F_k"][-1], eig2=lg.analysis.modes(m2).eigenvalues, states2=m2.states,
    eig3=lg.analysis.modes(m3).eigenvalues, states3=m3.states, W2_end=r3["Omega_J2"][-1],
    slip=str(check_equation(m3, "Omega_J2", "T_Ks/J2")), order2=m2.order)""",
    "03_your_own_model.ipynb": """
_probe = dict(states=model.states, eig=modes.eigenvalues, eig_flipped=modes_flipped.eigenvalues,
    travel=float(np.abs(deflection).max()), tyre=float(np.abs(r["F_kt"]).max()),
    slip=str(check_equation(model, "U_ms", "(-F_ks - bs*(U_mu - U_ms))/ms")),
    rhs_flipped={k: str(v) for k, v in rhs_flipped.items()}, rhs={k: str(v) for k, v in rhs.items()})""",
    "04_two_ports.ipynb": """
_probe = dict(F1=str(ml.express("F_lever_1")), U1=str(ml.express("U_lever_1")),
    gear_tau=md_gear.time_constants, dependent=tree.dependent, c_derivative=c.derivative,
    gear_slip=str(check_equation(mg, "Omega_J2", "(n*Ts - (B1*n**2 + B2)*Omega_J2)/(J1 + J2)")),
    rack_dependent=rack.normal_tree().dependent, motor_eig=md_motor.eigenvalues,
    power=float(np.abs(p_el + p_mech).max()), p_el=float(p_el.max()), Fk_end=r["F_k"][-1],
    piston=str(mp.rhs[0]))""",
    "05_transducers.ipynb": """
_probe = dict(states=spk_model.states, Zpeak=Z[k_peak], fpeak=f_peak, omega=omega,
    slip=str(check_equation(spk_model, "U_Mm", "(Bl*i_Le - F_Km - Bm*U_Mm)/Mm")),
    ok=str(check_equation(spk_model, "U_Mm", "(Bl*i_Le - F_Km - (Bm + A**2*Ra)*U_Mm)/Mm")),
    sol_eig=lg.analysis.modes(sol_model).eigenvalues, sol_states=sol_model.states,
    i_end=r["i_L"][-1], Fk_end=r["F_k"][-1],
    bode_xlabel=bode.axes[1].get_xlabel(), analogy=str(analogy_table(spk)))""",
    "06_fluid_thermal.ipynb": """
_probe = dict(tank_eig=tank_modes.eigenvalues, gain=gain[:, 0], PC2_end=r["P_C2"][-1],
    flat_eig=flat_modes.eigenvalues, T1=day["Theta_C1"][-1], T2=day["Theta_C2"][-1],
    flat_states=flat_model.states, tank_states=tank_model.states)""",
    "07_frequency_response_modes.ipynb": """
_probe = dict(bare=bare_modes.eigenvalues, tuned=tuned_modes.eigenvalues, num=str(num),
    G_bare=fr_bare.magnitude()[0], G_tuned=fr_tuned.magnitude()[0],
    amp_bare=float(np.abs(x_bare[late]).max()), amp_tuned=float(np.abs(x_tuned[late]).max()),
    final=info["final_value"], poles=control.poles(sysc), zeros=control.zeros(sysc),
    dc=float(control.dcgain(sysc)), states=tuned.states)""",
    "08_dc_motor_rack_pinion.ipynb": """
_t = counts_table(s)
_probe = dict(counts=[_t.value(k) for k in ("branches", "nodes", "sources", "order")],
    eq_3_84=str(check_equation(model, "U_m", eq_3_84)), integral=c.integral,
    derivative=c.derivative, tree_states=tree.states, dependent=tree.dependent,
    eig=md.eigenvalues, states=model.states,
    U_end={k: float(v["U_m"][-1]) for k, v in runs.items()},
    i_end={k: float(v["i_L"][-1]) for k, v in runs.items()})""",
    "09_eversion_robot.ipynb": """
_probe = dict(stick_force=str(stick.express("F_Fc")), stick_states=stick.states,
    slip_states=slip.states, slip_eig=slip_modes.eigenvalues, stick_eig=stick_modes.eigenvalues,
    F_stuck=float(np.abs(F[stuck]).max()), n_stuck=int(stuck.sum()),
    F_forward=np.unique(np.round(F[U > 0], 9)), events=len(r.events),
    U_zero=bool(np.all(U[stuck] == 0)), smooth_stuck=int((rs["U_m_ge"] == 0).sum()),
    smooth_min=float(np.abs(rs["U_m_ge"][rs.t > 2]).min()), static=spec.static,
    coulomb=spec.coulomb, panels=len(fig.axes), sliders=list(w.sliders),
    soft_events=len(soft.result.events), soft_FK=soft.result["F_K"][-1],
    soft_dFK=str(soft.equations[2].rhs),
    ylabels=[ax.get_ylabel() for ax in fig.axes])""",
    "10_velocity_control.ipynb": """
_probe = dict(needed={k: needed(k) for k in ("thesis", "feasible")}, e=r["e_Vs"][-1],
    Vs=r["Vs"][-1], U_pi={k: float(v["U_m_ac"][-1]) for k, v in pi_runs.items()},
    Vs_max={k: float(v["Vs"].max()) for k, v in pi_runs.items()},
    P_end=rp["U_m"][-1], PI_end=ri["U_m"][-1],
    dc_p=lg.analysis.steady_state_gain(p_loop, outputs=["U_m"])[0, 0],
    dc_pi=lg.analysis.steady_state_gain(pi_simple, outputs=["U_m"])[0, 0],
    poles_pi=lg.analysis.modes(pi_simple).eigenvalues)""",
}

DUMP = """
import json as _json, numpy as _np
def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, _np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, complex) or _np.iscomplexobj(v):
        return [float(_np.real(v)), float(_np.imag(v))]
    if isinstance(v, (bool, _np.bool_)):
        return bool(v)
    if isinstance(v, (int, float, _np.integer, _np.floating)):
        return float(v)
    return str(v)
_probe.update(ex_ok=[bool(_t.check(_t.solution_text)) for _t in tasks], n_tasks=len(tasks),
              planted=feedback.message, planted_right=bool(feedback),
              placeholder=str(tasks[-1].check("...")))
import lineargraph as _lg
_probe["systems"] = {}
for _i, _v in enumerate(_lg.System._made_in_lesson):  # every System the lesson declared
    _j = _v.to_json()
    if _j not in _probe["systems"].values():
        _probe["systems"][f"{_i}:{_v.name}"] = _j
print("PROBE" + _json.dumps(_plain(_probe)))
"""


#: the first cell (not stored in the lesson): every System the lesson
#: declares (in a function too) is recorded, for the drawing checks
RECORD = """
import lineargraph as _lg
if not hasattr(_lg.System, "_made_in_lesson"):  # once per kernel (%reset -f empties globals)
    def _recording_init(self, *a, _init=_lg.System.__init__, _cls=_lg.System, **k):
        _init(self, *a, **k)
        _cls._made_in_lesson.append(self)
    _lg.System.__init__ = _recording_init
_lg.System._made_in_lesson = []
"""


_KERNEL = []  # one kernel for every lesson of the session: each starts with %reset -f


def kernel_manager():
    """The shared kernel (:func:`_build_pages.kernel`: this interpreter, this checkout)."""
    if not _KERNEL:
        from jupyter_client.kernelspec import KernelSpecManager
        from jupyter_client.manager import KernelManager

        sys.path.insert(0, os.path.join(ROOT, "docs"))
        try:
            import _build_pages
        finally:
            sys.path.remove(os.path.join(ROOT, "docs"))
        ksm = KernelSpecManager(kernel_dirs=[os.path.join(_build_pages.kernel(ROOT), "kernels")])
        km = KernelManager(kernel_name="python3", kernel_spec_manager=ksm)
        km.start_kernel(cwd=EXAMPLES)
        _KERNEL.append(km)
    return _KERNEL[0]


@pytest.fixture(scope="module", autouse=True)
def _shut_the_kernel_down():
    yield
    while _KERNEL:
        _KERNEL.pop().shutdown_kernel(now=True)


@functools.lru_cache(maxsize=None)
def run(name):
    """Execute a lesson top to bottom (its namespace emptied first) with its
    probe cell; return (executed notebook, probe)."""
    import nbclient

    nb = nbformat.read(os.path.join(EXAMPLES, name), as_version=4)
    nb.cells.insert(0, nbformat.v4.new_code_cell("%reset -f\n" + RECORD))
    nb.cells.append(nbformat.v4.new_code_cell(PROBES[name] + "\n" + DUMP))
    client = nbclient.NotebookClient(nb, km=kernel_manager(), timeout=300,
                                     resources={"metadata": {"path": EXAMPLES}})
    client.execute()
    text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
    line = next(ln for ln in text.splitlines() if ln.startswith("PROBE"))
    return nb, json.loads(line[5:])


def names_term(message, name):
    """The feedback names the term in ``name`` (its coefficient or sign)."""
    return re.search(rf"(term in|coefficient of) {name}\b", message) is not None


def cplx(pairs):
    return np.sort_complex(np.array([complex(a, b) for a, b in pairs]))


def eig(A):
    return np.sort_complex(np.linalg.eigvals(np.array(A, float)))


def close_eig(got, want, rtol=1e-9):
    np.testing.assert_allclose(cplx(got), eig(want) if np.ndim(want) == 2 else want,
                               rtol=rtol, atol=1e-9)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_lesson_runs_cleanly(name):
    nb, _ = run(name)
    for cell in nb.cells[:-1]:
        if cell.cell_type != "code":
            continue
        for out in cell.outputs:
            assert out.output_type != "error"
            assert not (out.output_type == "stream" and out.name == "stderr"), \
                f"{name}: writes to stderr: {out.text[:300]}"
    figures = sum("image/png" in o.get("data", {}) for c in nb.cells if c.cell_type == "code"
                  for o in c.outputs)
    assert figures >= 2, f"{name}: {figures} figures"


# ------------------------------------------------------------ exercises
#: The term each lesson's planted mistake gets wrong, as its feedback names it.
PLANTED = {
    "01_rlc_circuit.ipynb": ["the sign of the term in V_C is wrong"],
    "02_mechanics.ipynb": ["the sign of the term in U_m2 is wrong"],
    "03_your_own_model.ipynb": ["the term in F_kt is missing"],
    "04_two_ports.ipynb": ["the sign of the term in i_motor_1 is wrong"],
    "05_transducers.ipynb": ["the coefficient of Q_cone_2 is wrong: derived 1/A, given A"],
    "06_fluid_thermal.ipynb": ["the term in To is missing", "coefficient of Theta_C2 is wrong"],
    "07_frequency_response_modes.ipynb": ["the sign of the term in U_m1 is wrong",
                                          "the sign of the term in U_m2 is wrong"],
    "08_dc_motor_rack_pinion.ipynb": ["the coefficient of i_L is wrong", "J1*n**2"],
    "09_eversion_robot.ipynb": ["the coefficient of U_m_ge is wrong", "A**2*Rf"],
    "10_velocity_control.ipynb": ["the coefficient of U_m_ac is wrong: derived -Kt*n/(L*rho)"],
}


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_lesson_exercises(name):
    """Every exercise of the lesson accepts its own solution; the planted
    mistake is refused, naming the wrong term; an empty answer cell says so."""
    _, p = run(name)
    assert p["n_tasks"] >= 2 and all(p["ex_ok"]), p["ex_ok"]
    assert not p["planted_right"]
    assert p["planted"].startswith("wrong: ")
    for words in PLANTED[name]:
        assert words in p["planted"], p["planted"]
    assert p["placeholder"].startswith("no answer yet")
    md = "\n".join(sources(name, "markdown"))
    assert "## Exercises" in md


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_lesson_drawings(name):
    """The drawings of every system a lesson builds pass the checks of
    tests/teaching/test_drawing_geometry.py (bonds on their boxes, strokes
    and half-arrows attached, no overlapping texts, no label on an arrow,
    the legend of what is drawn, dependent storage marked)."""
    import lineargraph as lg
    from test_drawing_geometry import check_bond_graph, check_linear_graph

    _, p = run(name)
    assert p["systems"], f"{name}: no System in the lesson's namespace"
    checked = 0
    for var, text in p["systems"].items():
        s = lg.System.from_json(text)
        try:
            s.normal_tree()
        except lg.LineargraphError:
            continue  # a system shown as a mistake, or one being built step by step
        check_linear_graph(s, f"{name}:{var}")
        check_bond_graph(s, f"{name}:{var}")
        checked += 1
    assert checked, f"{name}: no valid System drawn"


def test_live_parameters_in_the_robot_lesson():
    import lineargraph as lg

    _, p = run("09_eversion_robot.ipynb")
    assert p["sliders"] == ["Fc", "Fc_static", "K", "Ps"]
    assert float(sp.expand(sp.sympify(p["soft_dFK"])).coeff(sp.Symbol("U_m_ac"))) == 500.0
    ref = lg.simulate(lg.load_model(os.path.join(ROOT, "models", "eversion_robot.py")), 5.0,
                      params={"K": 500.0})
    assert p["soft_FK"] == pytest.approx(ref["F_K"][-1], rel=1e-6)
    assert p["soft_events"] == len(ref.events) < p["events"]


# ------------------------------------------------------- lesson 1: RLC
def test_01_rlc():
    _, p = run("01_rlc_circuit.ipynb")
    R, L, C = p["values"]["R"], p["values"]["L"], p["values"]["C"]
    assert (R, L, C) == (10.0, 0.1, 1e-3)
    close_eig(p["eig"], np.sort_complex(np.roots([1.0, R / L, 1 / (L * C)])))
    assert p["gap"] < 1e-4
    zeta = R / 2 * np.sqrt(C / L)
    assert p["overshoot"] == pytest.approx(100 * np.exp(-zeta * np.pi / np.sqrt(1 - zeta ** 2)),
                                           abs=0.3)
    assert p["settling"] == pytest.approx(4 * 2 * L / R, rel=0.1)
    assert "equivalent to the derived" in p["ok"]
    assert "not equivalent" in p["slip"] and names_term(p["slip"], "V_C")
    assert p["integral"] == p["states"] == ["L", "C"]


# ------------------------------------------------------- lesson 2: mechanics
def test_02_mechanics():
    _, p = run("02_mechanics.ipynb")
    m, k, b = 1.0, 100.0, 2.0
    close_eig(p["eig1"], [[-b / m, -1 / m], [k, 0]])          # U_m, F_k by Newton and Hooke
    np.testing.assert_allclose(p["wn1"], np.sqrt(k / m))
    np.testing.assert_allclose(p["zeta1"], b / (2 * np.sqrt(k * m)))
    assert abs(p["Fk_end"] - 1.0) < 0.01
    m1, k2, m2, b2 = 1.0, 50.0, 2.0, 1.0
    assert p["states2"] == ["U_m1", "F_k", "U_m2"] and p["order2"] == 3
    close_eig(p["eig2"], [[0, -1 / m1, 0], [k2, 0, -k2], [0, 1 / m2, -b2 / m2]])
    J1, Ks, J2, B = 0.01, 20.0, 0.05, 0.02
    assert p["states3"] == ["Omega_J1", "T_Ks", "Omega_J2"]
    close_eig(p["eig3"], [[0, -1 / J1, 0], [Ks, 0, -Ks], [0, 1 / J2, -B / J2]])
    assert p["W2_end"] == pytest.approx(0.01 / B, rel=0.02)
    assert names_term(p["slip"], "Omega_J2") and "missing" in p["slip"]


# ------------------------------------------------------- lesson 3: quarter car
QC = dict(ms=250.0, mu=40.0, ks=15e3, bs=1.5e3, kt=150e3)


def quarter_car_matrices():
    """x = (U_ms, U_mu, F_ks, F_kt), F_ks a tension (body to axle), F_kt from axle to road."""
    ms, mu, ks, bs, kt = (QC[k] for k in ("ms", "mu", "ks", "bs", "kt"))
    A = [[-bs / ms, bs / ms, -1 / ms, 0], [bs / mu, -bs / mu, 1 / mu, -1 / mu],
         [ks, -ks, 0, 0], [0, kt, 0, 0]]
    B = [0, 0, 0, -kt]
    return np.array(A), np.array(B)


def test_03_your_own_model():
    _, p = run("03_your_own_model.ipynb")
    assert p["states"] == ["U_ms", "U_mu", "F_ks", "F_kt"]
    A, Bu = quarter_car_matrices()
    close_eig(p["eig"], A)
    close_eig(p["eig_flipped"], A)
    assert names_term(p["slip"], "U_ms") and names_term(p["slip"], "U_mu")
    # the flipped spring: its force and every equation that holds it change sign
    assert sp.sympify(p["rhs_flipped"]["F_ks"]) == -sp.sympify(p["rhs"]["F_ks"])
    F_ks = sp.Symbol("F_ks")
    assert sp.sympify(p["rhs_flipped"]["U_ms"]).coeff(F_ks) == \
        -sp.sympify(p["rhs"]["U_ms"]).coeff(F_ks)
    H, T = 0.05, 0.2

    def rhs(t, x):
        u = H * np.pi / T * np.sin(2 * np.pi * t / T) if t < T else 0.0
        return A @ x + Bu * u
    ref = solve_ivp(rhs, (0, 2), np.zeros(4), t_eval=np.linspace(0, 2, 2001), max_step=1e-3,
                    rtol=1e-9, atol=1e-12)
    assert p["travel"] == pytest.approx(np.abs(ref.y[2]).max() / QC["ks"], rel=0.01)
    assert p["tyre"] == pytest.approx(np.abs(ref.y[3]).max(), rel=0.01)


# ------------------------------------------------------- lesson 4: two-ports
def test_04_two_ports():
    _, p = run("04_two_ports.ipynb")
    a, b, F, U_m = sp.symbols("a b F U_m")
    assert sp.sympify(p["F1"]) == F and sp.simplify(sp.sympify(p["U1"]) - U_m * a / b) == 0
    J1, B1, n, J2, B2 = 0.01, 0.001, 5.0, 0.2, 0.05
    assert p["gear_tau"] == pytest.approx([(J1 * n ** 2 + J2) / (B1 * n ** 2 + B2)])
    assert p["dependent"] == p["c_derivative"] == ["J1"]
    assert names_term(p["gear_slip"], "Omega_J2") and "given (-B1*n**2 - B2)/(J1 + J2)" in p["gear_slip"]
    assert p["rack_dependent"] == ["m"]
    R, L, Kt, J, B = 1.0, 1e-3, 0.05, 1e-4, 1e-5
    close_eig(p["motor_eig"], [[-R / L, -Kt / L], [Kt / J, -B / J]])
    assert p["power"] < 1e-9 * p["p_el"]
    A, Ps = 1e-4, 2e5
    assert p["Fk_end"] == pytest.approx(A * Ps, rel=0.01)
    assert sp.expand(sp.sympify(p["piston"])).coeff(sp.Symbol("U_m")) == \
        -sp.Symbol("A") ** 2 * sp.Symbol("Rv") / sp.Symbol("m")


# ------------------------------------------------------- lesson 5: transducers
def test_05_transducers():
    _, p = run("05_transducers.ipynb")
    Re, Le, Bl, Mm, Km, Bm, A, Ra = 6.0, 0.5e-3, 7.0, 0.02, 2000.0, 1.5, 0.013, 3000.0
    w = np.array(p["omega"])
    jw = 1j * w
    Z = np.abs(Re + jw * Le + Bl ** 2 / (Bm + A ** 2 * Ra + jw * Mm + Km / jw))  # by hand
    low = w < 2 * np.pi * 1000
    k = np.argmax(np.where(low, Z, 0))
    assert p["Zpeak"] == pytest.approx(Z[k], rel=1e-6)
    assert p["fpeak"] == pytest.approx(w[k] / (2 * np.pi))
    assert p["fpeak"] == pytest.approx(np.sqrt(Km / Mm) / (2 * np.pi), rel=0.02)
    assert p["Zpeak"] == pytest.approx(Re + Bl ** 2 / (Bm + A ** 2 * Ra), rel=0.02)
    assert "equivalent to the derived" in p["ok"]
    assert names_term(p["slip"], "U_Mm") and "A**2*Ra" in p["slip"]
    # linear graph: the coil a transformer, the cone a gyrator; bond graph: GY and TF
    rows = {line.split()[0]: line.split() for line in p["analogy"].splitlines()[3:]}
    assert rows["coil"][-2:] == ["transformer", "GY"] and rows["cone"][-2:] == ["gyrator", "TF"]
    assert p["bode_xlabel"] == "f [Hz]"
    R, L, Ki, m, k, b = 10.0, 50e-3, 5.0, 0.01, 2000.0, 5.0
    assert p["sol_states"] == ["i_L", "U_m", "F_k"]
    close_eig(p["sol_eig"], [[-R / L, -Ki / L, 0], [Ki / m, -b / m, -1 / m], [0, k, 0]])
    assert p["i_end"] == pytest.approx(2.0 / R, rel=1e-3)
    assert p["Fk_end"] == pytest.approx(Ki * 2.0 / R, rel=1e-3)


# ------------------------------------------------------- lesson 6: fluid, thermal
def test_06_fluid_thermal():
    _, p = run("06_fluid_thermal.ipynb")
    C1, R12, C2, Rout = 1e-4, 1e5, 2e-4, 2e5
    assert p["tank_states"] == ["P_C1", "P_C2"]
    close_eig(p["tank_eig"], [[-1 / (C1 * R12), 1 / (C1 * R12)],
                              [1 / (C2 * R12), -(1 / R12 + 1 / Rout) / C2]])
    np.testing.assert_allclose(p["gain"], [R12 + Rout, Rout])
    assert p["PC2_end"] == pytest.approx(Rout * 1e-4, rel=0.005)
    C1, C2, R12, R1o, R2o, q = 1.5e6, 1e6, 0.004, 0.01, 0.008, 2000.0
    G = np.array([[1 / R12 + 1 / R1o, -1 / R12], [-1 / R12, 1 / R12 + 1 / R2o]])  # nodal
    close_eig(p["flat_eig"], -np.diag([1 / C1, 1 / C2]) @ G)
    assert all(abs(b) == 0 for _, b in p["flat_eig"])    # thermal: real poles only
    T = np.linalg.solve(G, [q, 0.0])
    assert (p["T1"], p["T2"]) == pytest.approx(tuple(T), abs=0.02)


# --------------------------------------------- lesson 7: frequency response
def test_07_frequency_response():
    _, p = run("07_frequency_response_modes.ipynb")
    m1, k1, b1, m2, k2, b2 = 10.0, 4e4, 20.0, 1.0, 4e3, 2.0
    close_eig(p["bare"], np.sort_complex(np.roots([m1, b1, k1])))
    assert p["states"] == ["U_m1", "F_k1", "U_m2", "F_k2"]
    A = [[-(b1 + b2) / m1, -1 / m1, b2 / m1, -1 / m1], [k1, 0, 0, 0],
         [b2 / m2, 0, -b2 / m2, 1 / m2], [k2, 0, -k2, 0]]
    close_eig(p["tuned"], A)
    close_eig(p["poles"], A, rtol=1e-7)
    close_eig(p["zeros"], np.sort_complex(np.roots([m2, b2, k2])), rtol=1e-7)
    s = sp.Symbol("s")
    assert sp.expand(sp.sympify(p["num"]) - sp.sympify("k1*(m2*s**2 + b2*s + k2)")) == 0
    w0 = np.sqrt(k1 / m1)
    jw = 1j * w0
    G_bare = k1 / (m1 * jw ** 2 + b1 * jw + k1)
    Zabs = m2 * jw * (b2 * jw + k2) / (m2 * jw ** 2 + b2 * jw + k2)    # absorber's force per velocity
    G_tuned = k1 / (m1 * jw ** 2 + b1 * jw + k1 + jw * Zabs)
    assert p["G_bare"] == pytest.approx(abs(G_bare), rel=1e-6)
    assert p["G_tuned"] == pytest.approx(abs(G_tuned), rel=1e-6)
    assert p["amp_bare"] == pytest.approx(100 / k1 * abs(G_bare), rel=0.1)  # 3 s: 95 % built up
    assert p["amp_tuned"] < 0.05 * p["amp_bare"]
    assert p["dc"] == pytest.approx(1.0)
    assert p["final"] == pytest.approx(1.0, abs=0.02)


# ---------------------------------------------------- lesson 8: chapter 3
def test_08_chapter3():
    import lineargraph as lg

    _, p = run("08_dc_motor_rack_pinion.ipynb")
    assert p["counts"] == [15, 9, 1, 2]
    assert "equivalent to the derived" in p["eq_3_84"]
    assert p["integral"] == p["tree_states"] == ["L", "m"]
    assert p["derivative"] == p["dependent"] == ["J1", "J2"]
    assert p["states"] == ["i_L", "U_m"]
    v = lg.load_model(os.path.join(ROOT, "models", "dc_motor_rack_pinion.py")).values
    M = v["rho"] ** 2 * v["m"] + v["n"] ** 2 * v["J1"] + v["J2"]        # thesis eq. 3.84
    A = [[-v["R"] / v["L"], -v["n"] * v["Kt"] / (v["rho"] * v["L"])],
         [v["n"] * v["Kt"] * v["rho"] / M,
          -(v["n"] ** 2 * v["B1"] + v["B2"] + v["rho"] ** 2 * v["B"]) / M]]
    close_eig(p["eig"], A)
    i_stall = 12.0 / v["R"]
    assert 0.9 * i_stall < p["i_end"]["thesis"] < i_stall
    assert p["U_end"]["thesis"] == pytest.approx(p["U_end"]["corrected"], rel=1e-3)


# ---------------------------------------------------- lesson 9: chapter 4
def test_09_chapter4():
    _, p = run("09_eversion_robot.ipynb")
    assert sp.sympify(p["stick_force"]) == sp.sympify("A*Ps + F_K")
    assert p["stick_states"] == ["i_L", "U_m_ac", "F_K"]
    assert len(p["slip_states"]) == 4
    wn = np.abs(cplx(p["slip_eig"]))
    assert np.min(np.abs(wn - np.sqrt(1e3 / 1e-4))) < 0.01 * np.sqrt(1e3 / 1e-4)
    assert all(b == 0 for _, b in p["stick_eig"])
    assert p["static"] == 12.999 and p["coulomb"] == 11.999
    assert p["n_stuck"] > 10 and p["U_zero"]
    assert p["F_stuck"] <= p["static"] + 1e-9
    assert p["F_forward"] == [p["coulomb"]]
    assert p["events"] >= 6
    assert p["smooth_stuck"] <= 1 and p["smooth_min"] > 0
    # the figure: the m/s spikes and the mm/s channel on their own panels, with units
    assert p["panels"] == 4
    assert "[m/s]" in p["ylabels"][0] and "[mm/s]" in p["ylabels"][2]


# ---------------------------------------------------- lesson 10: chapter 6
def required_voltage(v, speed=3e-3):
    """Hand steady state: both masses sliding at ``speed``, dx/dt = 0."""
    FK = v["Fc"] - v["A"] * v["Ps"] + (v["B3"] + v["A"] ** 2 * v["Rf"]) * speed
    i = ((v["B1"] * v["n"] ** 2 + v["B2"]) * speed + FK * v["rho"] ** 2) / (
        v["rho"] * v["n"] * v["Kt"])
    return v["R"] * i + v["n"] * v["Kt"] / v["rho"] * speed, i


def test_10_velocity_control():
    import lineargraph as lg

    _, p = run("10_velocity_control.ipynb")
    path = os.path.join(ROOT, "models", "eversion_velocity_control.py")
    for name in ("thesis", "feasible"):
        vals = lg.load_model(path, parameter_set=name).values
        assert p["needed"][name] == pytest.approx(list(required_voltage(vals)), rel=1e-9)
    V_thesis = p["needed"]["thesis"][0]
    assert p["e"] == pytest.approx(V_thesis / 5e6, rel=0.01)       # Kp*e = the voltage needed
    assert p["Vs"] == pytest.approx(V_thesis, rel=0.01)
    assert p["U_pi"]["feasible"] == pytest.approx(3e-3, rel=0.01)
    vals = lg.load_model(path, parameter_set="thesis").values
    assert p["U_pi"]["thesis"] == pytest.approx(12.0 / (vals["n"] * vals["Kt"] / vals["rho"]),
                                                rel=0.05)
    assert p["Vs_max"]["thesis"] == pytest.approx(12.0)
    assert p["dc_p"] == pytest.approx(8.0 / 10.0) and p["P_end"] == pytest.approx(0.8, rel=1e-4)
    assert p["dc_pi"] == pytest.approx(1.0) and p["PI_end"] == pytest.approx(1.0, rel=1e-3)
    close_eig(p["poles_pi"], np.sort_complex(np.roots([1.0, 10.0, 16.0])))
