"""Reading an input file within a budget: a regular file that ends, of a bounded size.

Every reader takes its bytes through :func:`read_input` (or checks the path with
:func:`check_input` before a library opens it), so that no input can hang a command or take
the machine's memory:

- a path that is not a regular file — a named pipe (FIFO), a character device (``/dev/zero``,
  ``/dev/urandom``, a terminal), a socket or a block device — is refused before it is opened
  (opening a FIFO nobody writes to waits for ever; a device never ends);
- a file larger than its budget (:data:`MAX_INPUT_BYTES`, :data:`MAX_TOML_BYTES`) is refused
  from its size, before it is read (a sparse 2 GB file costs nothing to check);
- a text file of more than :data:`MAX_INPUT_LINES` lines is refused once read.

Each refusal is an :class:`~hydromount.errors.InputError` naming the file and the limit.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ..errors import InputError

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_INPUT_LINES",
    "MAX_TOML_BYTES",
    "check_input",
    "read_input",
]

#: Largest bench, time-history, sweep or workbook file [bytes]: a 5 kHz record of ten minutes
#: with six columns is about 30 MB; 256 MiB leaves room for any rig and keeps the parse in RAM.
MAX_INPUT_BYTES = 256 * 2**20
#: Most lines a CSV may have: ten minutes at 5 kHz is 3 million rows.
MAX_INPUT_LINES = 5_000_000
#: Largest parameter file, manifest or study file [bytes]: a fitted set is a few kB.
MAX_TOML_BYTES = 16 * 2**20

_KINDS = (
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISBLK, "a block device (a disk)"),
    (stat.S_ISDIR, "a directory"),
)


def _size(n: int) -> str:
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("kiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n} bytes"


def check_input(path: str | Path, expected: str = "a file", limit: int | None = None) -> int:
    """Check that ``path`` is a regular file of at most ``limit`` bytes; returns its size.

    Parameters
    ----------
    path : str or path-like
        The input (a symbolic link is followed).
    expected : str, optional
        What the command reads there, for the message (``"a CSV file"``).
    limit : int, optional
        The largest size accepted [bytes] (default :data:`MAX_INPUT_BYTES`).

    Raises
    ------
    InputError
        If the file is missing, is not a regular file, or is larger than ``limit``.
    """
    name = str(path)
    limit = MAX_INPUT_BYTES if limit is None else limit
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError("no such file", file=name) from None
    except OSError as exc:
        raise InputError(f"cannot be read: {exc.strerror or exc}", file=name) from None
    for test, kind in _KINDS:
        if test(st.st_mode):
            if kind == "a directory":
                raise InputError(f"is a directory, expected {expected}", file=name)
            raise InputError(
                f"is {kind}, not a regular file: hydromount reads {expected} that ends "
                "(save the data to a file first)",
                file=name,
            )
    if st.st_size > limit:
        raise InputError(
            f"is {_size(st.st_size)}: larger than the {_size(limit)} {expected} may be",
            file=name,
        )
    return int(st.st_size)


def read_input(
    path: str | Path,
    expected: str = "a file",
    limit: int | None = None,
    count_lines: bool = True,
) -> bytes:
    """The bytes of a regular file within a size and (for text) a line budget.

    Reads at most ``limit + 1`` bytes whatever the file claims (a file that grows while it is
    read is still bounded).  ``limit`` defaults to :data:`MAX_INPUT_BYTES`; with
    ``count_lines`` the file may have at most :data:`MAX_INPUT_LINES` lines.  See
    :func:`check_input` for the other parameters.

    Raises
    ------
    InputError
        As :func:`check_input`; also if the file has more lines than the budget.
    """
    limit = MAX_INPUT_BYTES if limit is None else limit
    check_input(path, expected, limit)
    name = str(path)
    with Path(path).open("rb") as fh:
        raw = fh.read(limit + 1)
    if len(raw) > limit:
        raise InputError(f"grew past the {_size(limit)} {expected} may be while read", file=name)
    if count_lines:
        lines = raw.count(b"\n")
        if lines > MAX_INPUT_LINES:
            raise InputError(
                f"has {lines:,} lines: more than the {MAX_INPUT_LINES:,} {expected} may have",
                file=name,
            )
    return raw
