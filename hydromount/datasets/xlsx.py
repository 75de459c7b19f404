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
from ._cells import MAX_CELL_CHARS, ListCells, is_comment
from .source import MAX_INPUT_BYTES, MAX_INPUT_LINES, check_input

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

    name = str(path)
    check_input(path, "an xlsx workbook")
    _check_members(path, name)
    try:
        book = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except FileNotFoundError:
        raise InputError("no such file", file=name) from None
    except zipfile.BadZipFile as exc:
        raise InputError(f"is not an xlsx workbook ({exc})", file=name) from None
    except _BROKEN as exc:
        raise InputError(f"is a broken xlsx workbook ({_why(exc)})", file=name) from None
    try:
        head, header, header_line, rows, lines = _sheet_rows(book, name)
    except _BROKEN as exc:  # a cell openpyxl cannot read: a bad reference, number or string
        raise InputError(f"is a broken xlsx workbook ({_why(exc)})", file=name) from None
    finally:
        book.close()
    return _table(name, kinds, head, header, header_line, rows, lines)


def _why(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text[:200]}"


#: What openpyxl (and the XML parsers and zipfile under it) raise on a damaged workbook: XML cut
#: short, a cell reference past XFD1048576, a number cell holding text, a shared string past the
#: table, an unsupported compression.  Only the calls into openpyxl are guarded by it.
_BROKEN = (
    OSError, EOFError, KeyError, ValueError, IndexError, TypeError, AttributeError,
    NotImplementedError, RuntimeError, SyntaxError,  # xml.etree's ParseError is a SyntaxError
)  # fmt: skip
_MAX_ROWS = MAX_INPUT_LINES


def _check_members(path, name: str) -> None:
    """Refuse a workbook whose parts would cost more than a bench file may, before parsing.

    Every member must be stored or deflated (not deflate64, bzip2 or lzma), not encrypted; the
    members' inflated sizes together at most :data:`~.source.MAX_INPUT_BYTES` (zipfile never
    inflates a member past its declared size, so the declaration bounds the work); and no XML
    part may declare a DTD (a workbook has none: an entity-expansion bomb does).
    """
    import zipfile

    try:
        with zipfile.ZipFile(path) as z:
            members = z.infolist()
            total = 0
            for m in members:
                if m.flag_bits & 0x1:
                    raise InputError(f"member '{m.filename}' is encrypted", file=name)
                if m.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
                    raise InputError(
                        f"member '{m.filename}' uses compression method {m.compress_type} "
                        "(an xlsx workbook is stored or deflated)",
                        file=name,
                    )
                total += m.file_size
            if total > MAX_INPUT_BYTES:
                raise InputError(
                    f"inflates to {total / 2**20:.4g} MiB: more than the "
                    f"{MAX_INPUT_BYTES // 2**20} MiB a workbook may hold",
                    file=name,
                )
            for m in members:
                if m.filename.endswith((".xml", ".rels")):
                    with z.open(m) as fh:
                        start = fh.read(4096)
                    if b"<!DOCTYPE" in start or b"<!ENTITY" in start:
                        raise InputError(
                            f"member '{m.filename}' declares a DTD or entities (a workbook "
                            "has none; refused: entity expansion)",
                            file=name,
                        )
    except zipfile.BadZipFile as exc:
        raise InputError(f"is not an xlsx workbook ({exc})", file=name) from None
    except (OSError, EOFError, zipfile.LargeZipFile, NotImplementedError, RuntimeError) as exc:
        raise InputError(f"is a broken xlsx workbook ({_why(exc)})", file=name) from None


def _sheet_rows(book, name: str):
    """(metadata lines, header, its row, data rows, their row numbers) of the first sheet."""
    sheets = [ws for ws in book.worksheets if ws.title != METADATA_SHEET]
    if not sheets:
        raise InputError("the workbook has no data sheet", file=name)
    head: list[tuple[int, str]] = []
    if METADATA_SHEET in book.sheetnames:
        meta = book[METADATA_SHEET]
        if not hasattr(meta, "iter_rows"):
            raise InputError(
                f"sheet '{METADATA_SHEET}' is a chart sheet: expected a table of "
                "key | value [| unit] rows",
                file=name,
            )
        head = _metadata_sheet(meta, f"{name}[{METADATA_SHEET}]")
    rows, lines, header, header_line = [], [], None, 0
    ws = sheets[0]
    ws.reset_dimensions()  # never trust the stated dimension (A1:XFD1048576 pads every row)
    for number, values in enumerate(ws.iter_rows(values_only=True), start=1):
        if number > _MAX_ROWS:
            raise InputError(
                f"has more than {_MAX_ROWS:,} rows: more than a bench file may have", file=name
            )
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
        if is_comment(first):
            continue
        rows.append(row)
        lines.append(number)
    return head, header, header_line, rows, lines


def _table(name, kinds, head, header, header_line, rows, lines):
    """The RawTable of a sheet's rows (the checks a CSV gets)."""
    from .table import RawTable, header_columns, parse_metadata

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
