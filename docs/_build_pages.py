"""The generated pages of the documentation (called by ``docs/conf.py``).

Everything here is made from the package itself, so the documentation
cannot drift from the code:

* ``api/*.rst``: one page per public module, listing every name of its
  ``__all__``; each object is documented once, on the page of the module
  it lives in, and the other pages that re-export it link there;
* ``cli.md``: the help of every subcommand, as the parser prints it;
* ``img/*.png``: the drawings of the method page (made by
  :func:`lineargraph.teaching.draw`) and one sketch of every element kind of
  :data:`lineargraph.KINDS` and their table for the conventions page;
* ``tutorials/*.ipynb``: the notebooks of ``examples/`` (executed by the
  build).
"""

import importlib
import inspect
import os
import re
import shutil
import types

import lineargraph

#: The public modules documented, in the order of the reference's table of contents.
MODULES = [
    ("lineargraph", "The top-level names"),
    ("lineargraph.core", "Derivation: system, normal tree, equations, state model"),
    ("lineargraph.numeric", "Numbers: the LTI type, the fast path"),
    ("lineargraph.numeric.codegen", "Generated code"),
    ("lineargraph.numeric.metrics", "Batched metrics"),
    ("lineargraph.sim", "Simulation"),
    ("lineargraph.sim.friction", "Friction: stick and slip"),
    ("lineargraph.analysis", "Analysis: operating points, linearization, LTI analysis"),
    ("lineargraph.analysis.controllers", "Controllers"),
    ("lineargraph.analysis.design", "Design"),
    ("lineargraph.analysis.estimation", "Estimation"),
    ("lineargraph.analysis.studies", "Studies: sweeps, Monte Carlo, sensitivities"),
    ("lineargraph.units", "Units and dimensions"),
    ("lineargraph.teaching", "Teaching views: tables, traces, drawings"),
    ("lineargraph.teaching.bondgraph", "Bond graphs"),
    ("lineargraph.core.components", "Components: subsystems with ports"),
    ("lineargraph.teaching.exercises", "Exercises with automatic feedback"),
    ("lineargraph.teaching.live", "Live parameters"),
    ("lineargraph.export", "Exports to other tools: the format table"),
    ("lineargraph.export.hybrid", "The description every exporter reads"),
    ("lineargraph.export.matlab", "MATLAB/Octave"),
    ("lineargraph.core.generators", "Generators of test networks"),
    ("lineargraph.export.fmu", "FMU export (FMI 2.0 Model Exchange and Co-Simulation)"),
    ("lineargraph.exceptions", "Exceptions"),
    ("lineargraph.cli", "The command line"),
]


def _public(modname):
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [n for n, v in vars(mod).items() if not n.startswith("_")
                 and getattr(v, "__module__", None) == modname]
    return mod, [n for n in names if not isinstance(getattr(mod, n), types.ModuleType)]


def _kind(obj):
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if inspect.isfunction(obj) or inspect.isbuiltin(obj):
        return "function"
    return "data"


def _home(obj, pages):
    """The documented module an object belongs to: the longest module path
    that prefixes the object's own module (``lineargraph.numeric.lti.LTI``
    -> ``lineargraph.numeric``), else None."""
    own = getattr(obj, "__module__", None) or ""
    best = None
    for modname in pages:
        if modname != "lineargraph" and (own == modname or own.startswith(modname + ".")):
            if best is None or len(modname) > len(best):
                best = modname
    return best


def _summary(obj):
    """The first sentence of an object's docstring, on one line."""
    doc = inspect.getdoc(obj) if not isinstance(obj, (int, float, str, dict, tuple)) else None
    if not doc:
        return ""
    para = " ".join(doc.strip().split("\n\n")[0].split())
    end = re.search(r"[.:](\s|$)", para)
    return para[:end.start()] + "." if end else para


