"""Scores on signals with a non-zero mean, and the phase alignment's wrap-around gap.

p1 is absolute (≈ 100 kPa of mean under a 30 kPa swing), so a score that forgets to remove a
mean, or removes the wrong one, is wrong by far more than on F_T (mean removed before
scoring).  Each score is pinned by a property (a common constant changes nothing) and by its
closed form on sines.  The alignment interpolates the prediction over one period of x-phase;
the measured phases that fall between the prediction's last sample and 2π (the gap that
wraps round) must be interpolated across the wrap, not clamped.
"""

import numpy as np
import pytest
from compare_synth import P1_HARMONICS, P1_MEAN_PA, record
from numpy.testing import assert_allclose

from hydromount.compare import compare_histories
from hydromount.compare.align import on_phase
from hydromount.compare.records import analyse_record
from hydromount.compare.scores import fit_percent, nrmse, percent_error, signal_scores

RNG = np.random.default_rng(1515)


@pytest.mark.parametrize("offset", [0.0, 101.3e3, -5.0e4])
def test_fit_percent_and_nrmse_closed_forms_with_a_mean(offset):
    """meas = c + A sin θ, pred = c + 0.9 A sin θ over whole cycles:
    fit = 100 (1 − 0.1) = 90 % and nrmse = rms(0.1 A sin θ)/(2A) = 0.1/(2√2) whatever c is."""
    theta = np.linspace(0.0, 2 * np.pi, 400, endpoint=False)
    a = 3.0e4
    meas = offset + a * np.sin(theta)
    pred = offset + 0.9 * a * np.sin(theta)
    # float rounding of a 1e5 offset on 3e4-wide signals: ~1e-11 relative
    assert_allclose(fit_percent(meas, pred), 90.0, rtol=1e-9)
    assert_allclose(nrmse(meas, pred), 0.1 / (2 * np.sqrt(2)), rtol=1e-6)  # ptp of samples
    d = signal_scores(meas, pred)
    assert_allclose([d["fit_percent"], d["nrmse"]], [90.0, 0.1 / (2 * np.sqrt(2))], rtol=1e-6)


def test_scores_are_invariant_to_a_common_constant():
    """Adding one constant to measured and predicted leaves both scores unchanged; scaling
    both by one factor too (they are dimensionless)."""
    meas = RNG.normal(size=300).cumsum()
    pred = meas + RNG.normal(scale=0.3, size=300)
    base = signal_scores(meas, pred)
    for c in (1.0, -250.0, 1.0e5):
        moved = signal_scores(meas + c, pred + c)
        assert_allclose(moved["fit_percent"], base["fit_percent"], rtol=1e-8)
        assert_allclose(moved["nrmse"], base["nrmse"], rtol=1e-8)
    scaled = signal_scores(1e3 * meas, 1e3 * pred)
    assert_allclose([scaled["fit_percent"], scaled["nrmse"]], [base["fit_percent"], base["nrmse"]])
    # a constant added to the prediction alone is an error the scores see
    biased = signal_scores(meas, pred + 1.0)
    assert biased["fit_percent"] < base["fit_percent"]
    assert biased["nrmse"] > base["nrmse"]


def test_fit_percent_of_the_mean_is_zero_and_flat_signals_have_no_score():
    meas = 7.0 + np.sin(np.linspace(0, 6, 50))
    assert_allclose(fit_percent(meas, np.full_like(meas, meas.mean())), 0.0, atol=1e-12)
    assert_allclose(fit_percent(meas, meas), 100.0, rtol=1e-15)
    flat = np.full(10, 101.3e3)
    assert signal_scores(flat, flat + 1.0) == {"nrmse": None, "fit_percent": None}


def test_percent_error():
    assert_allclose(percent_error(110.0, 100.0), 10.0, rtol=1e-14)
    assert_allclose(percent_error(-90.0, -100.0), -10.0, rtol=1e-14)  # relative to meas
    assert percent_error(1.0, 0.0) is None
    assert percent_error(float("nan"), 1.0) is None


