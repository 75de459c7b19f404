"""Speed and accuracy of ``fit_dynamic``: 3 free parameters, 6 synthetic rig time histories.

Run: ``python benchmarks/fit_dynamic.py``.  The truth is the paper's code N set with
V̄_air = 0.034 cc, b_r = 120 N s/m, k_r = 2.15e5 N/m; the fit starts from the built-in set
(0.025 cc, 0, 2e5).  The records are made as ``scripts/make_sample_data.py`` makes the shipped
ones (x 2 µm, F_T 2 N and p1 200 Pa noise, no DC in F_T).
Prints the median wall time of 3 fits, the model evaluations, the recovered values against the
truth, and two baselines timed in the same process: one model evaluation (simulating and
aligning all six tests) and one ``hydromount compare`` of one record against a parameter set.
Then the same fit on the shipped synthetic records (made with 0.040 cc, b_r 150 N s/m and a
k_r rising 2 % per e-fold of frequency).
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings
from pathlib import Path

_ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(_ROOT))

from hydromount.compare import compare_timehistory  # noqa: E402
from hydromount.datasets import builtin_params  # noqa: E402
from hydromount.datasets.synthetic.timehistory import as_measured  # noqa: E402
from hydromount.identify.dynamic import fit_dynamic  # noqa: E402
from hydromount.identify.dynamic.evaluate import blocks_of, predict  # noqa: E402
from hydromount.identify.dynamic.targets import load_targets  # noqa: E402
from hydromount.reports.demo import sample_files  # noqa: E402
from hydromount.simulate import steady_state  # noqa: E402

TRUTH = {
    "upper_chamber.trapped_air_cc": 0.034,
    "rubber.damping_N_s_m": 120.0,
    "rubber.stiffness_N_m": 2.15e5,
}
TESTS = [(5.0, 1.0), (7.0, 0.5), (10.0, 0.5), (12.0, 0.3), (10.0, 1.0), (15.0, 0.3)]


def records(truth):
    out = []
    for i, (f, x_mm) in enumerate(TESTS):
        clean = steady_state(truth, f, x_mm * 1e-3).to_timehistory()
        rec = as_measured(
            clean, cycles=6.4, sample_rate_hz=2048.0, start_phase_rad=0.3 + 0.8 * i,
            seed=900 + i,
        )  # fmt: skip
        out.append(rec)
    return out


def median_time(fn, n=3):
    times, result = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def report(fit, truth=None):
    print(f"  {'parameter':<30s} {'start':>10s} {'fitted':>12s} {'stderr':>10s} {'truth':>10s}"
          f" {'error':>8s} {'z':>6s}")  # fmt: skip
    for j, n in enumerate(fit.names):
        v, se = fit.values[j], fit.stderr[j]
        line = f"  {n:<30s} {fit.start_values[j]:>10.4g} {v:>12.6g} {se:>10.3g}"
        if truth is not None:
            t = truth[n]
            line += f" {t:>10.4g} {100 * (v / t - 1):>+7.2f}% {(v - t) / se:>+6.2f}"
        print(line)


def main() -> None:
    warnings.simplefilter("ignore")
    start = builtin_params("kim-singh-1993-N")
    truth = start.with_values(TRUTH)
    recs = records(truth)
    targets = load_targets(recs)
    predict(start, targets)  # JIT warm-up
    t_eval, _ = median_time(lambda: blocks_of(predict(start, targets)), 5)
    t_cmp, _ = median_time(lambda: compare_timehistory(recs[0], start), 5)
    t_fit, fit = median_time(lambda: fit_dynamic(start, recs, list(TRUTH)))
    print(f"fit_dynamic: 3 free parameters, {len(recs)} time histories "
          f"({sum(len(r.t) for r in recs)} samples)")  # fmt: skip
    print(
        f"  wall time {t_fit:.2f} s (median of 3; target < 30 s), {fit.evaluations} model "
        f"evaluations, {t_fit / fit.evaluations * 1e3:.0f} ms per evaluation incl. overhead"
    )
    print(
        f"  baselines: one model evaluation (6 tests) {t_eval * 1e3:.0f} ms; "
        f"one compare (record vs parameter set) {t_cmp * 1e3:.0f} ms"
    )
    report(fit, TRUTH)

    measured = sorted(str(p) for p in (sample_files() / "measured").glob("*.csv"))
    hist = [p for p in measured if "spectrum" not in p]
    for label, files in (("time histories", hist), ("time histories + spectrum", measured)):
        t0 = time.perf_counter()
        f2 = fit_dynamic(start, files, list(TRUTH))
        print(
            f"\nshipped records ({label}, {len(files)} files): {time.perf_counter() - t0:.1f} s,"
            f" {f2.evaluations} evaluations; truth 0.040 cc, 150 N s/m, k_r 2e5 (1 + 0.02 ln f)"
        )
        report(f2)


if __name__ == "__main__":
    main()
