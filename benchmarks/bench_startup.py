"""Cold start of fresh processes: ``lineargraph --help``, ``import lineargraph``
and the first use of a core name, against ``python -c "import numpy"`` (issue 14).

Run: ``python benchmarks/bench_startup.py [REPEATS]`` (default 15).  Each
command runs in a new process, the commands interleaved round by round (the
machine is shared and noisy: the ratios are taken per round, in the same
run, and their median reported).  Prints the median wall time of each
command and its median ratio to the numpy baseline.
"""

import statistics
import subprocess
import sys
import time

PY = sys.executable

COMMANDS = {
    "python -c 'import numpy' (baseline)": [PY, "-c", "import numpy"],
    "python -c 'pass' (interpreter alone)": [PY, "-c", "pass"],
    "lineargraph --help": [PY, "-m", "lineargraph.cli", "--help"],
    "lineargraph --version": [PY, "-m", "lineargraph.cli", "--version"],
    "python -c 'import lineargraph'": [PY, "-c", "import lineargraph"],
    "python -c 'import lineargraph as lg; lg.System'": [PY, "-c",
                                                         "import lineargraph as lg; lg.System"],
    "lineargraph models": [PY, "-m", "lineargraph.cli", "models"],
}


def _once(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main(repeats=15):
    """Time every command ``repeats`` times; print medians and median ratios."""
    names = list(COMMANDS)
    base = names[0]
    times = {n: [] for n in names}
    ratios = {n: [] for n in names}
    for cmd in COMMANDS.values():  # warm the file cache once
        _once(cmd)
    for _ in range(repeats):
        row = {n: _once(COMMANDS[n]) for n in names}
        for n in names:
            times[n].append(row[n])
            ratios[n].append(row[n] / row[base])
    print(f"{'command':52} {'median s':>9} {'ratio to numpy':>15}")
    for n in names:
        print(f"{n:52} {statistics.median(times[n]):9.3f} {statistics.median(ratios[n]):15.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)
