"""Load and copy benchmark: ``System.from_json`` and ``System.copy`` must
take time linear in the number of elements.

Run: ``python benchmarks/bench_io.py [N1 N2]`` (default 2000 and 20000
sections of :func:`lineargraph.core.generators.rlc_ladder`, i.e. about
6000 and 60000 elements).  Prints the seconds of each step for both sizes
and the ratio big/small: linear time gives a ratio near N2/N1 (10), a
quadratic one near (N2/N1)^2 (100).
"""

import sys
import time

from lineargraph.core.generators import rlc_ladder
from lineargraph.core.system import System


def measure(n):
    out = {}
    t0 = time.perf_counter()
    s = rlc_ladder(n)
    out["build"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    text = s.to_json()
    out["to_json"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    s2 = System.from_json(text)
    out["from_json"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    s3 = s.copy()
    out["copy"] = time.perf_counter() - t0
    assert s2.values == s.values == s3.values and len(s2.elements) == len(s.elements)
    return out


def main(argv):
    small, big = (int(a) for a in argv) if argv else (2000, 20000)
    a, b = measure(small), measure(big)
    print(f"{'step':<10} {small:>8} sections {big:>8} sections   ratio (linear: {big / small:g})")
    for step in a:
        print(f"{step:<10} {a[step]:>15.3f} s {b[step]:>15.3f} s   {b[step] / a[step]:8.1f}")


if __name__ == "__main__":
    main(sys.argv[1:])
