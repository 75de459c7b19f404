"""What a reviewer and a CI server read: the page's overview and tables, the PDF, JUnit XML.

One report of four cases against the built-in code N set, each with a known outcome:

- ``same model``: measured from the same parameters (sensor noise only): passes;
- ``more air``: a mount with 0.08 cc of trapped air (the set has 0.025 cc) measured; its own
  threshold asks an F_T fit of 95 %, which the extra air's compliance spoils: fails;
- ``tight K``: the same record as ``same model`` with ``max_abs_K_error_percent = 1e-6``, a limit
  no noisy record meets: fails on K alone;
- ``missing file``: the measured file does not exist: could not run.
"""

import datetime as dt
import shutil
import subprocess
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import pytest
from report_checks import check_self_contained, read_scores

from hydromount import __version__
from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.datasets.provenance import sha256
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.simulate import steady_state

pytestmark = pytest.mark.slow  # four cases simulated and rendered: a few seconds

TITLE = "Mount N: rig validation (4 cases)"
STATES = {"same model": "pass", "more air": "fail", "tight K": "fail", "missing file": "error"}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("pages")
    (d / "rig").mkdir()
    params = builtin_params("kim-singh-1993-N")
    other = params.with_values({"upper_chamber.trapped_air_cc": 0.08})
    for name, p in (("same", params), ("air", other)):
        clean = steady_state(p, 12.0, 0.5e-3).to_timehistory()
        rec = as_measured(clean, cycles=4.5, sample_rate_hz=1500.0, seed=3, start_phase_rad=1.0)
        write_timehistory(d / "rig" / f"{name}.csv", rec)
    (d / "manifest.toml").write_text(
        f"""
title = "{TITLE}"
[thresholds]
max_abs_K_error_percent = 5.0
max_abs_phi_error_deg = 3.0
[[cases]]
name = "same model"
measured = "rig/same.csv"
params = "kim-singh-1993-N"
[[cases]]
name = "more air"
measured = "rig/air.csv"
params = "kim-singh-1993-N"
[cases.thresholds]
min_F_T_fit_percent = 95.0
[[cases]]
name = "tight K"
measured = "rig/same.csv"
params = "kim-singh-1993-N"
[cases.thresholds]
max_abs_K_error_percent = 1e-6
[[cases]]
name = "missing file"
measured = "rig/nowhere.csv"
params = "kim-singh-1993-N"
"""
    )
    day_before = dt.datetime.now(dt.timezone.utc).date()
    out = d / "out"
    junit = d / "ci" / "report.xml"
    code = main(["report", str(d / "manifest.toml"), "-o", str(out), "--junit", str(junit)])
    days = {day_before, dt.datetime.now(dt.timezone.utc).date()}
    return {"code": code, "dir": d, "out": out, "junit": junit, "days": days}


class _Sections(HTMLParser):
    """Text of the page split by whether it sits inside a <details>, and the images' alts."""

    def __init__(self) -> None:
        super().__init__()
        self.depth = 0
        self.inside: list[str] = []
        self.outside: list[str] = []
        self.alts: list[str] = []
        self.details = 0

    def handle_starttag(self, tag, attrs):
        if tag == "details":
            self.depth += 1
            self.details += 1
        if tag == "img":
            self.alts.append(dict(attrs).get("alt", ""))

    def handle_endtag(self, tag):
        if tag == "details":
            self.depth -= 1

    def handle_data(self, data):
        (self.inside if self.depth else self.outside).append(data)


def _page(out):
    parser = _Sections()
    parser.feed((out / "index.html").read_text(encoding="utf-8"))
    return parser, " ".join(parser.outside), " ".join(parser.inside)


def test_states_and_exit_code(report):
    assert report["code"] == 1
    rows = read_scores(report["out"] / "scores.csv")
    assert {k: v["state"] for k, v in rows.items()} == STATES


def test_overview_figure_and_summary(report):
    parser, visible, _hidden = _page(report["out"])
    assert parser.alts[0].startswith("overview")  # the first figure of the page
    assert check_self_contained(report["out"] / "index.html") == 1 + 3  # overview + 3 that ran
    # the summary's headers name the score, its unit and the default limit
    assert "K error [%] (|·| ≤ 5)" in visible
    assert "φ_K error [deg] (|·| ≤ 3)" in visible
    # a case's own limit is shown in its cell
    assert "(≥ 95)" in visible
    assert "(|·| ≤ 1e-06)" in visible


