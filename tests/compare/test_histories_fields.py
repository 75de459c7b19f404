"""Every figure of ``compare --json`` against the synthetic records' known truth.

The records of ``compare_synth`` have x = X sin ψ and F_T = Σ F̂_m sin(mψ + φ_m) with chosen
F̂_m, φ_m, so each record's K, φ_K, loop area, harmonic percentages, p1 minimum, window and
cycle counts are known in closed form; the errors between two records follow from them.
The checks of the comparator (different test points, amplitudes, metadata) are asserted
with the exact message, which names both records.
"""

import warnings
from pathlib import Path

import numpy as np
import pytest
from compare_synth import P1_MEAN_PA, X_M, assert_errors_300_35_vs_360_40, record
from numpy.testing import assert_allclose

from hydromount.compare import compare_analyses, compare_histories, compare_timehistory
from hydromount.compare.histories import _is_params
from hydromount.datasets.paramfile import builtin_params
from hydromount.datasets.timehistory import TimeHistory, write_timehistory
from hydromount.errors import InputError, LeftOutRow, MetadataWarning

PURE = ((1, 300.0, np.radians(35.0)),)
#: Under mutation testing every function is wrapped in a trampoline (functools.wraps sets
#: __wrapped__), which adds stack frames: a stacklevel then points into the wrapper.
_TRAMPOLINED = hasattr(compare_histories, "__wrapped__")


def _assert_points_at_this_file(w):
    """The warning is attributed to the caller, not to the library's own line (stacklevel):
    exactly the caller's file, except under mutmut, whose wrappers add frames in between."""
    assert Path(w.filename).name not in ("histories.py", "records.py")
    if not _TRAMPOLINED:
        assert w.filename == __file__


@pytest.fixture(scope="module")
def pair():
    """Measured: 3.4 cycles at 10 Hz, 200 samples per cycle, metadata X 0.505 mm (1 % off the
    true 0.5 mm: no warning), a row the reader left out.  Predicted: F̂_1 ×1.2 at 40° lead,
    second harmonic 12 N, third 12 N, F_T0 = −40 N; p1 swing ×1.1."""
    m = record(cycles=3.4)
    m.amplitude_m = 0.505e-3
    m.rows_left_out = [LeftOutRow(12, "empty cell in 'x'")]
    ph = ((1, 360.0, np.radians(40.0)), (2, 12.0, 0.7), (3, 12.0, -1.1))
    p = record(cycles=5, harmonics=ph, mean_n=-40.0, source="predicted", frequency_hz=10.0)
    p.signals["p1"] = P1_MEAN_PA + 1.1 * (p.signals["p1"] - P1_MEAN_PA)
    return m, p, compare_histories(m, p)


def test_each_record_s_figures(pair):
    """The measured side: the fitted f and X beside the metadata ones, no sine-fit residual,
    3.4 cycles of which 3 whole ones used, the window starting three periods before the end
    (t_end = t_last + Δt/2 = 0.33975 s), K = 600 N/mm and φ_K = 35° (Eq. 34), the harmonic
    percentages 8 and 4 (then 0, 0), p1's minimum, the rows the reader left out.  Exact
    synthetic data: 1e-9 is rounding (the fit's xtol 1e-12)."""
    m, _p, res = pair
    d = res.to_dict()["measured"]
    assert d["file"] == "<measured record>"
    assert_allclose(d["frequency_hz"], 10.0, rtol=1e-9)
    assert d["frequency_metadata_hz"] == 10.0
    assert_allclose(d["amplitude_mm"], 0.5, rtol=1e-9)
    assert_allclose(d["amplitude_metadata_mm"], 0.505, rtol=1e-12)
    assert d["sine_fit_residual_percent"] < 1e-7
    assert_allclose(d["cycles_in_record"], 3.4, rtol=1e-9)
    assert d["cycles_used"] == 3
    assert_allclose(d["settled_from_s"], 0.33975 - 0.3, rtol=1e-9)  # 3 fitted periods
    assert_allclose(d["K_N_per_mm"], 600.0, rtol=1e-9)
    assert_allclose(d["phi_K_deg"], 35.0, rtol=1e-9)
    assert_allclose(d["F_T_harmonics_percent"]["2"], 8.0, rtol=1e-9)
    assert_allclose(d["F_T_harmonics_percent"]["3"], 4.0, rtol=1e-9)
    assert sorted(d["F_T_harmonics_percent"]) == ["2", "3", "4", "5"]
    assert d["F_T_harmonics_percent"]["5"] < 1e-9
    window = m.signals["p1"][m.t >= d["settled_from_s"]]
    assert_allclose(d["p1_min_kPa"], window.min() * 1e-3, rtol=1e-12)
    assert d["rows_left_out"] == [{"row": 12, "reason": "empty cell in 'x'"}]
    assert d["F_T_mean_N"] == pytest.approx(0.0, abs=1e-9)


