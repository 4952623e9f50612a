"""The package against an earlier commit of itself, in one run.

Run: ``python benchmarks/bench_before_after.py [REV]`` (default ``89b4cc7``,
the last commit of the flat 0.1 layout).  ``git archive REV lineargraph``
is unpacked into a temporary folder; each case runs in a fresh process
against that copy and against this checkout, alternately, three times; the
table gives the medians and their ratio (after / before).  The timed part
excludes imports and building the system (lazy names are resolved first):
the numeric fast path (``numeric_state_space``), the symbolic derivation
(``state_model()`` with ``A``, ``B``) and loading a saved system
(``System.from_json``) of an RLC ladder of N sections.
"""

import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [("numeric", 2000), ("numeric", 10000), ("symbolic", 50), ("symbolic", 200),
         ("json", 1000)]

WORKER = r'''
import json, sys, time
mode, n = sys.argv[1], int(sys.argv[2])
try:
    from lineargraph.core.generators import rlc_ladder
except ImportError:  # the flat 0.1 layout
    from lineargraph.generators import rlc_ladder
import lineargraph as lg
import scipy.sparse, scipy.sparse.csgraph, numpy.linalg  # noqa: F401  (imports not timed)
nss = lg.numeric_state_space
s = rlc_ladder(n, values="unit" if mode != "symbolic" else None)
t0 = time.perf_counter()
if mode == "numeric":
    nss(s)
elif mode == "symbolic":
    m = s.state_model(); m.A; m.B
else:
    lg.System.from_json(s.to_json())
print(json.dumps({"s": time.perf_counter() - t0}))
'''


def run(root, mode, n):
    env = {**os.environ, "PYTHONPATH": root}
    p = subprocess.run([sys.executable, "-c", WORKER, mode, str(n)], capture_output=True,
                       text=True, env=env, cwd=tempfile.gettempdir(), check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])["s"]


def main(rev="89b4cc7"):
    with tempfile.TemporaryDirectory() as tmp:
        archive = os.path.join(tmp, "old.tar")
        subprocess.run(["git", "-C", ROOT, "archive", "-o", archive, rev, "lineargraph"],
                       check=True)
        with tarfile.open(archive) as tar:
            tar.extractall(tmp, filter="data")
        times = {}
        for mode, n in CASES:
            for _ in range(3):
                for label, root in (("before", tmp), ("after", ROOT)):
                    times.setdefault((mode, n, label), []).append(run(root, mode, n))
        print(f"| case | N | {rev} | this checkout | ratio |")
        print("| --- | ---: | ---: | ---: | ---: |")
        for mode, n in CASES:
            b = statistics.median(times[(mode, n, "before")])
            a = statistics.median(times[(mode, n, "after")])
            print(f"| {mode} | {n} | {b:.3f} s | {a:.3f} s | {a / b:.2f} |")


if __name__ == "__main__":
    main(*sys.argv[1:])
