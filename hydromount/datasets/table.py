"""The one CSV layer under every hydromount file reader.

A hydromount CSV starts with metadata lines ``# key: value`` (the first is
``# hydromount: KIND``), then a header row of ``name [unit]`` columns, then data rows.  This
module reads that shape with the standard :mod:`csv` module — not pandas, whose ``read_csv``
pads short rows with NaN and can drop bad lines without a word — and keeps every line number,
so that a reader can say ``file:line: column 'dp [kPa]': 'abc' is not a number`` and count every
row it leaves out.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, LeftOutRow
from .units import UnitProblem, parse_quantity, to_si

__all__ = ["KINDS", "Column", "RawTable", "read_table"]

KINDS = ("compliance", "track", "rubber", "timehistory", "sweep")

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
    rows : list of list of str
        The data rows (cells stripped), one per non-blank line.
    lines : list of int
        Line number (1-based) of each data row.
    """

    path: str
    kind: str
    metadata: dict[str, str]
    metadata_lines: dict[str, int]
    columns: list[Column]
    header_line: int
    rows: list[list[str]] = field(default_factory=list)
    lines: list[int] = field(default_factory=list)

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

    def _conversion(self, col: Column, quantity: str) -> tuple[float, float]:
        unit = col.unit
        if unit is None:
            if quantity == "dimensionless":
                return 1.0, 0.0
            raise self.error(f"no unit: expected '{col.name} [unit]'", column=col.text)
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
        out: dict[str, list[float]] = {k: [] for k in conv}
        kept: list[int] = []
        left: list[LeftOutRow] = []
        ncol = len(self.columns)
        for cells, line in zip(self.rows, self.lines, strict=True):
            if len(cells) != ncol:
                left.append(LeftOutRow(line, f"has {len(cells)} cells, the header has {ncol}"))
                continue
            row_values: dict[str, float] = {}
            reason = None
            for key, (col, _q) in required.items():
                v, why = _number(cells[col.index])
                if why:
                    reason = f"column '{col.text}': {why}"
                    break
                row_values[key] = v
            if reason:
                left.append(LeftOutRow(line, reason))
                continue
            for key, (col, _q) in optional.items():
                v, why = _number(cells[col.index])
                row_values[key] = math.nan if why else v
            for key, v in row_values.items():
                scale, offset = conv[key]
                out[key].append(v * scale + offset)
            kept.append(line)
        values = {k: np.asarray(v, dtype=float) for k, v in out.items()}
        return values, np.asarray(kept, dtype=int), left

    def text_column(self, col: Column | None) -> dict[int, str]:
        """Cells of a text column by line number (empty dict if the column is absent)."""
        if col is None:
            return {}
        return {
            line: cells[col.index] if col.index < len(cells) else ""
            for cells, line in zip(self.rows, self.lines, strict=True)
        }


def _number(cell: str) -> tuple[float, str | None]:
    if cell == "":
        return math.nan, "empty"
    try:
        v = float(cell)
    except ValueError:
        return math.nan, f"'{cell}' is not a number"
    if not math.isfinite(v):
        return math.nan, f"'{cell}' is not a finite number"
    return v, None


def read_table(path: str | Path, kind: str | Sequence[str]) -> RawTable:
    """Read a hydromount CSV of the given KIND (or one of several kinds).

    Raises
    ------
    InputError
        If the file is missing, empty, not a hydromount CSV, of another kind, or has no header
        or no data rows.
    """
    kinds = (kind,) if isinstance(kind, str) else tuple(kind)
    p = Path(path)
    name = str(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("no such file", file=name) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a CSV file", file=name) from None
    except UnicodeDecodeError:
        raise InputError("is not a text file (not UTF-8)", file=name) from None
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise InputError("the file is empty", file=name)

    metadata: dict[str, str] = {}
    meta_lines: dict[str, int] = {}
    found_kind = None
    i = 0
    while i < len(lines):
        raw = lines[i].strip()
        if not raw:
            i += 1
            continue
        if not raw.startswith("#"):
            break
        body = raw.lstrip("#").strip()
        if ":" in body:
            key, value = body.split(":", 1)
            key, value = key.strip(), value.strip()
            if found_kind is None:
                if key != "hydromount":
                    raise InputError(
                        f"the first metadata line must be '# hydromount: KIND' "
                        f"(KIND one of {', '.join(kinds)}), got '{raw}'",
                        file=name,
                        row=i + 1,
                    )
                found_kind = value
            elif key in metadata:
                raise InputError(f"metadata key '{key}' is given twice", file=name, row=i + 1)
            else:
                metadata[key] = value
                meta_lines[key] = i + 1
        i += 1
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
    if i >= len(lines):
        raise InputError("no header row after the metadata lines", file=name)
    header_line = i + 1
    reader = csv.reader(lines[i:])
    header = next(reader)
    columns = []
    for j, cell in enumerate(header):
        m = _HEADER.match(cell)
        if not m or not m.group(1):
            raise InputError(
                f"header cell {j + 1} '{cell}' is not of the form 'name [unit]'",
                file=name,
                row=header_line,
            )
        unit = m.group(2)
        columns.append(
            Column(j, cell.strip(), m.group(1).strip(), None if unit is None else unit.strip())
        )
    table = RawTable(name, found_kind, metadata, meta_lines, columns, header_line)
    try:
        rows = list(reader)
    except csv.Error as exc:  # e.g. a cell over the csv module's field limit (128 kB)
        line = header_line + reader.line_num - 1
        raise InputError(f"not readable as CSV: {exc}", file=name, row=line) from None
    for k, cells in enumerate(rows, start=header_line + 1):
        if not any(c.strip() for c in cells):
            continue
        if cells and cells[0].lstrip().startswith("#"):
            continue
        table.rows.append([c.strip() for c in cells])
        table.lines.append(k)
    if not table.rows:
        raise InputError("no data rows after the header", file=name, row=header_line)
    return table
