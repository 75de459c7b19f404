"""Exceptions and warnings of hydromount.

Every problem with a user's input is an :class:`InputError` that says what is wrong and where
(file, row, column, key); the command line prints it and exits with code 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike

__all__ = [
    "ConvergenceWarning",
    "DomainError",
    "IdentifiabilityWarning",
    "InputError",
    "LeftOutRow",
    "MetadataWarning",
    "RangeWarning",
]


class InputError(ValueError):
    """Bad input: a file, row, column, key or option that is not what was expected.

    Parameters
    ----------
    message : str
        What is wrong and what was expected.
    file : str or path-like, optional
        The file it is in.
    row : int, optional
        The 1-based line number in that file.
    column : str, optional
        The column name.
    key : str, optional
        The dotted parameter key (``upper_chamber.trapped_air_cc``).
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | PathLike | None = None,
        row: int | None = None,
        column: str | None = None,
        key: str | None = None,
    ) -> None:
        self.message = message
        self.file = None if file is None else str(file)
        self.row = row
        self.column = column
        self.key = key
        super().__init__(str(self))

    def __str__(self) -> str:
        where = []
        if self.file is not None:
            where.append(self.file + (f":{self.row}" if self.row is not None else ""))
        elif self.row is not None:
            where.append(f"row {self.row}")
        if self.column is not None:
            where.append(f"column '{self.column}'")
        if self.key is not None:
            where.append(f"key '{self.key}'")
        return (": ".join(where) + ": " if where else "") + self.message


class DomainError(RuntimeError):
    """The simulated state left the domain of a law (e.g. V2 ≤ 0); says which law, volume, time."""


class RangeWarning(UserWarning):
    """The simulated state left the data range a law was fitted on."""


class ConvergenceWarning(RuntimeWarning):
    """A periodic steady state (or a sweep point) did not meet its tolerance; says which."""


class MetadataWarning(UserWarning):
    """A file's metadata disagrees with its data (e.g. the amplitude line against the fitted x)."""


class IdentifiabilityWarning(UserWarning):
    """A fitted parameter is poorly determined (at a bound, no error bar, strongly correlated)."""


@dataclass(frozen=True)
class LeftOutRow:
    """A data row that a reader or a fit left out, with its 1-based line number and the reason."""

    row: int
    reason: str

    def to_dict(self) -> dict:
        return {"row": self.row, "reason": self.reason}
