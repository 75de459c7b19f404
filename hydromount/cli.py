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

_FIT_COMPLIANCE_EPILOG = """\
Files of one chamber (metadata '# chamber: upper|lower') are fitted together, their runs
(loading, unloading, repeats: the 'run' column) with them, and the spread of the runs is
reported. Files of both chambers given at once are fitted chamber by chamber; then --json
prints a list (one object per chamber, upper first) instead of one object, -o writes ONE
fragment holding both [upper_chamber] and [lower_chamber] (with their provenance), and
--plot draws one column per chamber. The same --exponents apply to every chamber fitted.

--exponents: comma-separated numbers or fractions, e.g. 1,7/6 or 2.5,6,6.5; 0 adds an offset
term (a gauge's zero error). 'auto' chooses 1 to 3 terms V^(k/6), k = 1..42, by BIC among
the laws whose compliance dV/dp is positive over the data range. Default: the paper's law
for the chamber, 1,7/6 (upper, Eq. 15) or 2.5,6,6.5 (lower, Eq. 16).

--confidence LEVEL adds t-based intervals c ± t(1-α/2, n-p)·stderr (exact for this linear
model). The fit is ordinary least squares of p - p_atm [kPa] on V^e [cc^e]; standard errors
are s²(AᵀA)⁻¹ with s² = RSS/(n-p).

Exit codes: 0 success, 2 bad input or usage (the message names file, line and column)."""


@fit_command
def _add_fit_compliance(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "compliance",
            help="fit chamber p–V laws p - p_atm = Σ c V^e (Eqs. 15-16) to compliance CSVs",
            description=(
                "Fit the chamber law p - p_atm = Σ c_k V^e_k (kPa, cc; Eqs. 15-16 of Kim & "
                "Singh) to sight-glass compliance tests, print it with standard errors, the data "
                "range and the rows left out, and optionally write a parameter fragment."
            ),
            epilog=_FIT_COMPLIANCE_EPILOG,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
    )
    p.add_argument("csv", nargs="+", metavar="CSV", help="compliance CSV file(s)")
    p.add_argument(
        "--exponents",
        metavar="E,E,...|auto",
        help="exponents of the power terms, e.g. 1,7/6, or 'auto' (default: the paper's law)",
    )
    p.add_argument(
        "--confidence",
        type=float,
        metavar="LEVEL",
        help="also give confidence intervals at this level, e.g. 0.95",
    )
    p.add_argument("-o", "--output", metavar="FILE.toml", help="write the parameter fragment")
    p.add_argument("--plot", metavar="FILE.png", help="write data, fit and residuals")
    p.add_argument(
        "--solver",
        choices=("lmfit", "qr"),
        default="lmfit",
        help="where the standard errors come from: lmfit (default) or the QR factor alone "
        "(same numbers, skips importing lmfit)",
    )
    p.set_defaults(handler=_run_fit_compliance)


def _run_fit_compliance(args: argparse.Namespace) -> int:
    from .datasets.compliance import CHAMBERS, read_compliance
    from .identify.compliance import fit_compliance, parse_exponents

    exponents = parse_exponents(args.exponents) if args.exponents is not None else None
    data = [read_compliance(path) for path in args.csv]
    fits = [
        fit_compliance(group, exponents, args.confidence, solver=args.solver)
        for group in ([d for d in data if d.chamber == c] for c in CHAMBERS)
        if group
    ]
    if args.output:
        from .datasets.paramfile import write_toml

        fragment: dict[str, Any] = {"provenance": {}}
        for fit in fits:
            part = fit.to_fragment()
            fragment["schema"] = part.pop("schema")
            fragment["provenance"].update(part.pop("provenance"))
            fragment.update(part)
        try:
            write_toml(fragment, args.output)
        except OSError as exc:
            raise InputError(
                f"cannot write the fragment: {exc.strerror}", file=args.output
            ) from None
        _note(f"wrote {args.output}")
    if args.plot:
        from .reports.compliance_plot import plot_compliance

        try:
            plot_compliance(fits, args.plot)
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot write the plot: {exc}", file=args.plot) from None
        _note(f"wrote {args.plot}")
    text = "\n\n".join(fit.summary() for fit in fits)
    payload = fits[0].to_dict() if len(fits) == 1 else [fit.to_dict() for fit in fits]
    _emit(args, text, payload)
    return EXIT_OK


# --------------------------------------------------------------------------- simulate
# (owned by the simulate work: equilibrium, simulate, sweep)


# --------------------------------------------------------------------------- compare, report, demo
# (owned by the compare/report work)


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
