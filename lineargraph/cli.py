"""The ``lineargraph`` command: every subcommand is defined here.

Subcommands
-----------
``lineargraph equations MODEL [--format text|latex|json] [--parameter-set NAME] [--outputs EXPR ...] [--keep-in-tree NAME ...] [--keep-in-links NAME ...] [-o FILE]``
    Derive and print the equations: the elemental, continuity and
    compatibility equations and the state (and output) equations, as text,
    LaTeX (:func:`lineargraph.core.printing.model_latex`) or JSON
    (:func:`model_json` documents every key); ``--keep-in-tree`` and
    ``--keep-in-links`` add tree requests to the model's own.
``lineargraph simulate MODEL [--t-end T] [--param NAME=VALUE ...] [--x0 NAME=VALUE ...] [--input NAME=EXPR ...] [--outputs EXPR ...] [-o FILE ...] [--plot FILE.png] [--csv FILE] [--parameter-set NAME] [--max-steps N] [--max-wall-time S]``
    Simulate a model (:func:`lineargraph.simulate`) from the initial
    states ``--x0`` (by name, 0 for the others), with inputs given as
    expressions of ``t`` (``--input Vs=5*sin(2*pi*t)``), print the final
    states and outputs and the events, and write a CSV and/or a plot
    (``-o`` by the file's extension: ``.csv`` or an image).
``lineargraph draw MODEL --out FILE.png [--parameter-set NAME] [--view graph|tree|links|all] [--dpi N]``
    Draw the linear graph, its normal tree and its links
    (:func:`lineargraph.teaching.draw`).
``lineargraph check MODEL [--parameter-set NAME] [--unit NAME=UNIT ...] [--outputs EXPR ...]``
    Check units and dimensions (:func:`lineargraph.units.check`); exit
    status 1 when there is an error, 0 otherwise (``--output`` is an alias
    of ``--outputs``).  pint is needed only where a value carries a unit.
``lineargraph exercises MODEL -o DIR [--solutions] [--what KIND ...] [--parameter-set NAME]``
    Write ``DIR/MODEL_exercises.ipynb``, a notebook of exercises with
    automatic feedback (:func:`lineargraph.teaching.exercises.exercises`,
    :func:`~lineargraph.teaching.exercises.write_notebook`): the state,
    elemental, continuity and compatibility equations of the model, or
    the kinds ``--what`` names; with ``--solutions`` also
    ``DIR/MODEL_solutions.ipynb``, the teacher's copy.
``lineargraph analyze MODEL [--parameter-set NAME] [--param NAME=VALUE ...] [--inputs NAME ...] [--outputs EXPR ...] [--step FILE] [--bode FILE] [--hz] [--format text|json] [-o FILE]``
    The operating point at the model's input values (a nonlinear model is
    linearized about it: :func:`lineargraph.analysis.linearize`), the
    modes (:func:`lineargraph.analysis.modes`), the transfer functions
    from the inputs to the outputs (default: every input, the states) with
    numeric coefficients, the DC gains, and the step responses and Bode
    plots (rad/s, or Hz with ``--hz``) as image files.  The JSON keys are
    ``name``, ``linearized``, ``operating_point`` (``{"states": {name:
    float}, "inputs": {name: float}}`` or null, then
    ``operating_point_error`` says why), ``modes`` (one
    ``{"eigenvalue": [re, im], "natural_frequency": rad/s,
    "damping_ratio", "time_constant": s or null}`` per eigenvalue, by
    increasing ``|Re|``), ``transfer_functions`` (``{"input", "output",
    "expr"}``: a rational function of ``s``, read back by
    :func:`lineargraph.core.parsing.parse_expr`), ``dc_gains``
    (``{output: {input: float}}``, or null when ``A`` is singular, then
    ``dc_gain_error``) and ``files`` (the images written).
``lineargraph export MODEL --to fmu|fmu-cs|matlab -o PATH [--param NAME=VALUE ...] [--input NAME=EXPR ...] [--x0 NAME=VALUE ...] [--outputs EXPR ...] [--parameter-set NAME] [--force]``
    Export what ``simulate`` would run (the model file's SIMULATE entry,
    with the same ``--param``, ``--input``, ``--x0`` and ``--outputs``) to
    another tool (:data:`lineargraph.export.EXPORTERS`): an FMU (FMI 2.0
    Model Exchange, ``fmu-cs`` Co-Simulation) or a folder of MATLAB/Octave
    functions (:func:`lineargraph.export.to_matlab`).  An existing PATH is
    refused without ``--force``.
``lineargraph models``
    List the models that ship with the package, one line each
    (:func:`lineargraph.builtin_models`).
``lineargraph cache info|clear``
    Where the cache of derived models and generated code is
    (:mod:`lineargraph.numeric.cache`), whether it is on and how many
    entries it holds; or remove them all.  ``simulate MODEL.py`` run again
    with the same arguments on the same files (the model file and what it
    imports and reads: :mod:`lineargraph.sim.runcache`) runs from its
    entry, without running the model file or loading sympy.
``lineargraph --version``
    Print the version.

MODEL is a model's Python file (code: it is run), a saved JSON system
(data: never run) or the name of a built-in model (``eversion_robot``).
Every error of the package is printed as one line ``error: ...`` with exit
status 2; ``lineargraph --debug ...`` (or
``--debug`` after the subcommand) raises it instead, showing the traceback.
Output files (``-o``, ``--csv``, ``--plot``, ``--step``, ``--bode``) are
checked before any work starts, and an error in writing one is one line
as well; so is every bad flag value (an :class:`ArgumentError` or
:class:`ParameterError` naming the flag and the value).  Every option's
help shows its default.

The library modules only provide functions; this module turns command
lines into calls of them.  Building the parser imports only argparse and
the package's exceptions (``lineargraph --help`` is as quick as Python's
start): each subcommand imports what it needs when it runs (sympy and
networkx to load a model, scipy to simulate, matplotlib to draw).
"""

