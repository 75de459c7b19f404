"""Figure of a rubber frequency table: k_r and b_r against frequency, as the simulator reads it."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..datasets.figures import save_figure

if TYPE_CHECKING:
    from ..identify.rubber import RubberFit

__all__ = ["plot_rubber_fit"]


def plot_rubber_fit(fit: RubberFit, path: str | Path, dpi: int = 120) -> Path:
    """Write a PNG: k_r [N/mm] and b_r [N s/m] against f [Hz], table points and interpolation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = fit.frequency_hz
    grid = np.linspace(f[0], f[-1], 200) if len(f) > 1 else f
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(5.5, 5.5), sharex=True)
    a1.plot(f, fit.stiffness_N_m / 1e3, "o", label="table")
    a1.plot(grid, np.interp(grid, f, fit.stiffness_N_m) / 1e3, "-", lw=1, label="interpolated")
    a1.set_ylabel("k_r [N/mm]")
    a1.legend(fontsize=8)
    a2.plot(f, fit.damping_N_s_m, "o")
    a2.plot(grid, np.interp(grid, f, fit.damping_N_s_m), "-", lw=1)
    a2.set_ylabel("b_r [N s/m]")
    a2.set_xlabel("f [Hz]")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    a1.set_title(f"rubber: {Path(fit.source).name}")
    fig.tight_layout()
    try:
        return save_figure(fig, path, dpi)
    finally:
        plt.close(fig)
