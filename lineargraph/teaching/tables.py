"""Teaching tables: variables, counts and elements, as text, Markdown and LaTeX.

The thesis (chapters 3 and 4) tabulates, for each branch, its primary,
secondary and state variable; the counts ``B``, ``N``, ``S``, the number of
separate graphs and the numbers of elemental, continuity and compatibility
equations; and the elements with their parameter values.  Each function here
returns a :class:`Table`, which prints as plain text and renders as HTML or
Markdown in Jupyter.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
>>> s.capacitor("C", "b")
>>> t = variables_table(s)
>>> t.headers
('branch', 'element', 'type', 'tree/link', 'primary', 'secondary', 'state')
>>> t.rows[2]
('C', 'C', 'A', 'tree', 'V_C', 'i_C', 'V_C')
>>> counts_table(s).value("order")
1
"""

from dataclasses import dataclass

import sympy as sp

from ..core.classification import variables
from ..core.domains import DOMAINS
from ..core.elements import EnergyType
from .._api import expect, check_kwargs, require_extra
from ..core.quantities import parameter_unit
from ..core.model import StateModel
from ..core.system import System
from ..core.printing import latex
from ..exceptions import ArgumentError
from ..core.arguments import expect_system

__all__ = ["Table", "variables_table", "counts_table", "element_table", "ENERGY_TYPE_NAMES"]

#: Short names of the energy types used in tables and drawings.
ENERGY_TYPE_NAMES = {
    EnergyType.A: "A",
    EnergyType.T: "T",
    EnergyType.D: "D",
    EnergyType.ACROSS_SOURCE: "across source",
    EnergyType.THROUGH_SOURCE: "through source",
    EnergyType.TRANSFORMER: "transformer",
    EnergyType.GYRATOR: "gyrator",
}


def _latex_escape(text):
    out = str(text)
    for a, b in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("&", r"\&"), ("%", r"\%"),
                 ("#", r"\#"), ("$", r"\$")):
        out = out.replace(a, b)
    return out


def _md_escape(text):
    return str(text).replace("*", r"\*").replace("|", r"\|")


