"""What a track fit reports besides its coefficients, each against a known truth.

Known truths: the analytic least-squares solution of small hand-made data sets (Δp = k q|q|
through the origin: k̂ = Σxy/Σx², x = q|q|); Eq. (17) C_du = (ρ / (2 k A²))^½ and its
propagated error σ_C = C_du σ_k / (2 k); the delta method for the power law's secant k (checked
against central differences); the rows and ranges that were fitted (chosen here); the rows left
out and their reasons (chosen here); the documented table and JSON contents of chosen numbers;
the errors, which must name the path, the file and the numbers at fault.
"""

import json
import math
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount import laws
from hydromount.datasets.synthetic.track import track_readings, write_track_csv
from hydromount.datasets.track import TrackData, read_track
from hydromount.errors import InputError, LeftOutRow
from hydromount.identify.track import TrackFit, fit_track, summarize

HEAD = "# hydromount: track\n# channel: N\n# path: 1\n# length: 16.1 cm\n# area: 0.2726 cm^2\n"


def _td(q_lpm, dp_kpa, source="t.csv", **kw) -> TrackData:
    """A path's readings without a file: q [lpm] and Δp [kPa] as given, lines 1, 2, …"""
    q = np.asarray(q_lpm, dtype=float)
    args = {
        "channel": "N", "path": 1, "length_m": 0.161, "area_m2": 0.2726e-4,
        "density_kg_m3": 1059.0,
    }  # fmt: skip
    args.update(kw)
    return TrackData(
        args["channel"], args["path"], args["length_m"], args["area_m2"], args["density_kg_m3"],
        q * laws.LPM_M3_S, np.asarray(dp_kpa, dtype=float) * laws.KPA_PA,
        np.arange(len(q)) + 1, source,
    )  # fmt: skip


# Δp = 0.5 q|q| with residuals ±0.01 at q = ±1, 2, 3, −4 lpm: k̂ = Σxy/Σx² in closed form
Q = np.array([1.0, 2.0, 3.0, -4.0])
DP = 0.5 * Q * np.abs(Q) + np.array([0.01, -0.01, 0.01, -0.01])


def test_quadratic_fit_by_hand():
    """Coefficients, standard error, C_du and its error, ranges, rows and rms residual of the
    least-squares line through the origin on four readings, all from their formulas."""
    fit = fit_track(_td(Q, DP))[0]
    x = Q * np.abs(Q)
    k = float(x @ DP / (x @ x))
    res = DP - k * x
    se = math.sqrt(res @ res / 3 / (x @ x))
    assert_allclose(fit.coefficients["k_kPa_per_lpm2"], k, rtol=1e-13)
    assert_allclose(fit.stderr["k_kPa_per_lpm2"], se, rtol=1e-10)
    assert_allclose(fit.covariance, [[se**2]], rtol=1e-10)
    assert (fit.k_kPa_per_lpm2, fit.k_stderr_kPa_per_lpm2) == (
        fit.coefficients["k_kPa_per_lpm2"], fit.stderr["k_kPa_per_lpm2"],
    )  # fmt: skip
    # Eq. (17) in SI: k [Pa/(m^3/s)^2] = k [kPa/lpm^2] · 1000 · 60000²
    k_si = k * 1000.0 * 60000.0**2
    cdu = math.sqrt(1059.0 / (2.0 * k_si * (0.2726e-4) ** 2))
    assert_allclose(fit.discharge_coefficient, cdu, rtol=1e-12)
    assert_allclose(fit.discharge_coefficient_stderr, cdu * se / (2 * k), rtol=1e-10)
    assert fit.flow_range_lpm == pytest.approx((1.0, 4.0), rel=1e-14)  # |q|, the −4 counts as 4
    assert fit.dp_range_kPa == pytest.approx((0.51, 8.01), rel=1e-14)  # |Δp|
    assert fit.rows_used == 4
    assert fit.rows_left_out == []
    assert_allclose(fit.rms_residual_kPa, math.sqrt(np.mean(res**2)), rtol=1e-10)
    assert_allclose(fit.q_lpm, Q, rtol=1e-15)
    assert_allclose(fit.dp_kPa, DP, rtol=1e-15)
    # the metadata, back in cm and cm²
    assert fit.length_cm == pytest.approx(16.1, rel=1e-14)
    assert fit.area_cm2 == pytest.approx(0.2726, rel=1e-14)
    assert fit.density_kg_m3 == 1059.0
    assert (fit.channel, fit.path, fit.name, fit.law, fit.weights) == (
        "N", 1, "N1", "quadratic", "none",
    )  # fmt: skip
    assert fit.sources == ["t.csv"]
    assert fit.confidence is None
    # the law it predicts is k q|q|, odd in q
    assert_allclose(fit.predict_kPa([2.0, -3.0]), [4 * k, -9 * k], rtol=1e-14)
    df = fit.to_pandas()
    assert list(df.columns) == ["q [lpm]", "dp [kPa]"]
    assert_allclose(df["q [lpm]"], Q, rtol=0)
    assert_allclose(df["dp [kPa]"], DP, rtol=0)


