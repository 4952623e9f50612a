"""What can be checked of the drawings as pictures (issue 15), measured in
display units with the Agg renderer: bonds that start and end on their
labels' boxes, half-arrows and causal strokes attached to the bond's ends,
no two texts overlapping, no label on an arrow, a legend of what is drawn,
dependent storage marked exactly where the normal tree puts it.

Every system of ``tests/systems.py`` and every model of ``models/``.

To look at them all: ``PYTHONPATH=tests python tests/teaching/test_drawing_geometry.py OUT``
writes ``OUT/<system>_graph.png`` (:func:`lineargraph.teaching.draw`, all
views) and ``OUT/<system>_bond.png`` (:func:`draw_bond_graph`) for each."""

import os

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402

import lineargraph as lg  # noqa: E402
from lineargraph.core.elements import EnergyType  # noqa: E402
from lineargraph.teaching.bondgraph import (assign_causality, bond_graph,  # noqa: E402
                                            draw_bond_graph, modulus)
from lineargraph.teaching.drawing import branch_artists, draw  # noqa: E402

import systems  # noqa: E402
from helpers import model_files  # noqa: E402

TOL = 0.75  # display pixels


def bridge():
    """A bridge: its junction structure has a loop (one bond runs below the chain)."""
    s = lg.System("bridge")
    s.voltage_source("Vs", "a"); s.resistor("R1", "a", "b"); s.resistor("R2", "a", "c")
    s.capacitor("C3", "b"); s.resistor("R4", "c"); s.resistor("R5", "b", "c")
    return s


def two_parts():
    """Two systems in one: two components, drawn one above the other."""
    s = lg.System("two parts")
    s.voltage_source("Vs", "a"); s.resistor("R", "a", "b"); s.capacitor("C", "b")
    s.force_source("F", "v"); s.mass("m", "v"); s.damper("b", "v")
    return s


def _systems():
    out = dict(systems.CAUSALITY_SYSTEMS)
    out.update(rc=systems.rc, mass_damper=systems.mass_damper, free_mass=systems.free_mass,
               bridge=bridge, two_parts=two_parts)
    for path in model_files():
        out["model:" + os.path.basename(path)[:-3]] = (lambda p=path: lg.load_model(p))
    return out


SYSTEMS = _systems()


def rendered(fig):
    FigureCanvasAgg(fig)
    r = fig.canvas.get_renderer()
    fig.draw(r)
    return r


def by_gid(artists, prefix):
    return {a.get_gid()[len(prefix):]: a for a in artists
            if (a.get_gid() or "").startswith(prefix)}


def boundary_distance(p, bb):
    """Distance of point ``p`` from the boundary of the box ``bb``."""
    x, y = p
    inside = bb.x0 <= x <= bb.x1 and bb.y0 <= y <= bb.y1
    if inside:
        return min(x - bb.x0, bb.x1 - x, y - bb.y0, bb.y1 - y)
    dx = max(bb.x0 - x, 0.0, x - bb.x1)
    dy = max(bb.y0 - y, 0.0, y - bb.y1)
    return float(np.hypot(dx, dy))


def overlap(a, b, margin=0.0):
    """True if the boxes overlap by more than ``margin`` pixels both ways."""
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > margin
            and min(a.y1, b.y1) - max(a.y0, b.y0) > margin)


def text_boxes(fig, r):
    """Every visible text of the figure with its box (the bbox patch when it has one)."""
    hidden = set()  # tick labels of the axes turned off
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            hidden.update(axis.findobj(matplotlib.text.Text))
    texts = [t for t in fig.findobj(matplotlib.text.Text)
             if t.get_visible() and t.get_text() and t not in hidden]
    out = []
    for t in texts:
        patch = t.get_bbox_patch()
        bb = patch.get_window_extent(r) if patch is not None else t.get_window_extent(r)
        out.append((t, bb))
    return out


