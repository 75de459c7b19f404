"""The one CSV layer under every hydromount file reader.

A hydromount CSV starts with metadata lines ``# key: value`` (the first is
``# hydromount: KIND``), then a header row of ``name [unit]`` columns, then data rows, the
cells separated by commas, semicolons or tabs (a decimal comma with the latter two).  The
numbers are parsed by pandas' C parser, but pandas never decides about a row: this layer
numbers every line, counts every row's cells (``read_csv`` pads a short row with NaN and cuts a
long one) and reads a bad cell's text from its line, so that a reader can say
``file:line: column 'dp [kPa]': 'abc' is not a number`` and count every row it leaves out.
An ``.xlsx`` workbook is read into the same shape (:mod:`hydromount.datasets.xlsx`).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError
from ._cells import MAX_CELL_CHARS, data_cells
from .raw_table import _HEADER, Column, RawTable, _show
from .source import check_input, read_input

__all__ = [
    "KINDS",
    "Column",
    "RawTable",
    "header_columns",
    "parse_metadata",
    "read_kind",
    "read_table",
]

KINDS = ("compliance", "track", "rubber", "timehistory", "sweep")


def read_table(path: str | Path, kind: str | Sequence[str]) -> RawTable:
    """Read a hydromount CSV (comma, semicolon or tab) or xlsx file of the given KIND(s).

    The separator is the one of ``,``, ``;`` and TAB that the header row holds most of; with
    ``;`` or TAB, a comma between digits in the data makes the comma the decimal mark
    (``1,5;2,25``).  A ``.xlsx`` file goes through :func:`hydromount.datasets.xlsx.read_xlsx`.

    Raises
    ------
    InputError
        If the file is missing, empty, not a hydromount CSV, of another kind, or has no header
        or no data rows.
    """
    kinds = (kind,) if isinstance(kind, str) else tuple(kind)
    p = Path(path)
    name = str(path)
    if p.suffix.lower() in (".xlsx", ".xlsm"):
        from .xlsx import read_xlsx

        return read_xlsx(p, kinds)
    raw = read_input(p, "a CSV file")  # a regular file, within the size and line budget
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        if not raw.isascii():  # (no copy for the common case)
            raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise InputError("is not a text file (not UTF-8)", file=name, row=line) from None
    if b"\r" in raw:
        raw = raw.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    if not raw or raw.isspace():
        raise InputError("the file is empty", file=name)

    pos, number = 0, 0
    head: list[tuple[int, str]] = []
    while pos < len(raw):
        nl = raw.find(b"\n", pos)
        nl = len(raw) if nl < 0 else nl
        number += 1
        text = raw[pos:nl].decode("utf-8")
        pos = nl + 1
        head.append((number, text))
        if text.strip() and not text.strip().startswith("#"):
            break
    found_kind, metadata, meta_lines = parse_metadata(head, kinds, name)
    header_line, header_text = head[-1]
    if not header_text.strip() or header_text.strip().startswith("#"):
        raise InputError("no header row after the metadata lines", file=name)
    sep = max((",", ";", "\t"), key=lambda c: (header_text.count(c), c == ","))
    try:
        header = next(csv.reader([header_text], delimiter=sep))
    except csv.Error as exc:  # a quoted cell over the csv module's field limit, a stray quote
        raise InputError(
            f"the header row is not CSV ({exc}; a cell holds at most {MAX_CELL_CHARS} characters)",
            file=name,
            row=header_line,
        ) from None
    columns = header_columns(header, name, header_line)
    cells = data_cells(raw[pos:], header_line, sep, len(columns), name, columns)
    if not len(cells):
        raise InputError("no data rows after the header", file=name, row=header_line)
    return RawTable(name, found_kind, metadata, meta_lines, columns, header_line, cells)


def read_kind(path: str | Path, kinds: Sequence[str]) -> str:
    """The KIND of a file's ``# hydromount: KIND`` line, reading only its metadata lines.

    For a command that accepts several kinds (``compare``: a time history or a sweep) and then
    reads the file once with the right reader.  Raises as :func:`read_table` would.
    """
    p = Path(path)
    if p.suffix.lower() in (".xlsx", ".xlsm"):
        return read_table(p, kinds).kind
    head: list[tuple[int, str]] = []
    check_input(p, "a CSV file")  # never open a FIFO or a device (it may never end)
    try:
        with p.open("r", encoding="utf-8-sig", newline=None) as fh:
            for number, text in enumerate(fh, start=1):
                text = text.rstrip("\n")
                if len(text) > MAX_CELL_CHARS and text.lstrip().startswith("#"):
                    break  # parse_metadata names the long line
                head.append((number, text[: MAX_CELL_CHARS + 1]))
                if text.strip() and not text.strip().startswith("#"):
                    break
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a CSV file", file=str(path)) from None
    except UnicodeDecodeError:
        return read_table(p, kinds).kind  # the full reader names the line
    if not any(text.strip() for _n, text in head):
        raise InputError("the file is empty", file=str(path))
    return parse_metadata(head, kinds, str(path))[0]


def parse_metadata(
    head: Sequence[tuple[int, str]], kinds: Sequence[str], name: str
) -> tuple[str, dict[str, str], dict[str, int]]:
    """The ``# key: value`` lines before the header: the KIND, the other keys, their lines."""
    metadata: dict[str, str] = {}
    meta_lines: dict[str, int] = {}
    found_kind = None
    for number, text in head:
        raw = text.strip()
        if not raw.startswith("#"):
            continue
        if len(raw) > MAX_CELL_CHARS:
            raise InputError(
                f"metadata line is {len(raw)} characters long (at most {MAX_CELL_CHARS})",
                file=name,
                row=number,
            )
        body = raw.lstrip("#").strip()
        if ":" not in body:
            continue
        key, value = (part.strip() for part in body.split(":", 1))
        if found_kind is None:
            if key != "hydromount":
                raise InputError(
                    f"the first metadata line must be '# hydromount: KIND' "
                    f"(KIND one of {', '.join(kinds)}), got '{_show(raw)}'",
                    file=name,
                    row=number,
                )
            found_kind = value
            meta_lines["hydromount"] = number
        elif key == "hydromount":
            raise InputError(
                f"the kind line is given twice (line {meta_lines['hydromount']}: "
                f"'{found_kind}', here: '{_show(value)}'): which kind is meant?",
                file=name,
                row=number,
            )
        elif key in metadata:
            raise InputError(f"metadata key '{key}' is given twice", file=name, row=number)
        else:
            metadata[key] = value
            meta_lines[key] = number
    if found_kind is None:
        raise InputError(
            f"not a hydromount CSV: the first line must be '# hydromount: KIND' "
            f"(KIND one of {', '.join(kinds)})",
            file=name,
            row=1,
        )
    if found_kind not in kinds:
        raise InputError(
            f"this is a '{found_kind}' file, expected {' or '.join(repr(k) for k in kinds)}",
            file=name,
            row=1,
        )
    return found_kind, metadata, meta_lines


def header_columns(header: Sequence[str], name: str, header_line: int) -> list[Column]:
    """The header's ``name [unit]`` cells (empty cells after the last one are dropped)."""
    header = list(header)
    while len(header) > 1 and not header[-1].strip():
        header.pop()
    columns = []
    for j, cell in enumerate(header):
        m = _HEADER.match(cell)
        if not m or not m.group(1) or len(cell) > MAX_CELL_CHARS:
            raise InputError(
                f"header cell {j + 1} '{_show(cell)}' is not of the form 'name [unit]'",
                file=name,
                row=header_line,
            )
        unit = m.group(2)
        col = Column(j, cell.strip(), m.group(1).strip(), None if unit is None else unit.strip())
        twin = next((c for c in columns if c.name == col.name), None)
        if twin is not None:
            raise InputError(
                f"column '{col.name}' is given twice (cells {twin.index + 1} '{_show(twin.text)}' "
                f"and {j + 1} '{_show(col.text)}'): which one is meant?",
                file=name,
                row=header_line,
            )
        columns.append(col)
    return columns
