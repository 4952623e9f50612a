"""Issue 13, the CLI: equations (--outputs, tree requests, -o, the JSON
and the LaTeX), simulate (--x0, --input, --outputs, -o), check (--outputs,
no pint needed without units), analyze, and every option's help."""

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

import lineargraph as lg
from lineargraph.cli import build_parser, main
from lineargraph.core.classification import derivative_symbol
from lineargraph.core.parsing import parse_expr
from lineargraph.core.printing import latex, model_latex, symbol_latex
from lineargraph.exceptions import ArgumentError

from crosscheck import descriptor
from helpers import one_error_line


def run_json(capsys, *argv):
    assert main(list(argv)) == 0
    return json.loads(capsys.readouterr().out)


def read_csv(path):
    """The names of the CSV's columns (its header gives each with its unit,
    ``V_C [V]``) and its data."""
    with open(path) as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "t [s]"
    return [h.split(" [")[0] for h in rows[0]], np.array(rows[1:], dtype=float)


# ---------------------------------------------------------------- equations
def test_equations_json_has_c_d_outputs_equations_and_descriptive_counts(capsys):
    system = lg.load_model("rlc_series")
    doc = run_json(capsys, "equations", "rlc_series", "--format", "json",
                   "--outputs", "V_R", "--outputs", "i_L + V_C")
    model = system.state_model(outputs=["V_R", "i_L + V_C"])
    assert doc["name"] == system.name
    assert doc["outputs"] == ["V_R", "i_L + V_C"]
    # C and D read back to the model's; V_R = R i_L independently: the row (R, 0)
    C = sp.Matrix([[parse_expr(c) for c in row] for row in doc["C"]])
    D = sp.Matrix([[parse_expr(c) for c in row] for row in doc["D"]])
    assert C == model.C and D == model.D
    assert C.row(0) == sp.Matrix([[sp.Symbol("R"), 0]]) and D == sp.zeros(2, 1)
    # one meaning per key: no bare B (the branch count) under counts
    c = system.variables().counts
    g = system.graph
    assert doc["counts"]["n_branches"] == g.number_of_edges() == c.B == 4
    assert doc["counts"]["n_nodes"] == g.number_of_nodes() == c.N
    assert doc["counts"]["n_sources"] == 1 and doc["counts"]["n_across_sources"] == 1
    assert not {"B", "N", "S", "S_A", "S_T", "N_d"} & set(doc["counts"])
    assert len(doc["counts"]) == len(c.as_dict())
    # the equations, each read back with its source
    eqs = system.equations()
    for group in ("elemental", "continuity", "compatibility"):
        ours = getattr(eqs, group)
        assert len(doc["equations"][group]) == len(ours) == getattr(c, f"n_{group}")
        for e, d in zip(ours, doc["equations"][group]):
            assert d["source"] == e.source
            assert parse_expr(d["rhs"]) == e.eq.rhs
            lhs = parse_expr(d["lhs"])
            assert (derivative_symbol(lhs) if d["derivative"] else lhs) == e.eq.lhs
    assert {d["source"] for d in doc["equations"]["elemental"]} == {"R", "L", "C"}
    assert {d["lhs"] for d in doc["equations"]["elemental"] if d["derivative"]} == {"i_L", "V_C"}


def test_equations_json_nonlinear_output_gives_null_c_d(capsys):
    doc = run_json(capsys, "equations", "rlc_series", "--format", "json",
                   "--outputs", "V_C*i_L")
    assert doc["C"] is None and doc["D"] is None and doc["outputs"] == ["V_C*i_L"]
    assert doc["A"] is None  # the model with a nonlinear output is not linear, like A and B
    assert parse_expr(doc["output_exprs"]["V_C*i_L"]) == sp.Symbol("V_C") * sp.Symbol("i_L")


def test_equations_keep_in_tree_and_links_change_the_tree(capsys):
    # two inertias through a gear: the default tree holds J2 (state Omega_J2), J1 is
    # dependent storage; asking for J1 in the tree makes Omega_J1 the state
    plain = run_json(capsys, "equations", "gear_train", "--format", "json")
    kept = run_json(capsys, "equations", "gear_train", "--format", "json",
                    "--keep-in-tree", "J1")
    ref = lg.load_model("gear_train").state_model(keep_in_tree=["J1"])
    assert "J1" not in plain["tree"] and "J1" in kept["tree"]
    assert plain["states"] == ["Omega_J2"] and "J1" in plain["dependent_storage"]
    assert kept["states"] == [str(x) for x in ref.states] == ["Omega_J1"]
    assert "J2" in kept["dependent_storage"]
    links = run_json(capsys, "equations", "gear_train", "--format", "json",
                     "--keep-in-links", "J2")
    assert "J2" in links["links"] and "J2" in links["dependent_storage"]
    # the chapter-3 model keeps the thesis' request (m in the tree: U_m a state)
    motor = run_json(capsys, "equations", "dc_motor_rack_pinion", "--format", "json")
    assert "m" in motor["tree"] and "U_m" in motor["states"]


