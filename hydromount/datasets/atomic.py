"""Writing an output file whole or not at all, whatever kind of thing the output path names.

Every file hydromount writes (CSV, TOML, figures, reports, FMUs, parquet) goes through
:func:`atomic_write` or :func:`atomic_path`.  What happens depends on what the path is:

a regular file, or nothing yet
    The content goes to a temporary name in the same folder (``.NAME.XXXX.tmp.SUFFIX``) and is
    renamed onto the path only when it is complete, so an interrupted run (Ctrl-C, a full
    device, an error half way) leaves the old file, or none, never a partial one.  The rename
    is :func:`os.replace`, atomic on POSIX and Windows when both names are in one folder.  The
    new file's permissions are ``0o666 & ~umask``; missing parent folders are made.
a symbolic link (or a chain of them)
    The link is resolved (:func:`os.path.realpath`) and its target is replaced as above, the
    temporary name beside the target, so the link stays a link and now shows the new content.
    A dangling link has its target written (its folder made if missing).
a character device or a FIFO (``/dev/null``, ``/dev/stdout``, a named pipe)
    The content is written to a private temporary file (in :func:`tempfile.gettempdir`) and,
    once complete, its bytes are written into the path itself, which stays what it was:
    renaming onto it would replace ``/dev/null`` by a file, or a pipe its reader waits on.
    Opening a FIFO waits until a reader opens it (that is what a FIFO is for).  If the writer
    fails, nothing reaches the device; a reader already waiting on a FIFO is given an end of
    file.
a Unix socket (a listening program's ``AF_UNIX`` stream socket)
    As for a device, the complete content is then sent over one connection to it, which is
    closed at the end (the listener reads to its end of file).  A socket nobody listens on
    is an :class:`~hydromount.errors.InputError` (``Connection refused``).
a block device or a folder
    An :class:`~hydromount.errors.InputError`: a report written over a disk's sectors is
    never what was meant.

A target that cannot be written is an :class:`~hydromount.errors.InputError` naming the path
given and the system's reason (``out.csv: cannot write: No space left on device``), raised
for a write, a flush or a close alike: a parent that is a file, a folder without write
permission, a full device.  No temporary file is left behind in any case.
"""

from __future__ import annotations

import contextlib
import errno
import os
import socket
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from ..errors import InputError

__all__ = ["atomic_path", "atomic_write", "prepare_parent"]

#: The size of a chunk copied from the temporary file into a device or FIFO [bytes].
_CHUNK_BYTES = 1 << 20

#: The kinds of target (see the module notes).
_FILE, _STREAM, _SOCKET = "file", "stream", "socket"


def prepare_parent(path: str | os.PathLike) -> Path:
    """Make the parent folders of ``path``; returns it as a :class:`~pathlib.Path`.

    Raises
    ------
    InputError
        If a parent is a file, or a folder cannot be made (naming the path).
    """
    return _prepare_parent(Path(path), Path(path))


def _prepare_parent(p: Path, shown: Path) -> Path:
    """:func:`prepare_parent` of ``p``, naming ``shown`` (the path the user gave) in errors."""
    note = "" if p == shown else f" (the target of the link, '{p}')"
    for parent in reversed(p.parents):
        if parent.exists() and not parent.is_dir():
            raise InputError(
                f"cannot write here: '{parent}' is a file, not a folder{note}", file=str(shown)
            )
    if p.is_dir():
        raise InputError(f"cannot write here: it is a folder, expected a file name{note}",
                         file=str(shown))  # fmt: skip
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot make its folder: {exc.strerror or exc}{note}",
                         file=str(shown)) from None  # fmt: skip
    return p


def _cannot(exc: OSError, shown: Path) -> InputError:
    return InputError(f"cannot write: {exc.strerror or exc}", file=str(shown))


