"""Spectra comparison: matching by amplitude and frequency, phase wrapping, the summary keys.

(Every call gives ``allow_partial=True``: these cases are about which points match and why
the others are left out; without it any left-out point is an error, tests/compare/test_spectra.py.)

Each case is built so its answer is known: K and φ_K linear in f (linear interpolation is
exact), a predicted phase that wraps through ±180° (unwrapped, the interpolation is still
exact), errors of chosen sign and size at chosen points, the documented tolerances (0.1 % in
amplitude, 1e-9 relative in frequency) approached from both sides.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare import compare_spectra
from hydromount.compare.spectra import AMPLITUDE_RTOL
from hydromount.datasets.sweepfile import SweepData
from hydromount.errors import InputError, LeftOutRow


def _sweep(f, a, k, phi_deg, path="s.csv", left=()):
    f = np.atleast_1d(np.asarray(f, float))
    a = np.broadcast_to(np.asarray(a, float), f.shape).copy()
    k = np.broadcast_to(np.asarray(k, float), f.shape).copy()
    phi = np.radians(np.broadcast_to(np.asarray(phi_deg, float), f.shape))
    return SweepData(
        {"frequency": f, "amplitude": a, "K": k, "phi_K": phi}, path=path, rows_left_out=list(left)
    )


def test_each_point_reports_its_values_in_the_documented_units():
    """One point, K 400 N/mm measured and 420 predicted (+5 %), φ 30° and 33° (+3°), 1 mm:
    every field of the point in N/mm, degrees and mm."""
    meas = _sweep([10.0], 1e-3, 4.0e5, 30.0, "m.csv")
    pred = _sweep([10.0], 1e-3, 4.2e5, 33.0, "p.csv")
    (p,) = compare_spectra(meas, pred, allow_partial=True).to_dict()["points"]
    assert p["frequency_hz"] == 10.0
    assert_allclose(p["amplitude_mm"], 1.0, rtol=1e-15)
    assert_allclose(p["K_measured_N_per_mm"], 400.0, rtol=1e-15)
    assert_allclose(p["K_predicted_N_per_mm"], 420.0, rtol=1e-15)
    assert_allclose(p["K_error_percent"], 5.0, rtol=1e-12)
    assert_allclose(p["phi_K_measured_deg"], 30.0, rtol=1e-14)
    assert_allclose(p["phi_K_predicted_deg"], 33.0, rtol=1e-14)
    assert_allclose(p["phi_error_deg"], 3.0, rtol=1e-12)
    assert p["interpolated"] is False


def test_phase_error_is_wrapped_to_the_short_way_round():
    """Measured −179°, predicted +179°: the error is −2° (not +358°); the other way +2°."""
    meas = _sweep([5.0, 6.0], 1e-3, 3e5, [-179.0, 179.0], "m.csv")
    pred = _sweep([5.0, 6.0], 1e-3, 3e5, [179.0, -179.0], "p.csv")
    errs = [
        p["phi_error_deg"]
        for p in compare_spectra(meas, pred, allow_partial=True).to_dict()["points"]
    ]
    assert_allclose(errs, [-2.0, 2.0], rtol=1e-9)


def test_interpolation_through_a_wrapped_phase_and_an_unsorted_grid():
    """A predicted φ rising 2°/Hz through 180° written wrapped (…, 178°, 180°, −178°, …) and
    listed out of order; K linear in f.  Unwrapped after sorting, linear interpolation of a
    linear function is exact: at 10.5 Hz φ = 181° (error 0 against a measured −179°), at
    11.75 Hz 183.5° (−176.5°), and K the line's value.  Interpolating the wrapped values
    between 180° and −178° would give about 0° there."""
    f = np.array([12.0, 9.0, 10.0, 11.0, 8.0])
    phi = 172.0 + 2.0 * (f - 6.0)  # 184, 178, 180, 182, 176 [deg]
    wrapped = np.degrees(np.angle(np.exp(1j * np.radians(phi))))
    pred = _sweep(f, 2e-3, 2e5 + 1e4 * f, wrapped, "p.csv")
    meas = _sweep([10.5, 8.25, 11.75], 2e-3, 2e5 + 1e4 * np.array([10.5, 8.25, 11.75]),
                  [-179.0, 176.5, -176.5], "m.csv")  # fmt: skip
    d = compare_spectra(meas, pred, allow_partial=True).to_dict()
    assert d["points_interpolated"] == 3
    assert_allclose([p["K_error_percent"] for p in d["points"]], 0.0, atol=1e-9)
    assert_allclose([p["phi_error_deg"] for p in d["points"]], 0.0, atol=1e-9)
    assert all(p["interpolated"] for p in d["points"])


def test_frequency_match_within_1e_9_relative_and_the_range_ends():
    """A measured frequency within 1e-9 relative of a predicted one takes that point (not
    interpolated); 3e-9 off it is interpolated.  The range ends are inclusive; beyond them
    a point is left out, never extrapolated."""
    pf = np.array([4.0, 10.0, 20.0])
    pred = _sweep(pf, 1e-3, 1e4 * pf**2, 10.0, "p.csv")  # K not linear: interpolation shows
    eps = 0.5e-9
    mf = [10.0 * (1 + eps), 10.0 * (1 - eps), 10.0 * (1 + 3e-9), 4.0, 20.0, 4.0 * (1 - 3e-9),
          20.0 * (1 + 3e-9)]  # fmt: skip
    meas = _sweep(mf, 1e-3, 1e6, 10.0, "m.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    got = {p["frequency_hz"]: p["interpolated"] for p in res.points}
    assert got == {mf[0]: False, mf[1]: False, mf[2]: True, 4.0: False, 20.0: False}
    # a hit takes the grid's own K (1e6 N/m at 10 Hz: error 0), not an interpolation
    assert_allclose(res.points[0]["K_error_percent"], 0.0, atol=1e-12)
    outside = sorted(q["frequency_hz"] for q in res.left_out)
    assert outside == [mf[5], mf[6]]
    assert {q["reason"] for q in res.left_out} == {
        "outside the predicted frequency range at this amplitude"
    }


def test_one_predicted_frequency_cannot_be_interpolated():
    """A single predicted point at an amplitude: its own frequency is compared, any other is
    outside its (one-point) range."""
    pred = _sweep([10.0], 1e-3, 3e5, 20.0, "p.csv")
    meas = _sweep([10.0, 10.5], 1e-3, 3e5, 20.0, "m.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    assert [p["frequency_hz"] for p in res.points] == [10.0]
    assert [q["frequency_hz"] for q in res.left_out] == [10.5]


def test_amplitudes_match_within_a_tenth_of_a_percent():
    """AMPLITUDE_RTOL = 1e-3 relative to the measured amplitude: 0.9e-3 off matches, 1.1e-3
    off does not (and is left out with its reason)."""
    assert AMPLITUDE_RTOL == 1e-3
    pred = _sweep([10.0, 10.0], [1e-3 * (1 + 0.9e-3), 2e-3 * (1 + 1.1e-3)], 3e5, 20.0, "p.csv")
    meas = _sweep([10.0, 10.0], [1e-3, 2e-3], 3e5, 20.0, "m.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    assert [p["amplitude_mm"] for p in res.points] == [1.0]
    assert res.left_out == [
        {
            "frequency_hz": 10.0,
            "amplitude_mm": 2.0,
            "reason": "no predicted point at this amplitude",
        }
    ]
    # the same prediction for a measured amplitude 1.5 % below: relative to the measured one
    meas_neg = _sweep([10.0], -1e-3, 3e5, 20.0, "m.csv")
    pred_neg = _sweep([10.0], -1e-3 * (1 + 0.9e-3), 3e5, 20.0, "p.csv")
    assert (
        len(compare_spectra(meas_neg, pred_neg, allow_partial=True).points) == 1
    )  # |a|: a sign does not matter


def test_a_measured_K_of_zero_is_left_out():
    """K_meas = 0 has no relative error: left out with its reason, the other point compared."""
    meas = _sweep([5.0, 10.0], 1e-3, [0.0, 3e5], 20.0, "m.csv")
    pred = _sweep([5.0, 10.0], 1e-3, 3e5, 20.0, "p.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    assert [p["frequency_hz"] for p in res.points] == [10.0]
    assert res.left_out == [{"frequency_hz": 5.0, "amplitude_mm": 1.0, "reason": "measured K is 0"}]


def test_summary_figures_are_the_worst_with_sign_and_the_rms():
    """Errors +4 %, −6 %, +1 % in K and −1°, +0.5°, +2° in φ at 5, 10, 20 Hz: the worst are
    −6 % (at 10 Hz) and +2° (at 20 Hz), with sign; rms √((16+36+1)/3) and √((1+0.25+4)/3)."""
    f = np.array([5.0, 10.0, 20.0])
    meas = _sweep(f, 0.5e-3, 3e5, 20.0, "m.csv")
    pred = _sweep(f, 0.5e-3, 3e5 * np.array([1.04, 0.94, 1.01]), 20.0 + np.array([-1, 0.5, 2]),
                  "p.csv")  # fmt: skip
    res = compare_spectra(meas, pred, allow_partial=True)
    d = res.to_dict()
    assert_allclose(d["K_error_percent"], -6.0, rtol=1e-9)
    assert_allclose(d["phi_error_deg"], 2.0, rtol=1e-9)
    assert_allclose(d["K_error_rms_percent"], np.sqrt(53 / 3), rtol=1e-9)
    assert_allclose(d["phi_error_rms_deg"], np.sqrt(5.25 / 3), rtol=1e-9)
    assert d["worst_K_error_at"] == {"frequency_hz": 10.0, "amplitude_mm": 0.5}
    assert d["worst_phi_error_at"] == {"frequency_hz": 20.0, "amplitude_mm": 0.5}
    assert d["points_compared"] == 3
    assert d["points_interpolated"] == 0
    assert d["points_left_out"] == []
    assert d["measured"] == {"file": "m.csv", "rows_left_out": []}
    assert d["predicted"] == {"file": "p.csv", "rows_left_out": []}
    # the table has one row per point with bracketed units
    df = res.to_pandas()
    assert len(df) == 3
    assert_allclose(df["K_error [%]"], [4.0, -6.0, 1.0], rtol=1e-9)
    assert_allclose(df["frequency [Hz]"], f)
    assert "amplitude [mm]" in df.columns


def test_rows_left_out_of_either_file_are_reported():
    """A row each reader left out travels into the result under the file it came from."""
    meas = _sweep([10.0], 1e-3, 3e5, 20.0, "m.csv", [LeftOutRow(7, "empty cell in 'K'")])
    pred = _sweep([10.0], 1e-3, 3e5, 20.0, "p.csv", [LeftOutRow(9, "status failed: x")])
    d = compare_spectra(meas, pred, allow_partial=True).to_dict()
    assert d["measured"]["rows_left_out"] == [LeftOutRow(7, "empty cell in 'K'").to_dict()]
    assert d["predicted"]["rows_left_out"] == [LeftOutRow(9, "status failed: x").to_dict()]


def test_nothing_comparable_names_both_files_the_amplitudes_and_the_reason():
    """The error names the measured file (where), the prediction, both amplitude lists in mm
    and the first point's reason."""
    meas = _sweep([5.0, 10.0, 10.0], [1e-3, 1e-3, 2e-3], 3e5, 20.0, "m.csv")
    pred = _sweep([5.0, 10.0], 0.5e-3, 3e5, 20.0, "p.csv")
    with pytest.raises(InputError) as err:
        compare_spectra(meas, pred, allow_partial=True)
    assert str(err.value) == (
        "m.csv: no measured point can be compared with the prediction p.csv: measured "
        "amplitudes [1.0, 2.0] mm, predicted [0.5] mm (no predicted point at this amplitude)"
    )
    assert err.value.file == "m.csv"
    out = _sweep([50.0], 1e-3, 3e5, 20.0, "m.csv")
    with pytest.raises(InputError, match=r"\(outside the predicted frequency range"):
        compare_spectra(out, _sweep([5.0, 10.0], 1e-3, 3e5, 20.0, "p.csv"), allow_partial=True)


