"""The sine fit of x(t) against signals of known frequency, amplitude, phase and offset.

x = x0 + X sin(ωt + θ) is recovered to rounding when it is exact; the fit's own figures
(ω, t0, ψ(t), the fitted curve, the residual) obey their definitions; the sign of ω is
normalised; the spectral seed lands in the right bin.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare.sine import SineFit, _fit_from, _spectral_seed, fit_sine


def _sine(t, f=12.3, amp=0.7e-3, phase=-2.4, offset=3.1e-3):
    return offset + amp * np.sin(2 * np.pi * f * t + phase)


def test_exact_sine_is_recovered_with_its_phase_and_offset():
    """A pure sine with an offset, sampled unevenly over 4.3 cycles starting at t = 0.8 s:
    f, X, θ (the phase at t = 0, wrapped to (−π, π]), x0 to 1e-9 (the fit's xtol/ftol of 1e-12
    on exact data leave rounding only), residual ≈ 0."""
    rng = np.random.default_rng(3)
    t = 0.8 + np.sort(rng.uniform(0.0, 4.3 / 12.3, 400))
    fit = fit_sine(t, _sine(t), 12.0)  # seed 2.4 % off
    assert_allclose(fit.frequency_hz, 12.3, rtol=1e-9)
    assert_allclose(fit.amplitude_m, 0.7e-3, rtol=1e-9)
    assert_allclose(fit.phase_rad, -2.4, atol=1e-8)  # θ referred to t = 0, not to t[0]
    assert_allclose(fit.offset_m, 3.1e-3, rtol=1e-9)
    assert fit.residual_rms_m < 1e-12
    # its derived figures, by definition
    assert_allclose(fit.omega, 2 * np.pi * 12.3, rtol=1e-9)
    assert_allclose(fit.t0_s, 2.4 / (2 * np.pi * 12.3), rtol=1e-8)  # t0 = −θ/ω
    assert_allclose(fit.phase_at(t), 2 * np.pi * 12.3 * t - 2.4, rtol=1e-9)
    assert_allclose(fit(t), _sine(t), atol=1e-12)  # 1e-9 of X
    # sin(ω(t − t0)) is the reference x follows
    assert_allclose(np.sin(fit.omega * (t - fit.t0_s)), np.sin(fit.phase_at(t)), atol=1e-9)


def test_phase_at_accepts_lists_and_scalars():
    """ψ(t) = ωt + θ for any array-like t (a list is converted, a scalar gives a scalar)."""
    fit = SineFit(2.0, 1.0, 0.5, 0.0, 0.0)
    assert_allclose(fit.phase_at([0.0, 0.25]), [0.5, 0.5 + np.pi], rtol=1e-15)
    assert_allclose(fit.phase_at(0.125), 0.5 + np.pi / 2, rtol=1e-15)
    assert_allclose(fit([0.125]), [np.cos(0.5)], rtol=1e-15)  # 0 + 1 · sin(π/2 + 0.5)
    assert_allclose(SineFit(2.0, 2.0, 0.0, 1.0, 0.0)(0.125), 3.0, rtol=1e-15)  # 1 + 2 sin(π/2)


def test_residual_is_the_rms_of_the_misfit_and_relative_to_x_over_root_2():
    """x = sine + a 3 % third harmonic: the residual reported is rms(x − fit(t)) of the fit's
    own curve (definition), and relative_residual = rms / (X/√2) ≈ 0.03 (the third harmonic
    is orthogonal to the first over whole cycles; the free ω moves it by O(1e-4))."""
    t = np.arange(1000) / 1000 * (5 / 12.3)  # 5 whole cycles
    x = _sine(t) + 0.03 * 0.7e-3 * np.sin(3 * (2 * np.pi * 12.3 * t - 2.4) + 0.4)
    fit = fit_sine(t, x, 12.3)
    rms = np.sqrt(np.mean((x - fit(t)) ** 2))
    assert_allclose(fit.residual_rms_m, rms, rtol=1e-9)  # the same quantity computed again
    assert_allclose(fit.relative_residual, rms / (fit.amplitude_m / np.sqrt(2)), rtol=1e-12)
    assert_allclose(fit.relative_residual, 0.03, rtol=1e-2)
    assert_allclose(fit.amplitude_m, 0.7e-3, rtol=1e-3)


def test_zero_amplitude_has_an_infinite_relative_residual():
    """X = 0: no sine to be relative to (inf, so "x is not sinusoidal" catches a flat x)."""
    assert SineFit(10.0, 0.0, 0.0, 0.0, 1e-6).relative_residual == float("inf")
    assert SineFit(10.0, 0.0, 0.0, 0.0, 0.0).relative_residual == float("inf")
    assert_allclose(SineFit(10.0, 2.0, 0.0, 0.0, 1.0).relative_residual, np.sqrt(2) / 2)


def test_negative_seed_gives_a_positive_frequency():
    """Seeded at −f (7 samples: no spectral seed), the fit converges to −ω; sin(−ωt + β) with
    amplitude −a is the same curve, reported with ω > 0, X > 0 and the phase that reproduces
    x (1e-9: exact data)."""
    t = np.linspace(0.0, 0.09, 7)
    x = _sine(t, f=10.0, amp=0.5e-3, phase=0.9, offset=0.0)
    fit = fit_sine(t, x, -10.0)
    assert_allclose(fit.frequency_hz, 10.0, rtol=1e-9)
    assert_allclose(fit.amplitude_m, 0.5e-3, rtol=1e-9)
    assert_allclose(fit.phase_rad, 0.9, atol=1e-9)
    assert_allclose(fit(t), x, atol=1e-12)


def test_constant_x_does_not_divide_by_zero():
    """std(x) = 0: the fit scales by 1 instead, finds X ≈ 0 and the offset x0 = the constant
    (its residual 0): relative_residual is then inf or huge, never NaN."""
    t = np.linspace(0.0, 1.0, 50)
    fit = fit_sine(t, np.full(50, 2e-3), 5.0)
    assert_allclose(fit.offset_m, 2e-3, rtol=1e-9)
    assert fit.amplitude_m < 1e-12
    assert fit.residual_rms_m < 1e-12
    assert not np.isnan(fit.relative_residual)


@pytest.mark.parametrize("n", [1500, 2000, 5000, 262145])
def test_spectral_seed_is_the_padded_grid_point_nearest_the_true_frequency(n):
    """A sine at 7.7 Hz with an offset of 20 X, over 30.3 cycles unevenly sampled from
    t = 1.5 s: the peak of the zero-padded Hann spectrum is the grid point k/(nfft Δt) nearest
    7.7 Hz, within half a padded bin (the negative-frequency image biases the true peak by far
    less than a bin at 30 cycles), with nfft = 8 · 2^⌈log2 n⌉, at most 2^21 (the 262145-sample
    record is capped).  Without removing the mean the peak would sit at the first bins; a bin
    off or a coarser grid is more than half a bin away."""
    rng = np.random.default_rng(n)
    span = 30.3 / 7.7
    t = 1.5 + np.sort(np.concatenate([[0.0, span], rng.uniform(0, span, n - 2)]))
    x = 20.0 + np.sin(2 * np.pi * 7.7 * t + 1.0)
    seed = _spectral_seed(t, x)
    dt = span / (n - 1)  # the uniform resampling's step
    nfft = min(8 * int(2 ** np.ceil(np.log2(n))), 1 << 21)
    padded_bin = 1.0 / (nfft * dt)
    assert abs(seed - 7.7) <= 0.5 * padded_bin
    k = seed / padded_bin  # on the padded grid
    assert_allclose(k, round(k), atol=1e-6)


def test_spectral_seed_needs_eight_samples_and_a_span():
    """Under 8 samples, or all at one time, there is no spectrum to seed from."""
    t = np.linspace(0.0, 1.0, 7)
    assert _spectral_seed(t, np.sin(2 * np.pi * t)) is None
    t8 = np.linspace(0.0, 1.0, 8)
    assert _spectral_seed(t8, np.sin(2 * np.pi * 2 * t8)) is not None
    assert _spectral_seed(np.zeros(10), np.arange(10.0)) is None


@pytest.mark.parametrize("f", [10.0, 0.5])
@pytest.mark.parametrize("bins", [1.2, 6.0])
def test_spectral_seed_rescues_a_seed_outside_the_main_lobe(f, bins):
    """A 60-cycle record seeded 1.2 or 6 bins (1/span) off: from there alone the fit lands in
    a side lobe of the residual (checked below for the seed alone), the spectral seed finds
    the true frequency to 1e-9, at 10 Hz as at 0.5 Hz.  Seeded 0.4 bin off, within the main
    lobe, the same answer comes out."""
    t = np.arange(6000) / 6000 * (60 / f)
    x = _sine(t, f=f)
    seed = f * (1 + bins / 60)
    tc = t - 0.5 * (t[0] + t[-1])
    alone = _fit_from(tc, (x - x.mean()) / x.std(), 2 * np.pi * seed).x[0] / (2 * np.pi)
    assert abs(alone - f) > 1e-3 * f  # the metadata seed alone fails
    assert_allclose(fit_sine(t, x, seed).frequency_hz, f, rtol=1e-9)
    assert_allclose(fit_sine(t, x, f * (1 + 0.4 / 60)).frequency_hz, f, rtol=1e-9)
