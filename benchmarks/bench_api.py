"""Cost of :func:`lineargraph._api.checked_arguments` on a good call.

Run: ``python benchmarks/bench_api.py [CALLS]`` (default 200 000 calls per
repeat).  Times cheap public functions called in a loop, decorated (as the
package ships them) and undecorated (their ``__wrapped__``), in the same
run: median of 7 ``timeit`` repeats each, interleaved.  Prints the time per
call of both and the ratio decorated/undecorated; the difference is the one
extra Python frame of the wrapper (the signature is bound only when a
``TypeError`` escapes).
"""

import statistics
import sys
import timeit

import numpy as np

import lineargraph as lg
from lineargraph.numeric.metrics import natural_frequencies


def _rc():
    s = lg.System("RC")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b", value=0.5)
    return s


def cases():
    """Name -> (decorated call, undecorated call), each with no argument."""
    lam = np.array([-1.0 + 2.0j, -1.0 - 2.0j, -3.0])
    raw_wn = natural_frequencies.__wrapped__
    s = _rc()
    branch = lg.System.branch
    raw_branch = branch.__wrapped__
    return {
        "numeric.metrics.natural_frequencies(3 eigenvalues)":
            (lambda: natural_frequencies(lam), lambda: raw_wn(lam)),
        "System.branch('R')": (lambda: branch(s, "R"), lambda: raw_branch(s, "R")),
    }


def measure(calls, repeats=7):
    out = {}
    for name, (checked, raw) in cases().items():
        assert repr(checked()) == repr(raw()), name  # the same result
        tc, tr = [], []
        for _ in range(repeats):  # interleaved, so load changes hit both alike
            tc.append(timeit.timeit(checked, number=calls) / calls)
            tr.append(timeit.timeit(raw, number=calls) / calls)
        out[name] = statistics.median(tc), statistics.median(tr)
    return out


def main(argv):
    calls = int(argv[0]) if argv else 200_000
    print(f"{'call':<52} {'decorated':>11} {'undecorated':>12} {'ratio':>7}")
    for name, (tc, tr) in measure(calls).items():
        print(f"{name:<52} {tc * 1e6:>8.3f} us {tr * 1e6:>9.3f} us {tc / tr:>7.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
