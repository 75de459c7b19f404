"""Track fits against known truth: Table 1, synthetic flowmeter data, laws, weights, invariances.

Tolerances follow from the noise the synthetic generator puts in.  Readings: q (1 + ε_q) with
σ_q = 0.5 %, Δp (1 + ε_r) + ε_a with σ_r = 1 %, σ_a = 0.002 kPa.  For Δp = k q² the relative
noise of a reading is then ≈ sqrt(σ_r² + (2 σ_q)²) = 1.41 %, and the OLS estimate through the
origin has the standard deviation (:func:`_ols_sd`)

    sd(k̂) = sqrt(Σ x_i² σ_i²) / Σ x_i²,   x_i = q_i²,  σ_i = 1.41 % · k x_i,

≈ 0.66 % of k for the three meters' 36 readings (the high-q readings dominate: the effective
number of readings is Σx²²/Σx⁴ ≈ 4.5).  Each recovery is checked to 4 such deviations (a chance
of 6e-5 per check of a false failure; the seeds are fixed anyway).  The errors-in-q bias of
order 3 σ_q² ≈ 0.008 % is far below that.  The OLS standard error s²(AᵀA)⁻¹ assumes equal
variances and is ~3× too small for such relative noise; that is what ``--weights relative``
is for (tested below).
"""

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.datasets.provenance import sha256
from hydromount.datasets.synthetic.track import track_readings, write_track_csv
from hydromount.datasets.track import TrackData, read_track
from hydromount.errors import InputError
from hydromount.identify.fragments import track_fragment
from hydromount.identify.track import fit_track
from hydromount.params import TrackPath

TABLE_1 = {  # code: (path, l [cm], k [kPa/lpm²], C_du)
    "A2": (2, 18.6, 2.064, 0.310),
    "N2": (2, 5.0, 0.958, 0.455),
    "N1": (1, 16.1, 0.529, 0.612),
    "A1": (1, 2.5, 0.305, 0.806),
}
AREA_CM2 = 0.2726
HYPO = settings(max_examples=12, deadline=None, derandomize=True)


def _ols_sd(r, k) -> float:
    """sd of the OLS k̂ under the generator's noise model (see the module docstring) [kPa/lpm²]."""
    q = np.abs(r.q_m3_s[r.in_range]) / laws.LPM_M3_S
    x = q * q
    rel = np.hypot(r.noise["dp_noise_rel"], 2 * r.noise["q_noise_rel"])
    sig = np.hypot(rel * k * x, r.noise["dp_noise_kPa"])
    return float(np.sqrt(np.sum(x**2 * sig**2)) / np.sum(x**2))


def _data(r) -> TrackData:
    """The readings the reader would keep, without a file (for fast loops)."""
    m = r.in_range
    return TrackData(
        r.channel,
        r.path,
        r.length_cm * 1e-2,
        r.area_cm2 * 1e-4,
        r.density_kg_m3,
        r.q_m3_s[m],
        r.dp_pa[m],
        np.arange(m.sum()) + 1,
        f"<{r.channel}{r.path}>",
    )


@pytest.mark.parametrize("code", list(TABLE_1))
def test_table_1_discharge_coefficients_from_its_k(code):
    _path, _l, k, cdu = TABLE_1[code]
    # Table 1 prints C_du to three decimals; A = 0.2726 cm², ρ = 1059 kg/m³
    c = laws.discharge_coefficient(laws.k_kpa_lpm_to_si(k), AREA_CM2 * 1e-4, 1059.0)
    assert round(c, 3) == cdu


def test_recovers_the_four_k_of_table_1_from_synthetic_flowmeter_files(tmp_path):
    files = []
    for i, (code, (path, length, k, _c)) in enumerate(TABLE_1.items()):
        r = track_readings(
            truth={"k_kPa_per_lpm2": k}, channel=code[0], path=path, length_cm=length, seed=10 + i
        )
        files.append((write_track_csv(tmp_path / f"{code}.csv", r), r))
    fits = fit_track([read_track(f) for f, _r in files])
    assert [f.name for f in fits] == list(TABLE_1)
    for fit, (_f, r) in zip(fits, files, strict=True):
        _path, length, k, cdu = TABLE_1[fit.name]
        assert abs(fit.k_kPa_per_lpm2 - k) < 4 * _ols_sd(r, k)
        assert fit.length_cm == pytest.approx(length)
        assert fit.rows_used == r.in_range.sum()
        assert len(fit.rows_left_out) == 3
        # C_du moves by half of k's relative error: 4 sd ≈ 1.3 % of k → < 0.7 % of C_du
        assert abs(fit.discharge_coefficient - cdu) < 0.5 * 4 * _ols_sd(r, k) / k * cdu + 0.0005
        assert fit.discharge_coefficient_stderr == pytest.approx(
            fit.discharge_coefficient * fit.k_stderr_kPa_per_lpm2 / (2 * fit.k_kPa_per_lpm2)
        )


