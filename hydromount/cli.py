"""The ``hydromount`` command line: thin, it parses and calls the library.

Exit codes: 0 success, 1 a validation failed its thresholds, 2 bad input or usage.  Every
command takes ``--json`` to print machine-readable output instead of the table.  The library
never prints or exits; this module and :mod:`hydromount.commands` do both.  The commands live
in ``hydromount/commands/`` (identify, simulate, compare), one module per part of the line.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from . import __version__
from .commands import (  # noqa: F401  (importing registers them)
    compare,
    identify,
    sets,
    simulate,
)
from .commands import export as _export  # noqa: F401  (the export work: table and FMU)
from .commands import study as _study  # noqa: F401  (registers study, tune)
from .commands.common import _COMMANDS, _FIT_COMMANDS, EXIT_BAD_INPUT
from .errors import DomainError, InputError, RangeWarning


# --------------------------------------------------------------------------- parser and main
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydromount",
        description=(
            "Identify and simulate hydraulic engine mounts with an inertia track "
            "(Kim & Singh's nonlinear lumped-parameter model). Fit bench data, build a "
            "parameter file, simulate the test rig, compare with measurements, write reports."
        ),
        epilog="Exit codes: 0 success, 1 a validation failed its thresholds, 2 bad input or usage.",
    )
    parser.add_argument("--version", action="version", version=f"hydromount {__version__}")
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
    """Run the command line; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RangeWarning)
        try:
            code = args.handler(args)
        except InputError as exc:
            print(f"hydromount: error: {exc}", file=sys.stderr)
            code = EXIT_BAD_INPUT
        except DomainError as exc:
            print(f"hydromount: error: {exc}", file=sys.stderr)
            code = EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("hydromount: interrupted", file=sys.stderr)
            code = 130
    seen = set()
    for w in caught:
        text = f"hydromount: warning: {w.message}"
        if text not in seen:
            seen.add(text)
            print(text, file=sys.stderr)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