def test_loop_area_and_energy_loss_angle_of_each_record(pair):
    """Predicted: W = π F̂_1 X sin φ_1 = π · 360 · 0.5e-3 · sin 40° (the 2nd and 3rd harmonics
    of F_T do no work against a sinusoidal x: exact to rounding once the polygon factor is
    removed); the energy loss angle is then φ_K = 40°, not flagged; measured likewise 35°."""
    _m, _p, res = pair
    pred = res.to_dict()["predicted"]
    assert_allclose(pred["loop_area_J"], np.pi * 360.0 * X_M * np.sin(np.radians(40.0)), 1e-9)
    assert_allclose(pred["loss_angle_energy_deg"], 40.0, rtol=1e-9)
    assert pred["loss_angle_flag"] is False
    assert_allclose(pred["F_T_mean_N"], -40.0, rtol=1e-9)
    assert_allclose(pred["F_T_harmonics_percent"]["2"], 100 * 12 / 360, rtol=1e-9)
    meas = res.to_dict()["measured"]
    assert_allclose(meas["loss_angle_energy_deg"], 35.0, rtol=1e-9)
    assert_allclose(meas["loop_area_J"], np.pi * 300 * X_M * np.sin(np.radians(35.0)), 1e-9)
    assert meas["loss_angle_flag"] is False


def test_sine_fit_residual_in_percent():
    """x with a 3 % third harmonic over 4 whole cycles: 3 % of X/√2 left by the sine fit
    (orthogonal over whole cycles; the free ω moves it by < 1 %), under the 5 % limit."""
    m = record(cycles=4)
    psi = 2 * np.pi * 10.0 * m.t
    m.x = X_M * (np.sin(psi) + 0.03 * np.sin(3 * psi + 0.5))
    res = compare_histories(m, record(cycles=3))
    d = res.to_dict()["measured"]
    assert_allclose(d["sine_fit_residual_percent"], 3.0, rtol=1e-2)
    # in percent of the fit's own relative residual, exactly (the definition)
    rel = np.sqrt(np.mean((res.measured.x - res.measured.sine(res.measured.t)) ** 2))
    x_rms = res.measured.sine.amplitude_m / np.sqrt(2)
    assert_allclose(d["sine_fit_residual_percent"], 100 * rel / x_rms, rtol=1e-9)


def test_errors_between_the_records(pair):
    """K error = 100 (720/600 − 1) = +20 %, φ error = +5°, loss-angle error ≈ +5°, harmonic
    ratios 12/24 = 0.5 and 12/12 = 1, the p1 minimum 10 % deeper (its swing ×1.1), the area
    error from the two closed forms (exact data: 1e-9)."""
    _m, _p, res = pair
    d = res.to_dict()
    assert_errors_300_35_vs_360_40(d)
    swing_min = (res.measured.p1 - P1_MEAN_PA).min()  # the measured window's swing minimum
    assert_allclose(d["p1_min_error_kPa"], 0.1 * swing_min * 1e-3, rtol=2e-3)  # 200/cycle
    assert d["keep_mean"] is False
    assert d["params"] is None
    assert d["loss_angle_flag"] is False
    assert "gaps" not in d


def test_phase_error_wraps_the_short_way_round():
    """Measured φ_K = 170°, predicted −170° (= 190°): the error is +20°, not −340°."""
    m = record(cycles=3, harmonics=((1, 300.0, np.radians(170.0)),))
    p = record(cycles=3, harmonics=((1, 300.0, np.radians(-170.0)),), source="predicted")
    assert_allclose(compare_histories(m, p).to_dict()["phi_error_deg"], 20.0, rtol=1e-9)