@pytest.mark.parametrize("argv, names", [
    (["--keep-in-tree", "nope"], ["--keep-in-tree nope", "'nope'"]),
    (["--keep-in-links", "Vs"], ["--keep-in-links Vs", "Vs"]),
    (["--outputs", "i_Q + 1"], ["--outputs", "'i_Q + 1'", "i_Q"]),
    (["--outputs", "2*("], ["--outputs", "'2*('"]),
    (["-o", "no_such_dir/eq.txt"], ["--out", "no_such_dir"]),
])
def test_equations_bad_flag_is_one_line_naming_it(argv, names, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["equations", "dc_motor_rack_pinion"] + argv) == 2
    one_error_line(capsys, *names)


def test_equations_out_file_before_work_and_same_text(tmp_path, capsys, monkeypatch):
    import lineargraph.core.io as io

    for fmt in ("text", "latex", "json"):
        out = tmp_path / f"eq.{fmt}"
        assert main(["equations", "rlc_series", "--format", fmt]) == 0
        shown = capsys.readouterr().out
        assert main(["equations", "rlc_series", "--format", fmt, "-o", str(out)]) == 0
        assert capsys.readouterr().out.strip() == f"wrote {out}"
        assert out.read_text() == shown
    (tmp_path / "d").mkdir()

    def no_load(*a, **k):
        raise AssertionError("loaded the model before checking the output file")

    monkeypatch.setattr(io, "load_model", no_load)
    assert main(["equations", "rlc_series", "--out", str(tmp_path / "d")]) == 2
    one_error_line(capsys, "--out", "directory")


def test_symbol_latex_one_rule_for_every_symbol():
    assert symbol_latex("Kt") == r"\mathit{Kt}"
    assert symbol_latex("Omega_J2") == r"\Omega_{J2}"
    assert symbol_latex("m_ac") == r"m_{\mathit{ac}}"
    assert symbol_latex("B3") == "B_{3}"
    assert symbol_latex("xdot") == r"\mathit{xdot}"  # sympy: \dot{x}, another symbol
    assert symbol_latex("tau_load") == r"\tau_{\mathit{load}}"
    assert symbol_latex("di_L/dt") == r"\frac{d i_{L}}{dt}"
    # the same rule in model_latex and latex(): the parameter Kt is never K times t
    s = lg.load_model("dc_motor_rack_pinion")
    tex = model_latex(s.state_model())
    assert r"\mathit{Kt}" in tex and "K t" not in tex and "Kt " not in tex.replace(r"\mathit{Kt}", "")
    assert latex(sp.Symbol("Kt") * sp.Symbol("t")) in (r"\mathit{Kt} t", r"t \mathit{Kt}")


def test_equations_latex_shows_the_whole_derivation_and_renders(capsys):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.mathtext import MathTextParser

    assert main(["equations", "dc_motor_rack_pinion", "--format", "latex"]) == 0
    tex = capsys.readouterr().out.strip()
    s = lg.load_model("dc_motor_rack_pinion")
    eqs, model = s.equations(), s.state_model()
    assert tex == model_latex(model, eqs)
    body = tex[len(r"\begin{aligned}"):-len(r"\end{aligned}")]
    rows = body.split(r" \\ ")
    titles = [r for r in rows if r.startswith(r"&\text{")]
    assert titles == [r"&\text{Elemental equations}", r"&\text{Continuity equations}",
                      r"&\text{Compatibility equations}", r"&\text{State equations}"]
    assert len(rows) == 4 + len(eqs.elemental) + len(eqs.continuity) + \
        len(eqs.compatibility) + model.order
    # each row is valid math (matplotlib's mathtext parses it)
    parser = MathTextParser("path")
    for r in rows:
        parser.parse("$" + r.replace("&&", r"\quad").replace("&", "") + "$")


