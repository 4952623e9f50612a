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

from .._api import checked_arguments
from .domains import DOMAINS
from .formulation import EquationSet
from .parsing import IDENTIFIER, parse_expr

__all__ = ["latex", "symbol_latex", "kind_phrase", "model_text", "dependent_storage_text",
           "source_note", "TAG_LEGEND", "model_latex", "equations_text", "equations_latex"]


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


#: Readable names of the element kinds whose key is an abbreviation.
_READABLE_KIND = {"rot_damper": "rotational damper"}


@checked_arguments
def kind_phrase(kind):
    """An element kind in words with its article (``"an inductor"``).

    Parameters
    ----------
    kind : str
        A key of :data:`lineargraph.core.elements.KINDS`.

    Returns
    -------
    str

    Examples
    --------
    >>> [kind_phrase(k) for k in ("inductor", "inertia", "rot_damper", "fluid_capacitance")]
    ['an inductor', 'an inertia', 'a rotational damper', 'a fluid capacitance']
    """
    words = _READABLE_KIND.get(kind, str(kind).replace("_", " "))
    return ("an " if words[:1] in tuple("aeiou") else "a ") + words


def _variable_word(sym):
    """``"current"``, ``"angular velocity"`` ...: the physical name of a branch variable."""
    letter = sym.name.split("_", 1)[0]
    for d in DOMAINS.values():
        if letter == d.across_letter:
            return d.across
        if letter == d.through_letter:
            return d.through
    return "variable"


def dependent_storage_text(model):
    """Why each dependent energy-storage element of ``model`` has no state.

    A dependent storage element stores energy but its variable is fixed by
    the sources and the other storage elements (an across-storage element
    in a loop of across sources and other A-types, a through-storage one in
    a cut-set of through sources and other T-types); the text names each,
    the physical variable that is not a state and what sets it (the sources
    and states ``model.observed`` expresses it in), elements set alike
    together.

    Parameters
    ----------
    model : StateModel
        A derived state model.

    Returns
    -------
    str
        ``""`` when the model has no dependent storage.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("IL"); s.current_source("Is", "a"); s.inductor("L", "a", "b")
    >>> s.resistor("R", "b")
    >>> dependent_storage_text(s.state_model())
    'L is dependent storage: its current is set by the source Is'
    >>> s = lg.load_model("dc_motor_rack_pinion")
    >>> dependent_storage_text(s.state_model())
    'J1 and J2 are dependent storage: their angular velocities are set by the state U_m'
    """
    tree, v = getattr(model, "tree", None), getattr(model, "variables", None)
    if tree is None or v is None or not tree.dependent:
        return ""
    inputs, states = set(model.inputs), set(model.states)
    groups = {}   # (variable word, what sets it) -> elements
    for b in tree.dependent:
        var = v.through[b] if tree.etypes[b].name == "T" else v.across[b]
        expr = model.observed.get(var)
        free = expr.free_symbols if expr is not None else set()
        ins = sorted(str(u) for u in free & inputs)
        sts = sorted(str(x) for x in free & states)
        why = []
        if ins:
            why.append(("the source " if len(ins) == 1 else "the sources ") + ", ".join(ins))
        if sts:
            why.append(("the state " if len(sts) == 1 else "the states ") + ", ".join(sts))
        if expr is None:
            cause = "follows from the other storage elements"
        else:
            cause = ("is set by " + " and ".join(why)) if why else "is fixed"
        groups.setdefault((_variable_word(var), cause), []).append(b)
    parts = []
    for (word, cause), names in groups.items():
        if len(names) == 1:
            parts.append(f"{names[0]} is dependent storage: its {word} {cause}")
        else:
            plural = word[:-1] + "ies" if word.endswith("y") else word + "s"
            cause = cause.replace("is set", "are set").replace("follows", "follow")
            who = ", ".join(names[:-1]) + " and " + names[-1]
            parts.append(f"{who} are dependent storage: their {plural} {cause}")
    return "; ".join(parts)


def model_text(model):
    """Plain text of the state (and output) equations.

    The first line gives the order, the states (``no states`` for order 0)
    and the inputs; every dependent energy-storage element is named with
    what sets its variable (:func:`dependent_storage_text`), in that line
    for order 0, on the next line otherwise.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("IL"); s.current_source("Is", "a"); s.inductor("L", "a", "b")
    >>> s.resistor("R", "b")
    >>> print(model_text(s.state_model()))
    State model of 'IL': order 0: no states (L is dependent storage: its current is set by the source Is), inputs Is
    """
    dep = dependent_storage_text(model)
    if model.order:
        head = f"order {model.order}, states " + ", ".join(map(str, model.states))
    else:
        head = "order 0: no states" + (f" ({dep})" if dep else "")
    lines = [f"State model of {model.name!r}: {head}, inputs "
             + (", ".join(map(str, model.inputs)) or "none")]
    if model.order and dep:
        lines.append(f"  ({dep})")
    for eq in model.equations:
        lines.append(f"  {eq.lhs} = {sp.sstr(eq.rhs)}")
    for eq in model.output_equations:
        lines.append(f"  {eq.lhs} = {sp.sstr(eq.rhs)}")
    return "\n".join(lines)