import argparse
import json
import math
import os
import re
import sys

from . import __version__
from ._model_files import builtin_model_file, builtin_models, is_model_name
from .export import EXPORTERS, exporter
from .numeric import cache
from .exceptions import (AnalysisError, ArgumentError, LineargraphError, ModelError, ParameterError,
                         SimulationError, UnitError)

__all__ = ["build_parser", "main", "model_json"]

_MODEL_HELP = ("model .py file, saved .json system, or the name of a built-in model "
               "(`lineargraph models` lists them)")
_PARAMETER_SET_HELP = "named parameter set of a model file (default: the model's own)"


def model_json(model, equations=None):
    """The JSON document of ``lineargraph equations --format json``.

    Parameters
    ----------
    model : StateModel
        The model (with its outputs, if any).
    equations : EquationSet, optional
        The equation set it was derived from (``system.equations()`` for
        the same tree requests); without it ``equations`` is null.

    Returns
    -------
    dict
        Every key, its type and its meaning (every expression is a string,
        see below):

        ``name`` : str
            The model's (system's) name.
        ``states``, ``inputs``, ``outputs`` : list of str
            The names in the model's order: the state variables, the
            inputs (one per source, named after it) and the outputs (each
            output's name: the expression as given, ``[]`` without outputs).
        ``parameters`` : dict
            Parameter name to its value (float) or null when it has none.
        ``input_values`` : dict
            Input name to its default signal: a float or an expression of ``t``.
        ``rhs`` : dict
            State name to ``f``, the right-hand side of its state equation.
        ``output_exprs`` : dict
            Output name to its expression of the states and inputs.
        ``A``, ``B``, ``C``, ``D`` : list of list of str, or null
            The state-space matrices of ``x' = A x + B u``, ``y = C x + D u``
            (rows: states for A and B, outputs for C and D; columns:
            states for A and C, inputs for B and D); null for a nonlinear model.
        ``order`` : int
            The number of states.
        ``tree``, ``links`` : list of str
            The branches of the normal tree and the links.
        ``dependent_storage`` : list of str
            The energy-storage branches whose variable is not a state.
        ``counts`` : dict of str to int
            ``n_branches``, ``n_nodes``, ``n_sources``,
            ``n_across_sources``, ``n_through_sources``, ``n_graphs``
            (separate graphs), ``n_domains``, ``order``, ``n_elemental``,
            ``n_continuity``, ``n_compatibility``, ``n_tree``, ``n_links``,
            ``n_tracked``: the fields of
            :class:`~lineargraph.core.classification.Counts` (``order``
            counts the independent storage elements, ``n_tracked`` the
            tracked states: the model's ``order`` above is their sum).
        ``equations`` : dict or null
            ``{"elemental": [...], "continuity": [...], "compatibility": [...]}``,
            each equation ``{"lhs": str, "derivative": bool, "rhs": str,
            "source": str}``: its two sides, ``lhs = rhs``, or
            ``d(lhs)/dt = rhs`` when ``derivative`` is true (the law of an
            energy-storage element: ``lhs`` is then the name of its
            variable), and what produced it (the element of an elemental
            equation, the tree branch whose cut-set gives a continuity
            equation, the link whose loop gives a compatibility equation).

    Every expression string is written by
    :func:`lineargraph.core.parsing.expr_text` and reads back exactly with
    :func:`lineargraph.core.parsing.parse_expr` (which runs no code); every
    name in it is a symbol, so ``I``, ``N``, ``S``, ``gamma`` or ``nan``
    mean the symbols of those names, Euler's number is ``exp(1)`` and
    floats keep all their digits.  ``sympy.sympify`` reads some names as
    its own objects (``I`` as the imaginary unit, ``gamma`` as a function):
    use ``parse_expr``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b")
    >>> d = model_json(s.state_model(outputs=["i_C"]), s.equations())
    >>> d["states"], d["rhs"], d["parameters"]
    (['V_C'], {'V_C': '-V_C/(C*R) + Vs/(C*R)'}, {'C': None, 'R': 2.0})
    >>> d["outputs"], d["C"], d["counts"]["n_branches"]
    (['i_C'], [['-1/R']], 3)
    >>> d["equations"]["compatibility"]
    [{'lhs': 'V_R', 'derivative': False, 'rhs': '-V_C + V_Vs', 'source': 'R'}]
    >>> d["equations"]["elemental"][1]
    {'lhs': 'V_C', 'derivative': True, 'rhs': 'i_C/C', 'source': 'C'}
    >>> from lineargraph.core.parsing import parse_expr
    >>> parse_expr(d["rhs"]["V_C"]) == s.state_model().rhs[0]
    True
    """
    from .core.classification import derivative_symbol
    from .core.parsing import expr_text

    # each derivative symbol dx/dt of a branch variable x, to x
    v = model.variables
    variable_of = {derivative_symbol(x): x for x in (*v.across.values(), *v.through.values(),
                                                     *v.energy.values())}

    def mat(m):
        return [[expr_text(x) for x in row] for row in m.tolist()]

    def eq(e):
        lhs, rhs = e.eq.lhs, e.eq.rhs
        var = variable_of.get(lhs)
        lhs = var if var is not None else lhs
        if any(x.name.endswith("/dt") for x in lhs.free_symbols | rhs.free_symbols):
            # a derivative inside an expression: its text would read back as a division
            raise ModelError(f"equation {e} of {e.source!r}: a time derivative inside an "
                             "expression has no JSON form")
        return {"lhs": expr_text(lhs), "derivative": var is not None, "rhs": expr_text(rhs),
                "source": e.source}

    def eqs(group):
        return [eq(e) for e in group]

    c = model.variables.counts
    lin = model.is_linear
    return {
        "name": model.name,
        "states": [str(x) for x in model.states],
        "inputs": [str(u) for u in model.inputs],
        "outputs": [str(y) for y in model.outputs],
        "parameters": {p.name: model.values.get(p.name) for p in model.parameters},
        "input_values": {k: (v if isinstance(v, float) else expr_text(v))
                         for k, v in model.input_values.items()},
        "rhs": {str(x): expr_text(f) for x, f in zip(model.states, model.rhs)},
        "output_exprs": {str(y): expr_text(g) for y, g in zip(model.outputs, model.output_exprs)},
        "A": mat(model.A) if lin else None,
        "B": mat(model.B) if lin else None,
        "C": mat(model.C) if lin else None,
        "D": mat(model.D) if lin else None,
        "order": model.order,
        "tree": list(model.tree.tree),
        "links": list(model.tree.links),
        "dependent_storage": list(model.tree.dependent),
        "counts": {"n_branches": c.B, "n_nodes": c.N, "n_sources": c.S,
                   "n_across_sources": c.S_A, "n_through_sources": c.S_T, "n_graphs": c.N_d,
                   "n_domains": c.domains, "order": c.order, "n_elemental": c.n_elemental,
                   "n_continuity": c.n_continuity, "n_compatibility": c.n_compatibility,
                   "n_tree": c.n_tree, "n_links": c.n_links, "n_tracked": c.tracked},
        "equations": None if equations is None else {
            "elemental": eqs(equations.elemental), "continuity": eqs(equations.continuity),
            "compatibility": eqs(equations.compatibility)},
    }