def test_linear_quadratic_fit_by_hand_and_its_confidence():
    """Δp = a q + b q|q| on exact data plus known residuals: numpy's lstsq on [q, q|q|]; the
    t intervals have n − 2 dof."""
    from scipy import stats

    q = np.array([0.5, 1.0, 2.0, 4.0, 8.0, -3.0])
    dp = 0.2 * q + 0.9 * q * np.abs(q) + 0.01 * np.array([1, -1, 1, -1, 1, -1])
    fit = fit_track(_td(q, dp), law="linear-quadratic", confidence=0.9)[0]
    a = np.column_stack([q, q * np.abs(q)])
    b, *_ = np.linalg.lstsq(a, dp, rcond=None)
    res = dp - a @ b
    cov = res @ res / 4 * np.linalg.inv(a.T @ a)
    assert list(fit.coefficients) == ["linear_kPa_per_lpm", "k_kPa_per_lpm2"]
    assert_allclose(list(fit.coefficients.values()), b, rtol=1e-10)
    assert_allclose(list(fit.stderr.values()), np.sqrt(np.diag(cov)), rtol=1e-9)
    assert_allclose(fit.covariance, cov, rtol=1e-9)
    # C_du comes from b, the quadratic term
    assert fit.k_kPa_per_lpm2 == fit.coefficients["k_kPa_per_lpm2"]
    assert fit.k_stderr_kPa_per_lpm2 == fit.stderr["k_kPa_per_lpm2"]
    t = stats.t.ppf(0.95, 4)
    ci = fit.confidence
    assert ci["level"] == 0.9
    for key, value, se in zip(fit.coefficients, b, np.sqrt(np.diag(cov)), strict=True):
        assert_allclose(ci[key], [value - t * se, value + t * se], rtol=1e-9)
    assert fit.to_dict()["confidence"] == ci
    path = fit.to_path()
    assert path.linear_kPa_per_lpm == fit.coefficients["linear_kPa_per_lpm"]
    assert path.k_kPa_per_lpm2 == fit.k_kPa_per_lpm2
    assert path.k_stderr_kPa_per_lpm2 == fit.k_stderr_kPa_per_lpm2
    assert path.discharge_coefficient == fit.discharge_coefficient
    assert path.flow_range_lpm == (0.5, 8.0)
    assert (path.length_cm, path.area_cm2, path.law) == (
        fit.length_cm, fit.area_cm2, "linear-quadratic",
    )  # fmt: skip