def _target(p: Path) -> tuple[str, Path]:
    """What ``p`` names: ``(_FILE, the path to replace)``, ``(_STREAM, p)`` or ``(_SOCKET, p)``.

    Raises
    ------
    InputError
        For a folder, a block device, a loop of links, a parent that is a file.
    """
    try:
        st = os.stat(p)  # follows links, as the kernel does (/dev/stdout -> /proc/self/fd/1)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError("cannot write: a loop of symbolic links", file=str(p)) from None
        if exc.errno not in (errno.ENOENT, errno.ENOTDIR):  # e.g. EACCES: said when writing
            raise _cannot(exc, p) from None
        st = None  # nothing there yet (or a dangling link, or a parent that is a file)
    if st is not None:
        mode = st.st_mode
        if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
            return _STREAM, p
        if stat.S_ISBLK(mode):
            raise InputError("cannot write here: it is a block device (a disk); expected a file, "
                             "a character device or a FIFO", file=str(p))  # fmt: skip
        if stat.S_ISSOCK(mode):
            return _SOCKET, p
    real = Path(os.path.realpath(p)) if os.path.islink(p) else p
    return _FILE, _prepare_parent(real, p)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary path (same suffix) whose content becomes ``path``'s on success.

    Use it for writers that want a file name (matplotlib's ``savefig``, pyarrow)::

        with atomic_path("fig.png") as tmp:
            fig.savefig(tmp)

    For a regular file (or a link to one) the temporary file is beside the file and renamed
    onto it; for a character device or a FIFO it is a private one whose bytes are then written
    into the device (see the module notes).  On an exception (including KeyboardInterrupt) the
    temporary file is removed and the target is left as it was.

    Raises
    ------
    InputError
        If the target cannot be written (parent is a file, permission, full device, a folder,
        a block device, a socket nobody listens on).
    """
    shown = Path(path)
    kind, p = _target(shown)
    try:
        if kind == _FILE:
            fd, name = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp" + p.suffix,
                                        dir=p.parent)  # fmt: skip
        else:
            fd, name = tempfile.mkstemp(prefix="hydromount-", suffix=".tmp" + p.suffix)
    except OSError as exc:
        raise _cannot(exc, shown) from None
    os.close(fd)
    tmp = Path(name)
    done = False
    try:
        yield tmp
        if kind == _FILE:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would hide the file from the team
            os.replace(tmp, p)
        elif kind == _STREAM:
            _copy_into(tmp, p)
        else:
            _send_to(tmp, p)
        done = True
    except OSError as exc:
        raise _cannot(exc, shown) from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if kind == _STREAM and not done:
            _release_reader(p)


def _copy_into(src: Path, device: Path) -> None:
    """Write the bytes of ``src`` into an existing device or FIFO (opened, never created).

    Unbuffered, so that a full device's error is raised by the write that meets it; a close
    error is raised too (the caller makes both an :class:`InputError`).
    """
    flags = os.O_WRONLY | getattr(os, "O_BINARY", 0) | getattr(os, "O_CLOEXEC", 0)
    fd = os.open(device, flags)  # a FIFO: waits for its reader
    try:
        with src.open("rb") as fh:  # (not open(): the tests replace this module's name)
            while chunk := fh.read(_CHUNK_BYTES):
                view = memoryview(chunk)
                while view:
                    view = view[os.write(fd, view) :]
    except BaseException:
        with contextlib.suppress(OSError):
            os.close(fd)
        raise
    os.close(fd)


def _send_to(src: Path, sock_path: Path) -> None:
    """Send the bytes of ``src`` over one stream connection to the Unix socket ``sock_path``."""
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as conn:
        conn.connect(os.fspath(sock_path))
        with src.open("rb") as fh:
            while chunk := fh.read(_CHUNK_BYTES):
                conn.sendall(chunk)
        conn.shutdown(socket.SHUT_WR)  # the listener's read sees its end of file


def _release_reader(p: Path) -> None:
    """A reader waiting on the FIFO ``p`` is given an end of file (nothing was written)."""
    with contextlib.suppress(OSError, AttributeError):  # ENXIO: no reader; no O_NONBLOCK
        if stat.S_ISFIFO(os.stat(p).st_mode):
            os.close(os.open(p, os.O_WRONLY | os.O_NONBLOCK))


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "w", **kwargs: Any) -> Iterator[IO]:
    """Open ``path`` for writing through a temporary file; its content becomes ``path``'s
    when complete (:func:`atomic_path`: renamed onto a regular file, written into a device).

    ``mode`` is ``"w"`` (text: UTF-8 and ``\\n`` line ends unless ``kwargs`` say otherwise)
    or ``"wb"``.

    Raises
    ------
    InputError
        If the target cannot be written (parent is a file, permission, full device), whether
        the write, the flush or the close fails.
    """
    if "b" not in mode:
        kwargs.setdefault("encoding", "utf-8")
        kwargs.setdefault("newline", "\n")
    with atomic_path(path) as tmp:
        try:
            with open(tmp, mode, **kwargs) as fh:
                yield fh
        except OSError as exc:
            raise _cannot(exc, Path(path)) from None
