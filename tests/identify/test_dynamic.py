"""fit_dynamic on synthetic rig data of known truth (tests/identify/conftest.py)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare import analyse_record, compare_analyses, compare_timehistory
from hydromount.compare.align import align_prediction
from hydromount.datasets import builtin_params, load_params, save_params
from hydromount.errors import IdentifiabilityWarning, InputError
from hydromount.identify.dynamic import fit_dynamic, parse_bounds, parse_noise
from hydromount.identify.dynamic.evaluate import reduce_prediction
from hydromount.simulate import steady_state

START = "kim-singh-1993-N"  # V̄_air 0.025 cc, b_r 0, k_r 2e5: every free value differs


@pytest.fixture(scope="module")
def history_fit(measured_histories, truth):
    return fit_dynamic(START, measured_histories, list(truth))


@pytest.fixture(scope="module")
def spectrum_fit(measured_spectrum, truth):
    return fit_dynamic(START, [measured_spectrum], list(truth))


def test_recovers_truth_from_time_histories(history_fit, truth):
    fit = history_fit
    assert fit.success
    for name, v, se in zip(fit.names, fit.values, fit.stderr, strict=True):
        true = truth[name]
        # 3 standard errors: the noise is white and the model is the truth's, so the estimate
        # is unbiased with the error bars we report (sensor noise on F_T and p1, and the x
        # noise's share through each record's sine fit)
        assert abs(v - true) <= 3 * se, (name, v, se, true)
        # 5 %: the accuracy target (actual: ~0.1 % for V̄_air, ~1 % for b_r)
        assert abs(v / true - 1) < 0.05, (name, v, true)
    # the error bars come from the residual noise, which is the 2 N / 200 Pa sensor noise
    sig = {(b["signal"]): b["sigma"] for b in fit.noise}
    assert_allclose(sig["F_T"], 2.0, rtol=0.1)  # 10 %: ~2500 samples, χ spread ~1.5 %
    assert_allclose(sig["p1"], 200.0, rtol=0.1)


def test_spectra_and_time_histories_agree(history_fit, spectrum_fit, truth):
    assert spectrum_fit.success
    for j, name in enumerate(truth):
        a, sa = history_fit.values[j], history_fit.stderr[j]
        b, sb = spectrum_fit.values[j], spectrum_fit.stderr[j]
        # two independent estimates: their difference has σ = √(σa² + σb²); 3σ
        assert abs(a - b) <= 3 * np.hypot(sa, sb), (name, a, sa, b, sb)
        assert abs(b - truth[name]) <= 3 * sb, (name, b, sb)


def test_fit_and_compare_agree(history_fit, measured_histories):
    """The after-fit scores are what `compare` gives for the fitted parameter set."""
    fitted = history_fit.to_params()
    th = measured_histories[1]
    label = history_fit.targets[1].label
    want = compare_timehistory(th, fitted).to_dict()
    got = history_fit.scores_after[label]
    for key in ("K_error_percent", "phi_error_deg", "loop_area_error_percent"):
        assert_allclose(got[key], want[key], rtol=1e-9, atol=1e-9)  # same functions
    assert_allclose(got["F_T"]["nrmse"], want["F_T"]["nrmse"], rtol=1e-9)
    assert_allclose(got["p1"]["fit_percent"], want["p1"]["fit_percent"], rtol=1e-9)


def test_reduced_prediction_is_the_comparators(true_mount, measured_histories):
    meas = analyse_record(measured_histories[2], "measured")
    ss = steady_state(true_mount, meas.sine.frequency_hz, meas.sine.amplitude_m)
    slow = analyse_record(ss.to_timehistory(), "predicted")
    fast = reduce_prediction(ss, "p")
    a, b = align_prediction(slow, meas), align_prediction(fast, meas)
    # rounding of the sine fit of an exact sine (1e-12 of the amplitude)
    assert_allclose(b["F_T"], a["F_T"], atol=1e-8 * np.ptp(a["F_T"]))
    assert_allclose(b["p1"], a["p1"], atol=1e-8 * np.ptp(a["p1"]))
    sa = compare_analyses(meas, slow).scores
    sb = compare_analyses(meas, fast).scores
    assert_allclose(sb["loop_shape_distance"], sa["loop_shape_distance"], rtol=1e-6)


def test_to_dict_and_provenance_round_trip(history_fit, truth, tmp_path):
    d = history_fit.to_dict()
    assert list(d)[:6] == ["parameters", "correlations", "scores_before", "scores_after",
                           "evaluations", "seconds"]  # fmt: skip
    assert set(d["parameters"]) == set(truth)
    assert set(d["parameters"]["rubber.damping_N_s_m"]) >= {"value", "stderr"}
    assert_allclose(d["correlations"]["rubber.damping_N_s_m"]["rubber.damping_N_s_m"], 1.0)
    path = save_params(history_fit.to_params(), tmp_path / "fitted.toml")
    back = load_params(path)
    for j, name in enumerate(truth):
        assert_allclose(back.get(name), history_fit.values[j], rtol=1e-12)
    rec = back.provenance["dynamic_fit"]
    assert rec["free"] == list(truth)
    assert_allclose(np.array(rec["covariance"]), history_fit.covariance, rtol=1e-12)
    assert rec["parameters"]["upper_chamber.trapped_air_cc"]["unit"] == "cc"
    assert set(rec["scores_after"]) == set(history_fit.scores_after)
    text = history_fit.summary()
    assert "N s/m" in text
    assert "before -> after" in text


def test_plot(history_fit, tmp_path):
    out = history_fit.plot(tmp_path / "fit.png")
    assert (tmp_path / "fit.png").stat().st_size > 10_000
    assert str(out).endswith("fit.png")


def test_inertance_length_and_area_are_not_separable(measured_histories):
    """Only l/A enters the model (the inertance, Eq. 21): their correlation is ±1."""
    free = ["track.paths.0.length_cm", "track.paths.0.area_cm2"]
    with pytest.warns(IdentifiabilityWarning, match="correlated|error bar"):
        fit_dynamic(START, measured_histories[:1], free)


def test_parameter_at_bound_is_warned(measured_histories):
    # b_r is 120 N s/m; held below 50 it ends at its bound
    with pytest.warns(IdentifiabilityWarning, match="rubber.damping_N_s_m .*bound"):
        fit_dynamic(
            START, measured_histories[:1], ["rubber.damping_N_s_m"],
            bounds={"rubber.damping_N_s_m": (0.0, 50.0)},
        )  # fmt: skip


def test_bad_input():
    params = builtin_params(START)
    with pytest.raises(InputError, match=r"valid names are: .*trapped_air_cc"):
        fit_dynamic(params, [], ["upper_chamber.no_such_key"])
    with pytest.raises(InputError, match="twice"):
        fit_dynamic(params, [], ["rubber.damping_N_s_m", "rubber.damping_N_s_m"])
    with pytest.raises(InputError, match="NAME=LO:HI"):
        parse_bounds(["rubber.damping_N_s_m=5"])
    with pytest.raises(InputError, match="LO < HI"):
        parse_bounds(["rubber.damping_N_s_m=5:1"])
    with pytest.raises(InputError, match="KEY=VALUE"):
        parse_noise("F=2")
    assert parse_noise("F_T=2,p1=0.2,K=1,phi_K=0.5") == pytest.approx(
        {"F_T": 2.0, "p1": 200.0, "K": 0.01, "phi_K": np.radians(0.5)}
    )


def test_confidence_intervals_match_the_standard_error(measured_histories):
    fit = fit_dynamic(START, measured_histories[1:2], ["rubber.damping_N_s_m"], confidence=True)
    lo, hi = fit.confidence_intervals["rubber.damping_N_s_m"]["1sigma"]
    v, se = fit.values[0], fit.stderr[0]
    assert lo < v < hi
    # the χ² profile of a well-determined parameter is nearly parabolic: the 1σ half-widths
    # equal the standard error to within the profile's asymmetry (20 %)
    assert_allclose([v - lo, hi - v], [se, se], rtol=0.2)
    assert "1sigma" in fit.to_dict()["parameters"]["rubber.damping_N_s_m"]["confidence"]


def test_trapped_air_is_not_determined_by_a_gentle_test(measured_histories):
    """At 7 Hz, 0.5 mm p1 stays near 80 kPa: the trapped air (Eq. 26b) hardly acts, so a fit of
    V̄_air to that record alone must say it cannot determine it."""
    with pytest.warns(IdentifiabilityWarning, match=r"trapped_air_cc .*(bound|error bar)"):
        fit_dynamic(START, measured_histories[:1], ["upper_chamber.trapped_air_cc"])
