"""The ``hydromount`` command line: thin, it parses and calls the library.

Exit codes: 0 success, 1 a validation failed its thresholds, 2 bad input or usage, 3 an
internal error (one line; ``--traceback`` shows it), 130 interrupted (Ctrl-C, or SIGTERM: a
batch system's stop ends the workers too).  Every
command takes ``--json`` to print machine-readable output instead of the table.  The library
never prints or exits; this module and :mod:`hydromount.commands` do both.  The commands live
in ``hydromount/commands/`` (identify, simulate, compare), one module per part of the line.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
import traceback
import warnings
from collections.abc import Iterator, Sequence

from . import __version__
from .commands import (  # noqa: F401  (importing registers them)
    compare,
    drive,
    identify,
    sets,
    simulate,
)
from .commands import export as _export  # noqa: F401  (the export work: table and FMU)
from .commands import study as _study  # noqa: F401  (registers study, tune)
from .commands.common import (
    _COMMANDS,
    _FIT_COMMANDS,
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
)
from .errors import (
    ConvergenceWarning,
    DomainError,
    IdentifiabilityWarning,
    InputError,
    MetadataWarning,
    RangeWarning,
)


# --------------------------------------------------------------------------- parser and main
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydromount",
        description=(
            "Identify and simulate hydraulic engine mounts with an inertia track "
            "(Kim & Singh's nonlinear lumped-parameter model). Fit bench data, build a "
            "parameter file, simulate the test rig, compare with measurements, write reports."
        ),
        epilog="Exit codes: 0 success, 1 a validation failed its thresholds (or a point did not "
        "converge), 2 bad input or usage, 3 an internal error (--traceback shows it), "
        "130 interrupted.",
    )
    parser.add_argument("--version", action="version", version=f"hydromount {__version__}")
    parser.add_argument(
        "--traceback",
        action="store_true",
        help="on an error, also print the Python traceback (for a bug report); any position",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    if _FIT_COMMANDS:
        fit = sub.add_parser("fit", help="fit a law or parameters to measured data")
        fit_sub = fit.add_subparsers(dest="fit_kind", metavar="KIND", required=True)
        for register in _FIT_COMMANDS:
            register(fit_sub)
    for register in _COMMANDS:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (docs/formats.md, "Exit codes").

    0 success; 1 a validation failed its thresholds (or a point did not converge);
    2 bad input or usage (an :class:`InputError`, a :class:`DomainError`, a file the system
    cannot read or write); 3 an internal error, printed in one line (``--traceback``
    shows the traceback); 130 interrupted (Ctrl-C).  No exception escapes.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    show_traceback = "--traceback" in argv  # accepted anywhere on the line
    argv = [a for a in argv if a != "--traceback"]
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0) if not isinstance(exc.code, str) else EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("hydromount: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    with warnings.catch_warnings(record=True) as caught, _sigterm_interrupts():
        for category in (RangeWarning, ConvergenceWarning, MetadataWarning, IdentifiabilityWarning):
            warnings.simplefilter("always", category)  # each said once, below
        code = _run(args, show_traceback)
    seen = set()
    for w in caught:
        text = f"hydromount: warning: {w.message}"
        if text not in seen:
            seen.add(text)
            print(text, file=sys.stderr)
    return code


class Terminated(KeyboardInterrupt):
    """SIGTERM (a batch system's stop): raised in the main thread so that the same clean-up as
    for Ctrl-C runs — the pool's or the cluster's workers stopped, no partial output."""


def _terminated(_signum, _frame) -> None:
    raise Terminated


@contextlib.contextmanager
def _sigterm_interrupts() -> Iterator[None]:
    """SIGTERM raises :class:`Terminated` while a command runs (the main thread only; the
    previous handler is put back after, for a caller that runs ``main`` in its process)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGTERM, _terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


#: Commands that draw figures whether or not ``--plot`` is given.
_DRAWING = ("report", "demo", "study")


def _run(args: argparse.Namespace, show_traceback: bool) -> int:
    """Call the command's handler and turn every exception into its exit code and one line."""
    try:
        if getattr(args, "plot", None) or args.command in _DRAWING:
            from .datasets.figures import plain_text

            plain_text()  # a name is text, never markup (not imported for commands that don't draw)
        return int(args.handler(args))
    except (InputError, DomainError) as exc:
        _say(f"error: {exc}", show_traceback)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as exc:
        _say("interrupted" + (" (SIGTERM)" if isinstance(exc, Terminated) else ""), show_traceback)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # `hydromount ... | head`: the reader left; nothing to say
        try:
            sys.stdout = open(os.devnull, "w")  # so that Python's flush at exit is quiet
        except OSError:  # pragma: no cover
            pass
        return EXIT_FAILED
    except OSError as exc:  # the system refused a file: not our bug, the user's to fix
        where = f"{exc.filename}: " if exc.filename else ""
        _say(f"error: {where}{exc.strerror or exc}", show_traceback)
        return EXIT_BAD_INPUT
    except SystemExit as exc:  # a library never exits; if something did, keep its code
        return exc.code if isinstance(exc.code, int) else EXIT_INTERNAL
    except Exception as exc:  # the contract: no traceback reaches the user
        _say(
            f"internal error: {type(exc).__name__}: {_one_line(exc)} (a bug in hydromount; "
            "run again with --traceback to see where, and please report it)",
            show_traceback,
        )
        return EXIT_INTERNAL


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 300 else text[:297] + "..."


def _say(message: str, show_traceback: bool) -> None:
    if show_traceback:
        traceback.print_exc(file=sys.stderr)
    print(f"hydromount: {message}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
