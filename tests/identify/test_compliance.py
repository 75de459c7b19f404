"""Chamber compliance regression against known truth (Eqs. 15–16 and random laws)."""

import itertools
import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hydromount import cli
from hydromount.datasets.compliance import read_compliance
from hydromount.datasets.paramfile import read_toml
from hydromount.datasets.synthetic.compliance import PAPER_LAWS, write_compliance_csv
from hydromount.errors import InputError
from hydromount.identify.compliance import (
    ComplianceFit,
    fit_compliance,
    format_exponent,
    parse_exponents,
)
from hydromount.params import Chamber

#: A coefficient is "recovered" when it is within this many of its standard errors of the
#: truth: for a normal estimate |z| > 4 has probability 6e-5, and the seeds are fixed.
K_SIGMA = 4.0
JSON_KEYS = {
    "chamber",
    "exponents",
    "coefficients_kPa",
    "stderr_kPa",
    "volume_range_cc",
    "rows_used",
    "rows_left_out",
    "rms_residual_kPa",
}


def _fit(path, exponents=None, **kw) -> ComplianceFit:
    return fit_compliance(read_compliance(path), exponents, **kw)


# --------------------------------------------------------------------------- the paper's laws
@pytest.mark.parametrize(("chamber", "seed"), [("upper", 11), ("lower", 12)])
def test_recovers_paper_law(tmp_path, chamber, seed):
    """Eq. (15) (−6.4, 29.2) and Eq. (16) (5.26e-3, −8.9e-8, 1.41e-8) from sight-glass data.

    Noise put in: level read to 0.5 mm with σ = 0.3 mm reading noise (σ_V = 0.026 cc upper,
    0.24 cc lower), gauge σ = 0.05 kPa; 2 runs × 21 set-points 0..100 kPa.
    """
    path, truth = write_compliance_csv(tmp_path / f"{chamber}.csv", chamber, seed=seed)
    fit = _fit(path, solver="lmfit")
    assert fit.exponents == truth.exponents
    z = (np.array(fit.coefficients_kPa) - truth.coefficients_kPa) / fit.stderr_kPa
    assert np.all(np.abs(z) < K_SIGMA), z
    # same standard errors from lmfit and from the QR factor alone
    qr = _fit(path, solver="qr")
    assert_allclose(qr.coefficients_kPa, fit.coefficients_kPa, rtol=1e-12)
    assert_allclose(qr.stderr_kPa, fit.stderr_kPa, rtol=1e-6)
    assert fit.solver_result is not None
    assert fit.solver_result.success
    assert fit.compliance_positive


#: Reading noise in p only (the OLS model holds exactly): gauge σ 1 kPa, level read exactly.
P_NOISE = {"noise_mm": 0.0, "resolution_mm": 0.0, "pressure_noise_kPa": 1.0}


@pytest.mark.parametrize("chamber", ["upper", "lower"])
@pytest.mark.parametrize("noise", ["pressure", "bench"])
def test_stderr_consistent_with_noise_monte_carlo(tmp_path, chamber, noise):
    """30 seeds: the seed-to-seed scatter against the reported s²(AᵀA)⁻¹.

    Noise in p only: OLS is exact, the ratio sd/stderr must be 1; the sample sd of 30 seeds
    is good to ±13 % (1σ), so 0.7..1.35 (≈ ±2.5σ), and the mean must sit within 3 standard
    errors of the mean of the truth.

    Bench noise (level σ 0.3 mm, 0.5 mm resolution): the noise is in V, not p (errors in
    variables).  Measured over 200 seeds: upper sd/stderr 0.98–0.99 and bias 0.16 stderr;
    lower sd/stderr 0.60–0.85 (dp/dV grows ~30-fold over the range, so the p-equivalent noise
    is heteroscedastic and OLS's stderr is conservative) and bias 0.47–0.69 stderr.  Checked:
    stderr not optimistic (sd/stderr < 1.35), bias below 1 stderr, every seed within K_SIGMA.
    """
    kw = P_NOISE if noise == "pressure" else {}
    seeds = range(100, 130)
    coefs, errs = [], []
    for seed in seeds:
        path, truth = write_compliance_csv(tmp_path / f"{seed}.csv", chamber, seed=seed, **kw)
        fit = _fit(path, solver="qr")
        coefs.append(fit.coefficients_kPa)
        errs.append(fit.stderr_kPa)
    coefs, errs = np.array(coefs), np.array(errs)
    sd, se = coefs.std(axis=0, ddof=1), errs.mean(axis=0)
    bias = coefs.mean(axis=0) - truth.coefficients_kPa
    z = (coefs - np.array(truth.coefficients_kPa)) / errs
    assert np.all(np.abs(z) < K_SIGMA), np.abs(z).max(axis=0)
    if noise == "pressure":
        assert np.all((sd / se > 0.7) & (sd / se < 1.35)), sd / se
        assert np.all(np.abs(bias) < 3 * sd / np.sqrt(len(seeds))), bias / sd
    else:
        assert np.all(sd / se < 1.35), sd / se
        assert np.all(np.abs(bias) < se), bias / se


