"""Cell stores under :class:`~hydromount.datasets.table.RawTable`: the data rows of one file.

A store knows, for each data row, its line number and how many cells it has, and gives a
column's cells either as floats (NaN where a cell is empty or not a number) or as text.  Two
stores:

- :class:`CsvCells` keeps the data section's bytes and parses the columns asked for with
  pandas' C parser (``engine="c"``, ``dtype=float``), once.  It never lets pandas decide about
  a row: blank and comment lines are removed beforehand, the cells of every line are counted
  here (pandas pads a short row with NaN and silently cuts a long one), and the text of a bad
  cell is taken from the line itself, so that the caller can report ``file:line: column``.
- :class:`ListCells` holds rows already split (a quoted CSV read by :mod:`csv`, an xlsx sheet
  read by openpyxl).

:func:`data_cells` makes the store of a CSV's data section: it detects the decimal comma,
numbers every line and removes the blank and comment ones.
"""

from __future__ import annotations

import csv
import io
import math
import re
import warnings

import numpy as np

from ..errors import InputError

__all__ = [
    "EXCEL_ERROR",
    "MAX_CELL_CHARS",
    "CsvCells",
    "ListCells",
    "data_cells",
    "is_comment",
    "to_float",
]

#: Longest cell a bench file may hold; a longer one is an error (not a reading).
MAX_CELL_CHARS = 1000


#: Excel's error values: a row whose first cell is one is a reading that failed, not a comment.
EXCEL_ERROR = re.compile(
    r"^\s*#(?:N/A|VALUE!|REF!|DIV/0!|NUM!|NAME\?|NULL!|SPILL!|CALC!|GETTING_DATA|FIELD!|BLOCKED!"
    r"|CONNECT!|BUSY!|UNKNOWN!|EXTERNAL!|PYTHON!)",
    re.IGNORECASE,
)


def is_comment(text: str) -> bool:
    """A data-section line (or first cell) that starts with ``#``, unless it is Excel's error."""
    return text.lstrip().startswith("#") and not EXCEL_ERROR.match(text)


def to_float(cell: str, decimal: str = ".") -> float:
    """``float(cell)`` with the file's decimal mark; NaN when the cell is not a number.

    Only ASCII digits are digits, and ``_`` is no digit separator: Python's ``float`` reads
    ``1_0`` as 10 and Arabic-Indic or full-width digits as numbers, a bench file never means
    them so (the cell is left out and reported instead).
    """
    text = cell.strip()
    if "_" in text or not text.isascii():
        return math.nan
    if decimal == ",":
        if "." in text:  # '1.500' in a decimal-comma file may be a thousands mark
            return math.nan
        text = text.replace(",", ".")
    try:
        return float(text)
    except ValueError:
        return math.nan


class ListCells:
    """Rows already split into cells (lists of str, float or int), with their line numbers."""

    def __init__(self, rows: list[list], lines: list[int], decimal: str = ".") -> None:
        self.rows = rows
        self.lines = np.asarray(lines, dtype=int)
        self.decimal = decimal
        self.ncells = np.fromiter((len(r) for r in rows), dtype=int, count=len(rows))

    def __len__(self) -> int:
        return len(self.rows)

    def _float(self, cell) -> float:
        if isinstance(cell, bool):
            return math.nan
        if isinstance(cell, (int, float)):
            return float(cell)
        return to_float(cell, self.decimal) if isinstance(cell, str) else math.nan

    def floats(self, indices: list[int]) -> dict[int, np.ndarray]:
        out = {}
        for j in indices:
            out[j] = np.fromiter(
                (self._float(r[j]) if j < len(r) else math.nan for r in self.rows),
                dtype=float,
                count=len(self.rows),
            )
        return out

    def texts(self, j: int, positions) -> list[str]:
        return [_text(self.rows[i][j]) if j < len(self.rows[i]) else "" for i in positions]

    def row_cells(self, i: int) -> list[str]:
        return [_text(c) for c in self.rows[i]]

    def labels(self, j: int) -> tuple[np.ndarray, list[str]]:
        """Column j as codes into its distinct stripped texts (see :meth:`CsvCells.labels`)."""
        texts = self.texts(j, range(len(self.rows)))
        names = list(dict.fromkeys(texts))
        lookup = {t: k for k, t in enumerate(names)}
        return np.fromiter((lookup[t] for t in texts), dtype=int, count=len(texts)), names


def _categories(series) -> tuple[np.ndarray, list[str]]:
    """(codes, names) of a pandas categorical column; a missing cell is the text ""."""
    codes = series.cat.codes.to_numpy().astype(np.int64)
    names = [str(c).strip() for c in series.cat.categories] + [""]
    codes[codes < 0] = len(names) - 1
    return codes, names


