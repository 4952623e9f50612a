"""Drawings of the linear graph, its normal tree and its links (matplotlib).

Layout, computed without manual help: the system graph splits into its
connected components (one per domain, or per group of domains joined by
one-domain two-ports such as a gear); each component is drawn in its own
column with its reference node (ground) at the bottom and the other nodes
in rows by breadth-first distance from it, ordered in each row by the mean
position of their neighbours in the row below.  Every branch is an oriented
arc (arrow from ``n1`` to ``n2``); several branches between the same two
nodes get different curvatures so they do not overlap.  Branches are
coloured by energy type, labelled with their name, drawn solid and heavy
when in the normal tree and dashed when links.  The two ports of a
transformer or gyrator are joined by a dotted connector of the same colour.

Labels are placed, one after the other, at the candidate position (beside
a branch's arc, at several points along it, on either side; around a node;
under or beside a ground bar) that overlaps least with the labels already
placed, the arcs, the ground bars and symbols and the node markers; their
sizes are measured with the renderer at the drawing's scale.  A storage
element that the normal tree makes dependent storage (``tree.dependent``)
carries a white diamond on its arc.  The legend lists only the energy
types, styles and marks the drawing shows.

Every branch arc carries ``gid = "branch:<branch>"`` and every branch label
``gid = "label:<branch>"``; two-port connectors ``gid = "pair:<element>"``;
node markers ``gid = "node:<node>"`` (a ground bar for a ground node), node
labels ``gid = "node-label:<node>"``, ground symbols ``gid = "ground:<node>"``,
component titles ``gid = "domain:<title>"``, dependent-storage diamonds
``gid = "dependent:<branch>"``.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import lineargraph as lg
>>> s = lg.System("RLC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.inductor("L", "b", "c"); s.capacitor("C", "c")
>>> fig = draw(s, view="all")
>>> len(fig.axes), sorted(branch_artists(fig.axes[0]))
(3, ['C', 'L', 'R', 'Vs'])
"""

from collections import defaultdict, deque

import networkx as nx

from ..core.domains import DOMAINS
from ..core.elements import EnergyType
from .._api import check_kwargs, checked_arguments
from ..exceptions import ArgumentError
from ._geometry import points_per_unit, renderer, text_size_pt
from ..core.arguments import expect_system

__all__ = ["draw", "layout", "branch_artists", "TYPE_COLORS", "TREE_STYLE", "LINK_STYLE",
           "VIEWS"]

#: Colour of each energy type.
TYPE_COLORS = {
    EnergyType.A: "#1f77b4",  # blue
    EnergyType.T: "#2ca02c",  # green
    EnergyType.D: "#d62728",  # red
    EnergyType.ACROSS_SOURCE: "#9467bd",  # purple
    EnergyType.THROUGH_SOURCE: "#e377c2",  # pink
    EnergyType.TRANSFORMER: "#8c564b",  # brown
    EnergyType.GYRATOR: "#ff7f0e",  # orange
}

_TYPE_LEGEND = {
    EnergyType.A: "A-type (across storage)",
    EnergyType.T: "T-type (through storage)",
    EnergyType.D: "D-type (dissipator)",
    EnergyType.ACROSS_SOURCE: "across source",
    EnergyType.THROUGH_SOURCE: "through source",
    EnergyType.TRANSFORMER: "transformer port",
    EnergyType.GYRATOR: "gyrator port",
}

#: Line style of tree branches and of links.
TREE_STYLE = {"linestyle": "-", "linewidth": 3.0}
LINK_STYLE = {"linestyle": "--", "linewidth": 1.4}

#: The views of :func:`draw`: the graph, the normal tree, the links, or all three side by side.
VIEWS = ("graph", "tree", "links", "all")


def _grounds(system):
    return {d.ground for d in DOMAINS.values()} | set(system.grounds)


def _ground_counts(system):
    grounds = _grounds(system)
    cnt = defaultdict(int)
    for u, v in system.graph.edges():
        if u in grounds and v not in grounds:
            cnt[v] += 1
        elif v in grounds and u not in grounds:
            cnt[u] += 1
    return cnt


