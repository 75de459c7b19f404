"""Provenance records: which files (with their hashes), when, by which version."""

from __future__ import annotations

import datetime as _dt
import hashlib
from pathlib import Path

from .. import __version__

__all__ = ["file_record", "now_iso", "sha256"]


def sha256(path: str | Path) -> str:
    """SHA-256 hex digest of a file's bytes."""
    h = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def file_record(path: str | Path) -> dict[str, str]:
    """``{"file": name, "sha256": digest}`` for a parameter file's ``[provenance]``."""
    return {"file": str(path), "sha256": sha256(path)}


def now_iso() -> str:
    """The current UTC time, ISO 8601 to the second, and the hydromount version that wrote it."""
    stamp = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    return f"{stamp} (hydromount {__version__})"