# ----------------------------------------------------------------- simulate
def test_simulate_x0_by_name_matches_the_free_response(tmp_path, capsys):
    """Series RLC (R 10, L 0.1, C 1e-3: wn 100, zeta 0.5), Vs = 0, V_C(0) = 2:
    V_C = 2 e^(-50 t) (cos wd t + 50/wd sin wd t), wd = 100 sqrt(3)/2."""
    out = tmp_path / "r.csv"
    assert main(["simulate", "rlc_series", "--t-end", "0.05", "--param", "Vs=0",
                 "--x0", "V_C=2", "-o", str(out)]) == 0
    header, data = read_csv(out)
    t, vc = data[:, 0], data[:, header.index("V_C")]
    wd = 50 * math.sqrt(3)
    ref = 2 * np.exp(-50 * t) * (np.cos(wd * t) + 50 / wd * np.sin(wd * t))
    assert vc[0] == 2.0 and data[0, header.index("i_L")] == 0.0
    assert np.max(np.abs(vc - ref)) < 1e-4


@pytest.mark.parametrize("argv, names", [
    (["--x0", "V_X=1"], ["--x0 V_X", "i_L, V_C"]),
    (["--x0", "V_C=abc"], ["--x0 V_C=abc", "not a number"]),
    (["--x0", "V_C=nan"], ["--x0 V_C=nan", "not finite"]),
    (["--x0", "V_C"], ["--x0 'V_C'", "NAME=VALUE"]),
    (["--input", "Xs=1"], ["--input Xs", "Vs"]),
    (["--input", "Vs=5*w*t"], ["--input Vs=5*w*t", "w"]),
    (["--input", "Vs=__import__('os').system('x')"], ["--input", "Vs="]),
    (["--input", "Vs=sin(t)", "--param", "Vs=2"], ["--input Vs", "--param Vs"]),
    (["--outputs", "i_Q"], ["--outputs 'i_Q'", "i_Q"]),
    (["-o", "r.xyz"], ["--out", "r.xyz", ".csv", ".png"]),
    (["-o", "plain"], ["--out", "plain", "extension"]),
])
def test_simulate_bad_flag_is_one_line_before_simulating(argv, names, capsys, tmp_path,
                                                         monkeypatch):
    monkeypatch.chdir(tmp_path)
    import lineargraph.sim.driver as driver

    def no_simulation(*a, **k):
        raise AssertionError("simulated before the flags were checked")

    monkeypatch.setattr(driver, "simulate", no_simulation)
    assert main(["simulate", "rlc_series"] + argv) == 2
    one_error_line(capsys, *names)


def test_simulate_input_expression_of_t_and_outputs(tmp_path, capsys):
    csv_out, png_out = tmp_path / "r.csv", tmp_path / "r.png"
    assert main(["simulate", "rlc_series", "--t-end", "0.1", "--input", "Vs=5*sin(2*pi*t)",
                 "--outputs", "V_R", "-o", str(csv_out), "-o", str(png_out)]) == 0
    assert capsys.readouterr().out.count("wrote") == 2
    assert png_out.stat().st_size > 1000
    header, data = read_csv(csv_out)
    assert header[-1] == "V_R"
    # V_R = R i_L with R = 10 (the model's value)
    assert np.allclose(data[:, -1], 10.0 * data[:, header.index("i_L")], rtol=1e-11, atol=1e-14)
    # the same run through the API with the input as a string
    r = lg.simulate(lg.load_model("rlc_series"), 0.1, inputs={"Vs": "5*sin(2*pi*t)"})
    assert np.allclose(data[:, header.index("V_C")], r["V_C"], rtol=1e-11, atol=1e-14)  # %.12g
    # and it is not the default constant input
    r1 = lg.simulate(lg.load_model("rlc_series"), 0.1)
    assert abs(r1["V_C"][-1] - data[-1, header.index("V_C")]) > 0.1


# -------------------------------------------------------------------- check
def test_check_outputs_and_its_alias(capsys):
    assert main(["check", "rlc_series", "--outputs", "V_C*i_L"]) == 0
    capsys.readouterr()
    assert main(["check", "rlc_series", "--output", "V_C + i_L"]) == 1
    assert "V_C + i_L" in capsys.readouterr().out
    assert main(["check", "rlc_series", "--outputs", "V_C + i_L"]) == 1


NO_PINT = ("import sys\n"
           "sys.modules['pint'] = None\n"
           "from lineargraph.cli import main\n"
           "sys.exit(main(sys.argv[1:]))\n")


