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
'\\\\begin{aligned}\\\\frac{d V_{C}}{dt} &= - \\\\frac{V_{C}}{C R} + \\\\frac{\\\\mathit{Vs}}{C R}\\\\end{aligned}'
"""

import re

import sympy as sp
from sympy.printing.latex import greek_letters_set, tex_greek_dictionary

from .formulation import EquationSet
from .parsing import IDENTIFIER, parse_expr

__all__ = ["latex", "symbol_latex", "model_text", "model_latex", "equations_text", "equations_latex"]


_GREEK = frozenset(greek_letters_set) | frozenset(tex_greek_dictionary)


def _token_latex(token):
    """One piece of a name: a Greek letter's command, one letter (or
    digits) as it is, a multi-letter word as one italic symbol."""
    out = []
    for run in re.findall(r"[A-Za-z]+|[0-9]+", token):
        if run in tex_greek_dictionary:
            out.append(tex_greek_dictionary[run])
        elif run in greek_letters_set:
            out.append("\\" + run)
        elif len(run) > 1 and not run.isdigit():
            out.append(r"\mathit{" + run + "}")
        else:
            out.append(run)
    return "".join(out)


def symbol_latex(name):
    r"""The LaTeX of a symbol's name, by one rule for every symbol.

    The name is cut at its underscores: the first piece is the symbol, the
    others its subscript, separated by commas; digits ending the first
    piece go to the subscript (``B3`` is :math:`B_{3}`).  A Greek letter's
    name is the letter, one letter is itself and a word of several letters
    is one italic symbol (``\mathit{Kt}``, never the product
    :math:`K t`), in the subscript too.  The derivative symbol ``dx/dt`` is
    :math:`\frac{d x}{dt}`.  Unlike sympy's own rule, no name is read as
    an accent (``xdot`` is the word, not :math:`\dot x`).

    Parameters
    ----------
    name : str
        A symbol's name.

    Returns
    -------
    str

    Examples
    --------
    >>> [symbol_latex(n) for n in ("Kt", "Omega_J2", "m_ac", "B3", "U_m_ge", "dV_C/dt")]
    ['\\mathit{Kt}', '\\Omega_{J2}', 'm_{\\mathit{ac}}', 'B_{3}', 'U_{m,\\mathit{ge}}', '\\frac{d V_{C}}{dt}']
    """
    if name.startswith("d") and name.endswith("/dt") and len(name) > 4:
        return r"\frac{d " + symbol_latex(name[1:-3]) + "}{dt}"
    pieces = [q for q in name.split("_") if q]
    if not pieces or not IDENTIFIER.match(name):
        return r"\mathit{" + name.replace("_", r"\_") + "}"
    head, subs = pieces[0], pieces[1:]
    m = re.match(r"^(.*?[A-Za-z])([0-9]+)$", head)
    if m:
        head, subs = m.group(1), [m.group(2)] + subs
    text = _token_latex(head)
    if subs:
        text += "_{" + ",".join(_token_latex(q) for q in subs) + "}"
    return text


def _names(exprs):
    """The LaTeX name (:func:`symbol_latex`) of every symbol in ``exprs``."""
    out = {}
    for e in exprs:
        for s in sp.sympify(e, strict=True).free_symbols:
            if isinstance(s, sp.Symbol):
                out[s] = symbol_latex(s.name)
    return out


def _tex(expr, names):
    return sp.latex(expr, symbol_names=names)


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
    obj = sp.sympify(obj, strict=True)
    return _tex(obj, _names([obj]))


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


def _rows(eqs, names, sources=False):
    """``lhs &= rhs`` rows of sympy equations (``&& \text{source}`` after each)."""
    rows = []
    for e in eqs:
        eq, src = (e.eq, e.source) if hasattr(e, "eq") else (e, None)
        row = _tex(eq.lhs, names) + " &= " + _tex(eq.rhs, names)
        if sources and src is not None:
            row += r" && \text{" + _text_escape(src) + "}"
        rows.append(row)
    return rows


def _text_escape(text):
    """``text`` for ``\\text{...}``: LaTeX's special characters escaped."""
    return re.sub(r"([_&%$#{}])", r"\\\1", str(text))


def model_latex(model, equations=None):
    r"""LaTeX (an ``aligned`` block) of the state and output equations.

    Every symbol is written by :func:`symbol_latex`.

    Parameters
    ----------
    model : StateModel
        The model.
    equations : EquationSet, optional
        Its equation set (``system.equations()``): when given, the block
        shows the whole derivation, the elemental, continuity and
        compatibility equations (each with the element, tree branch or
        link it comes from) and then the state and output equations, each
        group under its title.

    Returns
    -------
    str

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> tex = model_latex(s.state_model(), s.equations())
    >>> tex.count(r"\text{"), r"\text{State equations}" in tex
    (8, True)
    """
    eqs = model.equations + model.output_equations
    groups = []
    if equations is not None:
        groups = [("Elemental equations", equations.elemental),
                  ("Continuity equations", equations.continuity),
                  ("Compatibility equations", equations.compatibility)]
        names = _names([e.eq for _, g in groups for e in g] + [e for e in eqs])
        rows = []
        for title, group in groups + [("State equations", eqs)]:
            rows.append(r"&\text{" + title + "}")
            rows += _rows(group, names, sources=True)
    else:
        rows = _rows(eqs, _names(eqs))
    return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"


def equations_text(eqset):
    """Plain text of an :class:`~lineargraph.core.formulation.EquationSet`, grouped."""
    c = eqset.variables.counts
    out = []
    # a nonlinear storage element has two elemental equations (its state's and its law)
    for title, group, n in (("Elemental", eqset.elemental, len(eqset.elemental)),
                            ("Continuity", eqset.continuity, c.n_continuity),
                            ("Compatibility", eqset.compatibility, c.n_compatibility)):
        out.append(f"{title} equations ({n}):")
        for e in group:
            out.append(f"  {e}    [{e.source}]")
    return "\n".join(out)


def equations_latex(eqset):
    """LaTeX of an equation set, one ``aligned`` block per group (every
    symbol written by :func:`symbol_latex`)."""
    blocks = []
    for group in (eqset.elemental, eqset.continuity, eqset.compatibility):
        rows = _rows(group, _names([e.eq for e in group]))
        blocks.append(r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}")
    return "\n".join(blocks)
