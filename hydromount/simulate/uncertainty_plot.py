"""The figure of an uncertainty band: K(f), φ_K(f) with their ±1σ/±2σ bands, and the band widths."""

from __future__ import annotations

import numpy as np

from .plots import _pyplot, _save

__all__ = ["plot_band"]

_DEG = 180.0 / np.pi


def plot_band(band, path=None):
    """Left: K and φ_K against frequency per amplitude, shaded ±1σ (dark) and ±2σ (light) from
    the linearized propagation.  Right: the 1σ widths themselves, σ_K/K [%] and σ_φ [deg]
    (solid linearized, dotted Monte-Carlo when computed) — bands of a percent are invisible at
    the scale of K."""
    plt = _pyplot()
    r = band.nominal
    f = r.frequencies_hz
    fig, ax = plt.subplots(2, 2, figsize=(12, 8), sharex=True)
    cmap = plt.get_cmap("viridis")
    na = len(r.amplitudes_m)
    for j, x in enumerate(r.amplitudes_m):
        c = cmap(j / max(na - 1, 1))
        lab = f"X = {x * 1e3:g} mm"
        for row, y, s, smc, k in (
            (0, r.K[:, j], band.K_std[:, j], band.K_std_mc, 1e-3),
            (1, r.phi_K[:, j], band.phi_std[:, j], band.phi_std_mc, _DEG),
        ):
            a = ax[row, 0]
            a.plot(f, y * k, color=c, label=lab)
            a.fill_between(f, (y - 2 * s) * k, (y + 2 * s) * k, color=c, alpha=0.12, lw=0)
            a.fill_between(f, (y - s) * k, (y + s) * k, color=c, alpha=0.3, lw=0)
            w = 100 * s / y if row == 0 else s * _DEG
            ax[row, 1].plot(f, w, color=c, label=f"{lab}, linearized")
            if smc is not None:
                wm = 100 * smc[:, j] / y if row == 0 else smc[:, j] * _DEG
                ax[row, 1].plot(f, wm, ":", color=c, label=f"{lab}, Monte-Carlo")
    ax[0, 0].set_ylabel("K [N/mm]")
    ax[1, 0].set_ylabel("φ_K [deg]")
    ax[0, 1].set_ylabel("σ_K / K [%]")
    ax[1, 1].set_ylabel("σ_φ [deg]")
    for a in ax[1]:
        a.set_xlabel("f [Hz]")
    for a in ax.ravel():
        a.grid(alpha=0.3)
    ax[0, 0].legend(fontsize=7)
    ax[0, 1].legend(fontsize=7)
    mc = f", Monte-Carlo {band.samples_used} draws" if band.K_std_mc is not None else ""
    fig.suptitle(
        f"{r.params_name or 'mount'}: 1σ bands from {len(band.names)} uncertain entries{mc}",
        fontsize=10,
    )
    fig.tight_layout()
    return _save(fig, path)
