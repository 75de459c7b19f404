"""What :func:`~.table.read_table` returns: a file's metadata, header and data rows with their
line numbers; a reader asks it for a metadata value or a column by name, in SI units
(:meth:`RawTable.numeric`, every left-out row counted with its reason)."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, LeftOutRow
from ._cells import CsvCells, ListCells, to_float
from .units import UnitProblem, parse_quantity, pressure_reference, to_si

__all__ = ["Column", "RawTable"]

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
