"""A report case of kind ``drive`` (issue 27): a sine-sweep record against its truth and
against a mount with more trapped air; the case shows its FRF and its time overlay."""

from __future__ import annotations

import pytest
from report_checks import check_self_contained, read_scores

from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.testing import BenchFiles


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("drive-report")
    bench = BenchFiles(d)
    bench.drive_record("sweep.csv", params="kim-singh-1993-N", seed=5)
    more_air = builtin_params("kim-singh-1993-N").with_values(
        {"upper_chamber.trapped_air_cc": 0.08}
    )
    bench.drive_record("air.csv", params=more_air, seed=6)
    (d / "manifest.toml").write_text(
        """
title = "Sweeps"
[thresholds]
max_frf_K_error_percent = 1.0
max_frf_phi_error_deg = 1.0
[[cases]]
name = "same mount"
measured = "sweep.csv"
params = "kim-singh-1993-N"
[[cases]]
name = "more air"
measured = "air.csv"
params = "kim-singh-1993-N"
""",
        encoding="utf-8",
    )
    out = d / "out"
    code = main(["report", str(d / "manifest.toml"), "-o", str(out), "--jobs", "1"])
    return code, out


def test_the_drive_cases_pass_and_fail_on_their_frf(report):
    code, out = report
    assert code == 1  # the mount with more air fails
    rows = read_scores(out / "scores.csv")
    assert {k: v["kind"] for k, v in rows.items()} == {"same mount": "drive", "more air": "drive"}
    assert rows["same mount"]["state"] == "pass"
    assert rows["more air"]["state"] == "fail"
    # 0.025 cc against 0.08 cc of trapped air: the FRF's median |K| error 1.99 % (0.60 deg),
    # against 0.07 % (0.06 deg) for the sweep of the set itself, the sensor noise on 4 s (measured)
    assert float(rows["same mount"]["frf_K_error_percent"]) < 0.2
    assert float(rows["more air"]["frf_K_error_percent"]) > 1.0
    assert "frf_K_error_percent" in rows["more air"]["failures"]


def test_each_case_shows_its_figure(report):
    _code, out = report
    html = (out / "index.html").read_text(encoding="utf-8")
    assert check_self_contained(out / "index.html") >= 2  # the FRF and overlay of each case
    assert "FRF |K| error, median [%]" in html
    assert "drive record" in html  # the case's summary table
