"""The figure of a drive: x(t) and its amplitude spectrum (``hydromount drive ... --plot``).

matplotlib is imported here only, with the Agg backend (files, no display).
"""

from __future__ import annotations

import textwrap
from typing import Any

import numpy as np

from .figures import save_figure

__all__ = ["plot_drive"]


def plot_drive(drive: Any, path: Any = None) -> Any:
    """x(t) above, the one-sided amplitude spectrum |X(f)| of the whole record below.

    Parameters
    ----------
    drive : TimeHistory
        A uniformly sampled record (excitation ``drive``).
    path : str or path-like, optional
        Where to write the figure; None returns the figure.

    Returns
    -------
    The saved path, or the figure when ``path`` is None.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x_mm = np.asarray(drive.x) * 1e3
    n = x_mm.size
    fs = drive.sample_rate_hz
    # the amplitude of a line that sits on a bin, 2|X_m| / n (a rectangular window)
    amp = 2 * np.abs(np.fft.rfft(x_mm)) / n
    f = np.fft.rfftfreq(n, 1 / fs)
    band = drive.metadata.get("band", "")
    fig, ax = plt.subplots(2, 1, figsize=(9, 6.5))
    ax[0].plot(drive.t, x_mm, "C0", lw=0.6)
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("x [mm]")
    ax[0].set_title(textwrap.fill(drive.metadata.get("drive", "drive"), 90), fontsize=9)
    # a linear axis: a log axis's tick labels are mathtext, which figures here do not parse
    ax[1].plot(f[1:], amp[1:], "C1", lw=0.8)
    if ".." in band:
        lo, hi = (float(v) for v in band.removesuffix(" Hz").split(".."))
        ax[1].axvspan(lo, hi, color="0.9", zorder=0, label=f"band {lo:g}-{hi:g} Hz")
        ax[1].set_xlim(0, min(fs / 2, 2 * hi))
        ax[1].legend(loc="upper right")
    ax[1].set_ylim(0, None)
    ax[1].set_xlabel("f [Hz]")
    ax[1].set_ylabel("|X(f)| [mm]")
    ax[1].set_title(f"amplitude spectrum ({n:,} samples at {fs:g} Hz)")
    fig.tight_layout()
    if path is None:
        return fig
    p = save_figure(fig, path)
    plt.close(fig)
    return p
