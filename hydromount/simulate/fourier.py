"""The Fourier filter (Eqs. 27–32): mean, harmonic amplitudes and phase leads of a signal.

One implementation serves the simulator and the comparator.  It fits
y(t) ≈ y0 + Σ_m [a_m sin(mωt) + b_m cos(mωt)] by linear least squares, which for samples that
cover whole cycles uniformly is exactly the paper's filter (the coincident and quadrature
components P_m = a_m/2, Q_m = b_m/2 of Eqs. 29–30), and which stays unbiased for records that
are not a whole number of cycles or not uniformly sampled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Harmonics", "fourier_filter"]


@dataclass(frozen=True)
class Harmonics:
    """Mean and harmonics of a periodic signal, with reference to sin(ωt).

    Attributes
    ----------
    mean : float
        y0, the mean value (F_T0 of Eq. 28) [unit of y].
    amplitude : numpy.ndarray
        ŷ_m for m = 1..M (Eq. 31) [unit of y].
    phase : numpy.ndarray
        φ_m, phase lead of harmonic m over sin(mωt) (Eq. 32), in (−π, π] [rad].
    frequency_hz : float
        The fundamental frequency used [Hz].
    """

    mean: float
    amplitude: np.ndarray
    phase: np.ndarray
    frequency_hz: float

    @property
    def coincident(self) -> np.ndarray:
        """P_m = ŷ_m cos φ_m / 2 (Eq. 29)."""
        return self.amplitude * np.cos(self.phase) / 2.0

    @property
    def quadrature(self) -> np.ndarray:
        """Q_m = ŷ_m sin φ_m / 2 (Eq. 30)."""
        return self.amplitude * np.sin(self.phase) / 2.0

    def complex(self, m: int = 1) -> complex:
        """ŷ_m e^{jφ_m}, the complex amplitude of harmonic m (m ≥ 1)."""
        return complex(self.amplitude[m - 1] * np.exp(1j * self.phase[m - 1]))


def fourier_filter(
    t_s: ArrayLike, y: ArrayLike, frequency_hz: float, harmonics: int = 5, t0_s: float = 0.0
) -> Harmonics:
    """Mean, amplitudes and phase leads of harmonics 1..M of ``y`` (Eqs. 27–32).

    Parameters
    ----------
    t_s : array_like
        Sample times [s]; any spacing.
    y : array_like
        Signal samples.
    frequency_hz : float
        Fundamental frequency f = ω/2π [Hz].
    harmonics : int, optional
        Highest harmonic M, default 5.
    t0_s : float, optional
        Time origin of the reference sin(ω(t − t0)), default 0 [s].

    Returns
    -------
    Harmonics

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 400, endpoint=False)
    >>> h = fourier_filter(t, 2.0 + 3.0 * np.sin(2 * np.pi * 5 * t + 0.4), 5.0, harmonics=2)
    >>> round(h.mean, 9), round(float(h.amplitude[0]), 9), round(float(h.phase[0]), 9)
    (2.0, 3.0, 0.4)
    """
    t = np.asarray(t_s, dtype=float) - t0_s
    yy = np.asarray(y, dtype=float)
    if t.shape != yy.shape or t.ndim != 1:
        raise ValueError(f"t and y must be 1-D of equal length, got {t.shape} and {yy.shape}")
    if len(t) < 2 * harmonics + 1:
        raise ValueError(f"{len(t)} samples cannot resolve {harmonics} harmonics")
    w = 2.0 * np.pi * frequency_hz
    m = np.arange(1, harmonics + 1)
    arg = np.outer(t, m) * w
    basis = np.column_stack([np.ones_like(t), np.sin(arg), np.cos(arg)])
    coef, *_ = np.linalg.lstsq(basis, yy, rcond=None)
    a = coef[1 : harmonics + 1]
    b = coef[harmonics + 1 :]
    return Harmonics(
        mean=float(coef[0]),
        amplitude=np.hypot(a, b),
        phase=np.arctan2(b, a),
        frequency_hz=float(frequency_hz),
    )
