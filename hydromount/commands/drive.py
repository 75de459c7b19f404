"""``hydromount drive sweep|multisine|twotone``: write a rig drive file (docs/formats.md)."""

from __future__ import annotations

import argparse

from ..errors import InputError
from .common import EXIT_OK, _common, _emit, _note, command

_RATE_HELP = "samples per second [Hz] (default 5000); at least 2.5 × the highest frequency"


def _positive(text: str, option: str, unit: str) -> float:
    """A finite positive number given to ``option``, or an InputError naming it."""
    try:
        if "_" in text or not text.isascii():
            raise ValueError(text)  # float() reads '1_0' as 10
        v = float(text)
    except ValueError:
        raise InputError(f"{option}: expected a number [{unit}], got {text!r}") from None
    from ..datasets.drive import check_positive

    return check_positive(v, option, unit)


def _pair(text: str, sep: str, option: str, form: str) -> list[str]:
    parts = [p.strip() for p in text.split(sep)]
    if len(parts) != 2 or not all(parts):
        raise InputError(f"{option}: expected {form}, got {text!r}")
    return parts


def _frequency(text: str, option: str) -> float:
    from ..grid import FREQUENCY_HZ, one_value

    return one_value(text, option, FREQUENCY_HZ)


def _stroke_m(text: str, option: str) -> float:
    from ..grid import AMPLITUDE_MM, one_value

    return one_value(text, option, AMPLITUDE_MM) * 1e-3


def _output(p: argparse.ArgumentParser) -> None:
    p.add_argument("--sample-rate", default="5000", metavar="HZ", help=_RATE_HELP)
    p.add_argument("-o", "--output", required=True, metavar="DRIVE.csv",
                   help="the drive file to write (timehistory, '# excitation: drive')")  # fmt: skip
    p.add_argument("--plot", metavar="FIG.png", help="draw x(t) and its amplitude spectrum")


@command
def _add_drive(sub):
    p = sub.add_parser(
        "drive",
        help="write a rig drive file: a swept sine, a multisine or two tones",
        description="Write a drive x(t) as a timehistory file with '# excitation: drive' "
        "(t and x only), for the rig or for 'simulate --drive'. Print its samples, duration, "
        "rms and peak x and its band. docs/formats.md, 'drive'.",
    )
    kinds = p.add_subparsers(dest="drive_kind", metavar="KIND", required=True)
    s = _common(kinds.add_parser(
        "sweep",
        help="swept sine x = X sin φ(t), exponential (default) or linear",
        description="x = X sin φ(t) from --from to --to in --duration seconds; exponential: "
        "φ(t) = 2π f1 T / ln(f2/f1) (e^((t/T) ln(f2/f1)) − 1), equal time per octave; "
        "--linear: φ(t) = 2π (f1 t + (f2 − f1) t² / 2T). --to below --from sweeps down.",
    ))  # fmt: skip
    s.add_argument("--from", dest="f1", required=True, metavar="HZ", help="start frequency [Hz]")
    s.add_argument("--to", dest="f2", required=True, metavar="HZ", help="end frequency [Hz]")
    s.add_argument("--amplitude", required=True, metavar="MM", help="amplitude X (peak) [mm]")
    s.add_argument("--duration", required=True, metavar="S", help="sweep time T [s]")
    s.add_argument("--linear", action="store_true", help="linear in frequency, not exponential")
    _output(s)
    s.set_defaults(handler=_run_sweep)
    m = _common(kinds.add_parser(
        "multisine",
        help="periodic multisine: N equal lines in a band, Schroeder phases",
        description="N equal-amplitude lines on the grid k/period inside the band (when more "
        "fit: equally spaced, a whole number of grid lines apart, centred), Schroeder phases "
        "φ_k = −π k (k − 1) / N, scaled to the rms over a period, repeated --periods times; "
        "a period must be a whole number of samples.",
    ))  # fmt: skip
    m.add_argument("--band", required=True, metavar="LO:HI", help="band of the lines [Hz]")
    m.add_argument("--lines", required=True, type=int, metavar="N", help="number of lines N")
    m.add_argument("--rms", required=True, metavar="MM", help="rms of x over a period [mm]")
    m.add_argument("--period", required=True, metavar="S", help="period P [s]: lines k/P apart")
    m.add_argument("--periods", type=int, default=1, metavar="K", help="periods (default 1)")
    _output(m)
    m.set_defaults(handler=_run_multisine)
    w = _common(kinds.add_parser(
        "twotone",
        help="two tones x = X1 sin 2πf1t + X2 sin 2πf2t",
        description="A large slow stroke with a small fast one (the composite excitation of "
        "Colgate et al., 1995): x = X1 sin 2πf1t + X2 sin 2πf2t.",
    ))  # fmt: skip
    w.add_argument("--frequency", required=True, metavar="F1,F2", help="the two frequencies [Hz]")
    w.add_argument("--amplitude", required=True, metavar="X1,X2", help="their amplitudes [mm]")
    w.add_argument("--duration", required=True, metavar="S", help="length T [s]")
    _output(w)
    w.set_defaults(handler=_run_twotone)