def test_no_harmonic_ratio_where_the_measured_harmonic_is_absent():
    """A measured F_T without a 2nd or 3rd harmonic (exactly 0, below 1e-9 of F̂_1): no ratio;
    one of 5e-9 F̂_1 (above the threshold, still resolved to 1e-4 of itself) has one; with
    M = 1 there are no harmonics 2 and 3 at all."""
    m = record(cycles=3, harmonics=PURE)
    d = compare_histories(m, record(cycles=3, source="predicted")).to_dict()
    assert d["harmonic_ratio_2"] is None
    assert d["harmonic_ratio_3"] is None
    tiny = record(cycles=3, harmonics=(*PURE, (2, 300 * 5e-9, 0.0)))
    pred = record(cycles=3, harmonics=(*PURE, (2, 300 * 5e-9 * 3, 0.0)), source="predicted")
    assert_allclose(compare_histories(tiny, pred).to_dict()["harmonic_ratio_2"], 3.0, rtol=1e-4)
    one = compare_histories(record(cycles=3), record(cycles=3), harmonics=1).to_dict()
    assert one["harmonic_ratio_2"] is None
    assert one["harmonic_ratio_3"] is None
    assert one["measured"]["F_T_harmonics_percent"] == {}


def test_records_at_different_frequencies_are_refused_by_name():
    """2.1 % apart is not the same test point (limit 2 %): the message names both records,
    both frequencies, the difference and the limit; 1.9 % apart is compared."""
    m = record(cycles=4)
    far = record(cycles=4, frequency_hz=10.21, source="predicted")
    with pytest.raises(InputError) as err:
        compare_histories(m, far)
    assert str(err.value) == (
        "the measured record (<measured record>) is at 10 Hz but the predicted one "
        "(<predicted record>) at 10.21 Hz (+2.1 %, limit ±2 %): not the same test point"
    )
    below = record(cycles=4, frequency_hz=9.79, source="predicted")
    with pytest.raises(InputError, match=r"at 9\.79 Hz \(-2\.1 %, limit ±2 %\)"):
        compare_histories(m, below)
    near = compare_histories(m, record(cycles=4, frequency_hz=10.19, source="predicted"))
    assert_allclose(near.to_dict()["predicted"]["frequency_hz"], 10.19, rtol=1e-9)


def test_predicted_amplitude_off_by_more_than_2_percent_warns_at_the_caller():
    """X 0.52 mm predicted against 0.5 mm measured (+4 %): a MetadataWarning naming both and
    the difference, attributed to the caller's line (stacklevel); 0.509 mm (+1.8 %) is quiet."""
    m = record(cycles=3)
    with pytest.warns(MetadataWarning) as rec:
        compare_histories(m, record(cycles=3, amplitude_m=0.52e-3, source="predicted"))
    (w,) = [r for r in rec if "nonlinear in X" in str(r.message)]
    assert str(w.message) == (
        "the measured record (<measured record>) has X = 0.5 mm but the predicted one "
        "(<predicted record>) X = 0.52 mm (+4.0 %, more than ±2 %); the mount is nonlinear in X"
    )
    _assert_points_at_this_file(w)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        compare_histories(m, record(cycles=3, amplitude_m=0.509e-3, source="predicted"))


def test_metadata_amplitude_warning_names_the_record_and_points_at_the_caller():
    """x of 0.5 mm under metadata 0.53 mm (+6 %): the analyser's warning names the record and
    both amplitudes; metadata 0.51 mm (the fitted 0.5 mm is −1.96 % of it) is quiet, and
    metadata 0 means 'not given'."""
    m = record(cycles=3)
    m.amplitude_m = 0.53e-3
    with pytest.warns(MetadataWarning) as rec:
        compare_histories(m, record(cycles=3))
    (w,) = list(rec)
    assert str(w.message) == (
        "<measured record>: x has amplitude 0.5 mm but the metadata says 0.53 mm (-5.7 %, "
        "more than ±2 %); the scores use the fitted amplitude"
    )
    _assert_points_at_this_file(w)
    quiet = record(cycles=3)
    quiet.amplitude_m = 0.51e-3  # fitted 0.5 is −1.96 % of it
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        compare_histories(quiet, record(cycles=3))
        quiet.amplitude_m = 0.0
        compare_histories(quiet, record(cycles=3))


