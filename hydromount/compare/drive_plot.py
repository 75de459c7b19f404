"""The figure of a drive comparison: F_T(t) overlaid, |K(f)|, φ_K(f) and the coherence γ²(f).

Built like :mod:`.plot` (a :class:`matplotlib.figure.Figure`, no pyplot; measured solid black,
predicted dashed red; a long record's F_T(t) solid, thin and not anti-aliased).  The
skipped start is greyed in F_T(t); the frequencies scored (measured
γ² ≥ 0.9 in the band) are shaded in the spectra, which span the drive's band widened by an
octave each side on a logarithmic frequency axis labelled in plain numbers (1, 2, 5, 10, ...:
the figures draw text as text, no mathtext); |K| and φ_K are drawn inside the band only, where
x has power (outside it K = S_xF / S_xx divides noise by nearly nothing).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .drive import COHERENCE_MIN
from .plot import _MEAS, _PRED, _WIDTH_IN, _num, _save

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .drive import DriveScores

__all__ = ["plot_drive"]

_SKIPPED = {"color": "0.85", "zorder": 0}
#: Above this many samples the predicted F_T(t) is drawn solid and thin over the measured.
_DENSE = 2400
_USED = {"color": "tab:green", "alpha": 0.08, "zorder": 0}


def _runs(f: np.ndarray, used: np.ndarray) -> list[tuple[float, float]]:
    """The runs of consecutive scored bins as [from, to] [Hz], each bin half a bin wide
    either side.

    >>> _runs(np.array([1.0, 2.0, 3.0, 4.0, 5.0]), np.array([0, 1, 1, 0, 1], bool))
    [(1.5, 3.5), (4.5, 5.5)]
    """
    half = 0.5 * float(f[1] - f[0]) if len(f) > 1 else 0.5
    edges = np.diff(np.concatenate(([0], used.astype(int), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(f[a]) - half, float(f[b]) + half) for a, b in zip(starts, stops, strict=True)]


def _overlay(ax: Any, t: np.ndarray, measured: np.ndarray, predicted: np.ndarray) -> None:
    """F_T measured and predicted against t.  A long record's lines are solid, thin and not
    anti-aliased: hundreds of overlaid cycles stay readable (dashes over them are noise) and
    the figure stays small in a report's page (a third of its anti-aliased size)."""
    if len(t) <= _DENSE:
        ax.plot(t, measured, label="measured", **_MEAS)
        ax.plot(t, predicted, label="predicted", **_PRED)
        return
    ax.plot(t, measured, label="measured", color=_MEAS["color"], lw=0.8, antialiased=False)
    ax.plot(t, predicted, label="predicted", color=_PRED["color"], lw=0.6, antialiased=False)


def plot_drive(res: DriveScores, path: Any = None, *, title: str | None = None) -> Figure:
    """F_T(t) measured and predicted, and |K|, φ_K and γ² against frequency.

    Parameters
    ----------
    res : DriveScores
        The comparison (:func:`~hydromount.compare.drive.drive_scores`).
    path : str, path-like or file-like, optional
        Where to save the figure (PNG for a file-like object).
    title : str, optional
        The figure's first title line (e.g. the measured file's name).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure
    from matplotlib.ticker import LogLocator, NullFormatter, StrMethodFormatter

    fig = Figure(figsize=(_WIDTH_IN, 9.0), layout="constrained")
    ax_t, ax_k, ax_p, ax_c = fig.subplots(4, 1, height_ratios=[1.2, 1, 1, 0.7])
    t0 = float(res.t[0])
    ax_t.axvspan(0.0, res.skip_s, label=f"skipped ({res.skip_s:g} s)", **_SKIPPED)
    _overlay(ax_t, res.t - t0, res.F_T_measured, res.F_T_predicted)
    ax_t.set_xlabel("t [s]")
    ax_t.set_ylabel("F_T [N]")
    ax_t.set_xlim(0.0, float(res.t[-1] - t0))
    ax_t.legend(loc="upper right", ncols=3, fontsize="small")

    m, p = res.measured_frf, res.predicted_frf
    lo, hi = res.band_hz
    shown = (m.f >= max(lo / 2, m.f[0])) & (m.f <= 2 * hi)
    f = m.f[shown]
    slack = 1e-6 / m.segment_s
    band = ((f >= lo - slack) & (f <= hi + slack)).astype(float)
    band[band == 0] = np.nan  # 1 inside the band, NaN (not drawn) outside
    runs = _runs(m.f, res.used)
    plain = StrMethodFormatter("{x:g}")  # (a report pickles its figures: no lambda)
    for ax in (ax_k, ax_p, ax_c):
        for a, b in runs:
            ax.axvspan(a, b, lw=0, **_USED)
        ax.set_xscale("log")
        ax.set_xlim(f[0], f[-1])
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(plain)
        ax.xaxis.set_minor_formatter(NullFormatter())
    ax_k.plot(f, band * m.magnitude[shown] * 1e-3, label="measured", **_MEAS)
    ax_k.plot(f, band * p.magnitude[shown] * 1e-3, label="predicted", **_PRED)
    ax_k.set_ylabel("|K| [N/mm]")
    ax_p.plot(f, band * m.phase_deg[shown], **_MEAS)
    ax_p.plot(f, band * p.phase_deg[shown], **_PRED)
    ax_p.set_ylabel("φ_K [deg]")
    ax_c.plot(f, m.coherence[shown], label="measured γ²", **_MEAS)
    ax_c.axhline(COHERENCE_MIN, color="tab:green", lw=1.0, ls=":", label=f"γ² = {COHERENCE_MIN:g}")
    ax_c.set_ylim(0.0, 1.05)
    ax_c.set_ylabel("γ² [-]")
    ax_c.set_xlabel("frequency [Hz]")
    ax_c.legend(loc="lower left", fontsize="small")
    ax_k.legend(loc="best", fontsize="small", title="shaded: scored (γ² ≥ 0.9)",
                title_fontsize="small")  # fmt: skip

    d = res.to_dict()
    band = d["frf_band_Hz"]
    frf = (
        f"|K| error {_num(d['frf_K_error_percent'], '.3g')} %, φ_K error "
        f"{_num(d['frf_phi_error_deg'], '.3g')} deg over {band[0]:.4g}–{band[1]:.4g} Hz"
        if band
        else "no FRF score (no frequency with γ² ≥ 0.9 in the band)"
    )
    head = f"{Path(title).name}: " if title else ""
    fig.suptitle(f"{head}F_T fit {_num(d['F_T']['fit_percent'], '.3g')} %\n{frf} (medians)")
    return _save(fig, path)
