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

Every branch arc carries ``gid = "branch:<branch>"`` and every branch label
``gid = "label:<branch>"``; two-port connectors ``gid = "pair:<element>"``;
node markers ``gid = "node:<node>"``.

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


def _ground_symbol(ax, x, y, color="0.25"):
    for i, w in enumerate((0.32, 0.21, 0.10)):
        ax.plot([x - w, x + w], [y - 0.2 - 0.08 * i] * 2, color=color, lw=1.6,
                solid_capstyle="butt", zorder=3)
    ax.plot([x, x], [y, y - 0.2], color=color, lw=1.6, zorder=3)


def _endpoints(system, pos, fan=1.2):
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


def _draw_panel(ax, system, tree, pos, boxes, which, title, label_size):
    from matplotlib.patches import FancyArrowPatch

    in_tree = set(tree.tree)
    rad = _arc_offsets(system)
    grounds = _grounds(system)
    decl = {b: i for i, b in enumerate(system.branches)}
    ends = _endpoints(system, pos)
    bars = _ground_bars(system, pos, ends)
    mids = {}
    # nodes and ground bars
    for n, (x, y) in pos.items():
        if n in grounds:
            lo, hi = bars.get(n, (x, x))
            ax.plot([lo - 0.3, hi + 0.3], [y, y], color="0.25", lw=3.5, solid_capstyle="butt",
                    zorder=3, gid=f"node:{n}")
            _ground_symbol(ax, (lo + hi) / 2, y)
            ax.annotate(n, ((lo + hi) / 2, y), xytext=(14, -14), textcoords="offset points",
                        fontsize=label_size - 1, color="0.3", zorder=6)
        else:
            ax.plot([x], [y], "o", ms=7, mfc="white", mec="black", zorder=4, gid=f"node:{n}")
            ax.annotate(n, (x, y), xytext=(-5, 5), textcoords="offset points", ha="right",
                        fontsize=label_size - 1, color="0.3", zorder=6)
    for x_l, x_r, y_t, dom in boxes:
        ax.text((x_l + x_r) / 2, y_t, dom, ha="center", va="bottom", fontsize=label_size + 1,
                fontweight="bold", color="0.35")
    for b in sorted(tree.etypes, key=decl.get):
        tb = b in in_tree
        if which == "tree" and not tb or which == "links" and tb:
            continue
        u, v, d = system.branch(b)
        et = tree.etypes[b]
        color = TYPE_COLORS[et]
        style = TREE_STYLE if tb else LINK_STYLE
        p1, p2, stag = ends[b]
        to_ground = (u in grounds) != (v in grounds)
        r = 0.0 if to_ground else rad[b]
        if abs(r) < 1e-9 and abs(p1[1] - p2[1]) < 1e-9 and abs(p1[0] - p2[0]) > 2.6:
            r = 0.35  # same row, not neighbours: bend around the nodes between
        arrow = FancyArrowPatch(p1, p2, connectionstyle=f"arc3,rad={r}",
                                arrowstyle="-|>,head_length=7,head_width=3.5",
                                shrinkA=0 if u in grounds else 6, shrinkB=0 if v in grounds else 6,
                                color=color, zorder=2,
                                linestyle=style["linestyle"], linewidth=style["linewidth"],
                                gid=f"branch:{b}", label=b)
        ax.add_patch(arrow)
        if to_ground:
            f = 0.5 + 0.22 * stag  # staggered, nearer the ground where the fan is wide
            f = f if v in grounds else 1 - f
            mx, my = p1[0] + f * (p2[0] - p1[0]), p1[1] + f * (p2[1] - p1[1])
        else:
            mx, my = _arc_mid(p1, p2, r)
        mids[b] = (mx, my)
        ax.text(mx, my, b, fontsize=label_size, ha="center", va="center", color=color,
                zorder=5, gid=f"label:{b}",
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec=color, lw=0.6, alpha=0.9))
    # two-port pairs
    for name, el in system.elements.items():
        if not el.etype.is_two_port:
            continue
        b1, b2 = el.branches
        if b1 in mids and b2 in mids:
            (xa, ya), (xb, yb) = mids[b1], mids[b2]
            ax.annotate("", (xb, yb), (xa, ya), zorder=1,
                        arrowprops=dict(arrowstyle="-", linestyle=":", color=TYPE_COLORS[el.etype],
                                        lw=1.5, alpha=0.8, shrinkA=12, shrinkB=12,
                                        connectionstyle="arc3,rad=-0.12"),
                        gid=f"pair:{name}")
    ax.set_title(title, fontsize=label_size + 3)
    ax.set_aspect("equal")
    ax.axis("off")
    xs = [p[0] for p in pos.values()] + [b[0] for b in boxes] + [b[1] for b in boxes]
    xs += [x for lo_hi in bars.values() for x in lo_hi]
    ys = [p[1] for p in pos.values()] + [b[2] for b in boxes]
    ax.set_xlim(min(xs) - 0.5, max(xs) + 0.5)
    ax.set_ylim(min(ys) - 0.6, max(ys) + 0.5)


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


def _legend(fig, ncol):
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=3, label=_TYPE_LEGEND[t]) for t, c in TYPE_COLORS.items()]
    handles += [Line2D([], [], color="black", label="tree branch", **TREE_STYLE),
                Line2D([], [], color="black", label="link", **LINK_STYLE),
                Line2D([], [], color="black", lw=1.5, linestyle=":", label="two-port pair")]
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
    check_kwargs(draw, kwargs)
    if view not in VIEWS:
        raise ArgumentError(f"unknown view {view!r}; choose one of {', '.join(VIEWS)}")
    from matplotlib.figure import Figure

    tree = system.normal_tree(keep_in_tree, keep_in_links)
    pos, boxes = layout(system)
    xs = [p[0] for p in pos.values()]
    ys = [p[1] for p in pos.values()]
    w = max(xs) - min(xs) + 2.0
    h = max(ys) - min(ys) + 2.2
    panels = ["graph", "tree", "links"] if view == "all" else [view]
    scale = 1.0 if w < 16 else 16 / w
    if figsize is None:
        fw = max(6.0, w * scale * 0.95)
        ncol = max(2, min(5, int(fw / 1.9)))
        leg_h = (0.28 * -(-10 // ncol) + 0.3) if legend else 0.0
        figsize = (fw, max(3.0, h * scale * 0.95) * len(panels) + leg_h)
    else:
        ncol = max(2, min(5, int(figsize[0] / 1.9)))
        leg_h = (0.28 * -(-10 // ncol) + 0.3) if legend else 0.0
    fig = Figure(figsize=figsize)
    names = {"graph": "Linear graph (tree solid, links dashed)",
             "tree": f"Normal tree ({len(tree.tree)} branches)",
             "links": f"Links ({len(tree.links)})"}
    axes = fig.subplots(len(panels), 1, squeeze=False)[:, 0]
    for ax, p in zip(axes, panels):
        _draw_panel(ax, system, tree, pos, boxes, p, names[p], label_size)
        if groups:
            _group_boxes(ax, system, pos, label_size)
    fig.suptitle(title if title is not None else system.name, fontsize=label_size + 5,
                 y=1 - 0.12 / figsize[1], va="top")
    if legend:
        _legend(fig, ncol)
    fig.subplots_adjust(bottom=(leg_h + 0.1) / figsize[1], top=1 - 0.85 / figsize[1],
                        hspace=0.25, left=0.02, right=0.98)
    return fig