def test_power_law_secant_k_and_its_delta_method_error():
    """The power law's C_du uses k₂ = k qmax^(n−2), the secant Δp̂(qmax)/qmax²; its error is the
    delta method gᵀ Σ g with g = ∂k₂/∂(k, n), checked here against central differences."""
    r = track_readings(
        law="power", truth={"k_kPa_per_lpm_n": 0.8, "exponent": 1.8}, seed=31,
        q_noise_rel=0.0, dp_noise_rel=0.0, dp_noise_kPa=0.05,
    )  # fmt: skip
    m = r.in_range
    fit = fit_track(_td(r.q_m3_s[m] / laws.LPM_M3_S, r.dp_pa[m] / laws.KPA_PA), law="power")[0]
    kn, n = fit.coefficients["k_kPa_per_lpm_n"], fit.coefficients["exponent"]
    qmax = float(np.max(np.abs(r.q_m3_s[m]))) / laws.LPM_M3_S
    assert fit.flow_range_lpm[1] == pytest.approx(qmax, rel=1e-14)
    assert_allclose(fit.k_kPa_per_lpm2, kn * qmax ** (n - 2), rtol=1e-14)

    def secant(p):
        return p[0] * qmax ** (p[1] - 2.0)

    p0, h = np.array([kn, n]), np.array([1e-6 * kn, 1e-6])
    g = np.array([(secant(p0 + dh) - secant(p0 - dh)) / (2 * h[i])
                  for i, dh in enumerate(np.diag(h))])  # fmt: skip
    se = math.sqrt(g @ fit.covariance @ g)
    # central differences of a smooth function with h = 1e-6: relative error ~1e-10
    assert_allclose(fit.k_stderr_kPa_per_lpm2, se, rtol=1e-7)
    assert_allclose(
        fit.discharge_coefficient_stderr,
        fit.discharge_coefficient * se / (2 * fit.k_kPa_per_lpm2),
        rtol=1e-7,
    )
    cdu = laws.discharge_coefficient(laws.k_kpa_lpm_to_si(fit.k_kPa_per_lpm2), 0.2726e-4, 1059.0)
    assert_allclose(fit.discharge_coefficient, cdu, rtol=1e-14)
    # the truth is within its errors (noise 0.05 kPa only: the reported errors are honest)
    assert abs(n - 1.8) < 4 * fit.stderr["exponent"]
    # the fragment has no k stderr for a power law (its k is a secant, not a coefficient)
    path = fit.to_path()
    assert path.k_stderr_kPa_per_lpm2 is None
    assert path.law == "power"


def test_rows_left_out_by_reader_and_fit_are_named_by_file_and_sorted(tmp_path):
    """Two files of one path: each one's rows left out (a non-numeric cell, a zero flow in a
    relative fit) come in file order, by line within a file, each reason prefixed with the
    file's name; rows_used counts the rest."""
    (tmp_path / "b.csv").write_text(
        HEAD + "q [lpm],dp [kPa]\n0,0.0\n1,0.52\n2,two\n3,4.48\n0,0.001\n"
    )
    (tmp_path / "a.csv").write_text(HEAD + "q [lpm],dp [kPa]\n4,8.0\nfour,8\n0,0\n5,12.5\n")
    datas = [read_track(tmp_path / "b.csv"), read_track(tmp_path / "a.csv")]
    fit = fit_track(datas, weights="relative")[0]
    assert [r.to_dict() for r in fit.rows_left_out] == [
        {"row": 7, "reason": "b.csv: q = 0 carries no weight in a relative fit"},
        {"row": 9, "reason": "b.csv: column 'dp [kPa]': 'two' is not a number"},
        {"row": 11, "reason": "b.csv: q = 0 carries no weight in a relative fit"},
        {"row": 8, "reason": "a.csv: column 'q [lpm]': 'four' is not a number"},
        {"row": 9, "reason": "a.csv: q = 0 carries no weight in a relative fit"},
    ]
    assert fit.rows_used == 4
    # the rows are plain ints: the JSON output (docs/cli.md) takes them as they are
    assert all(type(r.row) is int for r in fit.rows_left_out)
    assert json.loads(json.dumps(fit.to_dict()))["rows_left_out"][0] == {
        "row": 7,
        "reason": "b.csv: q = 0 carries no weight in a relative fit",
    }
    assert_allclose(np.sort(fit.q_lpm), [1.0, 3.0, 4.0, 5.0], rtol=1e-15)
    assert fit.sources == [str(tmp_path / "b.csv"), str(tmp_path / "a.csv")]
    # without weights the zero flows are fitted (they carry an absolute residual)
    plain = fit_track(datas)[0]
    assert plain.rows_used == 7
    assert [r.row for r in plain.rows_left_out] == [9, 8]
    assert plain.flow_range_lpm == (0.0, 5.0)
    assert plain.dp_range_kPa == (0.0, 12.5)
    # the table lists them as file:line: reason
    text = fit.summary()
    assert "  left out   b.csv:9: column 'dp [kPa]': 'two' is not a number" in text.splitlines()
    assert "  left out   a.csv:9: q = 0 carries no weight in a relative fit" in text.splitlines()
    assert "  rows       4 used, 5 left out; " in text


