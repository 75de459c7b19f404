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
        default="qr",
        help="where the standard errors come from: the QR factor of the scaled power basis "
        "(default; s^2 (A^T A)^-1 without forming A^T A) or lmfit's covariance (the same "
        "numbers to 7 digits, checked in the tests; importing lmfit costs 1.5-2.5 s)",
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

        plot_compliance(fits, args.plot)
        _note(f"wrote {args.plot}")
    text = "\n\n".join(fit.summary() for fit in fits)
    payload = fits[0].to_dict() if len(fits) == 1 else [fit.to_dict() for fit in fits]
    _emit(args, text, payload)
    return EXIT_OK


# ---- fit track, fit rubber, build (identify-track)
def _write_fragment(args: argparse.Namespace, fragment: dict) -> None:
    if args.output:
        from .datasets.paramfile import write_toml

        _note(f"wrote {write_toml(fragment, args.output)}")


@fit_command
def _add_fit_track(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "track",
            help="fit inertia-track Δp–q laws (Table 1) and C_du (Eq. 17)",
            description=(
                "Fit a pressure-drop law to steady-flow tests of inertia-track paths, one fit "
                "per channel and path over all files given; readings outside their flowmeter's "
                "range are left out and reported."
            ),
        )
    )
    p.add_argument("csv", nargs="+", metavar="CSV", help="track CSV files")
    p.add_argument(
        "--law",
        choices=("quadratic", "power", "linear-quadratic"),
        default="quadratic",
        help="Δp = k q|q| (default, Table 1), k |q|^n, or a q + b q|q|",
    )
    p.add_argument(
        "--weights",
        choices=("none", "relative"),
        default="none",
        help="relative: weight residuals by 1/Δp so high-q readings do not dominate",
    )
    p.add_argument("--confidence", type=float, metavar="LEVEL", help="e.g. 0.95: intervals")
    p.add_argument("-o", "--output", metavar="FILE.toml", help="write the track fragment")
    p.add_argument("--plot", metavar="FILE.png", help="write Δp–q and residual plots")
    p.set_defaults(handler=_run_fit_track)


def _run_fit_track(args: argparse.Namespace) -> int:
    from .datasets.track import read_track
    from .identify.track import fit_track, summarize

    fits = fit_track(
        [read_track(f) for f in args.csv],
        law=args.law,
        weights=args.weights,
        confidence=args.confidence,
    )
    _emit(args, summarize(fits), [f.to_dict() for f in fits])
    if args.plot:
        from .reports.track_plot import plot_track_fits

        _note(f"wrote {plot_track_fits(fits, args.plot)}")
    if args.output:
        from .identify.fragments import track_fragment

        _write_fragment(args, track_fragment(fits))
    return EXIT_OK


@fit_command
def _add_fit_rubber(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "rubber",
            help="read a rubber test into a k_r(f), b_r(f) table",
            description=(
                "Read a top-element (no fluid) dynamic test, k_r and b_r or K and phi against "
                "frequency, into the frequency table the simulator interpolates."
            ),
        )
    )
    p.add_argument("csv", metavar="CSV", help="rubber CSV file")
    p.add_argument("-o", "--output", metavar="FILE.toml", help="write the rubber fragment")
    p.add_argument("--plot", metavar="FILE.png", help="write k_r, b_r against frequency")
    p.set_defaults(handler=_run_fit_rubber)


def _run_fit_rubber(args: argparse.Namespace) -> int:
    from .datasets.rubber import read_rubber
    from .identify.rubber import fit_rubber

    fit = fit_rubber(read_rubber(args.csv))
    if args.output:
        from .identify.fragments import rubber_fragment

        _write_fragment(args, rubber_fragment(fit))
    if args.plot:
        from .reports.rubber_plot import plot_rubber_fit

        _note(f"wrote {plot_rubber_fit(fit, args.plot)}")
    _emit(args, fit.summary(), fit.to_dict())
    return EXIT_OK


@command
def _add_build(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "build",
            help="join fit fragments into one parameter file",
            description=(
                "Join the fragments written by 'fit compliance', 'fit track' and 'fit rubber' "
                "into one parameter file. What the bench cannot give (trapped air, piston area, "
                "rubber without a rubber test, preload, p_atm) defaults to the paper's set "
                "kim-singh-1993-N; each default used is recorded in [provenance]."
            ),
        )
    )
    p.add_argument("--upper", required=True, metavar="U.toml", help="upper-chamber fragment")
    p.add_argument("--lower", required=True, metavar="L.toml", help="lower-chamber fragment")
    p.add_argument("--track", required=True, metavar="T.toml", help="track fragment")
    p.add_argument("--rubber", metavar="R.toml", help="rubber fragment")
    p.add_argument("--preload", type=float, metavar="N", help="static load F̄ [N] (negative)")
    p.add_argument("--p-atm", type=float, metavar="KPA", help="barometer [kPa]")
    p.add_argument("--trapped-air", type=float, metavar="CC", help="trapped air V̄_air [cc]")
    p.add_argument("--piston-area", type=float, metavar="M2", help="piston area A_p [m^2]")
    p.add_argument("--name", help="name of the parameter set")
    p.add_argument("-o", "--output", required=True, metavar="MOUNT.toml", help="output file")
    p.set_defaults(handler=_run_build)


