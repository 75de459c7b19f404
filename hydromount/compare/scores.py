"""Point-by-point scores of a predicted signal against a measured one (same samples)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["finite_or_none", "fit_percent", "nrmse", "percent_error", "signal_scores"]


def nrmse(measured: np.ndarray, predicted: np.ndarray) -> float:
    """rms(pred − meas) / (max(meas) − min(meas)) [-]: 0 for a perfect prediction.

    >>> round(nrmse(np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.6])), 6)
    0.173205
    """
    rms = float(np.sqrt(np.mean((predicted - measured) ** 2)))
    return rms / float(np.max(measured) - np.min(measured))


def fit_percent(measured: np.ndarray, predicted: np.ndarray) -> float:
    """100 (1 − ‖meas − pred‖ / ‖meas − mean(meas)‖) [%]: 100 perfect, 0 no better than the mean.

    >>> round(fit_percent(np.array([1.0, -1.0]), np.array([1.1, -1.1])), 9)
    90.0
    """
    num = float(np.linalg.norm(measured - predicted))
    den = float(np.linalg.norm(measured - np.mean(measured)))
    return 100.0 * (1.0 - num / den)


def signal_scores(measured: np.ndarray, predicted: np.ndarray) -> dict[str, float | None]:
    """``{"nrmse": …, "fit_percent": …}`` of one signal (None where undefined, e.g. flat)."""
    if float(np.max(measured) - np.min(measured)) == 0.0:
        return {"nrmse": None, "fit_percent": None}
    return {
        "nrmse": finite_or_none(nrmse(measured, predicted)),
        "fit_percent": finite_or_none(fit_percent(measured, predicted)),
    }


def percent_error(predicted: float, measured: float) -> float | None:
    """100 (pred − meas) / meas [%], None where meas is 0."""
    if measured == 0.0:
        return None
    return finite_or_none(100.0 * (predicted - measured) / measured)


def finite_or_none(v: float | None) -> float | None:
    """A plain float, or None for None, NaN or ±inf (JSON has no NaN)."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None