def test_any_ols_reproduces_the_coefficients(tmp_path):
    path, _ = write_compliance_csv(tmp_path / "u.csv", "upper", seed=3)
    fit = _fit(path)
    design = fit.volume_cc[:, None] ** np.array(fit.exponents)
    b = np.linalg.lstsq(design, fit.gauge_kPa, rcond=None)[0]
    # numpy's SVD solver on the same (well enough conditioned, cond ~1e3) matrix
    assert_allclose(fit.coefficients_kPa, b, rtol=1e-10)
    resid = fit.gauge_kPa - design @ b
    assert_allclose(fit.rms_residual_kPa, np.sqrt(np.mean(resid**2)), rtol=1e-10)
    s2 = resid @ resid / (len(resid) - 2)
    assert_allclose(fit.covariance, s2 * np.linalg.inv(design.T @ design), rtol=1e-6)


def test_offset_term_recovers_a_gauge_zero_error(tmp_path):
    """A gauge reading 0.8 kPa high: exponent 0 takes it up, the law stays Eq. (15)."""
    path, truth = write_compliance_csv(tmp_path / "u.csv", "upper", seed=4)
    text = path.read_text().splitlines()
    head = next(i for i, line in enumerate(text) if line.startswith("p_gauge"))
    rows = []
    for line in text[head + 1 :]:
        p, h, run = line.split(",")
        rows.append(f"{float(p) + 0.8:.10g},{h},{run}")
    path.write_text("\n".join([*text[: head + 1], *rows]) + "\n")
    fit = _fit(path, (0, 1, 7 / 6))
    true = np.array([0.8, *truth.coefficients_kPa])
    z = (np.array(fit.coefficients_kPa) - true) / fit.stderr_kPa
    assert np.all(np.abs(z) < K_SIGMA), z


# --------------------------------------------------------------------------- properties
@st.composite
def laws(draw):
    """Two-term laws p = c1 V^e1 + c2 V^e2 with positive terms reaching 60..150 kPa at V_max.

    V_max 1..50 cc spans a top element (~3 cc) to a bellow (~45 cc); the tube is sized so that
    V_max is a 60 mm level drop, as on the bench.
    """
    e1 = draw(st.sampled_from([1.0, 7 / 6, 4 / 3, 1.5, 2.0, 2.5]))
    e2 = e1 + draw(st.sampled_from([0.5, 1.0, 2.0, 3.5]))
    v_max = draw(st.floats(1.0, 50.0))
    p_max = draw(st.floats(60.0, 150.0))
    share = draw(st.floats(0.15, 0.85))
    c1 = share * p_max / v_max**e1
    c2 = (1 - share) * p_max / v_max**e2
    tube_cm = float(np.sqrt(4 * (v_max / 6.0) / np.pi))
    return (e1, e2), (c1, c2), p_max, tube_cm


@settings(max_examples=20, deadline=None, derandomize=True)
@given(law=laws(), seed=st.integers(0, 2**16))
def test_random_laws_are_recovered(law, seed):
    exps, coefs, p_max, tube_cm = law
    with tempfile.TemporaryDirectory() as d:
        path, _truth = write_compliance_csv(
            Path(d) / "c.csv",
            "lower",
            exps,
            coefs,
            seed=seed,
            p_max_kPa=p_max,
            step_kPa=p_max / 20,
            tube_diameter_cm=tube_cm,
        )
        fit = _fit(path, exps, solver="qr")
    z = (np.array(fit.coefficients_kPa) - coefs) / fit.stderr_kPa
    # K_SIGMA over 20 examples of 2 coefficients: P(any |z| > 4) ≈ 2e-3, derandomized.
    assert np.all(np.abs(z) < K_SIGMA), (z, law)
    assert fit.compliance_positive


