"""One lineargraph derivation in a fresh process (used by the bench scripts).

Usage: python _lg_worker.py {rlc,msd} {symbolic,numeric} N [--eig] [--cold] -> one
JSON line with build and derivation seconds, peak RSS of the process (MB) and,
with ``--eig``, the eigenvalues of A (agreement check against the peers).
symbolic = System.state_model() plus its A and B matrices (sympy, symbols
kept); numeric = lineargraph.numeric.fastpath.numeric_state_space (scipy.sparse).

Before the timer the worker warms sympy's own lazy imports (one ``Add`` of
three symbols: the first ``Add.flatten`` of a process imports
``sympy.tensor.tensor`` and with it ``sympy.combinatorics``, 20-60 ms that
every sympy program pays once), as ``_peer_worker.py`` does for the peers;
nothing of lineargraph's own is run before the timer.  ``--cold`` leaves
that out (the figure a user's first derivation in a process meets).
"""

import json
import os
import resource
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np  # noqa: E402

import lineargraph  # noqa: E402,F401
from lineargraph.core.generators import msd_chain, rlc_ladder  # noqa: E402
from lineargraph.numeric.fastpath import numeric_state_space  # noqa: E402


def warm_sympy():
    """sympy's lazy imports of a first ``Add`` (sympy's own; the same in
    ``_peer_worker.py``)."""
    import sympy

    sympy.Add(*sympy.symbols("a b c"))


def main():
    kind, mode, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    eig = "--eig" in sys.argv
    cold = "--cold" in sys.argv
    if not cold:
        warm_sympy()
    t0 = time.perf_counter()
    s = (rlc_ladder if kind == "rlc" else msd_chain)(n)
    t1 = time.perf_counter()
    if mode == "symbolic":
        m = s.state_model()
        A, B = m.A, m.B
        t2 = time.perf_counter()
        An = None
        if eig:
            import sympy as sp

            An = np.array(A.xreplace({sp.Symbol(k): v for k, v in s.values.items()}), dtype=float)
    else:
        ss = numeric_state_space(s)
        t2 = time.perf_counter()
        An = ss.dense().A if eig else None
    out = dict(kind=kind, mode=mode, n=n, cold=cold, build=t1 - t0, seconds=t2 - t1,
               maxrss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    if eig:
        out["eig"] = [[float(e.real), float(e.imag)] for e in np.linalg.eigvals(An)]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