#: The words of each group's tag in LaTeX: the tag says what it names.
_TAG_WORDS = {"elemental": "law of ", "continuity": "cut-set of ", "compatibility": "loop of "}


def _rows(eqs, names, sources=False, inputs=None):
    """``lhs &= rhs`` rows of sympy equations; with ``sources``, a tag
    after each, ``&& \text{law of R}`` (``cut-set of C``, ``loop of R``),
    followed by ``V_{Vs} = Vs`` for each source variable (a key of
    ``inputs``) the equation uses."""
    rows = []
    inputs = inputs or {}
    for e in eqs:
        eq, src = (e.eq, e.source) if hasattr(e, "eq") else (e, None)
        row = _tex(eq.lhs, names) + " &= " + _tex(eq.rhs, names)
        if sources and src is not None:
            row += r" && \text{" + _TAG_WORDS.get(getattr(e, "kind", ""), "") \
                + _text_escape(src) + "}"
            used = sorted((z for z in eq.free_symbols if z in inputs), key=str)
            if used:
                row += r"\quad " + r",\ ".join(
                    _tex(z, names) + " = " + _tex(inputs[z], names) for z in used)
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
        compatibility equations (each tagged with what it comes from:
        ``law of R``, ``cut-set of C``, ``loop of R``, and with
        ``V_{Vs} = Vs`` for each source variable it uses, the input the
        state equations name) and then the state and output equations,
        each group under its title.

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
        names = _names([e.eq for _, g in groups for e in g] + [e for e in eqs]
                       + [e.eq for e in equations.sources])
        inputs = {e.eq.lhs: e.eq.rhs for e in equations.sources}
        rows = []
        for title, group in groups + [("State equations", eqs)]:
            rows.append(r"&\text{" + title + "}")
            rows += _rows(group, names, sources=True, inputs=inputs)
    else:
        rows = _rows(eqs, _names(eqs))
    return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"


#: The legend of the ``[name]`` tag printed after each equation.
TAG_LEGEND = ("[name] after an equation: for an elemental equation, the element (or two-port "
              "port) whose law it is; for a continuity equation, the tree branch whose cut-set "
              "gives it; for a compatibility equation, the link whose loop gives it")


def source_note(eqset):
    """``"V_Vs = Vs, i_Is = Is"``: each source's variable as its input, the
    equations the continuity and compatibility equations are read with.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
    >>> source_note(s.equations())
    'V_Vs = Vs'
    """
    return ", ".join(str(e) for e in eqset.sources)


def equations_text(eqset):
    """Plain text of an :class:`~lineargraph.core.formulation.EquationSet`, grouped.

    A first line explains the ``[name]`` tag after each equation
    (:data:`TAG_LEGEND`); the last group gives each source's variable as
    its input (``V_Vs = Vs``), the names the state equations use.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> print(equations_text(s.equations()))  # doctest: +NORMALIZE_WHITESPACE
    [name] after an equation: for an elemental equation, the element (or two-port port) whose law it is; for a continuity equation, the tree branch whose cut-set gives it; for a compatibility equation, the link whose loop gives it
    Elemental equations (2):
      V_R = R*i_R    [R]
      dV_C/dt = i_C/C    [C]
    Continuity equations (1):
      i_C = i_R    [C]
    Compatibility equations (1):
      V_R = -V_C + V_Vs    [R]
    Sources (each source's variable is its input, as in the state equations):
      V_Vs = Vs    [Vs]
    """
    c = eqset.variables.counts
    out = [TAG_LEGEND]
    # a nonlinear storage element has two elemental equations (its state's and its law)
    for title, group, n in (("Elemental", eqset.elemental, len(eqset.elemental)),
                            ("Continuity", eqset.continuity, c.n_continuity),
                            ("Compatibility", eqset.compatibility, c.n_compatibility)):
        out.append(f"{title} equations ({n}):")
        for e in group:
            out.append(f"  {e}    [{e.source}]")
    if eqset.sources:
        out.append("Sources (each source's variable is its input, as in the state equations):")
        for e in eqset.sources:
            out.append(f"  {e}    [{e.source}]")
    return "\n".join(out)


def equations_latex(eqset):
    r"""LaTeX of an equation set, one ``aligned`` block per group (every
    symbol written by :func:`symbol_latex`), the last the sources'
    (``V_{Vs} = Vs``: each source's variable is its input).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a")
    >>> print(equations_latex(s.equations()))
    \begin{aligned}V_{R} &= R i_{R}\end{aligned}
    \begin{aligned}\end{aligned}
    \begin{aligned}V_{R} &= V_{\mathit{Vs}}\end{aligned}
    \begin{aligned}V_{\mathit{Vs}} &= \mathit{Vs}\end{aligned}
    """
    blocks = []
    groups = (eqset.elemental, eqset.continuity, eqset.compatibility)
    for group in groups + ((eqset.sources,) if eqset.sources else ()):
        rows = _rows(group, _names([e.eq for e in group]))
        blocks.append(r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}")
    return "\n".join(blocks)
