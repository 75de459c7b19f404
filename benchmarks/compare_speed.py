"""Speed of the time-history comparator on synthetic records of growing length.

Run: ``python benchmarks/compare_speed.py``.  Prints seconds per comparison (median of 3)
against a 5-cycle, 256-samples-per-cycle prediction, and the K error (truth 600 N/mm).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

_ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(_ROOT), str(_ROOT / "tests" / "compare")]
from compare_synth import record  # noqa: E402

from hydromount.compare import compare_histories  # noqa: E402


def main() -> None:
    pred = record(cycles=5, samples_per_cycle=256, source="predicted")
    print(f"{'cycles':>7} {'samples/cycle':>14} {'samples':>8} {'seconds':>8} {'K error %':>10}")
    for cycles, spc in ((3.4, 200), (20, 500), (50, 1000), (200, 500)):
        meas = record(cycles=cycles, samples_per_cycle=spc)
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            d = compare_histories(meas, pred).to_dict()
            times.append(time.perf_counter() - t0)
        n = meas.t.size
        print(
            f"{cycles:>7} {spc:>14} {n:>8} {np.median(times):>8.3f} {d['K_error_percent']:>10.2e}"
        )


if __name__ == "__main__":
    main()
