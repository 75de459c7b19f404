"""The demo: the whole line on the shipped data, its report checked like any other."""

import pytest
from report_checks import check_self_contained, read_scores

from hydromount.cli import main


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    return main(["demo", "-o", str(out), "--jobs", "2"]), out


def test_demo_writes_the_report(demo, capsys):
    code, out = demo
    assert code == 0
    for name in ("index.html", "scores.csv", "report.pdf", "mount.toml", "sweep.csv"):
        assert (out / name).is_file(), name
    rows = read_scores(out / "scores.csv")
    assert len(rows) == 7  # five rig time histories, one sweep drive record, one spectrum ship
    assert all(r["state"] in ("pass", "fail") for r in rows.values())  # none errors
    assert rows["N_sweep_5-50Hz_0.5mm"]["kind"] == "drive"
    assert check_self_contained(out / "index.html") == 1 + 7  # the overview, then each case


def test_demo_page_is_small_and_starts_with_the_overview(demo):
    """The issue's bound: the demo's page (8 figures inline) stays under 500 kB."""
    _code, out = demo
    text = (out / "index.html").read_text(encoding="utf-8")
    assert len(text.encode("utf-8")) <= 500_000
    assert text.index('alt="overview') < text.index('id="case-1"')
    assert str(out) not in text  # paths relative to the manifest's folder


def test_demo_fits_the_shipped_truth(demo):
    """The demo mount is fitted to bench files made with the paper's laws (Eqs. 15-16,
    Table 1): its fitted constants land near them (tolerances: the fit tests' 4 sigma)."""
    from hydromount.datasets import load_params

    _code, out = demo
    p = load_params(out / "mount.toml")
    assert p.upper_chamber.exponents == (1.0, 7.0 / 6.0)
    k = {t.name: t.k_kPa_per_lpm2 for t in p.track}
    assert abs(k["N1"] - 0.529) < 4 * 0.0066 * 0.529
    assert abs(k["N2"] - 0.958) < 4 * 0.0066 * 0.958


def test_demo_page_shows_the_verdict_badges_and_the_spectrums_own_band(demo):
    """What the issue asks the demo's page to show: the verdict banner, the flags as badges
    and the overview band of the case whose limit is its own (the spectrum's 10 % in K)."""
    _code, out = demo
    html = (out / "index.html").read_text(encoding="utf-8")
    assert '<div class="verdict ' in html
    assert '<span class="badge" title="predicted cavitation' in html
    assert "(|·| ≤ 10)" in html  # the spectrum's own limit, in its cell
    manifest = (out / "manifest.toml").read_text(encoding="utf-8")
    assert "max_abs_K_error_percent = 10.0" in manifest