def api_pages(out):
    """Write ``out/api/*.rst`` and return their names."""
    os.makedirs(os.path.join(out, "api"), exist_ok=True)
    pages = {m: _public(m) for m, _ in MODULES}
    where = {}  # id(obj) -> the module whose page documents it
    for modname, (mod, names) in pages.items():
        for n in names:
            obj = getattr(mod, n)
            if _kind(obj) == "data":
                continue
            home = _home(obj, pages)
            if home is not None and n in pages[home][1] and getattr(pages[home][0], n) is obj:
                where.setdefault(id(obj), home)
    for modname, (mod, names) in pages.items():  # the rest: on the first page listing them
        for n in names:
            if _kind(getattr(mod, n)) != "data":
                where.setdefault(id(getattr(mod, n)), modname)
    written = []
    for modname, _ in MODULES:
        mod, names = pages[modname]
        lines = [f"``{modname}``", "=" * (len(modname) + 4), "",
                 f".. automodule:: {modname}", "   :no-members:", "", ".. list-table::",
                 "   :widths: 30 70", ""]
        for n in names:
            obj = getattr(mod, n)
            target = where.get(id(obj), modname) if _kind(obj) != "data" else modname
            ref = f":py:obj:`{n} <{target}.{n}>`"
            lines += [f"   * - {ref}", f"     - {_summary(obj) or ' '}"]
        lines.append("")
        for n in names:
            obj = getattr(mod, n)
            kind = _kind(obj)
            if kind != "data" and where.get(id(obj)) != modname:
                continue
            if kind == "class":
                lines += [f".. autoclass:: {modname}.{n}", "   :members:", ""]
            elif kind == "exception":
                lines += [f".. autoexception:: {modname}.{n}", "   :show-inheritance:", ""]
            elif kind == "function":
                lines += [f".. autofunction:: {modname}.{n}", ""]
            else:
                lines += [f".. py:data:: {modname}.{n}", "",
                          f"   {type(obj).__name__}: {_summary(obj) or DATA.get(n, '')}", ""]
        page = modname.replace(".", "_")
        with open(os.path.join(out, "api", page + ".rst"), "w") as fh:
            fh.write("\n".join(lines))
        written.append(page)
    with open(os.path.join(out, "api", "index.rst"), "w") as fh:
        fh.write("API reference\n=============\n\nEvery public name, module by module "
                 "(each object on the page of the module it lives in).\n\n"
                 ".. list-table::\n   :widths: 35 65\n\n"
                 + "".join(f"   * - :doc:`{modname} <{page}>`\n     - {title}\n"
                           for (modname, title), page in zip(MODULES, written))
                 + "\n.. toctree::\n   :hidden:\n\n"
                 + "".join(f"   {p}\n" for p in written))
    return written


#: One line for the public data whose type has no docstring of its own.
DATA = {
    "DOMAINS": "domain name -> :class:`~lineargraph.core.Domain` (electrical, translational, "
               "rotational, fluid, thermal)",
    "KINDS": "element kind name -> :class:`~lineargraph.core.ElementKind` (the table of every "
             "element's law, energy type and parameter unit)",
    "t": "the time symbol of every expression",
    "s": "the Laplace variable of symbolic transfer functions",
    "DENSE_LIMIT": "the order up to which the fast path returns dense matrices",
    "ureg": "the pint unit registry (optional extra ``lineargraph[units]``)",
}


def cli_page(out):
    """``out/cli.md``: the help of the command and of every subcommand."""
    from lineargraph.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    lines = ["# Command-line reference", "",
             "Generated from the parser itself (`lineargraph --help`, "
             "`lineargraph SUBCOMMAND --help`).", "", "```text", parser.format_help().rstrip(),
             "```", ""]
    for name, p in sub.choices.items():
        lines += [f"## `lineargraph {name}`", "", "```text", p.format_help().rstrip(), "```", ""]
    with open(os.path.join(out, "cli.md"), "w") as fh:
        fh.write("\n".join(lines))


def _sketch(ax, kind):
    """A sketch of one element kind: its branch (a two-port's two branches)
    from ``n1`` to ``n2``, the sign of the across variable (+ at ``n1``),
    the direction of the through variable and the law."""
    from matplotlib.patches import FancyArrowPatch, Rectangle

    dom = lineargraph.DOMAINS.get(kind.domain) if kind.domain else None
    a = dom.across_letter if dom else "a"
    f = dom.through_letter if dom else "f"
    ax.set_xlim(0, 10)
    ax.set_ylim(-0.2, 4.2)
    ax.axis("off")
    two_port = kind.etype.value in ("TF", "GY")
    rows = [(3.0, "1"), (1.4, "2")] if two_port else [(2.2, "")]
    port_domains = kind.domains if two_port and kind.domains else None
    for i, (y, port) in enumerate(rows):
        sub = port and "_" + port
        if port_domains:  # a two-port between two given domains (a piston): their letters
            a, f = (lineargraph.DOMAINS[port_domains[i]].across_letter,
                    lineargraph.DOMAINS[port_domains[i]].through_letter)
        ax.plot([1.0, 4.0], [y, y], color="black", lw=1.2)
        ax.plot([6.0, 9.0], [y, y], color="black", lw=1.2)
        ax.add_patch(Rectangle((4.0, y - 0.35), 2.0, 0.7, fill=False, lw=1.2))
        ax.text(5.0, y, f"port {port}" if port else "", ha="center", va="center", fontsize=10.2)
        for x, lab, sign in ((1.0, "n1", "+"), (9.0, "n2", "-")):
            ax.plot([x], [y], "o", color="black", ms=5)
            ax.text(x, y + 0.25, sign, ha="center", va="bottom", fontsize=14.5, color="tab:red")
            ax.text(x, y - 0.25, lab + sub, ha="center", va="top", fontsize=10.2)
        ax.text(2.5, y + 0.2, f"{a}{sub}", ha="center", va="bottom", fontsize=11.6, color="tab:red")
        ax.add_patch(FancyArrowPatch((6.4, y - 0.55), (8.6, y - 0.55), arrowstyle="-|>",
                                     mutation_scale=10, lw=1.0, color="tab:blue"))
        ax.text(7.5, y - 0.65, f"{f}{sub}", ha="center", va="top", fontsize=11.6, color="tab:blue")
    law = kind.description.split(": ", 1)[-1]
    ax.set_title(kind.name.replace("_", " "), fontsize=13, loc="left", pad=2)
    ax.text(0.2, 0.0, law if len(law) < 40 else law[:38] + "...", fontsize=10.2, ha="left",
            va="bottom")