def test_long_scores_are_collapsed(report):
    _parser, visible, hidden = _page(report["out"])
    # the key rows, with units and the threshold beside each, are visible
    for text in ("K [N/mm]", "φ_K [deg]", "loop area W [J]", "F_T fit [%]", "p1 fit [%]"):
        assert text in visible, text
    # the raw scores (about 60 per case) only in the collapsed section
    for name in ("measured_F_T_harmonics_percent_4", "predicted_settled_from_s"):
        assert name in hidden
        assert name not in visible


def test_no_absolute_path_and_short_hashes(report):
    text = (report["out"] / "index.html").read_text(encoding="utf-8")
    assert str(report["dir"]) not in text
    assert "rig/same.csv" in text
    assert "rig/nowhere.csv" in text  # the error message, relative too
    digest = sha256(report["dir"] / "rig" / "same.csv")
    assert digest[:12] in text
    assert digest not in text  # the short form only


def _pdf_first_page(path):
    from pypdf import PdfReader

    reader = PdfReader(path)
    return reader, reader.pages[0].extract_text()


def test_pdf_cover(report):
    reader, text = _pdf_first_page(report["out"] / "report.pdf")
    assert len(reader.pages) == 1 + 1 + len(STATES)  # cover, overview, one per case
    texts = [text]
    if shutil.which("pdftotext"):  # an independent reader, where the machine has one
        run = subprocess.run(
            ["pdftotext", "-f", "1", "-l", "1", str(report["out"] / "report.pdf"), "-"],
            capture_output=True,
            text=True,
            check=True,
        )
        texts.append(run.stdout)
    for page in texts:
        assert TITLE in page
        assert f"hydromount version: {__version__}" in page
        assert any(day.isoformat() in page for day in report["days"])
        for key in ("max_abs_K_error_percent", "max_abs_phi_error_deg", "min_F_T_fit_percent"):
            assert key in page, key
        for name in STATES:
            assert name in page
        for state in ("PASS", "FAIL", "ERROR"):
            assert state in page


def test_junit_matches_the_report(report):
    assert report["junit"].is_file()
    rows = read_scores(report["out"] / "scores.csv")
    root = ET.parse(report["junit"]).getroot()
    suite = root.find("testsuite")
    assert suite.get("name") == TITLE
    assert suite.get("tests") == "4"
    assert suite.get("failures") == "2"
    assert suite.get("errors") == "1"
    cases = {c.get("name"): c for c in suite.findall("testcase")}
    assert set(cases) == set(STATES)
    for name, case in cases.items():
        assert case.get("classname") == TITLE
        assert float(case.get("time")) >= 0.0
        failure, error = case.find("failure"), case.find("error")
        state = rows[name]["state"]
        assert (failure is not None) == (state == "fail")
        assert (error is not None) == (state == "error")
        if failure is not None:
            assert failure.get("message") == rows[name]["failures"]
        if error is not None:
            assert "no such file" in error.get("message")
            assert str(report["dir"]) not in error.get("message")
    assert "K_error_percent" in cases["tight K"].find("failure").get("message")
    assert "F_T_fit_percent" in cases["more air"].find("failure").get("message")


