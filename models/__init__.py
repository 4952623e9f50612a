"""The model files that ship with lineargraph.

In a checkout this is the folder ``models/``; installed, it is the package
``lineargraph.models``.  Each file is a model file (code: loading it runs
it), reached by its name without ``.py``: ``lineargraph equations
eversion_robot``, ``lineargraph.load_model("eversion_robot")``;
``lineargraph models`` lists them.
"""