@checked_arguments
def layout(system, dx=1.0, dy=2.2, gap=1.2, fan=1.2):
    """Node positions ``{node: (x, y)}`` and component boxes.

    Parameters
    ----------
    system : lineargraph.System
    dx : float
        Minimum horizontal space between nodes of a row.
    dy : float
        Vertical spacing of rows (the ground is row 0).
    gap : float
        Extra space between components.
    fan : float
        Horizontal spacing of the ground ends of the branches that join one
        node to the ground (each node gets room for its fan).

    Returns
    -------
    pos : dict
        Node to ``(x, y)``; a ground node's x is the middle of its bar.
    boxes : list of tuple
        ``(x_left, x_right, y_top, title)`` of each component.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> pos, boxes = layout(s)
    >>> pos["gnd_e"][1] < pos["a"][1], len(boxes)
    (True, 1)
    """
    expect_system(system, layout)

    g = nx.Graph()
    for u, v in system.graph.edges():
        g.add_edge(u, v)
    grounds = _grounds(system)
    gcount = _ground_counts(system)
    comps = sorted(nx.connected_components(g), key=lambda c: _comp_key(system, c))
    pos, boxes = {}, []
    x0 = 0.0
    decl = _node_order(system)
    for comp in comps:
        roots = sorted((n for n in comp if n in grounds), key=str)
        if not roots:
            roots = [min(comp, key=lambda n: (-g.degree(n), str(n)))]
        layer = {r: 0 for r in roots}
        q = deque(roots)
        while q:
            n = q.popleft()
            for m in sorted(g[n], key=str):
                if m not in layer:
                    layer[m] = layer[n] + 1
                    q.append(m)
        rows = defaultdict(list)
        for n, k in layer.items():
            rows[k].append(n)
        width_of = {n: max(dx, fan * gcount.get(n, 0)) for n in comp}
        xs = {}
        row_w = {}
        for k in sorted(rows):
            if k == 0:
                continue
            nodes = rows[k]
            def bary(n, k=k):
                below = [xs[m] for m in g[n] if m in xs and layer[m] < k]
                return (sum(below) / len(below) if below else 0.0, decl.get(n, 0))
            nodes.sort(key=bary if k > 1 else (lambda n: decl.get(n, 0)))
            x = 0.0
            for n in nodes:
                xs[n] = x + width_of[n] / 2
                x += width_of[n] + 0.25
            row_w[k] = x - 0.25
        width = max(row_w.values()) if row_w else dx
        for k, w in row_w.items():
            for n in rows[k]:
                xs[n] += (width - w) / 2
        for i, r in enumerate(rows[0]):  # several reference nodes: spread them out
            xs[r] = width * (i + 1) / (len(rows[0]) + 1)
        for n in comp:
            pos[n] = (x0 + xs[n], layer[n] * dy)
        depth = max(rows)
        doms = sorted({system.graph.nodes[n].get("domain") or "?" for n in comp})
        boxes.append((x0, x0 + width, depth * dy + 0.55 * dy, " + ".join(doms)))
        x0 += width + gap
    return pos, boxes


def _node_order(system):
    order = {}
    for name in system.branches:
        u, v, _ = system.branch(name)
        for n in (u, v):
            order.setdefault(n, len(order))
    return order


def _comp_key(system, comp):
    order = _node_order(system)
    return min(order.get(n, 1e9) for n in comp)


@checked_arguments
def branch_artists(ax):
    """``{branch: artist}`` of the branch arcs drawn on ``ax``.

    Parameters
    ----------
    ax : matplotlib Axes
        Axes drawn by :func:`draw`.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.resistor("R", "a")
    >>> sorted(branch_artists(draw(s, view="links").axes[0]))  # R is a tree branch
    ['Is']
    """
    out = {}
    for p in ax.patches:
        gid = p.get_gid()
        if gid and gid.startswith("branch:"):
            out[gid[len("branch:"):]] = p
    return out


def _arc_offsets(system):
    """Curvature ``rad`` of every branch so parallel branches fan out."""
    groups = defaultdict(list)
    for u, v, k in system.graph.edges(keys=True):
        key = tuple(sorted((u, v), key=str))
        groups[key].append((k, u, v))
    decl = {b: i for i, b in enumerate(system.branches)}
    rad = {}
    for (p, q), items in groups.items():
        items.sort(key=lambda t: decl[t[0]])
        n = len(items)
        if n == 1:
            offs = [0.0]
        else:
            span = min(0.28 * (n - 1), 1.1)
            offs = [-span / 2 + span * i / (n - 1) for i in range(n)]
        for (k, u, v), o in zip(items, offs):
            rad[k] = o if (u, v) == (p, q) else -o
    return rad


