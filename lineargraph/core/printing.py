"""Plain-text and LaTeX display of equations and state models.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> print(model_text(s.state_model()))
State model of 'RC': order 1, states V_C, inputs Vs
  dV_C/dt = -V_C/(C*R) + Vs/(C*R)
>>> model_latex(s.state_model())
'\\\\begin{aligned}\\\\frac{d V_{C}}{dt} &= - \\\\frac{V_{C}}{C R} + \\\\frac{Vs}{C R}\\\\end{aligned}'
"""

import sympy as sp

from .formulation import EquationSet
from .parsing import parse_expr

__all__ = ["latex", "model_text", "model_latex", "equations_text", "equations_latex"]


def _names(exprs):
    """LaTeX names for derivative symbols ``dx/dt`` found in ``exprs``."""
    out = {}
    for e in exprs:
        for s in e.free_symbols:
            n = s.name
            if n.startswith("d") and n.endswith("/dt"):
                out[s] = r"\frac{d " + sp.latex(sp.Symbol(n[1:-3])) + "}{dt}"
    return out


def latex(obj):
    """LaTeX of a sympy object, a state model or an equation set.

    A state model is recognised by its ``equations`` and ``output_equations``
    (duck-typed: :mod:`lineargraph.core.model` imports this module for its
    ``str`` and ``_repr_latex_``, so this module does not import it).

    >>> latex(sp.Symbol("Omega_J1"))
    '\\\\Omega_{J1}'
    """
    if isinstance(obj, EquationSet):
        return equations_latex(obj)
    if hasattr(obj, "equations") and hasattr(obj, "output_equations"):
        return model_latex(obj)
    if isinstance(obj, str):
        obj = parse_expr(obj, "latex()")
    return sp.latex(obj, symbol_names=_names([sp.sympify(obj, strict=True)]))


def model_text(model):
    """Plain text of the state (and output) equations."""
    lines = [f"State model of {model.name!r}: order {model.order}, states "
             + ", ".join(map(str, model.states)) + ", inputs "
             + (", ".join(map(str, model.inputs)) or "none")]
    for eq in model.equations:
        lines.append(f"  {eq.lhs} = {sp.sstr(eq.rhs)}")
    for eq in model.output_equations:
        lines.append(f"  {eq.lhs} = {sp.sstr(eq.rhs)}")
    return "\n".join(lines)


def model_latex(model):
    """LaTeX (an ``aligned`` block) of the state and output equations."""
    eqs = model.equations + model.output_equations
    names = _names([e.lhs for e in eqs])
    rows = [sp.latex(e.lhs, symbol_names=names) + " &= " + sp.latex(e.rhs) for e in eqs]
    return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"


def equations_text(eqset):
    """Plain text of an :class:`~lineargraph.core.formulation.EquationSet`, grouped."""
    c = eqset.variables.counts
    out = []
    for title, group, n in (("Elemental", eqset.elemental, c.n_elemental),
                            ("Continuity", eqset.continuity, c.n_continuity),
                            ("Compatibility", eqset.compatibility, c.n_compatibility)):
        out.append(f"{title} equations ({n}):")
        for e in group:
            out.append(f"  {e}    [{e.source}]")
    return "\n".join(out)


def equations_latex(eqset):
    """LaTeX of an equation set, one ``aligned`` block per group."""
    blocks = []
    for group in (eqset.elemental, eqset.continuity, eqset.compatibility):
        names = _names([e.eq for e in group])
        rows = [sp.latex(e.eq.lhs, symbol_names=names) + " &= "
                + sp.latex(e.eq.rhs, symbol_names=names) for e in group]
        blocks.append(r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}")
    return "\n".join(blocks)