def test_out_of_range_readings_and_metadata_of_several_files(tmp_path):
    """The readings outside their meter's range are kept for plots, in lpm and kPa, file after
    file; every metadata line reaches the fit (distinct values listed in file order)."""
    r1 = track_readings(seed=41, out_of_range=2)
    r2 = track_readings(seed=42, out_of_range=1)
    f1 = write_track_csv(tmp_path / "one.csv", r1)
    f2 = write_track_csv(tmp_path / "two.csv", r2)
    text = f2.read_text().replace("# channel: N", "# operator: CD\n# channel: N", 1)
    f2.write_text(text)
    text = f1.read_text().replace("# channel: N", "# operator: AB\n# channel: N", 1)
    f1.write_text(text)
    fit = fit_track([read_track(f1), read_track(f2)])[0]
    out_q = np.concatenate([r1.q_m3_s[~r1.in_range], r2.q_m3_s[~r2.in_range]]) / laws.LPM_M3_S
    out_dp = np.concatenate([r1.dp_pa[~r1.in_range], r2.dp_pa[~r2.in_range]]) / laws.KPA_PA
    # the files hold 12 significant digits
    assert_allclose(np.sort(fit.out_of_range_q_lpm), np.sort(out_q), rtol=1e-11)
    assert_allclose(np.sort(fit.out_of_range_dp_kPa), np.sort(out_dp), rtol=1e-11)
    assert len(fit.out_of_range_q_lpm) == (~r1.in_range).sum() + (~r2.in_range).sum()
    assert fit.rows_used == r1.in_range.sum() + r2.in_range.sum()
    assert fit.metadata["operator"] == ["AB", "CD"]
    assert fit.metadata["channel"] == "N"


# --------------------------------------------------------------------------- errors
def test_option_errors_name_the_choices():
    """Unknown law or weights list the valid ones; a confidence must lie strictly in (0, 1)."""
    d = _td(Q, DP)
    with pytest.raises(InputError) as err:
        fit_track(d, law="cubic")
    assert (
        err.value.message
        == "unknown law 'cubic': expected one of quadratic, power, linear-quadratic"
    )
    with pytest.raises(InputError) as err:
        fit_track(d, weights="inverse")
    assert err.value.message == "unknown weights 'inverse': expected one of none, relative"
    for level in (0, 1, 1.5, -0.1):
        with pytest.raises(InputError) as err:
            fit_track(d, confidence=level)
        assert err.value.message == f"confidence {level} must be between 0 and 1"
    with pytest.raises(InputError) as err:
        fit_track([])
    assert err.value.message == "no track files given"
    # 0.5 and 0.999 are fine; one TrackData alone is one path
    assert fit_track(d, confidence=0.5)[0].confidence["level"] == 0.5
    assert len(fit_track(d, confidence=0.999)) == 1


