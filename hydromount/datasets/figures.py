"""Writing figures: the one place a matplotlib figure becomes a file.

Every ``plot(path)`` and ``--plot FILE`` goes through :func:`save_figure`, so folders are made,
the format follows the file's suffix (PNG for a file-like object) and a file that cannot be
written is an :class:`~hydromount.errors.InputError` naming it — not a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import InputError
from .atomic import atomic_path

__all__ = ["PLAIN_TEXT", "plain_text", "save_figure"]

#: matplotlib settings under which a figure's text is text: a ``$`` in a case name, a title or
#: a parameter set's name is a dollar sign, not mathtext (``$\\notacommand$`` would end the
#: drawing in a ParseFatalException).  No figure of hydromount uses mathtext on purpose.
PLAIN_TEXT = {"text.parse_math": False, "text.usetex": False}


def plain_text() -> None:
    """Draw every later figure of this process with :data:`PLAIN_TEXT` (the command line's
    choice, made for the commands that draw; library functions use ``rc_context``)."""
    import matplotlib

    matplotlib.rcParams.update(PLAIN_TEXT)


def save_figure(fig: Any, path: Any, dpi: int = 120) -> Any:
    """Save a matplotlib figure to a path or a binary file-like object; returns ``path``.

    Raises
    ------
    InputError
        If the file cannot be written or its suffix names no format matplotlib writes.
    """
    if isinstance(path, (str, Path)):
        p = Path(path)
        fmt = p.suffix.lstrip(".").lower() or None
        try:
            with atomic_path(p) as tmp:  # complete or not at all (Ctrl-C, full device)
                fig.savefig(tmp, dpi=dpi, format=fmt)
        except ValueError as exc:  # an unknown format such as FILE.xyz
            raise InputError(f"cannot write the figure: {exc}", file=p) from None
        return p
    fig.savefig(path, format="png", dpi=dpi)
    return path
