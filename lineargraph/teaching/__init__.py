"""Views for teaching: tables, the step-by-step derivation, drawings of the
linear graph and normal tree, the bond-graph view, exercises with
automatic feedback (:mod:`lineargraph.teaching.exercises`) and live
parameters (:mod:`lineargraph.teaching.live`, loaded on first use: it
simulates).  They read systems and models and never change them.
"""

import importlib

from . import bondgraph, drawing, exercises, tables, trace
from .bondgraph import analogy_table, bond_graph, causality, draw_bond_graph
from .drawing import draw
from .tables import counts_table, element_table, variables_table
from .trace import check_equation, derivation, derivations

__all__ = ["bondgraph", "drawing", "exercises", "live", "tables", "trace", "analogy_table",
           "bond_graph", "causality", "draw_bond_graph", "draw", "counts_table", "element_table",
           "variables_table", "check_equation", "derivation", "derivations"]


def __getattr__(name):
    # lineargraph.teaching.live simulates (scipy): loaded when first asked for
    if name == "live":
        return importlib.import_module(".live", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
