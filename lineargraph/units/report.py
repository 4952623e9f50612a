"""Units and dimensions of a model, reported (the ``lineargraph check`` command).

:func:`check` runs every unit and dimension check of
:func:`lineargraph.units.check_dimensions` on a system (declared units,
parameter expressions against their kinds and their ports' domains,
nonlinear laws, source and output expressions, every derived state
equation) and returns a :class:`CheckReport` of errors and warnings, each
naming the element.  The command (defined in :mod:`lineargraph.cli`)::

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
from ..exceptions import LineargraphError
from .dimensions import Finding, check_dimensions, declare, unit_table
from ..core.arguments import expect_system

__all__ = ["CheckReport", "check"]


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
    expect_system(system, check)
    check_kwargs(check, kwargs)
    if units:
        declare(system, units)
    model = None
    findings = []
    try:
        model = system.state_model()
    except LineargraphError as exc:
        findings.append(Finding("error", None, f"the state model cannot be derived: {exc}"))
    if model is not None:
        findings = check_dimensions(system, model=model, outputs=outputs)
    else:
        table, origin, more = unit_table(system)
        findings = more + findings
    return CheckReport(system.name, tuple(findings), len(system.elements),
                       0 if model is None else model.order)

