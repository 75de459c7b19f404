"""The least-squares Fourier filter (Eqs. 27–32) on its edges: the fewest samples that resolve M
harmonics, input checks, and the complex amplitude of each harmonic."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.simulate import fourier_filter

AMP = np.array([3.0, 0.7, 0.4, 0.25, 0.1])
PHASE = np.array([0.4, -2.0, 1.1, 3.0, -0.3])


def _signal(t, f=12.5, mean=1.5):
    terms = enumerate(zip(AMP, PHASE, strict=True))
    return mean + sum(a * np.sin((m + 1) * 2 * np.pi * f * t + p) for m, (a, p) in terms)


def test_default_is_five_harmonics_and_2m_plus_1_samples_suffice():
    """2M + 1 = 11 uniform samples of one cycle determine the mean and 5 harmonics exactly
    (a square, well-conditioned system: 1e-12 is rounding); 10 samples cannot."""
    f = 12.5
    t = np.arange(11) / (11 * f)
    h = fourier_filter(t, _signal(t), f)
    assert len(h.amplitude) == len(h.phase) == 5
    assert h.frequency_hz == 12.5
    assert type(h.frequency_hz) is float
    assert_allclose(h.mean, 1.5, atol=1e-12)
    assert_allclose(h.amplitude, AMP, atol=1e-12)
    assert_allclose(h.phase, PHASE, atol=1e-11)
    with pytest.raises(ValueError, match="10 samples cannot resolve 5 harmonics"):
        fourier_filter(t[:10], _signal(t[:10]), f)


def test_complex_amplitude_of_each_harmonic():
    """ŷ_m e^{jφ_m}, m = 1 by default (the amplitudes and phases differ per harmonic, so an
    index slip cannot pass)."""
    f = 12.5
    t = np.linspace(0, 2 / f, 400, endpoint=False)
    h = fourier_filter(t, _signal(t), f)
    assert_allclose(h.complex(), AMP[0] * np.exp(1j * PHASE[0]), rtol=1e-12)
    for m in range(1, 6):
        assert_allclose(h.complex(m), AMP[m - 1] * np.exp(1j * PHASE[m - 1]), rtol=1e-12)


def test_bad_input_is_refused():
    t = np.linspace(0, 1, 50)
    with pytest.raises(ValueError, match=r"1-D of equal length, got \(50,\) and \(49,\)"):
        fourier_filter(t, t[:-1], 1.0)
    with pytest.raises(ValueError, match=r"1-D of equal length, got \(5, 10\) and \(5, 10\)"):
        fourier_filter(t.reshape(5, 10), t.reshape(5, 10), 1.0)
