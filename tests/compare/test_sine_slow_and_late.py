"""fit_sine on a slow sine (0.1 Hz: ω = 0.63 rad/s, below 1) and on one that starts late
(t from 100 s): exact data, so f, X, θ and the offset come back to 1e-9 (rounding and the
fit's xtol 1e-12), with ω positive and θ referred to t = 0."""

import numpy as np
import pytest

from hydromount.compare.sine import fit_sine


@pytest.mark.parametrize("t0", [0.0, 100.0])
def test_slow_sine(t0):
    t = t0 + np.linspace(0.0, 20.0, 2001)
    fit = fit_sine(t, 2e-4 + 5e-4 * np.sin(2 * np.pi * 0.1 * t + 0.4), 0.1)
    assert fit.frequency_hz == pytest.approx(0.1, rel=1e-9)
    assert fit.amplitude_m == pytest.approx(5e-4, rel=1e-9)
    assert fit.phase_rad == pytest.approx(0.4, abs=1e-9)
    assert fit.offset_m == pytest.approx(2e-4, rel=1e-9)
