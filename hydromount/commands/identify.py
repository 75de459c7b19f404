"""Commands of the identify work: fit compliance, fit track, fit rubber, build, fit dynamic."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import InputError
from .common import (
    EXIT_OK,
    _common,
    _distinct_files,
    _emit,
    _note,
    _params,
    command,
    fit_command,
    named_after_file,
)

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
    from ..datasets.compliance import CHAMBERS, read_compliance
    from ..identify.compliance import fit_compliance, parse_exponents

    exponents = parse_exponents(args.exponents) if args.exponents is not None else None
    data = [read_compliance(path) for path in _distinct_files(args.csv)]
    fits = [
        fit_compliance(group, exponents, args.confidence, solver=args.solver)
        for group in ([d for d in data if d.chamber == c] for c in CHAMBERS)
        if group
    ]
    if args.output:
        from ..datasets.paramfile import write_toml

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
        from ..reports.compliance_plot import plot_compliance

        plot_compliance(fits, args.plot)
        _note(f"wrote {args.plot}")
    text = "\n\n".join(fit.summary() for fit in fits)
    payload = fits[0].to_dict() if len(fits) == 1 else [fit.to_dict() for fit in fits]
    _emit(args, text, payload)
    return EXIT_OK


# ---- fit track, fit rubber, build (identify-track)
def _write_fragment(args: argparse.Namespace, fragment: dict) -> None:
    if args.output:
        from ..datasets.paramfile import write_toml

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
    from ..datasets.track import read_track
    from ..identify.track import fit_track, summarize

    fits = fit_track(
        [read_track(f) for f in _distinct_files(args.csv)],
        law=args.law,
        weights=args.weights,
        confidence=args.confidence,
    )
    _emit(args, summarize(fits), [f.to_dict() for f in fits])
    if args.plot:
        from ..reports.track_plot import plot_track_fits

        _note(f"wrote {plot_track_fits(fits, args.plot)}")
    if args.output:
        from ..identify.fragments import track_fragment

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
    from ..datasets.rubber import read_rubber
    from ..identify.rubber import fit_rubber

    fit = fit_rubber(read_rubber(args.csv))
    if args.output:
        from ..identify.fragments import rubber_fragment

        _write_fragment(args, rubber_fragment(fit))
    if args.plot:
        from ..reports.rubber_plot import plot_rubber_fit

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
    from ..datasets.paramfile import save_params
    from ..identify.build import build_params

    if args.name is not None:  # it labels every file made from the set: one line of text
        from ..datasets.text import check_name

        check_name(args.name, "--name")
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
    out = save_params(named_after_file(params, args.output), args.output)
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
    from ..datasets.paramfile import save_params
    from ..identify.dynamic import fit_dynamic, parse_bounds, parse_noise

    def progress(n: int, cost: float) -> None:
        print(f"\r  evaluation {n}, weighted cost {cost:.6g}   ", end="", file=sys.stderr)

    tty = sys.stderr.isatty() and not args.json
    base = _params(args.params)
    fit = fit_dynamic(
        base, _distinct_files(args.measured), args.free.split(","), parse_bounds(args.bounds),
        parse_noise(args.noise), args.confidence, progress if tty else None,
    )  # fmt: skip
    if tty:
        print(file=sys.stderr)
    data = fit.to_dict()
    if args.output:
        fitted = named_after_file(fit.to_params(), args.output, base)  # not the base's name
        data["output"] = str(save_params(fitted, args.output))
        _note(f"wrote {data['output']}")
    if args.plot:
        data["plot"] = str(fit.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, fit.summary(), data)
    return EXIT_OK