def _arc_mid(p1, p2, rad):
    """Midpoint of matplotlib's arc3 Bezier (equal aspect): mid + rad/2 * (dy, -dx)."""
    (x1, y1), (x2, y2) = p1, p2
    return ((x1 + x2) / 2 + rad * (y2 - y1) / 2, (y1 + y2) / 2 - rad * (x2 - x1) / 2)


def _ground_symbol(ax, x, y, gid, color="0.25"):
    for i, w in enumerate((0.32, 0.21, 0.10)):
        ax.plot([x - w, x + w], [y - 0.2 - 0.08 * i] * 2, color=color, lw=1.6,
                solid_capstyle="butt", zorder=3, gid=gid)
    ax.plot([x, x], [y, y - 0.2], color=color, lw=1.6, zorder=3, gid=gid)


#: Spacing of the ground ends of the branches that join one node to the
#: ground, in the drawings of :func:`draw` (room for a label between them).
_FAN = 1.5


def _endpoints(system, pos, fan=_FAN):
    """Start and end point of every branch; ground ends fan out along the ground bar."""
    grounds = _grounds(system)
    decl = {b: i for i, b in enumerate(system.branches)}
    fans = defaultdict(list)
    for u, v, k in system.graph.edges(keys=True):
        if (u in grounds) != (v in grounds):
            fans[v if u in grounds else u].append(k)
    gx = {}
    stagger = {}
    for n, ks in fans.items():
        ks.sort(key=decl.get)
        for i, k in enumerate(ks):
            gx[k] = pos[n][0] + (i - (len(ks) - 1) / 2) * fan
            stagger[k] = i % 2
    ends = {}
    for u, v, k in system.graph.edges(keys=True):
        p1, p2 = pos[u], pos[v]
        if k in gx:
            if u in grounds:
                p1 = (gx[k], pos[u][1])
            else:
                p2 = (gx[k], pos[v][1])
        ends[k] = (p1, p2, stagger.get(k, 0))
    return ends


def _ground_bars(system, pos, ends):
    grounds = _grounds(system)
    bars = {}
    for u, v, k in system.graph.edges(keys=True):
        for n, p in ((u, ends[k][0]), (v, ends[k][1])):  # noqa: B007
            if n in grounds:
                lo, hi = bars.get(n, (p[0], p[0]))
                bars[n] = (min(lo, p[0]), max(hi, p[0]))
    return bars


def _drawn(tree, which):
    """The branches a panel shows: all, the tree's or the links."""
    if which == "tree":
        return set(tree.tree)
    if which == "links":
        return set(tree.links)
    return set(tree.etypes)


def _legend_keys(system, tree, panels):
    """The legend's entries for the panels drawn: the energy types, styles,
    two-port pairs and dependent storage that appear in them, in a fixed order."""
    shown = set().union(*(_drawn(tree, p) for p in panels))
    keys = [t for t in TYPE_COLORS if any(tree.etypes[b] is t for b in shown)]
    if any(b in tree.tree for b in shown):
        keys.append("tree")
    if any(b not in tree.tree for b in shown):
        keys.append("link")
    if any(el.etype.is_two_port and set(el.branches) <= _drawn(tree, q)
           for el in system.elements.values() for q in panels):
        keys.append("pair")
    if set(tree.dependent) & shown:
        keys.append("dependent")
    return keys


def _bezier(p1, p2, rad, n=41):
    """``n`` points of matplotlib's arc3 curve (equal aspect): a quadratic
    Bezier whose control point is mid + rad * (dy, -dx)."""
    import numpy as np

    (x1, y1), (x2, y2) = p1, p2
    c = np.array([(x1 + x2) / 2 + rad * (y2 - y1), (y1 + y2) / 2 - rad * (x2 - x1)])
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) ** 2 * np.array(p1) + 2 * t * (1 - t) * c + t ** 2 * np.array(p2)


