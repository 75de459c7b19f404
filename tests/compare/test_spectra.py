"""Spectra comparison: per-point K and φ_K errors against constructed truth."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare import compare_spectra
from hydromount.datasets.sweepfile import SweepData
from hydromount.errors import InputError


def _sweep(freqs, amps_m, k_of, phi_of, path):
    f, a = np.meshgrid(np.asarray(freqs, float), np.asarray(amps_m, float))
    f, a = f.ravel(), a.ravel()
    return SweepData(
        {"frequency": f, "amplitude": a, "K": k_of(f, a), "phi_K": phi_of(f, a)}, path=path
    )


def k_meas(f, a):
    """A mount-like K(f, X) [N/m]: rising with f, falling with X."""
    return 2.5e5 + 1.2e4 * f - 5e7 * a


def phi_meas(f, a):
    """φ_K(f) [rad], a resonance-like hump."""
    return np.radians(5 + 40 * np.exp(-(((f - 13) / 6) ** 2)))


FREQS = [2.0, 5.0, 10.0, 13.0, 20.0, 30.0]
AMPS = [0.5e-3, 1.0e-3]


def test_same_grid_errors_per_point():
    # pred K = 1.05 K_meas (+5 % everywhere) and φ_pred = φ_meas + 2° below 15 Hz, −3° above:
    # every point's errors are those numbers; the worst φ error is −3° (largest magnitude)
    meas = _sweep(FREQS, AMPS, k_meas, phi_meas, "m.csv")
    pred = _sweep(
        FREQS,
        AMPS,
        lambda f, a: 1.05 * k_meas(f, a),
        lambda f, a: phi_meas(f, a) + np.radians(np.where(f < 15, 2.0, -3.0)),
        "p.csv",
    )
    d = compare_spectra(meas, pred, allow_partial=True).to_dict()
    assert d["points_compared"] == 12
    assert d["points_interpolated"] == 0
    k = [p["K_error_percent"] for p in d["points"]]
    ph = [p["phi_error_deg"] for p in d["points"]]
    assert_allclose(k, 5.0, rtol=1e-9)  # rounding only
    assert_allclose(ph, [2.0 if p["frequency_hz"] < 15 else -3.0 for p in d["points"]], 1e-9)
    assert_allclose(d["K_error_percent"], 5.0, rtol=1e-9)
    assert_allclose(d["phi_error_deg"], -3.0, rtol=1e-9)
    assert d["worst_phi_error_at"]["frequency_hz"] == 20.0
    # 8 points below 15 Hz at +2°, 4 above at −3°
    assert_allclose(d["phi_error_rms_deg"], np.sqrt((8 * 4 + 4 * 9) / 12), rtol=1e-9)


def test_other_grid_is_interpolated_in_frequency():
    # The prediction is K, φ linear in f on a 1 Hz grid that misses 2.5 and 12.7 Hz: linear
    # interpolation of a linear function is exact, so the errors are again exactly 0.
    lin_k = lambda f, a: 3e5 + 1e4 * f  # noqa: E731
    lin_phi = lambda f, a: 0.01 * f  # noqa: E731
    meas = _sweep([2.0, 2.5, 12.7, 30.0], [1e-3], lin_k, lin_phi, "m.csv")
    pred = _sweep(np.arange(1.0, 31.0), [1e-3], lin_k, lin_phi, "p.csv")
    res = compare_spectra(meas, pred)
    d = res.to_dict()
    assert d["points_compared"] == 4
    assert d["points_interpolated"] == 2
    assert_allclose([p["K_error_percent"] for p in d["points"]], 0.0, atol=1e-9)
    assert_allclose([p["phi_error_deg"] for p in d["points"]], 0.0, atol=1e-9)


def test_points_outside_the_prediction_are_left_out_with_their_reason():
    meas = _sweep([1.0, 5.0, 60.0], [1e-3, 2e-3], k_meas, phi_meas, "m.csv")
    pred = _sweep([2.0, 5.0, 50.0], [1e-3], k_meas, phi_meas, "p.csv")
    d = compare_spectra(meas, pred, allow_partial=True).to_dict()
    assert d["points_compared"] == 1
    left = d["points_left_out"]
    reasons = sorted((q["frequency_hz"], q["amplitude_mm"], q["reason"]) for q in left)
    assert reasons[0] == (1.0, 1.0, "outside the predicted frequency range at this amplitude")
    assert (5.0, 2.0, "no predicted point at this amplitude") in reasons
    assert len(reasons) == 5
    with pytest.raises(InputError, match=r"^m\.csv: 5 of 6 measured points cannot be compared "):
        compare_spectra(meas, pred)  # by default a partial comparison is refused


def test_nothing_comparable_is_an_error():
    meas = _sweep(FREQS, [1e-3], k_meas, phi_meas, "m.csv")
    pred = _sweep(FREQS, [0.5e-3], k_meas, phi_meas, "p.csv")
    with pytest.raises(InputError, match=r"m\.csv: no measured point can be compared .*\[1\.0\]"):
        compare_spectra(meas, pred)


def test_summary_and_plot(tmp_path):
    meas = _sweep(FREQS, AMPS, k_meas, phi_meas, "m.csv")
    pred = _sweep(np.linspace(1, 40, 40), AMPS, lambda f, a: 1.1 * k_meas(f, a), phi_meas, "p")
    res = compare_spectra(meas, pred)
    text = res.summary()
    assert "K err [%]" in text
    assert "worst K error   +10 %" in text
    out = res.plot(tmp_path / "s.png")
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(out.axes) == 2
