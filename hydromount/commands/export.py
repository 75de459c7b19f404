"""Command of the export work: ``hydromount export PARAMS --format table|fmu -o FILE``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InputError
from .common import EXIT_FAILED, EXIT_OK, _common, _emit, _note, _params, command
from .simulate import _map

#: The table's grid unless asked otherwise: the paper's Figs. 9-10 range.
DEFAULT_FREQUENCY = "1:50:50"
DEFAULT_AMPLITUDE = "0.1,0.5,1.0"


@command
def _add_export(sub: argparse._SubParsersAction) -> None:
    p = _common(
        sub.add_parser(
            "export",
            help="export to a vehicle model: a K(f, X) table or an FMI 2.0 co-simulation FMU",
            description=(
                "--format table: K, phi_K, K' = K cos(phi_K), K'' = K sin(phi_K) and tan(phi_K) "
                "on the frequency x amplitude grid (SAE J1085 names), a sweep CSV that "
                "'hydromount compare' reads back, with the parameter file's name, SHA-256 and "
                "a summary of its provenance in its metadata lines. --format fmu: an FMI 2.0 "
                "co-simulation FMU of the nonlinear time-domain model (input x [m] from the "
                "static equilibrium, up positive; outputs F_T [N], p1 [Pa], and x_d [m] with a "
                "decoupler, n [m^3] with the gas model; the parameter file's values as "
                "parameters; a rubber table is taken at the parameter rubber_frequency_Hz, "
                "which a warning says); the importing tool needs a Python with hydromount "
                "installed. See docs/export.md."
            ),
        )
    )
    p.add_argument("params", metavar="PARAMS", help="parameter file or built-in set name")
    p.add_argument("--format", required=True, choices=("table", "fmu"), help="what to write")
    p.add_argument(
        "-o", "--output", required=True, metavar="FILE",
        help="FILE.csv (or FILE.xlsx, a workbook of the same table) or FILE.fmu",
    )  # fmt: skip
    p.add_argument(
        "--frequency", metavar="LO:HI:N",
        help=f"table frequencies [Hz] (default {DEFAULT_FREQUENCY}; table only)",
    )  # fmt: skip
    p.add_argument(
        "--amplitude", metavar="LO:HI:N",
        help=f"table amplitudes X [mm] (default {DEFAULT_AMPLITUDE}; table only)",
    )  # fmt: skip
    p.set_defaults(handler=_run_export)


def _run_export(args: argparse.Namespace) -> int:
    if args.format == "fmu":
        return _run_fmu(args, _params(args.params))
    from ..export import stiffness_table

    # the grid is checked (and a huge one refused) before the parameter file is read
    freqs, amps = _map(args.frequency or DEFAULT_FREQUENCY, args.amplitude or DEFAULT_AMPLITUDE)
    params = _params(args.params)
    progress = sys.stderr.isatty() and not args.json
    table = stiffness_table(params, freqs, amps, source=args.params, progress=progress)
    from ..datasets.workbook import write_in_format

    out = write_in_format(args.output, None, table.to_csv)  # FILE.xlsx: a workbook
    _note(f"wrote {out}")
    data = {"format": "table", "output": str(out), **table.to_dict()}
    _emit(args, table.summary(), data)
    return EXIT_OK if table.converged.all() else EXIT_FAILED


def _run_fmu(args: argparse.Namespace, params) -> int:
    from ..export import write_fmu
    from ..export.stepper import outputs_of

    if args.frequency or args.amplitude:
        raise InputError(
            "--frequency and --amplitude make the table's grid; an FMU takes any x(t) "
            "(use them with --format table)"
        )
    if Path(args.output).suffix.lower() != ".fmu":
        raise InputError(f"-o {args.output}: an FMU file must end in .fmu")
    from ..export.fmu import rubber_branches_note

    out = write_fmu(params, args.output, source=args.params)
    _note(f"wrote {out}")
    rubber = rubber_branches_note(params)
    if rubber:
        _note(f"note: {rubber}")
    from .. import __version__

    data = {
        "format": "fmu",
        "output": str(out),
        "fmi_version": "2.0",
        "kind": "co-simulation",
        "inputs": {"x": "m"},
        "outputs": {o.name: o.unit for o in outputs_of(params)},
        "parameters": len(params.numeric_paths()) + 2,
        "needs": f"Python with hydromount {__version__} installed (pythonfmu runs it)",
    }
    lines = [
        f"FMI 2.0 co-simulation FMU written to {out}",
        "  input   x   [m]   stroke from the static equilibrium, up positive",
    ]
    for o in outputs_of(params):
        what = o.description.rsplit(" [", 1)[0]
        lines.append(f"  output  {o.name:<3} {'[' + o.unit + ']':<5} {what}")
    lines.append(f"  {data['parameters']} parameters (the parameter file's entries, "
                 "rubber_frequency_Hz, input_extrapolation)")  # fmt: skip
    lines.append(f"  runs in: {data['needs']}")
    text = "\n".join(lines)
    _emit(args, text, data)
    return EXIT_OK
