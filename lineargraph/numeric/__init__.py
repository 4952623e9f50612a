"""Numbers from the model: the numeric LTI type, the fast state-space path,
the batched LTI metrics and code generation.

:class:`LTI` (:mod:`.lti`) is the one numeric ``(A, B, C, D)`` model;
:func:`numeric_state_space` builds it straight from the normal tree
(:mod:`.fastpath`) and :meth:`LTI.from_model` from a linear StateModel;
:mod:`.metrics` computes eigenvalues, gains and responses of stacks of
them; :mod:`.codegen` lambdifies a symbolic model into ``(t, x, u, p)``
functions.  Every name is loaded on first use (the cache of generated
code, :mod:`.cache` and :mod:`.compiled`, is read without sympy).
"""

from .._api import lazy_attributes

_LAZY = {"LTI": (".lti", "LTI"), "numeric_state_space": (".fastpath", "numeric_state_space"),
         "DENSE_LIMIT": (".fastpath", "DENSE_LIMIT"), "codegen": (".codegen", None),
         "metrics": (".metrics", None),
         # the deprecated alias, with its warning on every use (fastpath.__getattr__)
         "NumericStateSpace": (".fastpath", "NumericStateSpace")}

__all__ = ["LTI", "numeric_state_space", "DENSE_LIMIT", "codegen", "metrics"]

__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals(), uncached=("NumericStateSpace",))
