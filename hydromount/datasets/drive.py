"""Rig drive files: a swept sine, a Schroeder multisine, two tones (docs/formats.md, "drive").

Each function returns a :class:`~hydromount.datasets.timehistory.TimeHistory` of excitation
``drive`` (x only: no F_T, no source) that :func:`~.timehistory.write_timehistory` writes as a
drive file, sampled at ``t = n / fs``.  Its metadata records what was generated: ``drive``
(the kind and its parameters, as text) and ``band`` (``LO..HI Hz``: the sweep's range, the
multisine's lowest and highest line, the two tones).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from .timehistory import TimeHistory

__all__ = [
    "DEFAULT_SAMPLE_RATE_HZ",
    "MAX_DRIVE_SAMPLES",
    "NYQUIST_MARGIN",
    "check_duration",
    "check_period",
    "check_positive",
    "check_samples",
    "multisine_drive",
    "multisine_lines",
    "sweep_drive",
    "twotone_drive",
]

#: The rig controllers' usual drive rate [Hz]: 100 samples a cycle at 50 Hz.
DEFAULT_SAMPLE_RATE_HZ = 5000.0
#: The sample rate must be at least this many times the highest frequency.  Two is Nyquist's
#: limit, where a sine's samples no longer tell its amplitude; 2.5 keeps the top line clear of
#: it (the spectrum analysers' 2.56 is the same margin).  Well above it is better still: the
#: simulator takes x between samples from a cubic spline, close to exact at 20 samples a cycle.
NYQUIST_MARGIN = 2.5
#: Most samples one drive may have: about 350 MB of CSV (35 bytes a row), 33 min at 5 kHz.
MAX_DRIVE_SAMPLES = 10_000_000
#: How close period × sample rate must be to a whole number (the float product of 0.3 s and
#: 5000 Hz is 1500.0000000000002; a real fraction of a sample is far larger).
_WHOLE_RTOL = 1e-9


def check_positive(value: float, what: str, unit: str) -> float:
    """``value`` as a float if it is finite and positive, else an InputError naming ``what``."""
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{what}: expected a positive number [{unit}], got {value!r}")
    return v


def check_samples(
    sample_rate_hz: float, highest_hz: float, samples: float, what_rate: str, what_length: str
) -> None:
    """Refuse a sample rate below :data:`NYQUIST_MARGIN` × the highest frequency, or a drive of
    more than :data:`MAX_DRIVE_SAMPLES` samples (``what_*`` name the option or argument)."""
    if sample_rate_hz < NYQUIST_MARGIN * highest_hz:
        raise InputError(
            f"{what_rate} {sample_rate_hz:g} Hz is below {NYQUIST_MARGIN:g} × the highest "
            f"frequency {highest_hz:g} Hz = {NYQUIST_MARGIN * highest_hz:g} Hz (Nyquist's "
            "limit is 2×; the margin keeps the top frequency clear of it)"
        )
    if samples > MAX_DRIVE_SAMPLES:
        raise InputError(
            f"{what_length}: {samples:,.0f} samples at {sample_rate_hz:g} Hz; at most "
            f"{MAX_DRIVE_SAMPLES:,} (about 350 MB of CSV): shorten the drive or lower the rate"
        )


def check_period(period_s: float, sample_rate_hz: float, what_period: str, what_rate: str) -> int:
    """The samples of a period (or a duration), refused unless a whole number ≥ 1."""
    per = period_s * sample_rate_hz
    if abs(per - round(per)) > _WHOLE_RTOL * per or round(per) < 1:
        raise InputError(
            f"{what_period} {period_s:g} s × {what_rate} {sample_rate_hz:g} Hz = {per:.6g} "
            f"samples: a period must be a whole number of samples, e.g. {what_period} "
            f"{max(round(per), 1) / sample_rate_hz:.10g}"
        )
    return round(per)


def check_duration(duration_s: float, sample_rate_hz: float, what: str) -> int:
    """The steps round(duration fs) of a drive, refused when under one."""
    n = round(duration_s * sample_rate_hz)
    if n < 1:
        raise InputError(f"{what} {duration_s:g} s is shorter than one sample at "
                         f"{sample_rate_hz:g} Hz")  # fmt: skip
    return n


def _samples(duration_s: float, sample_rate_hz: float) -> np.ndarray:
    """t = n / fs for n = 0 .. round(duration fs), the last sample included [s]."""
    n = check_duration(duration_s, sample_rate_hz, "duration_s")
    return np.arange(n + 1) / sample_rate_hz


def _drive(t: np.ndarray, x: np.ndarray, drive: str, lo: float, hi: float) -> TimeHistory:
    return TimeHistory(
        t=t,
        x=x,
        F_T=None,
        frequency_hz=None,
        amplitude_m=None,
        metadata={"drive": drive, "band": f"{lo:.10g}..{hi:.10g} Hz"},
        excitation="drive",
    )


def sweep_drive(
    f1: float,
    f2: float,
    amplitude_m: float,
    duration_s: float,
    linear: bool = False,
    sample_rate_hz: float = DEFAULT_SAMPLE_RATE_HZ,
) -> TimeHistory:
    """A swept sine x = X sin φ(t) from f1 to f2, exponential or linear in frequency.

    Parameters
    ----------
    f1, f2 : float
        Frequency at the first and at the last sample [Hz]; f2 < f1 sweeps down; f2 = f1 is
        refused (that is one sine).
    amplitude_m : float
        Amplitude X (peak) [m].
    duration_s : float
        Sweep time T, rounded to a whole number of samples [s].
    linear : bool, default False
        Linear in frequency instead of exponential.
    sample_rate_hz : float, default 5000
        Samples per second, at least 2.5 × max(f1, f2) [Hz].

    Returns
    -------
    TimeHistory
        ``round(T fs) + 1`` samples at ``t = n / fs`` (the last at T), excitation ``drive``.

    Notes
    -----
    Exponential: φ(t) = 2π f1 T / ln(f2/f1) · (e^{(t/T) ln(f2/f1)} − 1), so the instantaneous
    frequency φ'(t) / 2π = f1 (f2/f1)^{t/T} spends equal time in each octave; linear:
    φ(t) = 2π (f1 t + (f2 − f1) t² / 2T).  Both start at φ = 0 (x = 0, moving up).

    Examples
    --------
    >>> d = sweep_drive(5.0, 50.0, 1e-3, 10.0)
    >>> len(d.t), d.metadata["band"]
    (50001, '5..50 Hz')
    """
    f1 = check_positive(f1, "f1", "Hz")
    f2 = check_positive(f2, "f2", "Hz")
    if f1 == f2:
        raise InputError(f"f1 = f2 = {f1:g} Hz: a sweep needs two frequencies (this is one sine)")
    x_m = check_positive(amplitude_m, "amplitude_m", "m")
    fs = check_positive(sample_rate_hz, "sample_rate_hz", "Hz")
    check_positive(duration_s, "duration_s", "s")
    check_samples(fs, max(f1, f2), duration_s * fs, "sample_rate_hz", "duration_s")
    t = _samples(duration_s, fs)
    T = float(t[-1])  # the duration as sampled
    if linear:
        phase = 2 * np.pi * (f1 * t + (f2 - f1) * t**2 / (2 * T))
    else:
        rate = math.log(f2 / f1)
        phase = 2 * np.pi * f1 * T / rate * np.expm1(t / T * rate)
    how = "linear" if linear else "exponential"
    text = f"sweep {f1:g}-{f2:g} Hz {how}, amplitude {x_m * 1e3:g} mm, duration {T:g} s"
    return _drive(t, x_m * np.sin(phase), text, min(f1, f2), max(f1, f2))


def multisine_lines(band_hz: tuple[float, float], lines: int, period_s: float) -> np.ndarray:
    """The multisine's line numbers m (its frequencies are m / period) inside the band.

    Every grid line m / period with lo ≤ m / period ≤ hi counts (m_lo .. m_hi).  When more
    fit than ``lines`` (N), the N are equally spaced, a whole stride s = ⌊(m_hi − m_lo) /
    (N − 1)⌋ grid steps apart, and centred in the band (m_j = m_lo + ⌊(m_hi − m_lo −
    s (N − 1)) / 2⌋ + s j; one line: the middle one).  Equal spacing keeps Schroeder's low
    crest factor: 20 lines in 5–50 Hz on a 1 Hz grid peak at 1.92 × the rms (lines 8, 10,
    .., 46 Hz), against 3.02 when both ends are kept and the spacing alternates 2 and 3 Hz.

    Raises
    ------
    InputError
        Saying how many lines fit when the band holds fewer than ``lines``.
    """
    lo, hi = (check_positive(v, "band_hz", "Hz") for v in band_hz)
    if not hi > lo:
        raise InputError(f"band {lo:g}:{hi:g} Hz: expected LO < HI")
    if lines < 1:
        raise InputError(f"lines: expected at least 1, got {lines}")
    # a line exactly on an edge counts although lo * period may come out 1e-15 above it
    m_lo = math.ceil(lo * period_s * (1 - _WHOLE_RTOL))
    m_hi = math.floor(hi * period_s * (1 + _WHOLE_RTOL))
    fit = max(m_hi - m_lo + 1, 0)
    if fit < lines:
        raise InputError(
            f"the band {lo:g}-{hi:g} Hz holds {fit} line{'s' if fit != 1 else ''} of the grid "
            f"k/period ({1 / period_s:g} Hz apart), {lines} asked: widen the band, lengthen "
            "the period or take fewer lines"
        )
    stride = (m_hi - m_lo) // (lines - 1) if lines > 1 else 0
    start = m_lo + (m_hi - m_lo - stride * (lines - 1)) // 2
    return start + stride * np.arange(lines)


def multisine_drive(
    band_hz: tuple[float, float],
    lines: int,
    rms_m: float,
    period_s: float,
    periods: int = 1,
    sample_rate_hz: float = DEFAULT_SAMPLE_RATE_HZ,
) -> TimeHistory:
    """A periodic multisine: N equal lines on the grid k / period, Schroeder phases.

    Parameters
    ----------
    band_hz : (float, float)
        Lowest and highest frequency a line may have (both included) [Hz].
    lines : int
        N, the number of lines (:func:`multisine_lines` chooses them: equally spaced,
        centred in the band).
    rms_m : float
        rms of x over a period [m].
    period_s : float
        The period P, a whole number of samples [s].
    periods : int, default 1
        K, the periods the drive repeats.
    sample_rate_hz : float, default 5000
        Samples per second, at least 2.5 × the band's top [Hz].

    Returns
    -------
    TimeHistory
        ``K P fs`` samples at ``t = n / fs`` (the last one step before K P, so that the drive
        repeats exactly), excitation ``drive``; ``band`` its lowest and highest line.

    Notes
    -----
    x(t) = A Σ_k cos(2π m_k t / P + φ_k), φ_k = −π k (k − 1) / N for k = 1..N (Schroeder,
    1970: a low crest factor), A = rms √(2 / N); the samples of one period have exactly that
    rms (the lines are orthogonal over a whole period below Nyquist).  Made by an inverse FFT
    of one period, then repeated.

    References
    ----------
    M. R. Schroeder, "Synthesis of low-peak-factor signals and binary sequences with low
    autocorrelation", IEEE Trans. Inf. Theory 16 (1970) 85–89.

    Examples
    --------
    >>> d = multisine_drive((5.0, 50.0), 10, 0.5e-3, 1.0, periods=2)
    >>> len(d.t), d.metadata["band"]
    (10000, '5..50 Hz')
    """
    fs = check_positive(sample_rate_hz, "sample_rate_hz", "Hz")
    period = check_positive(period_s, "period_s", "s")
    rms = check_positive(rms_m, "rms_m", "m")
    if int(periods) != periods or periods < 1:
        raise InputError(f"periods: expected a whole number ≥ 1, got {periods!r}")
    n = check_period(period, fs, "period_s", "sample_rate_hz")
    check_samples(fs, float(max(band_hz)), n * periods, "sample_rate_hz", "periods")
    m = multisine_lines(band_hz, lines, period)
    k = np.arange(1, lines + 1)
    phases = -np.pi * k * (k - 1) / lines
    a = rms * math.sqrt(2.0 / lines)
    spectrum = np.zeros(n // 2 + 1, dtype=complex)
    spectrum[m] = a * n / 2 * np.exp(1j * phases)
    x = np.tile(np.fft.irfft(spectrum, n), int(periods))
    t = np.arange(x.size) / fs
    f = m / period
    text = (
        f"multisine {lines} lines {f[0]:.10g}-{f[-1]:.10g} Hz (band {min(band_hz):g}-"
        f"{max(band_hz):g} Hz, grid {1 / period:g} Hz), Schroeder phases, rms {rms * 1e3:g} mm, "
        f"period {period:g} s × {int(periods)}"
    )
    return _drive(t, x, text, float(f[0]), float(f[-1]))


def twotone_drive(
    frequencies_hz: Sequence[float],
    amplitudes_m: Sequence[float],
    duration_s: float,
    sample_rate_hz: float = DEFAULT_SAMPLE_RATE_HZ,
) -> TimeHistory:
    """Two tones x = X1 sin 2π f1 t + X2 sin 2π f2 t (a large slow stroke, a small fast one).

    Parameters
    ----------
    frequencies_hz : (float, float)
        f1, f2, distinct [Hz].
    amplitudes_m : (float, float)
        X1, X2 (peak) [m].
    duration_s : float
        Length T, rounded to a whole number of samples [s].
    sample_rate_hz : float, default 5000
        Samples per second, at least 2.5 × max(f1, f2) [Hz].

    Returns
    -------
    TimeHistory
        ``round(T fs) + 1`` samples at ``t = n / fs`` (the last at T), excitation ``drive``.

    Notes
    -----
    The composite excitation of Colgate et al. (1995): the mount's response to the small
    tone depends on where the large stroke holds it.

    Examples
    --------
    >>> d = twotone_drive((2.0, 40.0), (3e-3, 0.1e-3), 5.0)
    >>> d.metadata["band"]
    '2..40 Hz'
    """
    if len(frequencies_hz) != 2 or len(amplitudes_m) != 2:
        raise InputError("two frequencies and two amplitudes are needed")
    f1, f2 = (check_positive(v, "frequencies_hz", "Hz") for v in frequencies_hz)
    x1, x2 = (check_positive(v, "amplitudes_m", "m") for v in amplitudes_m)
    if f1 == f2:
        raise InputError(f"f1 = f2 = {f1:g} Hz: two tones need two frequencies")
    fs = check_positive(sample_rate_hz, "sample_rate_hz", "Hz")
    check_positive(duration_s, "duration_s", "s")
    check_samples(fs, max(f1, f2), duration_s * fs, "sample_rate_hz", "duration_s")
    t = _samples(duration_s, fs)
    x = x1 * np.sin(2 * np.pi * f1 * t) + x2 * np.sin(2 * np.pi * f2 * t)
    text = (
        f"twotone {f1:g} Hz {x1 * 1e3:g} mm + {f2:g} Hz {x2 * 1e3:g} mm, "
        f"duration {float(t[-1]):g} s"
    )
    return _drive(t, x, text, min(f1, f2), max(f1, f2))
