"""Speed of the bench readers against ``pandas.read_csv`` of the same file, in the same run.

Run: ``python benchmarks/read.py [ROWS]`` (default 1,000,000).  Writes a compliance file
(``p_gauge [kPa],level_drop [mm],run``) and a timehistory file (``t, x, F_T, p1``) of ROWS rows
to a temporary directory and prints, for each, the median of 3 reads by hydromount's reader
(every line numbered, every cell checked, units converted) and by a bare
``pandas.read_csv(path, comment="#")`` (no checks), and their ratio.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydromount.datasets.compliance import read_compliance
from hydromount.datasets.timehistory import read_timehistory


def _write(directory: Path, rows: int) -> tuple[Path, Path]:
    rng = np.random.default_rng(0)
    comp = directory / "compliance.csv"
    v = rng.uniform(0.0, 9.0, rows)
    p = 30.0 * v + rng.normal(0.0, 0.5, rows)
    runs = np.where(rng.random(rows) < 0.5, "loading", "unloading")
    with comp.open("w") as fh:
        fh.write("# hydromount: compliance\n# chamber: upper\n# tube_diameter: 1 cm\n")
        fh.write("p_gauge [kPa],level_drop [mm],run\n")
        fh.writelines(f"{a:.6g},{b:.6g},{c}\n" for a, b, c in zip(p, v, runs, strict=True))
    th = directory / "timehistory.csv"
    t = np.arange(rows) / 10_000.0
    x = 0.5 * np.sin(2 * np.pi * 10.0 * t)
    data = np.column_stack([t, x, 300.0 * x + rng.normal(0, 2, rows), 116 + 20 * x])
    with th.open("w") as fh:
        fh.write("# hydromount: timehistory\n# frequency: 10 Hz\n# amplitude: 0.5 mm\n")
        fh.write("t [s],x [mm],F_T [N],p1 [kPa]\n")
        np.savetxt(fh, data, delimiter=",", fmt="%.10g")
    return comp, th


def _median(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    import pandas as pd

    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    with tempfile.TemporaryDirectory() as tmp:
        comp, th = _write(Path(tmp), rows)
        print(f"{rows:,} rows; median of 3 reads [s]")
        print(f"{'file':<22} {'hydromount':>11} {'pandas.read_csv':>16} {'ratio':>6}")
        for name, path, reader in (
            ("compliance (3 cols)", comp, read_compliance),
            ("timehistory (4 cols)", th, read_timehistory),
        ):
            ours = _median(lambda r=reader, p=path: r(p))
            bare = _median(lambda p=path: pd.read_csv(p, comment="#"))
            print(f"{name:<22} {ours:>11.3f} {bare:>16.3f} {ours / bare:>6.2f}")


if __name__ == "__main__":
    main()
