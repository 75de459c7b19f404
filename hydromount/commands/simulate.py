"""Commands of the simulate work: equilibrium, simulate, sweep."""

from __future__ import annotations

import argparse
import sys

from ..errors import InputError
from .cavitation import add_vapour_pressure_option, note_steady, note_sweeps
from .common import (
    EXIT_FAILED,
    EXIT_OK,
    _common,
    _emit,
    _note,
    _params,
    command,
)


# --------------------------------------------------------------------------- simulate
# (owned by the simulate work: equilibrium, simulate, sweep)
def _map(frequency: str, amplitude: str) -> tuple[list[float], list[float]]:
    """``--frequency`` [Hz] and ``--amplitude`` [mm] of a map: plausible values, and a map
    of at most :data:`~hydromount.grid.MAX_MAP_POINTS` points (refused up front with its
    estimated time and memory).  Returns the frequencies [Hz] and amplitudes [m]."""
    from ..grid import AMPLITUDE_MM, FREQUENCY_HZ, check_points, grid_values

    freqs = grid_values(frequency, "--frequency", FREQUENCY_HZ)
    amps = grid_values(amplitude, "--amplitude", AMPLITUDE_MM)
    check_points(freqs.size * amps.size, f"--frequency {frequency} × --amplitude {amplitude}")
    return freqs.tolist(), (amps * 1e-3).tolist()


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
    from ..simulate import equilibrium

    eq = equilibrium(_params(args.params), args.method)
    _emit(args, eq.summary(), eq.to_dict())
    return EXIT_OK