class _Placer:
    """Greedy label placement: each label takes, of its candidate positions,
    the one that overlaps least with the labels already placed, the lines
    (branch arcs, ground bars and symbols) and the node markers."""

    def __init__(self, ax, ppu):
        import numpy as np

        self.np = np
        self.k = 1.0 / ppu  # data units per point
        self.boxes = []  # (x0, y0, x1, y1)
        self.points = np.zeros((0, 2))  # sampled lines and node markers
        self.xlim, self.ylim = ax.get_xlim(), ax.get_ylim()

    def add_points(self, pts):
        self.points = self.np.vstack([self.points, self.np.asarray(pts, float)])

    def add_box(self, box):
        self.boxes.append(box)

    def cost(self, box):
        x0, y0, x1, y1 = box
        p, m = self.points, 3.0 * self.k  # lines have a width, arrows a head
        hits = int(((p[:, 0] > x0 - m) & (p[:, 0] < x1 + m) & (p[:, 1] > y0 - m)
                    & (p[:, 1] < y1 + m)).sum())
        over = 0.0
        for a0, b0, a1, b1 in self.boxes:
            w = min(x1, a1) - max(x0, a0)
            h = min(y1, b1) - max(y0, b0)
            if w > 0 and h > 0:
                over += 1.0 + w * h
        out = (x0 < self.xlim[0]) + (x1 > self.xlim[1]) + (y0 < self.ylim[0]) + (y1 > self.ylim[1])
        return 1000.0 * over + 100.0 * hits + 50.0 * out

    def place(self, text, candidates, renderer, pad=0.0):
        """Move ``text`` (ha/va center) to the best of ``candidates``:
        ``(x, y, preference)``, or ``(x, y, preference, (hw, hh))`` to size
        the box by the caller's half sizes (data units)."""
        w, h = text_size_pt(text, renderer)
        hw, hh = (w / 2 + pad) * self.k, (h / 2 + pad) * self.k
        best = None
        for x, y, pref in candidates(hw, hh):
            box = (x - hw, y - hh, x + hw, y + hh)
            c = self.cost(box) + pref
            if best is None or c < best[0]:
                best = (c, x, y, box)
        _, x, y, box = best
        text.set_position((x, y))
        self.add_box(box)
        return x, y


def _limits(system, pos, boxes):
    """The x and y limits of a panel: the nodes, ground bars and titles, with margins."""
    bars = _ground_bars(system, pos, _endpoints(system, pos))
    xs = [p[0] for p in pos.values()] + [b[0] for b in boxes] + [b[1] for b in boxes]
    xs += [x for lo_hi in bars.values() for x in lo_hi]
    ys = [p[1] for p in pos.values()] + [b[2] for b in boxes]
    return (min(xs) - 0.5, max(xs) + 0.5), (min(ys) - 0.6, max(ys) + 0.5)


