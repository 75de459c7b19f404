"""How fast Ctrl-C stops a report run, workers included (the contract: within 2 s).

A report of 40 cases (minutes of work) is started with ``--jobs 2`` (a process pool) and with
``--scheduler local --jobs 2`` (a Dask LocalCluster); once both workers are up and busy, SIGINT
goes to the whole process group, as a terminal sends it.  Timed: from the signal to the
command's exit, and to the last worker gone.  The baseline, run in the same session the same
way: a bare interpreter that imports numpy and sleeps, stopped by the same SIGINT (the floor
of signal delivery and interpreter teardown on this machine at this moment).  Prints the
medians of N runs, the ratio to the baseline, and how many runs met the 2 s.

Usage: ``python benchmarks/ctrl_c.py [--repeat N]``.  The tests check only that Ctrl-C stops
the run (exit 130, workers gone, no output file); the time is measured here, where a loaded
machine shows as a slow baseline instead of a failed test.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "reports"))

from report_cases import group_alive, workers_up, write_cases  # noqa: E402  (the tests' helpers)

CONTRACT_S = 2.0


def _stop(cmd: list[str], ready) -> tuple[float, float]:
    """Start ``cmd`` in its own group, wait for ``ready(pid)``, SIGINT the group; the seconds
    to the command's exit and to the group's last process gone."""
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        deadline = time.monotonic() + 120
        while not ready(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # busy
        t0 = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
        exited = time.monotonic() - t0
        while group_alive(proc.pid) and time.monotonic() - t0 < 60:
            time.sleep(0.01)
        return exited, time.monotonic() - t0
    finally:
        if proc.poll() is None or group_alive(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs of each (default 5)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        manifest = write_cases(Path(tmp), frequencies=(8.0, 12.0), copies=20)
        runs = {
            "baseline: python + numpy, sleeping": (
                [sys.executable, "-c", "import numpy, time; print(flush=True); time.sleep(600)"],
                lambda pid: True,
            ),
        }
        for how in (["--jobs", "2"], ["--scheduler", "local", "--jobs", "2"]):
            cmd = [sys.executable, "-m", "hydromount", "report", str(manifest), "-o"]
            runs["report " + " ".join(how)] = (cmd, lambda pid: workers_up(pid) >= 2)
        results: dict[str, list[tuple[float, float]]] = {k: [] for k in runs}
        for i in range(args.repeat):  # alternated, so a slow phase of the machine hits all
            for name, (cmd, ready) in runs.items():
                if name.startswith("report"):
                    out = Path(tmp) / f"out-{i}-{len(results[name])}"
                    cmd = [*cmd, str(out), *name.split()[1:]]
                results[name].append(_stop(cmd, ready))
    print(f"load average before the summary: {os.getloadavg()[0]:.2f}")
    base = statistics.median(e for e, _ in results[next(iter(results))])
    print(f"{'run':44s} {'exit [s]':>9s} {'all gone [s]':>13s} {'x baseline':>11s} {'<= 2 s':>7s}")
    for name, rs in results.items():
        ex = statistics.median(e for e, _ in rs)
        gone = statistics.median(g for _, g in rs)
        met = sum(g <= CONTRACT_S for _, g in rs)
        print(f"{name:44s} {ex:9.2f} {gone:13.2f} {ex / base:11.1f} {met:>4d}/{len(rs)}")


if __name__ == "__main__":
    main()
