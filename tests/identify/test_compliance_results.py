"""What a compliance fit reports besides its coefficients, each against a known truth.

Known truths: exact laws on hand-made readings (so every coefficient, residual and run curve
is known in closed form); numpy's ``lstsq`` and the analytic covariance s² (AᵀA)⁻¹ on the same
data; dV/dp = 1 / Σ c_k e_k V^(e_k − 1) of the fitted law; the rows left out and their reasons
(chosen here); the errors, which must name the file and the numbers at fault.

Tolerances: the data are exact to double precision and the designs well conditioned
(cond < 1e3), so fitted numbers agree with their closed forms to ~1e-13; 1e-9 leaves room.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets.compliance import ComplianceData, read_compliance
from hydromount.datasets.synthetic.compliance import write_compliance_csv
from hydromount.errors import InputError, LeftOutRow
from hydromount.identify.compliance import PAPER_EXPONENTS, fit_compliance
from hydromount.laws import CC_M3, KPA_PA

TOL = 1e-9


def _cd(v_cc, p_kpa, run=None, path="c.csv", chamber="upper", left=(), **kw) -> ComplianceData:
    """A test as read: volumes [cc] and gauge pressures [kPa] as given, lines 4, 5, …"""
    v = np.asarray(v_cc, dtype=float)
    return ComplianceData(
        path=path, chamber=chamber, volume_m3=v * CC_M3,
        gauge_pa=np.asarray(p_kpa, dtype=float) * KPA_PA, lines=np.arange(len(v)) + 4,
        run=list(run) if run is not None else [""] * len(v), rows_left_out=list(left), **kw,
    )  # fmt: skip


V = np.linspace(0.5, 3.0, 6)


def test_exact_law_fit_reports_its_data_and_statistics():
    """p = 3 V + 2 V² plus residuals ±0.01: coefficients and covariance are numpy's; ranges,
    rows, dof, rms residual, residuals, sources, solver by their definitions."""
    e = np.array([0.01, -0.01, 0.01, -0.01, 0.01, -0.01])
    p = 3 * V + 2 * V**2 + e
    fit = fit_compliance(_cd(V, p), (1, 2))
    a = V[:, None] ** np.array([1.0, 2.0])
    b, *_ = np.linalg.lstsq(a, p, rcond=None)
    r = p - a @ b
    cov = r @ r / 4 * np.linalg.inv(a.T @ a)
    assert fit.exponents == (1.0, 2.0)
    assert_allclose(fit.coefficients_kPa, b, rtol=TOL)
    assert_allclose(fit.stderr_kPa, np.sqrt(np.diag(cov)), rtol=TOL)
    assert_allclose(fit.covariance, cov, rtol=TOL)
    assert_allclose(fit.residual_kPa, r, rtol=1e-6, atol=1e-12)
    assert_allclose(fit.rms_residual_kPa, np.sqrt(np.mean(r**2)), rtol=TOL)
    assert fit.dof == 4
    assert fit.rows_used == 6
    assert fit.volume_range_cc == pytest.approx((0.5, 3.0), rel=1e-14)
    assert fit.pressure_range_kPa == pytest.approx((p.min(), p.max()), rel=1e-14)
    assert_allclose(fit.volume_cc, V, rtol=1e-14)
    assert_allclose(fit.gauge_kPa, p, rtol=1e-14)
    assert fit.sources == ["c.csv"]
    assert fit.chamber == "upper"
    assert fit.solver == "qr"
    assert fit.solver_result is None
    assert fit.regression.dof == 4
    assert fit.confidence is None
    assert fit.confidence_intervals_kPa is None
    assert fit.selection is None
    assert fit.runs == []  # one file without runs: nothing to compare
    assert fit.max_run_curve_difference_kPa is None
    # dV/dp = 1/(3 + 4V) > 0, smallest at the largest volume: 1/15 cc/kPa
    assert fit.compliance_positive
    assert_allclose(fit.min_compliance_cc_per_kPa, 1 / (3 + 4 * 3.0), rtol=1e-3)


def test_lmfit_solver_and_confidence_intervals():
    """solver='lmfit' keeps lmfit's result; the intervals are the regression's t intervals."""
    from scipy import stats

    p = 3 * V + 2 * V**2 + 0.01 * np.array([1, -1, 1, -1, 1, -1])
    fit = fit_compliance(_cd(V, p), (1, 2), confidence=0.9, solver="lmfit")
    assert fit.solver == "lmfit"
    assert fit.solver_result.success
    assert fit.confidence == 0.9
    t = stats.t.ppf(0.95, 4)
    c, s = np.array(fit.coefficients_kPa), np.array(fit.stderr_kPa)
    assert_allclose(
        fit.confidence_intervals_kPa, np.column_stack([c - t * s, c + t * s]), rtol=1e-7
    )  # fmt: skip  (lmfit's covariance: 1e-7, test_regression_nist)


def test_minimum_compliance_is_one_over_the_largest_slope():
    """p = 1 + 2 V + V² (an offset: exponent 0 has no slope): dp/dV = 2 + 2V on the positive
    readings 1..3 cc, largest 8 at 3 cc: C_min = 1/8 cc/kPa.  Readings at V ≤ 0 (integer
    exponents keep them) are left out of the check, which runs from the smallest positive V."""
    v = np.array([-1.0, 0.0, 1.0, 1.5, 2.0, 2.5, 3.0])
    fit = fit_compliance(_cd(v, 1 + 2 * v + v**2), (0, 1, 2))
    assert fit.rows_used == 7  # integer exponents: the negative volume is a valid reading
    assert_allclose(fit.coefficients_kPa, [1.0, 2.0, 1.0], rtol=TOL)
    assert fit.compliance_positive
    assert_allclose(fit.min_compliance_cc_per_kPa, 1 / 8, rtol=1e-12)
    # only 3 cc: the check's range starts at the smallest positive volume (not at −1 cc,
    # where dp/dV = 0)
    v = np.array([-1.0, -0.5, 0.5, 1.0, 3.0])
    fit = fit_compliance(_cd(v, 2 * v + v**2), (1, 2))
    assert fit.compliance_positive
    assert_allclose(fit.min_compliance_cc_per_kPa, 1 / 8, rtol=1e-12)


def test_negative_compliance_and_no_positive_volume():
    """p = 30V − 20V² + 4V³ falls between 1.23 and 2.1 cc: not positive, no minimum given; a
    chamber read only at V ≤ 0 has no range to check."""
    v = np.linspace(0.0, 3.0, 13)
    fit = fit_compliance(_cd(v, 30 * v - 20 * v**2 + 4 * v**3), (1, 2, 3))
    assert not fit.compliance_positive
    assert fit.min_compliance_cc_per_kPa is None
    v = -np.linspace(0.5, 3.0, 6)
    fit = fit_compliance(_cd(v, 5 * v), (1, 2))
    assert not fit.compliance_positive
    assert fit.min_compliance_cc_per_kPa is None
    # the same law at positive volumes is fine: dp/dV = 5, C = 0.2 cc/kPa
    fit = fit_compliance(_cd(-v, -5 * v), (1, 2))
    assert_allclose(fit.min_compliance_cc_per_kPa, 0.2, rtol=1e-9)


# --------------------------------------------------------------------------- runs
def test_two_runs_offset_by_a_constant():
    """Loading p = 1 + 2V, unloading p = 1.4 + 2V at the same volumes: the joint line is
    1.2 + 2V, each run's residual is ∓0.2 (mean and rms), each run's own line is exact, and the
    curves differ by 0.4 kPa everywhere."""
    v = np.r_[V, V[::-1]]
    p = np.r_[1 + 2 * V, 1.4 + 2 * V[::-1]]
    runs = ["loading"] * 6 + ["unloading"] * 6
    fit = fit_compliance(_cd(v, p, runs), (0, 1))
    assert_allclose(fit.coefficients_kPa, [1.2, 2.0], rtol=TOL)
    load, unload = fit.runs
    assert (load.run, unload.run) == ("loading", "unloading")
    assert (load.rows, unload.rows) == (6, 6)
    assert_allclose([load.mean_residual_kPa, unload.mean_residual_kPa], [-0.2, 0.2], rtol=TOL)
    assert_allclose([load.rms_residual_kPa, unload.rms_residual_kPa], [0.2, 0.2], rtol=TOL)
    assert_allclose(load.coefficients_kPa, [1.0, 2.0], rtol=TOL)
    assert_allclose(unload.coefficients_kPa, [1.4, 2.0], rtol=TOL)
    assert load.volume_range_cc == pytest.approx((0.5, 3.0), rel=1e-14)
    assert_allclose(fit.max_run_curve_difference_kPa, 0.4, rtol=TOL)
    assert fit.run_labels == runs


def test_run_curves_are_compared_where_the_runs_overlap():
    """Run A 1 + 2V on 0.5..2 cc, run B 1 + 2.5V on 1..3 cc: they differ by 0.5V, compared on
    the common 1..2 cc, at most 1.0 kPa (not 1.5, at 3 cc).  Runs that do not overlap are
    compared over the whole range: A on 0.5..1, B on 2..3 → 0.5 · 3 = 1.5 kPa."""
    va, vb = np.linspace(0.5, 2.0, 5), np.linspace(1.0, 3.0, 5)
    fit = fit_compliance(
        _cd(np.r_[va, vb], np.r_[1 + 2 * va, 1 + 2.5 * vb], ["A"] * 5 + ["B"] * 5), (0, 1)
    )
    assert fit.runs[1].volume_range_cc == pytest.approx((1.0, 3.0), rel=1e-14)
    assert_allclose(fit.max_run_curve_difference_kPa, 1.0, rtol=TOL)
    va, vb = np.linspace(0.5, 1.0, 5), np.linspace(2.0, 3.0, 5)
    fit = fit_compliance(
        _cd(np.r_[vb, va], np.r_[1 + 2.5 * vb, 1 + 2 * va], ["B"] * 5 + ["A"] * 5), (0, 1)
    )
    assert [r.run for r in fit.runs] == ["B", "A"]  # first-seen order
    assert_allclose(fit.max_run_curve_difference_kPa, 1.5, rtol=TOL)
    # touching at one volume (1 cc) is no overlap either: the whole range 0.5..3 again
    va, vb = np.linspace(0.5, 1.0, 5), np.linspace(1.0, 3.0, 5)
    fit = fit_compliance(
        _cd(np.r_[va, vb], np.r_[1 + 2 * va, 1 + 2.5 * vb], ["A"] * 5 + ["B"] * 5), (0, 1)
    )
    assert_allclose(fit.max_run_curve_difference_kPa, 1.5, rtol=TOL)


def test_three_runs_the_spread_is_between_the_extremes():
    """Offsets 0, +0.3, −0.2 kPa on p = 2V: the largest difference is 0.5 kPa."""
    v = np.tile(V, 3)
    p = 2 * v + np.repeat([0.0, 0.3, -0.2], 6)
    fit = fit_compliance(_cd(v, p, ["r1"] * 6 + ["r2"] * 6 + ["r3"] * 6), (0, 1))
    assert [r.run for r in fit.runs] == ["r1", "r2", "r3"]
    assert_allclose(fit.max_run_curve_difference_kPa, 0.5, rtol=TOL)


def test_a_run_too_short_for_its_own_curve():
    """A run with as many readings as terms gets no own curve (and with one curve left there
    is nothing to compare); one more reading is enough; a run at a single volume (its own
    law undetermined) gets none either."""
    v = np.r_[V, 1.0, 2.0]
    p = 2 * v
    fit = fit_compliance(_cd(v, p, ["long"] * 6 + ["short"] * 2), (0, 1))
    assert fit.runs[1].rows == 2
    assert fit.runs[1].coefficients_kPa is None
    assert fit.runs[0].coefficients_kPa is not None
    assert fit.max_run_curve_difference_kPa is None
    v = np.r_[V, 1.0, 2.0, 3.0]
    fit = fit_compliance(_cd(v, 2 * v, ["long"] * 6 + ["short"] * 3), (0, 1))
    assert_allclose(fit.runs[1].coefficients_kPa, [0.0, 2.0], atol=1e-12)
    assert_allclose(fit.max_run_curve_difference_kPa, 0.0, atol=1e-12)
    v = np.r_[V, 2.0, 2.0, 2.0]
    fit = fit_compliance(_cd(v, 2 * v, ["long"] * 6 + ["flat"] * 3), (0, 1))
    assert fit.runs[1].coefficients_kPa is None
    assert fit.runs[1].volume_range_cc == (2.0, 2.0)


def test_several_files_tag_runs_and_rows_with_the_file_name():
    """Runs become file:run ('(no run)' for a file without a run column); the readers' rows left
    out get the file's name in front; a negative volume (non-integer exponent) is left out with
    its file named, sorted by file then line."""
    a = _cd(V, 3 * V + 2 * V**1.5, ["up"] * 6, path="dir/a.csv",
            left=[LeftOutRow(20, "empty cell"),
                  LeftOutRow(12, "column 'p': 'x' is not a number")])  # fmt: skip
    vb = np.r_[V, -0.02]
    b = _cd(vb, np.r_[3 * V + 2 * V**1.5, 0.0], path="dir/b.csv",
            left=[LeftOutRow(3, "empty cell")])  # fmt: skip
    fit = fit_compliance([b, a], (1, 1.5))
    assert fit.sources == ["dir/b.csv", "dir/a.csv"]
    assert fit.rows_used == 12
    assert [r.run for r in fit.runs] == ["b.csv:(no run)", "a.csv:up"]
    assert fit.run_labels == ["b.csv:(no run)"] * 6 + ["a.csv:up"] * 6
    assert [(r.row, r.reason) for r in fit.rows_left_out] == [
        (12, "a.csv: column 'p': 'x' is not a number"),
        (20, "a.csv: empty cell"),
        (3, "b.csv: empty cell"),
        (10, "b.csv: volume -0.02 cc is negative: V^e with a non-integer exponent is not real"),
    ]
    assert_allclose(fit.coefficients_kPa, [3.0, 2.0], rtol=TOL)
    # one file: no file names, the run labels as read, rows sorted by line
    one = fit_compliance(_cd(vb, np.r_[3 * V + 2 * V**1.5, 0.0], left=[LeftOutRow(30, "late")]),
                         (1, 1.5))  # fmt: skip
    assert [(r.row, r.reason) for r in one.rows_left_out] == [
        (10, "volume -0.02 cc is negative: V^e with a non-integer exponent is not real"),
        (30, "late"),
    ]
    assert one.run_labels == [""] * 6


def test_the_negative_volume_is_named_in_the_file_it_is_in():
    """Three files, the negative reading in the second and the third: each named by its own
    file (the index runs over the files one after another)."""
    good = np.r_[V]
    pa = 3 * V + 2 * V**1.5
    files = [
        _cd(good, pa, path="one.csv"),
        _cd(np.r_[-0.01, good], np.r_[0.0, pa], path="two.csv"),
        _cd(np.r_[good, -0.03], np.r_[pa, 0.0], path="three.csv"),
    ]
    fit = fit_compliance(files, (1, 7 / 6))
    assert [(r.row, r.reason.split(" cc")[0]) for r in fit.rows_left_out] == [
        (10, "three.csv: volume -0.03"),
        (4, "two.csv: volume -0.01"),
    ]
    assert fit.rows_used == 18
    # integer exponents keep both negative volumes
    assert fit_compliance(files, (1, 2)).rows_used == 20


def test_metadata_of_all_files_reaches_the_fit(tmp_path):
    """Every metadata line of each file, distinct values listed in file order."""
    a, _ = write_compliance_csv(tmp_path / "a.csv", "upper", seed=1)
    b, _ = write_compliance_csv(tmp_path / "b.csv", "upper", seed=2)
    b.write_text(b.read_text().replace("# chamber: upper", "# chamber: upper\n# operator: CD"))
    fit = fit_compliance([read_compliance(a), read_compliance(b)])
    assert fit.metadata["chamber"] == "upper"
    assert fit.metadata["operator"] == "CD"
    assert fit.exponents == PAPER_EXPONENTS["upper"]


# --------------------------------------------------------------------------- errors
def test_errors_name_the_problem_and_the_file():
    """No data; two chambers (each file with its chamber); a confidence outside (0, 1); too few
    readings; dependent terms; auto without a positive volume or with too few readings."""
    with pytest.raises(InputError) as err:
        fit_compliance([])
    assert err.value.message == "no compliance data to fit"
    up, lo = _cd(V, 2 * V, path="u.csv"), _cd(V, 2 * V, path="l.csv", chamber="lower")
    with pytest.raises(InputError) as err:
        fit_compliance([up, lo])
    assert err.value.message == (
        "files of different chambers cannot be fitted together: u.csv (upper), l.csv (lower)"
    )
    for level in (0.0, 1.0, 2):
        with pytest.raises(InputError) as err:
            fit_compliance(up, (0, 1), confidence=level)
        assert err.value.message == (
            f"confidence level {level!r}: expected a number between 0 and 1"
        )
    with pytest.raises(InputError) as err:
        fit_compliance(_cd([1.0, 2.0], [2.0, 4.0], path="few.csv"), (0, 1))
    assert err.value.message == (
        "2 usable readings for 2 terms: need at least 3 (fewer exponents, --exponents, or more "
        "readings)"
    )
    assert err.value.file == "few.csv"
    assert fit_compliance(_cd([1.0, 2.0, 3.0], [2.0, 4.0, 6.1]), (0, 1)).dof == 1
    with pytest.raises(InputError) as err:
        fit_compliance(_cd([2.0, 2.0, 2.0], [1.0, 2.0, 3.0], path="flat.csv"), (1, 7 / 6))
    assert err.value.message.startswith(
        "the law cannot be determined from these readings: the columns V, V^(7/6) are "
        "linearly dependent on these data"
    )
    assert err.value.file == "flat.csv"
    with pytest.raises(InputError) as err:
        fit_compliance(_cd([-1.0, 0.0, 0.0, -2.0], [1.0, 0.0, 0.0, 2.0], path="neg.csv"), "auto")
    assert err.value.message == "no reading with a positive volume: nothing to fit"
    assert err.value.file == "neg.csv"
    with pytest.raises(InputError) as err:
        fit_compliance(_cd([1.0, 2.0], [2.0, 4.0], path="two.csv"), "auto")
    assert err.value.message == (
        "--exponents auto: no law of 1 to 3 terms V^(k/6) has a positive compliance over the "
        "data range (0 tried on 2 readings)"
    )
    assert err.value.file == "two.csv"


def test_auto_selection_is_reported():
    """'auto' on p = 4 V^(4/3) + noise: whatever law it picks, the fit is OLS on that law's
    terms (numpy's lstsq), the selection in the result names it, and every candidate law of
    1..3 of the 42 terms V^(k/6) was tried: 42 + C(42, 2) + C(42, 3) = 12 383."""
    v = np.linspace(0.5, 3.0, 12)
    p = 4 * v ** (4 / 3) + 0.01 * np.random.default_rng(5).standard_normal(12)
    fit = fit_compliance(_cd(v, p), "auto")
    assert list(fit.exponents) == fit.selection["exponents"]
    assert fit.selection["laws_tried"] == 42 + 861 + 11480
    b, *_ = np.linalg.lstsq(v[:, None] ** np.array(fit.exponents), p, rcond=None)
    assert_allclose(fit.coefficients_kPa, b, rtol=1e-8)  # cond up to ~1e4 for close terms
    # 'auto' also leaves out the negative volumes (V^(k/6) is not real there)
    fit2 = fit_compliance(_cd(np.r_[-0.1, v], np.r_[0.0, p]), "auto")
    assert fit2.rows_used == 12
    assert [r.row for r in fit2.rows_left_out] == [4]
    assert fit2.exponents == fit.exponents


def test_a_zero_volume_is_a_reading_and_the_check_starts_above_it():
    """V = 0 is a valid reading even for non-integer exponents (0^(7/6) = 0): kept.  The
    compliance check runs from the smallest positive volume: p = −V + 2V² read at 0, 0.5..3 cc
    has dp/dV = −1 + 4V ≥ 1 there (positive; C_min = 1/11 at 3 cc), though it is negative
    below 0.25 cc, between the readings 0 and 0.5."""
    v = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 3.0])
    fit = fit_compliance(_cd(v, 29.2 * v ** (7 / 6) - 6.4 * v), (1, 7 / 6))
    assert fit.rows_used == 6
    assert fit.rows_left_out == []
    assert fit.volume_range_cc == (0.0, 3.0)
    fit = fit_compliance(_cd(v, -v + 2 * v**2), (1, 2))
    assert_allclose(fit.coefficients_kPa, [-1.0, 2.0], rtol=TOL)
    assert fit.compliance_positive
    assert_allclose(fit.min_compliance_cc_per_kPa, 1 / 11, rtol=1e-12)


def test_minimum_compliance_where_dp_dv_is_largest_at_small_or_inner_volumes():
    """p = 4 √V on 0.25..3 cc: dp/dV = 2/√V is largest at the smallest volume, C_min = 0.25
    cc/kPa at 0.25 cc.  p = 2V² − V³/3 on 0.5..3.5 cc: dp/dV = 4V − V² peaks inside, at 2 cc,
    C_min = 1/4; on the check's 200 volumes (step h = 3/199) the peak is missed by at most
    (h/2)² = 5.7e-5 kPa/cc, so C_min is 1/4 to 2e-5 relative (50 volumes would miss by 2e-4)."""
    v = np.array([0.25, 0.5, 1.0, 2.0, 3.0])
    fit = fit_compliance(_cd(v, 4 * np.sqrt(v)), (0.5, 1))
    assert_allclose(fit.min_compliance_cc_per_kPa, 0.25, rtol=1e-9)
    v = np.linspace(0.5, 3.5, 7)
    fit = fit_compliance(_cd(v, 2 * v**2 - v**3 / 3), (2, 3))
    assert fit.compliance_positive
    assert abs(4 * fit.min_compliance_cc_per_kPa - 1) < 2e-5


def test_run_curves_are_compared_on_200_volumes_and_from_the_lowest_one():
    """Exponents (1, 2): run A p = 2V and run B p = V² on the same volumes 0.5..1.7 cc differ
    by 2V − V², largest (1 kPa) at 1 cc, inside the range: found on 200 volumes to
    (h/2)² = 9e-6 kPa (50 volumes: 1.5e-4).  Runs that do not overlap, A = 3 + V on
    0.5..1 cc and B = 1 + 2V on 2..3 cc, differ by |2 − V|, largest (1.5 kPa) at the lowest
    volume of either, 0.5 cc."""
    v = np.linspace(0.5, 1.7, 7)
    fit = fit_compliance(_cd(np.r_[v, v], np.r_[2 * v, v**2], ["A"] * 7 + ["B"] * 7), (1, 2))
    assert_allclose(fit.runs[0].coefficients_kPa, [2.0, 0.0], atol=1e-12)
    assert_allclose(fit.runs[1].coefficients_kPa, [0.0, 1.0], atol=1e-12)
    assert abs(fit.max_run_curve_difference_kPa - 1.0) < 2e-5
    va, vb = np.linspace(0.5, 1.0, 5), np.linspace(2.0, 3.0, 5)
    fit = fit_compliance(
        _cd(np.r_[va, vb], np.r_[3 + va, 1 + 2 * vb], ["A"] * 5 + ["B"] * 5), (0, 1)
    )
    assert_allclose(fit.max_run_curve_difference_kPa, 1.5, rtol=TOL)


def test_rows_left_out_sort_by_file_name_then_line():
    """The file is the text before the first ': ' of the reason: 'x.csv' sorts before
    'x.csv2' (a prefix), and within a file the rows go by line, whatever their reasons say."""
    reasons = [(5, "column 'q': 'y' is not a number"), (12, "empty cell"),
               (20, "column 'p': 'x' is not a number")]  # fmt: skip
    a = _cd(V, 2 * V, path="x.csv2", left=[LeftOutRow(r, t) for r, t in reasons])
    b = _cd(V, 2 * V, path="x.csv", left=[LeftOutRow(r, t) for r, t in reasons])
    fit = fit_compliance([a, b], (0, 1))
    assert [(r.reason.split(":")[0], r.row) for r in fit.rows_left_out] == [
        ("x.csv", 5), ("x.csv", 12), ("x.csv", 20), ("x.csv2", 5), ("x.csv2", 12),
        ("x.csv2", 20),
    ]  # fmt: skip


def test_auto_on_volumes_below_one_cc():
    """A top element's small volumes (0.05..0.9 cc) are positive readings: 'auto' fits them."""
    v = np.linspace(0.05, 0.9, 12)
    p = 30 * v + 0.01 * np.random.default_rng(6).standard_normal(12)
    fit = fit_compliance(_cd(v, p), "auto")
    assert fit.rows_used == 12
    assert fit.volume_range_cc == pytest.approx((0.05, 0.9), rel=1e-14)