def _rate(args, highest_hz: float, samples_per_s: float, what_length: str) -> float:
    """``--sample-rate`` checked against the highest frequency and the drive's length."""
    from ..datasets.drive import check_samples

    fs = _positive(args.sample_rate, "--sample-rate", "Hz")
    check_samples(fs, highest_hz, samples_per_s * fs, "--sample-rate", what_length)
    return fs


def _run_sweep(args) -> int:
    from ..datasets.drive import check_duration, sweep_drive

    f1, f2 = _frequency(args.f1, "--from"), _frequency(args.f2, "--to")
    if f1 == f2:
        raise InputError(f"--from and --to are both {f1:g} Hz: a sweep needs two frequencies")
    x_m = _stroke_m(args.amplitude, "--amplitude")
    duration = _positive(args.duration, "--duration", "s")
    fs = _rate(args, max(f1, f2), duration, "--duration")
    check_duration(duration, fs, "--duration")
    d = sweep_drive(f1, f2, x_m, duration, linear=args.linear, sample_rate_hz=fs)
    return _finish(args, "sweep", d, float(d.t[-1]), {})


def _run_multisine(args) -> int:
    from ..datasets.drive import check_period, multisine_drive, multisine_lines

    lo, hi = (_frequency(v, "--band") for v in _pair(args.band, ":", "--band", "LO:HI [Hz]"))
    if not hi > lo:
        raise InputError(f"--band {args.band}: expected LO < HI")
    if args.lines < 1 or args.periods < 1:
        raise InputError(f"--lines and --periods must be ≥ 1, got {args.lines}, {args.periods}")
    rms_m = _stroke_m(args.rms, "--rms")
    period = _positive(args.period, "--period", "s")
    fs = _rate(args, hi, period * args.periods, "--period × --periods")
    check_period(period, fs, "--period", "--sample-rate")
    try:
        multisine_lines((lo, hi), args.lines, period)
    except InputError as exc:
        raise InputError(f"--band {args.band} --lines {args.lines}: {exc}") from None
    d = multisine_drive((lo, hi), args.lines, rms_m, period, args.periods, sample_rate_hz=fs)
    lines = multisine_lines((lo, hi), args.lines, period) / period
    extra = {"lines": args.lines, "lines_Hz": lines.tolist(), "period_s": period,
             "periods": args.periods}  # fmt: skip
    return _finish(args, "multisine", d, len(d.t) / fs, extra)


def _run_twotone(args) -> int:
    from ..datasets.drive import check_duration, twotone_drive

    pair = _pair(args.frequency, ",", "--frequency", "F1,F2 [Hz]")
    f1, f2 = (_frequency(v, "--frequency") for v in pair)
    if f1 == f2:
        raise InputError(f"--frequency {args.frequency}: two tones need two frequencies")
    x1, x2 = (_stroke_m(v, "--amplitude") for v in _pair(args.amplitude, ",", "--amplitude",
                                                          "X1,X2 [mm]"))  # fmt: skip
    duration = _positive(args.duration, "--duration", "s")
    fs = _rate(args, max(f1, f2), duration, "--duration")
    check_duration(duration, fs, "--duration")
    d = twotone_drive((f1, f2), (x1, x2), duration, sample_rate_hz=fs)
    return _finish(args, "twotone", d, float(d.t[-1]), {})


def _finish(args, kind: str, d, duration_s: float, extra: dict) -> int:
    """Write the drive (and its figure), print its summary or JSON."""
    import numpy as np

    from ..datasets.timehistory import write_timehistory

    lo, hi = (float(v) for v in d.metadata["band"].removesuffix(" Hz").split(".."))
    rms_mm = float(np.sqrt(np.mean(d.x**2))) * 1e3
    peak_mm = float(np.max(np.abs(d.x))) * 1e3
    data = {
        "drive": kind,
        "samples": len(d.t),
        "sample_rate_Hz": float(d.sample_rate_hz),
        "duration_s": duration_s,
        "rms_mm": rms_mm,
        "peak_mm": peak_mm,
        "crest_factor": peak_mm / rms_mm,
        "band_Hz": [lo, hi],
        **extra,
        "description": d.metadata["drive"],
    }
    data["output"] = str(write_timehistory(args.output, d))
    _note(f"wrote {data['output']}")
    if args.plot:
        from ..datasets.drive_plot import plot_drive

        data["plot"] = str(plot_drive(d, args.plot))
        _note(f"wrote {data['plot']}")
    text = (
        f"drive {kind}: {len(d.t):,} samples at {data['sample_rate_Hz']:g} Hz, "
        f"{duration_s:g} s; x rms {rms_mm:.4g} mm, peak {peak_mm:.4g} mm "
        f"(crest factor {data['crest_factor']:.3g}); band {lo:g}-{hi:g} Hz\n"
        f"  {d.metadata['drive']}"
    )
    _emit(args, text, data)
    return EXIT_OK