def test_ols_is_the_textbook_estimate_and_lmfit_gives_the_same_stderr():
    import lmfit

    r = track_readings(seed=5)
    fit = fit_track(_data(r))[0]
    q, dp = fit.q_lpm, fit.dp_kPa
    x = q * np.abs(q)
    k = np.sum(x * dp) / np.sum(x * x)
    s2 = np.sum((dp - k * x) ** 2) / (len(q) - 1)
    assert_allclose(fit.k_kPa_per_lpm2, k, rtol=1e-13)
    assert_allclose(fit.k_stderr_kPa_per_lpm2, np.sqrt(s2 / np.sum(x * x)), rtol=1e-12)
    model = lmfit.Model(lambda q, k: k * q * np.abs(q))
    res = model.fit(dp, q=q, k=1.0)
    assert_allclose(res.params["k"].value, fit.k_kPa_per_lpm2, rtol=1e-7)
    assert_allclose(res.params["k"].stderr, fit.k_stderr_kPa_per_lpm2, rtol=1e-5)


def test_confidence_interval_is_t_times_stderr():
    from scipy import stats

    fit = fit_track(_data(track_readings(seed=6)), confidence=0.95)[0]
    lo, hi = fit.confidence["k_kPa_per_lpm2"]
    t = stats.t.ppf(0.975, fit.rows_used - 1)
    assert_allclose((hi - lo) / 2, t * fit.k_stderr_kPa_per_lpm2, rtol=1e-12)


@HYPO
@given(k=st.floats(0.1, 5.0), seed=st.integers(0, 10_000))
def test_random_quadratic_laws_are_recovered(k, seed):
    r = track_readings(truth={"k_kPa_per_lpm2": k}, seed=seed)
    fit = fit_track(_data(r))[0]
    assert abs(fit.k_kPa_per_lpm2 - k) < 4 * _ols_sd(r, k)


# homoscedastic noise for the laws with two coefficients: then the reported stderr is honest
_ABS_NOISE = {"q_noise_rel": 0.0, "dp_noise_rel": 0.0, "dp_noise_kPa": 0.05}


@HYPO
@given(k=st.floats(0.2, 3.0), n=st.floats(1.6, 2.4), seed=st.integers(0, 10_000))
def test_random_power_laws_are_recovered(k, n, seed):
    truth = {"k_kPa_per_lpm_n": k, "exponent": n}
    r = track_readings(law="power", truth=truth, seed=seed, **_ABS_NOISE)
    fit = fit_track(_data(r), law="power")[0]
    for key, true in truth.items():
        assert abs(fit.coefficients[key] - true) < 4 * fit.stderr[key]
    # the C_du of a power law comes from the secant k at the highest flow fitted
    qmax = fit.flow_range_lpm[1]
    assert_allclose(fit.k_kPa_per_lpm2, fit.predict_kPa(qmax) / qmax**2, rtol=1e-12)
    assert fit.to_path().law == "power"


def test_power_law_with_n_2_matches_the_quadratic_fit():
    r = track_readings(seed=7, **_ABS_NOISE)
    quad = fit_track(_data(r))[0]
    power = fit_track(_data(r), law="power")[0]
    assert abs(power.coefficients["exponent"] - 2.0) < 4 * power.stderr["exponent"]
    assert abs(power.discharge_coefficient - quad.discharge_coefficient) < 0.002


@HYPO
@given(a=st.floats(0.01, 0.5), b=st.floats(0.2, 3.0), seed=st.integers(0, 10_000))
def test_random_linear_quadratic_laws_are_recovered(a, b, seed):
    truth = {"linear_kPa_per_lpm": a, "k_kPa_per_lpm2": b}
    r = track_readings(law="linear-quadratic", truth=truth, seed=seed, **_ABS_NOISE)
    fit = fit_track(_data(r), law="linear-quadratic")[0]
    for key, true in truth.items():
        assert abs(fit.coefficients[key] - true) < 4 * fit.stderr[key]
    cdu = laws.discharge_coefficient(
        laws.k_kpa_lpm_to_si(b * 0 + fit.k_kPa_per_lpm2), AREA_CM2 * 1e-4, 1059.0
    )
    assert fit.discharge_coefficient == pytest.approx(cdu)  # C_du from b, the quadratic term


