"""Warnings that inform: one line per command, how bad it is, and where to read on."""

from pathlib import Path

import pandas as pd

from hydromount.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_sweep_says_cavitation_once_with_its_depth(tmp_path, capsys):
    out = tmp_path / "s.csv"
    args = ["sweep", "kim-singh-1993-N", "--frequency", "10:15:2", "--amplitude", "0.5:1:2"]
    assert main([*args, "-o", str(out)]) == 0
    err = capsys.readouterr().err
    warnings = [ln for ln in err.splitlines() if ln.startswith("warning:")]
    assert len(warnings) == 1, err  # the map's points are in the CSV, not on the terminal
    table = pd.read_csv(out, comment="#")
    flagged = int(table["cavitation [-]"].sum())
    assert f"cavitation at {flagged} of {len(table)} points" in warnings[0]
    # the depth it names is the map's lowest p1, as the CSV holds it (3 significant digits)
    assert f"p1 reaches {table['p1_min [kPa]'].min():.3g} kPa" in warnings[0]
    assert warnings[0].endswith("see docs/gas-release.md")
    assert (ROOT / "docs" / "gas-release.md").is_file()
