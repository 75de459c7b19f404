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
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, LeftOutRow
from ._cells import MAX_CELL_CHARS, CsvCells, ListCells, data_cells, to_float
from .units import UnitProblem, parse_quantity, pressure_reference, to_si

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

#: Whether a pressure column or metadata value is absolute or gauge (a unit's mark must agree).
_REFERENCES = {"p_abs": "absolute", "p1": "absolute", "p2": "absolute", "p_gauge": "gauge"}
_META_REFERENCES = {"p_atm": "absolute"}

_HEADER = re.compile(r"^\s*([^\[\]]+?)\s*(?:\[([^\[\]]*)\])?\s*$")


@dataclass(frozen=True)
class Column:
    """A header cell: its text, its name and its unit (None where no ``[unit]`` was given)."""

    index: int
    text: str
    name: str
    unit: str | None


@dataclass
class RawTable:
    """A hydromount CSV as read: metadata, header and rows with their line numbers.

    Attributes
    ----------
    path : str
        The file.
    kind : str
        The KIND of its ``# hydromount: KIND`` line.
    metadata : dict of str to str
        The other ``# key: value`` lines, as text.
    metadata_lines : dict of str to int
        The line number of each metadata key.
    columns : list of Column
        The header.
    header_line : int
        The header's line number.
    cells : CsvCells or ListCells
        The data rows (one per non-blank, non-comment line) and their line numbers.
    """

    path: str
    kind: str
    metadata: dict[str, str]
    metadata_lines: dict[str, int]
    columns: list[Column]
    header_line: int
    cells: CsvCells | ListCells

    @property
    def lines(self) -> np.ndarray:
        """Line number (1-based) of each data row."""
        return self.cells.lines

    # ---- metadata
    def error(self, message: str, **where) -> InputError:
        return InputError(message, file=self.path, **where)

    def meta(self, key: str, required: bool = False) -> str | None:
        """A metadata value as text (None if absent and not required)."""
        if key in self.metadata:
            return self.metadata[key]
        if required:
            raise self.error(f"missing metadata line '# {key}: ...'")
        return None

    def meta_quantity(
        self,
        key: str,
        quantity: str,
        default: float | None = None,
        required: bool = False,
        default_unit: str | None = None,
    ) -> float | None:
        """A metadata value with a unit, converted to SI (``# tube_diameter: 10 mm``)."""
        text = self.meta(key, required=required)
        if text is None:
            return default
        if quantity == "pressure" and key in _META_REFERENCES:
            parts = text.split(None, 1)
            if len(parts) == 2:
                self._check_reference(parts[1], _META_REFERENCES[key], row=self.metadata_lines[key])
        try:
            return parse_quantity(text, quantity, default_unit)
        except UnitProblem as exc:
            raise self.error(f"metadata '{key}': {exc}", row=self.metadata_lines[key]) from None

    def meta_choice(self, key: str, choices: Sequence[str], required: bool = True) -> str | None:
        text = self.meta(key, required=required)
        if text is None:
            return None
        if text not in choices:
            raise self.error(
                f"metadata '{key}' is '{text}': expected one of {', '.join(choices)}",
                row=self.metadata_lines[key],
            )
        return text

    # ---- columns
    def find(self, *names: str) -> Column | None:
        """The first column whose name is one of ``names`` (None if there is none)."""
        for name in names:
            for c in self.columns:
                if c.name == name:
                    return c
        return None

    def require(self, *names: str) -> Column:
        """Like :meth:`find` but an error naming the expected columns when none is there."""
        col = self.find(*names)
        if col is None:
            expected = " or ".join(f"'{n} [unit]'" for n in names)
            have = ", ".join(f"'{c.text}'" for c in self.columns) or "none"
            raise self.error(
                f"missing column {expected} (the header, line {self.header_line}, has {have})"
            )
        return col

    def _check_reference(self, unit: str, expected: str | None, **where) -> None:
        """A gauge unit (``psig``) where an absolute pressure is expected, or the reverse."""
        _base, ref = pressure_reference(unit)
        if ref is not None and expected is not None and ref != expected:
            other = "p_gauge" if ref == "gauge" else "p_abs"
            raise self.error(
                f"unit '{unit}' marks {'a gauge' if ref == 'gauge' else 'an absolute'} "
                f"pressure: this column holds {expected} pressures (write '{_base}', or give "
                f"the readings in a '{other} [{unit}]' column)",
                **where,
            )

    def _conversion(self, col: Column, quantity: str) -> tuple[float, float]:
        unit = col.unit
        if unit is None:
            if quantity == "dimensionless":
                return 1.0, 0.0
            raise self.error(f"no unit: expected '{col.name} [unit]'", column=col.text)
        if quantity == "pressure":
            self._check_reference(unit, _REFERENCES.get(col.name), column=col.text)
        try:
            one = to_si(1.0, unit, quantity)
            zero = to_si(0.0, unit, quantity)
        except UnitProblem as exc:
            raise self.error(str(exc), column=col.text) from None
        return one - zero, zero

    def numeric(
        self,
        required: dict[str, tuple[Column, str]],
        optional: dict[str, tuple[Column | None, str]] | None = None,
    ) -> tuple[dict[str, np.ndarray], np.ndarray, list[LeftOutRow]]:
        """Parse columns to SI floats, leaving out (and reporting) rows with bad required cells.

        Parameters
        ----------
        required : dict
            ``name -> (column, quantity)``; a row whose cell is empty or not a finite number is
            left out with its line number and reason.
        optional : dict, optional
            ``name -> (column or None, quantity)``; a bad cell becomes NaN and is not a reason to
            leave the row out.

        Returns
        -------
        values : dict of str to numpy.ndarray
            SI values of the rows kept.
        lines : numpy.ndarray
            Their line numbers.
        left_out : list of LeftOutRow
            The rows left out, each with its reason.
        """
        optional = {k: v for k, v in (optional or {}).items() if v[0] is not None}
        conv = {k: self._conversion(c, q) for k, (c, q) in {**required, **optional}.items()}
        cells = self.cells
        raw = cells.floats(sorted({c.index for c, _q in (*required.values(), *optional.values())}))
        reasons: dict[int, str] = self._bad_lengths()
        bad = np.zeros(len(cells), dtype=bool)
        bad[list(reasons)] = True
        out: dict[str, np.ndarray] = {}
        for key, (col, _q) in required.items():
            scale, offset = conv[key]
            with np.errstate(over="ignore", invalid="ignore"):
                si = raw[col.index] * scale + offset
            new = ~np.isfinite(si) & ~bad
            if new.any():
                where = np.flatnonzero(new)
                for i, text in zip(where, cells.texts(col.index, where), strict=True):
                    reasons[int(i)] = f"column '{col.text}': {_why(text, cells.decimal)}"
                bad |= new
            out[key] = si
        for key, (col, _q) in optional.items():
            scale, offset = conv[key]
            with np.errstate(over="ignore", invalid="ignore"):
                si = raw[col.index] * scale + offset
            si[~np.isfinite(si)] = math.nan
            out[key] = si
        keep = ~bad
        values = {k: v[keep] for k, v in out.items()}
        left = [LeftOutRow(int(cells.lines[i]), reasons[i]) for i in sorted(reasons)]
        return values, cells.lines[keep], left

    def _bad_lengths(self) -> dict[int, str]:
        """Rows whose cell count differs from the header's (trailing empty cells do not count)."""
        ncol = len(self.columns)
        out = {}
        for i in np.flatnonzero(self.cells.ncells != ncol):
            cells = self.cells.row_cells(int(i))
            if len(cells) > ncol and not any(cells[ncol:]):
                continue  # '1;2;;' from a spreadsheet with empty columns after the data
            out[int(i)] = f"has {len(cells)} cells, the header has {ncol}"
        return out

    def text_column(self, col: Column | None) -> dict[int, str]:
        """Cells of a text column by line number (empty dict if the column is absent)."""
        if col is None:
            return {}
        return dict(zip(self.cells.lines.tolist(), self.text_cells(col), strict=True))

    def text_cells(self, col: Column) -> np.ndarray:
        """Every data row's cell of a text column, stripped, in the order of :attr:`lines`.

        An object array whose equal texts are the same few Python strings.
        """
        codes, names = self.cells.labels(col.index)
        return np.asarray(names, dtype=object)[codes]


def _show(text: str) -> str:
    return text if len(text) <= 40 else text[:37] + "..."


def _why(cell: str, decimal: str = ".") -> str:
    if cell == "":
        return "empty"
    v = to_float(cell, decimal)
    if math.isnan(v) and cell.strip().lower().lstrip("+-") not in ("nan",):
        hint = ""
        if decimal == "," and "." in cell:
            hint = " (this file's decimal mark is a comma)"
        return f"'{_show(cell)}' is not a number{hint}"
    if not math.isfinite(v):
        return f"'{_show(cell)}' is not a finite number"
    return f"'{_show(cell)}' is out of range once converted to SI units"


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
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise InputError("no such file", file=name) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a CSV file", file=name) from None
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
    header = next(csv.reader([header_text], delimiter=sep))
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
        columns.append(
            Column(j, cell.strip(), m.group(1).strip(), None if unit is None else unit.strip())
        )
    return columns
