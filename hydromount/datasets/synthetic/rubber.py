"""Synthetic rubber (top element, no fluid) dynamic tests with known truth.

True element: k_r(f) = k0 (1 + slope · ln(f / 1 Hz)) [N/m] and a constant b_r [N s/m] (a
Voigt element whose stiffness grows slowly with frequency, as filled rubbers do).  The test reads
either k_r and b_r, or the complex stiffness K = |k_r + i ω b_r| and its loss angle φ, each with
seeded relative noise.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..atomic import atomic_write

__all__ = ["rubber_truth", "write_rubber_csv"]


def rubber_truth(
    frequency_hz: np.ndarray, k0_N_m: float = 2.0e5, slope: float = 0.02, b_N_s_m: float = 150.0
) -> tuple[np.ndarray, np.ndarray]:
    """The true k_r(f) [N/m] and b_r(f) [N s/m] at the given frequencies [Hz]."""
    f = np.asarray(frequency_hz, dtype=float)
    return k0_N_m * (1.0 + slope * np.log(f)), np.full_like(f, b_N_s_m)


def write_rubber_csv(
    path: str | Path,
    frequency_hz: np.ndarray | None = None,
    *,
    form: str = "K, phi",
    k0_N_m: float = 2.0e5,
    slope: float = 0.02,
    b_N_s_m: float = 150.0,
    noise_rel: float = 0.0,
    piston_area_m2: float | None = 5.027e-3,
    seed: int = 0,
) -> Path:
    """Write a synthetic ``rubber`` CSV, marked ``# synthetic: true`` with its truth.

    Parameters
    ----------
    frequency_hz : numpy.ndarray, optional
        Test frequencies, default 1, 2, 5, 10, 20, 50 Hz [Hz].
    form : {"K, phi", "k_r, b_r"}
        Columns written: ``K [N/mm]``, ``phi [deg]`` or ``k_r [N/mm]``, ``b_r [N*s/m]``.
    noise_rel : float
        Relative standard deviation of each reading (K and φ, or k_r and b_r) [-].
    piston_area_m2 : float or None
        A_p written as ``# piston_area`` (None: no such line) [m^2].
    """
    f = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 50.0]) if frequency_hz is None else frequency_hz
    f = np.asarray(f, dtype=float)
    k, b = rubber_truth(f, k0_N_m, slope, b_N_s_m)
    rng = np.random.default_rng(seed)
    e1, e2 = 1.0 + noise_rel * rng.standard_normal((2, len(f)))
    if form == "K, phi":
        omega = 2.0 * math.pi * f
        cols = ("K [N/mm]", "phi [deg]")
        a = np.hypot(k, omega * b) / 1e3 * e1
        c = np.degrees(np.arctan2(omega * b, k)) * e2
    elif form == "k_r, b_r":
        cols = ("k_r [N/mm]", "b_r [N*s/m]")
        a, c = k / 1e3 * e1, b * e2
    else:
        raise ValueError(f"unknown form {form!r}: expected 'K, phi' or 'k_r, b_r'")
    p = Path(path)
    with atomic_write(p) as fh:
        fh.write("# hydromount: rubber\n")
        if piston_area_m2 is not None:
            fh.write(f"# piston_area: {piston_area_m2:.10g} m^2\n")
        fh.write("# synthetic: true\n")
        fh.write(
            f"# true_law: k_r = {k0_N_m:g} N/m * (1 + {slope:g} ln(f/Hz)), "
            f"b_r = {b_N_s_m:g} N s/m\n"
        )
        fh.write(f"# noise: noise_rel = {noise_rel:g}, seed = {seed}\n")
        fh.write(f"frequency [Hz],{cols[0]},{cols[1]}\n")
        for row in zip(f, a, c, strict=True):
            fh.write(",".join(f"{v:.12g}" for v in row) + "\n")
    return p
