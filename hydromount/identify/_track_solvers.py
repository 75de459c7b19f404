"""The solvers behind :func:`hydromount.identify.track.fit_track`, in lpm and kPa.

Each returns ``(keys, coefficients, covariance, solver result)``: linear laws by the
scaled-column QR least squares of :mod:`hydromount.identify.regression` (optionally reweighted
for relative residuals), the power law by lmfit.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InputError
from .regression import linear_least_squares

__all__ = ["confidence_intervals", "fit_linear", "fit_power", "model"]


def model(law: str, c: dict[str, float], q: np.ndarray) -> np.ndarray:
    if law == "quadratic":
        return c["k_kPa_per_lpm2"] * q * np.abs(q)
    if law == "linear-quadratic":
        return c["linear_kPa_per_lpm"] * q + c["k_kPa_per_lpm2"] * q * np.abs(q)
    return c["k_kPa_per_lpm_n"] * np.sign(q) * np.abs(q) ** c["exponent"]


def fit_linear(law: str, q: np.ndarray, dp: np.ndarray, weights: str):
    cols = [q * np.abs(q)] if law == "quadratic" else [q, q * np.abs(q)]
    a = np.column_stack(cols)
    keys = ["k_kPa_per_lpm2"] if law == "quadratic" else ["linear_kPa_per_lpm", "k_kPa_per_lpm2"]
    fit = linear_least_squares(a, dp, keys, solver="qr")
    if weights == "relative":
        # w = 1/|Δp̂|: for Δp = k q|q| that is 1/(k q²) and k cancels (one pass is exact);
        # for a q + b q|q| it is refined from the previous pass (iteratively reweighted).
        for _ in range(1 if law == "quadratic" else 6):
            pred = np.abs(a @ fit.coefficients) if law != "quadratic" else q * q
            w = 1.0 / np.maximum(pred, 1e-300)
            fit = linear_least_squares(a, dp, keys, solver="qr", weights=w)
    return keys, fit.coefficients, fit.covariance, fit


def fit_power(q: np.ndarray, dp: np.ndarray, weights: str, where: str):
    import lmfit  # imported here: it costs ~1 s, and only the power law needs it

    ok = (q != 0) & (dp * q > 0)
    if ok.sum() < 3:
        raise InputError(f"{where}: the power law needs 3 readings with Δp and q of one sign")
    slope, intercept = np.polyfit(np.log(np.abs(q[ok])), np.log(np.abs(dp[ok])), 1)
    params = lmfit.Parameters()
    params.add("k_kPa_per_lpm_n", value=float(np.exp(intercept)))
    params.add("exponent", value=float(slope))
    w = np.ones_like(q)

    def residual(p):
        c = {"k_kPa_per_lpm_n": p["k_kPa_per_lpm_n"].value, "exponent": p["exponent"].value}
        return (model("power", c, q) - dp) * w

    passes = 3 if weights == "relative" else 1
    for _ in range(passes):
        if weights == "relative":
            c = {k: params[k].value for k in params}
            w = 1.0 / np.maximum(np.abs(model("power", c, q)), 1e-300)
        result = lmfit.minimize(residual, params, method="leastsq")
        if not result.success or result.covar is None:
            raise InputError(f"{where}: the power-law fit failed: {result.message}")
        params = result.params
    keys = ["k_kPa_per_lpm_n", "exponent"]
    return keys, np.array([params[k].value for k in keys]), np.asarray(result.covar), result


def confidence_intervals(keys, beta, cov, dof: int, level: float) -> dict[str, Any]:
    from scipy import stats  # only when asked: scipy.stats is slow to import

    t = float(stats.t.ppf(0.5 + level / 2.0, dof))
    out: dict[str, Any] = {"level": level, "method": f"t({dof}) × standard error"}
    for i, key in enumerate(keys):
        half = t * math.sqrt(cov[i, i])
        out[key] = [float(beta[i] - half), float(beta[i] + half)]
    return out
