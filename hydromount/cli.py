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
def _params(source: str):
    from .datasets import load_params

    return load_params(source)


def _positive(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{what}: expected a number, got {text!r}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise InputError(f"{what}: expected a positive number, got {text!r}")
    return value


def _range(text: str, what: str) -> list[float]:
    """``LO:HI:N`` (N values from LO to HI), a comma list, or one value."""
    import numpy as np

    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"{what}: expected LO:HI:N, got {text!r}")
        lo, hi = _positive(parts[0], what), _positive(parts[1], what)
        try:
            n = int(parts[2])
        except ValueError:
            raise InputError(
                f"{what}: N in LO:HI:N must be a whole number, got {parts[2]!r}"
            ) from None
        if n < 1 or (n > 1 and not hi > lo):
            raise InputError(f"{what}: expected LO < HI and N ≥ 1 in LO:HI:N, got {text!r}")
        return [float(v) for v in np.linspace(lo, hi, n)]
    return [_positive(v, what) for v in text.split(",") if v.strip()] or [_positive("", what)]


def _method_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--method",
        choices=("paper", "exact"),
        default="paper",
        help="static equilibrium: 'paper' (Eq. 18 with V1 + V2 ≈ V2, default) or 'exact'",
    )


@command
def _add_equilibrium(sub):
    p = _common(
        sub.add_parser(
            "equilibrium",
            help="static equilibrium V1, V2, p under the preload (section 4.1)",
            description="Solve Eq. (18) for V2, p from Eq. (16), V1 from Eq. (15); an "
            "[equilibrium] section of the parameter file overrides. --json keys: V1_cc, V2_cc, "
            "p_kPa (absolute).",
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    _method_option(p)
    p.set_defaults(handler=_run_equilibrium)


def _run_equilibrium(args) -> int:
    from .simulate import equilibrium

    eq = equilibrium(_params(args.params), args.method)
    _emit(args, eq.summary(), eq.to_dict())
    return EXIT_OK


@command
def _add_simulate(sub):
    p = _common(
        sub.add_parser(
            "simulate",
            help="periodic steady state at one frequency and amplitude",
            description="Simulate the test rig: x = X sin(2π f t) about the static equilibrium; "
            "print the harmonics of F_T, K, phi_K, Q_i1, Q_i2, p1 min/max and convergence; "
            "write the steady cycle(s) as a timehistory CSV (source: predicted).",
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    p.add_argument("--frequency", required=True, metavar="HZ", help="excitation frequency [Hz]")
    p.add_argument("--amplitude", required=True, metavar="MM", help="stroke amplitude X [mm]")
    p.add_argument("-o", "--output", metavar="TIMEHISTORY.csv", help="write the time history")
    p.add_argument("--plot", metavar="FILE.png", help="draw x/F_T, F_T-x, p1, p1-x (Figs. 6, 8)")
    p.add_argument("--cycles", type=int, default=1, help="steady cycles to write (default 1)")
    p.add_argument("--samples", type=int, default=512, help="samples per cycle (default 512)")
    p.add_argument("--harmonics", type=int, default=5, help="harmonics M (default 5)")
    _method_option(p)
    p.set_defaults(handler=_run_simulate)


def _run_simulate(args) -> int:
    from .datasets.timehistory import write_timehistory
    from .simulate import steady_state

    f = _positive(args.frequency, "--frequency")
    x_mm = _positive(args.amplitude, "--amplitude")
    if args.cycles < 1 or args.samples < 16 or not 1 <= args.harmonics <= 50:
        raise InputError("--cycles ≥ 1, --samples ≥ 16 and 1 ≤ --harmonics ≤ 50 are required")
    params = _params(args.params)
    ss = steady_state(
        params, f, x_mm * 1e-3, harmonics=args.harmonics, samples_per_cycle=args.samples,
        equilibrium_method=args.method,
    )  # fmt: skip
    data = ss.to_dict()
    if args.output:
        th = ss.to_timehistory(cycles=args.cycles)
        data["output"] = str(write_timehistory(args.output, th))
        _note(f"wrote {data['output']}")
    if args.plot:
        data["plot"] = str(ss.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, ss.summary(), data)
    return EXIT_OK if ss.converged else EXIT_FAILED


@command
def _add_sweep(sub):
    p = _common(
        sub.add_parser(
            "sweep",
            help="K and phi_K over a frequency-amplitude map (Figs. 9-10)",
            description="Steady states over frequencies x amplitudes; write the sweep CSV and "
            "plot K(f), phi_K(f) per amplitude. Several PARAMS, or --compare-codes, overlay "
            "parameter sets (channel codes) on one figure.",
        )
    )
    p.add_argument("params", nargs="+", metavar="PARAMS", help="parameter files or built-in names")
    p.add_argument("--frequency", required=True, metavar="LO:HI:N", help="frequencies [Hz]")
    p.add_argument("--amplitude", required=True, metavar="LO:HI:N", help="amplitudes X [mm]")
    p.add_argument(
        "-o",
        "--output",
        metavar="SWEEP.csv",
        help="write the sweep CSV (several sets: one file each, NAME appended)",
    )
    p.add_argument("--plot", metavar="FILE.png", help="draw K(f) and phi_K(f)")
    p.add_argument(
        "--compare-codes",
        action="store_true",
        help="also run the paper's channel codes N and A (built-in sets) for overlay",
    )
    _method_option(p)
    p.set_defaults(handler=_run_sweep)  # fmt: skip


def _run_sweep(args) -> int:
    import sys
    from pathlib import Path

    from .datasets import BUILTIN_SETS
    from .simulate import plot_sweeps, sweep

    freqs = _range(args.frequency, "--frequency")
    amps = [a * 1e-3 for a in _range(args.amplitude, "--amplitude")]
    sources = list(args.params)
    if args.compare_codes:
        sources += [name for name in BUILTIN_SETS if name not in sources]
    sets = [_params(src) for src in sources]
    progress = sys.stderr.isatty() and not args.json
    results = [
        sweep(params, freqs, amps, progress=progress, equilibrium_method=args.method)
        for params in sets
    ]
    data = {"sweeps": [r.to_dict() for r in results]}
    if args.output:
        out = Path(args.output)
        paths = []
        for src, r in zip(sources, results, strict=True):
            if len(results) == 1:
                target = out
            else:
                stem = r.params_name or Path(src).stem
                target = out.with_name(f"{out.stem}-{stem}{out.suffix or '.csv'}")
            paths.append(str(r.to_csv(target)))
            _note(f"wrote {paths[-1]}")
        data["outputs"] = paths
    if args.plot:
        labels = [r.params_name or Path(s).stem for s, r in zip(sources, results, strict=True)]
        data["plot"] = str(plot_sweeps(results, args.plot, labels=labels))
        _note(f"wrote {data['plot']}")
    _emit(args, "\n".join(r.summary() for r in results), data)
    return EXIT_OK if all(r.converged.all() for r in results) else EXIT_FAILED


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
