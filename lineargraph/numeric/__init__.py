"""Numbers from the model: the numeric LTI type, the fast state-space path,
the batched LTI metrics and code generation.

:class:`LTI` (:mod:`.lti`) is the one numeric ``(A, B, C, D)`` model;
:func:`numeric_state_space` builds it straight from the normal tree
(:mod:`.fastpath`) and :meth:`LTI.from_model` from a linear StateModel;
:mod:`.metrics` computes eigenvalues, gains and responses of stacks of
them; :mod:`.codegen` lambdifies a symbolic model into ``(t, x, u, p)``
functions.
"""

from . import codegen, metrics
from .fastpath import DENSE_LIMIT, numeric_state_space
from .fastpath import __getattr__  # noqa: F401  (the deprecated NumericStateSpace alias)
from .lti import LTI

__all__ = ["LTI", "numeric_state_space", "DENSE_LIMIT", "codegen", "metrics"]

