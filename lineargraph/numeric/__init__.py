"""Numbers from the model: the fast state-space path and code generation.

:func:`numeric_state_space` builds ``A, B, C, D`` straight from the normal
tree (:mod:`.fastpath`); :mod:`.codegen` lambdifies a symbolic model into
``(t, x, u, p)`` functions.
"""

from . import codegen
from .fastpath import DENSE_LIMIT, NumericStateSpace, numeric_state_space

__all__ = ["NumericStateSpace", "numeric_state_space", "DENSE_LIMIT", "codegen"]