def test_too_few_rows_name_the_path_the_counts_and_the_file():
    """n ≤ number of coefficients is refused: 1 row for k; 2 rows for (a, b) or (k, n)."""
    with pytest.raises(InputError) as err:
        fit_track(_td([2.0], [2.0], source="one.csv"))
    assert err.value.message == "path N1: 1 usable rows for 1 coefficients: need at least 2"
    assert err.value.file == "one.csv"
    for law in ("power", "linear-quadratic"):
        with pytest.raises(InputError) as err:
            fit_track(_td([1.0, 2.0], [0.5, 2.0], source="two.csv"), law=law)
        assert err.value.message == "path N1: 2 usable rows for 2 coefficients: need at least 3"
        assert err.value.file == "two.csv"
    # two rows are enough for k alone, three for two coefficients
    assert fit_track(_td([1.0, 2.0], [0.5, 2.0]))[0].rows_used == 2
    assert fit_track(_td([1.0, 2.0, 4.0], [0.5, 2.1, 8.0]), law="power")[0].rows_used == 3


@pytest.mark.parametrize("law", ["power", "linear-quadratic"])
def test_a_curve_from_one_flow_is_refused(law):
    """Three readings at |q| = 2 lpm (one reversed) cannot give two coefficients."""
    datas = [_td([2.0, -2.0], [2.0, -2.1], source="b.csv"), _td([2.0], [1.9], source="a.csv")]
    with pytest.raises(InputError) as err:
        fit_track(datas, law=law)
    assert err.value.message == (
        f"path N1: the {law} law has 2 coefficients but the readings have 1 distinct |q| "
        "(2 lpm): a curve needs at least 2 flows"
    )
    assert err.value.file == "a.csv, b.csv"
    # two distinct flows are enough to try (the quadratic law never needs two)
    assert fit_track(datas)[0].rows_used == 3


def test_power_fit_failure_names_the_files():
    """The power law's start needs 3 readings with Δp and q of one sign: the error says so and
    names every file of the path."""
    datas = [_td([1.0, 2.0], [0.5, 2.0], source="z.csv"), _td([3.0, 4.0], [-1.0, -2.0], "y.csv")]
    with pytest.raises(InputError) as err:
        fit_track(datas, law="power")
    assert err.value.message == "path N1: the power law needs 3 readings with Δp and q of one sign"
    assert err.value.file == "y.csv, z.csv"


def test_a_non_positive_quadratic_coefficient_is_refused():
    """Δp falling with q: k < 0 is no resistance; the message gives k with its unit."""
    with pytest.raises(InputError) as err:
        fit_track(_td([1.0, 2.0, 3.0], [-0.5, -2.0, -4.5]))
    assert err.value.message == (
        "path N1: the fitted quadratic coefficient -0.5 kPa/lpm² is not positive"
    )


def test_files_of_one_path_must_agree_on_their_metadata(tmp_path):
    """Length, area and density are compared (to 1e-9 relative) between the files of a path;
    the message names the key, both values, the other file and the path, and the file."""
    base = _td(Q, DP, source="first.csv")
    for attr, label, value in (
        ("length_m", "length", 0.2), ("area_m2", "area", 3e-5), ("density_kg_m3", "density", 900.0),
    ):  # fmt: skip
        other = _td(Q, DP, source="second.csv", **{attr: value})
        with pytest.raises(InputError) as err:
            fit_track([base, other])
        first = getattr(base, attr)
        assert err.value.message == (
            f"metadata '{label}' is {value:.6g} (SI) here but {first:.6g} in first.csv, "
            "another file of path N1"
        )
        assert err.value.file == "second.csv"
        # a difference of 1e-12 relative is rounding, not another track
        same = _td(Q, DP, source="second.csv", **{attr: first * (1 + 1e-12)})
        assert fit_track([base, same])[0].rows_used == 8
    # other paths may differ
    other_path = _td(Q, DP, source="second.csv", path=2, length_m=0.05)
    assert [f.name for f in fit_track([base, other_path])] == ["N1", "N2"]