def test_two_predicted_frequencies_are_enough_to_interpolate():
    """The smallest grid that can be interpolated: two points, K and φ linear between them
    (exact); a measured point beyond either end is left out."""
    pred = _sweep([10.0, 20.0], 1e-3, [3e5, 4e5], [20.0, 30.0], "p.csv")
    meas = _sweep([12.5, 25.0], 1e-3, 3.25e5, 22.5, "m.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    (p,) = res.points
    assert p["interpolated"] is True
    assert_allclose([p["K_error_percent"], p["phi_error_deg"]], 0.0, atol=1e-9)
    assert [q["frequency_hz"] for q in res.left_out] == [25.0]


def test_measured_columns_of_different_lengths_are_refused():
    """A measured sweep whose K column is one short cannot be paired row by row: an error,
    not a silently dropped point."""
    meas = _sweep([5.0, 10.0], 1e-3, 3e5, 20.0, "m.csv")
    meas.values["K"] = meas.values["K"][:1]
    with pytest.raises(ValueError, match="zip"):
        compare_spectra(meas, _sweep([5.0, 10.0], 1e-3, 3e5, 20.0, "p.csv"), allow_partial=True)


def test_both_tolerances_are_inclusive():
    """ "Within" the tolerance includes it: binary fractions make the differences exact.  An
    amplitude X = 1000/2^20 m (0.954 mm) against 1001/2^20 m differs by exactly 1e-3 X; a
    frequency 1e9/2^26 Hz (14.9 Hz) against (1e9 + 1)/2^26 Hz by exactly 1e-9 f.  Both
    match (the frequency as a hit, not interpolated)."""
    a, f = 1000 / 2**20, 1e9 / 2**26
    assert abs(1001 / 2**20 - a) == AMPLITUDE_RTOL * a  # exactly at the tolerance
    assert abs((1e9 + 1) / 2**26 - f) == 1e-9 * f
    meas = _sweep([f], a, 3e5, 20.0, "m.csv")
    pred = _sweep([(1e9 + 1) / 2**26, 20.0], 1001 / 2**20, [3e5, 4e5], 20.0, "p.csv")
    (p,) = compare_spectra(meas, pred, allow_partial=True).points
    assert p["interpolated"] is False
    assert_allclose(p["K_error_percent"], 0.0, atol=1e-12)


def test_only_a_measured_K_of_exactly_zero_is_left_out():
    """K = 1 N/m is small but has a relative error (+100 % against 2 N/m predicted); the
    points after a left-out one are still compared (the loop goes on)."""
    meas = _sweep([5.0, 10.0, 20.0], 1e-3, [0.0, 1.0, 3e5], 20.0, "m.csv")
    pred = _sweep([5.0, 10.0, 20.0], 1e-3, [3e5, 2.0, 3e5], 20.0, "p.csv")
    res = compare_spectra(meas, pred, allow_partial=True)
    assert [p["frequency_hz"] for p in res.points] == [10.0, 20.0]
    assert_allclose(res.points[0]["K_error_percent"], 100.0, rtol=1e-12)


def test_repr_and_the_frame_of_one_point_and_of_none():
    """repr counts the points; a one-point result's frame has that point's fields as columns,
    an empty result (made directly) an empty frame."""
    from hydromount.compare import SpectraResult

    meas = _sweep([5.0, 10.0], 1e-3, 3e5, 20.0, "m.csv")
    res = compare_spectra(meas, _sweep([5.0], 1e-3, 3.3e5, 20.0, "p.csv"), allow_partial=True)
    # K 3.3e5 against 3e5 N/m: +10 % exactly (to the 6 digits a repr shows), phi_K the same
    assert repr(res) == "SpectraResult(points=1, left_out=1, K_error_percent=10, phi_error_deg=0)"
    df = res.to_pandas()
    assert len(df) == 1
    assert_allclose(df["K_error [%]"], [10.0], rtol=1e-12)
    assert "interpolated" in df.columns
    assert repr(SpectraResult(meas, meas)) == "SpectraResult(points=0, left_out=0)"
    empty = SpectraResult(meas, meas).to_pandas()
    assert len(empty) == 0
    assert len(empty.columns) == 0


def test_nothing_comparable_message_rounds_amplitudes_and_reports_the_first_reason():
    """Amplitudes in mm to 6 decimals (1 nm: no float noise, 1.23456789 mm → 1.234568); the
    first left-out point's reason (here: outside the frequency range, the second point's is
    another); an empty measured sweep says 'no points'."""
    meas = _sweep([50.0, 10.0], [1.23456789e-3, 2e-3], 3e5, 20.0, "m.csv")
    pred = _sweep([5.0, 10.0], [1.23456789e-3, 0.51234567e-3], 3e5, 20.0, "p.csv")
    with pytest.raises(InputError) as err:
        compare_spectra(meas, pred, allow_partial=True)
    assert str(err.value) == (
        "m.csv: no measured point can be compared with the prediction p.csv: measured "
        "amplitudes [1.234568, 2.0] mm, predicted [0.512346, 1.234568] mm (outside the "
        "predicted frequency range at this amplitude)"
    )
    none = SweepData({k: np.empty(0) for k in ("frequency", "amplitude", "K", "phi_K")},
                     path="e.csv")  # fmt: skip
    with pytest.raises(InputError, match=r"measured amplitudes \[\] mm, .* \(no points\)$"):
        compare_spectra(none, pred, allow_partial=True)
