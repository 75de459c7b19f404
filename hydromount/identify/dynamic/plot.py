"""The figure of a dynamic fit: measured, initial and fitted F_T–x loops; F_T(t) of drive
records; K and φ_K spectra."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ...compare.align import loop_polyline
from ...datasets.figures import save_figure

if TYPE_CHECKING:
    from .result import DynamicFit

__all__ = ["plot_fit"]


def _loop(ax, fit: DynamicFit, i: int) -> None:
    meas = fit.targets[i].analysis
    ax.plot((meas.x - meas.sine.offset_m) * 1e3, meas.F_T, ".", ms=1.5, color="0.55",
            label="measured")  # fmt: skip
    for preds, style, name in ((fit.predictions_before, "--", "initial"),
                               (fit.predictions_after, "-", "fitted")):  # fmt: skip
        rec = preds[i].analysis
        x, f = loop_polyline(rec, rec.F_T)
        ax.plot(np.append(x, x[0]) * 1e3, np.append(f, f[0]), style, lw=1.2, label=name)
    ax.set_title(f"{meas.sine.frequency_hz:.3g} Hz, X = {meas.sine.amplitude_m * 1e3:.3g} mm",
                 fontsize=9)  # fmt: skip
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("F_T − mean [N]")


def _drive(ax, fit: DynamicFit, i: int) -> None:
    t = fit.targets[i]
    keep = t.keep
    ts = t.record.t[keep]
    ax.plot(ts, t.measured("F_T"), color="0.55", lw=0.6, label="measured")
    for preds, style, name in ((fit.predictions_before, "--", "initial"),
                               (fit.predictions_after, "-", "fitted")):  # fmt: skip
        F = preds[i].drive.F_T[keep]
        ax.plot(ts, F - F.mean(), style, lw=0.8, label=name)
    ax.set_title(f"drive, {len(t.record.t)} samples ({t.label.rsplit('/', 1)[-1]})", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("F_T − mean [N]")


def _spectrum(ax_k, ax_p, fit: DynamicFit, i: int) -> None:
    data = fit.targets[i].data.values
    ax_k.plot(data["frequency"], data["K"] * 1e-3, "o", ms=3, color="0.4", label="measured")
    ax_p.plot(data["frequency"], np.degrees(data["phi_K"]), "o", ms=3, color="0.4")
    for preds, style, name in ((fit.predictions_before, "--", "initial"),
                               (fit.predictions_after, "-", "fitted")):  # fmt: skip
        pts = preds[i].spectra.points
        f = [p["frequency_hz"] for p in pts]
        ax_k.plot(f, [p["K_predicted_N_per_mm"] for p in pts], style, label=name)
        ax_p.plot(f, [p["phi_K_predicted_deg"] for p in pts], style)
    ax_k.set_ylabel("K [N/mm]")
    ax_p.set_ylabel("φ_K [deg]")
    ax_p.set_xlabel("frequency [Hz]")


def plot_fit(fit: DynamicFit, path: Any = None):
    """One panel per time history (loops), two per spectrum (K, φ_K); saved to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hist = [i for i, t in enumerate(fit.targets) if hasattr(t, "analysis")]
    drives = [i for i, t in enumerate(fit.targets) if hasattr(t, "record")]
    spec = [i for i, t in enumerate(fit.targets) if hasattr(t, "data")]
    n = len(hist) + len(drives) + 2 * len(spec)
    cols = min(3, n)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    flat = list(axes.ravel())
    for k, i in enumerate(hist):
        _loop(flat[k], fit, i)
    for k, i in enumerate(drives):
        _drive(flat[len(hist) + k], fit, i)
    first = len(hist) + len(drives)
    for k, i in enumerate(spec):
        _spectrum(flat[first + 2 * k], flat[first + 2 * k + 1], fit, i)
    for ax in flat[n:]:
        ax.set_visible(False)
    flat[0].legend(fontsize=7)
    fig.suptitle(f"dynamic fit of {fit.start.name or 'mount'}: " + ", ".join(fit.names),
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path, dpi=110)
        plt.close(fig)
        return path
    return fig
