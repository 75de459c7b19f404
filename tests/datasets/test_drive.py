"""Drive generators against their known truth: the sweep's frequency law, the multisine's lines,
rms and Schroeder phases, the two tones; drive files written and read back."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import quad

from hydromount.datasets.drive import (
    multisine_drive,
    multisine_lines,
    sweep_drive,
    twotone_drive,
)
from hydromount.datasets.timehistory import read_timehistory, write_timehistory
from hydromount.errors import InputError

F1, F2, X_M, T_S = 5.0, 50.0, 1e-3, 10.0


def _law(linear: bool):
    """The instantaneous frequency f(t) each sweep is meant to follow [Hz] (not its phase)."""
    if linear:
        return lambda t: F1 + (F2 - F1) * t / T_S
    return lambda t: F1 * (F2 / F1) ** (t / T_S)


def _crossings(t, x):
    """Times where x crosses zero upward or downward, interpolated linearly between samples."""
    i = np.flatnonzero(np.sign(x[:-1]) * np.sign(x[1:]) < 0)
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


@pytest.mark.parametrize("linear", [False, True])
def test_sweep_is_the_sine_of_its_frequency_law(linear):
    d = sweep_drive(F1, F2, X_M, T_S, linear=linear)
    assert len(d.t) == round(T_S * 5000) + 1
    assert d.t[-1] == T_S
    law = _law(linear)
    assert_allclose([law(0.0), law(T_S)], [F1, F2], rtol=1e-15)
    rng = np.random.default_rng(27)
    for i in (0, *rng.integers(1, len(d.t), 40), len(d.t) - 1):
        phase = 2 * np.pi * quad(law, 0.0, d.t[i], epsabs=0.0, epsrel=1e-12)[0]
        # the phase reaches 1.7e3 rad: quad's relative tolerance 1e-12 leaves at most 2e-9 rad
        # (its float rounding far less), so 1e-8 of X is the bound; a wrong law is off by ~X
        assert_allclose(d.x[i], X_M * np.sin(phase), rtol=0, atol=1e-8 * X_M)


@pytest.mark.parametrize("linear", [False, True])
def test_sweep_frequency_from_its_zero_crossings(linear):
    """Half a period between zero crossings, measured on the samples: f1 at the start, f2 at the
    end, and at T/2 the geometric (exponential) or arithmetic (linear) mean."""
    d = sweep_drive(F1, F2, X_M, T_S, linear=linear)
    tc = np.concatenate([[0.0], _crossings(d.t, d.x)])  # x(0) = 0 exactly
    mid = 0.5 * (tc[1:] + tc[:-1])
    f = 0.5 / np.diff(tc)
    # Half a period's average of f is f at its midpoint plus f'' Δ² / 24: for the exponential
    # law f''/f = (ln 10 / T)² = 0.053 /s², with Δ ≤ 0.1 s that is 2.2e-5 (measured: 2.2e-5);
    # the linear law has f'' = 0.  1e-4 is the bound; the other law is off by up to 70 %.
    assert_allclose(f, _law(linear)(mid), rtol=1e-4)
    # extrapolated to the ends (a parabola through the first and last six): f1 and f2
    ends = [np.polyval(np.polyfit(mid[s], f[s], 2), t) for s, t in
            ((slice(0, 6), 0.0), (slice(-6, None), T_S))]  # fmt: skip
    assert_allclose(ends, [F1, F2], rtol=1e-4)
    # at T/2: the geometric mean (exponential) or the arithmetic mean (linear)
    j = int(np.argmin(np.abs(mid - T_S / 2)))
    middle = np.sqrt(F1 * F2) if not linear else 0.5 * (F1 + F2)
    assert_allclose(f[j], middle, rtol=1e-2)  # f moves ≤ 0.5 % between mid[j] and T/2
    assert d.metadata["band"] == "5..50 Hz"
    assert ("linear" if linear else "exponential") in d.metadata["drive"]


def test_sweep_down_and_refusals():
    down = sweep_drive(F2, F1, X_M, 2.0)
    tc = _crossings(down.t, down.x)
    assert 0.5 / (tc[1] - tc[0]) > 45
    assert 0.5 / (tc[-1] - tc[-2]) < 6
    assert down.metadata["band"] == "5..50 Hz"
    for args, match in [
        ((F1, F1, X_M, 1.0), "two frequencies"),
        ((F1, F2, -X_M, 1.0), "amplitude_m"),
        ((F1, F2, X_M, 0.0), "duration_s"),
        ((F1, F2, X_M, 1e-5), "shorter than one sample"),
    ]:
        with pytest.raises(InputError, match=match):
            sweep_drive(*args)
    with pytest.raises(InputError, match=r"sample_rate_hz 100 Hz is below 2\.5 × .* 50 Hz"):
        sweep_drive(F1, F2, X_M, 1.0, sample_rate_hz=100.0)


def test_multisine_lines_rms_and_schroeder_phases():
    band, n_lines, rms, period, periods = (5.0, 50.0), 20, 0.4e-3, 2.0, 3
    d = multisine_drive(band, n_lines, rms, period, periods=periods)
    m = round(period * 5000)
    assert len(d.t) == periods * m  # exactly K P fs samples: the next would start a period
    assert_array_equal(d.x[m : 2 * m], d.x[:m])
    assert_array_equal(d.x[2 * m :], d.x[:m])
    spec = np.fft.rfft(d.x[:m]) / m * 2
    freq = np.arange(spec.size) / period
    amp = np.abs(spec)
    a = rms * np.sqrt(2 / n_lines)
    # a line absent is numerically zero (an FFT of n = 1e4 samples leaves ~1e-16 n of the
    # largest line); 1e-9 of a line separates them by seven orders
    on = np.flatnonzero(amp > 1e-9 * a)
    assert on.size == n_lines
    assert np.all((freq[on] >= band[0]) & (freq[on] <= band[1]))
    assert np.unique(np.diff(on)).size == 1  # equally spaced on the grid k / period
    # rounding only (a sum of 1e4 terms of ~1e-16 each): 1e-12 relative
    assert_allclose(amp[on], a, rtol=1e-12)
    assert_allclose(np.sqrt(np.mean(d.x[:m] ** 2)), rms, rtol=1e-12)
    k = np.arange(1, n_lines + 1)
    want = -np.pi * k * (k - 1) / n_lines
    diff = np.angle(spec[on] * np.exp(-1j * want))  # the phase error, wrapped to (-π, π]
    assert_allclose(diff, 0.0, atol=1e-10)  # angles of exact lines: rounding only
    # the same signal summed directly, cosine by cosine (the docstring's formula)
    i = np.arange(0, m, 97)
    direct = a * np.cos(2 * np.pi * np.outer(d.t[i], freq[on]) + want).sum(axis=1)
    assert_allclose(d.x[i], direct, rtol=0, atol=1e-12 * rms)
    lo, hi = freq[on][0], freq[on][-1]
    assert d.metadata["band"] == f"{lo:g}..{hi:g} Hz"


def test_multisine_line_choice():
    # every grid line when exactly N fit; an equal stride centred in the band when more do
    assert_array_equal(multisine_lines((5.0, 50.0), 46, 1.0), np.arange(5, 51))
    assert_array_equal(multisine_lines((5.0, 50.0), 10, 1.0), np.arange(5, 51, 5))
    assert_array_equal(multisine_lines((5.0, 50.0), 20, 1.0), np.arange(8, 47, 2))
    assert_array_equal(multisine_lines((5.0, 50.0), 1, 1.0), [27])
    # a line exactly on an edge counts (0.3 * 10 = 3.0000000000000004)
    assert_array_equal(multisine_lines((0.3, 0.5), 3, 10.0), [3, 4, 5])
    with pytest.raises(InputError, match=r"holds 46 lines .* 47 asked"):
        multisine_lines((5.0, 50.0), 47, 1.0)
    with pytest.raises(InputError, match=r"whole number of samples, e.g. period_s 0\.1000976562"):
        multisine_drive((5.0, 50.0), 4, 1e-3, 0.1, sample_rate_hz=4096.0)


def test_twotone_lines():
    f, x = (2.0, 40.0), (3e-3, 0.1e-3)
    d = twotone_drive(f, x, 5.0)
    assert len(d.t) == 25001
    assert d.t[-1] == 5.0
    n = len(d.t) - 1  # 5 s hold whole periods of both tones
    spec = np.fft.rfft(d.x[:n]) / n * 2
    freq = np.arange(spec.size) / 5.0
    on = np.flatnonzero(np.abs(spec) > 1e-9 * min(x))  # as for the multisine
    assert_allclose(freq[on], f)
    assert_allclose(np.abs(spec[on]), x, rtol=1e-11)  # rounding only
    assert_allclose(np.angle(spec[on]), -np.pi / 2, atol=1e-10)  # sines
    assert d.metadata["band"] == "2..40 Hz"


def test_drive_round_trip(tmp_path):
    for d in (
        sweep_drive(F1, F2, X_M, 2.0, linear=True),
        multisine_drive((1.0, 200.0), 50, 0.2e-3, 1.0, periods=2),
        twotone_drive((2.0, 40.0), (3e-3, 0.1e-3), 1.0),
    ):
        back = read_timehistory(write_timehistory(tmp_path / "d.csv", d))
        # 10 significant digits: half a unit of the 10th is 5e-10 of a value; the m <-> mm
        # conversions add ~1e-16
        assert_allclose(back.t, d.t, rtol=5.1e-10, atol=0)
        assert_allclose(back.x, d.x, rtol=5.1e-10, atol=0)
        assert back.excitation == "drive"
        assert back.F_T is None
        assert (back.frequency_hz, back.amplitude_m, back.source) == (None, None, None)
        assert back.metadata == d.metadata
        assert back.rows_left_out == []
        assert_allclose(back.sample_rate_hz, 5000.0, rtol=1e-12)


def test_drive_at_a_sample_rate_whose_times_round(tmp_path):
    """At 3 kHz, t = n / 3000 is rounded to 10 digits (1.5e-5 of a step at t = 40 s): still
    uniform (the reader's allowance for the written digits)."""
    d = sweep_drive(F1, F2, X_M, 40.0, sample_rate_hz=3000.0)
    back = read_timehistory(write_timehistory(tmp_path / "d.csv", d))
    assert len(back.t) == 120001
    assert_allclose(back.sample_rate_hz, 3000.0, rtol=1e-12)
