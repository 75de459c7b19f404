"""Scaling of a design study (issue 12): serially and on a 2-worker Dask LocalCluster.

A 4-variant study (the track length of path #1 of code N at 12, 14, 16.1 and 18 cm) over the
50 × 10 map of benchmarks/sweep.py (1–50 Hz × 0.1–1.0 mm), run

1. serially, in this process (``run_study(..., scheduler=None)``);
2. with ``--workers 2`` on a ``distributed.LocalCluster`` (processes, one thread each).

The cluster is started once and its workers warmed (imports and the numba cache load, ~1 s a
process) before the timed runs, as on a cluster that serves many studies; its start-up is
printed apart.  Each timed run writes into a fresh folder (no variant is reused).  Prints the
medians, the ratio (target ≥ 1.7× on 2 cores) and the cost per map point against one
``sweep`` of the same map in this process.  Usage:
``python benchmarks/study.py [--repeat N] [--workers N]``.  On a shared machine the ratio is
only as good as the idle cores: the load average is printed before and after.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydromount.datasets import load_params
from hydromount.simulate import sweep
from hydromount.study import read_study, run_study

STUDY = """
title = "benchmark: track length, 4 variants"
base = "kim-singh-1993-N"
[grid]
frequency = "1:50:50"
amplitude = "0.1:1.0:10"
[[vary]]
name = "track.paths.0.length_cm"
values = [12.0, 14.0, 16.1, 18.0]
"""


def _warm(_):
    """A tiny sweep in a worker: imports and the numba cache load, before the timing."""
    from hydromount.datasets import load_params as lp
    from hydromount.simulate import sweep as sw

    sw(lp("kim-singh-1993-N"), [10.0, 11.0], [1e-3])
    return os.getpid()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of each (default 3)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="time an existing cluster instead of a LocalCluster")  # fmt: skip
    args = ap.parse_args()
    import distributed

    tmp = Path(tempfile.mkdtemp(prefix="hm-study-bench-"))
    (tmp / "STUDY.toml").write_text(STUDY)
    spec = read_study(tmp / "STUDY.toml")
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    p = load_params("kim-singh-1993-N")
    f, x = spec.frequencies_hz, spec.amplitudes_m
    sweep(p, f[:3], x[:2])  # the numba cache load, here
    one = [sweep(p, f, x).seconds for _ in range(args.repeat)]

    t0 = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = distributed.Client(args.scheduler)
        args.workers = len(client.scheduler_info()["workers"])
    else:
        cluster = distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                           processes=True, dashboard_address=":0",
                                           silence_logs=40)  # fmt: skip
        client = distributed.Client(cluster)
    start = time.perf_counter() - t0
    t0 = time.perf_counter()
    client.gather(client.map(_warm, range(4 * args.workers), pure=False))
    warm = time.perf_counter() - t0

    def timed(**kw) -> float:
        out = tmp / f"out-{time.perf_counter_ns()}"
        t = time.perf_counter()
        run_study(spec, out, figure=False, **kw)
        seconds = time.perf_counter() - t
        shutil.rmtree(out)
        return seconds

    serial, dask = [], []
    for _ in range(args.repeat):  # interleaved, so both see the same load
        serial.append(timed())
        dask.append(timed(scheduler=client))
    client.close()
    if cluster is not None:
        cluster.close()
    shutil.rmtree(tmp)
    points = len(spec.variants) * spec.points
    s, d, o = statistics.median(serial), statistics.median(dask), statistics.median(one)
    print(f"study: {len(spec.variants)} variants × {spec.points} points = {points} points")
    print(f"single sweep of the map ({spec.points} points): median {o:.3f} s "
          f"= {o / spec.points * 1e3:.3f} ms a point")  # fmt: skip
    print(
        f"serial study:   median {s:.3f} s ({', '.join(f'{v:.2f}' for v in serial)}) "
        f"= {s / points * 1e3:.3f} ms a point, {s / points / (o / spec.points):.2f}× a sweep's"
    )
    where = f"scheduler {args.scheduler}" if args.scheduler else "LocalCluster"
    print(
        f"{where} ({args.workers} workers): median {d:.3f} s "
        f"({', '.join(f'{v:.2f}' for v in dask)}) = {d / points * 1e3:.3f} ms a point"
    )
    print(f"  cluster start-up {start:.2f} s, worker warm-up {warm:.2f} s (not in the timing)")
    print(f"speed-up serial / {where}: {s / d:.2f}× (target ≥ 1.7× on 2 idle cores)")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    np.testing.assert_array_less(0, d)


if __name__ == "__main__":
    main()
