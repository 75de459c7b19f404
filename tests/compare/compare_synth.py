"""Synthetic time histories with known harmonics, for the comparator tests (no simulator).

x(t) = X sin(ωt + θ) and F_T(t) = F0 + Σ_m F̂_m sin(m(ωt + θ) + φ_m): so φ_m is the phase lead
of harmonic m over x, and K = F̂_1/X, φ_K = φ_1 by construction (Eqs. 27 and 34).
"""

from __future__ import annotations

import numpy as np

from hydromount.datasets.timehistory import TimeHistory

F_HZ = 10.0
X_M = 0.5e-3
#: (m, F̂_m [N], φ_m [rad]): a mount-like force, 300 N at 35° lead, 8 % second, 4 % third.
HARMONICS = ((1, 300.0, np.radians(35.0)), (2, 24.0, 0.7), (3, 12.0, -1.1))
#: p1 = 101.3 kPa + Σ: a pressure lagging x (upward x lowers p1).
P1_HARMONICS = ((1, 30e3, np.radians(-150.0)), (2, 4e3, 0.3))
P1_MEAN_PA = 101.3e3


def force(psi: np.ndarray, harmonics=HARMONICS, mean: float = 0.0) -> np.ndarray:
    """F0 + Σ F̂_m sin(m ψ + φ_m) at the x-phases ψ [N]."""
    return mean + sum(a * np.sin(m * psi + ph) for m, a, ph in harmonics)


def record(
    *,
    frequency_hz: float = F_HZ,
    amplitude_m: float = X_M,
    cycles: float = 5.0,
    samples_per_cycle: float = 200.0,
    start_phase: float = 0.0,
    t_start: float = 0.0,
    harmonics=HARMONICS,
    mean_n: float = 0.0,
    with_p1: bool = True,
    metadata_hz: float | None = None,
    source: str = "measured",
) -> TimeHistory:
    """A steady record of ``cycles`` cycles (need not be whole) sampled uniformly."""
    fs = samples_per_cycle * frequency_hz
    n = round(cycles * samples_per_cycle)
    t = t_start + np.arange(n) / fs
    psi = 2 * np.pi * frequency_hz * (t - t_start) + start_phase
    signals = {}
    if with_p1:
        signals["p1"] = force(psi, P1_HARMONICS, P1_MEAN_PA)
    return TimeHistory(
        t=t,
        x=amplitude_m * np.sin(psi),
        F_T=force(psi, harmonics, mean_n),
        frequency_hz=metadata_hz or frequency_hz,
        amplitude_m=amplitude_m,
        signals=signals,
        source=source,
    )


def assert_errors_300_35_vs_360_40(d: dict) -> None:
    """The errors of ``compare --json`` between the measured HARMONICS (300 N at 35°, 24 N and
    12 N) and a prediction of 360 N at 40°, 12 N and 12 N, in closed form (exact data: 1e-9):
    K +20 %, φ +5°, the energy loss angle +5°, the harmonic ratios 12/24 and 12/12, and the
    loop area error from W = π F̂_1 X sin φ_1."""
    from numpy.testing import assert_allclose

    assert_allclose(d["K_error_percent"], 20.0, rtol=1e-9)
    assert_allclose(d["phi_error_deg"], 5.0, rtol=1e-9)
    assert_allclose(d["loss_angle_energy_error_deg"], 5.0, rtol=1e-9)
    assert_allclose(d["harmonic_ratio_2"], 0.5, rtol=1e-9)
    assert_allclose(d["harmonic_ratio_3"], 1.0, rtol=1e-9)
    w_m = np.pi * 300 * X_M * np.sin(np.radians(35.0))
    w_p = np.pi * 360 * X_M * np.sin(np.radians(40.0))
    assert_allclose(d["loop_area_error_percent"], 100 * (w_p / w_m - 1), rtol=1e-9)
