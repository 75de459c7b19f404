"""The case tables' pieces: units from score names, thresholds as text, key rows, flags, paths."""

from dataclasses import dataclass, field
from pathlib import Path

from hydromount.datasets.manifest import parse_thresholds
from hydromount.reports.scoretable import (
    PathNames,
    flags,
    key_rows,
    score_label,
    score_unit,
    threshold_text,
)

T = parse_thresholds(
    {"max_abs_K_error_percent": 5.0, "min_F_T_fit_percent": 90.0, "max_loop_shape_distance": 0.1},
    "m.toml",
    "thresholds",
)


def test_units_from_names():
    assert score_unit("measured_K_N_per_mm") == "N/mm"
    assert score_unit("measured_F_T_harmonics_percent_4") == "%"
    assert score_unit("measured_F_T_mean_N") == "N"
    assert score_unit("p1_min_error_kPa") == "kPa"
    assert score_unit("measured_settled_from_s") == "s"
    assert score_unit("loop_shape_distance") == "1"
    assert score_label("K_error_percent") == "K error [%]"
    assert score_label("loop_shape_distance") == "loop shape distance [–]"


def test_threshold_text():
    assert threshold_text(T["max_abs_K_error_percent"]) == "|·| ≤ 5"
    assert threshold_text(T["min_F_T_fit_percent"]) == "≥ 90"
    assert threshold_text(T["max_loop_shape_distance"]) == "≤ 0.1"


def test_key_rows_put_each_threshold_beside_its_score():
    scores = {
        "K_error_percent": -6.0,
        "measured_K_N_per_mm": 100.0,
        "predicted_K_N_per_mm": 94.0,
        "phi_error_deg": 1.0,
        "F_T_fit_percent": 95.0,
        "loop_shape_distance": 0.05,
    }
    rows = {r.score: r for r in key_rows(scores, list(T.values()), errored=False)}
    k = rows["K error [%]"]
    assert (k.quantity, k.measured, k.predicted, k.value) == ("K [N/mm]", 100.0, 94.0, -6.0)
    assert (k.threshold, k.verdict) == ("|·| ≤ 5", "fail")  # |-6| > 5
    assert (rows["F_T fit [%]"].threshold, rows["F_T fit [%]"].verdict) == ("≥ 90", "pass")
    assert rows["φ_K error [deg]"].verdict == ""  # no threshold, no verdict
    # a thresholded score outside the key quantities still gets its row
    assert rows["loop shape distance [–]"].verdict == "pass"
    errored = key_rows(scores, list(T.values()), errored=True)
    assert all(r.verdict == "" for r in errored)


@dataclass
class _O:
    scores: dict
    flags: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def test_flags_from_scores_and_from_other_parts():
    o = _O({"loss_angle_flag": True, "measured_loss_angle_flag": True, "x_flag": False})
    assert flags(o) == ["loss angle check"]  # the side-wise copies are not repeated
    assert flags(_O({}, ["other"], ["predicted cavitation"])) == ["predicted cavitation", "other"]


def test_paths_relative_to_the_manifest(tmp_path):
    names = PathNames(tmp_path / "sub" / "manifest.toml")
    base = (tmp_path / "sub").resolve()
    assert names.name(base / "rig" / "a.csv") == str(Path("rig") / "a.csv")
    assert names.name(base.parent / "b.csv") == str(Path("..") / "b.csv")
    assert names.name("kim-singh-1993-N") == "kim-singh-1993-N"
    assert names.text(f"cannot read {base}/rig/a.csv") == "cannot read rig/a.csv"