# ------------------------------------------------------- shared flag helpers
def _pairs(items, option, example):
    """``["x=1", ...]`` of a repeatable ``option`` to ``[("x", "1"), ...]``;
    an :class:`ArgumentError` naming the option and the item when one is
    not ``NAME=VALUE``, or a name is given twice."""
    out = {}
    for it in items or ():
        name, sep, value = it.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise ArgumentError(f"{option} {it!r}: expected NAME=VALUE, e.g. {example}")
        if name in out:
            raise ArgumentError(f"{option} {name}: given twice ({out[name]!r} and {value!r})")
        out[name] = value
    return out


def _number(option, name, text):
    """``text`` of ``option NAME=TEXT`` as a finite float, or an
    :class:`ArgumentError` naming the option, the name and the text."""
    try:
        v = float(text)
    except ValueError:
        raise ArgumentError(f"{option} {name}={text}: {text!r} is not a number") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ArgumentError(f"{option} {name}={text}: the value is not finite")
    return v


def _known(option, name, names, what):
    """An :class:`ArgumentError` when ``name`` of ``option`` is not one of ``names``."""
    if name not in names:
        raise ArgumentError(f"{option} {name}: the model has no {what} {name!r}; its {what}s are "
                            + (", ".join(names) or "(none)"))


def _flagged(option, value, fn, *args, **kwargs):
    """``fn(*args, **kwargs)``; an error of the package it raises is an
    :class:`ArgumentError` naming ``option`` and ``value`` (the flag the
    bad value came from)."""
    try:
        return fn(*args, **kwargs)
    except ArgumentError:
        raise
    except LineargraphError as exc:
        raise ArgumentError(f"{option} {value!r}: {exc}") from None


def _with_outputs(model, outputs, option="--outputs"):
    """``model`` with the ``--outputs`` expressions, each checked on its own
    so that an error names the one at fault."""
    if not outputs:
        return model
    for o in outputs:
        _flagged(option, o, model.express, o)
    return model.with_outputs(list(outputs))


def _model_for(system, args):
    """The state model of ``system`` with the ``--keep-in-tree`` /
    ``--keep-in-links`` requests of ``args`` added to the system's own, and
    its ``--outputs``; and the equation set of the same tree."""
    kt, kl = list(args.keep_in_tree or ()), list(args.keep_in_links or ())
    given = ", ".join([f"--keep-in-tree {n}" for n in kt] + [f"--keep-in-links {n}" for n in kl])
    kt, kl = list(system.keep_in_tree) + kt, list(system.keep_in_links) + kl
    try:
        eqset = system.equations(kt, kl)
    except LineargraphError as exc:
        if not given:
            raise
        raise ArgumentError(f"{given}: {exc}") from None
    model = system.state_model(keep_in_tree=kt, keep_in_links=kl)
    return _with_outputs(model, args.outputs), eqset


