"""Physical plausibility of parameter sets and bench files (hydromount/plausibility.py)."""

import re
from pathlib import Path

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.datasets import load_params
from hydromount.errors import InputError, RangeWarning
from hydromount.plausibility import RANGES
from hydromount.simulate import equilibrium

DOCS = Path(__file__).parents[2] / "docs" / "formats.md"


@pytest.fixture(scope="module")
def n():
    return load_params("kim-singh-1993-N")


@pytest.mark.parametrize(
    ("key", "value", "words"),
    [
        ("fluid.density_kg_m3", 1e308, "ρ = 1e+308 kg/m^3 is not plausible"),
        ("track.paths.1.discharge_coefficient", 2.0, "C_du = 2 is not plausible; expected (0, 1]"),
        ("rubber.stiffness_N_m", 1e308, "k_r = 1e+308 N/m"),
        ("track.paths.0.length_cm", 1e308, "l = 1e+308 cm"),
        ("operating.preload_N", -1e6, "F̄ = -1e+06 N"),
    ],
)
def test_implausible_values_name_the_key(n, key, value, words):
    with pytest.raises(InputError, match=re.escape(words)) as info:
        n.with_values({key: value})
    assert info.value.key == key


def test_the_paper_sets_are_plausible():
    for name in ("kim-singh-1993-N", "kim-singh-1993-A"):
        load_params(name)  # no error, no warning (pytest turns warnings into errors)


def test_static_state_just_outside_is_a_warning_naming_both_numbers(n):
    # preload -3000 N: V̄1 = 6.35 cc, inside 0..7.07; at -3500 N it is above 7.07 cc, but by
    # less than the range's width: the law is extrapolated, which the user must be told
    eq_in = equilibrium(n.with_values({"operating.preload_N": -3000.0}))
    assert eq_in.V1_m3 * 1e6 < 7.07
    with pytest.warns(RangeWarning) as rec:
        eq = equilibrium(n.with_values({"operating.preload_N": -3500.0}))
    text = str(rec[0].message)
    v1 = eq.V1_m3 * 1e6
    assert 7.07 < v1 < 14.14
    assert f"V̄1 = {v1:.4g} cc" in text
    assert "0..7.07 cc" in text
    assert "operating.preload_N = -3500" in text


def test_static_state_far_outside_is_an_error(n):
    # the case in spirit: V̄1 thousands of cc against a fitted 0..7 cc
    with pytest.raises(InputError, match=r"V̄1 = 14.29 cc .* 0\.\.7\.07 cc") as info:
        equilibrium(n.with_values({"operating.preload_N": -5000.0}))
    assert info.value.key == "operating.preload_N"


def test_negative_lower_coefficient_is_blamed_on_the_law_not_the_preload(n):
    bad = n.with_values({"lower_chamber.coefficients_kPa.0": -5.26e-3})
    with pytest.raises(InputError) as info:
        equilibrium(bad)
    text = str(info.value)
    assert "lower_chamber.coefficients_kPa.0 = -0.00526" in text
    assert "does not compress" not in text
    assert info.value.key == "lower_chamber.coefficients_kPa"


def test_upper_law_never_positive_is_a_clear_error(n):
    with pytest.raises(InputError, match="a chamber's pressure rises as it fills") as info:
        n.with_values({"upper_chamber.coefficients_kPa.1": -29.2})
    assert info.value.key == "upper_chamber.coefficients_kPa"


def test_negative_equilibrium_override_is_an_error(n, tmp_path, capsys):
    text = Path(__file__).parents[2].joinpath(
        "hydromount/datasets/data/kim-singh-1993-N.toml"
    ).read_text()  # fmt: skip
    f = tmp_path / "m.toml"
    f.write_text(text + "\n[equilibrium]\nV1_cc = -0.5\n")
    assert main(["equilibrium", str(f)]) == 2
    assert "key 'equilibrium.V1_cc': -0.5 is out of range: expected ≥ 0" in capsys.readouterr().err


def test_frequency_with_a_dash_mentions_lo_hi_n(capsys):
    assert main(["sweep", "kim-singh-1993-N", "--frequency", "1-50", "--amplitude", "1"]) == 2
    err = capsys.readouterr().err
    assert "LO:HI:N" in err
    assert "'1-50'" in err


def test_exponent_1000_is_refused(capsys):
    src = Path(__file__).parents[2] / "hydromount/datasets/data/samples/compliance-upper.csv"
    assert main(["fit", "compliance", str(src), "--exponents", "1000"]) == 2
    assert "exponent 1000.0: expected at most 20" in capsys.readouterr().err


def test_every_range_is_documented():
    """docs/formats.md lists every range of RANGES with the same numbers."""
    doc = DOCS.read_text(encoding="utf-8")
    section = doc.split("## Plausible values", 1)[1].split("\n## ", 1)[0]
    for name, r in RANGES.items():
        row = next((ln for ln in section.splitlines() if f"`{name}`" in ln), None)
        assert row is not None, name
        assert r.text().replace(" ", "") in row.replace(" ", ""), (name, row)


def test_docs_point_to_no_missing_design_md():
    root = Path(__file__).parents[2]
    for md in [root / "README.md", *root.joinpath("docs").glob("*.md")]:
        for target in re.findall(r"\]\(([^)#]+)", md.read_text(encoding="utf-8")):
            if target.startswith(("http://", "https://", "mailto:")):
                continue
            assert (md.parent / target).exists(), f"{md.name} links to missing {target}"
        assert "../shared/DESIGN.md" not in md.read_text(encoding="utf-8"), md.name


def test_sample_bench_files_are_plausible():
    from hydromount.datasets.compliance import read_compliance
    from hydromount.datasets.rubber import read_rubber
    from hydromount.datasets.track import read_track
    from hydromount.plausibility import check_compliance, check_rubber, check_track

    s = Path(__file__).parents[2] / "hydromount/datasets/data/samples"
    check_compliance(read_compliance(s / "compliance-upper.csv"))
    check_compliance(read_compliance(s / "compliance-lower.csv"))
    for p in s.glob("track-*.csv"):
        check_track(read_track(p))
    check_rubber(read_rubber(s / "rubber.csv"))
    assert np.isfinite(RANGES["density"].lo)
