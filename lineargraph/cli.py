"""The ``lineargraph`` command: every subcommand is defined here.

Subcommands
-----------
``lineargraph equations MODEL [--format text|latex|json] [--parameter-set NAME]``
    Derive and print the state equations.
``lineargraph simulate MODEL [--t-end T] [--param NAME=VALUE ...] [--plot FILE.png] [--csv FILE] [--parameter-set NAME] [--max-steps N] [--max-wall-time S]``
    Simulate a model (:func:`lineargraph.simulate`), print the final states
    and the events, and write a CSV and/or a plot.
``lineargraph draw MODEL --out FILE.png [--parameter-set NAME] [--view graph|tree|links|all] [--dpi N]``
    Draw the linear graph, its normal tree and its links
    (:func:`lineargraph.teaching.draw`).
``lineargraph check MODEL [--parameter-set NAME] [--unit NAME=UNIT ...] [--output EXPR ...]``
    Check units and dimensions (:func:`lineargraph.units.check`); exit
    status 1 when there is an error, 0 otherwise.
``lineargraph models``
    List the models that ship with the package, one line each
    (:func:`lineargraph.builtin_models`).
``lineargraph --version``
    Print the version.

MODEL is a model's Python file (code: it is run), a saved JSON system
(data: never run) or the name of a built-in model (``eversion_robot``).
Every error of the package is printed as one line ``error: ...`` with exit
status 2; ``lineargraph --debug ...`` (or
``--debug`` after the subcommand) raises it instead, showing the traceback.
Output files (``--csv``, ``--plot``) are checked before a simulation
starts, and an error in writing one is one line as well.

The library modules only provide functions; this module turns command
lines into calls of them.  Building the parser imports only argparse and
the package's exceptions (``lineargraph --help`` is as quick as Python's
start): each subcommand imports what it needs when it runs (sympy and
networkx to load a model, scipy to simulate, matplotlib to draw).
"""

import argparse
import json
import os
import sys

from . import __version__
from .exceptions import ArgumentError, LineargraphError, ParameterError, UnitError

__all__ = ["build_parser", "main", "model_json"]

_MODEL_HELP = ("model .py file, saved .json system, or the name of a built-in model "
               "(`lineargraph models` lists them)")
_PARAMETER_SET_HELP = "named parameter set of a model file"


def model_json(model):
    """The JSON document of ``lineargraph equations --format json``.

    Fields: ``name``, ``states``, ``inputs``, ``parameters`` (name to value
    or null), ``input_values``, ``rhs`` (state name to an expression
    string), ``A`` and ``B`` (lists of lists of expression strings, null
    for a nonlinear model), ``order``, ``tree``, ``links``,
    ``dependent_storage`` and ``counts``.

    Every expression string is written by
    :func:`lineargraph.core.parsing.expr_text` and reads back exactly with
    :func:`lineargraph.core.parsing.parse_expr` (which runs no code); every
    name in it is a symbol, so ``I``, ``N``, ``S``, ``gamma`` or ``nan``
    mean the symbols of those names, Euler's number is ``exp(1)`` and
    floats keep all their digits.  ``sympy.sympify`` reads some names as
    its own objects (``I`` as the imaginary unit, ``gamma`` as a function):
    use ``parse_expr``.

    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b")
    >>> d = model_json(s.state_model())
    >>> d["states"], d["rhs"], d["parameters"]
    (['V_C'], {'V_C': '-V_C/(C*R) + Vs/(C*R)'}, {'C': None, 'R': 2.0})
    >>> from lineargraph.core.parsing import parse_expr
    >>> parse_expr(d["rhs"]["V_C"]) == s.state_model().rhs[0]
    True
    """
    from .core.parsing import expr_text

    def mat(m):
        return [[expr_text(x) for x in row] for row in m.tolist()]

    lin = model.is_linear
    return {
        "name": model.name,
        "states": [str(x) for x in model.states],
        "inputs": [str(u) for u in model.inputs],
        "parameters": {p.name: model.values.get(p.name) for p in model.parameters},
        "input_values": {k: (v if isinstance(v, float) else expr_text(v))
                         for k, v in model.input_values.items()},
        "rhs": {str(x): expr_text(f) for x, f in zip(model.states, model.rhs)},
        "A": mat(model.A) if lin else None,
        "B": mat(model.B) if lin else None,
        "order": model.order,
        "tree": list(model.tree.tree),
        "links": list(model.tree.links),
        "dependent_storage": list(model.tree.dependent),
        "counts": model.variables.counts.as_dict(),
    }