def test_relative_weights_give_the_mean_of_dp_over_q_squared():
    # minimizing Σ((Δp − k q²)/(k q²))² is minimizing Σ(Δp/q² − k)²: k̂ = mean(Δp/q²)
    r = track_readings(seed=8)
    fit = fit_track(_data(r), weights="relative")[0]
    q, dp = fit.q_lpm, fit.dp_kPa
    assert_allclose(fit.k_kPa_per_lpm2, np.mean(dp / (q * np.abs(q))), rtol=1e-12)
    ols = fit_track(_data(r))[0]
    assert_allclose(ols.k_kPa_per_lpm2, np.sum(dp * q**2) / np.sum(q**4), rtol=1e-12)


def _relative_sd(r, k) -> float:
    """sd of the relative-weights k̂ = mean(Δp/q²) under the noise model [kPa/lpm²]."""
    q = np.abs(r.q_m3_s[r.in_range]) / laws.LPM_M3_S
    rel = np.hypot(r.noise["dp_noise_rel"], 2 * r.noise["q_noise_rel"])
    sig = np.hypot(rel * k * q * q, r.noise["dp_noise_kPa"])
    return float(np.sqrt(np.sum((sig / q**2) ** 2)) / len(q))


def test_relative_weights_do_not_let_high_q_dominate_and_report_honest_errors():
    # 40 seeded repeats of the three-meter test.  The relative fit weighs every reading alike
    # and so scatters about half as much as OLS (whose ~4.5 effective readings are the top
    # ones); its reported stderr matches the noise model's sd, while OLS's is ~3x too small.
    # 40 repeats estimate a spread to ~11 % (1 sd), hence the 30 % band; a stderr from 36 rows
    # is good to ~12 % each, ~2 % as a mean of 40, hence 15 %.
    k = 0.958
    est = {"none": [], "relative": []}
    se = {"none": [], "relative": []}
    for seed in range(40):
        r = track_readings(truth={"k_kPa_per_lpm2": k}, seed=1000 + seed)
        for w in est:
            fit = fit_track(_data(r), weights=w)[0]
            est[w].append(fit.k_kPa_per_lpm2)
            se[w].append(fit.k_stderr_kPa_per_lpm2)
    theory = {"none": _ols_sd(r, k), "relative": _relative_sd(r, k)}
    assert theory["relative"] < 0.5 * theory["none"]
    for w in est:
        assert np.std(est[w], ddof=1) == pytest.approx(theory[w], rel=0.3)
        assert abs(np.mean(est[w]) - k) < 4 * theory[w] / np.sqrt(40)
    assert np.std(est["relative"], ddof=1) < np.std(est["none"], ddof=1)
    assert np.mean(se["relative"]) == pytest.approx(theory["relative"], rel=0.15)
    assert np.mean(se["none"]) < 0.5 * theory["none"]


def test_relative_weights_leave_out_zero_flow_rows(tmp_path):
    text = (
        "# hydromount: track\n# channel: N\n# path: 1\n# length: 16.1 cm\n# area: 0.2726 cm^2\n"
        "q [lpm],dp [kPa]\n0,0.001\n1,0.53\n2,2.1\n3,4.8\n"
    )
    (tmp_path / "z.csv").write_text(text)
    fit = fit_track(read_track(tmp_path / "z.csv"), weights="relative")[0]
    assert [r.to_dict() for r in fit.rows_left_out] == [
        {"row": 7, "reason": "z.csv: q = 0 carries no weight in a relative fit"}
    ]
    assert fit.rows_used == 3


_Q_UNITS = {"lpm": "lpm", "gpm": "gpm", "m^3/s": "m^3/s", "ccm": "ccm"}
_DP_UNITS = ["kPa", "psi", "bar", "Pa"]


@HYPO
@given(
    q_unit=st.sampled_from(list(_Q_UNITS)),
    dp_unit=st.sampled_from(_DP_UNITS),
    law=st.sampled_from(["quadratic", "linear-quadratic", "power"]),
)
def test_fit_is_invariant_to_the_units_of_the_csv(q_unit, dp_unit, law):
    r = track_readings(seed=9)
    with tempfile.TemporaryDirectory() as tmp:
        ref = write_track_csv(Path(tmp) / "ref.csv", r)
        other = write_track_csv(Path(tmp) / "other.csv", r, q_unit=q_unit, dp_unit=dp_unit)
        a, b = (fit_track(read_track(f), law=law)[0] for f in (ref, other))
    # the files hold 12 significant digits: values agree to ~1e-11, the fit to 1e-9
    for key in a.coefficients:
        assert_allclose(b.coefficients[key], a.coefficients[key], rtol=1e-9)
        assert_allclose(b.stderr[key], a.stderr[key], rtol=1e-6)
    assert b.rows_used == a.rows_used
    assert len(b.rows_left_out) == len(a.rows_left_out)


