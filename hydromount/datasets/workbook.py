"""hydromount's CSV outputs as ``.xlsx`` workbooks (labs share results as workbooks).

:func:`csv_to_xlsx` turns any CSV that hydromount writes (a sweep, the K table of ``export``,
the report's score tables) into the workbook layout that :mod:`hydromount.datasets.xlsx`
reads: the ``# key: value`` metadata lines go to a sheet named ``metadata`` (key | value), the
header and the rows to the first sheet.  Each numeric cell is stored as the number the CSV's
text denotes, to the 16 significant digits a workbook holds (openpyxl writes ``%.16g``; Excel
keeps 15): a sweep or a K table (10 digits) or ``scores.csv`` (5) reads back exactly as its CSV
does, ``scores-all.csv``'s full-precision floats to 1e-15 relative.  Text cells (a sweep's
``status``) stay text and empty cells stay empty.
"""

from __future__ import annotations

import csv
import math
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import InputError
from .atomic import atomic_path

__all__ = ["XLSX_SUFFIXES", "check_format", "csv_to_xlsx", "write_in_format"]

XLSX_SUFFIXES = (".xlsx",)


def _value(text: str) -> Any:
    """A CSV cell as a workbook cell: a float for a finite number, None for an empty cell."""
    s = text.strip()
    if not s:
        return None
    try:
        v = float(s)
    except ValueError:
        return text
    return v if math.isfinite(v) else text  # openpyxl writes no inf or nan: keep the text


def csv_to_xlsx(csv_path: str | Path, xlsx_path: str | Path, sheet: str = "data") -> Path:
    """Write the workbook of a hydromount CSV (under a temporary name, then renamed).

    Parameters
    ----------
    csv_path : path
        The CSV: optional ``# key: value`` lines, then a header row, then the rows.
    xlsx_path : path
        The workbook to write (``.xlsx``).
    sheet : str
        The name of the data sheet (the first one).
    """
    from openpyxl import Workbook

    from .xlsx import METADATA_SHEET

    metadata: list[tuple[str, str]] = []
    rows: list[list[Any]] = []
    with open(csv_path, newline="", encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].strip().partition(":")
            metadata.append((key.strip(), value.strip()))
        else:
            line = ""
        reader = csv.reader([line, *fh] if line else fh)
        for i, row in enumerate(reader):
            rows.append(list(row) if i == 0 else [_value(c) for c in row])
    book = Workbook()
    data = book.active
    data.title = sheet
    for row in rows:
        data.append(row)
    if metadata:
        meta = book.create_sheet(METADATA_SHEET)
        for key, value in metadata:
            meta.append([key, value])
    with atomic_path(xlsx_path) as tmp:
        book.save(tmp)
    return Path(xlsx_path)


def check_format(path: str | Path, fmt: str | None) -> str:
    """The format ``path`` is written in (``csv`` or ``xlsx``): ``fmt``, or from the suffix.

    Raises
    ------
    InputError
        For an unknown format, or ``xlsx`` for a path that does not end in ``.xlsx``.
    """
    p = Path(path)
    fmt = fmt or ("xlsx" if p.suffix.lower() in XLSX_SUFFIXES else "csv")
    if fmt not in ("csv", "xlsx"):
        raise InputError(f"--format: expected csv or xlsx, got {fmt!r}")
    if fmt == "xlsx" and p.suffix.lower() not in XLSX_SUFFIXES:
        raise InputError(f"{path}: a workbook must end in .xlsx (the readers go by the suffix)")
    return fmt


def write_in_format(path: str | Path, fmt: str | None, write_csv: Callable[[Path], Any]) -> Path:
    """Write ``path`` as a CSV or, for ``fmt == "xlsx"`` (or a ``.xlsx`` path when ``fmt`` is
    None), as a workbook of the CSV that ``write_csv(tmp)`` writes.

    Raises
    ------
    InputError
        For an unknown format, or an xlsx format asked for a path that does not end in
        ``.xlsx`` (the readers tell a workbook by its suffix).
    """
    p = Path(path)
    if check_format(path, fmt) == "csv":
        write_csv(p)
        return p
    with tempfile.TemporaryDirectory(prefix="hydromount-") as folder:
        tmp = Path(folder) / (p.stem + ".csv")
        write_csv(tmp)
        return csv_to_xlsx(tmp, p)