def test_options_reach_both_records():
    """keep_mean, harmonics and settle_tolerance are applied to measured and predicted alike:
    with M = 3 each side reports harmonics 2 and 3 only; keep_mean keeps the −40 N mean."""
    m = record(cycles=3)
    p = record(cycles=3, mean_n=-40.0, source="predicted")
    d = compare_histories(m, p, harmonics=3, keep_mean=True).to_dict()
    for side in ("measured", "predicted"):
        assert sorted(d[side]["F_T_harmonics_percent"]) == ["2", "3"]
    assert d["keep_mean"] is True
    assert_allclose(d["predicted"]["F_T_mean_N"], -40.0, rtol=1e-9)
    res = compare_histories(m, p, keep_mean=True)
    assert_allclose(res.predicted.F_T.mean(), -40.0, rtol=1e-9)  # the mean is in the samples
    assert_allclose(res.predicted.harmonics.mean, -40.0, rtol=1e-9)
    removed = compare_histories(m, p)
    assert abs(removed.predicted.F_T.mean()) < 1e-9
    assert removed.predicted.harmonics.mean == 0.0


def test_frame_and_repr(pair):
    """to_pandas: the measured window in the CSV's units (x in mm, p1 in kPa) beside the
    prediction on its samples; repr names the record and the scores."""
    _m, _p, res = pair
    df = res.to_pandas()
    assert list(df.columns) == ["t [s]", "x [mm]", "F_T [N]", "F_T_predicted [N]",
                                "p1 [kPa]", "p1_predicted [kPa]"]  # fmt: skip
    assert_allclose(df["x [mm]"], res.measured.x * 1e3, rtol=1e-15)
    assert_allclose(df["p1 [kPa]"], res.measured.p1 / 1e3, rtol=1e-15)
    assert_allclose(df["p1_predicted [kPa]"], res.aligned["p1"] / 1e3, rtol=1e-15)
    assert_allclose(df["F_T_predicted [N]"], res.aligned["F_T"], rtol=1e-15)
    assert_allclose(df["t [s]"], res.measured.t, rtol=1e-15)
    r = repr(res)
    assert r.startswith(
        "CompareResult(measured='<measured record>', params=None, K_error_percent=20,"
    )
    assert "phi_error_deg=5," in r
    assert "keep_mean" not in r  # numbers only
    named = compare_analyses(res.measured, res.predicted, params_name="mount-7")
    assert repr(named).startswith("CompareResult(measured='<measured record>', params='mount-7'")
    assert named.to_dict()["params"] == "mount-7"
    no_p1 = compare_histories(record(cycles=3), record(cycles=3, with_p1=False)).to_pandas()
    assert "p1 [kPa]" not in no_p1.columns


def test_what_counts_as_a_parameter_set(tmp_path):
    """MountParams, a built-in name, a .toml file, a missing file and a file that is not a
    hydromount CSV are parameter sets; a .csv, a file whose first non-blank line is a
    '# hydromount:' header, and a record in memory are not."""
    assert _is_params(builtin_params("kim-singh-1993-N"))
    assert _is_params("kim-singh-1993-N")
    assert _is_params(tmp_path / "m.TOML")
    assert not _is_params(tmp_path / "m.CSV")
    assert _is_params(str(tmp_path / "missing"))
    assert not _is_params(record(cycles=2))
    assert not _is_params(42)
    header = tmp_path / "data.txt"
    header.write_text("\n  \n#  hydromount: timehistory\nt [s],x [mm]\n", encoding="utf-8")
    assert not _is_params(header)
    other = tmp_path / "mount.ini"
    other.write_text("\n[mount]\nname = 'x'\n# hydromount: later\n", encoding="utf-8")
    assert _is_params(other)
    empty = tmp_path / "empty.dat"
    empty.write_text("", encoding="utf-8")
    assert _is_params(empty)
    assert _is_params(tmp_path)  # a directory: not a file, so load_params will say why


