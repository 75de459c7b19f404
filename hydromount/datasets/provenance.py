"""Provenance records: which files (with their hashes), when, by which version."""

from __future__ import annotations

import datetime as _dt
import hashlib
from collections.abc import Mapping, Sequence
from pathlib import Path

from .. import __version__

__all__ = ["file_record", "merged_metadata", "now_iso", "sha256"]


def sha256(path: str | Path) -> str:
    """SHA-256 hex digest of a file's bytes."""
    from .source import check_input

    check_input(path, "an input")  # a FIFO or a device would never end
    h = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def file_record(path: str | Path) -> dict[str, str]:
    """``{"file": name, "sha256": digest}`` for a parameter file's ``[provenance]``."""
    return {"file": str(path), "sha256": sha256(path)}


def merged_metadata(tables: Sequence[Mapping[str, str]]) -> dict[str, str | list[str]]:
    """Every metadata line of the test files (``specimen``, ``operator``, ``temperature``,
    ``date``, any other key) as text, for a fragment's ``[provenance.metadata]``.

    A key with one value over all the files keeps it; a key whose files disagree lists their
    distinct values in file order.

    >>> merged_metadata([{"specimen": "HM-7", "operator": "AB"}, {"specimen": "HM-7",
    ...                                                         "operator": "CD"}])
    {'specimen': 'HM-7', 'operator': ['AB', 'CD']}
    """
    values: dict[str, list[str]] = {}
    for table in tables:
        for key, value in table.items():
            seen = values.setdefault(key, [])
            if value not in seen:
                seen.append(value)
    return {k: v[0] if len(v) == 1 else v for k, v in values.items()}


def now_iso() -> str:
    """The current UTC time, ISO 8601 to the second, and the hydromount version that wrote it."""
    stamp = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    return f"{stamp} (hydromount {__version__})"