def test_check_without_pint_on_models_without_units(tmp_path):
    for name in lg.builtin_models():
        r = subprocess.run([sys.executable, "-c", NO_PINT, "check", name], capture_output=True,
                           text=True, timeout=300)
        assert r.returncode == 0, (name, r.stdout, r.stderr)
        assert "no unit or dimension problems" in r.stdout and "pint" not in r.stderr
    # a value with a unit still needs pint, and says so
    m = tmp_path / "u.py"
    m.write_text("import lineargraph as lg\n"
                 "system = lg.System('u')\n"
                 "system.voltage_source('Vs', 'a', value=1.0)\n"
                 "system.resistor('R', 'a', 'b', '100 mohm')\n"
                 "system.capacitor('C', 'b', value=1.0)\n")
    r = subprocess.run([sys.executable, "-c", NO_PINT, "check", str(m)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode in (1, 2) and "pint" in r.stdout + r.stderr, (r.stdout, r.stderr)
    assert "Traceback" not in r.stderr


def test_the_pint_free_units_are_pints():
    pint = pytest.importorskip("pint")
    from lineargraph.core import quantities as q
    from lineargraph.core.domains import DOMAINS

    reg = pint.UnitRegistry()
    units = {u for d in DOMAINS.values() for u in (d.across_unit, d.through_unit)}
    units |= {"N*m*s/rad", "(V)/(rad/s)", "kg*m^2", "m**3/Pa", "Pa*s/m**3", "J/K", "K/W",
              "F", "H", "ohm", "S", "T", "Wb", "C", "Hz", "1", "m/s^2", "(m/s)/(m**3/s)"}
    for u in sorted(units):
        d = q._si_dimension(u)
        assert d is not None, u
        dims = reg.get_dimensionality(u.replace("^", "**"))
        assert d.exps == tuple(q.Fraction(dims.get(b, 0)) for b in q._BASE_NAMES), u
    for u in ("g", "mH", "2*m", "rpm", "m^(1/2)", "degC", "N m", "kg*"):
        assert q._si_dimension(u) is None, u  # pint reads these


# ------------------------------------------------------------------ analyze
def test_analyze_rlc_series_modes_and_transfer_function(capsys):
    doc = run_json(capsys, "analyze", "rlc_series", "--format", "json")
    assert not doc["linearized"]
    assert [m["natural_frequency"] for m in doc["modes"]] == pytest.approx([100, 100])
    assert [m["damping_ratio"] for m in doc["modes"]] == pytest.approx([0.5, 0.5])
    assert [m["time_constant"] for m in doc["modes"]] == pytest.approx([0.02, 0.02])
    tf = {(d["input"], d["output"]): parse_expr(d["expr"]) for d in doc["transfer_functions"]}
    assert set(tf) == {("Vs", "i_L"), ("Vs", "V_C")}
    R, L, C = 10.0, 0.1, 1e-3
    s = sp.Symbol("s")
    for z in (0.3, 1j * 100, 5 + 40j):
        ref = 1 / (L * C * z ** 2 + R * C * z + 1)
        assert complex(tf[("Vs", "V_C")].subs(s, z)) == pytest.approx(ref, rel=1e-12)
        assert complex(tf[("Vs", "i_L")].subs(s, z)) == pytest.approx(C * z * ref, rel=1e-12)
    assert doc["dc_gains"] == {"i_L": {"Vs": pytest.approx(0, abs=1e-15)},
                               "V_C": {"Vs": pytest.approx(1.0)}}
    # the operating point at the model's input value Vs = 1: V_C = 1, i_L = 0
    assert doc["operating_point"]["inputs"] == {"Vs": 1.0}
    assert doc["operating_point"]["states"]["V_C"] == pytest.approx(1.0)
    assert doc["operating_point"]["states"]["i_L"] == pytest.approx(0.0, abs=1e-15)


def test_analyze_mass_spring_damper_and_text(capsys):
    doc = run_json(capsys, "analyze", "mass_spring_damper", "--format", "json")
    assert [m["natural_frequency"] for m in doc["modes"]] == pytest.approx([10, 10])
    assert [m["damping_ratio"] for m in doc["modes"]] == pytest.approx([0.1, 0.1])
    assert main(["analyze", "mass_spring_damper"]) == 0
    text = capsys.readouterr().out
    for part in ("Operating point:", "Modes:", "Transfer functions:", "DC gains:"):
        assert part in text


def test_analyze_two_tanks_dc_gains_and_param(capsys):
    v = lg.load_model("two_tanks").values
    doc = run_json(capsys, "analyze", "two_tanks", "--format", "json")
    # steady state: P_C2 = Rout Qin, P_C1 = (R12 + Rout) Qin
    assert doc["dc_gains"]["P_C2"]["Qin"] == pytest.approx(v["Rout"], rel=1e-12)
    assert doc["dc_gains"]["P_C1"]["Qin"] == pytest.approx(v["R12"] + v["Rout"], rel=1e-12)
    doc = run_json(capsys, "analyze", "two_tanks", "--format", "json", "--param", "Qin=2e-4",
                   "--param", "Rout=1e5", "--outputs", "P_C2")
    assert doc["operating_point"]["states"]["P_C2"] == pytest.approx(1e5 * 2e-4, rel=1e-12)
    assert doc["operating_point"]["states"]["P_C1"] == pytest.approx((1e5 + 1e5) * 2e-4)
    assert doc["dc_gains"] == {"P_C2": {"Qin": pytest.approx(1e5, rel=1e-12)}}


def test_analyze_dc_motor_against_the_independent_descriptor(tmp_path, capsys):
    system = lg.load_model("dc_motor_rack_pinion")
    doc = run_json(capsys, "analyze", "dc_motor_rack_pinion", "--format", "json")
    E, A, B, xnames, inputs, params = descriptor(system)
    vals = {p: system.values[str(p)] for p in params}
    En, An, Bn = (np.array(M.xreplace(vals).evalf(), dtype=float) for M in (E, A, B))
    lam = scipy.linalg.eigvals(An, En)
    lam = np.sort_complex(lam[np.isfinite(lam)])
    ours = np.sort_complex(np.array([complex(*m["eigenvalue"]) for m in doc["modes"]]))
    assert np.allclose(ours, lam, rtol=1e-8)
    # DC gains: 0 = A x + B u
    x = np.linalg.solve(An, -Bn[:, [inputs.index("Vs")]])
    for state in ("i_L", "U_m"):  # the thesis' states (the model keeps m in the tree)
        assert doc["dc_gains"][state]["Vs"] == pytest.approx(x[xnames.index(state), 0], rel=1e-8)
    # step and Bode plots, in Hz, written
    step, bode = tmp_path / "step.png", tmp_path / "bode.png"
    assert main(["analyze", "dc_motor_rack_pinion", "--step", str(step), "--bode", str(bode),
                 "--hz", "--inputs", "Vs", "--outputs", "U_m"]) == 0
    assert step.stat().st_size > 1000 and bode.stat().st_size > 1000


def test_analyze_json_is_alone_on_stdout_and_out_file(tmp_path, capsys):
    step, out = tmp_path / "s.png", tmp_path / "a.json"
    assert main(["analyze", "rlc_series", "--format", "json", "--step", str(step)]) == 0
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert doc["files"] == [str(step)] and "wrote" in cap.err
    assert main(["analyze", "rlc_series", "--format", "json", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["modes"] == doc["modes"]


@pytest.mark.parametrize("argv, names", [
    (["--inputs", "Xs"], ["--inputs Xs", "Vs"]),
    (["--outputs", "i_Q"], ["--outputs 'i_Q'"]),
    (["--step", "s.xyz"], ["--step", "s.xyz", ".png"]),
    (["--bode", "no_dir/b.png"], ["--bode", "no_dir"]),
    (["--param", "R=abc"], ["--param R", "not a number"]),
    (["--param", "Rx=1"], ["Rx"]),
])
def test_analyze_bad_flag_is_one_line(argv, names, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["analyze", "rlc_series"] + argv) == 2
    one_error_line(capsys, *names)


def test_analyze_without_equilibrium_reports_it(tmp_path, capsys):
    """A free mass (force source on a mass): A = 0, no unique equilibrium, no DC gain."""
    s = lg.System("free mass"); s.force_source("F", "v", value=1.0); s.mass("m", "v", value=2.0)
    path = tmp_path / "free.json"
    s.save(str(path))
    doc = run_json(capsys, "analyze", str(path), "--format", "json")
    assert doc["operating_point"] is None and doc["operating_point_error"]
    assert doc["dc_gains"] is None and "U_m" in doc["dc_gain_error"]
    assert doc["modes"][0]["eigenvalue"] == [0.0, 0.0] and doc["modes"][0]["time_constant"] is None
    tf = parse_expr(doc["transfer_functions"][0]["expr"])
    assert sp.simplify(tf - 1 / (2.0 * sp.Symbol("s"))) == 0  # U_m/F = 1/(m s)


# --------------------------------------------------------------------- help
def test_every_option_has_a_help_text_and_its_default():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, type(parser._subparsers._actions[-1])))
    for name, p in sub.choices.items():
        text = p.format_help()
        for action in p._actions:
            if not action.option_strings or action.dest in ("help", "debug"):
                continue
            assert action.help, (name, action.option_strings)
            assert "(default" in p._get_formatter()._get_help_string(action), \
                (name, action.option_strings)
        assert "%(default" not in text and "(default: None)" not in text, name
    with pytest.raises(ArgumentError):
        from lineargraph.cli import _pairs
        _pairs(["x"], "--x0", "V_C=1")