def _check_outputs(paths, option, formats):
    """Check every ``-o`` file of ``paths`` (by extension: one of
    ``formats``, a mapping of extension to what it writes); returns
    ``[(path, what), ...]``."""
    out = []
    for path in paths or ():
        ext = os.path.splitext(path)[1].lstrip(".").lower()
        _check_output(path, option, sorted(formats))
        out.append((path, formats[ext]))
    return out


def _write_text(path, text):
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text + "\n")


# ---------------------------------------------------------------- equations
def _equations(args):
    from .core.io import load_model
    from .core.printing import equations_text, model_latex

    if args.out:
        _check_output(args.out, "--out")
    system = load_model(args.model, args.parameter_set)
    model, eqset = _model_for(system, args)
    if args.format == "json":
        text = json.dumps(model_json(model, eqset), indent=1)
    elif args.format == "latex":
        text = model_latex(model, eqset)
    else:
        text = equations_text(eqset) + "\n\n" + str(model)
    if args.out:
        _write(args.out, "--out", "the equations", _write_text, args.out, text)
    else:
        print(text)
    return 0


# ----------------------------------------------------------------- simulate
#: A number followed by a unit, as ``--param`` takes it (``100 mohm``, ``8130 rpm``).
_NUMBER_WITH_UNIT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*[A-Za-z(]")


def _parse_assignments(items):
    """``["R=2", "L=0.1 mH", ...]`` of ``--param`` to ``{"R": 2.0, "L": "0.1 mH", ...}``:
    a number, or a string with a unit (read by :meth:`System.set_values`)."""
    out = {}
    for it in items or ():
        if "=" not in it:
            raise ParameterError(f"--param {it!r}: expected NAME=VALUE")
        k, v = it.split("=", 1)
        k, v = k.strip(), v.strip()
        if not v:
            raise ParameterError(f"--param {k}: no value (expected NAME=VALUE)")
        try:
            out[k] = float(v)
        except ValueError:
            if not _NUMBER_WITH_UNIT.match(v):
                raise ParameterError(f"--param {k}: value {v!r} is not a number (nor a number "
                                     "with a unit, such as '100 mohm')") from None
            out[k] = v  # a number with a unit ('100 mohm'); set_values reads and checks it
    return out


def _apply_params(system, items):
    """Set the ``--param`` values on ``system`` (loaded for this command) with
    :meth:`System.set_values`: the checks and units of the API, each error
    naming the flag; returns the names set."""
    assigned = _parse_assignments(items)
    for name, value in assigned.items():
        try:
            system.set_values(**{name: value})
        except (ParameterError, UnitError) as exc:
            raise type(exc)(f"--param {name}={value}: {exc}") from None
    return set(assigned)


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


def _write(out, option, what, fn, *args, note=None, **kwargs):
    """``fn(*args, **kwargs)`` writing the file ``out``; an error in writing is one
    :class:`ArgumentError` naming the option and the file.  ``wrote FILE``
    is printed on ``note`` (default stdout; stderr when stdout carries a
    JSON document)."""
    try:
        fn(*args, **kwargs)
    except (OSError, ValueError) as exc:
        raise ArgumentError(f"{option}: cannot write {what} to {out!r}: {exc}") from None
    print(f"wrote {out}", file=note or sys.stdout)


def _inputs(system, items):
    """``--input NAME=EXPR`` items to ``{name: expression of t}``, parsed
    safely (:func:`lineargraph.core.parsing.to_expr`), each name an input
    of the model and each expression of ``t`` and the parameters only."""
    from .core.parsing import to_expr
    from .core.classification import t as time

    if not items:
        return {}
    model = system.state_model()
    names = [str(u) for u in model.inputs]
    allowed = {time} | set(model.parameters)
    out = {}
    for name, text in _pairs(items, "--input", "Vs=5*sin(2*pi*t)").items():
        _known("--input", name, names, "input")
        e = _flagged("--input", f"{name}={text}", to_expr, text, f"input {name!r}")
        bad = sorted(str(x) for x in e.free_symbols - allowed)
        if bad:
            raise ArgumentError(f"--input {name}={text}: unknown name(s) {', '.join(bad)}; an "
                                "input is an expression of t and the model's parameters")
        out[name] = e
    return out


def _run_model(args):
    """What ``simulate`` and ``export`` run: the model file's SIMULATE entry (a
    closed loop ...) or its system, with ``--param`` (set on a system with its
    units; the numbers for ``params=`` of anything else), ``--input``, ``--x0``
    and ``--outputs`` checked, each error naming its flag.  Returns
    ``(model, params or None, inputs, x0)``."""
    from .core.io import load_simulation
    from .core.system import System

    system = load_simulation(args.model, args.parameter_set)
    if isinstance(system, System):
        params, sim_params = _apply_params(system, args.param), None
    else:  # a closed loop or a model: the values (numbers) go to params=
        sim_params = _parse_assignments(args.param)
        bad = sorted(k for k, v in sim_params.items() if isinstance(v, str))
        if bad:
            raise ParameterError(f"--param {bad[0]}: {type(system).__name__} {system.name!r} "
                                 "takes numbers in SI units only")
        params = set(sim_params)
    inputs = _inputs(system, args.input)
    both = sorted(set(inputs) & params)
    if both:
        raise ArgumentError(f"--input {both[0]} and --param {both[0]}: the input is given twice")
    x0 = {}
    if args.x0:  # the states by name (a derivation only when --x0 is given)
        names = [str(x) for x in system.state_model().states]
        for name, text in _pairs(args.x0, "--x0", f"{names[0] if names else 'x'}=1.5").items():
            _known("--x0", name, names, "state")
            x0[name] = _number("--x0", name, text)
    if args.outputs:
        _with_outputs(system.state_model(), args.outputs)  # each expression checked, named
    return system, sim_params, inputs, x0


#: The budgets of simulate() and the flags that set them.
_BUDGET_FLAGS = {"max_steps": "--max-steps", "max_wall_time": "--max-wall-time"}


def _cache_request(args):
    """The arguments of ``simulate`` that change the run (the key of its
    cache entry, :mod:`lineargraph.sim.runcache`)."""
    return {k: getattr(args, k) for k in ("parameter_set", "t_end", "param", "x0", "input",
                                          "outputs", "dt", "n_points", "max_steps",
                                          "max_wall_time")}


def _cached_run(args, key):
    """The result of ``simulate`` from its cache entry (no model file run,
    no sympy), or None (no entry, a file changed, or anything the entry
    does not hold: then the run is made as without a cache)."""
    from .sim.runcache import load
    from .sim.stepping import CodeEngine, run

    data = load(key)
    if data is None:
        return None

    def symbolic():  # only for what the entry lacks (a branch variable asked for later)
        from .sim.driver import symbolic_engine

        system, sim_params, inputs, _ = _run_model(args)
        return symbolic_engine(system, list(args.outputs) or None, sim_params, inputs or None)

    try:
        return run(lambda: CodeEngine(data["run"], symbolic), args.t_end, data["x0"] or None,
                   max_steps=args.max_steps, max_wall_time=args.max_wall_time, dt=args.dt,
                   n_points=args.n_points)
    except Exception:  # an error or a gap on the cached path: the run without it says what
        return None


def _simulate(args):
    # the driver imports scipy and sympy: loaded when a simulation runs, not to build the parser
    from .sim.runcache import file_key

    # the grid flags and output files are checked before the model is loaded and simulated
    if args.dt is not None and not (math.isfinite(args.dt) and args.dt > 0):
        raise ArgumentError(f"--dt {args.dt}: the grid step must be a positive number of seconds")
    if args.n_points is not None and args.n_points < 2:
        raise ArgumentError(f"--n-points {args.n_points}: the grid needs at least 2 points")
    if args.csv:
        _check_output(args.csv, "--csv")
    if args.plot:
        _check_output(args.plot, "--plot", _image_formats())
    outs = []
    if args.out:
        formats = {f: "the plot" for f in _image_formats()}
        formats["csv"] = "the CSV"
        outs = _check_outputs(args.out, "--out", formats)
    # a model file run before with the same arguments and files: its cached run (a
    # built-in model's name: its file, found without loading the core)
    key = None
    if cache.enabled():
        model_file = _model_file(args.model)
        if model_file is not None and os.path.isfile(model_file):
            key = file_key(model_file, _cache_request(args))
    r = _cached_run(args, key) if key is not None else None
    if r is None:
        r = _simulate_model(args, key)
    print(r.message)
    print(f"method: {r.method} ({r.method_info})")
    for n in r.states:
        print(f"  {n}(t_end) = {r[n][-1]:.6g} {r.unit(n)}")
    for n in r.outputs:
        print(f"  {n}(t_end) = {r[n][-1]:.6g}")
    for tt, lab in r.events[:20]:
        print(f"  event t={tt:.6g} s: {lab}")
    if len(r.events) > 20:
        print(f"  ... {len(r.events) - 20} more events")
    if args.csv:
        _write(args.csv, "--csv", "the CSV", r.to_csv, args.csv)
    if args.plot:
        _write(args.plot, "--plot", "the plot", r.plot, path=args.plot)
    for path, what in outs:
        if what == "the CSV":
            _write(path, "--out", what, r.to_csv, path)
        else:
            _write(path, "--out", what, r.plot, path=path)
    return 0


def _model_file(model):
    """The file of ``model`` (a path, or the name of a built-in model), or
    None for a name that is no built-in model (loading it says so)."""
    if not is_model_name(model):
        return model
    try:
        return builtin_model_file(model)
    except LineargraphError:
        return None


def _simulate_model(args, key):
    """``simulate`` without a cache entry: the model file run, the model
    derived and simulated; the entry stored under ``key`` (when not None)."""
    from .sim.driver import budget_error, run_key, simulate
    from .sim.runcache import store, watch

    with watch() as files:
        system, sim_params, inputs, x0 = _run_model(args)
    outputs = list(args.outputs) or None
    try:
        r = simulate(system, args.t_end, x0=x0 or None, inputs=inputs or None, params=sim_params,
                     outputs=outputs, max_steps=args.max_steps,
                     max_wall_time=args.max_wall_time, dt=args.dt, n_points=args.n_points)
    except SimulationError as exc:
        budget = getattr(exc, "budget", None)
        if budget in _BUDGET_FLAGS:  # the message names the flag, not the Python keyword
            raise budget_error(budget, exc.limit, exc.t, exc.steps,
                               name=_BUDGET_FLAGS[budget]) from exc
        raise
    k = run_key(system, outputs, sim_params, inputs or None) if key is not None else None
    entry = cache.load(k) if k is not None else None  # what simulate() stored
    if entry is not None:
        store(key, files | {os.path.abspath(_model_file(args.model))}, {"run": entry, "x0": x0})
    return r


def _cache(args):
    if args.action == "clear":
        print(f"removed {cache.clear()} entries from {cache.cache_dir()}")
        return 0
    i = cache.info()
    print(f"directory: {i['directory']}")
    print(f"enabled: {'yes' if i['enabled'] else 'no (LINEARGRAPH_CACHE=0)'}")
    print(f"entries: {i['entries']} ({i['bytes'] / 1024:.1f} KiB)")
    return 0


# ------------------------------------------------------------------- export
def _export(args):
    try:
        fn = exporter(args.to)
    except ArgumentError as exc:
        raise ArgumentError(f"--to {args.to}: {exc}") from None
    out = args.out
    where = f"-o {out!r}"
    if os.path.exists(out) and not args.force:
        raise ArgumentError(f"{where}: exists; give --force to overwrite it")
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise ArgumentError(f"{where}: no directory {os.path.dirname(out) or parent!r}")
    system, params, inputs, x0 = _run_model(args)
    try:
        fn(system, out, params=params, inputs=inputs or None, outputs=list(args.outputs) or None,
           x0=x0 or None, overwrite=args.force)
    except OSError as exc:
        raise ArgumentError(f"{where}: cannot write the {args.to} export: {exc}") from None
    print(f"wrote {out}")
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
    report = check(system, outputs=args.outputs or None, units=_parse_unit_args(args.unit))
    print(report)
    return 0 if report.ok else 1


# ------------------------------------------------------------------ analyze
def _analysis_json(report):
    """The JSON document of ``analyze --format json`` (its keys: see the
    module docstring) from what :func:`_analyze` computed."""
    from .core.parsing import expr_text

    def num(v):
        v = float(v)
        return v if v == v and abs(v) != float("inf") else None

    point = report["point"]
    return {
        "name": report["name"],
        "linearized": report["linearized"],
        "operating_point": None if point is None else {
            "states": {str(k): float(v) for k, v in point[0].items()},
            "inputs": {str(k): float(v) for k, v in point[1].items()}},
        "operating_point_error": report["point_error"],
        "modes": [{"eigenvalue": [float(lam.real), float(lam.imag)],
                   "natural_frequency": float(w), "damping_ratio": float(z),
                   "time_constant": num(tau)} for lam, w, z, tau in report["modes"]],
        "transfer_functions": [{"input": i, "output": o, "expr": expr_text(g)}
                               for i, o, g in report["tfs"]],
        "dc_gains": report["gains"],
        "dc_gain_error": report["gain_error"],
        "files": list(report["files"]),
    }


def _analyze(args):
    from .analysis.linearization import linearize, operating_point
    from .analysis.lti_analysis import (bode_plot, modes, step_response, steady_state_gain,
                                        transfer_matrix)
    from .core.io import load_model

    formats = None
    if args.step or args.bode:
        formats = _image_formats()
    if args.step:
        _check_output(args.step, "--step", formats)
    if args.bode:
        _check_output(args.bode, "--bode", formats)
    if args.out:
        _check_output(args.out, "--out")
    system = load_model(args.model, args.parameter_set)
    _apply_params(system, args.param)
    model = system.state_model()
    model = _with_outputs(model, args.outputs)
    in_names = [str(u) for u in model.inputs]
    for name in args.inputs or ():
        _known("--inputs", name, in_names, "input")
    ins = list(args.inputs) if args.inputs else in_names
    pv = model.numeric_values() if model.parameters else {}

    # the operating point at the model's input values (--param overrides)
    point = point_error = None
    try:
        op = operating_point(model, _constant_inputs(model), params=pv)
        point = op.evalf(pv)
    except AnalysisError as exc:
        if not model.is_linear:
            raise  # a nonlinear model is analysed about its operating point: none, no analysis
        point_error = str(exc)
    lin = model if model.is_linear else linearize(model, op, params=pv)
    outs = [str(y) for y in lin.outputs] or [str(x) for x in lin.states]

    md = modes(lin, pv)
    G = transfer_matrix(lin, params=pv, inputs=ins, outputs=outs if lin.outputs else None)
    tfs = [(i, o, G[r, c]) for c, i in enumerate(ins) for r, o in enumerate(outs)]
    gains = gain_error = None
    try:
        K = steady_state_gain(lin, inputs=ins, params=pv)
        gains = {o: {i: float(K[r, c]) for c, i in enumerate(ins)} for r, o in enumerate(outs)}
    except AnalysisError as exc:
        gain_error = str(exc)

    files = []
    note = sys.stderr if args.format == "json" and not args.out else None
    if args.step:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(len(outs), len(ins), squeeze=False, sharex="col",
                                 figsize=(4.5 * len(ins), 1.8 * len(outs) + 1))
        for c, i in enumerate(ins):
            step_response(lin, i, params=pv).plot(ax=list(axes[:, c]), title=f"step of {i}")
        fig.tight_layout()
        _write(args.step, "--step", "the step response", fig.savefig, args.step, note=note)
        plt.close(fig)
        files.append(args.step)
    if args.bode:
        import matplotlib.pyplot as plt

        pairs = [(i, o) for i in ins for o in outs]
        fig, axes = plt.subplots(2, len(pairs), squeeze=False, sharex="col",
                                 figsize=(4.5 * len(pairs), 5))
        for c, (i, o) in enumerate(pairs):
            bode_plot(lin, i, o, params=pv, axes=(axes[0, c], axes[1, c]), hz=args.hz)
        fig.tight_layout()
        _write(args.bode, "--bode", "the Bode plot", fig.savefig, args.bode, note=note)
        plt.close(fig)
        files.append(args.bode)

    report = {"name": model.name, "linearized": not model.is_linear, "point": point,
              "point_error": point_error, "tfs": tfs, "gains": gains, "gain_error": gain_error,
              "files": files,
              "modes": list(zip(md.eigenvalues, md.natural_frequencies, md.damping_ratios,
                                md.time_constants))}
    if args.format == "json":
        text = json.dumps(_analysis_json(report), indent=1)
    else:
        lines = [f"Analysis of {model.name!r}"
                 + (" (linearized about its operating point)" if report["linearized"] else "")]
        lines.append("Operating point:")
        if point is None:
            lines.append(f"  none: {point_error}")
        else:
            lines += [f"  {k} = {v:.6g}" for d in point for k, v in d.items()]
        lines += ["Modes:"] + ["  " + ln for ln in md.table().splitlines()]
        lines.append("Transfer functions:")
        lines += [f"  {o}/{i} = {g}" for i, o, g in tfs]
        lines.append("DC gains:")
        if gains is None:
            lines.append(f"  none: {gain_error}")
        else:
            lines += [f"  {o}/{i} = {v:.6g}" for o, row in gains.items() for i, v in row.items()]
        text = "\n".join(lines)
    if args.out:
        _write(args.out, "--out", "the analysis", _write_text, args.out, text)
    else:
        print(text)
    return 0


def _constant_inputs(model):
    """The model's default input values that are constants (name to value)."""
    return {k: v for k, v in model.input_values.items() if isinstance(v, float)}


# ---------------------------------------------------------------- exercises
def _exercises(args):
    from .core.io import load_model
    from .teaching.exercises import exercises, write_notebook

    out = args.out
    if os.path.exists(out) and not os.path.isdir(out):
        raise ArgumentError(f"-o {out!r}: is a file; give a directory")
    # a model given by name or file is loaded by name in the notebook; with a
    # parameter set, the loaded system itself is written into it
    source = load_model(args.model, args.parameter_set) if args.parameter_set else args.model
    exs = exercises(source, *((tuple(dict.fromkeys(args.what)),) if args.what else ()))
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise ArgumentError(f"-o {out!r}: cannot make the directory: {exc.strerror}") from None
    stem = os.path.splitext(os.path.basename(os.fspath(args.model)))[0]
    copies = [(f"{stem}_exercises.ipynb", False)]
    if args.solutions:
        copies.append((f"{stem}_solutions.ipynb", True))
    for name, solutions in copies:
        path = os.path.join(out, name)
        _write(path, "-o", "the notebook", write_notebook, exs, path, solutions=solutions)
    return 0


# ------------------------------------------------------------------- parser
def _models(args):
    models = builtin_models()  # the files' docstrings, read without loading the core
    width = max(map(len, models), default=0)
    for name, summary in models.items():
        print(f"{name:<{width}}  {summary}")
    return 0


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Every option's help ends with its default: ``(default: 5.0)``,
    ``(default: none)`` for an unset or empty one, unless the help says
    it already."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "(default" in text or action.default is argparse.SUPPRESS or not action.option_strings:
            return text
        if action.nargs == 0:  # a switch
            value = "off" if action.default is False else "on"
        else:
            value = "none" if action.default in (None, []) else "%(default)s"
        return f"{text} (default: {value})"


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
    fmt = _Help
    p = argparse.ArgumentParser(prog="lineargraph", formatter_class=fmt,
                                description="Linear graphs to state equations and simulators.")
    p.add_argument("--debug", action="store_true",
                   help="on an error, show the traceback instead of one line")
    p.add_argument("--version", action="version", version=f"lineargraph {__version__}")
    # also accepted after the subcommand (SUPPRESS: the subcommand does not reset it)
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="on an error, show the traceback instead of one line")
    sub = p.add_subparsers(dest="command", required=True)

    def command(name, help):
        c = sub.add_parser(name, parents=[debug], help=help, description=help, formatter_class=fmt)
        return c

    def common(c):
        c.add_argument("model", help=_MODEL_HELP)
        c.add_argument("--parameter-set", default=None, help=_PARAMETER_SET_HELP)

    def run_values(c):
        """The values of a run: --param, --x0, --input (simulate and export)."""
        c.add_argument("--param", action="append", metavar="NAME=VALUE",
                       help="override a parameter or constant input: a number (SI) or a number "
                       "with a unit, R='100 mohm' (repeatable)")
        c.add_argument("--x0", action="append", default=[], metavar="NAME=VALUE",
                       help="initial value of a state, by name; the others start at 0 "
                       "(repeatable)")
        c.add_argument("--input", action="append", default=[], metavar="NAME=EXPR",
                       help="an input as an expression of t, e.g. 'Vs=5*sin(2*pi*t)' "
                       "(repeatable)")

    def outputs(c, *aliases):
        c.add_argument("--outputs", *aliases, dest="outputs", action="append", default=[],
                       metavar="EXPR", help="an output: a branch variable, state or input, or an "
                       "expression of them, e.g. 'i_L' or 'V_C*i_L' (repeatable)")

    e = command("equations", "derive and print the state equations")
    common(e)
    e.add_argument("--format", choices=("text", "latex", "json"), default="text",
                   help="text, LaTeX (the whole derivation) or JSON (documented in "
                   "lineargraph.cli.model_json)")
    outputs(e)
    e.add_argument("--keep-in-tree", action="append", default=[], metavar="NAME",
                   help="keep this branch or element in the normal tree (repeatable)")
    e.add_argument("--keep-in-links", action="append", default=[], metavar="NAME",
                   help="keep this branch or element in the links (repeatable)")
    e.add_argument("-o", "--out", default=None, metavar="FILE",
                   help="write the output to FILE instead of the standard output")
    e.set_defaults(func=_equations)

    s = command("simulate", "simulate a model and write its plot / CSV")
    common(s)
    s.add_argument("--t-end", type=float, default=5.0, help="end time, s")
    run_values(s)
    outputs(s)
    s.add_argument("-o", "--out", action="append", default=[], metavar="FILE",
                   help="write FILE by its extension: .csv the CSV, an image (.png, .svg, .pdf "
                   "...) the plot (repeatable)")
    s.add_argument("--plot", default=None, metavar="FILE.png", help="write a plot")
    s.add_argument("--csv", default=None, metavar="FILE",
                   help="write t, the states (as `equations --format json` lists them) and outputs")
    grid = s.add_mutually_exclusive_group()
    grid.add_argument("--dt", type=float, default=None, metavar="DT",
                      help="report on a grid of step DT s from 0 to the end time (with t_end "
                           "and both sides of each event); default: the solver's steps")
    grid.add_argument("--n-points", type=int, default=None, metavar="N",
                      help="report on N evenly spaced times from 0 to the end time (with both "
                           "sides of each event)")
    s.add_argument("--max-steps", type=int, default=200_000, help="bound on the solver steps")
    s.add_argument("--max-wall-time", type=float, default=120.0, help="wall-time bound, s")
    s.set_defaults(func=_simulate)

    d = command("draw", "draw the linear graph, normal tree and links")
    common(d)
    d.add_argument("--out", required=True, help="output image file (.png, .svg, .pdf)")
    d.add_argument("--view", choices=("graph", "tree", "links", "all"), default="all",
                   help="what to draw")
    d.add_argument("--dpi", type=int, default=120, help="resolution of a raster image, dots per inch")
    d.set_defaults(func=_draw)

    c = command("check", "check units and dimensions of a model (exit 1 on an error)")
    common(c)
    c.add_argument("--unit", action="append", default=[], metavar="NAME=UNIT",
                   help="declare the unit a parameter's number is written in (repeatable)")
    outputs(c, "--output")
    c.set_defaults(func=_check)

    a = command("analyze", "operating point, modes, transfer functions, DC gains; step and "
                "Bode plots")
    common(a)
    a.add_argument("--param", action="append", metavar="NAME=VALUE",
                   help="override a parameter or constant input: a number (SI) or a number with a unit, R='100 mohm' (repeatable)")
    a.add_argument("--inputs", nargs="+", default=None, metavar="NAME",
                   help="the inputs of the transfer functions, gains and plots (default: all)")
    a.add_argument("--outputs", action="extend", nargs="+", default=[], metavar="EXPR",
                   help="the outputs: branch variables, states or expressions of them "
                   "(default: the states)")
    a.add_argument("--step", default=None, metavar="FILE.png",
                   help="write the step responses (one column per input) to an image file")
    a.add_argument("--bode", default=None, metavar="FILE.png",
                   help="write the Bode plots (one column per input-output pair) to an image file")
    a.add_argument("--hz", action="store_true", help="Bode frequency axis in Hz (not rad/s)")
    a.add_argument("--format", choices=("text", "json"), default="text",
                   help="text, or JSON (its keys: in the docstring of lineargraph.cli)")
    a.add_argument("-o", "--out", default=None, metavar="FILE",
                   help="write the output to FILE instead of the standard output")
    a.set_defaults(func=_analyze)

    x = command("exercises", "write a notebook of exercises with automatic feedback (and, "
                "with --solutions, the teacher's copy)")
    common(x)
    x.add_argument("-o", "--out", required=True, metavar="DIR",
                   help="the directory to write MODEL_exercises.ipynb (and "
                   "MODEL_solutions.ipynb) into")
    x.add_argument("--solutions", action="store_true",
                   help="also write the teacher's copy, with the solutions filled in")
    x.add_argument("--what", action="append", default=[],
                   choices=("state equation", "elemental", "continuity", "compatibility"),
                   help="the kind of equations asked for (repeatable; default: all)")
    x.set_defaults(func=_exercises)
    x = command("export", "export a model to another tool: an FMU (Model Exchange or "
                "Co-Simulation) or a MATLAB/Octave folder")
    common(x)
    x.add_argument("--to", required=True, metavar="FORMAT",
                   help="the format: " + ", ".join(EXPORTERS) + " (fmu: FMI 2.0 Model "
                   "Exchange, fmu-cs: Co-Simulation, matlab: a folder of .m functions)")
    x.add_argument("-o", "--out", required=True, metavar="PATH",
                   help="the file (an FMU) or folder (MATLAB) to write")
    run_values(x)
    outputs(x)
    x.add_argument("--force", action="store_true", help="overwrite an existing PATH")
    x.set_defaults(func=_export)

    m = command("models", "list the models that ship with the package")
    m.set_defaults(func=_models)

    k = command("cache", "show or clear the cache of derived models and generated code")
    k.add_argument("action", choices=("info", "clear"),
                   help="info: where it is and what it holds; clear: remove every entry")
    k.set_defaults(func=_cache)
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
