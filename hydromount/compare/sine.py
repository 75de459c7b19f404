"""Least-squares sine fit of the excitation x(t): frequency, amplitude, phase and offset.

x(t) ≈ x0 + X sin(ωt + θ) is fitted with ω free (nonlinear least squares,
:func:`scipy.optimize.least_squares`), seeded from the metadata frequency and, as a second
seed, from the peak of the zero-padded spectrum; the better of the two fits is kept.  The second
seed matters for long records: their residual, as a function of ω, has side lobes about
1/(number of cycles) apart, so a metadata frequency that is off by a percent can sit in a side
lobe of a 100-cycle record.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

__all__ = ["SineFit", "fit_sine"]


@dataclass(frozen=True)
class SineFit:
    """x(t) ≈ offset + amplitude · sin(ω t + phase), with ω = 2π frequency.

    Attributes
    ----------
    frequency_hz : float
        Fitted frequency f = ω/2π [Hz].
    amplitude_m : float
        Fitted amplitude X (peak, SAE J1085) [m].
    phase_rad : float
        θ, the phase of x at t = 0 [rad].
    offset_m : float
        x0, the mean of x [m].
    residual_rms_m : float
        rms(x − fit) [m].
    """

    frequency_hz: float
    amplitude_m: float
    phase_rad: float
    offset_m: float
    residual_rms_m: float

    @property
    def omega(self) -> float:
        """ω [rad/s]."""
        return 2.0 * np.pi * self.frequency_hz

    @property
    def relative_residual(self) -> float:
        """rms(x − fit) / rms(fitted sine) = rms residual / (X/√2) [-] (inf for X = 0)."""
        if not self.amplitude_m > 0:
            return float("inf")
        return self.residual_rms_m / (self.amplitude_m / np.sqrt(2.0))

    @property
    def t0_s(self) -> float:
        """The time origin of the reference sin(ω(t − t0)) that x follows: t0 = −θ/ω [s]."""
        return -self.phase_rad / self.omega

    def phase_at(self, t_s: np.ndarray) -> np.ndarray:
        """ψ(t) = ωt + θ, the phase of x at the times t [rad] (not wrapped)."""
        return self.omega * np.asarray(t_s, dtype=float) + self.phase_rad

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        """The fitted sine at the times t [m]."""
        return self.offset_m + self.amplitude_m * np.sin(self.phase_at(t_s))


def _spectral_seed(t: np.ndarray, x: np.ndarray) -> float | None:
    """Frequency of the spectral peak of x (resampled uniformly, zero-padded 8x) [Hz]."""
    n = len(t)
    span = t[-1] - t[0]
    if n < 8 or span <= 0:
        return None
    tu = np.linspace(t[0], t[-1], n)
    xu = np.interp(tu, t, x) - np.mean(x)
    # 8x zero padding, but at most 2^21 points: the seed only has to land in the right basin
    # of the fit (a long record's bin, 1/span, is already fine; an 8M-point FFT costs seconds)
    nfft = max(int(2 ** np.ceil(np.log2(n))), min(8 * int(2 ** np.ceil(np.log2(n))), 1 << 21))
    spec = np.abs(np.fft.rfft(xu * np.hanning(n), nfft))
    freqs = np.fft.rfftfreq(nfft, d=tu[1] - tu[0])
    k = int(np.argmax(spec[1:])) + 1
    return float(freqs[k])


def _fit_from(tc: np.ndarray, xn: np.ndarray, w0: float):
    """One nonlinear fit of c + a sin(w tc) + b cos(w tc) to xn, seeded at w0."""
    s, c = np.sin(w0 * tc), np.cos(w0 * tc)
    lin, *_ = np.linalg.lstsq(np.column_stack([np.ones_like(tc), s, c]), xn, rcond=None)

    def resid(p):
        w, c0, a, b = p
        return c0 + a * np.sin(w * tc) + b * np.cos(w * tc) - xn

    def jac(p):
        w, _c0, a, b = p
        sw, cw = np.sin(w * tc), np.cos(w * tc)
        return np.column_stack([tc * (a * cw - b * sw), np.ones_like(tc), sw, cw])

    p0 = np.array([w0, lin[0], lin[1], lin[2]])
    return least_squares(resid, p0, jac=jac, method="lm", xtol=1e-12, ftol=1e-12)


def fit_sine(t_s: np.ndarray, x: np.ndarray, frequency_hz: float) -> SineFit:
    """Fit x(t) ≈ x0 + X sin(ωt + θ) by nonlinear least squares in ω, X, θ, x0.

    Parameters
    ----------
    t_s : numpy.ndarray
        Sample times, increasing; any spacing [s].
    x : numpy.ndarray
        Displacement samples [m].
    frequency_hz : float
        Seed frequency, normally the metadata frequency [Hz].

    Returns
    -------
    SineFit

    Examples
    --------
    >>> t = np.linspace(0.0, 0.37, 500)
    >>> fit = fit_sine(t, 1e-3 + 5e-4 * np.sin(2 * np.pi * 10.1 * t + 0.3), 10.0)
    >>> round(fit.frequency_hz, 9), round(fit.amplitude_m * 1e3, 9), round(fit.phase_rad, 9)
    (10.1, 0.5, 0.3)
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x, dtype=float)
    t_mid = 0.5 * (t[0] + t[-1])
    tc = t - t_mid
    scale = float(np.std(x)) or 1.0
    xn = (x - np.mean(x)) / scale
    seeds = [2.0 * np.pi * frequency_hz]
    spectral = _spectral_seed(t, x)
    span = float(t[-1] - t[0])
    # a spectral peak within a bin (1/span) of the given seed starts the fit in the same basin
    if spectral is not None and spectral > 0 and abs(spectral - frequency_hz) * span > 0.5:
        seeds.append(2.0 * np.pi * spectral)
    best = min((_fit_from(tc, xn, w0) for w0 in seeds), key=lambda r: r.cost)
    w, c0, a, b = best.x
    if w < 0:  # sin(−wt) = −sin(wt): keep ω positive
        w, a = -w, -a
    amp = float(np.hypot(a, b)) * scale
    beta = float(np.arctan2(b, a))
    phase = float(np.angle(np.exp(1j * (beta - w * t_mid))))
    rms = float(np.sqrt(np.mean(best.fun**2))) * scale
    return SineFit(
        frequency_hz=float(w / (2.0 * np.pi)),
        amplitude_m=amp,
        phase_rad=phase,
        offset_m=float(np.mean(x) + c0 * scale),
        residual_rms_m=rms,
    )