def test_the_same_file_twice_is_refused_even_spelled_differently(tmp_path, monkeypatch):
    """One file under two spellings (relative and absolute) is one file: named in the error."""
    f = write_track_csv(tmp_path / "N1.csv", track_readings(seed=1))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError) as err:
        fit_track([read_track(f), read_track("N1.csv")])
    assert err.value.message == "the same file is given twice"
    assert err.value.file == "N1.csv"


def test_negative_laminar_term_is_refused_by_to_path():
    """A fitted a < 0 gives no parameter file; the message gives a ± its error and the file."""
    q = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    dp = -0.3 * q + 0.9 * q * q + 0.01 * np.array([1, -1, 1, -1, 1])
    fit = fit_track(_td(q, dp, source="neg.csv"), law="linear-quadratic")[0]
    a, se = fit.coefficients["linear_kPa_per_lpm"], fit.stderr["linear_kPa_per_lpm"]
    assert a < 0
    with pytest.raises(InputError) as err:
        fit.to_path()
    assert err.value.message == (
        f"path N1: the linear-quadratic fit gives a = {a:.4g} ± {se:.2g} kPa/lpm < 0, which "
        "is not a laminar resistance and which a parameter file does not take; the data show "
        "no linear term: fit the quadratic law"
    )
    assert err.value.file == "neg.csv"
    # a = 0 exactly is a (vanishing) laminar resistance, not refused
    fit.coefficients["linear_kPa_per_lpm"] = 0.0
    assert fit.to_path().linear_kPa_per_lpm == 0.0


# --------------------------------------------------------------------------- the outputs
def _chosen(**kw) -> TrackFit:
    """A fit of chosen numbers, for the outputs' formats."""
    args = dict(
        channel="A", path=2, length_cm=18.6, area_cm2=0.2726, density_kg_m3=1059.0,
        law="quadratic", weights="none", coefficients={"k_kPa_per_lpm2": 2.064},
        stderr={"k_kPa_per_lpm2": 0.0125}, covariance=np.array([[0.0125**2]]),
        k_kPa_per_lpm2=2.064, k_stderr_kPa_per_lpm2=0.0125, discharge_coefficient=0.3103,
        discharge_coefficient_stderr=0.00094, flow_range_lpm=(0.19, 23.0),
        dp_range_kPa=(0.075, 1090.0), rows_used=36,
        rows_left_out=[LeftOutRow(52, "A2.csv: q = 25 lpm outside the rotameter's range")],
        rms_residual_kPa=0.0472, sources=["data/A2.csv"], result=None,
        q_lpm=np.array([1.0]), dp_kPa=np.array([2.0]),
    )  # fmt: skip
    args.update(kw)
    return TrackFit(**args)


def test_summary_of_a_quadratic_fit_states_each_number_with_its_unit():
    """Line by line: the path, its law, k ± σ, C_du ± σ (Eq. 17, ρ), the fitted ranges, the
    rows and the rms residual, and each row left out as file:line: reason."""
    assert _chosen().summary().splitlines() == [
        "A2  (channel A, path 2; l = 18.6 cm, A = 0.2726 cm²; 1 file)",
        "  law        Δp = k q|q|  (quadratic; weights: none)",
        "  k          2.064 ± 0.0125 kPa/lpm²",
        "  C_du       0.3103 ± 0.00094  (Eq. 17, ρ = 1059 kg/m³)",
        "  range      |q| 0.19..23 lpm, |Δp| 0.075..1090 kPa",
        "  rows       36 used, 1 left out; rms residual 0.0472 kPa",
        "  left out   A2.csv:52: q = 25 lpm outside the rotameter's range",
    ]


