"""Time ``python -m hydromount fit track`` on a 200-row file, against baselines.

Run from the repository root:  ``python benchmarks/fit_track.py [--runs 7]``.

Prints the median wall time of several runs of: the bare interpreter, the interpreter importing
the command line (``import hydromount.cli``), and the full ``fit track`` command (default law,
then ``--law power``, which also imports lmfit, and with ``--json -o --plot``).  The difference
to the import baseline is what reading, fitting and printing cost.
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

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hydromount.datasets.synthetic.track import track_readings, write_track_csv  # noqa: E402


def _median_seconds(cmd: list[str], runs: int) -> float:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(
            cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=ROOT
        )
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    runs = ap.parse_args().runs
    with tempfile.TemporaryDirectory() as tmp:
        csv = write_track_csv(
            Path(tmp) / "N1-200.csv", track_readings(points_per_meter=66, out_of_range=2, seed=1)
        )
        rows = sum(1 for line in csv.read_text().splitlines() if line[:1].isdigit())
        py = sys.executable
        fit = [py, "-m", "hydromount", "fit", "track", str(csv)]
        t_toml, t_png = str(Path(tmp) / "t.toml"), str(Path(tmp) / "t.png")
        cases = [
            ("bare interpreter (python -c pass)", [py, "-c", "pass"]),
            ("import hydromount.cli", [py, "-c", "import hydromount.cli"]),
            ("fit track (quadratic)", fit),
            (
                "fit track --weights relative --json -o",
                [*fit, "--weights", "relative", "--json", "-o", t_toml],
            ),
            ("fit track --law power (imports lmfit)", [*fit, "--law", "power"]),
            ("fit track --plot FILE.png (imports matplotlib)", [*fit, "--plot", t_png]),
        ]
        print(f"fit track benchmark: {rows} data rows, median of {runs} runs, {py}")
        base = None
        for label, cmd in cases:
            t = _median_seconds(cmd, runs)
            if label.startswith("import"):
                base = t
            extra = f"   (+{t - base:6.3f} s over import)" if base and cmd[1] == "-m" else ""
            print(f"  {label:<48} {t:6.3f} s{extra}")


if __name__ == "__main__":
    main()
