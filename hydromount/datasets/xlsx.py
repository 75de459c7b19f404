"""Bench files as ``.xlsx`` workbooks (what many rigs export), read with openpyxl.

The first sheet holds the table as a CSV does: optional metadata rows whose first cell starts
with ``#`` (``# chamber: upper``; the value may sit in the next cells: ``# chamber:`` |
``upper``), then the header row of ``name [unit]`` cells, then one reading per row.  The
metadata may instead (or as well) be in a sheet named ``metadata``, one key a row: the key in
the first cell, the value in the next (and its unit in the one after, if apart):

=============  =======  ====
hydromount     compliance
chamber        upper
tube_diameter  1.0      cm
=============  =======  ====

Numbers are taken as the workbook stores them (no decimal-mark question); a text cell holding
a number (``'1,5``) is read like a CSV cell.  Line numbers in messages are the sheet's row
numbers, so that ``book.xlsx:12: column 'dp [kPa]': empty`` points at row 12.
"""

from __future__ import annotations

import datetime as _dt
import re
from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError
from ._cells import MAX_CELL_CHARS, ListCells

__all__ = ["METADATA_SHEET", "read_xlsx"]

#: The name of the optional sheet holding the metadata, one ``key | value [| unit]`` a row.
METADATA_SHEET = "metadata"
_DECIMAL_COMMA = re.compile(r"^\s*[-+]?\d*,\d+(?:[eE][-+]?\d+)?\s*$")


def _cell_text(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (_dt.datetime, _dt.date, _dt.time)):
        return value.isoformat()
    return str(value).strip()


def _trimmed(values) -> list:
    row = list(values)
    while row and (row[-1] is None or (isinstance(row[-1], str) and not row[-1].strip())):
        row.pop()
    return row


def _line(row: list) -> str:
    """A metadata row as the text of a CSV metadata line (cells joined by spaces)."""
    return " ".join(t for t in (_cell_text(c) for c in row) if t)


def _metadata_sheet(ws, label: str) -> list[tuple[int, str]]:
    out = []
    for number, values in enumerate(ws.iter_rows(values_only=True), start=1):
        row = _trimmed(values)
        if not row:
            continue
        first = _cell_text(row[0])
        if first.startswith("#"):
            out.append((number, _line(row)))
        elif first.lower() in ("key", "name") and number == 1:
            continue  # a heading row
        else:
            key = first.rstrip(":").strip()
            out.append((number, f"# {key}: {_line(row[1:])}"))
    if not out:
        raise InputError(f"sheet '{METADATA_SHEET}' is empty", file=label)
    return out


def read_xlsx(path: str | Path, kinds: Sequence[str]):
    """Read the first sheet of a workbook (and its ``metadata`` sheet) as a bench table.

    Returns
    -------
    hydromount.datasets.table.RawTable

    Raises
    ------
    InputError
        If the file is missing or not a workbook, or for the same reasons as a CSV (see
        :func:`hydromount.datasets.table.read_table`).
    """
    import zipfile

    import openpyxl

    from .table import RawTable, header_columns, parse_metadata

    name = str(path)
    try:
        book = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except FileNotFoundError:
        raise InputError("no such file", file=name) from None
    except (zipfile.BadZipFile, OSError, KeyError, ValueError) as exc:
        raise InputError(f"is not an xlsx workbook ({exc})", file=name) from None
    try:
        sheets = [ws for ws in book.worksheets if ws.title != METADATA_SHEET]
        if not sheets:
            raise InputError("the workbook has no data sheet", file=name)
        head: list[tuple[int, str]] = []
        if METADATA_SHEET in book.sheetnames:
            head = _metadata_sheet(book[METADATA_SHEET], f"{name}[{METADATA_SHEET}]")
        rows, lines, header, header_line = [], [], None, 0
        for number, values in enumerate(sheets[0].iter_rows(values_only=True), start=1):
            row = _trimmed(values)
            if not row:
                continue
            first = _cell_text(row[0])
            if header is None:
                if first.startswith("#"):
                    head.append((number, _line(row)))
                    continue
                header, header_line = [_cell_text(c) for c in row], number
                continue
            if first.startswith("#"):
                continue
            rows.append(row)
            lines.append(number)
    finally:
        book.close()
    if header is None and not head:
        raise InputError("the file is empty", file=name)
    # the kind line may be the metadata sheet's or the data sheet's: put it first
    head.sort(key=lambda item: not item[1].lstrip("#").strip().startswith("hydromount"))
    found_kind, metadata, meta_lines = parse_metadata(head, kinds, name)
    if header is None:
        raise InputError("no header row after the metadata lines", file=name)
    columns = header_columns(header, name, header_line)
    ncol = len(columns)
    decimal = "."
    for row, number in zip(rows, lines, strict=True):
        row.extend([None] * (ncol - len(row)))  # an empty last cell is an empty cell
        for j, cell in enumerate(row):
            if isinstance(cell, str):
                if len(cell) > MAX_CELL_CHARS:
                    raise InputError(
                        f"a cell of {len(cell)} characters (at most {MAX_CELL_CHARS}): "
                        "not a bench reading",
                        file=name,
                        row=number,
                        column=columns[j].text if j < ncol else f"cell {j + 1}",
                    )
                if _DECIMAL_COMMA.match(cell):
                    decimal = ","
    cells = ListCells(rows, lines, decimal)
    if not len(cells):
        raise InputError("no data rows after the header", file=name, row=header_line)
    return RawTable(name, found_kind, metadata, meta_lines, columns, header_line, cells)