@command
def _add_simulate(sub):
    p = _common(
        sub.add_parser(
            "simulate",
            help="periodic steady state at one frequency and amplitude, or any drive x(t)",
            description="Simulate the test rig: x = X sin(2π f t) about the static equilibrium; "
            "print the harmonics of F_T, K, phi_K, Q_i1, Q_i2, p1 min/max and convergence; "
            "write the steady cycle(s) as a timehistory CSV (source: predicted). With --drive "
            "DRIVE.csv (a timehistory record, '# excitation: drive', e.g. from 'hydromount "
            "drive'): the model from its static state driven by the record's x(t) (a cubic "
            "spline between samples; a rubber table is its Maxwell branches), every "
            "timehistory column written at the drive's own sample times.",
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    p.add_argument("--frequency", metavar="HZ", help="excitation frequency [Hz]")
    p.add_argument("--amplitude", metavar="MM", help="stroke amplitude X [mm]")
    p.add_argument("--drive", metavar="DRIVE.csv",
                   help="a drive record x(t) (timehistory; any excitation): simulate it instead "
                   "of a sine")  # fmt: skip
    p.add_argument("-o", "--output", metavar="TIMEHISTORY.csv", help="write the time history")
    p.add_argument("--plot", metavar="FILE.png", help="draw x/F_T, F_T-x, p1, p1-x (Figs. 6, 8)")
    p.add_argument("--cycles", type=int, default=1, help="steady cycles to write (default 1)")
    p.add_argument("--samples", type=int, default=512, help="samples per cycle (default 512)")
    p.add_argument("--harmonics", type=int, default=5, help="harmonics M (default 5)")
    _method_option(p)
    add_vapour_pressure_option(p)
    p.set_defaults(handler=_run_simulate)


def _run_simulate(args) -> int:
    from ..datasets.timehistory import write_timehistory
    from ..grid import AMPLITUDE_MM, FREQUENCY_HZ, one_value
    from ..simulate import steady_state

    if args.drive is not None:
        if args.frequency is not None or args.amplitude is not None:
            raise InputError("--drive takes x(t) from its file: give it without --frequency "
                             "and --amplitude")  # fmt: skip
        return _run_drive(args)
    if args.frequency is None or args.amplitude is None:
        raise InputError("simulate needs --frequency and --amplitude (a sine), or --drive "
                         "DRIVE.csv")  # fmt: skip

    f = one_value(args.frequency, "--frequency", FREQUENCY_HZ)
    x_mm = one_value(args.amplitude, "--amplitude", AMPLITUDE_MM)
    if args.cycles < 1 or args.samples < 16 or not 1 <= args.harmonics <= 50:
        raise InputError("--cycles ≥ 1, --samples ≥ 16 and 1 ≤ --harmonics ≤ 50 are required")
    params = _params(args.params)
    ss = steady_state(
        params, f, x_mm * 1e-3, harmonics=args.harmonics, samples_per_cycle=args.samples,
        equilibrium_method=args.method,
    )  # fmt: skip
    data = ss.to_dict()
    note_steady(args, params, ss, data)
    if args.output:
        th = ss.to_timehistory(cycles=args.cycles)
        data["output"] = str(write_timehistory(args.output, th))
        _note(f"wrote {data['output']}")
    if args.plot:
        data["plot"] = str(ss.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, ss.summary(), data)
    return EXIT_OK if ss.converged else EXIT_FAILED


def _run_drive(args) -> int:
    from ..datasets.timehistory import read_timehistory, write_timehistory
    from ..simulate.drive import simulate_drive

    params = _params(args.params)
    record = read_timehistory(args.drive)
    result = simulate_drive(params, record.t, record.x, equilibrium_method=args.method)
    data = result.to_dict()
    data["drive"] = str(args.drive)
    note_steady(args, params, result, data)
    if args.output:
        th = result.to_timehistory({"drive": str(args.drive)})
        data["output"] = str(write_timehistory(args.output, th))
        _note(f"wrote {data['output']}")
    if args.plot:
        data["plot"] = str(result.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, result.summary(), data)
    return EXIT_OK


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
        help="write the sweep CSV, or a workbook for SWEEP.xlsx (several sets: one file each, "
        "NAME appended)",
    )
    p.add_argument(
        "--format",
        choices=("csv", "xlsx"),
        help="what -o writes: csv, or xlsx (a workbook with the same columns, metadata in its "
        "'metadata' sheet); default from -o's suffix",
    )
    p.add_argument("--plot", metavar="FILE.png", help="draw K(f) and phi_K(f)")
    p.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 if any point is not 'ok' (default: keep the map, flag the points in the "
        "status column, count them on stderr, exit 0)",
    )
    p.add_argument(
        "--compare-codes",
        action="store_true",
        help="also run the paper's channel codes N and A (built-in sets) for overlay",
    )
    _method_option(p)
    add_vapour_pressure_option(p)
    _uncertainty_options(p)
    p.set_defaults(handler=_run_sweep)  # fmt: skip


def _run_sweep(args) -> int:
    from pathlib import Path

    from ..datasets.paramfile import PAPER_SETS
    from ..datasets.workbook import write_in_format
    from ..simulate import plot_sweeps, sweep

    if args.output:  # a bad -o/--format pair is refused before the map runs
        from ..datasets.workbook import check_format

        check_format(args.output, args.format)
    freqs, amps = _map(args.frequency, args.amplitude)
    sources = list(args.params)
    if args.compare_codes:
        sources += [name for name in PAPER_SETS if name not in sources]
    sets = [_params(src) for src in sources]
    if args.uncertainty:
        return _run_sweep_uncertainty(args, sets, freqs, amps)
    progress = sys.stderr.isatty() and not args.json
    results = [
        sweep(params, freqs, amps, progress=progress, equilibrium_method=args.method)
        for params in sets
    ]
    note_sweeps(args, results)
    data = {"sweeps": [r.to_dict() for r in results]}
    if args.output:
        paths = []
        for r, target in zip(results, _sweep_targets(Path(args.output), sources, results),
                             strict=True):  # fmt: skip
            paths.append(str(write_in_format(target, args.format, r.to_csv)))
            _note(f"wrote {paths[-1]}")
        data["outputs"] = paths
    if args.plot:
        labels = [r.params_name or Path(s).stem for s, r in zip(sources, results, strict=True)]
        data["plot"] = str(plot_sweeps(results, args.plot, labels=labels))
        _note(f"wrote {data['plot']}")
    _emit(args, "\n".join(r.summary() for r in results), data)
    from ..datasets.text import escape_control

    for r in results:  # the counts of each status, on stderr (docs/cli.md)
        counts = r.status_counts()
        _note(
            f"sweep of {escape_control(r.params_name or 'mount')}: "
            + ", ".join(f"{n} {k}" for k, n in counts.items())
        )
    all_ok = all(r.status_counts()["ok"] == r.K.size for r in results)
    return EXIT_OK if all_ok or not args.strict else EXIT_FAILED


def _sweep_targets(out, sources: list[str], results: list) -> list:
    """One output path per set: ``out`` itself for one set, else ``STEM-NAME.csv`` each.

    NAME is the set's name (or its file's stem) with anything but letters, digits, ``.``,
    ``_`` and ``-`` replaced by ``_`` (a name cannot put a file elsewhere); two sets of the same
    NAME get their position appended (``-mount-1``, ``-mount-2``), and the note says so, so
    that no map overwrites another.
    """
    import re
    from collections import Counter
    from pathlib import Path

    if len(results) == 1:
        return [out]
    names = [
        re.sub(r"[^A-Za-z0-9._-]", "_", r.params_name or Path(src).stem).strip(".") or "set"
        for src, r in zip(sources, results, strict=True)
    ]
    count = Counter(names)
    twice = sorted(n for n, k in count.items() if k > 1)
    if twice:
        _note(
            "note: several parameter sets are named "
            + ", ".join(f"'{n}'" for n in twice)
            + ": their files get the set's position on the command line appended"
        )
    suffix = out.suffix or ".csv"
    targets = [
        out.with_name(f"{out.stem}-{n}" + (f"-{i + 1}" if count[n] > 1 else "") + suffix)
        for i, n in enumerate(names)
    ]
    if len(set(targets)) < len(targets):  # e.g. sets named 'mount', 'mount' and 'mount-1'
        raise InputError(
            f"-o {out}: the sets' names {names} give the same file name twice; "
            "rename a set (its 'name' key) or sweep them one at a time"
        )
    return targets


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
    from ..simulate.uncertainty import sweep_uncertainty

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
        from ..datasets.workbook import write_in_format

        data["outputs"] = [str(write_in_format(args.output, args.format, band.to_csv))]
        _note(f"wrote {data['outputs'][0]}")
    if args.plot:
        data["plot"] = str(band.plot(args.plot))
        _note(f"wrote {data['plot']}")
    _emit(args, band.nominal.summary() + "\n" + band.summary(), data)
    return EXIT_OK if band.nominal.converged.all() else EXIT_FAILED
