"""H1 frequency response and coherence against analytic truth (hydromount.compare.frf)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import signal

from hydromount.compare.frf import h1_frequency_response
from hydromount.errors import InputError

K_N_M = 2.0e5  # Kelvin–Voigt stiffness [N/m]
B_N_S_M = 300.0  # Kelvin–Voigt damping [N s/m]: ωb = k at 106 Hz, so both parts matter


def multisine(fs, period_s, lines, periods, rms_m=0.5e-3, seed=7):
    """x = Σ_k X cos(2π k t / P + φ_k), random phases, and ẋ exactly; t from 0."""
    rng = np.random.default_rng(seed)
    t = np.arange(round(periods * period_s * fs)) / fs
    phases = rng.uniform(0.0, 2 * np.pi, len(lines))
    amp = rms_m * np.sqrt(2.0 / len(lines))
    w = 2 * np.pi * np.asarray(lines, float) / period_s
    arg = np.outer(t, w) + phases
    return t, amp * np.cos(arg).sum(axis=1), -(amp * w * np.sin(arg)).sum(axis=1)


def kelvin_voigt(f_hz):
    return K_N_M + 1j * 2 * np.pi * f_hz * B_N_S_M


def test_periodic_multisine_is_exact_at_its_lines():
    """Period = segment, lines on even k only (so x repeats every half segment too): every
    segment holds whole periods, all segments are the same, and a Hann segment's DFT at an
    excited bin k is ½ X_k exactly (Hann's DFT reaches only bins k ± 1, which hold no line).
    With all k excited each bin would mix in ¼ of each neighbour (K_{k±1}): not exact."""
    fs, period = 2000.0, 1.0
    lines = np.arange(4, 201, 2)  # 4–200 Hz every 2 Hz
    t, x, v = multisine(fs, period, lines, periods=6)
    r = h1_frequency_response(t, x, K_N_M * x + B_N_S_M * v, segment_s=period)
    at = np.isin(np.round(r.f, 9), lines)
    assert at.sum() == len(lines)
    # only roundoff differs: FFT sums over 2000 samples, ~1e-13 relative; 1e-9 leaves room
    assert_allclose(r.K[at], kelvin_voigt(r.f[at]), rtol=1e-9)
    assert_allclose(r.coherence[at], 1.0, rtol=1e-9)  # F is x's exact linear image
    assert r.segments == 11  # 6 s of 1 s segments every 0.5 s
    assert r.phase_deg[at][-1] > 0  # F leads x: K = F/x, not its conjugate
    assert_allclose(r.magnitude, np.abs(r.K))


def test_exponential_sweep_within_the_window_derivative_bound():
    """An exponential sweep 1→300 Hz in 20 s, F = k x + b ẋ exact.

    Each segment sees the sweep pass a frequency f at one instant t_f; there the windowed
    derivative gives F_w = K X_w − b DFT(w′ x), and over the 50 %-overlapped Hann segments the
    weighted mean of w′/w is ½ (d/dt Σ w²)/Σ w² ≤ (2π/L)/√8 (Σ w² = (3 + cos 4θ)/4 ripples).
    So |Ĥ1 − K| ≤ 2π b / (√8 L) = 666 N/m here (0.33 % of k), stationary-phase.  Tolerance
    1.25 × that: the approximation neglects the sweep's frequency change within the window's
    main lobe (seen to add up to 6 %); 3–200 Hz keeps clear of the sweep's start and stop."""
    fs, T, f1, f2, X = 2000.0, 20.0, 1.0, 300.0, 1e-3
    t = np.arange(round(T * fs)) / fs
    rate = np.log(f2 / f1) / T
    phi = 2 * np.pi * f1 / rate * (np.exp(rate * t) - 1)
    x = X * np.sin(phi)
    F = K_N_M * x + B_N_S_M * X * np.cos(phi) * 2 * np.pi * f1 * np.exp(rate * t)
    r = h1_frequency_response(t, x, F)
    sel = (r.f >= 3.0) & (r.f <= 200.0)
    bound = 2 * np.pi * B_N_S_M / (np.sqrt(8.0) * r.segment_s)
    err = np.abs(r.K[sel] - kelvin_voigt(r.f[sel]))
    assert err.max() <= 1.25 * bound
    assert err.max() >= 0.5 * bound  # the bound is the effect's size, not a loose ceiling
    assert r.coherence[sel].min() > 0.999  # noise-free and linear: nothing incoherent


def test_mass_spring_damper_by_lsim():
    """Mass m on a spring k from the driven point, a damper c to ground: F = k (x − y),
    K(iω) = k (−mω² + icω) / (k − mω² + icω), resonant at 50 Hz with ζ = 0.095.

    scipy's lsim (first-order hold) is exact for the discrete system H_d it defines: H1 at the
    leakage-free lines equals H_d to roundoff once the start transient (e^{−ζω_n t}, 1e-13
    after the 1 s dropped) is gone.  H_d differs from K by the linear interpolation of x
    between samples: it keeps sinc²(ωΔt/2) ≈ 1 − (ωΔt)²/12 of the line and puts images at
    ω + n ω_s that the system passes with K(∞) = k and the sampling folds back, Σ ≈
    k (ωΔt)²/12; so H_d − K ≈ (k − K) (ωΔt)²/12."""
    m, k, c = 1.0, 1.0e5, 60.0
    fs, period = 5000.0, 1.0
    lines = np.arange(2, 101, 2)
    t, x, _ = multisine(fs, period, lines, periods=5, rms_m=0.2e-3, seed=3)
    num, den = [k * m, k * c, 0.0], [m, c, k]
    _, F, _ = signal.lsim(signal.lti(num, den), x, t)
    keep = t >= 1.0
    r = h1_frequency_response(t[keep], x[keep], F[keep], segment_s=period)
    at = np.isin(np.round(r.f, 9), lines)
    w = 2 * np.pi * r.f[at]
    K = k * (-m * w**2 + 1j * c * w) / (k - m * w**2 + 1j * c * w)
    numd, dend, _ = signal.cont2discrete((num, den), 1 / fs, method="foh")
    _, Hd = signal.freqz(np.ravel(numd), dend, worN=w / fs)
    assert_allclose(r.K[at], Hd, rtol=1e-9)  # roundoff and the decayed transient
    # rtol 1e-3: the next terms, (ωΔt)² of the sinc² and K(ω + nω_s) − k ~ k ω_n²/ω_s²,
    # make 7e-4 at 100 Hz
    expected = np.abs(k - K) * (w / fs) ** 2 / 12
    assert_allclose(np.abs(r.K[at] - K), expected, rtol=1e-3)


@pytest.mark.parametrize("gamma2", [0.5, 0.8, 0.95])
def test_noise_on_F_lowers_the_coherence_as_theory_says(gamma2):
    """White x, F = k x + n with n white and independent: γ² = S_s / (S_s + S_n) at every
    frequency, S_s = k² σ_x², so σ_n² = k² σ_x² (1/γ² − 1); H1 stays unbiased.

    Welch's γ̂² per bin has a random error √2 (1 − γ²) / (γ √n_d) (Bendat & Piersol 9.73) and
    a bias ≈ (1 − γ²)² / n_d, with n_d ≈ 119 / 1.9 ≈ 63 effective segments (Hann, 50 %).
    The mean over ~1000 bins (≈ 500 independent: Hann correlates neighbours) is then within
    ~0.002 of γ² + bias; the tolerance 0.01 is ~5 of those standard errors."""
    fs, n = 2000.0, 120_000  # 60 s: 119 segments of 1 s
    rng = np.random.default_rng(42)
    x = 1e-4 * rng.standard_normal(n)
    noise = np.sqrt(1 / gamma2 - 1) * K_N_M * 1e-4 * rng.standard_normal(n)
    t = np.arange(n) / fs
    r = h1_frequency_response(t, x, K_N_M * x + noise)
    inner = (r.f > 5) & (r.f < 0.95 * fs / 2)  # clear of the 0 Hz and Nyquist bins
    bias = (1 - gamma2) ** 2 / 63
    assert abs(np.mean(r.coherence[inner]) - (gamma2 + bias)) < 0.01
    # H1's mean over the bins: random error of |K| per bin √(1−γ²)/(γ √(2 n_d)) ≤ 0.09,
    # /√500 over the bins ≤ 0.004; 0.02 leaves 5 of those
    assert abs(np.mean(r.K[inner]).real / K_N_M - 1) < 0.02


def test_a_record_shorter_than_a_segment_names_the_lengths():
    t = np.arange(1500) / 2000.0
    x = np.sin(2 * np.pi * 10 * t)
    with pytest.raises(InputError, match=r"0\.75 s \(1500 samples.*1 s \(2000 samples\)"):
        h1_frequency_response(t, x, x, label="rig.csv")


def test_unequal_lengths_gaps_and_nan_are_refused():
    t = np.arange(4000) / 2000.0
    x = np.sin(2 * np.pi * 10 * t)
    with pytest.raises(InputError, match="one length"):
        h1_frequency_response(t, x[:-1], x)
    with pytest.raises(InputError, match="irregular sample interval"):
        h1_frequency_response(np.delete(t, 100), x[:-1], x[:-1])
    bad = x.copy()
    bad[7] = np.nan
    with pytest.raises(InputError, match="non-finite"):
        h1_frequency_response(t, x, bad)


def test_static_offsets_do_not_change_K():
    """detrend='constant': each segment's mean goes, so a preload and a static x offset do not
    leak into K (exactly, at the leakage-free lines)."""
    t, x, v = multisine(2000.0, 1.0, np.arange(4, 61, 2), periods=4)
    F = K_N_M * x + B_N_S_M * v
    a = h1_frequency_response(t, x, F)
    b = h1_frequency_response(t, x + 2e-3, F + 1500.0)
    at = np.isin(np.round(a.f, 9), np.arange(4, 61, 2))
    assert_allclose(b.K[at], a.K[at], rtol=1e-9)
    assert a.f[0] > 0  # the 0 Hz bin is left out
    assert list(a.to_pandas().columns) == ["frequency [Hz]", "K [N/mm]", "phi_K [deg]",
                                           "coherence [-]"]  # fmt: skip