def images(out):
    """The drawings of the method page and the element sketches."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lineargraph.teaching import draw

    img = os.path.join(out, "img")
    os.makedirs(img, exist_ok=True)
    motor = lineargraph.load_model("dc_motor_rack_pinion")
    for view in ("graph", "tree", "links"):
        fig = draw(motor, view=view)
        fig.savefig(os.path.join(img, f"chapter3_{view}.png"), dpi=100, bbox_inches="tight")
        plt.close(fig)
    gear = lineargraph.load_model("gear_train")
    fig = draw(gear, view="all")
    fig.savefig(os.path.join(img, "gear_train_all.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)
    kinds = list(lineargraph.KINDS.values())
    cols = 3
    rows = -(-len(kinds) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(10.5, 2.0 * rows))
    for ax in axes.flat:
        ax.axis("off")
    for ax, kind in zip(axes.flat, kinds):
        _sketch(ax, kind)
    fig.suptitle("+ marks n1: across = x(n1) - x(n2); the blue arrow: the through variable, "
                 "n1 to n2 inside the element", fontsize=12)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "elements.png"), dpi=110)
    plt.close(fig)


def element_gallery(out):
    """``out/elements.md``: the sketch of every element kind and the table of their data."""
    lines = ["![Every element kind](/_generated/img/elements.png)", "",
             "| kind | domain | energy type | parameter unit | law |", "|---|---|---|---|---|"]
    for name, kind in lineargraph.KINDS.items():
        dom = kind.domain or (", ".join(kind.domains) if kind.domains else "any")
        lines.append(f"| `{name}` | {dom} | `{kind.etype.value}` | "
                     f"{'`' + kind.param_unit + '`' if kind.param_unit else '-'} | "
                     f"{kind.description} |")
    with open(os.path.join(out, "elements.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")


def notebooks(out, root):
    """Copy the notebooks of ``examples/`` to ``out/tutorials``."""
    dest = os.path.join(out, "tutorials")
    os.makedirs(dest, exist_ok=True)
    src = os.path.join(root, "examples")
    names = sorted(f for f in os.listdir(src) if f.endswith(".ipynb"))
    for f in names:
        shutil.copyfile(os.path.join(src, f), os.path.join(dest, f))
    with open(os.path.join(out, "tutorials", "index.md"), "w") as fh:
        fh.write("# Tutorials\n\nThe lessons of `examples/`, executed when this site was built: "
                 "a course path. Lessons 1-7 teach the linear-graph method on textbook systems "
                 "(an RLC circuit, mechanics, a model of your own from a description in words, "
                 "two-ports and their sign conventions, electromechanical transducers, fluid and "
                 "thermal systems, frequency response and modes); lessons 8-10 are the capstone, "
                 "the thesis' robot (the DC motor drive of chapter 3, the eversion robot with "
                 "stick-slip friction of chapter 4, the velocity loop of chapter 6). Each ends with "
                 "a *Try it* section.\n\n"
                 "```{toctree}\n:maxdepth: 1\n\n" + "".join(f"{f[:-6]}\n" for f in names)
                 + "```\n")


def kernel(root):
    """Write a ``python3`` kernelspec that runs this interpreter with ``root``
    first on PYTHONPATH (so notebooks execute with this checkout's
    lineargraph, whatever other kernels the machine has) and return the
    directory holding its ``kernels/`` folder (for JUPYTER_PATH, or the
    ``kernel_dirs`` of a kernelspec manager: ``<dir>/kernels``)."""
    import json
    import sys
    import tempfile

    where = tempfile.mkdtemp(prefix="lineargraph-kernel-")
    spec = os.path.join(where, "kernels", "python3")
    os.makedirs(spec)
    path = os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")]))
    with open(os.path.join(spec, "kernel.json"), "w") as fh:
        json.dump({"argv": [sys.executable, "-m", "ipykernel_launcher", "-f",
                            "{connection_file}"],
                   "display_name": "Python 3 (lineargraph)", "language": "python",
                   "env": {"MPLBACKEND": "module://matplotlib_inline.backend_inline",
                           "PYTHONPATH": path}}, fh)
    return where


def write_all(out, root):
    """Write every generated page under ``out`` (emptied first)."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    api_pages(out)
    cli_page(out)
    images(out)
    element_gallery(out)
    notebooks(out, root)
