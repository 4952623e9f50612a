"""Views for teaching: tables, the step-by-step derivation, drawings of the
linear graph and normal tree, the bond-graph view, and exercises with
automatic feedback (:mod:`lineargraph.teaching.exercises`).  They read systems
and models and never change them.
"""

from . import bondgraph, drawing, exercises, tables, trace
from .bondgraph import analogy_table, bond_graph, causality, draw_bond_graph
from .drawing import draw
from .tables import counts_table, element_table, variables_table
from .trace import check_equation, derivation, derivations

__all__ = ["bondgraph", "drawing", "exercises", "tables", "trace", "analogy_table", "bond_graph",
           "causality", "draw_bond_graph", "draw", "counts_table", "element_table", "variables_table",
           "check_equation", "derivation", "derivations"]
