"""``lineargraph check``: units and dimensions of a model, reported.

:func:`check` runs every unit and dimension check of
:func:`lineargraph.units.check_dimensions` on a system (declared units,
parameter expressions against their kinds and their ports' domains,
nonlinear laws, source and output expressions, every derived state
equation) and returns a :class:`CheckReport` of errors and warnings, each
naming the element.  The command::

    lineargraph check MODEL [--parameter-set NAME] [--unit NAME=UNIT ...] [--output EXPR ...]

loads MODEL (a model's Python file, which is run, or a saved JSON system,
which is only read), prints one line per finding and exits with status 1
when there is an error, 0 otherwise.  An error raised while the model is
built (a value whose unit does not fit, ``"1.41e-4 m^2"`` for a gyrator
modulus that must be ``1/m^2``) is reported the same way.  ``--unit``
declares the unit a parameter's number is written in (see
:func:`lineargraph.units.declare`), e.g. ``--unit J1=g*m^2`` states the
thesis' comment ``J1=0.0058; %g*m2`` and so reports that the number is
used as kg*m^2.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 10.0)
>>> s.capacitor("C", "b", value="2 uF")
>>> print(check(s))
check 'RC': no unit or dimension problems (3 elements, 1 state equation checked)
"""

from dataclasses import dataclass

from .._api import check_kwargs
from ..exceptions import ElementError, LineargraphError, UnitError

__all__ = ["CheckReport", "check", "register_cli"]


@dataclass(frozen=True)
class CheckReport:
    """The findings of :func:`check`.

    Attributes
    ----------
    name : str
        The system's name.
    findings : tuple of lineargraph.units.Finding
    n_elements, n_equations : int
        How much was checked.
    """

    name: str
    findings: tuple
    n_elements: int = 0
    n_equations: int = 0

    @property
    def errors(self):
        """The findings of level ``"error"``."""
        return tuple(f for f in self.findings if f.level == "error")

    @property
    def warnings(self):
        """The findings of level ``"warning"``."""
        return tuple(f for f in self.findings if f.level == "warning")

    @property
    def ok(self):
        """True when there is no error (warnings allowed)."""
        return not self.errors

    def elements(self, level="error"):
        """Names of the elements with a finding of ``level``."""
        return sorted({f.element for f in self.findings if f.level == level and f.element})

    def __str__(self):
        lines = [str(f) for f in self.errors + self.warnings]
        if not self.findings:
            eq = "equation" if self.n_equations == 1 else "equations"
            lines.append(f"check {self.name!r}: no unit or dimension problems "
                         f"({self.n_elements} elements, {self.n_equations} state {eq} checked)")
        else:
            ne, nw = len(self.errors), len(self.warnings)
            lines.append(f"check {self.name!r}: {ne} error{'s' * (ne != 1)}, "
                         f"{nw} warning{'s' * (nw != 1)}")
        return "\n".join(lines)


def check(system, *, outputs=None, units=None, **kwargs):
    """Check the units and dimensions of ``system``.

    Parameters
    ----------
    system : lineargraph.System
    outputs : sequence of str, optional
        Output expressions (of branch variables) to check too.
    units : dict, optional
        Units to declare before checking (name to unit string; see
        :func:`lineargraph.units.declare`); stored on the system.

    Returns
    -------
    CheckReport

    Examples
    --------
    The thesis' inertia, entered in g*m^2 as if it were kg*m^2:

    >>> import lineargraph as lg
    >>> s = lg.System("drive"); s.torque_source("Ts", "w"); s.inertia("J1", "w", value=0.0058)
    >>> s.rot_damper("B1", "w", value=0.05)
    >>> r = check(s, units={"J1": "g*m^2"})
    >>> r.ok, r.elements()
    (False, ['J1'])
    """
    check_kwargs(check, kwargs, stage=ElementError)
    from . import dimensions as _units

    if units:
        _units.declare(system, units)
    model = None
    findings = []
    try:
        model = system.state_model()
    except LineargraphError as exc:
        findings.append(_units.Finding("error", None, f"the state model cannot be derived: {exc}"))
    if model is not None:
        findings = _units.check_dimensions(system, model=model, outputs=outputs)
    else:
        table, origin, more = _units.unit_table(system)
        findings = more + findings
    return CheckReport(system.name, tuple(findings), len(system.elements),
                       0 if model is None else model.order)


def _parse_unit_args(items):
    out = {}
    for it in items or []:
        name, sep, unit = it.partition("=")
        if not sep or not name.strip() or not unit.strip():
            raise UnitError(f"--unit {it!r}: expected NAME=UNIT, e.g. J1=g*m^2")
        out[name.strip()] = unit.strip()
    return out


def _run(args):
    import sys

    from ..core.io import load_model
    from .dimensions import Finding

    try:
        system = load_model(args.model, args.parameter_set)
    except LineargraphError as exc:
        report = CheckReport(str(args.model), (Finding("error", None, str(exc)),))
        print(report)
        return 1
    try:
        report = check(system, outputs=args.output or None, units=_parse_unit_args(args.unit))
    except LineargraphError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(report)
    return 0 if report.ok else 1


def register_cli(subparsers):
    """Add the ``check`` subcommand to the ``lineargraph`` parser.

    >>> import argparse
    >>> p = argparse.ArgumentParser(); sub = p.add_subparsers(dest="command")
    >>> register_cli(sub)
    >>> p.parse_args(["check", "m.py", "--unit", "J1=g*m^2"]).unit
    ['J1=g*m^2']
    """
    c = subparsers.add_parser(
        "check", help="check units and dimensions of a model (exit 1 on an error)")
    c.add_argument("model", help="model .py file (run) or saved .json system (read)")
    c.add_argument("--parameter-set", default=None, help="named parameter set of a model file")
    c.add_argument("--unit", action="append", default=[], metavar="NAME=UNIT",
                   help="declare the unit a parameter's number is written in (repeatable)")
    c.add_argument("--output", action="append", default=[], metavar="EXPR",
                   help="an output expression to check as well (repeatable)")
    c.set_defaults(func=_run)