def _html_escape(text):
    return (str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;"))


@dataclass(frozen=True)
class Table:
    """A small table of strings with text, Markdown, LaTeX and HTML forms.

    Attributes
    ----------
    title : str
    headers : tuple of str
    rows : tuple of tuple
        Cells as strings (or numbers for counts).
    latex_cells : tuple of tuple or None
        Cells already in LaTeX math (symbols), used by :meth:`to_latex`.

    Examples
    --------
    >>> t = Table("demo", ("a", "b"), (("1", "x_1"),))
    >>> print(t.to_markdown())
    **demo**
    <BLANKLINE>
    | a | b |
    |---|---|
    | 1 | x_1 |
    """

    title: str
    headers: tuple
    rows: tuple
    latex_cells: tuple = None

    def column(self, name):
        """The cells of column ``name``."""
        if name not in self.headers:
            raise ArgumentError(f"table {self.title!r} has no column {name!r}; "
                                f"columns: {', '.join(self.headers)}")
        i = self.headers.index(name)
        return tuple(r[i] for r in self.rows)

    def to_text(self):
        """Aligned plain text."""
        cells = [tuple(map(str, self.headers))] + [tuple(map(str, r)) for r in self.rows]
        w = [max(len(c[i]) for c in cells) for i in range(len(self.headers))]
        line = lambda c: "  ".join(x.ljust(w[i]) for i, x in enumerate(c)).rstrip()
        out = [self.title, line(cells[0]), "  ".join("-" * x for x in w)]
        out += [line(c) for c in cells[1:]]
        return "\n".join(out)

    def to_markdown(self):
        """A GitHub-flavoured Markdown table with the title in bold; ``*``
        and ``|`` in a cell are escaped (a unit ``N*m*s/rad`` is not emphasis)."""
        out = [f"**{_md_escape(self.title)}**", "",
               "| " + " | ".join(map(_md_escape, self.headers)) + " |",
               "|" + "|".join("---" for _ in self.headers) + "|"]
        out += ["| " + " | ".join(_md_escape(c) for c in r) + " |" for r in self.rows]
        return "\n".join(out)

    def to_latex(self):
        """A LaTeX ``tabular`` (symbols in math mode) with a caption comment."""
        rows = self.latex_cells if self.latex_cells is not None else tuple(
            tuple(_latex_escape(c) for c in r) for r in self.rows)
        out = [f"% {self.title}", r"\begin{tabular}{" + "l" * len(self.headers) + "}",
               r"\hline",
               " & ".join(_latex_escape(h) for h in self.headers) + r" \\", r"\hline"]
        out += [" & ".join(str(c) for c in r) + r" \\" for r in rows]
        out += [r"\hline", r"\end{tabular}"]
        return "\n".join(out)

    def to_html(self):
        """An HTML table."""
        head = "".join(f"<th>{_html_escape(h)}</th>" for h in self.headers)
        body = "".join("<tr>" + "".join(f"<td>{_html_escape(c)}</td>" for c in r) + "</tr>"
                       for r in self.rows)
        return (f"<table><caption>{_html_escape(self.title)}</caption>"
                f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")

    def to_dataframe(self):
        """The table as a pandas DataFrame (needs pandas)."""
        pd = require_extra("pandas", "to_dataframe()")
        return pd.DataFrame(list(self.rows), columns=list(self.headers))

    def value(self, quantity):
        """For a two-column-keyed table (counts): the value of row ``quantity``."""
        for r in self.rows:
            if r[0] == quantity:
                return r[2] if len(r) > 2 else r[1]
        raise ArgumentError(f"table {self.title!r} has no row {quantity!r}; rows: "
                            + ", ".join(str(r[0]) for r in self.rows))

    def __str__(self):
        return self.to_text()

    def _repr_html_(self):
        return self.to_html()

    def _repr_markdown_(self):
        return self.to_markdown()


def _tree_and_vars(system, keep_in_tree, keep_in_links):
    if isinstance(system, StateModel):
        if keep_in_tree is not None or keep_in_links is not None:
            raise ArgumentError("keep_in_tree/keep_in_links apply to a System, "
                                "not to an already derived StateModel")
        return system.tree, system.variables
    tree = system.normal_tree(keep_in_tree, keep_in_links)
    return tree, variables(system, tree)


def variables_table(system, keep_in_tree=None, keep_in_links=None, **kwargs):
    """Primary, secondary and state variable of every branch (thesis tables 3.x, 4.x).

    Parameters
    ----------
    system : lineargraph.System or lineargraph.StateModel
    keep_in_tree, keep_in_links : sequence of str, optional
        Tree requests (System only; default: the system's own).

    Returns
    -------
    Table
        Columns branch, element, type, tree/link, primary, secondary, state;
        the state column holds the state symbol, ``dependent`` for dependent
        storage, or is empty, followed by the states that integrate the
        branch's across variable (:meth:`lineargraph.System.track`), marked
        ``(tracked)``.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.current_source("Is", "a"); s.inductor("L", "a")
    >>> s.resistor("R", "a")
    >>> variables_table(s).column("state")
    ('', 'i_L', '')
    """
    expect(system, (System, StateModel), variables_table)
    check_kwargs(variables_table, kwargs)
    tree, v = _tree_and_vars(system, keep_in_tree, keep_in_links)
    in_tree = set(tree.tree)
    order = {b: i for i, b in enumerate(list(tree.tree) + list(tree.links))}
    decl = _declaration_order(system, tree)
    rows, lrows = [], []
    state_of = dict(zip(v.state_branches, v.states))
    tracked_on = {}
    for x, b in v.tracked:
        tracked_on.setdefault(b, []).append(x)
    for b in sorted(order, key=decl.get):
        tb = b in in_tree
        prim = v.across[b] if tb else v.through[b]
        sec = v.through[b] if tb else v.across[b]
        st = state_of.get(b)
        stcell = str(st) if st is not None else ("dependent" if b in tree.dependent else "")
        extra = [f"{x} (tracked)" for x in tracked_on.get(b, ())]
        stcell = ", ".join(([stcell] if stcell else []) + extra)
        elem = _element_of(system, tree, b)
        et = ENERGY_TYPE_NAMES[tree.etypes[b]]
        rows.append((b, elem, et, "tree" if tb else "link", str(prim), str(sec), stcell))
        own = ("$" + latex(st) + "$") if st is not None else (
            "dependent" if b in tree.dependent else "")
        lst = ", ".join(([own] if own else [])
                        + [f"${latex(x)}$ (tracked)" for x in tracked_on.get(b, ())])
        lrows.append((_latex_escape(b), _latex_escape(elem), et, "tree" if tb else "link",
                      "$" + latex(prim) + "$", "$" + latex(sec) + "$", lst))
    name = getattr(system, "name", "system")
    return Table(f"Variables of {name!r}",
                 ("branch", "element", "type", "tree/link", "primary", "secondary", "state"),
                 tuple(rows), tuple(lrows))


def _declaration_order(system, tree):
    if isinstance(system, StateModel):
        return {b: i for i, b in enumerate(list(tree.etypes))}
    return {b: i for i, b in enumerate(system.branches)}


def _element_of(system, tree, b):
    if isinstance(system, StateModel):
        return b
    return system.graph.edges[(*tree.ends[b], b)]["element"]


_COUNT_ROWS = (
    ("branches", "B", "B", "number of branches"),
    ("nodes", "N", "N", "number of nodes"),
    ("sources", "S", "S", "S = S_A + S_T"),
    ("across sources", "S_A", "S_A", ""),
    ("through sources", "S_T", "S_T", ""),
    ("separate graphs", "N_d", "N_d",
     "connected parts of the linear graph (a two-port's two sides are separate graphs)"),
    ("physical domains", "domains", "domains", ""),
    ("tree branches", "N - N_d", "n_tree", ""),
    ("links", "B - N + N_d", "n_links", ""),
    ("order", "n", "order", "A-type tree branches + T-type links"),
    ("elemental equations", "B - S", "n_elemental", ""),
    ("continuity equations", "N - N_d - S_A", "n_continuity", ""),
    ("compatibility equations", "B - N + N_d - S_T", "n_compatibility", ""),
)


def counts_table(system, keep_in_tree=None, keep_in_links=None, **kwargs):
    """The counts of the system: ``B``, ``N``, ``S``, ``N_d``, order and equations.

    Uses :attr:`lineargraph.core.classification.Variables.counts`.

    Parameters
    ----------
    system : lineargraph.System or lineargraph.StateModel
    keep_in_tree, keep_in_links : sequence of str, optional

    Returns
    -------
    Table
        Columns quantity, symbol, value, note; :meth:`Table.value` looks a
        value up by quantity name (``"order"``, ``"elemental equations"`` ...).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> t = counts_table(s)
    >>> t.value("branches"), t.value("continuity equations"), t.value("compatibility equations")
    (3, 1, 1)
    """
    expect(system, (System, StateModel), counts_table)
    check_kwargs(counts_table, kwargs)
    tree, v = _tree_and_vars(system, keep_in_tree, keep_in_links)
    c = v.counts.as_dict()
    rows = tuple((q, sym, c[key], note) for q, sym, key, note in _COUNT_ROWS)
    if c["tracked"]:  # after the order: the states System.track adds, and the sum
        i = next(i for i, r in enumerate(rows) if r[0] == "order") + 1
        rows = rows[:i] + (
            ("tracked states", "n_x", c["tracked"], "integrals of across variables (System.track)"),
            ("states of the model", "n + n_x", c["order"] + c["tracked"], "")) + rows[i:]
    lrows = tuple((q, "$" + sym + "$" if sym != "domains" else "", str(val), _latex_escape(note))
                  for q, sym, val, note in rows)
    name = getattr(system, "name", "system")
    return Table(f"Counts of {name!r}", ("quantity", "symbol", "value", "note"), rows, lrows)


def element_table(system, groups=False, **kwargs):
    """Every element with its kind, energy type, nodes, parameter, value and SI unit.

    Parameters
    ----------
    system : lineargraph.System
    groups : bool
        Add a last column ``group``: the inclusion each element came from
        (:meth:`lineargraph.System.include`; empty for an element declared
        on the system itself).

    Returns
    -------
    Table
        Columns element, kind, type, domain, nodes, parameter, value, unit.
        Unknown values are shown as ``?``; a source's value is its default
        input signal.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a", value=12.0)
    >>> s.resistor("R", "a", "gnd_e", 0.0788)
    >>> element_table(s).rows[1]
    ('R', 'resistor', 'D', 'electrical', 'a -> gnd_e', 'R', '0.0788', 'ohm')
    >>> s.include(lg.components.dc_motor(), "m1", connect={"pos": "a"})
    >>> element_table(s, groups=True).rows[2][::8]
    ('m1_R', 'm1')
    """
    expect_system(system, element_table)
    check_kwargs(element_table, kwargs)
    rows = []
    vals = system.values
    for name, el in system.elements.items():
        ends = []
        doms = []
        for b in el.branches:
            u, v, d = system.branch(b)
            ends.append(f"{u} -> {v}")
            doms.append(d["domain"] or "?")
        nodes = "; ".join(ends)
        dom = " / ".join(dict.fromkeys(doms))
        et = ENERGY_TYPE_NAMES[el.etype]
        if el.etype.is_source:
            par = name
            if name in vals:
                val = _fmt(vals[name])
            elif isinstance(el.value, sp.Float):
                val = _fmt(float(el.value))
            elif el.value is not None:
                val = sp.sstr(el.value)
            else:
                val = "?"
            unit = _source_unit(system, el)
        else:
            states = system.state_names()  # a storage law or modulus may use states
            if el.state is not None:  # nonlinear storage: its law in its energy variable
                d = DOMAINS[system.branch(name)[2]["domain"]]
                own = d.across_name(name) if el.kind.name == "nonlinear_A" else \
                    d.through_name(name)
                par = f"{own} = {sp.sstr(el.law[1])}, state {el.state}"
                syms = sorted((s.name for s in el.law[1].free_symbols if s.name not in states),
                              key=str)
                val = ", ".join(f"{s}={_fmt(vals[s])}" if s in vals else f"{s}=?" for s in syms)
                unit = ""
            elif el.law is not None:
                par = f"{el.law[0]} = {sp.sstr(el.law[1])}"
                syms = sorted((s.name for s in el.law[1].free_symbols) , key=str)
                syms = [s for s in syms if s not in ("a", "f")]
                val = ", ".join(f"{s}={_fmt(vals[s])}" if s in vals else f"{s}=?" for s in syms)
                unit = ""
            else:
                key = None if el.area is None else el.area.name
                par = key if key else sp.sstr(el.param)
                syms = [key] if key else sorted((s.name for s in el.param.free_symbols
                                                 if s.name not in states), key=str)
                if len(syms) == 1 and not el.modulated:
                    val = _fmt(vals[syms[0]]) if syms[0] in vals else "?"
                else:
                    val = ", ".join(f"{s}={_fmt(vals[s])}" if s in vals else f"{s}=?"
                                    for s in syms)
                unit = parameter_unit(system, name) or ""
        rows.append((name, el.kind.name, et, dom, nodes, par, val, unit)
                    + ((system.group_of(name) or "",) if groups else ()))
    return Table(f"Elements of {system.name!r}",
                 ("element", "kind", "type", "domain", "nodes", "parameter", "value", "unit")
                 + (("group",) if groups else ()), tuple(rows))


def _source_unit(system, el):
    d = system.branch(el.branches[0])[2]["domain"]
    if d is None:
        return ""
    dom = DOMAINS[d]
    return dom.across_unit if el.etype is EnergyType.ACROSS_SOURCE else dom.through_unit


def _fmt(x):
    return f"{x:.6g}" if isinstance(x, float) else str(x)