def test_summary_of_the_other_laws_names_their_coefficients():
    """a and b for the linear-quadratic law (C_du from b); k and n for the power law (C_du
    from the secant k at |q|max); several files in the plural; confidence intervals."""
    lq = _chosen(
        law="linear-quadratic", weights="relative",
        coefficients={"linear_kPa_per_lpm": 0.21, "k_kPa_per_lpm2": 2.0},
        stderr={"linear_kPa_per_lpm": 0.03, "k_kPa_per_lpm2": 0.02},
        sources=["a.csv", "b.csv"], rows_left_out=[],
        confidence={"level": 0.95, "linear_kPa_per_lpm": [0.15, 0.27],
                    "k_kPa_per_lpm2": [1.96, 2.04]},
    )  # fmt: skip
    lines = lq.summary().splitlines()
    assert lines[0].endswith("; 2 files)")
    assert lines[1] == "  law        Δp = a q + b q|q|  (linear-quadratic; weights: relative)"
    assert lines[2] == "  a          0.21 ± 0.03 kPa/lpm   (95% interval 0.15..0.27)"
    assert lines[3] == "  b          2 ± 0.02 kPa/lpm²   (95% interval 1.96..2.04)"
    assert lines[4] == "  C_du       0.3103 ± 0.00094  (Eq. 17, ρ = 1059 kg/m³, from b)"
    assert lines[-1] == "  rows       36 used, 0 left out; rms residual 0.0472 kPa"
    power = _chosen(
        law="power", coefficients={"k_kPa_per_lpm_n": 1.5, "exponent": 1.9},
        stderr={"k_kPa_per_lpm_n": 0.05, "exponent": 0.01}, k_kPa_per_lpm2=1.2345678,
        sources=[], confidence={"level": 0.9, "exponent": [1.88, 1.92]},
    )  # fmt: skip
    lines = power.summary().splitlines()
    assert lines[0].endswith("; 0 files)")
    assert lines[1] == "  law        Δp = k |q|^n sign(q)  (power; weights: none)"
    assert lines[2] == "  k          1.5 ± 0.05 kPa/lpm^n"  # no interval asked for k
    assert lines[3] == "  n          1.9 ± 0.01    (90% interval 1.88..1.92)"
    assert lines[4] == (
        "  C_du       0.3103 ± 0.00094  (Eq. 17, ρ = 1059 kg/m³, from the secant "
        "k = 1.2346 kPa/lpm² at |q|max)"
    )


def test_summarize_joins_the_paths_with_a_blank_line():
    """One block per path, in order, separated by one empty line."""
    a, b = _chosen(), _chosen(channel="N", path=1)
    assert summarize([a, b]) == a.summary() + "\n\n" + b.summary()
    assert summarize([a]) == a.summary()


def test_to_dict_holds_the_design_keys_and_the_rest():
    """docs/cli.md's `fit track --json` keys, then name, law, weights, coefficients, errors,
    density, ranges, rms residual and files, each the attribute it names."""
    fit = _chosen()
    d = fit.to_dict()
    assert list(d)[:9] == [
        "channel", "path", "length_cm", "area_cm2", "k_kPa_per_lpm2", "k_stderr_kPa_per_lpm2",
        "discharge_coefficient", "rows_used", "rows_left_out",
    ]  # fmt: skip
    assert d == {
        "channel": "A", "path": 2, "length_cm": 18.6, "area_cm2": 0.2726,
        "k_kPa_per_lpm2": 2.064, "k_stderr_kPa_per_lpm2": 0.0125,
        "discharge_coefficient": 0.3103, "rows_used": 36,
        "rows_left_out": [
            {"row": 52, "reason": "A2.csv: q = 25 lpm outside the rotameter's range"}
        ],
        "name": "A2", "law": "quadratic", "weights": "none",
        "coefficients": {"k_kPa_per_lpm2": 2.064}, "stderr": {"k_kPa_per_lpm2": 0.0125},
        "discharge_coefficient_stderr": 0.00094, "density_kg_m3": 1059.0,
        "flow_range_lpm": [0.19, 23.0], "dp_range_kPa": [0.075, 1090.0],
        "rms_residual_kPa": 0.0472, "files": ["data/A2.csv"],
    }  # fmt: skip
    # copies: changing the dict leaves the fit alone
    d["coefficients"]["k_kPa_per_lpm2"] = 0.0
    assert fit.coefficients["k_kPa_per_lpm2"] == 2.064
    assert "confidence" not in d


