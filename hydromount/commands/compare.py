"""Commands of the compare and report work: compare, report, demo."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ..errors import InputError
from .common import (
    EXIT_FAILED,
    EXIT_OK,
    _common,
    _emit,
    _note,
    command,
)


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
                "shape. Two sweep CSVs compare K and phi_K per point. A drive record "
                "('# excitation: drive'): the time-domain scores after --skip and the H1 "
                "frequency response K(f) = S_xF/S_xx of both with the measured coherence "
                "(frf_K_error_percent, frf_phi_error_deg, frf_band_Hz). See docs/scores.md "
                "and docs/time-domain.md."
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
    p.add_argument(
        "--allow-gaps",
        action="store_true",
        help="score records with gaps or uneven sampling (an interval over 2 median intervals, "
        "or under half of one) instead of refusing them; the gaps are listed in the scores",
    )
    p.add_argument(
        "--allow-partial",
        action="store_true",
        help="two sweep CSVs on different grids: score the measured points the predicted grid "
        "covers and count the others (default: refuse, naming them)",
    )
    p.add_argument(
        "--skip",
        type=float,
        default=None,
        metavar="S",
        help="a drive record: the start left out of every score (default 0.1 s)",
    )
    p.add_argument("--segment", type=float, default=None, metavar="S",
                   help="a drive record: the FRF's Welch segment, Hann windows with 50 %% "
                   "overlap (default 1 s)")  # fmt: skip
    p.set_defaults(handler=_run_compare)


def _run_compare(args: argparse.Namespace) -> int:
    from ..compare import compare

    for name in ("skip", "segment"):
        v = getattr(args, name)
        if v is not None and not (np.isfinite(v) and (v >= 0 if name == "skip" else v > 0)):
            raise InputError(f"--{name} {v:g}: expected a time "
                             f"{'>= 0' if name == 'skip' else '> 0'} s")  # fmt: skip
    result = compare(
        args.measured, args.predicted, keep_mean=args.keep_mean, allow_gaps=args.allow_gaps,
        allow_partial=args.allow_partial, skip_s=args.skip, segment_s=args.segment,
    )  # fmt: skip
    left = result.to_dict().get("points_left_out", [])
    if left:
        compared = result.to_dict()["points_compared"]
        _note(
            f"note: {len(left)} of {len(left) + compared} measured points not compared "
            f"(--allow-partial; listed in points_left_out), the first: "
            f"{left[0]['frequency_hz']:g} Hz, {left[0]['amplitude_mm']:g} mm, {left[0]['reason']}"
        )
    for g in result.to_dict().get("gaps", []):
        _note(
            f"gap in the {g['record']} record: {g['interval_s'] * 1e3:.4g} ms "
            f"({g['intervals']:.3g} sample intervals) after t = {g['t_s']:.6g} s"
        )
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
                "DIR/index.html (one self-contained page), DIR/scores.csv and DIR/report.pdf; "
                "--junit FILE.xml also writes JUnit XML for a CI server (one testcase per case). "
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
    p.add_argument(
        "--junit",
        metavar="FILE.xml",
        help="also write JUnit XML: one testcase per case, <failure> with the failed "
        "thresholds, <error> for a case that could not run",
    )
    p.add_argument(
        "--scheduler", metavar="local|ADDRESS",
        help="run the cases as Dask tasks: 'local' (a LocalCluster of --jobs workers, or all "
             "cores) or a scheduler address tcp://HOST:8786 (docs/study.md)",
    )  # fmt: skip
    p.add_argument(
        "--allow-outside",
        action="store_true",
        help="let cases read files outside the manifest's folder (default: a measured or params "
        "path that leaves it, by '..', an absolute path or a symbolic link, is an error)",
    )
    p.add_argument(
        "--format", choices=("csv", "xlsx"), default="csv",
        help="xlsx: also write the score tables as workbooks, DIR/scores.xlsx and "
             "DIR/scores-all.xlsx (the CSVs are always written)",
    )  # fmt: skip
    p.set_defaults(handler=_run_report)


def _progress_bar(total: int, desc: str):
    """A tqdm bar on a terminal, none when stderr is piped."""
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="case", disable=not sys.stderr.isatty())


def _run_report(args: argparse.Namespace) -> int:
    from ..datasets.manifest import read_manifest
    from ..reports.batch import run_report

    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}")
    manifest = read_manifest(args.manifest, allow_outside=args.allow_outside)
    if args.junit:  # a JUnit path that cannot be written fails before the cases run
        from ..reports.junit import check_junit_path

        check_junit_path(args.junit)
    workers = _check_scheduler(args)
    with _progress_bar(len(manifest.cases), "cases") as bar:
        result = run_report(args.manifest, args.output, jobs=args.jobs, progress=bar.update,
                            scheduler=args.scheduler, workers=workers,
                            allow_outside=args.allow_outside,
                            xlsx=args.format == "xlsx")  # fmt: skip
    data, text = result.to_dict(), result.summary()
    if args.junit:
        from ..reports.junit import write_junit

        data["junit_xml"] = str(write_junit(args.junit, result))
        text += f"\n  {'JUnit XML:':<19s} {args.junit}"
    _emit(args, text, data)
    return EXIT_FAILED if result.any_failed else EXIT_OK


def _check_scheduler(args: argparse.Namespace) -> int | None:
    """--scheduler checked; the LocalCluster's size is --jobs when given."""
    from ..execute import check_scheduler
    from .study import _note_cap, _quiet_dask

    check_scheduler(args.scheduler)
    _note_cap(args.jobs, "--jobs", args.scheduler)
    _quiet_dask()
    return args.jobs if args.scheduler == "local" and args.jobs > 1 else None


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
    from ..reports.demo import run_demo

    result = run_demo(args.output, jobs=max(1, args.jobs), progress=_note)
    _emit(args, result.summary(), result.to_dict())
    return EXIT_OK
