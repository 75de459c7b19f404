"""Matching significant digits of hydromount's linear least squares on the NIST StRD problems.

Run from the repository root: ``python benchmarks/regression_nist.py``.  Prints, per problem and
solver, the smallest number of matching digits over the coefficients and over the standard
errors (counted as in ``tests/identify/test_regression_nist.py``), next to numpy.linalg.lstsq
(SVD, no column scaling) and numpy.polyfit on the same matrix for comparison.
"""

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "identify")]
from test_regression_nist import PROBLEMS, digits, read_strd  # noqa: E402

from hydromount.identify.regression import linear_least_squares  # noqa: E402


def se_digits(se, certified):
    if np.all(certified[:, 1] == 0.0):
        return -np.log10(se / np.abs(certified[:, 0]) + 1e-300)
    return digits(se, certified[:, 1])


def main() -> None:
    print(
        f"{'problem':10} {'cond(A_s)':>10} {'lmfit b':>8} {'lmfit se':>8} {'qr b':>6} "
        f"{'qr se':>6} {'lstsq b':>8} {'polyfit b':>9}"
    )
    for name in PROBLEMS:
        certified, data = read_strd(name)
        y, x = data[:, 0], data[:, 1]
        p = len(certified)
        a = x[:, None] ** np.arange(p)
        f_l = linear_least_squares(a, y, solver="lmfit")
        f_q = linear_least_squares(a, y, solver="qr")
        b_np = np.linalg.lstsq(a, y, rcond=None)[0]
        b_pf = np.polyfit(x, y, p - 1)[::-1]
        print(
            f"{name:10} {f_l.condition_scaled:10.2e} "
            f"{digits(f_l.coefficients, certified[:, 0]).min():8.1f} "
            f"{se_digits(f_l.stderr, certified).min():8.1f} "
            f"{digits(f_q.coefficients, certified[:, 0]).min():6.1f} "
            f"{se_digits(f_q.stderr, certified).min():6.1f} "
            f"{digits(b_np, certified[:, 0]).min():8.1f} {digits(b_pf, certified[:, 0]).min():9.1f}"
        )


if __name__ == "__main__":
    main()