def test_repr_is_short_and_names_the_fit():
    """The repr names the path, law, coefficients, C_du and rows, without array dumps."""
    text = repr(_chosen())
    assert text == (
        "TrackFit(name='A2', law='quadratic', coefficients={'k_kPa_per_lpm2': 2.064}, "
        "discharge_coefficient=0.3103, rows_used=36)"
    )


def test_to_path_of_a_quadratic_fit():
    """The [[track.paths]] entry: name, geometry, law, k with its stderr, C_du, flow range."""
    p = _chosen().to_path()
    assert (p.name, p.length_cm, p.area_cm2, p.law) == ("A2", 18.6, 0.2726, "quadratic")
    assert (p.k_kPa_per_lpm2, p.k_stderr_kPa_per_lpm2) == (2.064, 0.0125)
    assert p.discharge_coefficient == 0.3103
    assert p.flow_range_lpm == (0.19, 23.0)
    assert p.linear_kPa_per_lpm is None


def test_to_path_validation_names_the_path_in_the_key():
    """An entry the parameter file would refuse (k ≤ 0) is refused with the key of that path's
    entry, track.paths[A2].k_kPa_per_lpm2, so the message says which path."""
    with pytest.raises(InputError) as err:
        _chosen(coefficients={"k_kPa_per_lpm2": -2.0}).to_path()
    assert err.value.key == "track.paths[A2].k_kPa_per_lpm2"
    assert err.value.message == "-2.0 is out of range: expected > 0.0"


def test_relative_power_fit_is_the_fixed_point_of_its_weights():
    """weights='relative' for the power law is iteratively reweighted least squares with
    w = 1/|Δp̂|: its (k, n) minimize Σ(w (Δp − k|q|^n sign q))² with w from (k, n) itself,
    checked by scipy's least_squares from a 1 % offset start (measured agreement 1e-8; the
    unweighted fit is 0.8 % away in k)."""
    from scipy.optimize import least_squares

    r = track_readings(law="power", truth={"k_kPa_per_lpm_n": 0.8, "exponent": 1.8}, seed=32)
    m = r.in_range
    q, dp = r.q_m3_s[m] / laws.LPM_M3_S, r.dp_pa[m] / laws.KPA_PA
    fit = fit_track(_td(q, dp), law="power", weights="relative")[0]
    theta = np.array([fit.coefficients["k_kPa_per_lpm_n"], fit.coefficients["exponent"]])
    w = 1.0 / np.abs(fit.predict_kPa(q))
    sol = least_squares(
        lambda p: (p[0] * np.sign(q) * np.abs(q) ** p[1] - dp) * w,
        theta * 1.01, xtol=1e-15, ftol=1e-15, gtol=1e-15,
    )  # fmt: skip
    assert_allclose(sol.x, theta, rtol=1e-6)
    # the solver's own result is kept: lmfit's, with the same parameters
    assert fit.result.params["exponent"].value == fit.coefficients["exponent"]
    assert fit.result.success


def test_the_linear_laws_keep_their_regression_result():
    """TrackFit.result of a linear law is the LinearFit whose coefficients it reports."""
    fit = fit_track(_td(Q, DP))[0]
    assert_allclose(fit.result.coefficients, [fit.k_kPa_per_lpm2], rtol=0)
    assert fit.result.dof == 3


def test_a_zero_quadratic_coefficient_is_refused():
    """Δp = 0 at every flow: k̂ = 0 (−0.0 by rounding) is no resistance either."""
    with pytest.raises(InputError) as err:
        fit_track(_td([1.0, 2.0, 3.0], [0.0, 0.0, 0.0]))
    # the sign of a zero depends on the Householder reflection's sign: either is refused
    assert re.fullmatch(
        r"path N1: the fitted quadratic coefficient -?0 kPa/lpm² is not positive",
        err.value.message,
    )