@HYPO
@given(seed=st.integers(0, 10_000), weights=st.sampled_from(["none", "relative"]))
def test_fit_is_invariant_to_row_order(seed, weights):
    r = track_readings(seed=11)
    order = np.random.default_rng(seed).permutation(len(r.q_m3_s))
    with tempfile.TemporaryDirectory() as tmp:
        a = fit_track(read_track(write_track_csv(Path(tmp) / "a.csv", r)), weights=weights)[0]
        b = fit_track(
            read_track(write_track_csv(Path(tmp) / "b.csv", r, order=order)), weights=weights
        )[0]
    assert_allclose(b.k_kPa_per_lpm2, a.k_kPa_per_lpm2, rtol=1e-12)
    assert_allclose(b.k_stderr_kPa_per_lpm2, a.k_stderr_kPa_per_lpm2, rtol=1e-9)
    assert sorted(x.row for x in b.rows_left_out) != []
    assert len(b.rows_left_out) == 3


def test_several_files_of_several_channels_and_paths_in_one_call(tmp_path):
    n1a = write_track_csv(tmp_path / "N1a.csv", track_readings(seed=1))
    n1b = write_track_csv(tmp_path / "N1b.csv", track_readings(seed=2, out_of_range=1))
    n2 = write_track_csv(
        tmp_path / "N2.csv",
        track_readings(path=2, length_cm=5.0, truth={"k_kPa_per_lpm2": 0.958}, seed=3),
    )
    a1 = write_track_csv(
        tmp_path / "A1.csv",
        track_readings(channel="A", length_cm=2.5, truth={"k_kPa_per_lpm2": 0.305}, seed=4),
    )
    fits = fit_track([read_track(f) for f in (n1a, n2, n1b, a1)])
    assert [f.name for f in fits] == ["N1", "N2", "A1"]
    assert fits[0].rows_used == 72
    assert len(fits[0].rows_left_out) == 4
    assert fits[0].sources == [str(n1a), str(n1b)]
    assert fits[0].rows_left_out[-1].reason.startswith("N1b.csv: ")
    d = fits[0].to_dict()
    for key in (
        "channel",
        "path",
        "length_cm",
        "area_cm2",
        "k_kPa_per_lpm2",
        "k_stderr_kPa_per_lpm2",
        "discharge_coefficient",
        "rows_used",
        "rows_left_out",
    ):
        assert key in d
    assert d["rows_left_out"][0].keys() == {"row", "reason"}


def test_inconsistent_metadata_between_files_of_one_path_is_an_error(tmp_path):
    a = write_track_csv(tmp_path / "a.csv", track_readings(seed=1))
    b = write_track_csv(tmp_path / "b.csv", track_readings(seed=2, area_cm2=0.3))
    with pytest.raises(InputError, match=r"metadata .area. is .* another file of path N1"):
        fit_track([read_track(a), read_track(b)])
    with pytest.raises(InputError, match="the same file is given twice"):
        fit_track([read_track(a), read_track(a)])


def test_too_few_rows_and_bad_options_are_errors():
    r = track_readings(points_per_meter=1, out_of_range=0)
    d = _data(r)
    d1 = TrackData(
        d.channel,
        d.path,
        d.length_m,
        d.area_m2,
        d.density_kg_m3,
        d.q_m3_s[:2],
        d.dp_pa[:2],
        d.lines[:2],
        "x.csv",
    )
    with pytest.raises(InputError, match="2 usable rows for 2 coefficients: need at least 3"):
        fit_track(d1, law="linear-quadratic")
    with pytest.raises(InputError, match="unknown law 'cubic'"):
        fit_track(d, law="cubic")
    with pytest.raises(InputError, match="unknown weights"):
        fit_track(d, weights="inverse")


def test_to_path_and_fragment(tmp_path):
    f = write_track_csv(tmp_path / "N1.csv", track_readings(seed=1))
    fits = fit_track(read_track(f))
    p = fits[0].to_path()
    assert isinstance(p, TrackPath)
    assert p.name == "N1"
    assert p.k_kPa_per_lpm2 == fits[0].k_kPa_per_lpm2
    assert_allclose(p.pressure_drop(laws.LPM_M3_S * 10), fits[0].predict_kPa(10.0) * 1e3)
    frag = track_fragment(fits)
    assert frag["schema"] == "hydromount/1"
    assert frag["fluid"] == {"density_kg_m3": 1059.0}
    assert TrackPath.from_dict(frag["track"]["paths"][0]) == p
    prov = frag["provenance"]
    assert prov["files"] == [{"file": str(f), "sha256": sha256(f)}]
    assert (prov["law"], prov["weights"]) == ("quadratic", "none")
    assert prov["uncertainties"]["N1"]["stderr"]["k_kPa_per_lpm2"] > 0
    assert prov["data_ranges"]["N1"]["flow_range_lpm"] == list(fits[0].flow_range_lpm)