def test_a_record_file_without_the_csv_suffix_is_read_as_a_record(tmp_path):
    """A time-history file named .txt (its first line the hydromount header) is a record,
    compared as such: against itself every error is 0."""
    th = record(cycles=3)
    path = write_timehistory(tmp_path / "m.csv", th)
    txt = tmp_path / "m.txt"
    txt.write_text(path.read_text(encoding="utf-8"), encoding="utf-8")
    d = compare_timehistory(path, txt, harmonics=4).to_dict()
    assert d["params"] is None
    assert d["keep_mean"] is False
    assert d["predicted"]["file"] == str(txt)
    assert_allclose(d["K_error_percent"], 0.0, atol=1e-9)
    assert sorted(d["predicted"]["F_T_harmonics_percent"]) == ["2", "3", "4"]


def test_compare_timehistory_passes_its_options_on(tmp_path):
    """Records in memory and options: keep_mean keeps the predicted −40 N, harmonics = 2
    leaves one percentage; a gap is refused unless allow_gaps."""
    m = record(cycles=3)
    p = record(cycles=3, mean_n=-40.0, source="predicted")
    d = compare_timehistory(m, p, keep_mean=True, harmonics=2).to_dict()
    assert d["keep_mean"] is True
    assert sorted(d["measured"]["F_T_harmonics_percent"]) == ["2"]
    assert sorted(d["predicted"]["F_T_harmonics_percent"]) == ["2"]
    keep = np.ones(len(p.t), bool)
    keep[100:130] = False
    gappy = TimeHistory(t=p.t[keep], x=p.x[keep], F_T=p.F_T[keep], frequency_hz=10.0,
                        amplitude_m=X_M)  # fmt: skip
    with pytest.raises(InputError, match="a gap of"):
        compare_timehistory(m, gappy)
    g = compare_timehistory(m, gappy, allow_gaps=True).to_dict()["gaps"]
    assert [x["record"] for x in g] == ["predicted"]
    assert_allclose(g[0]["intervals"], 31.0, rtol=1e-9)
    # settle_tolerance reaches the analysis: F_T growing 5 % over 6 cycles changes ~0.8 %
    # a cycle, so the default 1 % keeps the last two, a 50 % tolerance every one
    drift = record(cycles=6)
    drift.F_T = drift.F_T * (1 + 0.05 * drift.t / drift.t[-1])
    assert compare_timehistory(drift, p).to_dict()["measured"]["cycles_used"] < 6
    loose = compare_timehistory(drift, p, settle_tolerance=0.5).to_dict()
    assert loose["measured"]["cycles_used"] == 6


def test_scores_do_not_depend_on_an_offset_of_x_a_preload_or_the_start_time():
    """The same test point logged with an LVDT offset of 3 mm, a −800 N preload and a clock
    starting at 12.3 s gives the same scores as the plain record (known invariances: the sine
    fit's offset is removed from x, F_T's mean from F_T, and phases are taken against x).
    1e-7: the fitted offset and t0 are exact to ~1e-12 of their size."""
    m = record(cycles=4.3)
    p = record(cycles=5, harmonics=((1, 330.0, 0.7), (2, 20.0, 0.1)), source="predicted")
    plain = compare_histories(m, p).to_dict()
    moved = record(cycles=4.3, t_start=12.3, mean_n=-800.0)
    moved.x = moved.x + 3e-3
    d = compare_histories(moved, p).to_dict()
    keys = ("K_error_percent", "phi_error_deg", "loop_area_error_percent", "loop_shape_distance",
            "loss_angle_energy_error_deg", "harmonic_ratio_2")  # fmt: skip
    for key in keys:
        assert_allclose(d[key], plain[key], rtol=1e-7, atol=1e-9)
    for sig in ("F_T", "p1"):
        # p1 was not changed: its nrmse is ~1e-14 on both, rounding (atol)
        assert_allclose(d[sig]["fit_percent"], plain[sig]["fit_percent"], rtol=1e-7)
        assert_allclose(d[sig]["nrmse"], plain[sig]["nrmse"], rtol=1e-7, atol=1e-9)
    assert_allclose(d["measured"]["F_T_mean_N"], -800.0, rtol=1e-9)
    assert_allclose(d["measured"]["amplitude_mm"], 0.5, rtol=1e-9)  # not 3.5
    # and the prediction's own offset is removed from its loop
    p_off = record(cycles=5, harmonics=((1, 330.0, 0.7), (2, 20.0, 0.1)), source="predicted")
    p_off.x = p_off.x - 1e-3
    shifted = compare_histories(m, p_off).to_dict()
    assert_allclose(shifted["loop_shape_distance"], plain["loop_shape_distance"], rtol=1e-7)


