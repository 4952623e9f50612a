"""The ``lineargraph`` command.

Subcommands
-----------
``lineargraph equations MODEL [--format text|latex|json] [--parameter-set NAME]``
    Derive and print the state equations.  MODEL is a model's Python file
    (code: it is run) or a saved JSON system (data: never run).

Every error of the package is printed as one line ``error: ...`` with
exit status 2.
"""

import argparse
import json
import sys

import sympy as sp

from .exceptions import LineargraphError
from .core.io import load_model

__all__ = ["main", "model_json"]


def model_json(model):
    """The JSON document of ``lineargraph equations --format json``.

    Fields: ``name``, ``states``, ``inputs``, ``parameters`` (name to value
    or null), ``input_values``, ``rhs`` (state name to a sympy-parsable
    string), ``A`` and ``B`` (lists of lists of strings, null for a
    nonlinear model), ``order``, ``tree``, ``links``, ``dependent_storage``
    and ``counts``.

    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b")
    >>> d = model_json(s.state_model())
    >>> d["states"], d["rhs"], d["parameters"]
    (['V_C'], {'V_C': '-V_C/(C*R) + Vs/(C*R)'}, {'C': None, 'R': 2.0})
    """
    def mat(m):
        return [[sp.sstr(x) for x in row] for row in m.tolist()]

    lin = model.is_linear
    return {
        "name": model.name,
        "states": [str(x) for x in model.states],
        "inputs": [str(u) for u in model.inputs],
        "parameters": {p.name: model.values.get(p.name) for p in model.parameters},
        "input_values": {k: (v if isinstance(v, float) else str(v))
                         for k, v in model.input_values.items()},
        "rhs": {str(x): sp.sstr(f) for x, f in zip(model.states, model.rhs)},
        "A": mat(model.A) if lin else None,
        "B": mat(model.B) if lin else None,
        "order": model.order,
        "tree": list(model.tree.tree),
        "links": list(model.tree.links),
        "dependent_storage": list(model.tree.dependent),
        "counts": model.variables.counts.as_dict(),
    }


def _equations(args):
    system = load_model(args.model, args.parameter_set)
    model = system.state_model()
    if args.format == "json":
        print(json.dumps(model_json(model), indent=1))
    elif args.format == "latex":
        from .core.printing import model_latex

        print(model_latex(model))
    else:
        from .core.printing import equations_text

        print(equations_text(system.equations()))
        print()
        print(model)
    return 0


def build_parser():
    """The argument parser (subcommands register here)."""
    p = argparse.ArgumentParser(prog="lineargraph",
                                description="Linear graphs to state equations and simulators.")
    sub = p.add_subparsers(dest="command", required=True)
    e = sub.add_parser("equations", help="derive and print the state equations")
    e.add_argument("model", help="model .py file or saved .json system")
    e.add_argument("--format", choices=("text", "latex", "json"), default="text")
    e.add_argument("--parameter-set", default=None, help="named parameter set of a model file")
    e.set_defaults(func=_equations)
    for register in _extensions():
        register(sub)
    return p


def _extensions():
    """Subcommand registrars of other modules (simulate, draw, check ...)."""
    from .sim import driver
    from .teaching import drawing
    from .units import report

    return [driver.register_cli, drawing.register_cli, report.register_cli]


def main(argv=None):
    """Entry point of the ``lineargraph`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except LineargraphError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