def assert_no_text_overlaps(fig, r):
    boxes = text_boxes(fig, r)
    for i, (t1, b1) in enumerate(boxes):
        for t2, b2 in boxes[i + 1:]:
            assert not overlap(b1, b2), (t1.get_text(), t2.get_text(), b1, b2)


# ------------------------------------------------------------- bond graph
def _display(ax, line):
    return ax.transData.transform(line.get_xydata())


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_bond_graph_geometry(name):
    check_bond_graph(SYSTEMS[name](), name)


def check_bond_graph(s, name):
    """Every check of the bond-graph drawing of system ``s``."""
    bg = bond_graph(s)
    c = assign_causality(bg)
    fig = draw_bond_graph(bg, c)
    r = rendered(fig)
    ax = fig.axes[0]
    boxes = {n: p.get_window_extent(r) for n, p in by_gid(ax.patches, "bgbox:").items()}
    assert set(boxes) == set(bg.graph.nodes)
    labels = by_gid(ax.texts, "bg:")
    # readable labels: kind:name, the junction's kind, each inside its box
    for n, e in bg.elements.items():
        want = e.kind if e.kind in ("0", "1") else f"{e.letter}:{e.name}"
        assert labels[n].get_text() == want
        tb = labels[n].get_window_extent(r)
        assert boxes[n].x0 - TOL <= tb.x0 and tb.x1 <= boxes[n].x1 + TOL
        assert boxes[n].y0 - TOL <= tb.y0 and tb.y1 <= boxes[n].y1 + TOL
    mods = by_gid(ax.texts, "bgmod:")
    assert set(mods) == {n for n, e in bg.elements.items() if e.kind in ("TF", "GY")}
    for n, t in mods.items():
        letter = "m" if bg.elements[n].kind == "TF" else "r"
        assert t.get_text() == f"{letter} = {modulus(bg, n)}"
    lines = {p: by_gid(ax.lines, p) for p in ("bond:", "halfarrow:", "stroke:")}
    keys = {str(k) for _, _, k in bg.graph.edges(keys=True)}
    assert set(lines["bond:"]) == set(lines["halfarrow:"]) == set(lines["stroke:"]) == keys
    for _, _, k, d in bg.graph.edges(keys=True, data=True):
        pts = _display(ax, lines["bond:"][str(k)])  # two points, or a path round a loop
        a, b = pts[0], pts[-1]
        tail, head = d["tail"], d["head"]
        # the bond runs from the tail's box boundary to the head's
        assert boundary_distance(a, boxes[tail]) < TOL, (name, k, tail)
        assert boundary_distance(b, boxes[head]) < TOL, (name, k, head)
        assert np.hypot(*(b - a)) > 15  # and is visible
        # it passes through no other box
        seg = matplotlib.path.Path(pts)
        for n, bb in boxes.items():
            if n not in (tail, head):
                assert not seg.intersects_bbox(bb, filled=False), (name, k, n)
        u_head = (pts[-1] - pts[-2]) / np.hypot(*(pts[-1] - pts[-2]))
        u_tail = (pts[0] - pts[1]) / np.hypot(*(pts[0] - pts[1]))
        # the half-arrow starts at the head end, its barb off the bond, back towards the tail
        h0, h1 = _display(ax, lines["halfarrow:"][str(k)])
        assert np.hypot(*(h0 - b)) < TOL
        w = h1 - h0
        along, across = np.dot(w, u_head), u_head[0] * w[1] - u_head[1] * w[0]
        assert along < -3 and abs(across) > 3
        # the causal stroke lies across the end away from the effort's source
        s0, s1 = _display(ax, lines["stroke:"][str(k)])
        end, u_ = (b, u_head) if c.effort_from[k] == tail else (a, u_tail)
        assert np.hypot(*((s0 + s1) / 2 - end)) < TOL, (name, k)
        assert abs(np.dot(s1 - s0, u_)) < TOL and np.hypot(*(s1 - s0)) > 5
    # no two boxes overlap, no text overlaps another (the title included)
    ns = sorted(boxes)
    for i, n in enumerate(ns):
        for m in ns[i + 1:]:
            assert not overlap(boxes[n], boxes[m]), (n, m)
    assert_no_text_overlaps(fig, r)
    title = ax.title.get_window_extent(r)
    assert all(not overlap(title, bb) for bb in boxes.values())
    assert "integral" in ax.title.get_text() and "derivative" in ax.title.get_text()


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_bond_directions_follow_power(name):
    """Half-arrows: power flows out of every source, into every storage
    element and R, through every TF and GY (one bond in, one out)."""
    bg = bond_graph(SYSTEMS[name]())
    for n, e in bg.elements.items():
        ins = sum(d["head"] == n for _, _, d in bg.graph.edges(n, data=True))
        outs = sum(d["tail"] == n for _, _, d in bg.graph.edges(n, data=True))
        if e.kind in ("Se", "Sf"):
            assert (ins, outs) == (0, 1), n
        elif e.kind in ("C", "I", "R"):
            assert (ins, outs) == (1, 0), n
        elif e.kind in ("TF", "GY"):
            assert (ins, outs) == (1, 1), n


