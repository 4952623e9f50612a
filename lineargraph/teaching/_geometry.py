"""Text and box geometry shared by the drawings (:mod:`.drawing`,
:mod:`.bondgraph`): text sizes measured with a renderer, the scale of an
equal-aspect axes, where a ray leaves a box.  Matplotlib is imported only
when a function needs it."""

__all__ = ["renderer", "text_size_pt", "points_per_unit", "box_exit"]


def renderer(fig):
    """A renderer to measure text with: the figure's own when it has one,
    else a fresh Agg renderer at the figure's dpi (the sizes in points are
    the same at any dpi)."""
    get = getattr(fig.canvas, "get_renderer", None)
    if get is not None:
        return get()
    from matplotlib.backends.backend_agg import RendererAgg

    w, h = fig.get_size_inches() * fig.dpi
    return RendererAgg(max(int(w), 1), max(int(h), 1), fig.dpi)


def text_size_pt(text, renderer):
    """Width and height in points of a matplotlib ``Text`` (its bbox patch excluded)."""
    bb = text.get_window_extent(renderer)
    k = 72.0 / text.figure.dpi
    return bb.width * k, bb.height * k


def points_per_unit(ax):
    """Points per data unit of an equal-aspect ``ax`` once its limits are set."""
    ax.apply_aspect()
    fig = ax.figure
    x0, x1 = ax.get_xlim()
    return ax.get_position().width * fig.get_size_inches()[0] * 72.0 / abs(x1 - x0)


def box_exit(center, half, towards):
    """Where the ray from ``center`` towards ``towards`` leaves the box of
    half sizes ``half`` (an axis-aligned rectangle around ``center``)."""
    (cx, cy), (hw, hh) = center, half
    dx, dy = towards[0] - cx, towards[1] - cy
    t = min(hw / abs(dx) if dx else float("inf"), hh / abs(dy) if dy else float("inf"))
    return cx + t * dx, cy + t * dy

