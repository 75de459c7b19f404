"""Figure of a chamber compliance fit for a lab report: data, fitted law, residuals."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..datasets.figures import save_figure

if TYPE_CHECKING:  # pragma: no cover
    from ..identify.compliance import ComplianceFit

__all__ = ["plot_compliance"]

_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "<", ">")


def plot_compliance(fits: Sequence[ComplianceFit], path: str | Path | None = None):
    """Plot one column per fit: readings and law on top, residuals below.

    Parameters
    ----------
    fits : sequence of ComplianceFit
        One or more fits (e.g. the upper and the lower chamber).
    path : str or path-like, optional
        Write the figure there (PNG, or any format matplotlib infers from the suffix).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.5 * len(fits), 6.5), layout="constrained")
    axes = fig.subplots(2, len(fits), squeeze=False, sharex="col", height_ratios=(3, 1.4))
    for j, fit in enumerate(fits):
        top, bottom = axes[0, j], axes[1, j]
        labels = list(dict.fromkeys(fit.run_labels)) or [""]
        runs = np.asarray(fit.run_labels) if fit.run_labels else np.full(fit.rows_used, "")
        for k, label in enumerate(labels):
            sel = runs == label
            marker = _MARKERS[k % len(_MARKERS)]
            name = label or "readings"
            top.plot(fit.volume_cc[sel], fit.gauge_kPa[sel], marker, ms=4, mfc="none", label=name)
            bottom.plot(fit.volume_cc[sel], fit.residual_kPa[sel], marker, ms=4, mfc="none")
        v0, v1 = fit.volume_range_cc
        grid = np.linspace(max(v0, 0.0), v1, 300)
        top.plot(grid, fit.gauge_kpa(grid), "k-", lw=1.2, label="fit")
        law = fit.law.replace("   (V in cc)", "")
        top.set_title(f"{fit.chamber} chamber (V in cc)\n{law}", fontsize=8)
        top.set_ylabel("p − p_atm [kPa]")
        top.legend(fontsize=8)
        top.grid(alpha=0.3)
        bottom.axhline(0.0, color="k", lw=0.8)
        bottom.set_xlabel("volume increment V [cc]")
        bottom.set_ylabel("residual [kPa]")
        bottom.set_title(f"rms residual {fit.rms_residual_kPa:.3g} kPa", fontsize=8)
        bottom.grid(alpha=0.3)
    if path is not None:
        save_figure(fig, path)
    return fig