def test_bond_graph_loop_runs_below():
    bg = bond_graph(bridge())
    fig = draw_bond_graph(bg)
    lines = by_gid(fig.axes[0].lines, "bond:")
    routed = [k for k, line in lines.items() if len(line.get_xydata()) == 4]
    assert len(routed) == 1  # the one loop of its junction structure
    low = lines[routed[0]].get_xydata()[1:3, 1]
    assert (low < min(l.get_xydata()[:, 1].min() for k, l in lines.items()
                      if k not in routed)).all()


def test_bond_graph_known_structure():
    # two masses: power from F through m1's junction and the spring's to m2
    bg = bond_graph(systems.two_masses())
    arrows = {(d["tail"], d["head"]) for _, _, d in bg.graph.edges(data=True)}
    assert {("Se:F", "1:v1"), ("1:v1", "0:k"), ("0:k", "1:v2"), ("0:k", "C:k")} <= arrows
    # moduli: motor V = Kt*Omega is a GY of Kt, gear Omega_1 = n*Omega_2 a TF of 1/n
    # (e1 = e2/n: torque), the piston a TF of A (F = A*P, Q = A*U)
    bg = bond_graph(systems.chapter4())
    assert str(modulus(bg, "motor")) == "Kt" and str(modulus(bg, "gear")) == "1/n"
    assert str(modulus(bg, "piston")) == "A" and str(modulus(bg, "TF:rack")) == "1/rho"
    with pytest.raises(lg.LineargraphError, match="'K' is no TF or GY"):
        modulus(bg, "K")


