"""How fast and how small the refusals of endless inputs and huge grids are (issue 31).

The contract: reading ``/dev/zero`` as a CSV exits 2 within 5 s and 200 MB; a 1e8-point grid
is refused within 1 s with its estimated time and memory.  Each command runs in a fresh
interpreter (``python -m hydromount``, as a user runs it), N times; printed: the median wall
time from start to exit, and the child's peak resident memory (``wait4``).  The baseline is a
bare interpreter that imports numpy and exits, the floor of start-up on this machine at this
moment.  The tests check the exit codes and messages; the times are measured here, where a
loaded machine shows as a slow baseline instead of a failed test.

Usage: ``python benchmarks/hostile_inputs.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASES = {
    "baseline (import numpy)": ["-c", "import numpy"],
    "fit compliance /dev/zero": ["-m", "hydromount", "fit", "compliance", "/dev/zero"],
    "fit compliance FIFO": ["-m", "hydromount", "fit", "compliance", "FIFO"],
    "fit compliance sparse 2 GiB": ["-m", "hydromount", "fit", "compliance", "SPARSE"],
    "sweep --frequency 1:50:100000000": ["-m", "hydromount", "sweep", "kim-singh-1993-N",
                                         "--frequency", "1:50:100000000", "--amplitude", "1"],
    "export --frequency 1:50:10000000": ["-m", "hydromount", "export", "kim-singh-1993-N",
                                         "--format", "table", "--frequency", "1:50:10000000",
                                         "-o", "t.csv"],
}  # fmt: skip


def _once(args: list[str]) -> tuple[float, float, int]:
    start = time.perf_counter()
    p = subprocess.Popen([sys.executable, *args], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)  # fmt: skip
    _pid, status, usage = os.wait4(p.pid, 0)
    seconds = time.perf_counter() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    return seconds, usage.ru_maxrss / 1024, p.returncode


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    opts = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        fifo, sparse = Path(tmp) / "fifo.csv", Path(tmp) / "sparse.csv"
        os.mkfifo(fifo)
        with sparse.open("wb") as fh:
            fh.truncate(2 * 2**30)
        os.chdir(tmp)
        print(f"{'command':36s} {'exit':>4s} {'median s':>9s} {'max s':>7s} {'peak MB':>8s}")
        for label, args in CASES.items():
            args = [{"FIFO": str(fifo), "SPARSE": str(sparse)}.get(a, a) for a in args]
            runs = [_once(args) for _ in range(opts.repeat)]
            times = [r[0] for r in runs]
            print(f"{label:36s} {runs[0][2]:4d} {statistics.median(times):9.2f} "
                  f"{max(times):7.2f} {max(r[1] for r in runs):8.0f}")  # fmt: skip


if __name__ == "__main__":
    main()
