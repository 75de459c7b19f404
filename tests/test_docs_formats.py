"""The examples in docs/formats.md are read by the readers they document (so the doc cannot rot)."""

import re
import sys
from pathlib import Path

import pytest

from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.timehistory import read_timehistory
from hydromount.datasets.track import read_track
from hydromount.params import MountParams, TrackPath

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

DOC = Path(__file__).resolve().parents[1] / "docs" / "formats.md"


def _blocks(lang: str = "") -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)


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
    full = MountParams.from_dict(tomls[0])
    assert [p.name for p in full.track] == ["N1", "N2"]
    assert TrackPath.from_dict(tomls[1]["track"]["paths"][0]).law == "quadratic"
