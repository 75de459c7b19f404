"""The frequency response K(f) = S_xF / S_xx of a drive record (H1, Welch) and its coherence.

A drive (a sweep, a multisine, two tones, a road profile) excites many frequencies at once; its
dynamic stiffness is estimated from the cross and auto spectra of x and F over Hann-windowed
segments (Welch's method), with the coherence γ² = |S_xF|² / (S_xx S_FF) saying how much of F
is linear in x at each frequency (1: all of it; noise and nonlinearity lower it).

Conventions (scipy.signal.csd): ``csd(x, F)`` averages conj(X_w) F_w over the segments, so
S_xF / S_xx is the complex ratio F/x, a phase lead of F over x positive: for F = k x + b ẋ,
K = k + iωb.  Each segment loses its own mean before it is windowed (scipy's default
``detrend="constant"``): the static offsets of x and F (the preload) do not leak into the
lowest frequencies, and the 0 Hz bin, which then holds nothing, is left out of the result.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = [
    "EVEN_SAMPLING_RTOL",
    "OVERLAP",
    "SEGMENT_S",
    "FrequencyResponse",
    "h1_frequency_response",
]

#: Default length of one Welch segment [s]: 1 Hz resolution (the DESIGN's ``--segment``).
SEGMENT_S = 1.0
#: Overlap of consecutive Hann segments [-]: 50 %, where Hann's segments weigh every sample
#: equally (the windows sum to a constant) and neighbouring estimates are nearly independent.
OVERLAP = 0.5
#: Largest deviation of a sample interval from the median one [-]: far above the rounding of t
#: written to 10 digits (2.5e-4 of 0.2 ms at t = 100 s) and a rig clock's jitter, far below
#: one missing row (1, where the sine compare's ``find_gaps`` still lets it through).
EVEN_SAMPLING_RTOL = 0.01
_MIN_SEGMENT_SAMPLES = 8  # fewer samples in a segment resolve no frequency worth a score


@dataclass(frozen=True)
class FrequencyResponse:
    """An H1 estimate of the dynamic stiffness K(f) with its coherence.

    Attributes
    ----------
    f : numpy.ndarray
        Frequencies, the Welch bins above 0 Hz [Hz].
    K : numpy.ndarray
        Complex stiffness S_xF / S_xx, NaN where S_xx is 0 [N/m].
    coherence : numpy.ndarray
        γ² = |S_xF|² / (S_xx S_FF), NaN where S_xx or S_FF is 0 [-].
    S_xx : numpy.ndarray
        One-sided power spectral density of x [m^2/Hz].
    segment_s : float
        Length of one segment as used, a whole number of samples [s].
    segments : int
        Number of segments averaged (with one, γ² is 1 everywhere and says nothing).
    """

    f: np.ndarray
    K: np.ndarray
    coherence: np.ndarray
    S_xx: np.ndarray
    segment_s: float
    segments: int

    @property
    def magnitude(self) -> np.ndarray:
        """|K| [N/m]."""
        return np.abs(self.K)

    @property
    def phase_deg(self) -> np.ndarray:
        """φ_K, the phase lead of F over x, in (−180, 180] [deg]."""
        return np.degrees(np.angle(self.K))

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(self, f=self.f, segment_s=self.segment_s, segments=self.segments)

    def to_pandas(self):
        """``frequency [Hz]``, ``K [N/mm]``, ``phi_K [deg]``, ``coherence [-]``."""
        from .._frames import frame

        return frame(
            {
                "frequency [Hz]": self.f,
                "K [N/mm]": self.magnitude * 1e-3,
                "phi_K [deg]": self.phase_deg,
                "coherence [-]": self.coherence,
            }
        )


def _sample_rate(t: np.ndarray, label: str | None) -> float:
    """Mean sample rate of an evenly sampled t [Hz]; refuses gaps and uneven sampling."""
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError("t must be finite and increasing, at least 2 samples", file=label)
    dt = np.diff(t)
    med = float(np.median(dt))
    bad = np.flatnonzero(np.abs(dt - med) > EVEN_SAMPLING_RTOL * med)
    if bad.size:
        i = int(bad[np.argmax(np.abs(dt[bad] - med))])
        raise InputError(
            f"{bad.size} irregular sample interval(s), the worst of {dt[i]:.6g} s "
            f"({dt[i] / med:.3g} median intervals) after t = {t[i]:.6g} s: Welch's method "
            "needs even sampling (a missing row shifts every later sample)",
            file=label,
            column="t",
        )
    return (len(t) - 1) / float(t[-1] - t[0])


def h1_frequency_response(
    t: Any, x: Any, F: Any, segment_s: float = SEGMENT_S, *, label: str | None = None
) -> FrequencyResponse:
    """Estimate K(f) = S_xF / S_xx (H1) and γ² from one record with Welch's method.

    Parameters
    ----------
    t : array_like
        Sample times, evenly spaced [s].
    x : array_like
        Displacement [m].
    F : array_like
        Force, here F_T [N].
    segment_s : float, optional
        Length of a Hann segment, default 1 s; the resolution is 1/segment_s [s].
        Consecutive segments overlap by 50 %.
    label : str, optional
        The record's name in error messages (a file).

    Returns
    -------
    FrequencyResponse

    Raises
    ------
    InputError
        Arrays of unequal length or non-finite; t uneven; the record shorter than one
        segment (naming both lengths).

    Notes
    -----
    S_xx, S_FF = ``scipy.signal.welch`` and S_xF = ``scipy.signal.csd(x, F)``, all with the
    same Hann window (``get_window("hann")``, DFT-even), ``noverlap = nperseg // 2``,
    ``detrend="constant"`` (each segment's mean removed) and density scaling; the scaling
    cancels in K and γ².  H1 is unbiased by noise on F and biased low by noise on x.

    What the window leaves (tests/compare/test_frf.py): a multisine whose period is the
    segment is exact at its lines only when the neighbouring bins hold no line (Hann's DFT
    mixes ¼ of each neighbour into a bin); an exponential sweep's H1 is off by up to about
    |dK/df| / (√8 L) for a segment of L seconds (2π b / (√8 L) for F = k x + b ẋ), since each
    segment sees the sweep pass a frequency at one instant of its window.

    Examples
    --------
    >>> t = np.arange(8000) / 1000.0
    >>> x = 1e-3 * np.sin(2 * np.pi * 20.0 * t)
    >>> F = 2e5 * x + 100.0 * 1e-3 * 2 * np.pi * 20.0 * np.cos(2 * np.pi * 20.0 * t)
    >>> r = h1_frequency_response(t, x, F)
    >>> i = np.argmin(abs(r.f - 20.0))
    >>> print(f"{r.K[i].real:.0f} {r.K[i].imag / (2 * np.pi * 20.0):.1f}")
    200000 100.0
    """
    from scipy import signal

    t, x, F = (np.asarray(v, dtype=float) for v in (t, x, F))
    if not (t.shape == x.shape == F.shape) or t.ndim != 1:
        raise InputError(
            f"t, x and F_T must be 1-D arrays of one length (got {t.shape}, {x.shape}, {F.shape})",
            file=label,
        )
    for name, v in (("x", x), ("F_T", F)):
        if not np.all(np.isfinite(v)):
            raise InputError("has non-finite values", file=label, column=name)
    fs = _sample_rate(t, label)
    nperseg = round(segment_s * fs)
    if not np.isfinite(segment_s) or nperseg < _MIN_SEGMENT_SAMPLES:
        raise InputError(
            f"a segment of {segment_s:g} s is {nperseg} samples at {fs:.6g} Hz; "
            f"at least {_MIN_SEGMENT_SAMPLES} are needed",
            file=label,
        )
    n = len(t)
    if n < nperseg:
        raise InputError(
            f"the record is {n / fs:.6g} s ({n} samples at {fs:.6g} Hz), shorter than one "
            f"segment of {segment_s:g} s ({nperseg} samples); record longer or give a "
            "shorter segment",
            file=label,
        )
    noverlap = round(OVERLAP * nperseg)
    kw = {"fs": fs, "window": "hann", "nperseg": nperseg, "noverlap": noverlap,
          "detrend": "constant"}  # fmt: skip
    f, s_xf = signal.csd(x, F, **kw)
    _, s_xx = signal.welch(x, **kw)
    _, s_ff = signal.welch(F, **kw)
    with np.errstate(divide="ignore", invalid="ignore"):
        K = np.where(s_xx > 0, s_xf / np.where(s_xx > 0, s_xx, 1.0), np.nan)
        den = s_xx * s_ff
        coh = np.where(den > 0, np.abs(s_xf) ** 2 / np.where(den > 0, den, 1.0), np.nan)
    keep = f > 0  # the 0 Hz bin holds nothing after each segment's mean is removed
    segments = 1 + (n - nperseg) // (nperseg - noverlap)
    return FrequencyResponse(f[keep], K[keep], coh[keep], s_xx[keep], nperseg / fs, int(segments))
