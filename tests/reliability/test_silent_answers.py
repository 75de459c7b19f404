"""Silent wrong answers (issue 31): a check that checks nothing, a score read off a few common
points, a map that overwrites another.  Each is refused or said, never a quiet exit 0."""

from pathlib import Path

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.compare import compare
from hydromount.datasets.manifest import _NUMBERED, SCORES, parse_thresholds, read_manifest
from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import InputError
from hydromount.reports.batch import flatten_scores

ROOT = Path(__file__).parents[2]
MEAS = ROOT / "hydromount/datasets/data/samples/measured"
N_TOML = ROOT / "hydromount/datasets/data/kim-singh-1993-N.toml"


def _manifest(tmp_path, thresholds: str) -> Path:
    f = tmp_path / "m.toml"
    f.write_text(
        f'title = "T"\n[thresholds]\n{thresholds}\n'
        '[[cases]]\nmeasured = "a.csv"\nparams = "kim-singh-1993-N"\n'
    )
    return f


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("max_abs_K_eror_percent = 5.0",
         r"key 'thresholds\.max_abs_K_eror_percent': 'K_eror_percent' is not a score of compare "
         r"--json \(did you mean 'max_abs_K_error_percent'\?\)"),
        ("max_abs_K_error_percent = nan", r"expected a finite number, got nan$"),
        ("max_abs_K_error_percent = inf", r"expected a finite number, got inf$"),
        ("max_abs_K_error_percent = -1", r"\|K_error_percent\| is never negative"),
        ("max_F_T_nrmse = -0.1", r"F_T_nrmse is never negative"),
        ("min_F_T_fit_percent = 101", r"a fit is at most 100 %"),
    ],
)  # fmt: skip
def test_a_threshold_that_would_check_nothing_is_refused(tmp_path, line, message):
    with pytest.raises(InputError, match=message):
        read_manifest(_manifest(tmp_path, line))


def test_limits_of_the_right_sign_are_read():
    # a fit may be negative (worse than the mean), and a signed error may have a negative max
    t = parse_thresholds(
        {"min_F_T_fit_percent": -20.0, "max_K_error_percent": -1.0, "max_abs_phi_error_deg": 0},
        "m.toml", "thresholds",
    )  # fmt: skip
    assert [t[k].limit for k in t] == [-20.0, -1.0, 0.0]


@pytest.mark.parametrize(
    "name", ["N_10Hz_0.5mm.csv", "N_spectrum_1mm.csv", "N_sweep_5-50Hz_0.5mm.csv"]
)
def test_every_numeric_score_compare_gives_may_carry_a_threshold(name):
    """The known truth is compare's own output: each numeric flattened score is a valid name."""
    scores = flatten_scores(compare(MEAS / name, "kim-singh-1993-N").to_dict())
    numeric = [k for k, v in scores.items() if not isinstance(v, bool)]
    assert len(numeric) >= 10
    for k in numeric:
        assert k in SCORES or _NUMBERED.match(k), k
        parse_thresholds({f"max_abs_{k}": 1.0}, "m.toml", "thresholds")


def test_a_misspelt_threshold_no_longer_passes_the_report(tmp_path, capsys):
    f = _manifest(tmp_path, "max_abs_K_eror_percent = 0.001")
    (tmp_path / "a.csv").write_bytes((MEAS / "N_10Hz_0.5mm.csv").read_bytes())
    assert main(["report", str(f), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "key 'thresholds.max_abs_K_eror_percent'" in err
    assert not (tmp_path / "out").exists()


@pytest.fixture(scope="module")
def two_grids(tmp_path_factory):
    """A 13-point measured map and a prediction that covers only its first frequency."""
    d = tmp_path_factory.mktemp("grids")
    meas, pred = d / "meas.csv", d / "pred.csv"
    assert main(["sweep", "kim-singh-1993-N", "--frequency", "2:26:13", "--amplitude", "1",
                 "-o", str(meas)]) == 0  # fmt: skip
    assert main(["sweep", "kim-singh-1993-N", "--frequency", "1:2:2", "--amplitude", "1",
                 "-o", str(pred)]) == 0  # fmt: skip
    return meas, pred


def test_sweeps_on_different_grids_are_refused_naming_the_points(two_grids, capsys):
    meas, pred = two_grids
    capsys.readouterr()
    assert main(["compare", str(meas), str(pred)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"hydromount: error: {meas}: 12 of 13 measured points cannot be ")
    assert "the first: 4 Hz, 1 mm, outside the predicted frequency range" in err
    assert "--allow-partial" in err


def test_allow_partial_scores_the_common_points_and_counts_the_rest(two_grids, capsys):
    import json

    meas, pred = two_grids
    capsys.readouterr()
    assert main(["compare", str(meas), str(pred), "--allow-partial", "--json"]) == 0
    out = capsys.readouterr()
    d = json.loads(out.out)
    assert d["points_compared"] == 1
    assert len(d["points_left_out"]) == 12
    assert "note: 12 of 13 measured points not compared (--allow-partial" in out.err
    # the one common point is the same simulation on both sides: the error is 0 to the
    # sweep CSV's printed digits (K with 6 significant digits: 1e-5 relative)
    assert abs(d["K_error_percent"]) < 1e-3


def test_two_sets_of_one_name_write_two_maps(tmp_path, capsys):
    """The second set has twice the preload: its map differs, and both are written."""
    text = N_TOML.read_text()
    a, b = tmp_path / "A.toml", tmp_path / "B.toml"
    a.write_text(text)
    b.write_text(text.replace("preload_N = -1200.0", "preload_N = -600.0"))
    assert "preload_N = -600.0" in b.read_text()
    out = tmp_path / "s.csv"
    argv = ["sweep", str(a), str(b), "--frequency", "5:10:2", "--amplitude", "1", "-o", str(out)]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "several parameter sets are named 'kim-singh-1993-N'" in err
    first, second = tmp_path / "s-kim-singh-1993-N-1.csv", tmp_path / "s-kim-singh-1993-N-2.csv"
    assert sorted(p.name for p in tmp_path.glob("s-*.csv")) == [first.name, second.name]
    ka, kb = read_sweep(first).values["K"], read_sweep(second).values["K"]
    assert not np.allclose(ka, kb, rtol=1e-3)  # two different maps (the preload moves K)