UNIT_FORMS = [
    (pr, pu, vol, vu)
    for pr, pu in itertools.product(("p_gauge", "p_abs"), ("kPa", "psi", "bar"))
    for vol, vu in (
        ("level_drop", "mm"),
        ("level_drop", "in"),
        ("volume", "cc"),
        ("volume", "ml"),
        ("volume", "in^3"),
    )
]


@settings(
    max_examples=12,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    form=st.sampled_from(UNIT_FORMS),
    chamber=st.sampled_from(["upper", "lower"]),
    seed=st.integers(0, 1000),
)
def test_fit_is_invariant_to_the_units_of_the_csv(tmp_path, form, chamber, seed):
    pr, pu, vol, vu = form
    base, _ = write_compliance_csv(tmp_path / "base.csv", chamber, seed=seed)
    other, _ = write_compliance_csv(
        tmp_path / "other.csv",
        chamber,
        seed=seed,
        pressure=pr,
        pressure_unit=pu,
        volume=vol,
        volume_unit=vu,
    )
    a, b = _fit(base, solver="qr"), _fit(other, solver="qr")
    # The CSV holds 10 significant digits; an absolute pressure (≈ 200 kPa) keeps ~8 digits of
    # a 1 kPa gauge reading, and the correlated coefficients amplify that (measured ≤ 1.1e-8):
    # equal within 1e-7.
    assert_allclose(b.coefficients_kPa, a.coefficients_kPa, rtol=1e-7)
    assert_allclose(b.stderr_kPa, a.stderr_kPa, rtol=1e-6)
    assert b.rows_used == a.rows_used


