"""The ``hydromount`` command line: thin, it parses and calls the library.

Exit codes: 0 success, 1 a validation failed its thresholds, 2 bad input or usage.  Every
command takes ``--json`` to print machine-readable output instead of the table.  The library
never prints or exits; this module does both.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any

from . import __version__
from .errors import DomainError, InputError, RangeWarning

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


# --------------------------------------------------------------------------- shared helpers
def _emit(args: argparse.Namespace, text: str, data: Any) -> None:
    """Print the table, or the JSON when ``--json`` was given."""
    if getattr(args, "json", False):
        print(json.dumps(data, indent=2, allow_nan=False, default=_json_default))
    else:
        print(text)


def _json_default(obj: Any) -> Any:
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serializable: {type(obj).__name__}")


def _note(message: str) -> None:
    """A side note for the person at the terminal (stderr, so that --json stays clean)."""
    print(message, file=sys.stderr)


def _common(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    p.add_argument("--json", action="store_true", help="print machine-readable JSON, not a table")
    return p


Registrar = Callable[[argparse._SubParsersAction], None]
_COMMANDS: list[Registrar] = []
_FIT_COMMANDS: list[Registrar] = []


def command(fn: Registrar) -> Registrar:
    """Register a function that adds a top-level sub-command."""
    _COMMANDS.append(fn)
    return fn


def fit_command(fn: Registrar) -> Registrar:
    """Register a function that adds a ``fit`` sub-command."""
    _FIT_COMMANDS.append(fn)
    return fn


# --------------------------------------------------------------------------- identify: fit, build
# (owned by the identify work; see hydromount/identify)


# --------------------------------------------------------------------------- simulate
# (owned by the simulate work: equilibrium, simulate, sweep)


# --------------------------------------------------------------------------- compare, report, demo
# (owned by the compare/report work)
@command
def _add_compare(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "compare",
            help="score a prediction against a measured time history or spectrum",
            description=(
                "Score a predicted time history (a timehistory CSV, or a parameter file or "
                "built-in set, simulated at the measured frequency and amplitude) against a "
                "measured one: nrmse and fit of F_T and p1, K and phi_K errors, loop area and "
                "shape. Two sweep CSVs compare K and phi_K per point. See docs/scores.md."
            ),
        )
    )
    p.add_argument("measured", metavar="MEASURED.csv", help="measured timehistory or sweep CSV")
    p.add_argument(
        "predicted",
        metavar="PREDICTED.csv|PARAMS",
        help="predicted timehistory (or sweep) CSV, or a parameter file or built-in name",
    )
    p.add_argument(
        "--keep-mean",
        action="store_true",
        help="keep the means of F_T (default: remove them; a piezo transducer sees no DC)",
    )
    p.add_argument("--plot", metavar="FILE.png", help="draw the measured and predicted signals")
    p.set_defaults(handler=_run_compare)


def _run_compare(args: argparse.Namespace) -> int:
    from .compare import compare

    result = compare(args.measured, args.predicted, keep_mean=args.keep_mean)
    if args.plot:
        try:
            result.plot(args.plot)
        except OSError as exc:
            raise InputError(
                f"cannot write the figure: {exc.strerror or exc}", file=args.plot
            ) from None
        _note(f"figure written to {args.plot}")
    _emit(args, result.summary(), result.to_dict())
    return EXIT_OK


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
