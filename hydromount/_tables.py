"""Reading one table of a parameter file: every error names the dotted key and the file.

The section classes of :mod:`hydromount.params` read their keys through :class:`Section`, so a
missing, misspelled (unknown) or out-of-range key is an :class:`~hydromount.errors.InputError`
such as ``mount.toml: key 'track.paths.0.length_cm': missing (required)``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from .errors import InputError

__all__ = ["Section", "drop_none", "listify"]


class Section:
    """Reads keys of one section, naming the dotted key and the file in every error."""

    def __init__(self, data: Any, prefix: str, file: str | None) -> None:
        if not isinstance(data, Mapping):
            raise InputError("expected a table (section)", file=file, key=prefix)
        self.data = dict(data)
        self.prefix = prefix
        self.file = file
        self.used: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str, message: str) -> InputError:
        return InputError(message, file=self.file, key=self.key(name))

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, required: bool = True) -> Any:
        if name not in self.data:
            if required:
                raise self.error(name, "missing (required)")
            return None
        self.used.add(name)
        return self.data[name]

    def number(
        self,
        name: str,
        required: bool = True,
        lo: float | None = None,
        hi: float | None = None,
        lo_open: bool = False,
    ) -> float | None:
        value = self.raw(name, required)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(name, f"expected a finite number, got {value!r}")
        if lo is not None and (value <= lo if lo_open else value < lo):
            raise self.error(
                name, f"{value!r} is out of range: expected {'>' if lo_open else '≥'} {lo}"
            )
        if hi is not None and value > hi:
            raise self.error(name, f"{value!r} is out of range: expected ≤ {hi}")
        return value

    def numbers(self, name: str, required: bool = True, length: int | None = None):
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not value:
            raise self.error(name, f"expected a non-empty list of numbers, got {value!r}")
        out = []
        for i, v in enumerate(value):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise self.error(name, f"item {i} is {v!r}: expected a finite number")
            out.append(float(v))
        if length is not None and len(out) != length:
            raise self.error(name, f"expected {length} numbers, got {len(out)}")
        return tuple(out)

    def text(self, name: str, required: bool = True, choices: Sequence[str] | None = None):
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(name, f"expected a string, got {value!r}")
        if choices is not None and value not in choices:
            raise self.error(name, f"{value!r} is not one of {', '.join(map(repr, choices))}")
        return value

    def done(self, allowed_extra: Sequence[str] = ()) -> None:
        unknown = sorted(set(self.data) - self.used - set(allowed_extra))
        if unknown:
            known = sorted(self.used | set(allowed_extra))
            raise self.error(
                unknown[0], f"unknown key; the keys read here are: {', '.join(known) or '(none)'}"
            )


def drop_none(d: dict) -> dict:
    return {k: v for k, v in d.items() if v is not None}


def listify(v):
    return list(v) if isinstance(v, tuple) else v
