"""The batch report: a passing, a failing and an erroring case; HTML, CSV, PDF, exit codes."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from report_checks import check_self_contained, read_scores

from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.reports.batch import flatten_scores
from hydromount.simulate import steady_state


@pytest.fixture(scope="module")
def manifest(tmp_path_factory):
    """Three cases against the built-in code N set.

    - ``same model``: measured from the same parameters (sensor noise only): passes.
    - ``more air``: measured from a mount with 0.08 cc of trapped air (the set has 0.025 cc):
      its F_T fit falls below the 95 % threshold of the case.
    - ``missing file``: the measured file does not exist: errors, and the others still run.
    """
    d = tmp_path_factory.mktemp("report")
    params = builtin_params("kim-singh-1993-N")
    other = params.with_values({"upper_chamber.trapped_air_cc": 0.08})
    for name, p in (("same", params), ("air", other)):
        clean = steady_state(p, 12.0, 0.5e-3).to_timehistory()
        rec = as_measured(clean, cycles=4.5, sample_rate_hz=1500.0, seed=3, start_phase_rad=1.0)
        write_timehistory(d / f"{name}.csv", rec)
    (d / "manifest.toml").write_text(
        """
title = "Three cases"
[thresholds]
max_abs_K_error_percent = 5.0
max_abs_phi_error_deg = 3.0
[[cases]]
name = "same model"
measured = "same.csv"
params = "kim-singh-1993-N"
[[cases]]
name = "more air"
measured = "air.csv"
params = "kim-singh-1993-N"
[cases.thresholds]
min_F_T_fit_percent = 95.0
[[cases]]
name = "missing file"
measured = "nowhere.csv"
params = "kim-singh-1993-N"
"""
    )
    return d


@pytest.fixture(scope="module")
def report(manifest):
    out = manifest / "out"
    code = main(["report", str(manifest / "manifest.toml"), "-o", str(out), "--jobs", "2"])
    return code, out


def test_exit_code_and_states(report):
    code, out = report
    assert code == 1  # a case failed its thresholds
    rows = read_scores(out / "scores.csv")
    assert {k: v["state"] for k, v in rows.items()} == {
        "same model": "pass",
        "more air": "fail",
        "missing file": "error",
    }
    assert "no such file" in rows["missing file"]["message"]
    assert "F_T_fit_percent" in rows["more air"]["failures"]


def test_worst_first_and_self_contained(report):
    _code, out = report
    html = (out / "index.html").read_text()
    # the summary lists errored, then failed, then passed cases
    assert html.index("missing file") < html.index("more air") < html.index("same model")
    assert check_self_contained(out / "index.html") >= 2  # one figure per case that ran
    assert (out / "report.pdf").read_bytes().startswith(b"%PDF")
    assert "numpy" in html
    assert "sha256" in html


def test_scores_all_csv_matches_compare_json(report, manifest, capsys):
    _code, out = report
    rows = read_scores(out / "scores-all.csv")
    assert main(["compare", str(manifest / "same.csv"), "kim-singh-1993-N", "--json"]) == 0
    expected = flatten_scores(json.loads(capsys.readouterr().out))
    for key, value in expected.items():
        if value is None:
            assert rows["same model"][key] == ""
        elif isinstance(value, bool):
            assert rows["same model"][key] == str(value).lower()
        else:
            # the same computation in another process: equal to rounding
            assert_allclose(float(rows["same model"][key]), value, rtol=1e-9, atol=1e-12)


def test_bad_manifest_exit_2(tmp_path, capsys):
    bad = tmp_path / "m.toml"
    bad.write_text('title = "x"\n')
    assert main(["report", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert "key 'cases'" in capsys.readouterr().err


def test_report_flags_cavitation(report, manifest, tmp_path):
    """Code N: p1 stays above 7.4 kPa at 12 Hz, 0.5 mm (no flag in the report) and falls to
    3.0 kPa at 15 Hz (flagged); the minima come from independent steady states."""
    from hydromount.compare import compare
    from hydromount.reports.cavitation import cavitation_warnings

    params = builtin_params("kim-singh-1993-N")
    assert steady_state(params, 12.0, 0.5e-3).p1_min_pa > 7.4e3
    _code, out = report
    assert "predicted cavitation" not in (out / "index.html").read_text()
    assert cavitation_warnings(compare(manifest / "same.csv", params), params) == []
    clean = steady_state(params, 15.0, 0.5e-3)
    assert clean.p1_min_pa < 7.4e3
    rec = as_measured(clean.to_timehistory(), cycles=4.5, sample_rate_hz=1500.0, seed=3)
    write_timehistory(tmp_path / "m15.csv", rec)
    (warning,) = cavitation_warnings(compare(tmp_path / "m15.csv", params), params)
    assert warning.startswith("predicted cavitation: p1 falls to 3.0")
    (tmp_path / "m.toml").write_text(
        'title = "15 Hz"\n[[cases]]\nname = "n15"\nmeasured = "m15.csv"\n'
        'params = "kim-singh-1993-N"\n'
    )
    assert main(["report", str(tmp_path / "m.toml"), "-o", str(tmp_path / "o")]) == 0
    html = (tmp_path / "o/index.html").read_text()
    # the summary shows a short badge with the whole sentence on hover; the case's section
    # gives the sentence in full beside the same badge
    assert '<span class="badge" title="predicted cavitation: p1 falls to 3.0' in html
    assert '<span class="badge">cavitation</span> predicted cavitation: p1 falls to 3.0' in html


def test_scores_csv_key_columns_first_relative_paths_and_rounded(report, manifest):
    _code, out = report
    with (out / "scores.csv").open(newline="", encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    every = read_scores(out / "scores-all.csv")
    key = read_scores(out / "scores.csv")
    # the first columns say what the case is, then the thresholded scores in the manifest's order
    assert header[:5] == ["case", "state", "kind", "measured", "params"]
    assert header[5:8] == ["K_error_percent", "phi_error_deg", "F_T_fit_percent"]
    assert header[-2:] == ["failures", "message"]
    assert len(header) < 30 < len(next(iter(every.values())))
    for name, row in key.items():
        assert not Path(row["measured"]).is_absolute(), row["measured"]
        assert row["measured"] == every[name]["measured"]
        for col in header[5:-2]:
            if row[col] not in ("", "true", "false"):
                # 5 significant digits of the full-precision value: 5e-5 relative at most
                assert_allclose(float(row[col]), float(every[name][col]), rtol=5e-5)
                mantissa = row[col].lstrip("-").split("e")[0].replace(".", "").lstrip("0")
                assert len(mantissa) <= 5, row[col]
    assert key["same model"]["measured"] == "same.csv"


def test_report_prints_every_file_it_wrote(manifest, tmp_path, capsys):
    out = tmp_path / "printed"
    code = main(["report", str(manifest / "manifest.toml"), "-o", str(out),
                 "--junit", str(out / "junit.xml")])  # fmt: skip
    assert code == 1
    text = capsys.readouterr().out
    for name in ("index.html", "report.pdf", "scores.csv", "scores-all.csv", "junit.xml"):
        assert str(out / name) in text, name
        assert (out / name).is_file(), name


def test_report_writes_the_score_tables_as_workbooks(manifest, tmp_path, capsys):
    import pandas as pd

    out = tmp_path / "books"
    assert main(["report", str(manifest / "manifest.toml"), "-o", str(out),
                 "--format", "xlsx"]) == 1  # fmt: skip
    text = capsys.readouterr().out
    for name in ("scores", "scores-all"):
        assert str(out / f"{name}.xlsx") in text
    # scores.csv (5 significant digits): the workbook holds exactly the CSV's numbers
    book = pd.read_excel(out / "scores.xlsx")
    pd.testing.assert_frame_equal(book, pd.read_csv(out / "scores.csv"), check_exact=True)
    # scores-all.csv (every digit): a workbook keeps 16 significant digits (openpyxl writes
    # "%.16g"; Excel itself keeps 15), so its numbers are the CSV's to 1e-15 relative
    book = pd.read_excel(out / "scores-all.xlsx")
    # read as the package's own reader reads a CSV (pandas 2's default parser may miss the
    # nearest double by an ulp; datasets._cells._exact_floats)
    from hydromount.datasets._cells import _exact_floats

    csv = pd.read_csv(out / "scores-all.csv", **_exact_floats(pd))
    assert list(book.columns) == list(csv.columns)
    for col in csv.columns:
        if pd.api.types.is_numeric_dtype(csv[col]):
            np.testing.assert_allclose(book[col], csv[col], rtol=1e-15, atol=0, err_msg=col)
        else:
            assert book[col].tolist() == csv[col].tolist(), col
