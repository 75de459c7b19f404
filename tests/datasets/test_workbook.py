"""Results as workbooks: a sweep, the export table and the score tables as .xlsx, read back."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_array_equal

from hydromount.cli import main
from hydromount.datasets.sweepfile import read_sweep
from hydromount.datasets.workbook import csv_to_xlsx, write_in_format
from hydromount.errors import InputError

GRID = ["--frequency", "5:25:5", "--amplitude", "0.5:1:2"]


def _same_sweep(a, b):
    """Equal to the last bit: the workbook stores the number the CSV's text denotes."""
    assert a.values.keys() == b.values.keys()
    for key in a.values:
        assert_array_equal(a.values[key], b.values[key], err_msg=key, strict=True)
    assert a.metadata == b.metadata
    assert [(r.row, r.reason) for r in a.rows_left_out] == [
        (r.row, r.reason) for r in b.rows_left_out
    ]


def test_xlsx_sweep_reads_back_equal_to_the_csv_sweep(tmp_path, capsys):
    # the gas set: its sweep has the gas and cavitation columns too
    assert main(["sweep", "kim-singh-1993-N-gas", *GRID, "-o", str(tmp_path / "s.csv")]) == 0
    assert main(["sweep", "kim-singh-1993-N-gas", *GRID, "-o", str(tmp_path / "s.xlsx")]) == 0
    assert main(["sweep", "kim-singh-1993-N-gas", *GRID, "--format", "xlsx",
                 "-o", str(tmp_path / "t.xlsx")]) == 0  # fmt: skip
    capsys.readouterr()
    csv_sweep = read_sweep(tmp_path / "s.csv")
    _same_sweep(csv_sweep, read_sweep(tmp_path / "s.xlsx"))
    _same_sweep(csv_sweep, read_sweep(tmp_path / "t.xlsx"))
    # the status column stays text, the metadata sit in their own sheet
    book = pd.read_excel(tmp_path / "s.xlsx", sheet_name=None)
    assert list(book) == ["data", "metadata"]
    assert set(book["data"]["status"]) == {"ok"}
    assert list(pd.read_csv(tmp_path / "s.csv", comment="#").columns) == list(book["data"].columns)


def test_export_table_as_a_workbook(tmp_path, capsys):
    args = ["export", "kim-singh-1993-N", "--format", "table", *GRID]
    assert main([*args, "-o", str(tmp_path / "k.csv")]) == 0
    assert main([*args, "-o", str(tmp_path / "k.xlsx")]) == 0
    capsys.readouterr()
    _same_sweep(read_sweep(tmp_path / "k.csv"), read_sweep(tmp_path / "k.xlsx"))
    csv_frame = pd.read_csv(tmp_path / "k.csv", comment="#")
    xlsx_frame = pd.read_excel(tmp_path / "k.xlsx")
    assert list(xlsx_frame.columns) == list(csv_frame.columns)  # K', K'' and tan phi_K too
    assert_array_equal(xlsx_frame["K'' [N/mm]"], csv_frame["K'' [N/mm]"])


def test_a_workbook_must_say_so_in_its_name(tmp_path, capsys):
    code = main(["sweep", "kim-singh-1993-N", *GRID, "--format", "xlsx",
                 "-o", str(tmp_path / "s.csv")])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    assert "s.csv: a workbook must end in .xlsx" in err
    assert err.count("\n") == 1  # one line
    with pytest.raises(InputError, match="expected csv or xlsx"):
        write_in_format(tmp_path / "x.ods", "ods", lambda p: None)


def test_csv_to_xlsx_keeps_text_empty_and_non_finite_cells(tmp_path):
    src = tmp_path / "t.csv"
    src.write_text("# hydromount: sweep\n# note: a: b\na [1],b,c\n1.5,,x\n2,inf,-0.0\n")
    csv_to_xlsx(src, tmp_path / "t.xlsx")
    data = pd.read_excel(tmp_path / "t.xlsx", sheet_name=None)
    assert data["metadata"].columns.tolist() == ["hydromount", "sweep"]
    assert data["metadata"].values.tolist() == [["note", "a: b"]]
    frame = data["data"]
    assert frame["a [1]"].tolist() == [1.5, 2.0]
    assert np.isnan(frame["b"][0])
    assert frame["c"].tolist() == ["x", 0.0]
    import openpyxl

    cells = list(openpyxl.load_workbook(tmp_path / "t.xlsx")["data"].values)
    assert cells[2][1] == "inf"  # a workbook has no infinity: the text is kept