# ---------------------------------------------------------------- equations
def _equations(args):
    from .core.io import load_model
    from .core.printing import equations_text, model_latex

    system = load_model(args.model, args.parameter_set)
    model = system.state_model()
    if args.format == "json":
        print(json.dumps(model_json(model), indent=1))
    elif args.format == "latex":
        print(model_latex(model))
    else:
        print(equations_text(system.equations()))
        print()
        print(model)
    return 0


# ----------------------------------------------------------------- simulate
def _parse_assignments(items):
    """``["R=2", ...]`` of ``--param`` to ``{"R": 2.0, ...}``."""
    out = {}
    for it in items or ():
        if "=" not in it:
            raise ParameterError(f"--param {it!r}: expected NAME=VALUE")
        k, v = it.split("=", 1)
        k = k.strip()
        try:
            out[k] = float(v)
        except ValueError:
            raise ParameterError(f"--param {k}: value {v!r} is not a number") from None
    return out


def _image_formats():
    """The file formats (extensions) matplotlib writes, e.g. ``png``."""
    import matplotlib  # heavy, loaded only for a plot

    matplotlib.use("Agg")
    from matplotlib.backend_bases import FigureCanvasBase

    return sorted(FigureCanvasBase.get_supported_filetypes())


def _check_output(path, option, formats=None):
    """Refuse an output file ``path`` of ``option`` that cannot be written
    (a directory, a missing or read-only directory, a format not in
    ``formats``) before any work is done: an :class:`ArgumentError` naming
    the option and the file."""
    where = f"{option} {path!r}"
    if os.path.isdir(path):
        raise ArgumentError(f"{where}: is a directory; give a file name")
    if formats is not None:
        ext = os.path.splitext(path)[1].lstrip(".").lower()
        if ext not in formats:
            got = f"unknown format {ext!r}" if ext else "no file extension"
            raise ArgumentError(f"{where}: {got}; use one of " + ", ".join(f".{f}" for f in formats))
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ArgumentError(f"{where}: no directory {os.path.dirname(path) or parent!r}")
    target = path if os.path.exists(path) else parent
    if not os.access(target, os.W_OK):
        raise ArgumentError(f"{where}: not writable ({target!r})")


def _write(out, option, what, fn, *args, **kwargs):
    """``fn(*args, **kwargs)`` writing the file ``out``; an error in writing is one
    :class:`ArgumentError` naming the option and the file."""
    try:
        fn(*args, **kwargs)
    except (OSError, ValueError) as exc:
        raise ArgumentError(f"{option}: cannot write {what} to {out!r}: {exc}") from None
    print(f"wrote {out}")


def _simulate(args):
    # the driver imports scipy: loaded when a simulation runs, not to build the parser
    from .core.io import load_model
    from .sim.driver import simulate, unit_of

    # output files are checked before the model is loaded and simulated
    if args.csv:
        _check_output(args.csv, "--csv")
    if args.plot:
        _check_output(args.plot, "--plot", _image_formats())
    system = load_model(args.model, args.parameter_set)
    r = simulate(system, args.t_end, params=_parse_assignments(args.param),
                 max_steps=args.max_steps, max_wall_time=args.max_wall_time)
    print(r.message)
    print(f"method: {r.method} ({r.method_info})")
    for n in r.states:
        print(f"  {n}(t_end) = {r[n][-1]:.6g} {unit_of(n)}")
    for tt, lab in r.events[:20]:
        print(f"  event t={tt:.6g} s: {lab}")
    if len(r.events) > 20:
        print(f"  ... {len(r.events) - 20} more events")
    if args.csv:
        _write(args.csv, "--csv", "the CSV", r.to_csv, args.csv)
    if args.plot:
        _write(args.plot, "--plot", "the plot", r.plot, path=args.plot)
    return 0


# --------------------------------------------------------------------- draw
def _draw(args):
    from .core.io import load_model
    from .teaching.drawing import draw

    system = load_model(args.model, args.parameter_set)
    fig = draw(system, view=args.view)
    try:
        fig.savefig(args.out, dpi=args.dpi)
    except (OSError, ValueError) as exc:
        raise ArgumentError(f"cannot write drawing to {args.out!r}: {exc}") from None
    print(f"wrote {args.out}")
    return 0


# -------------------------------------------------------------------- check
def _parse_unit_args(items):
    """``["J1=g*m^2", ...]`` of ``--unit`` to ``{"J1": "g*m^2", ...}``."""
    out = {}
    for it in items or []:
        name, sep, unit = it.partition("=")
        if not sep or not name.strip() or not unit.strip():
            raise UnitError(f"--unit {it!r}: expected NAME=UNIT, e.g. J1=g*m^2")
        out[name.strip()] = unit.strip()
    return out


