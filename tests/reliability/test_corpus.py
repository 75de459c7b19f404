"""The corpus of bad files (tests/data/bad/, see its README): each one exits 2 with one error
line naming the file, never a traceback, never an accepted result."""

import json
from pathlib import Path

import pytest

from hydromount.cli import main

BAD = Path(__file__).parent.parent / "data" / "bad"
FILES = sorted(p for p in BAD.iterdir() if p.suffix in (".csv", ".toml"))


def command_for(path: Path) -> list[str]:
    """The command that reads a corpus file (the README's table of prefixes)."""
    name, f = path.name, str(path)
    if name.startswith("c-"):
        return ["fit", "compliance", f]
    if name.startswith("t-"):
        return ["fit", "track", f, *(["--law", "power"] if "power" in name else [])]
    if name.startswith("r-"):
        return ["fit", "rubber", f]
    if name.startswith(("h-", "s-")):
        return ["compare", f, "kim-singh-1993-N"]
    if name.startswith("p-"):
        return ["equilibrium", f]
    raise AssertionError(f"{name}: no command for this prefix (tests/data/bad/README.md)")


def run(argv, capsys) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_readme_lists_every_file():
    readme = (BAD / "README.md").read_text(encoding="utf-8")
    assert len(FILES) >= 45
    for p in FILES:
        assert f"`{p.name}`" in readme, p.name


REFUSED = [p for p in FILES if "-left-out-" not in p.name]
LEFT_OUT = [p for p in FILES if "-left-out-" in p.name]


@pytest.mark.parametrize("path", REFUSED, ids=[p.name for p in REFUSED])
def test_bad_file_exits_2_naming_it(path, capsys):
    code, out, err = run(command_for(path), capsys)
    assert code == 2, (out, err)
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if line.startswith("hydromount: error:")]
    assert len(errors) == 1, err
    assert str(path) in errors[0]
    assert out == ""  # no result printed for a file that was refused


@pytest.mark.parametrize("path", LEFT_OUT, ids=[p.name for p in LEFT_OUT])
def test_corrupt_cell_leaves_its_row_out_and_says_so(path, capsys):
    """One overflowing cell: the row is left out, named by line and column, the rest fitted."""
    lines = path.read_text().splitlines()
    line = next(i + 1 for i, text in enumerate(lines) if "1e308" in text)
    code, out, err = run([*command_for(path), "--json"], capsys)
    assert code == 0, err
    assert "Traceback" not in err
    left = json.loads(out)
    left = left[0] if isinstance(left, list) else left
    reasons = {r["row"]: r["reason"] for r in left["rows_left_out"]}
    assert line in reasons, reasons
    assert "1e308" in reasons[line] or "1e+308" in reasons[line]  # the value, and its column
    assert "column '" in reasons[line] or "q = " in reasons[line]  # (or quantity) are named


def test_a_1_mb_cell(tmp_path, capsys):
    src = Path(__file__).parents[2] / "hydromount/datasets/data/samples/compliance-upper.csv"
    lines = src.read_text().splitlines()
    row = next(i for i, line in enumerate(lines) if line.startswith("p_gauge")) + 2
    lines[row] = "5," + "9" * 1_000_000 + ",loading"
    f = tmp_path / "big.csv"
    f.write_text("\n".join(lines) + "\n")
    code, _out, err = run(["fit", "compliance", str(f)], capsys)
    assert code == 2
    assert f"{f}:{row + 1}: column 'level_drop [mm]'" in err  # file, line and column