def test_bond_graph_on_a_small_axes():
    """On a given (small) axes the text shrinks with the drawing: the bonds
    still end on the boxes."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 2))
    ax = fig.add_subplot(1, 1, 1)
    bg = bond_graph(systems.chapter3())
    draw_bond_graph(bg, ax=ax)
    r = rendered(fig)
    boxes = {n: p.get_window_extent(r) for n, p in by_gid(ax.patches, "bgbox:").items()}
    for _, _, k, d in bg.graph.edges(keys=True, data=True):
        a, b = _display(ax, by_gid(ax.lines, "bond:")[str(k)])
        assert boundary_distance(a, boxes[d["tail"]]) < TOL
        assert boundary_distance(b, boxes[d["head"]]) < TOL
    for t in by_gid(ax.texts, "bg:").values():
        assert t.get_fontsize() < 10


# ----------------------------------------------------------- linear graph
LEGEND = {EnergyType.A: "A-type (across storage)", EnergyType.T: "T-type (through storage)",
          EnergyType.D: "D-type (dissipator)", EnergyType.ACROSS_SOURCE: "across source",
          EnergyType.THROUGH_SOURCE: "through source",
          EnergyType.TRANSFORMER: "transformer port", EnergyType.GYRATOR: "gyrator port"}


def expected_legend(s, tree, shown):
    want = {LEGEND[tree.etypes[b]] for b in shown}
    if set(shown) & set(tree.tree):
        want.add("tree branch")
    if set(shown) - set(tree.tree):
        want.add("link")
    if any(e.etype.is_two_port and set(e.branches) <= set(shown) for e in s.elements.values()):
        want.add("two-port pair")
    if set(tree.dependent) & set(shown):
        want.add("dependent storage (not a state)")
    return want


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_linear_graph_geometry(name):
    check_linear_graph(SYSTEMS[name](), name)


def check_linear_graph(s, name):
    """Every check of the linear-graph drawing (all views) of system ``s``."""
    tree = s.normal_tree()
    fig = draw(s)
    r = rendered(fig)
    assert_no_text_overlaps(fig, r)
    for ax, shown in zip(fig.axes, (tree.etypes, tree.tree, tree.links)):
        arcs = branch_artists(ax)
        paths = {b: [matplotlib.path.Path(poly) for poly in  # curves flattened, closed right
                     a.get_transform().transform_path(a.get_path()).to_polygons(closed_only=False)]
                 for b, a in arcs.items()}
        texts = [t for t in ax.texts if t.get_text()]
        # no label, node name or title on an arrow
        for t in texts:
            patch = t.get_bbox_patch()
            bb = (patch if patch is not None else t).get_window_extent(r)
            for b, polys in paths.items():
                assert not any(p.intersects_bbox(bb, filled=False) for p in polys), \
                    (name, t.get_text(), b)
        # the ground's name clear of its symbol
        names = by_gid(ax.texts, "node-label:")
        for n, syms in _grouped(ax.lines, "ground:").items():
            tb = names[n].get_window_extent(r)
            for line in syms:
                assert not overlap(tb, line.get_window_extent(r), margin=-1.0), (name, n)
        # dependent storage marked exactly where the tree has it
        marks = by_gid(ax.lines, "dependent:")
        assert set(marks) == set(tree.dependent) & set(shown)
    # the legend: exactly the kinds and styles drawn
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert legend == expected_legend(s, tree, tree.etypes)


def _grouped(artists, prefix):
    out = {}
    for a in artists:
        gid = a.get_gid() or ""
        if gid.startswith(prefix):
            out.setdefault(gid[len(prefix):], []).append(a)
    return out


def test_legend_of_one_view():
    s = systems.chapter3()
    tree = s.normal_tree()
    fig = draw(s, view="tree")
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert legend == expected_legend(s, tree, tree.tree)
    assert "link" not in legend and "D-type (dissipator)" in legend  # R is in the tree
    assert "dependent storage (not a state)" not in legend  # J1, J2 are links
    fig = draw(systems.rlc_series(), view="links")
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert legend == {"T-type (through storage)", "link"}


def test_dependent_storage_marked():
    """A current source in series with an inductor: the inductor is
    dependent storage (order 0) and is marked; the gear's J1 too."""
    s = lg.System("Is, L"); s.current_source("Is", "a"); s.inductor("L", "a", "b")
    s.resistor("R", "b")
    assert s.normal_tree().dependent == ("L",)
    fig = draw(s, view="graph")
    assert set(by_gid(fig.axes[0].lines, "dependent:")) == {"L"}
    fig = draw(systems.gear_two_inertias(), view="graph")
    assert set(by_gid(fig.axes[0].lines, "dependent:")) == {"J1"}
    assert "dependent storage (not a state)" in {t.get_text() for t in fig.legends[0].get_texts()}


def render_all(folder, dpi=90):
    """Every system's linear-graph and bond-graph drawings as PNG files in ``folder``."""
    os.makedirs(folder, exist_ok=True)
    for name, build in sorted(SYSTEMS.items()):
        s = build()
        stem = os.path.join(folder, name.replace("model:", "model_"))
        draw(s).savefig(f"{stem}_graph.png", dpi=dpi)
        draw_bond_graph(bond_graph(s)).savefig(f"{stem}_bond.png", dpi=dpi)


if __name__ == "__main__":
    import sys

    render_all(sys.argv[1])