def test_absolute_p1_scored_with_its_mean():
    """Through the comparator: measured p1 = 101.3 kPa + harmonics, predicted p1 = the same
    mean + 0.9 × the swing.  fit = 90 % and nrmse = 0.1 rms(swing)/range(swing) exactly as on
    a zero-mean signal (the interpolation of 200 samples/cycle adds < 1e-4)."""
    m = record(cycles=5)
    p = record(cycles=5, source="predicted")
    p.signals["p1"] = P1_MEAN_PA + 0.9 * (p.signals["p1"] - P1_MEAN_PA)
    d = compare_histories(m, p).to_dict()
    swing = m.signals["p1"][-800:] - P1_MEAN_PA  # the 4 settled cycles the scores use
    assert_allclose(d["p1"]["fit_percent"], 90.0, atol=1e-2)
    expected = 0.1 * np.sqrt(np.mean(swing**2)) / np.ptp(swing)
    assert_allclose(d["p1"]["nrmse"], expected, rtol=1e-3)
    assert_allclose(d["p1_min_error_kPa"], 0.1 * -swing.min() * 1e-3, rtol=1e-3)
    assert P1_HARMONICS[0][1] > 0  # the swing the closed form uses is there


def test_interpolation_across_the_wrap_around_gap():
    """A prediction sampled 32 times per cycle starting at x-phase 0.05 rad: measured phases
    in (2π − h + 0.05, 2π + 0.05) lie between its last sample and its first one, one period
    on.  Periodic linear interpolation of y = sin ψ errs by at most h²/8 = 4.8e-3 there;
    clamping at the end sample would err by up to h |y'| ≈ 0.2."""
    pred = analyse_record(
        record(cycles=3, samples_per_cycle=32, start_phase=0.05, source="predicted"), "predicted"
    )
    y = np.sin(pred.sine.phase_at(pred.t))
    h = 2 * np.pi / 32
    psi = np.linspace(-h + 0.05, 0.05, 41)  # the gap, approached from both sides of 2π
    for shift in (0.0, 2 * np.pi, -4 * np.pi):  # any range of ψ, taken modulo 2π
        got = on_phase(pred, y, psi + shift)
        assert np.max(np.abs(got - np.sin(psi))) < h**2 / 8
    inside = np.linspace(0.3, 6.0, 50)
    assert np.max(np.abs(on_phase(pred, y, inside) - np.sin(inside))) < h**2 / 8


def test_aligned_prediction_holds_x_on_the_measured_phase():
    """The prediction's x, F_T and p1 on the measured samples' phase of x: x is then the
    measured x itself (same amplitude and centre), to the interpolation error h²/8 X of the
    prediction's 256 samples per cycle (8e-5 X)."""
    m = record(cycles=4.3)
    p = record(cycles=3, samples_per_cycle=256, start_phase=1.0, source="predicted")
    res = compare_histories(m, p)
    assert set(res.aligned) == {"x", "F_T", "p1"}
    x = res.aligned["x"]
    assert x.shape == res.measured.x.shape
    assert np.max(np.abs(x - res.measured.x)) < 1e-4 * res.measured.sine.amplitude_m


def test_scores_of_a_unit_range_and_percent_error_of_one():
    """Nothing special about a range of exactly 1 or a measured value of exactly 1."""
    d = signal_scores(np.array([0.0, 1.0, 0.0, 1.0]), np.array([0.0, 1.1, 0.0, 1.1]))
    assert_allclose(d["nrmse"], np.sqrt(0.02 / 4), rtol=1e-12)  # rms 0.0707 over range 1
    assert_allclose(d["fit_percent"], 100 * (1 - np.sqrt(0.02) / 1.0), rtol=1e-12)
    assert_allclose(percent_error(2.0, 1.0), 100.0, rtol=1e-15)


def test_loop_polyline_is_one_centred_cycle_in_phase_order():
    """x = x0 + X sin ψ sampled 64 times per cycle: the loop is the last cycle's 64 samples,
    x about its centre (X sin ψ) in increasing ψ, whichever phase the record started at."""
    from hydromount.compare.align import loop_polyline
    from hydromount.datasets.timehistory import TimeHistory

    base = record(cycles=3.5, samples_per_cycle=64, start_phase=2.0)
    th = TimeHistory(
        t=base.t, x=base.x + 3e-3, F_T=base.F_T, frequency_hz=base.frequency_hz,
        amplitude_m=base.amplitude_m,
    )  # fmt: skip
    rec = analyse_record(th, "measured")
    x, y = loop_polyline(rec, rec.F_T)
    assert len(x) == len(y) == 64
    psi = np.mod(rec.sine.phase_at(rec.t[-64:]), 2 * np.pi)
    order = np.argsort(psi)
    assert_allclose(x, rec.sine.amplitude_m * np.sin(psi[order]), atol=1e-9 * rec.sine.amplitude_m)
    assert_allclose(y, rec.F_T[-64:][order], rtol=1e-15)
    assert np.all(np.diff(psi[order]) > 0)
