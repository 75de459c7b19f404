"""Two distinct flows are exactly enough for a two-coefficient law: readings repeated at
|q| = 1 and 2 lpm, on the law without noise, give its coefficients back (two equations, two
unknowns: the least-squares solution is the exact one)."""

import numpy as np
import pytest

from hydromount import laws
from hydromount.datasets.track import TrackData
from hydromount.identify.track import fit_track

Q = np.array([1.0, 1.0, 2.0, 2.0, 2.0])  # lpm: 5 rows, 2 distinct |q|


def _td(dp_kpa) -> TrackData:
    q, dp = Q * laws.LPM_M3_S, np.asarray(dp_kpa) * laws.KPA_PA
    return TrackData("N", 1, 0.161, 0.2726e-4, 1059.0, q, dp, np.arange(len(Q)) + 1, "two.csv")


def test_power_law_from_two_flows():
    """Δp = 0.4 |q|^1.7: k and n recovered to 1e-8 (the fit's own convergence tolerance)."""
    fit = fit_track(_td(0.4 * Q**1.7), law="power")[0]
    assert fit.rows_used == 5
    assert fit.coefficients["k_kPa_per_lpm_n"] == pytest.approx(0.4, rel=1e-8)
    assert fit.coefficients["exponent"] == pytest.approx(1.7, rel=1e-8)


def test_linear_quadratic_law_from_two_flows():
    """Δp = 0.2 q + 0.35 q|q|: a and b recovered to 1e-10 (a linear least-squares solve)."""
    fit = fit_track(_td(0.2 * Q + 0.35 * Q * np.abs(Q)), law="linear-quadratic")[0]
    assert fit.rows_used == 5
    assert fit.coefficients["linear_kPa_per_lpm"] == pytest.approx(0.2, rel=1e-10)
    assert fit.coefficients["k_kPa_per_lpm2"] == pytest.approx(0.35, rel=1e-10)
