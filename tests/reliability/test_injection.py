"""Names and titles are text (issue 31): a line break cannot forge a metadata line in the CSVs
a name labels, a control character cannot make the JUnit XML ill-formed, and mathtext in a
name cannot end a figure."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hostile import TALLY, refused, run, tally

from hydromount.datasets.sweepfile import read_sweep
from hydromount.datasets.text import escape_control, metadata_value
from hydromount.datasets.timehistory import read_timehistory

ROOT = Path(__file__).parents[2]
N_TOML = ROOT / "hydromount/datasets/data/kim-singh-1993-N.toml"
MEAS = ROOT / "hydromount/datasets/data/samples/measured"
FORGED = "evil\n# frequency: 99 Hz\r\n# amplitude: 9 mm\x07\u2028"


def _named(tmp_path, name: str) -> Path:
    import tomli_w

    from hydromount.datasets.paramfile import read_toml

    d = read_toml(N_TOML)
    d["name"] = name
    f = tmp_path / "named.toml"
    f.write_bytes(tomli_w.dumps(d).encode())
    return f


def _injected(path: Path) -> int:
    """Metadata lines that a name wrote: '# frequency:' or '# amplitude:' beyond the first."""
    lines = path.read_text(encoding="utf-8").splitlines()
    n = sum(t.startswith(("# frequency:", "# amplitude:")) for t in lines)
    return n - 2 if "timehistory" in lines[0] else n


def test_escape_control_is_visible_and_one_line():
    assert escape_control(FORGED) == (
        "evil\\n# frequency: 99 Hz\\r\\n# amplitude: 9 mm\\x07\\u2028"
    )
    assert "\n" not in metadata_value(FORGED)
    assert metadata_value("x" * 2000) == "x" * 897 + "..."


@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_a_set_name_cannot_forge_a_metadata_line(tmp_path, capsys, command):
    out = tmp_path / f"{command}.csv"
    grid = ["--frequency", "10" if command == "simulate" else "5:10:2", "--amplitude", "0.5"]
    code, _o, err = run([command, _named(tmp_path, FORGED), *grid, "-o", out], capsys)
    TALLY["injection: injected lines"] += _injected(out)
    tally("injection", code, err)
    assert code == 0, err
    assert _injected(out) == 0
    if command == "simulate":
        th = read_timehistory(out)  # the project's reader reads its own output
        assert th.frequency_hz == 10.0
        assert th.amplitude_m == pytest.approx(0.5e-3, rel=1e-12)  # written with 10 digits
        meta = th.metadata
    else:
        meta = read_sweep(out).metadata
        assert "sweep of evil\\n# frequency: 99 Hz" in err  # the stderr note is one line too
    assert meta["params"] == escape_control(FORGED).strip()


def test_build_name_with_a_line_break_is_refused(tmp_path, capsys):
    refused("injection", ["build", "--upper", "u.toml", "--lower", "l.toml", "--track", "t.toml",
                          "--name", "mount\n# frequency: 99 Hz", "-o", tmp_path / "m.toml"],
            capsys, "--name holds a control character (\\n at position 6)")  # fmt: skip


@pytest.mark.parametrize(
    ("title", "name", "key"),
    [("T\\u000b", "a", "title"), ("T", "a\\u001b[31m", "cases.0.name")],
)
def test_a_manifest_name_or_title_with_a_control_character(tmp_path, capsys, title, name, key):
    f = tmp_path / "m.toml"  # (TOML's \\uXXXX escapes make the control characters)
    f.write_text(f'title = "{title}"\n[[cases]]\nname = "{name}"\nmeasured = "a.csv"\n'
                 'params = "kim-singh-1993-N"\n')  # fmt: skip
    refused("injection", ["report", f, "-o", tmp_path / "out"], capsys,
            f"key '{key}': the ")  # fmt: skip


def test_a_study_title_with_a_line_break(tmp_path, capsys):
    import sys

    sys.path.insert(0, str(ROOT / "tests" / "study"))
    from study_files import STUDY, write_study

    path = write_study(tmp_path, 'title = "a\\n# base: x"\n' + STUDY.split("\n", 2)[2])
    refused("injection", ["study", path, "-o", tmp_path / "out"], capsys,
            "key 'title': the title holds a control character")  # fmt: skip


def test_junit_xml_stays_well_formed(tmp_path, capsys):
    """A case's message carries what a bad file held (control characters, a lone surrogate):
    the XML must still parse, and say the rest."""
    from hydromount.reports import batch
    from hydromount.reports.junit import write_junit

    (tmp_path / "a.csv").write_bytes((MEAS / "N_10Hz_0.5mm.csv").read_bytes())
    f = tmp_path / "m.toml"
    f.write_text('title = "T"\n[[cases]]\nname = "a"\nmeasured = "a.csv"\n'
                 'params = "kim-singh-1993-N"\n')  # fmt: skip
    result = batch.run_report(f, tmp_path / "out")
    o = result.outcomes[0]
    o.state, o.message = batch.ERROR, "cell '\x01\x0b\ud800' in x.csv:3: \x1b[31m red"
    out = write_junit(tmp_path / "j.xml", result)
    tree = ET.parse(out)  # raises on ill-formed XML
    error = tree.getroot().find(".//testcase/error")
    assert error is not None
    assert "in x.csv:3:" in error.get("message")
    tally("injection", 0, "")


def test_mathtext_in_names_and_titles_is_text(tmp_path, capsys):
    for name in ("N_10Hz_0.5mm.csv", "N_spectrum_1mm.csv"):
        (tmp_path / name).write_bytes((MEAS / name).read_bytes())
    f = tmp_path / "m.toml"
    f.write_text("title = 'T $\\notacommand$'\n"
                 "[[cases]]\nname = 'a $\\notacommand$'\nmeasured = 'N_10Hz_0.5mm.csv'\n"
                 "params = 'kim-singh-1993-N'\n"
                 "[[cases]]\nname = 'b $x^$'\nmeasured = 'N_spectrum_1mm.csv'\n"
                 "params = 'kim-singh-1993-N'\n")  # fmt: skip
    code, _out, err = run(["report", f, "-o", tmp_path / "out", "--junit", tmp_path / "j.xml"],
                          capsys)  # fmt: skip
    tally("injection", code, err)
    assert code == 0, err
    for name in ("index.html", "scores.csv", "report.pdf"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    assert "a $\\notacommand$" in (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    png = tmp_path / "sim.png"
    code, _out, err = run(["simulate", _named(tmp_path, "$\\notacommand$"), "--frequency", "10",
                           "--amplitude", "0.5", "--plot", png], capsys)  # fmt: skip
    tally("injection", code, err)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
