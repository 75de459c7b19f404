"""Commands of the study work: study (design variants over maps) and tune (design targets)."""

from __future__ import annotations

import argparse
import sys

from ..errors import InputError
from .common import EXIT_FAILED, EXIT_OK, _common, _emit, _note, _params, command


def _scheduler_options(p: argparse.ArgumentParser, workers_help: str) -> None:
    p.add_argument(
        "--scheduler", metavar="local|ADDRESS",
        help="run the tasks on Dask: 'local' starts a LocalCluster on this machine; an address "
             "(tcp://HOST:8786) uses an existing cluster whose workers have hydromount installed",
    )  # fmt: skip
    p.add_argument("--workers", type=int, metavar="N", help=workers_help)


def _quiet_dask() -> None:
    """Dask's own log lines (worker restarts, ports) are not the user's business."""
    import logging

    for name in ("distributed", "distributed.nanny", "distributed.scheduler"):
        logging.getLogger(name).setLevel(logging.ERROR)


@command
def _add_study(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "study",
            help="run design variants over a frequency × amplitude map (Dask-ready)",
            description=(
                "Sweep every variant of STUDY.toml (a full factorial over [[vary]] values "
                "and/or a seeded Latin hypercube over [sample] ranges of dotted parameter "
                "names) over its [grid], one task per variant, and write DIR/results.parquet, "
                "DIR/results.csv (one row per variant × point), DIR/study.toml (what ran) and "
                "DIR/study.png. Each variant is saved as it finishes: a rerun into the same DIR "
                "skips the variants done. The format is in docs/study.md."
            ),
        )
    )
    p.add_argument("study", metavar="STUDY.toml", help="the study file")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="folder to write into")
    _scheduler_options(
        p,
        "worker processes (local pool, or the LocalCluster's size; "
        "default 1 without --scheduler, all cores with --scheduler local)",
    )
    p.add_argument("--no-figure", action="store_true", help="do not write DIR/study.png")
    p.set_defaults(handler=_run_study)


def _run_study(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from ..execute import check_scheduler
    from ..study import read_study, run_study

    check_scheduler(args.scheduler, args.workers)
    _note_cap(args.workers, "--workers", args.scheduler)
    spec = read_study(args.study)
    _quiet_dask()
    jobs = args.workers if args.scheduler is None and args.workers else 1
    with tqdm(total=len(spec.variants), desc="variants", unit="variant",
              disable=not sys.stderr.isatty()) as bar:  # fmt: skip
        result = run_study(spec, args.output, scheduler=args.scheduler, workers=args.workers,
                           jobs=jobs, progress=bar.update, figure=not args.no_figure)  # fmt: skip
    _emit(args, result.summary(), result.to_dict())
    return EXIT_OK


def _note_cap(n: int | None, option: str, scheduler) -> None:
    """Say when a local pool or cluster will run fewer workers than asked (the cores)."""
    from ..execute import capped_workers

    if n is not None and scheduler in (None, "local"):
        note = capped_workers(n, option)[1]
        if note:
            _note(note)


@command
def _add_tune(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "tune",
            help="find design values that meet targets (peak loss frequency, K at a frequency)",
            description=(
                "Bounded least squares (lmfit) on the free dotted names so that the mount "
                "meets the targets: peak_loss_frequency_Hz, peak_loss_deg, K_at_<F>Hz [N/mm], "
                "phi_K_at_<F>Hz [deg], all at the amplitude --amplitude. Prints each target "
                "wanted and achieved, and the sensitivity of each target to each free name. "
                "Exit code 1 when a target is missed by more than --tolerance."
            ),
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    p.add_argument("--free", required=True, metavar="NAME[,NAME...]",
                   help="dotted names to change (track.paths.0.length_cm)")  # fmt: skip
    p.add_argument("--target", action="append", required=True, metavar="NAME=VALUE",
                   help="a design target (repeat the option for more)")  # fmt: skip
    p.add_argument(
        "--amplitude",
        type=float,
        default=1.0,
        metavar="MM",
        help="stroke amplitude X of the targets [mm] (default 1, the paper's Fig. 10)",
    )
    p.add_argument("--bounds", action="append", metavar="NAME=LO:HI",
                   help="range of a free name (default start/5 to 5 x start)")  # fmt: skip
    p.add_argument(
        "--search",
        default="1:50",
        metavar="LO:HI",
        help="frequency range of the peak search [Hz] (default 1:50)",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        default=1.0,
        metavar="PCT",
        help="a target is met within this many percent (default 1)",
    )
    p.add_argument("-o", "--output", metavar="TUNED.toml", help="write the tuned parameter file")
    p.set_defaults(handler=_run_tune)


def _pair(text: str, what: str) -> tuple[float, float]:
    lo_t, colon, hi_t = text.partition(":")
    try:
        lo, hi = float(lo_t), float(hi_t)
    except ValueError:
        raise InputError(f"{what}: expected LO:HI, got {text!r}") from None
    if not colon or not lo < hi:
        raise InputError(f"{what}: expected LO:HI with LO < HI, got {text!r}")
    return lo, hi


def _run_tune(args: argparse.Namespace) -> int:
    from ..datasets import save_params
    from ..grid import AMPLITUDE_MM, FREQUENCY_HZ, one_value
    from ..study import parse_target, tune

    targets = [parse_target(t) for t in args.target]
    for t in targets:  # a frequency target or a target's frequency must be a plausible one
        if t.frequency_hz is not None:
            one_value(t.frequency_hz, f"--target {t.name}", FREQUENCY_HZ)
        elif t.name == "peak_loss_frequency_Hz":
            one_value(t.value, f"--target {t.name}", FREQUENCY_HZ)
    one_value(args.amplitude, "--amplitude", AMPLITUDE_MM)
    search = _pair(args.search, "--search")
    for v in search:
        one_value(v, "--search", FREQUENCY_HZ)
    params = _params(args.params)
    bounds = {}
    for item in args.bounds or ():
        name, eq, rng = item.partition("=")
        if not eq:
            raise InputError(f"--bounds: expected NAME=LO:HI, got {item!r}")
        bounds[name.strip()] = _pair(rng, f"--bounds {name.strip()}")
    result = tune(params, args.free.split(","), targets, amplitude_m=args.amplitude * 1e-3,
                  bounds=bounds, search_hz=search,
                  tolerance_percent=args.tolerance)  # fmt: skip
    if args.output:
        from ..execute import atomic_path
        from .common import named_after_file

        with atomic_path(args.output) as tmp:
            save_params(named_after_file(result.tuned_params(), args.output, params), tmp)
        _note(f"tuned parameter file written to {args.output}")
    _emit(args, result.summary(), result.to_dict())
    return EXIT_OK if all(result.met) else EXIT_FAILED
