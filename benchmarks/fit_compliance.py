"""Speed of ``hydromount fit compliance`` on a 200-row file, and of its parts.

Run from the repository root: ``python benchmarks/fit_compliance.py [--repeat N]``.

Wall times are of whole processes (interpreter start, imports, reading, fitting, printing), the
median of N runs, next to baselines measured the same way: an empty interpreter, importing the
command line, importing lmfit.  In-process times (median of N) split the work: reading the
CSV, the fit with each solver, ``numpy.linalg.lstsq`` on the same matrix, the automatic term
search.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from hydromount.datasets.compliance import read_compliance  # noqa: E402
from hydromount.datasets.synthetic.compliance import write_compliance_csv  # noqa: E402
from hydromount.identify.compliance import fit_compliance  # noqa: E402
from hydromount.identify.compliance_select import select_exponents  # noqa: E402


def wall(cmd: list[str], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def inproc(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    n = ap.parse_args().repeat
    tmp = Path(tempfile.mkdtemp())
    # 100 set-points 0..100 kPa, loading and unloading: 200 rows
    path, truth = write_compliance_csv(tmp / "upper200.csv", "upper", seed=1, step_kPa=100 / 99)
    rows = truth.rows
    py = sys.executable
    fit = [py, "-m", "hydromount", "fit", "compliance", str(path)]
    print(f"file: {rows} rows ({path})   repeats: {n} (median)   python {sys.version.split()[0]}")
    print("\nwhole process, wall time [s]")
    cases = [
        ("python -c pass", [py, "-c", "pass"]),
        ("python -c 'import hydromount.cli'", [py, "-c", "import hydromount.cli"]),
        ("python -c 'import lmfit'", [py, "-c", "import lmfit"]),
        ("fit compliance FILE", fit),
        ("fit compliance FILE --json", [*fit, "--json"]),
        ("fit compliance FILE --solver qr", [*fit, "--solver", "qr"]),
        ("fit compliance FILE --exponents auto", [*fit, "--exponents", "auto"]),
        ("fit compliance FILE --exponents auto --solver qr", [*fit, "--exponents", "auto",
                                                              "--solver", "qr"]),
        ("fit compliance FILE --plot P.png", [*fit, "--plot", str(tmp / "p.png")]),
    ]  # fmt: skip
    for label, cmd in cases:
        print(f"  {label:52} {wall(cmd, n):7.3f}")

    data = read_compliance(path)
    fit_compliance(data)  # warm the imports
    v = data.volume_m3 * 1e6
    p = data.gauge_pa * 1e-3
    keep = v >= 0
    a = v[keep, None] ** np.array([1.0, 7 / 6])
    print("\nin process [ms]")
    print(f"  {'read_compliance':52} {1e3 * inproc(lambda: read_compliance(path), n):7.2f}")
    for solver in ("lmfit", "qr"):
        t = inproc(lambda s=solver: fit_compliance(data, solver=s), n)
        print(f"  {'fit_compliance, solver=' + solver:52} {1e3 * t:7.2f}")
    t = inproc(lambda: np.linalg.lstsq(a, p[keep], rcond=None), n)
    print(f"  {'numpy.linalg.lstsq on the same matrix (baseline)':52} {1e3 * t:7.2f}")
    t = inproc(lambda: select_exponents(v[keep], p[keep]), n)
    print(f"  {'select_exponents (12 383 laws, auto)':52} {1e3 * t:7.2f}")
    t = inproc(lambda: fit_compliance(data, "auto", solver="qr"), n)
    print(f"  {'fit_compliance, exponents=auto, solver=qr':52} {1e3 * t:7.2f}")


if __name__ == "__main__":
    main()