def _text(cell) -> str:
    if cell is None:
        return ""
    if isinstance(cell, float):
        return repr(cell)
    return str(cell).strip()


def _cell_counts(seps: np.ndarray, starts: np.ndarray, ends: np.ndarray, ncol: int):
    """Cells of each line from the sorted separator offsets.

    Fast path: when there are exactly (ncol − 1) separators per line on average and each line's
    block of ncol − 1 consecutive separators lies inside it, every line has exactly ncol cells
    (the blocks are disjoint and the lines ordered).  Otherwise count by bisection.
    """
    k = ncol - 1
    n = len(starts)
    if k > 0 and len(seps) == n * k and n:
        block = seps.reshape(n, k)
        if np.all(block[:, 0] >= starts) and np.all(block[:, -1] < ends):
            return np.full(n, ncol)
    elif k == 0 and len(seps) == 0:
        return np.full(n, 1)
    return np.searchsorted(seps, ends) - np.searchsorted(seps, starts) + 1


class CsvCells:
    """The data section of a delimited text file, parsed on demand by pandas' C parser.

    Parameters
    ----------
    data : bytes
        The data lines (UTF-8, ``\\n`` line ends, no blank or comment line).
    lines : numpy.ndarray
        Line number in the file of each data line.
    starts, ends : numpy.ndarray
        Byte offsets of each line in ``data`` (``ends`` excludes the newline).
    sep, decimal : str
        Separator and decimal mark.
    ncol : int
        Number of header cells.
    """

    def __init__(self, data: bytes, lines, starts, ends, sep: str, decimal: str, ncol: int):
        self.data = data
        self.lines = np.asarray(lines, dtype=int)
        self.starts = starts
        self.ends = ends
        self.sep = sep
        self.decimal = decimal
        self.ncol = ncol
        arr = np.frombuffer(data, dtype=np.uint8)
        seps = np.flatnonzero(arr == ord(sep))
        self.ncells = _cell_counts(seps, starts, ends, ncol)
        self._cache: dict[int, np.ndarray] = {}
        self._labels: dict[int, tuple[np.ndarray, list[str]]] = {}
        self.text_columns: list[int] = []  # parsed with the first numeric read (set by caller)

    def __len__(self) -> int:
        return len(self.lines)

    def row_cells(self, i: int) -> list[str]:
        text = self.data[self.starts[i] : self.ends[i]].decode("utf-8")
        return [c.strip() for c in text.split(self.sep)]

    def texts(self, j: int, positions) -> list[str]:
        out = []
        for i in positions:
            cells = self.row_cells(int(i))
            out.append(cells[j] if j < len(cells) else "")
        return out

    def labels(self, j: int) -> tuple[np.ndarray, list[str]]:
        """Column j as ``(codes, names)``: row i's stripped text is ``names[codes[i]]``.

        A text column (a run label, a flowmeter name) holds few distinct values, so pandas
        parses it as a category: no Python string per row.
        """
        if j not in self._labels:
            try:
                self._labels[j] = _categories(self._read([j], "category")[j])
            except ValueError:  # pandas' ParserError: split the rows here
                texts = self.texts(j, range(len(self)))
                names = list(dict.fromkeys(texts))
                lookup = {t: k for k, t in enumerate(names)}
                codes = np.fromiter((lookup[t] for t in texts), dtype=np.int64, count=len(texts))
                self._labels[j] = codes, names
        return self._labels[j]

    def floats(self, indices: list[int]) -> dict[int, np.ndarray]:
        todo = [j for j in indices if j not in self._cache]
        if todo:
            text = [j for j in self.text_columns if j not in self._labels and j not in todo]
            try:
                frame = self._read(todo, float, text)
                for j in todo:
                    self._cache[j] = frame[j].to_numpy(dtype=float, copy=True)
                for j in text:
                    self._labels[j] = _categories(frame[j])
            except ValueError:  # a text cell somewhere: parse column by column
                for j in todo:
                    self._cache[j] = self._one(j)
        return {j: self._cache[j] for j in indices}

    def _one(self, j: int) -> np.ndarray:
        try:
            return self._read([j], float)[j].to_numpy(dtype=float, copy=True)
        except ValueError:
            try:
                cells = self._read([j], str)[j].to_numpy(dtype=object)
            except ValueError:  # pandas' ParserError: a row pandas cannot split, read here
                cells = np.asarray(self.texts(j, range(len(self))), dtype=object)
            return np.fromiter(
                (to_float(c, self.decimal) if isinstance(c, str) else math.nan for c in cells),
                dtype=float,
                count=len(cells),
            )

    def _read(self, indices: list[int], dtype, text: list[int] = ()):
        import pandas as pd

        if dtype is float:
            kwargs = {"dtype": {j: "float64" for j in indices} | {j: "category" for j in text}}
        elif dtype == "category":
            kwargs = {"dtype": {j: "category" for j in indices}}
        else:
            kwargs = {"dtype": {j: str for j in indices}, "na_filter": False}
        indices = sorted({*indices, *text})
        kwargs.update(_exact_floats(pd))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pandas' own notes; every row is checked here
            return pd.read_csv(
                io.BytesIO(self.data),
                sep=self.sep,
                decimal=self.decimal,
                header=None,
                names=list(range(max(self.ncol, max(indices) + 1))),
                usecols=indices,
                index_col=False,
                engine="c",
                skip_blank_lines=False,
                quoting=csv.QUOTE_NONE,
                encoding="utf-8",
                **kwargs,
            )