def test_junit_bad_path_is_input_error(report, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = main(
        [
            "report",
            str(report["dir"] / "manifest.toml"),
            "-o",
            str(tmp_path / "o"),
            "--junit",
            str(blocker / "r.xml"),
        ]
    )
    assert code == 2
    assert "JUnit" in capsys.readouterr().err


def test_verdict_banner_names_the_cases_that_did_not_pass(report):
    html = (report["out"] / "index.html").read_text(encoding="utf-8")
    # an error outranks a failure: the campaign's verdict is the worst state of its cases
    start = html.index('<div class="verdict error"')
    banner = html[start : html.index("</div>", start)]
    assert "ERROR — 3 of 4 cases did not pass (2 failed, 1 could not run)" in banner
    for name in ("missing file", "more air", "tight K"):
        assert name in banner
    assert "same model" not in banner
    assert start < html.index("<table")  # above everything else


def test_a_failed_score_says_how_far_it_is_from_its_limit(report):
    from hydromount.reports.scoretable import margin_text

    rows = read_scores(report["out"] / "scores-all.csv")
    fit = float(rows["more air"]["F_T_fit_percent"])
    assert fit < 95.0
    html = (report["out"] / "index.html").read_text(encoding="utf-8")
    # the gap is the limit minus the value, in the score's unit, and as a share of the limit
    gap = 95.0 - fit
    text = f"{gap:.2g} short of ≥ 95 ({100 * gap / 95:.2g} % of the limit)"
    assert f'<span class="margin">{text}</span>' in html
    assert margin_text(_threshold("min_F_T_fit_percent", 95.0), 95.0) is None  # passes: none


def _threshold(key, limit):
    from hydromount.datasets.manifest import parse_thresholds

    return parse_thresholds({key: limit}, "m.toml", "thresholds")[key]


def test_key_rows_show_measured_and_predicted_for_every_fit(report):
    html = (report["out"] / "index.html").read_text(encoding="utf-8")
    rows = read_scores(report["out"] / "scores-all.csv")
    same = rows["same model"]
    # F̂_T1 = K X of each side (N/mm x mm = N), shown to 4 significant digits
    f1 = float(same["measured_K_N_per_mm"]) * float(same["measured_amplitude_mm"])
    section = html[html.index("same model — PASS") :]
    section = section[: section.index("</section>")]
    for quantity, value in (("F_T: F̂_T1 [N]", f1), ("p1: min [kPa]", same["measured_p1_min_kPa"])):
        cells = f'<td data-label="quantity">{quantity}</td><td class="num" data-label="measured">'
        assert cells + f"{float(value):.4g}</td>" in section, quantity


def test_tables_reflow_on_a_narrow_window(report):
    html = (report["out"] / "index.html").read_text(encoding="utf-8")
    assert "@media (max-width: 640px)" in html
    assert "table.reflow td::before { content: attr(data-label);" in html
    # every data table reflows and every cell carries its header as a label
    assert html.count("<table") == html.count('<table class="reflow') + html.count(
        '<table class="meta"'
    )
    assert '<td data-label="case">' in html


def test_pdf_cover_keeps_long_names_and_reasons_whole(tmp_path):
    """Case names and reasons wrap in their cells instead of being cut, and the cover's room
    below the summary holds the failures and flags in full."""
    from pypdf import PdfReader

    from hydromount.datasets.manifest import read_manifest
    from hydromount.reports.batch import CaseOutcome
    from hydromount.reports.pdf import write_pdf

    long = [f"Specimen {i} of the production batch from line B, after 100 h of cycling at 15 Hz"
            for i in (1, 2)]  # fmt: skip
    cases = "".join(
        f'[[cases]]\nname = "{n}"\nmeasured = "m{i}.csv"\nparams = "kim-singh-1993-N"\n'
        for i, n in enumerate(long)
    )
    (tmp_path / "m.toml").write_text(f'title = "Long names"\n{cases}', encoding="utf-8")
    manifest = read_manifest(tmp_path / "m.toml")
    why = "F_T_fit_percent = 83.32 < 90 on the rig's third repeat, after the fluid was changed"
    flag = "predicted cavitation: p1 falls to 0.424 kPa, at or below the vapour pressure 7.4 kPa"
    outcomes = [
        CaseOutcome(long[0], "fail", "m0.csv", "kim-singh-1993-N", "timehistory",
                    {"F_T_fit_percent": 83.32}, [why], warnings=[flag]),
        CaseOutcome(long[1], "pass", "m1.csv", "kim-singh-1993-N", "timehistory",
                    {"F_T_fit_percent": 97.0}),
    ]  # fmt: skip
    write_pdf(tmp_path / "r.pdf", manifest, outcomes)
    text = " ".join(PdfReader(tmp_path / "r.pdf").pages[0].extract_text().split())
    for name in long:
        assert name in text, name
    assert "…" not in text
    assert "FAIL — 1 of 2 cases did not pass (1 failed)" in text
    assert "Failures and flags in full" in text
    assert why in text
    assert f"flag: {flag}" in text
