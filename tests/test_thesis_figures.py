"""The figures of ``examples/thesis_figures.py`` show what they are about:
every file is written, quantities in different units are on axes of their
own, 4.10 reaches 0.1 s, 6.1's errors are on a log axis where 2e-5 and 3e-3
m/s both read, 6.2 zooms on the steady part, the PI figure has the growing
element; and the README's account of the growing element's 29 m/s start.

The figures are read from ``thesis_figures.DRAWN`` (what each axis draws),
not from the pixels.  The whole script runs once (about 15 s).
"""

import importlib
import math
import os
import sys

import numpy as np
import pytest

import lineargraph as lg
from helpers import ROOT

FIGURES = ["fig3_16_current.png", "fig3_17_velocity.png", "fig4_9_complete_system.png",
           "fig4_10_first_0.1s.png", "fig4_11_velocities.png", "fig6_1_errors_control.png",
           "fig6_2_closed_loop.png", "pi_saturated_loops.png"]


def _module(name, folder):
    path = os.path.join(ROOT, folder)
    if path not in sys.path:
        sys.path.insert(0, path)
    return importlib.import_module(name)


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    tf = _module("thesis_figures", "examples")
    out = tmp_path_factory.mktemp("figures")
    assert tf.main([str(out)]) == 0
    return out, tf.DRAWN


def _axis(drawn, ylabel):
    found = [a for a in drawn["axes"] if a["ylabel"] == ylabel]
    assert found, f"no axis labelled {ylabel!r}"
    return found


def test_every_figure_is_written(figures):
    out, drawn = figures
    for name in FIGURES:
        path = out / name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        assert name in drawn


@pytest.mark.parametrize("name, derived, thesis", [("fig3_16_current.png", "i_L [A]", "U_m [m/s]"),
                                                    ("fig3_17_velocity.png", "U_m [m/s]",
                                                     "i_L [A]")])
def test_chapter3_thesis_curve_is_on_its_own_axis_in_its_unit(figures, name, derived, thesis):
    _, drawn = figures
    (ax_d,), (ax_t,) = _axis(drawn[name], derived), _axis(drawn[name], thesis)
    assert all(lab.startswith("derived") for lab in ax_d["lines"])
    assert all(lab.startswith("thesis code") for lab in ax_t["lines"])
    # the derived curve fills its axis: its final value is at least half the axis' top
    ((_, y),) = ax_d["lines"].values()
    assert y[-1] > 0.5 * ax_d["ylim"][1]
    if derived.startswith("U_m"):
        assert y[-1] == pytest.approx(1.014, abs=0.01) and ax_d["ylim"][1] < 2.0
    assert any("y(:," in text for text in drawn[name]["texts"])


def test_fig4_10_reaches_0_1_s_on_a_dense_grid(figures):
    _, drawn = figures
    for ax in drawn["fig4_10_first_0.1s.png"]["axes"]:
        for label, (t, _) in ax["lines"].items():
            assert t[0] == 0.0 and t[-1] == pytest.approx(0.1, abs=1e-12), label
        t, _ = ax["lines"]["derived model (stick-slip)"]
        assert t.size >= 2001 and np.max(np.diff(t)) <= 0.1 / 2000 * (1 + 1e-9)


def test_fig4_11_active_channel_on_a_mm_per_s_axis(figures):
    _, drawn = figures
    (ax,) = _axis(drawn["fig4_11_velocities.png"], "U_m_ac [m/s]")
    assert set(ax["lines"]) == {"U_m_ac (derived)", "U_m_ac (thesis code)"}
    assert ax["ylim"][1] < 0.01  # the channel's ~4 mm/s fills the axis
    _, y = ax["lines"]["U_m_ac (derived)"]
    assert y[-1] > 0.3 * ax["ylim"][1]
    (ax_ge,) = _axis(drawn["fig4_11_velocities.png"], "U_m_ge [m/s]")
    assert max(np.max(y) for _, y in ax_ge["lines"].values()) > 20  # the start's spike


def test_fig6_1_errors_on_a_log_axis_and_in_words(figures):
    _, drawn = figures
    fig = drawn["fig6_1_errors_control.png"]
    (ax,) = _axis(fig, "|error of velocity| [m/s]")
    assert ax["yscale"] == "log"
    e_ac = ax["lines"]["active channel, derived model"][1][-1]
    e_ge = ax["lines"]["growing element, derived model"][1][-1]
    # the channel's error is Vs/Kp (about 2.2e-5 m/s), the stuck element's the set point
    assert 1e-5 < e_ac < 5e-5
    assert e_ge == pytest.approx(3e-3, rel=1e-6)
    lo, hi = ax["ylim"]
    assert lo < e_ac and e_ge < hi and math.log10(e_ge / e_ac) > 2
    assert any("stuck" in text and "2.24e-05" in text for text in fig["texts"])


def test_fig6_2_zooms_on_the_steady_current_and_the_stuck_element(figures):
    _, drawn = figures
    fig = drawn["fig6_2_closed_loop.png"]
    assert len(fig["axes"]) == 8
    whole, zoom = _axis(fig, "i_L [A]")
    i_end = zoom["lines"]["derived model"][1][-1]
    assert i_end == pytest.approx(2.48, abs=0.01)
    assert zoom["ylim"][0] < i_end < zoom["ylim"][1] and zoom["ylim"][1] - zoom["ylim"][0] < 0.5
    assert whole["ylim"][1] - whole["ylim"][0] > 1000  # the transient's scale
    _, zoom_ge = _axis(fig, "U_m_ge [m/s]")
    assert zoom_ge["ylim"][1] - zoom_ge["ylim"][0] < 0.01  # 0 and 3 mm/s both read


def test_pi_figure_has_the_growing_element(figures):
    _, drawn = figures
    (ax,) = _axis(drawn["pi_saturated_loops.png"], "U_m_ge [m/s]")
    assert len(ax["lines"]) == 2
    for t, y in ax["lines"].values():
        assert np.all(y[t > 0.01] == 0.0)  # stuck after its first millisecond
    assert ax["ylim"][1] < 0.01


def test_readme_growing_element_start_is_the_half_oscillation():
    """The README's 29 m/s at 0.5 ms: before the spring catches it, the
    element is a mass pushed by ``A*Ps - Fc`` against a spring, an undamped
    half oscillation: peak ``(A*Ps - Fc)/sqrt(K*m_ge)`` at a quarter period."""
    ch4 = _module("eversion_robot", "models")
    p = ch4.THESIS
    peak = (p["A"] * p["Ps"] - p["Fc"]) / math.sqrt(p["K"] * p["m_ge"])
    t_peak = math.pi / 2 * math.sqrt(p["m_ge"] / p["K"])
    r = lg.simulate(ch4.build("thesis"), 2e-3, n_points=4001)
    k = int(np.argmax(r["U_m_ge"]))
    assert r["U_m_ge"][k] == pytest.approx(peak, rel=0.03)  # the viscous terms take ~1.4%
    assert r.t[k] == pytest.approx(t_peak, rel=0.02)
    assert [t for t, lab in r.events if "stops" in lab][0] == pytest.approx(2 * t_peak, rel=0.02)
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    assert f"{peak:.1f} m/s" in readme and f"{t_peak * 1e3:.2f} ms" in readme
