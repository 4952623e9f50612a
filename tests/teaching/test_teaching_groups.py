"""The subsystem grouping (``System.include``) in the element table and
the linear-graph drawing."""

import matplotlib

matplotlib.use("Agg")

import lineargraph as lg
from lineargraph.teaching.tables import element_table


def _two_motors():
    motor = lg.components.dc_motor()
    s = lg.System("two motors"); s.voltage_source("Vs", "a")
    s.include(motor, "m1", connect={"pos": "a", "shaft": "w1"})
    s.include(motor, "m2", connect={"pos": "a", "shaft": "w2"})
    s.inertia("JL", "w2")
    return s


def test_element_table_group_column():
    s = _two_motors()
    plain = element_table(s)
    t = element_table(s, groups=True)
    assert t.headers == plain.headers + ("group",)
    assert [r[:-1] for r in t.rows] == list(plain.rows)
    groups = {r[0]: r[-1] for r in t.rows}
    assert groups["Vs"] == "" and groups["JL"] == ""
    assert {e for e, g in groups.items() if g == "m2"} == {"m2_R", "m2_L", "m2_motor", "m2_J",
                                                           "m2_B"}
    assert "| m1_L | inductor |" in t.to_markdown() and "| m1 |" in t.to_markdown()


def test_drawing_boxes_each_group_round_its_nodes():
    s = _two_motors()
    fig = s.draw("graph", groups=True)
    ax = fig.axes[0]
    boxes = {p.get_gid(): p for p in ax.patches if (p.get_gid() or "").startswith("group:")}
    assert set(boxes) == {"group:m1", "group:m2"}
    texts = {t.get_text() for t in ax.texts}
    assert {"m1", "m2"} <= texts
    # each box holds the nodes of its motor's branches
    from lineargraph.teaching.drawing import layout
    pos, _ = layout(s)
    def inside(label, n):
        b = boxes[f"group:{label}"].get_bbox()
        return b.x0 <= pos[n][0] <= b.x1 and b.y0 <= pos[n][1] <= b.y1

    assert all(inside("m2", n) for n in ("a", "m2_b", "m2_c", "w2"))
    assert all(inside("m1", n) for n in ("a", "m1_b", "m1_c", "w1"))
    assert not inside("m1", "w2")
    assert not any((p.get_gid() or "").startswith("group:") for p in s.draw("graph").axes[0].patches)
