"""Units that smuggle a dimension, and cells that are not numbers (issue 31).

pint treats the radian as 1, so ``q [rad*l/min]`` passed for a flow, ``phi [%]`` for an angle,
and a rubber table in ω (``frequency [rad/s]``) was read as if in Hz: its damping silently off
by 2π.  Python's ``float`` reads ``1_0`` as 10 and Arabic-Indic digits as numbers, and a row
starting with Excel's ``#N/A`` was skipped as a comment.  Each is now refused, converted
correctly, or left out and reported.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hostile import refused, run, tally
from numpy.testing import assert_allclose

from hydromount.datasets.compliance import read_compliance
from hydromount.datasets.rubber import read_rubber
from hydromount.datasets.track import read_track
from hydromount.datasets.units import UnitProblem, to_si

ROOT = Path(__file__).parents[2]
SAMPLES = ROOT / "hydromount/datasets/data/samples"
UPPER, RUBBER, TRACK = (SAMPLES / n for n in ("compliance-upper.csv", "rubber.csv", "track-N1.csv"))


def _header_and_rows(src: Path, header_start: str) -> tuple[list[str], int]:
    lines = src.read_text().splitlines()
    return lines, next(i for i, t in enumerate(lines) if t.startswith(header_start))


def _rewrite(src, dst, header_start, header, col=None, fn=None):
    """The sample with its header replaced and (optionally) column ``col`` mapped by ``fn``."""
    lines, h = _header_and_rows(src, header_start)
    lines[h] = header
    for i in range(h + 1, len(lines)):
        if col is not None and lines[i].strip():
            cells = lines[i].split(",")
            cells[col] = repr(fn(float(cells[col])))
            lines[i] = ",".join(cells)
    dst.write_text("\n".join(lines) + "\n")
    return dst


# --------------------------------------------------------------------------- units
def test_an_angle_inside_a_flow_unit_is_refused(tmp_path, capsys):
    f = _rewrite(TRACK, tmp_path / "t.csv", "q [", "q [rad*l/min],dp [kPa],flowmeter")
    line = refused("units", ["fit", "track", f], capsys, f"{f}: column 'q [rad*l/min]'")
    assert "it holds an angle" in line


@pytest.mark.parametrize("unit", ["%", "", "1"])
def test_a_plain_number_is_not_an_angle(tmp_path, capsys, unit):
    f = _rewrite(RUBBER, tmp_path / "r.csv", "frequency", f"frequency [Hz],K [N/mm],phi [{unit}]")
    line = refused("units", ["fit", "rubber", f], capsys, f"{f}: column 'phi [{unit}]'")
    assert "is not an angle" in line


@pytest.mark.parametrize(("unit", "per_hz"), [("rad/s", 2 * math.pi), ("rpm", 60.0)])
def test_a_rubber_table_in_omega_or_rpm_is_the_same_table(tmp_path, unit, per_hz):
    """Known truth: the sample's frequencies written as ω = 2π f (or 60 f rpm) are the same
    test; the readings must be the same to the 12 digits ``repr`` keeps (rtol 1e-12)."""
    f = _rewrite(RUBBER, tmp_path / "r.csv", "frequency",
                 f"frequency [{unit}],K [N/mm],phi [deg]", 0, lambda v: v * per_hz)  # fmt: skip
    a, b = read_rubber(f), read_rubber(RUBBER)
    assert_allclose(a.frequency_hz, b.frequency_hz, rtol=1e-12)
    assert_allclose(a.damping_N_s_m, b.damping_N_s_m, rtol=1e-12)  # b_r = K sin φ / ω
    assert_allclose(a.stiffness_N_m, b.stiffness_N_m, rtol=1e-12)


@pytest.mark.parametrize(
    ("unit", "quantity", "si"),
    [
        ("cmH2O", "pressure", 98.0665),  # 1 cm of water at g_0 = 1000 kg/m^3 × 9.80665 × 0.01
        ("inH2O", "pressure", 249.08891),  # pint's inch of water at 39 °F (rtol 1e-7)
        ("mmH2O", "pressure", 9.80665),
        ("mil", "length", 25.4e-6),  # a thousandth of an inch, not pint's angular mil
        ("rpm", "frequency", 1 / 60),  # one turn a minute
        ("rad/s", "frequency", 1 / (2 * math.pi)),
        ("deg/s", "frequency", 1 / 360),
        ("turn", "angle", 2 * math.pi),
    ],
)
def test_units_pint_knows_for_the_quantity_are_read(unit, quantity, si):
    assert_allclose(to_si(1.0, unit, quantity), si, rtol=1e-7)


@pytest.mark.parametrize(
    ("unit", "quantity"),
    [("rad*l/min", "flow"), ("N*rad/m", "stiffness"), ("%", "angle"), ("", "angle"),
     ("1", "angle"), ("rad", "dimensionless"), ("deg*s", "time")],
)  # fmt: skip
def test_units_that_smuggle_or_lack_an_angle_are_refused(unit, quantity):
    with pytest.raises(UnitProblem):
        to_si(1.0, unit, quantity)


def test_a_compliance_file_in_cm_of_water_and_mils(tmp_path):
    """p_gauge in cmH2O and level_drop in mil: the same readings once converted."""
    f = _rewrite(UPPER, tmp_path / "c.csv", "p_gauge", "p_gauge [cmH2O],level_drop [mm],run",
                 0, lambda kpa: kpa * 1e3 / 98.0665)  # fmt: skip
    assert_allclose(read_compliance(f).gauge_pa, read_compliance(UPPER).gauge_pa, rtol=1e-12)
    g = _rewrite(UPPER, tmp_path / "m.csv", "p_gauge", "p_gauge [kPa],level_drop [mil],run",
                 1, lambda mm: mm / 25.4e-3)  # fmt: skip
    assert_allclose(read_compliance(g).volume_m3, read_compliance(UPPER).volume_m3, rtol=1e-12,
                    atol=1e-18)  # fmt: skip


# --------------------------------------------------------------------------- cells
def _one_cell(tmp_path, cell: str, col: int = 0, suffix: str = ".csv"):
    lines, h = _header_and_rows(UPPER, "p_gauge")
    row = h + 3
    cells = lines[row].split(",")
    cells[col] = cell
    lines[row] = ",".join(cells)
    f = tmp_path / f"cell{suffix}"
    f.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return f, row + 1


@pytest.mark.parametrize("cell", ["#N/A", "#DIV/0!", "#VALUE!", "1_0", "١٢", "１２", "1_000.5"])
@pytest.mark.parametrize("col", [0, 1])
def test_a_cell_that_is_no_number_is_left_out_and_reported(tmp_path, capsys, cell, col):
    f, line = _one_cell(tmp_path, cell, col)
    code, out, err = run(["fit", "compliance", f, "--json"], capsys)
    d = json.loads(out)
    reasons = {r["row"]: r["reason"] for r in d["rows_left_out"]}
    accepted = line not in reasons
    tally("cells", code, err, accepted_bad=accepted)
    assert code == 0, err
    column = ("p_gauge [kPa]", "level_drop [mm]")[col]
    assert reasons[line] == f"column '{column}': '{cell}' is not a number"
    assert d["rows_used"] == 97  # the sample's 98 readings, less this one


def test_excel_errors_in_a_workbook_are_left_out_too(tmp_path):
    import openpyxl

    lines, h = _header_and_rows(UPPER, "p_gauge")
    wb = openpyxl.Workbook()
    ws = wb.active
    for i, text in enumerate(lines):
        cells = [text] if text.startswith("#") else text.split(",")
        if i > h:
            cells = [float(c) if c[0].isdigit() or c[0] == "-" else c for c in cells]
        if i == h + 3:
            cells[0] = "#N/A"  # what Excel's cached value of an error cell reads as
        ws.append(cells)
    wb.save(tmp_path / "c.xlsx")
    d = read_compliance(tmp_path / "c.xlsx")
    assert [r.row for r in d.rows_left_out] == [h + 4]
    assert d.rows_left_out[0].reason == "column 'p_gauge [kPa]': '#N/A' is not a number"


@pytest.mark.parametrize("value", ["1_0 mm", "١٠ mm"])
def test_a_metadata_figure_that_is_no_number(tmp_path, capsys, value):
    text = UPPER.read_text().replace("# tube_diameter: 1 cm", f"# tube_diameter: {value}")
    f = tmp_path / "c.csv"
    f.write_text(text, encoding="utf-8")
    refused("cells", ["fit", "compliance", f], capsys, f"{f}:3: metadata 'tube_diameter'")


@pytest.mark.parametrize("text", ["1_0", "١٠"])
def test_a_command_line_figure_that_is_no_number(capsys, text):
    refused("cells", ["simulate", "kim-singh-1993-N", "--frequency", text, "--amplitude", "1"],
            capsys, "--frequency: expected a number")  # fmt: skip


def test_a_comment_line_is_still_a_comment(tmp_path):
    """Known truth: a '# note' line among the data changes nothing (98 readings)."""
    lines, h = _header_and_rows(UPPER, "p_gauge")
    lines.insert(h + 3, "# operator swapped the sight glass here")
    f = tmp_path / "c.csv"
    f.write_text("\n".join(lines) + "\n")
    d = read_compliance(f)
    assert d.rows_left_out == []
    assert np.array_equal(d.gauge_pa, read_compliance(UPPER).gauge_pa)
    assert read_track(TRACK).q_m3_s.size > 0  # (the track sample reads as before)
