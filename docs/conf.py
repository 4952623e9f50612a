"""Sphinx configuration of the lineargraph documentation.

Build it with ``python -m sphinx -W -b html docs docs/_build/html`` (the
test suite builds it the same way, warnings as errors, in
``tests/test_docs.py``).  At the start of a build this file writes
``docs/_generated/``: the API reference pages (one per module, from each
module's ``__all__``, so every public name is documented), the CLI
reference (from the parser itself), the drawings of the method and
conventions pages (made by the package) and copies of the notebooks of
``examples/`` (executed by myst-nb during the build).
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
os.environ.setdefault("MPLBACKEND", "Agg")

import _build_pages

import lineargraph

project = "lineargraph"
author = "The lineargraph developers"
copyright = "2026, The lineargraph developers"
release = version = lineargraph.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",
]

source_suffix = {".md": "myst-nb", ".ipynb": "myst-nb", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "README.md", "Thumbs.db", ".DS_Store"]
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]  # notebooks start at a level-1 heading after a cell

# the notebooks run at build time: a failing cell fails the build (-W)
nb_execution_mode = os.environ.get("LINEARGRAPH_DOCS_EXECUTE", "force")  # "off": a quick draft
nb_execution_timeout = 180
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

autodoc_member_order = "bysource"
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "pydata_sphinx_theme"
html_title = f"lineargraph {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path = []


def _kernel():
    """The kernel the notebooks run in (:func:`_build_pages.kernel`), first
    on JUPYTER_PATH, with the repository on PYTHONPATH."""
    os.environ["JUPYTER_PATH"] = os.pathsep.join(filter(None, [_build_pages.kernel(ROOT),
                                                               os.environ.get("JUPYTER_PATH")]))
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [ROOT,
                                                             os.environ.get("PYTHONPATH")]))


_kernel()
_build_pages.write_all(os.path.join(HERE, "_generated"), ROOT)