def _exact_floats(pd) -> dict:
    """pandas 2's default float parser may miss the nearest double by an ulp (a 17-digit time
    of 5e5 s, a 16-digit score): ``round_trip`` reads what Python's ``float()`` reads.  pandas
    3 reads so by default and deprecates the argument."""
    return {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}


_SPECIAL = np.zeros(256, dtype=bool)
_SPECIAL[[ord(c) for c in "# \t,;\n"]] = True
_DECIMAL_COMMA = re.compile(rb"\d,\d")


def data_cells(data: bytes, header_line: int, sep: str, ncol: int, name: str, columns):
    """The data section as a cell store, blank and comment lines removed, every line numbered."""
    decimal = "," if sep != "," and _DECIMAL_COMMA.search(data) else "."
    if b'"' in data:  # quoted cells: the csv module splits them (slower, rare in bench files)
        rows, lines = [], []
        reader = csv.reader(data.decode("utf-8").split("\n"), delimiter=sep)
        k = header_line
        try:
            for k, cells in enumerate(reader, start=header_line + 1):
                if not any(c.strip() for c in cells) or is_comment(cells[0]):
                    continue
                rows.append([c.strip() for c in cells])
                lines.append(k)
        except csv.Error as exc:  # a quoted cell over the csv module's field limit
            raise InputError(
                f"not CSV ({exc}; a cell holds at most {MAX_CELL_CHARS} characters)",
                file=name,
                row=k + 1,
            ) from None
        store = ListCells(rows, lines, decimal)
        long_rows = [i for i, r in enumerate(rows) if sum(map(len, r)) > MAX_CELL_CHARS]
        _check_long(store, long_rows, name, columns)
        return store
    starts, ends = _line_bounds(data)
    arr = np.frombuffer(data, dtype=np.uint8)
    first = np.full(len(starts), ord("\n"), dtype=np.uint8)
    nonempty = ends > starts
    first[nonempty] = arr[starts[nonempty]]
    skip = []
    for i in np.flatnonzero(_SPECIAL[first]):
        text = data[starts[i] : ends[i]].decode("utf-8")
        if not text.replace(sep, "").strip() or is_comment(text):
            skip.append(int(i))
    numbers = np.arange(header_line + 1, header_line + 1 + len(starts))
    if skip:
        pieces, prev = [], 0
        for i in skip:
            pieces.append(data[prev : starts[i]])
            prev = ends[i] + 1
        pieces.append(data[prev:])
        data = b"".join(pieces)
        numbers = np.delete(numbers, skip)
        starts, ends = _line_bounds(data)
    store = CsvCells(data, numbers, starts, ends, sep, decimal, ncol)
    store.text_columns = [c.index for c in columns if c.unit is None]
    _check_long(store, np.flatnonzero(ends - starts > MAX_CELL_CHARS), name, columns)
    return store


def _line_bounds(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    arr = np.frombuffer(data, dtype=np.uint8)
    nl = np.flatnonzero(arr == ord("\n"))
    starts = np.concatenate(([0], nl + 1))
    ends = np.concatenate((nl, [len(data)]))
    if starts[-1] >= len(data):  # the file ends with a newline
        starts, ends = starts[:-1], ends[:-1]
    return starts, ends


def _check_long(store, candidates, name: str, columns) -> None:
    """A cell longer than MAX_CELL_CHARS is an error naming its line and column."""
    for i in candidates:
        for j, cell in enumerate(store.row_cells(int(i))):
            if len(cell) > MAX_CELL_CHARS:
                col = columns[j].text if j < len(columns) else f"cell {j + 1}"
                raise InputError(
                    f"a cell of {len(cell)} characters (at most {MAX_CELL_CHARS}): "
                    "not a bench reading",
                    file=name,
                    row=int(store.lines[i]),
                    column=col,
                )