@settings(
    max_examples=10,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(chamber=st.sampled_from(["upper", "lower"]), order_seed=st.integers(0, 10_000))
def test_fit_is_invariant_to_row_order(tmp_path, chamber, order_seed):
    path, _ = write_compliance_csv(tmp_path / "c.csv", chamber, seed=7)
    lines = path.read_text().splitlines()
    head = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    rows = lines[head + 1 :]
    np.random.default_rng(order_seed).shuffle(rows)
    shuffled = tmp_path / "s.csv"
    shuffled.write_text("\n".join([*lines[: head + 1], *rows]) + "\n")
    a, b = _fit(path, solver="qr"), _fit(shuffled, solver="qr")
    # Same numbers summed in another order: rounding only (1e-16 × cond ~1e4).
    assert_allclose(b.coefficients_kPa, a.coefficients_kPa, rtol=1e-9)
    assert_allclose(b.stderr_kPa, a.stderr_kPa, rtol=1e-9)


# --------------------------------------------------------------------------- automatic terms
@pytest.mark.parametrize("chamber", ["upper", "lower"])
def test_auto_picks_true_exponents_on_clean_data(tmp_path, chamber):
    """Level read exactly to 1e-3 mm (no resolution step), gauge σ 1e-4 kPa.

    Measured: at this noise auto picks the paper's exponents for both chambers.  With the
    bench's 0.3 mm reading noise and 0.5 mm resolution it does not (next test), and with
    next to no noise (1e-5 mm) it picks a 3-term law for the upper chamber: searching
    12 383 laws finds one that beats the BIC penalty by fitting the CSV's rounding.
    """
    path, truth = write_compliance_csv(
        tmp_path / "c.csv", chamber, seed=3, resolution_mm=0, noise_mm=1e-3,
        pressure_noise_kPa=1e-4,
    )  # fmt: skip
    fit = _fit(path, "auto", solver="qr")
    assert_allclose(fit.exponents, truth.exponents, rtol=1e-12)
    assert fit.selection["laws_tried"] == 42 + 861 + 11480
    assert fit.compliance_positive


@pytest.mark.parametrize("chamber", ["upper", "lower"])
def test_auto_on_bench_noise_gives_an_equivalent_law(tmp_path, chamber):
    """At bench noise the exponents are not determined; the chosen law must still be as good.

    Its curve stays within 3 rms residuals of the true law over the data range, and its
    rms residual is no worse than the true exponents' fit.
    """
    path, truth = write_compliance_csv(tmp_path / "c.csv", chamber, seed=5)
    auto = _fit(path, "auto", solver="qr")
    paper = _fit(path, solver="qr")
    assert auto.rms_residual_kPa <= paper.rms_residual_kPa * (1 + 1e-12)
    v = np.linspace(*auto.volume_range_cc, 200)
    true_p = np.power(v[:, None], truth.exponents) @ np.array(truth.coefficients_kPa)
    assert np.max(np.abs(auto.gauge_kpa(v) - true_p)) < 3 * auto.rms_residual_kPa
    assert auto.compliance_positive


def test_auto_rejects_laws_without_positive_compliance(tmp_path):
    """Data that follow p = 30 V − 20 V² + 4 V³ exactly: dp/dV < 0 for 1.23 < V < 2.1 cc.

    The exact law (1, 2, 3) has the smallest residual but a negative compliance in the data
    range, so auto must reject it (and everything like it) and choose another law.
    """
    v = np.linspace(0.0, 3.0, 31)
    p = 30 * v - 20 * v**2 + 4 * v**3
    rows = "".join(f"{pi:.10g},{vi:.10g}\n" for pi, vi in zip(p, v, strict=True))
    path = tmp_path / "dip.csv"
    path.write_text(
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\n" + rows
    )
    exact = _fit(path, (1, 2, 3), solver="qr")
    assert not exact.compliance_positive
    assert exact.min_compliance_cc_per_kPa is None
    assert "WARNING: dV/dp is not positive" in exact.summary()
    auto = _fit(path, "auto", solver="qr")
    assert auto.compliance_positive
    assert auto.exponents != (1.0, 2.0, 3.0)
    assert auto.selection["rejected_non_positive_compliance"] > 0
    assert auto.rms_residual_kPa > exact.rms_residual_kPa


# --------------------------------------------------------------------------- the fit object
def test_runs_spread_and_hysteresis(tmp_path):
    """Unloading reads 0.05 cc more than loading (hysteresis): the spread shows it."""
    path, _ = write_compliance_csv(tmp_path / "u.csv", "upper", seed=8, noise_mm=0.05)
    lines = path.read_text().splitlines()
    out = []
    for line in lines:
        if line.endswith(",unloading"):
            p, h, run = line.split(",")
            line = f"{p},{float(h) + 0.05 / (np.pi * 0.25) * 10:.10g},{run}"
        out.append(line)
    path.write_text("\n".join(out) + "\n")
    fit = _fit(path)
    assert [r.run for r in fit.runs] == ["loading", "unloading"]
    loading, unloading = fit.runs
    # more volume at the same pressure on unloading: the law reads high there, residual < 0
    assert loading.mean_residual_kPa > 0 > unloading.mean_residual_kPa
    assert loading.coefficients_kPa is not None
    assert unloading.coefficients_kPa is not None
    # 0.05 cc at dp/dV ≈ 28 kPa/cc (mid-range slope of Eq. 15) ≈ 1.4 kPa between the curves
    assert 0.7 < fit.max_run_curve_difference_kPa < 2.5
    d = fit.to_dict()
    assert [r["run"] for r in d["runs"]] == ["loading", "unloading"]


def test_files_of_one_chamber_fitted_together_and_chambers_kept_apart(tmp_path):
    a, _ = write_compliance_csv(tmp_path / "a.csv", "upper", seed=1)
    b, _ = write_compliance_csv(tmp_path / "b.csv", "upper", seed=2)
    lower, _ = write_compliance_csv(tmp_path / "l.csv", "lower", seed=3)
    fit = fit_compliance([read_compliance(a), read_compliance(b)], solver="qr")
    assert fit.rows_used == _fit(a).rows_used + _fit(b).rows_used
    assert {r.run for r in fit.runs} == {
        "a.csv:loading",
        "a.csv:unloading",
        "b.csv:loading",
        "b.csv:unloading",
    }
    # seed 1 has a negative level reading: left out, named with its file
    assert any(r.reason.startswith("a.csv: volume") for r in fit.rows_left_out)
    with pytest.raises(InputError, match="files of different chambers"):
        fit_compliance([read_compliance(a), read_compliance(lower)])


def test_to_chamber_and_fragment_round_trip(tmp_path):
    path, _ = write_compliance_csv(tmp_path / "l.csv", "lower", seed=9)
    fit = _fit(path, confidence=0.95)
    frag = fit.to_fragment()
    assert frag["schema"] == "hydromount/1"
    chamber = Chamber.from_dict(frag["lower_chamber"], prefix="lower_chamber")
    assert chamber == fit.to_chamber()
    prov = frag["provenance"]["lower_chamber"]
    assert prov["sources"][0]["file"] == str(path)
    assert len(prov["sources"][0]["sha256"]) == 64
    assert prov["data_range"]["volume_range_cc"] == list(fit.volume_range_cc)
    assert prov["uncertainties"]["confidence_level"] == 0.95
    # the SI law of the simulator agrees with the fit, and V(p) inverts it
    v_m3 = 30e-6
    assert_allclose(chamber.gauge_pa(v_m3), fit.gauge_kpa(30.0) * 1e3, rtol=1e-12)
    assert_allclose(chamber.volume_m3(chamber.gauge_pa(v_m3)), v_m3, rtol=1e-9)
    assert chamber.compliance(v_m3) > 0
    # t intervals: c ± t(0.975, n − 3)·stderr
    from scipy.stats import t

    q = t.ppf(0.975, fit.dof)
    assert_allclose(
        fit.confidence_intervals_kPa[:, 1] - fit.coefficients_kPa, q * np.array(fit.stderr_kPa)
    )


def test_bad_exponents_and_too_few_rows(tmp_path):
    with pytest.raises(InputError, match="'x' is not a number or fraction"):
        parse_exponents("1,x")
    with pytest.raises(InputError, match="each only once"):
        parse_exponents("1,1")
    with pytest.raises(InputError, match="expected a finite number ≥ 0"):
        parse_exponents("-1,2")
    assert parse_exponents(" 1, 7/6 ") == (1.0, 7 / 6)
    assert parse_exponents("AUTO") == "auto"
    assert format_exponent(7 / 6) == "7/6"
    assert format_exponent(2.5) == "2.5"
    path = tmp_path / "few.csv"
    path.write_text("# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\n1,1\n")
    with pytest.raises(InputError, match="1 usable readings for 2 terms"):
        _fit(path)
    path.write_text(
        "# hydromount: compliance\n# chamber: upper\np_gauge [kPa],volume [cc]\n1,1\n2,1\n3,1\n"
    )
    with pytest.raises(InputError, match="linearly dependent"):
        _fit(path)


# --------------------------------------------------------------------------- command line
def test_cli_table_json_fragment_and_plot(tmp_path, capsys):
    upper, _ = write_compliance_csv(tmp_path / "upper.csv", "upper", seed=1)
    frag = tmp_path / "upper.toml"
    png = tmp_path / "upper.png"
    args = ["fit", "compliance", str(upper), "--exponents", "1,7/6"]
    assert cli.main([*args, "--confidence", "0.95", "-o", str(frag), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    for text in ("V^(7/6)", "coefficient [kPa/cc^e]", "std. error", "95% interval (t)",
                 "data range:", "rows used:     41 (1 left out)", "line 52: volume",
                 "rms residual:", "loading", "unloading"):  # fmt: skip
        assert text in out, text
    data = read_toml(frag)
    chamber = Chamber.from_dict(data["upper_chamber"], str(frag), "upper_chamber")
    assert chamber.exponents == (1.0, 7 / 6)
    assert data["provenance"]["upper_chamber"]["rows_used"] == 41
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    assert cli.main([*args, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert JSON_KEYS <= set(d)
    assert d["chamber"] == "upper"
    assert d["rows_used"] == 41
    assert d["rows_left_out"][0]["row"] == 52
    assert set(d["rows_left_out"][0]) == {"row", "reason"}


def test_cli_both_chambers(tmp_path, capsys):
    upper, _ = write_compliance_csv(tmp_path / "upper.csv", "upper", seed=1)
    lower, _ = write_compliance_csv(tmp_path / "lower.csv", "lower", seed=2)
    frag = tmp_path / "both.toml"
    args = ["fit", "compliance", str(lower), str(upper), "--solver", "qr"]
    assert cli.main([*args, "--json", "-o", str(frag)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [x["chamber"] for x in d] == ["upper", "lower"]
    assert d[1]["exponents"] == list(PAPER_LAWS["lower"][0])
    data = read_toml(frag)
    Chamber.from_dict(data["upper_chamber"], str(frag), "upper_chamber")
    Chamber.from_dict(data["lower_chamber"], str(frag), "lower_chamber")
    assert set(data["provenance"]) == {"upper_chamber", "lower_chamber"}


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--exponents", "1,seven"], "--exponents: 'seven' is not a number or fraction"),
        (["--exponents", "1/0"], "--exponents: '1/0' is not a number or fraction"),
        (["--confidence", "1.5"], "confidence level 1.5: expected a number between 0 and 1"),
        (["--confidence", "high"], "argument --confidence: invalid float value"),
    ],
)
def test_cli_bad_options_exit_2(tmp_path, capsys, extra, message):
    upper, _ = write_compliance_csv(tmp_path / "upper.csv", "upper", seed=1)
    assert cli.main(["fit", "compliance", str(upper), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
