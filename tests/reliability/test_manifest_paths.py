"""A manifest reads what its folder holds (issue 31): a case path that leaves the folder — by
``..``, as an absolute path, or through a symbolic link — is refused naming the key, unless
``--allow-outside``; then it is read as before."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile import refused, run, tally

from hydromount.datasets.manifest import read_manifest

MEAS = Path(__file__).parents[2] / "hydromount/datasets/data/samples/measured/N_10Hz_0.5mm.csv"


@pytest.fixture
def layout(tmp_path):
    """tmp/secret/m.csv (outside), tmp/lab/ (the manifest's folder) with a link out and in."""
    secret, lab = tmp_path / "secret", tmp_path / "lab"
    secret.mkdir()
    lab.mkdir()
    (secret / "m.csv").write_bytes(MEAS.read_bytes())
    (lab / "m.csv").write_bytes(MEAS.read_bytes())
    (lab / "out.csv").symlink_to(secret / "m.csv")
    (lab / "in.csv").symlink_to(lab / "m.csv")
    return lab


def _manifest(lab: Path, measured: str, params: str = "kim-singh-1993-N") -> Path:
    f = lab / "m.toml"
    f.write_text(f'title = "T"\n[[cases]]\nname = "a"\nmeasured = "{measured}"\n'
                 f'params = "{params}"\n')  # fmt: skip
    return f


@pytest.mark.parametrize(
    ("measured", "how"),
    [("../secret/m.csv", "through '..'"), ("/etc/passwd", "an absolute path"),
     ("out.csv", "through a symbolic link")],
)  # fmt: skip
def test_a_case_path_out_of_the_folder_is_refused(layout, capsys, measured, how):
    f = _manifest(layout, measured)
    culprit = f"{f}: key 'cases.0.measured': '{measured}' leaves the manifest's folder"
    line = refused("paths", ["report", f, "-o", layout / "report"], capsys, culprit)
    assert f"({how}, to " in line
    assert "--allow-outside" in line
    assert not (layout / "report").exists()  # nothing plotted, hashed or written


def test_a_params_path_out_of_the_folder_is_refused(layout, capsys):
    f = _manifest(layout, "m.csv", params="../secret/mount.toml")
    refused("paths", ["report", f, "-o", layout / "report"], capsys, "key 'cases.0.params'")


def test_inside_paths_and_links_are_read(layout):
    for measured in ("m.csv", "in.csv", "./sub/../m.csv"):
        m = read_manifest(_manifest(layout, measured))
        assert m.cases[0].measured == (layout / "m.csv").resolve()


def test_allow_outside_reads_it(layout, capsys):
    f = _manifest(layout, "../secret/m.csv")
    assert (
        read_manifest(f, allow_outside=True).cases[0].measured
        == (layout.parent / "secret" / "m.csv").resolve()
    )
    code, _out, err = run(["report", f, "-o", layout / "report", "--allow-outside"], capsys)
    tally("paths", code, err)
    assert code == 0, err  # the same model as the sample: the case passes (no thresholds)
    assert (layout / "report" / "index.html").exists()
