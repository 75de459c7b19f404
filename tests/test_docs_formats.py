"""The examples in docs/formats.md are read by the readers they document (so the doc cannot rot)."""

import re
import sys
from pathlib import Path

import pytest

from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.timehistory import read_timehistory
from hydromount.datasets.track import read_track
from hydromount.params import Chamber, MountParams, TrackPath

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

DOC = Path(__file__).resolve().parents[1] / "docs" / "formats.md"


def _blocks(lang: str = "") -> list[str]:
    """The fenced code blocks of the doc with this language tag ("" for plain blocks)."""
    text = DOC.read_text(encoding="utf-8")
    pairs = re.findall(r"^```(\w*)\n(.*?)^```[ \t]*$", text, flags=re.M | re.S)
    return [body for tag, body in pairs if tag == lang]


def _csv(kind: str) -> str:
    return next(b for b in _blocks() if b.startswith(f"# hydromount: {kind}\n"))


def test_track_example(tmp_path):
    (tmp_path / "t.csv").write_text(_csv("track"))
    d = read_track(tmp_path / "t.csv")
    assert d.name == "N1"
    assert len(d.q_m3_s) == 5
    assert [r.row for r in d.rows_left_out] == [20]


@pytest.mark.parametrize(
    ("kind", "reader"), [("rubber", read_rubber), ("timehistory", read_timehistory)]
)
def test_rubber_and_timehistory_examples(tmp_path, kind, reader):
    (tmp_path / "x.csv").write_text(_csv(kind))
    assert reader(tmp_path / "x.csv").rows_left_out == []


def test_parameter_file_and_fragment_examples():
    tomls = [tomllib.loads(b) for b in _blocks("toml")]
    full = MountParams.from_dict(next(t for t in tomls if {"fluid", "upper_chamber"} <= set(t)))
    assert [p.name for p in full.track] == ["N1", "N2"]
    track = next(t for t in tomls if "track" in t and "upper_chamber" not in t)
    assert TrackPath.from_dict(track["track"]["paths"][0]).law == "quadratic"
    chamber = next(t for t in tomls if "upper_chamber" in t and "fluid" not in t)
    assert Chamber.from_dict(chamber["upper_chamber"]).exponents == (1.0, 7.0 / 6.0)


def test_manifest_example(tmp_path):
    from hydromount.datasets.manifest import read_manifest

    block = next(b for b in _blocks("toml") if b.startswith("title ="))
    (tmp_path / "m.toml").write_text(block)
    m = read_manifest(tmp_path / "m.toml")
    assert [c.name for c in m.cases] == ["N, 15 Hz, 0.5 mm", "N spectrum, 1 mm"]
    assert m.cases[1].thresholds["max_abs_K_error_percent"].limit == 10.0
    assert m.cases[1].own_thresholds == frozenset({"max_abs_K_error_percent"})


def test_drive_example(tmp_path):
    block = next(b for b in _blocks() if b.startswith("# hydromount: timehistory\n# excitation"))
    (tmp_path / "d.csv").write_text(block)
    d = read_timehistory(tmp_path / "d.csv")
    assert d.excitation == "drive"
    assert d.F_T is None
    assert d.metadata["band"] == "2..40 Hz"
