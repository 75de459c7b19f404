"""Lab-report figure of a track fit: Δp against q per path, data and fit, and the residuals.

Readings left out for being outside their flowmeter's range are drawn as crosses, so that the
reader of the report sees what the fit did not use.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..datasets.figures import save_figure

if TYPE_CHECKING:  # only for the type; reports sits above identify in the data flow
    from ..identify.track import TrackFit

__all__ = ["plot_track_fits"]


def plot_track_fits(fits: Sequence[TrackFit], path: str | Path, dpi: int = 120) -> Path:
    """Write a PNG (any matplotlib format by suffix) with one column per path.

    Top row: Δp [kPa] against q [lpm], readings used (dots), left out for being outside their
    flowmeter's range (crosses) and the fitted law (line).  Bottom row: residuals Δp − Δp̂ [kPa].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(fits)
    fig, axes = plt.subplots(
        2, n, figsize=(4.6 * n, 6.0), squeeze=False, sharex="col", height_ratios=[3, 1.3]
    )
    for j, fit in enumerate(fits):
        top, bottom = axes[0, j], axes[1, j]
        q, dp = fit.q_lpm, fit.dp_kPa
        lo = min(0.0, float(np.min(q)))
        hi = max(float(np.max(q)), float(np.max(fit.out_of_range_q_lpm, initial=0.0)))
        grid = np.linspace(lo, hi, 300)
        top.plot(q, dp, "o", ms=4, label=f"data ({fit.rows_used} rows)")
        if len(fit.out_of_range_q_lpm):
            top.plot(
                fit.out_of_range_q_lpm,
                fit.out_of_range_dp_kPa,
                "x",
                color="tab:red",
                ms=6,
                label=f"outside flowmeter range ({len(fit.out_of_range_q_lpm)})",
            )
        top.plot(grid, fit.predict_kPa(grid), "-", color="k", lw=1.2, label=_label(fit))
        top.set_title(
            f"{fit.name}: l = {fit.length_cm:.3g} cm, C_du = {fit.discharge_coefficient:.3f}"
        )
        top.set_ylabel("Δp [kPa]")
        top.grid(alpha=0.3)
        top.legend(fontsize=8, loc="upper left")
        bottom.axhline(0.0, color="k", lw=0.8)
        bottom.plot(q, dp - fit.predict_kPa(q), "o", ms=3)
        bottom.set_xlabel("q [lpm]")
        bottom.set_ylabel("residual [kPa]")
        bottom.grid(alpha=0.3)
    fig.tight_layout()
    try:
        return save_figure(fig, path, dpi)
    finally:
        plt.close(fig)


def _label(fit: TrackFit) -> str:
    c = fit.coefficients
    if fit.law == "quadratic":
        return f"Δp = {c['k_kPa_per_lpm2']:.4g} q|q|"
    if fit.law == "linear-quadratic":
        return f"Δp = {c['linear_kPa_per_lpm']:.3g} q + {c['k_kPa_per_lpm2']:.4g} q|q|"
    return f"Δp = {c['k_kPa_per_lpm_n']:.4g} |q|^{c['exponent']:.3f}"
