"""The figure of an uncertainty band: K(f) and φ_K(f) per amplitude with ±1σ and ±2σ bands."""

from __future__ import annotations

import numpy as np

from .plots import _pyplot, _save

__all__ = ["plot_band"]


def plot_band(band, path=None):
    """K and φ_K against frequency, one colour per amplitude; shaded ±1σ (dark) and ±2σ
    (light) from the linearized propagation; Monte-Carlo ±1σ as dotted lines when computed."""
    plt = _pyplot()
    r = band.nominal
    fig, (ak, ap) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    cmap = plt.get_cmap("viridis")
    na = len(r.amplitudes_m)
    for j, x in enumerate(r.amplitudes_m):
        c = cmap(j / max(na - 1, 1))
        for ax, y, s, smc, k in (
            (ak, r.K[:, j], band.K_std[:, j], None if band.K_std_mc is None else
             band.K_std_mc[:, j], 1e-3),
            (ap, r.phi_K[:, j], band.phi_std[:, j], None if band.phi_std_mc is None else
             band.phi_std_mc[:, j], 180 / np.pi),
        ):  # fmt: skip
            f = r.frequencies_hz
            ax.plot(f, y * k, color=c, label=f"X = {x * 1e3:g} mm" if ax is ak else None)
            ax.fill_between(f, (y - 2 * s) * k, (y + 2 * s) * k, color=c, alpha=0.12, lw=0)
            ax.fill_between(f, (y - s) * k, (y + s) * k, color=c, alpha=0.3, lw=0)
            if smc is not None:
                ax.plot(f, (y + smc) * k, ":", color=c, lw=0.8)
                ax.plot(f, (y - smc) * k, ":", color=c, lw=0.8)
    ak.set_ylabel("K [N/mm]")
    ap.set_ylabel("φ_K [deg]")
    ap.set_xlabel("f [Hz]")
    ak.set_title(
        f"{r.params_name or 'mount'}: ±1σ, ±2σ from {len(band.names)} uncertain entries"
        + (f" (dotted: Monte-Carlo ±1σ, {band.samples_used} draws)" if band.K_std_mc is not None
           else ""),
        fontsize=9,
    )  # fmt: skip
    for a in (ak, ap):
        a.grid(alpha=0.3)
    ak.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)