def test_the_flag_is_raised_when_either_record_is_nonlinear():
    """Only the measured loop is not described by its first harmonic (x's second harmonic
    doing work, as in test_histories): the comparison is flagged; either way round."""
    m = record(cycles=4, harmonics=((1, 300.0, 0.3), (2, 200.0, 0.2)))
    psi = 2 * np.pi * 10.0 * m.t
    m.x = X_M * (np.sin(psi) + 0.04 * np.sin(2 * psi + 0.2 - np.pi / 2))
    plain = record(cycles=4, harmonics=((1, 300.0, 0.3), (2, 200.0, 0.2)), source="predicted")
    d = compare_histories(m, plain).to_dict()
    assert d["loss_angle_flag"] is True
    assert d["measured"]["loss_angle_flag"] is True
    assert d["predicted"]["loss_angle_flag"] is False
    assert compare_histories(plain, m).to_dict()["loss_angle_flag"] is True


def test_defaults_of_compare_timehistory():
    """Called with two records only: the mean removed, M = 5 (harmonics 2–5 reported), gaps
    refused (as documented)."""
    d = compare_timehistory(record(cycles=3), record(cycles=3, source="predicted")).to_dict()
    assert d["keep_mean"] is False
    assert sorted(d["measured"]["F_T_harmonics_percent"]) == ["2", "3", "4", "5"]
    assert d["params"] is None


def test_a_nameless_parameter_set_is_named_by_what_was_passed(monkeypatch):
    """A MountParams without a name: ``params`` is its text form (the simulator is replaced
    by a stand-in that returns a record at the requested point, as in test_compare_params)."""
    from dataclasses import replace as dc_replace

    import hydromount.simulate

    class _Steady:
        def __init__(self, f, x):
            self.f, self.x = f, x

        def to_timehistory(self):
            return record(frequency_hz=self.f, amplitude_m=self.x, cycles=3, source="predicted")

    monkeypatch.setattr(
        hydromount.simulate, "steady_state", lambda p, f, x: _Steady(f, x), raising=False
    )
    nameless = dc_replace(builtin_params("kim-singh-1993-N"), name=None)
    d = compare_timehistory(record(cycles=3), nameless).to_dict()
    assert d["params"] == str(nameless)
    assert d["predicted"]["file"] == f"<simulated from {nameless}>"
    named = compare_timehistory(record(cycles=3), "kim-singh-1993-N").to_dict()
    assert named["params"] == "kim-singh-1993-N"


def test_parameter_files_by_suffix_and_unreadable_files(tmp_path, monkeypatch):
    """A .toml is a parameter file whatever its first line says; a file of bytes that are not
    UTF-8 is read with replacement (not a hydromount header: a parameter file); only '#',
    spaces and tabs may precede 'hydromount:'; a file that cannot be opened is left to
    load_params to report."""
    odd = tmp_path / "looks-like-a-record.toml"
    odd.write_text("# hydromount: timehistory\n", encoding="utf-8")
    assert _is_params(odd)
    binary = tmp_path / "blob.dat"
    binary.write_bytes(b"\xff\xfe\x00\x81 not text\n")
    assert _is_params(binary)
    x_first = tmp_path / "x.txt"
    x_first.write_text("X hydromount: timehistory\n", encoding="utf-8")
    assert _is_params(x_first)
    tabbed = tmp_path / "tabbed.txt"
    tabbed.write_text("\t# \thydromount: sweep\n", encoding="utf-8")
    assert not _is_params(tabbed)
    locked = tmp_path / "locked.txt"
    locked.write_text("# hydromount: timehistory\n", encoding="utf-8")

    def refuse(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(type(locked), "open", refuse)
    assert _is_params(locked)
