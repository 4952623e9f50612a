"""Drawings of the linear graph, normal tree and links (Agg backend)."""

import os

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

import lineargraph as lg  # noqa: E402
from lineargraph.cli import main  # noqa: E402
from lineargraph.teaching.drawing import (LINK_STYLE, TREE_STYLE, TYPE_COLORS, branch_artists,  # noqa: E402
                                 draw, layout)

from helpers import model_path  # noqa: E402
import systems  # noqa: E402
from systems import chapter3, chapter4  # noqa: E402


def labels(ax):
    return {t.get_gid()[len("label:"):]: t for t in ax.texts
            if (t.get_gid() or "").startswith("label:")}


def check_panels(system, fig, tree):
    graph, tree_ax, links_ax = fig.axes[:3]
    branches = set(system.branches)
    # one arc and one label per branch in the graph panel
    arcs = branch_artists(graph)
    assert set(arcs) == branches
    assert set(labels(graph)) == branches
    assert all(labels(graph)[b].get_text() == b for b in branches)
    # tree panel: the tree branches only, solid and heavy
    tarcs = branch_artists(tree_ax)
    assert set(tarcs) == set(tree.tree)
    for a in tarcs.values():
        assert a.get_linestyle() in ("-", "solid")
        assert a.get_linewidth() == pytest.approx(TREE_STYLE["linewidth"])
    # links panel: the links only, dashed and thinner
    larcs = branch_artists(links_ax)
    assert set(larcs) == set(tree.links)
    for a in larcs.values():
        assert a.get_linestyle() in ("--", "dashed")
        assert a.get_linewidth() < TREE_STYLE["linewidth"]
    # in the graph panel each branch has the style of its role
    for b, a in arcs.items():
        want = TREE_STYLE if b in tree.tree else LINK_STYLE
        assert a.get_linewidth() == pytest.approx(want["linewidth"])
    # colour by energy type
    for b, a in arcs.items():
        assert matplotlib.colors.to_hex(a.get_edgecolor()) == TYPE_COLORS[tree.etypes[b]]
    # two-ports drawn as linked pairs
    pairs = {c.get_gid() for c in graph.get_children() if (c.get_gid() or "").startswith("pair:")}
    want = {f"pair:{n}" for n, e in system.elements.items() if e.etype.is_two_port}
    assert pairs == want


def test_chapter3(tmp_path):
    s = chapter3()
    fig = draw(s, keep_in_tree=["m"])
    check_panels(s, fig, s.normal_tree(keep_in_tree=["m"]))
    out = tmp_path / "ch3.png"
    fig.savefig(out, dpi=60)
    assert out.stat().st_size > 10000


def test_chapter4_readable_layout(tmp_path):
    s = chapter4()
    fig = draw(s)
    check_panels(s, fig, s.normal_tree())
    fig.savefig(tmp_path / "ch4.png", dpi=60)
    pos, boxes = layout(s)
    assert len(boxes) == 4  # electrical, rotational, translational, fluid
    # grounds at the bottom of their component, every other node above
    for g in ("gnd_e", "gnd_r", "gnd_t", "gnd_f"):
        assert pos[g][1] == 0
    assert all(y > 0 for n, y in ((n, p[1]) for n, p in pos.items()) if not n.startswith("gnd"))
    # no two nodes on top of each other
    pts = list(pos.values())
    assert len({(round(x, 6), round(y, 6)) for x, y in pts}) == len(pts)
    # parallel branches between the same nodes do not coincide: their labels are apart
    lab = labels(fig.axes[0])
    xy = [t.get_position() for t in lab.values()]
    for i in range(len(xy)):
        for j in range(i + 1, len(xy)):
            d = ((xy[i][0] - xy[j][0]) ** 2 + (xy[i][1] - xy[j][1]) ** 2) ** 0.5
            assert d > 0.3


@pytest.mark.parametrize("name", sorted(systems.NOTEBOOK_SYSTEMS))
def test_notebook_systems(name, tmp_path):
    s = systems.NOTEBOOK_SYSTEMS[name]()
    fig = s.draw()
    check_panels(s, fig, s.normal_tree())
    fig.savefig(tmp_path / f"{name}.png", dpi=50)


def test_single_views():
    s = chapter3()
    for view, want in (("graph", set(s.branches)), ("tree", set(s.normal_tree().tree)),
                       ("links", set(s.normal_tree().links))):
        fig = draw(s, view=view, legend=False)
        assert len(fig.axes) == 1
        assert set(branch_artists(fig.axes[0])) == want


def test_errors():
    s = chapter3()
    with pytest.raises(lg.LineargraphError, match="unknown view 'side'"):
        draw(s, view="side")
    with pytest.raises(TypeError, match="colour"):
        draw(s, colour="red")


def test_cli(tmp_path, capsys):
    out = tmp_path / "g.png"
    assert main(["draw", model_path("eversion_robot.py"), "--out", str(out), "--view", "tree"]) == 0
    assert out.exists() and out.stat().st_size > 5000
    assert main(["draw", model_path("dc_motor_rack_pinion.py"), "--out", str(tmp_path / "a.png"),
                 "--parameter-set", "corrected"]) == 0
    assert main(["draw", "nope.py", "--out", str(tmp_path / "b.png")]) == 2
    assert "no model file" in capsys.readouterr().err
    assert not os.path.exists(tmp_path / "b.png")