def _draw_panel(ax, system, tree, pos, boxes, which, title, label_size):
    import numpy as np
    from matplotlib.patches import FancyArrowPatch

    in_tree = set(tree.tree)
    dependent = set(tree.dependent)
    rad = _arc_offsets(system)
    grounds = _grounds(system)
    decl = {b: i for i, b in enumerate(system.branches)}
    ends = _endpoints(system, pos)
    bars = _ground_bars(system, pos, ends)
    shown = _drawn(tree, which)
    # the limits first: the labels are placed knowing the drawing's scale
    ax.set_title(title, fontsize=label_size + 3)
    ax.set_aspect("equal")
    ax.axis("off")
    xlim, ylim = _limits(system, pos, boxes)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    placer = _Placer(ax, points_per_unit(ax))
    k = placer.k
    rend = renderer(ax.figure)
    curves = {}
    for b in sorted(tree.etypes, key=decl.get):
        u, v, _ = system.branch(b)
        p1, p2, _ = ends[b]
        r = 0.0 if (u in grounds) != (v in grounds) else rad[b]
        if abs(r) < 1e-9 and abs(p1[1] - p2[1]) < 1e-9 and abs(p1[0] - p2[0]) > 2.6:
            r = 0.35  # same row, not neighbours: bend around the nodes between
        curves[b] = (p1, p2, r)
        if b in shown:  # a point every point (of 72 an inch) along the arc
            span = ((p2[0] - p1[0]) ** 2 + (p2[1] - p1[1]) ** 2) ** 0.5 * (1 + abs(r))
            placer.add_points(_bezier(p1, p2, r, max(41, int(span / k))))
            if b in dependent:  # room for its marker
                mx, my = _bezier(p1, p2, r, 3)[1]
                placer.add_box((mx - 6 * k, my - 6 * k, mx + 6 * k, my + 6 * k))
    # nodes and ground bars
    node_labels = []
    for n, (x, y) in pos.items():
        if n in grounds:
            lo, hi = bars.get(n, (x, x))
            ax.plot([lo - 0.3, hi + 0.3], [y, y], color="0.25", lw=3.5, solid_capstyle="butt",
                    zorder=3, gid=f"node:{n}")
            gx = (lo + hi) / 2
            _ground_symbol(ax, gx, y, f"ground:{n}")
            m = max(60, int((hi - lo + 0.6) / k))
            placer.add_points(np.column_stack([np.linspace(lo - 0.3, hi + 0.3, m), [y] * m]))
            placer.add_box((gx - 0.4, y - 0.42, gx + 0.4, y))  # the ground symbol
        else:
            ax.plot([x], [y], "o", ms=7, mfc="white", mec="black", zorder=4, gid=f"node:{n}")
            placer.add_box((x - 4 * k, y - 4 * k, x + 4 * k, y + 4 * k))
        node_labels.append(n)
    for x_l, x_r, y_t, dom in boxes:
        t = ax.text((x_l + x_r) / 2, y_t, dom, ha="center", va="bottom", fontsize=label_size + 1,
                    fontweight="bold", color="0.35", gid=f"domain:{dom}")
        w, h = text_size_pt(t, rend)
        cx = (x_l + x_r) / 2
        placer.add_box((cx - w * k / 2, y_t, cx + w * k / 2, y_t + h * k))
    for n in node_labels:
        x, y = pos[n]
        t = ax.text(x, y, n, ha="center", va="center", fontsize=label_size - 1, color="0.3",
                    zorder=6, gid=f"node-label:{n}")
        if n in grounds:
            lo, hi = bars.get(n, (x, x))
            gx = (lo + hi) / 2

            def cands(hw, hh, lo=lo, hi=hi, gx=gx, y=y):
                d = 3 * k
                return [(hi + 0.3 - hw, y - 1.75 * d - hh, 0.0), (lo - 0.3 + hw, y - 1.75 * d - hh, 1.0),
                        (gx + 0.42 + hw, y - d - hh, 2.0), (gx - 0.42 - hw, y - d - hh, 3.0),
                        (hi + 0.3 + d + hw, y, 4.0), (lo - 0.3 - d - hw, y, 5.0)]
        else:
            def cands(hw, hh, x=x, y=y):
                d = 5 * k
                out = []
                for i, (sx, sy) in enumerate(((-1, 1), (1, 1), (-1, 0), (1, 0), (-1, -1), (1, -1),
                                              (0, 1), (0, -1))):
                    out.append((x + sx * (d + hw), y + sy * (d + hh), 0.5 * i))
                return out
        placer.place(t, cands, rend)
    # branches
    mids = {}
    for b in sorted(tree.etypes, key=decl.get):
        if b not in shown:
            continue
        u, v, _ = system.branch(b)
        tb = b in in_tree
        color = TYPE_COLORS[tree.etypes[b]]
        style = TREE_STYLE if tb else LINK_STYLE
        p1, p2, r = curves[b]
        arrow = FancyArrowPatch(p1, p2, connectionstyle=f"arc3,rad={r}",
                                arrowstyle="-|>,head_length=7,head_width=3.5",
                                shrinkA=0 if u in grounds else 6, shrinkB=0 if v in grounds else 6,
                                color=color, zorder=2,
                                linestyle=style["linestyle"], linewidth=style["linewidth"],
                                gid=f"branch:{b}", label=b)
        ax.add_patch(arrow)
        curve = _bezier(p1, p2, r)
        mids[b] = tuple(_bezier(p1, p2, r, 3)[1])
        if b in dependent:
            ax.plot(*mids[b], marker="D", ms=8, mfc="white", mec=color, mew=1.6, zorder=4,
                    gid=f"dependent:{b}")

        t = ax.text(0, 0, b, fontsize=label_size, ha="center", va="center", color=color,
                    zorder=5, gid=f"label:{b}",
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec=color, lw=0.6, alpha=0.9))

        def cands(hw, hh, curve=curve):
            out = []
            for rank, f in enumerate((0.5, 0.4, 0.6, 0.32, 0.68, 0.25, 0.75, 0.82, 0.18, 0.88)):
                i = round(f * (len(curve) - 1))
                (x0, y0), (x1, y1) = curve[max(i - 1, 0)], curve[min(i + 1, len(curve) - 1)]
                tx, ty = x1 - x0, y1 - y0
                L = (tx * tx + ty * ty) ** 0.5 or 1.0
                nx_, ny_ = -ty / L, tx / L
                off = abs(nx_) * hw + abs(ny_) * hh + 4.0 * k  # clear of the margin of hits
                for j, s in enumerate((1, -1)):
                    out.append((curve[i][0] + s * nx_ * off, curve[i][1] + s * ny_ * off,
                                1.0 * rank + 0.5 * j))
            return out
        placer.place(t, cands, rend, pad=0.15 * label_size + 0.5)
    # two-port pairs: a dotted connector between the middles of the two port arcs
    for name, el in system.elements.items():
        if not el.etype.is_two_port:
            continue
        b1, b2 = el.branches
        if b1 in mids and b2 in mids:
            (xa, ya), (xb, yb) = mids[b1], mids[b2]
            ax.annotate("", (xb, yb), (xa, ya), zorder=1,
                        arrowprops=dict(arrowstyle="-", linestyle=":", color=TYPE_COLORS[el.etype],
                                        lw=1.5, alpha=0.8, shrinkA=4, shrinkB=4,
                                        connectionstyle="arc3,rad=-0.12"),
                        gid=f"pair:{name}")


