"""Small study files shared by the study tests (maps of a few points: each variant ~0.05 s)."""

from __future__ import annotations

from pathlib import Path

#: 3 lengths × 2 LHS areas = 6 variants of a 6 × 2 map (12 points each).
STUDY = """
title = "track length and area"
base = "kim-singh-1993-N"
[grid]
frequency = "4:24:6"
amplitude = [0.5, 1.0]
[[vary]]
name = "track.paths.0.length_cm"
values = [12.0, 16.1, 20.0]
[sample]
method = "latin-hypercube"
n = 2
seed = 7
[[sample.range]]
name = "track.paths.0.area_cm2"
low = 0.2
high = 0.35
"""


def write_study(folder: Path, text: str = STUDY) -> Path:
    path = folder / "STUDY.toml"
    path.write_text(text, encoding="utf-8")
    return path