def _run_build(args: argparse.Namespace) -> int:
    from .datasets.paramfile import save_params
    from .identify.build import build_params

    params = build_params(
        args.upper,
        args.lower,
        args.track,
        args.rubber,
        preload_N=args.preload,
        p_atm_kPa=args.p_atm,
        trapped_air_cc=args.trapped_air,
        piston_area_m2=args.piston_area,
        name=args.name,
    )
    out = save_params(params, args.output)
    defaults = params.provenance.get("defaults", {})
    lines = [
        f"wrote {out} (schema hydromount/1)",
        f"  upper chamber  exponents {list(params.upper_chamber.exponents)}, "
        f"V̄_air {params.upper_chamber.trapped_air_cc:g} cc",
        f"  lower chamber  exponents {list(params.lower_chamber.exponents)}",
        "  track paths    "
        + ", ".join(
            f"{t.name} ({t.law}, C_du {_cdu(t.discharge_coefficient)})" for t in params.track
        ),
        f"  rubber         A_p {params.rubber.piston_area_m2:g} m², "
        + (
            "constant k_r, b_r"
            if params.rubber.frequency_Hz is None
            else f"table of {len(params.rubber.frequency_Hz)} frequencies"
        ),
        f"  operating      F̄ {params.operating.preload_N:g} N, "
        f"p_atm {params.operating.p_atm_kPa:g} kPa",
        f"  defaults from {params.provenance['defaults_from']}: "
        + (", ".join(f"{k} = {v['value']}" for k, v in defaults.items()) or "none"),
    ]
    _emit(args, "\n".join(lines), {"file": str(out), "defaults": defaults, **params.to_dict()})
    return EXIT_OK


def _cdu(value: float | None) -> str:
    return "not given" if value is None else f"{value:.3f}"


# ---- fit dynamic (identify-dynamic; see hydromount/identify/dynamic)
_FIT_DYNAMIC_EPILOG = """\
NAME is a dotted path to a numeric entry of the parameter file, e.g.
upper_chamber.trapped_air_cc, rubber.damping_N_s_m, rubber.stiffness_N_m,
track.paths.0.length_cm; an unknown NAME is an error that lists the valid ones.

The residuals are the comparator's ('hydromount compare'): F_T without its mean and p1 at the
measured samples' phase of x, K (relative) and phi_K per measured spectrum point. Each signal
of each test is weighted by its measured range (K by 1 %, phi_K by 0.5 deg) or by --noise, then
re-weighted by the noise its residuals show. Standard errors use the given noise where given,
else that residual noise (see docs/dynamic-identification.md). --confidence adds 1 and 2 sigma
intervals by lmfit.conf_interval (profile of chi-square, F-test; slow).

Exit codes: 0 success, 2 bad input or usage."""