_STYLE_LEGEND = {"tree": "tree branch", "link": "link", "pair": "two-port pair",
                 "dependent": "dependent storage (not a state)"}


def _group_boxes(ax, system, pos, label_size):
    """A dashed box round the nodes of each inclusion's branches (reference
    nodes apart), labelled with the group (:attr:`lineargraph.System.groups`)."""
    from matplotlib.patches import FancyBboxPatch

    grounds = _grounds(system)
    drawn = []  # (x0, y0, x1, y1) of the boxes so far
    for label, elements in system.groups.items():
        nodes = {n for e in elements for b in system.elements[e].branches
                 for n in system.branch(b)[:2] if n not in grounds}
        if not nodes:
            continue
        xs, ys = [pos[n][0] for n in nodes], [pos[n][1] for n in nodes]
        box = (min(xs) - 0.45, min(ys) - 0.45, max(xs) + 0.45, max(ys) + 0.45)
        over = [d for d in drawn if box[0] < d[2] and d[0] < box[2] and box[1] < d[3]
                and d[1] < box[3]]
        inset = 0.12 * len(over)  # boxes of groups that share nodes: nested, not on top
        x0, y0, x1, y1 = box[0] + inset, box[1] + inset, box[2] - inset, box[3] - inset
        drawn.append(box)
        ax.add_patch(FancyBboxPatch((x0, y0), x1 - x0, y1 - y0,
                                    boxstyle="round,pad=0.05,rounding_size=0.2", fill=False,
                                    ec="0.45", lw=1.0, linestyle=(0, (4, 3)), zorder=1,
                                    gid=f"group:{label}"))
        # the label at the top left, at the top right of a box over an earlier one
        right = any(abs(d[0] - box[0]) < 1.0 and abs(d[3] - box[3]) < 0.5 for d in over)
        ax.text(x1 - 0.05 if right else x0 + 0.05, y1 + 0.05, label, fontsize=label_size,
                color="0.35", style="italic", ha="right" if right else "left", va="bottom",
                zorder=6)


def _legend(fig, ncol, keys):
    from matplotlib.lines import Line2D

    handles = []
    for key in keys:
        if key in TYPE_COLORS:
            handles.append(Line2D([], [], color=TYPE_COLORS[key], lw=3, label=_TYPE_LEGEND[key]))
        elif key == "tree":
            handles.append(Line2D([], [], color="black", label=_STYLE_LEGEND[key], **TREE_STYLE))
        elif key == "link":
            handles.append(Line2D([], [], color="black", label=_STYLE_LEGEND[key], **LINK_STYLE))
        elif key == "pair":
            handles.append(Line2D([], [], color="black", lw=1.5, linestyle=":",
                                  label=_STYLE_LEGEND[key]))
        else:
            handles.append(Line2D([], [], color="black", lw=0, marker="D", ms=7, mfc="white",
                                  mew=1.4, label=_STYLE_LEGEND[key]))
    fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=8, frameon=False)


