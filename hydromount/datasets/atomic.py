"""Writing an output file whole or not at all.

Every file hydromount writes (CSV, TOML, figures, reports) goes through :func:`atomic_write` or
:func:`atomic_path`: the content goes to a temporary name in the same folder and is renamed onto
the target only when it is complete, so an interrupted run (Ctrl-C, a full device, an error half
way) leaves the old file, or none, never a partial one.  The rename is :func:`os.replace`, atomic
on POSIX and Windows when both names are in one folder.

A target that cannot be written is an :class:`~hydromount.errors.InputError` naming it: a parent
that is a file, a folder without write permission, a full device.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from ..errors import InputError

__all__ = ["atomic_path", "atomic_write", "prepare_parent"]


def prepare_parent(path: str | os.PathLike) -> Path:
    """Make the parent folders of ``path``; returns it as a :class:`~pathlib.Path`.

    Raises
    ------
    InputError
        If a parent is a file, or a folder cannot be made (naming the path).
    """
    p = Path(path)
    for parent in reversed(p.parents):
        if parent.exists() and not parent.is_dir():
            raise InputError(f"cannot write here: '{parent}' is a file, not a folder", file=str(p))
    if p.is_dir():
        raise InputError("cannot write here: it is a folder, expected a file name", file=str(p))
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot make its folder: {exc.strerror or exc}", file=str(p)) from None
    return p


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) that becomes ``path`` on success.

    Use it for writers that want a file name (matplotlib's ``savefig``, pyarrow)::

        with atomic_path("fig.png") as tmp:
            fig.savefig(tmp)

    On an exception (including KeyboardInterrupt) the temporary file is removed and the
    target is left as it was.

    Raises
    ------
    InputError
        If the target cannot be written (parent is a file, permission, full device).
    """
    p = prepare_parent(path)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp" + p.suffix, dir=p.parent)
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror or exc}", file=str(p)) from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would hide the file from the team
        os.replace(tmp, p)
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror or exc}", file=str(p)) from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "w", **kwargs: Any) -> Iterator[IO]:
    """Open ``path`` for writing through a temporary name; renamed onto it when complete.

    ``mode`` is ``"w"`` (text: UTF-8 and ``\\n`` line ends unless ``kwargs`` say otherwise)
    or ``"wb"``.

    Raises
    ------
    InputError
        If the target cannot be written (parent is a file, permission, full device).
    """
    if "b" not in mode:
        kwargs.setdefault("encoding", "utf-8")
        kwargs.setdefault("newline", "\n")
    with atomic_path(path) as tmp:
        try:
            with open(tmp, mode, **kwargs) as fh:
                yield fh
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror or exc}", file=str(path)) from None
