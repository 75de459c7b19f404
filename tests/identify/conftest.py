"""Synthetic rig measurements of a mount with known V̄_air, b_r, k_r (for the dynamic-fit tests).

The truth is the paper's code N set with other trapped air, rubber damping and stiffness than
the built-in start (0.025 cc, 0 N s/m, 2e5 N/m); the records carry the rig's sensor noise
(x 2 µm, F_T 2 N, p1 200 Pa, 1 σ) and F_T has no DC, as a piezoelectric transducer gives it.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydromount.datasets import builtin_params
from hydromount.datasets.sweepfile import SweepData
from hydromount.datasets.synthetic.timehistory import as_measured

#: The known truth, and tests at frequencies and amplitudes on both sides of the track resonance.
TRUTH = {
    "upper_chamber.trapped_air_cc": 0.034,
    "rubber.damping_N_s_m": 120.0,
    "rubber.stiffness_N_m": 2.15e5,
}
FREE = list(TRUTH)
#: p1 stays above ~20 kPa absolute in these tests: closer to vacuum the trapped-air edges are so
#: sharp that the comparator's 512-sample prediction errs by more than the noise (see
#: hydromount.identify.dynamic.evaluate.predict).
TESTS = [(7.0, 0.5), (10.0, 0.5), (12.0, 0.3), (5.0, 1.0)]
SPECTRUM_FREQUENCIES_HZ = np.array([4.0, 8.0, 12.0, 16.0, 20.0, 30.0])
SPECTRUM_AMPLITUDES_M = np.array([0.5e-3, 1.0e-3])
K_NOISE, PHI_NOISE_DEG = 0.01, 0.3


@pytest.fixture(scope="session")
def truth() -> dict[str, float]:
    """The true values of the free parameters (dotted name → value)."""
    return dict(TRUTH)


@pytest.fixture(scope="session")
def true_mount():
    return builtin_params("kim-singh-1993-N").with_values(TRUTH)


@pytest.fixture(scope="session")
def measured_histories(true_mount):
    """Four rig records, 3.3 cycles each at 2048 Hz, made as scripts/make_sample_data.py makes
    the shipped ones (clean cycles of the simulator's 512 samples, resampled in phase), with
    the shipped records' sensor noise."""
    from hydromount.simulate import steady_state

    out = []
    for i, (f, x_mm) in enumerate(TESTS):
        clean = steady_state(true_mount, f, x_mm * 1e-3)
        out.append(
            as_measured(
                clean.to_timehistory(),
                cycles=3.3,
                sample_rate_hz=2048.0,
                start_phase_rad=0.4 + 1.1 * i,
                seed=500 + i,
            )
        )
    return out


@pytest.fixture(scope="session")
def measured_spectrum(true_mount):
    """K, φ_K at 6 frequencies × 2 amplitudes, read to 1 % and 0.3° (1 σ)."""
    from hydromount.simulate import sweep

    v = sweep(true_mount, SPECTRUM_FREQUENCIES_HZ, SPECTRUM_AMPLITUDES_M).values
    rng = np.random.default_rng(77)
    n = len(v["K"])
    values = {
        "frequency": v["frequency"],
        "amplitude": v["amplitude"],
        "K": v["K"] * (1.0 + K_NOISE * rng.standard_normal(n)),
        "phi_K": v["phi_K"] + np.radians(PHI_NOISE_DEG) * rng.standard_normal(n),
    }
    return SweepData(values, {"source": "measured"}, None)