def draw(system, view="all", *, keep_in_tree=None, keep_in_links=None, figsize=None,
         title=None, label_size=9, legend=True, groups=False, **kwargs):
    """Draw the linear graph, the normal tree and/or the links of ``system``.

    Parameters
    ----------
    system : lineargraph.System
    view : {"all", "graph", "tree", "links"}
        ``"all"``: three panels (graph, tree, links), one above the other;
        otherwise one panel.  In the graph panel tree branches are solid and
        heavy and links dashed; the tree panel shows the tree branches only,
        the links panel the links only.
    keep_in_tree, keep_in_links : sequence of str, optional
        Tree requests (default: the system's own).
    figsize : tuple, optional
        Default scales with the number of nodes.
    title : str, optional
        Figure title (default: the system's name).
    label_size : float
        Font size of branch labels.
    legend : bool
        Add a legend of colours and styles.
    groups : bool
        Draw a dashed box, labelled, round the nodes of each subsystem
        included (:meth:`lineargraph.System.include`; its artist's ``gid``
        is ``"group:<label>"``).

    Returns
    -------
    matplotlib.figure.Figure
        Not shown; save it with ``fig.savefig(path)``.

    Raises
    ------
    ArgumentError
        On an unknown view or keyword.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import lineargraph as lg
    >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v"); s.spring("k", "v")
    >>> fig = draw(s, view="tree")
    >>> sorted(branch_artists(fig.axes[0]))
    ['m']
    """
    expect_system(system, draw)
    check_kwargs(draw, kwargs)
    if view not in VIEWS:
        raise ArgumentError(f"unknown view {view!r}; choose one of {', '.join(VIEWS)}")
    from matplotlib.figure import Figure

    tree = system.normal_tree(keep_in_tree, keep_in_links)
    pos, boxes = layout(system, fan=_FAN)
    (x0, x1), (y0, y1) = _limits(system, pos, boxes)
    panels = ["graph", "tree", "links"] if view == "all" else [view]
    keys = _legend_keys(system, tree, panels) if legend else []
    gap = 0.55  # inches between panels: a panel's title
    if figsize is None:
        # 0.95 inch a unit, less for a wide system (at most 18 inches wide)
        inch = min(0.95, 18.0 * 0.96 / (x1 - x0))
        fw = max(6.0, (x1 - x0) * inch / 0.96)
        ph = (y1 - y0) * inch
        ncol = max(2, min(5, int(fw / 1.9)))
        leg_h = (0.28 * -(-len(keys) // ncol) + 0.3) if legend else 0.0
        figsize = (fw, 0.85 + leg_h + 0.1 + len(panels) * ph + (len(panels) - 1) * gap)
    else:
        ncol = max(2, min(5, int(figsize[0] / 1.9)))
        leg_h = (0.28 * -(-len(keys) // ncol) + 0.3) if legend else 0.0
        ph = max((figsize[1] - 0.95 - leg_h - (len(panels) - 1) * gap) / len(panels), 0.5)
    fig = Figure(figsize=figsize)
    names = {"graph": "Linear graph (tree solid, links dashed)",
             "tree": f"Normal tree ({len(tree.tree)} branches)",
             "links": f"Links ({len(tree.links)})"}
    axes = fig.subplots(len(panels), 1, squeeze=False)[:, 0]
    fig.subplots_adjust(bottom=(leg_h + 0.1) / figsize[1], top=1 - 0.85 / figsize[1],
                        hspace=gap / ph, left=0.02, right=0.98)
    for ax, p in zip(axes, panels):
        _draw_panel(ax, system, tree, pos, boxes, p, names[p], label_size)
        if groups:
            _group_boxes(ax, system, pos, label_size)
    fig.suptitle(title if title is not None else system.name, fontsize=label_size + 5,
                 y=1 - 0.12 / figsize[1], va="top")
    if legend:
        _legend(fig, ncol, keys)
    return fig