@fit_command
def _add_fit_dynamic(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "dynamic",
            help="fit parameters (V̄_air, b_r, k_r, ...) to measured time histories and spectra",
            description=(
                "Fit free entries of a parameter set to measured timehistory CSVs (F_T, p1) "
                "and measured sweep CSVs (K, phi_K), mixed freely, by weighted least squares "
                "(lmfit); print values with standard errors, correlations and the comparator's "
                "scores before and after; write the fitted parameter file with its provenance."
            ),
            epilog=_FIT_DYNAMIC_EPILOG,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    p.add_argument("measured", nargs="+", metavar="MEASURED", help="timehistory / sweep CSVs")
    p.add_argument("--free", required=True, metavar="NAME[,NAME...]", help="entries to fit")
    p.add_argument(
        "--bounds", action="append", metavar="NAME=LO:HI", help="bounds (repeatable; LO or HI "
        "may be empty)"
    )  # fmt: skip
    p.add_argument("--noise", metavar="F_T=N,p1=KPA", help="sensor noise (also K=%%, phi_K=deg)")
    p.add_argument("--confidence", action="store_true", help="also lmfit.conf_interval (slow)")
    p.add_argument("-o", "--output", metavar="FITTED.toml", help="write the fitted parameters")
    p.add_argument("--plot", metavar="FILE.png", help="measured, initial, fitted F_T-x loops")
    p.set_defaults(handler=_run_fit_dynamic)


def _run_fit_dynamic(args: argparse.Namespace) -> int:
    from .datasets.paramfile import save_params
    from .identify.dynamic import fit_dynamic, parse_bounds, parse_noise

    def progress(n: int, cost: float) -> None:
        print(f"\r  evaluation {n}, weighted cost {cost:.6g}   ", end="", file=sys.stderr)

    tty = sys.stderr.isatty() and not args.json
    fit = fit_dynamic(
        _params(args.params), args.measured, args.free.split(","), parse_bounds(args.bounds),
        parse_noise(args.noise), args.confidence, progress if tty else None,
    )  # fmt: skip
    if tty:
        print(file=sys.stderr)
    data = fit.to_dict()
    if args.output:
        data["output"] = str(save_params(fit.to_params(), args.output))
        _note(f"wrote {data['output']}")
    if args.plot:
        data["plot"] = str(fit.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, fit.summary(), data)
    return EXIT_OK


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
    _uncertainty_options(p)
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
    if args.uncertainty:
        return _run_sweep_uncertainty(args, sets, freqs, amps)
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


def _uncertainty_options(p: argparse.ArgumentParser) -> None:
    """``sweep --uncertainty [--samples N] [--seed S]`` (identify-dynamic)."""
    p.add_argument(
        "--uncertainty",
        action="store_true",
        help="propagate the covariance recorded in the parameter file (dynamic fit, bench "
        "fits) into 1-sigma bands of K and phi_K (columns K_std, phi_K_std; one PARAMS)",
    )
    p.add_argument(
        "--samples", type=int, default=0, metavar="N",
        help="with --uncertainty: also a Monte-Carlo check of N draws (K_std_mc, phi_K_std_mc)",
    )  # fmt: skip
    p.add_argument("--seed", type=int, default=0, help="seed of the Monte-Carlo draws (0)")


def _run_sweep_uncertainty(args, sets, freqs, amps) -> int:
    from .simulate.uncertainty import sweep_uncertainty

    if len(sets) != 1:
        raise InputError("--uncertainty takes one parameter set (no --compare-codes)")
    if args.samples < 0:
        raise InputError(f"--samples must be 0 or more, got {args.samples}")
    band = sweep_uncertainty(
        sets[0], freqs, amps, samples=args.samples, seed=args.seed,
        equilibrium_method=args.method,
    )  # fmt: skip
    data = {"sweeps": [band.nominal.to_dict()], "uncertainty": band.to_dict()}
    if args.output:
        data["outputs"] = [str(band.to_csv(args.output))]
        _note(f"wrote {data['outputs'][0]}")
    if args.plot:
        data["plot"] = str(band.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, band.nominal.summary() + "\n" + band.summary(), data)
    return EXIT_OK if band.nominal.converged.all() else EXIT_FAILED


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
        result.plot(args.plot)
        _note(f"figure written to {args.plot}")
    _emit(args, result.summary(), result.to_dict())
    return EXIT_OK


@command
def _add_report(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "report",
            help="run a batch validation and write the HTML/PDF report",
            description=(
                "Run every case of a manifest (a measured time history or sweep against a "
                "parameter file or built-in set, with pass/fail thresholds), and write "
                "DIR/index.html (one self-contained page), DIR/scores.csv and DIR/report.pdf. "
                "Exit code 1 when any case fails its thresholds or errors. The manifest format "
                "is in docs/formats.md."
            ),
        )
    )
    p.add_argument("manifest", metavar="MANIFEST.toml", help="the report manifest")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="folder to write into")
    p.add_argument(
        "--jobs", type=int, default=1, metavar="N", help="parallel worker processes (default 1)"
    )
    p.set_defaults(handler=_run_report)


def _progress_bar(total: int, desc: str):
    """A tqdm bar on a terminal, none when stderr is piped."""
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="case", disable=not sys.stderr.isatty())


def _run_report(args: argparse.Namespace) -> int:
    from .datasets.manifest import read_manifest
    from .reports.batch import run_report

    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}")
    manifest = read_manifest(args.manifest)
    with _progress_bar(len(manifest.cases), "cases") as bar:
        result = run_report(args.manifest, args.output, jobs=args.jobs, progress=bar.update)
    _emit(args, result.summary(), result.to_dict())
    return EXIT_FAILED if result.any_failed else EXIT_OK


@command
def _add_demo(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "demo",
            help="run the whole line on the shipped synthetic data and write a report",
            description=(
                "Fit the shipped synthetic bench CSVs (chamber compliance, track, rubber), build "
                "the mount, sweep it, compare it with the shipped synthetic measured time "
                "histories and write the validation report. Prints where the report is."
            ),
        )
    )
    p.add_argument(
        "-o", "--output", metavar="DIR", default="reports/demo", help="default reports/demo"
    )
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="parallel processes (2)")
    p.set_defaults(handler=_run_demo)


def _run_demo(args: argparse.Namespace) -> int:
    from .reports.demo import run_demo

    result = run_demo(args.output, jobs=max(1, args.jobs), progress=_note)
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