def _check(args):
    from .core.io import load_model
    from .units.dimensions import Finding
    from .units.report import CheckReport, check

    try:
        system = load_model(args.model, args.parameter_set)
    except LineargraphError as exc:
        # a model that cannot be built is a finding of the check (exit 1), not a usage error
        print(CheckReport(str(args.model), (Finding("error", None, str(exc)),)))
        return 1
    report = check(system, outputs=args.output or None, units=_parse_unit_args(args.unit))
    print(report)
    return 0 if report.ok else 1


# ------------------------------------------------------------------- parser
def _models(args):
    from .core.io import builtin_models

    models = builtin_models()
    width = max(map(len, models), default=0)
    for name, summary in models.items():
        print(f"{name:<{width}}  {summary}")
    return 0


def build_parser():
    """The argument parser of the ``lineargraph`` command, with every subcommand.

    Returns
    -------
    argparse.ArgumentParser
        Parsed arguments carry ``func``, the function that runs the
        subcommand and returns the exit status.

    Examples
    --------
    >>> p = build_parser()
    >>> a = p.parse_args(["simulate", "m.py", "--t-end", "2"])
    >>> a.command, a.t_end, a.max_steps
    ('simulate', 2.0, 200000)
    >>> p.parse_args(["draw", "m.py", "--out", "g.png"]).view
    'all'
    >>> p.parse_args(["check", "m.py", "--unit", "J1=g*m^2"]).unit
    ['J1=g*m^2']
    """
    p = argparse.ArgumentParser(prog="lineargraph",
                                description="Linear graphs to state equations and simulators.")
    p.add_argument("--debug", action="store_true",
                   help="on an error, show the traceback instead of one line")
    p.add_argument("--version", action="version", version=f"lineargraph {__version__}")
    # also accepted after the subcommand (SUPPRESS: the subcommand does not reset it)
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="on an error, show the traceback instead of one line")
    sub = p.add_subparsers(dest="command", required=True)

    e = sub.add_parser("equations", parents=[debug], help="derive and print the state equations")
    e.add_argument("model", help=_MODEL_HELP)
    e.add_argument("--format", choices=("text", "latex", "json"), default="text")
    e.add_argument("--parameter-set", default=None, help=_PARAMETER_SET_HELP)
    e.set_defaults(func=_equations)

    s = sub.add_parser("simulate", parents=[debug], help="simulate a model and write its plot / CSV")
    s.add_argument("model", help=_MODEL_HELP)
    s.add_argument("--t-end", type=float, default=5.0, help="end time in s (default 5)")
    s.add_argument("--param", action="append", metavar="NAME=VALUE",
                   help="override a parameter or constant input (repeatable)")
    s.add_argument("--plot", default=None, metavar="FILE.png", help="write a plot")
    s.add_argument("--csv", default=None, metavar="FILE",
                   help="write t, the states (as `equations --format json` lists them) and outputs")
    s.add_argument("--parameter-set", default=None, help=_PARAMETER_SET_HELP)
    s.add_argument("--max-steps", type=int, default=200_000, help="step bound")
    s.add_argument("--max-wall-time", type=float, default=120.0, help="wall-time bound, s")
    s.set_defaults(func=_simulate)

    d = sub.add_parser("draw", parents=[debug], help="draw the linear graph, normal tree and links")
    d.add_argument("model", help=_MODEL_HELP)
    d.add_argument("--out", required=True, help="output image file (.png, .svg, .pdf)")
    d.add_argument("--parameter-set", default=None, help=_PARAMETER_SET_HELP)
    d.add_argument("--view", choices=("graph", "tree", "links", "all"), default="all",
                   help="what to draw (default all)")
    d.add_argument("--dpi", type=int, default=120)
    d.set_defaults(func=_draw)

    c = sub.add_parser(
        "check", parents=[debug], help="check units and dimensions of a model (exit 1 on an error)")
    c.add_argument("model", help=_MODEL_HELP)
    c.add_argument("--parameter-set", default=None, help=_PARAMETER_SET_HELP)
    c.add_argument("--unit", action="append", default=[], metavar="NAME=UNIT",
                   help="declare the unit a parameter's number is written in (repeatable)")
    c.add_argument("--output", action="append", default=[], metavar="EXPR",
                   help="an output expression to check as well (repeatable)")
    c.set_defaults(func=_check)

    m = sub.add_parser("models", parents=[debug], help="list the models that ship with the package")
    m.set_defaults(func=_models)
    return p


def main(argv=None):
    """Entry point of the ``lineargraph`` command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 on success, 1 when ``check`` finds an error,
        2 on an error of the package (printed as one line ``error: ...``
        on stderr; with ``--debug`` the error is raised, its traceback
        shown).

    Examples
    --------
    >>> main(["equations", "no_such_model.py"])
    2
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except LineargraphError as exc:
        if args.debug:
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (``lineargraph equations M | head``): end quietly,
        # with stdout pointed at devnull so the interpreter's final flush is silent
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
