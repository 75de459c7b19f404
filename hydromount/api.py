"""The notebook API: the verbs of the command line as functions, in its units.

``from hydromount import fit_compliance, fit_track, fit_rubber, build_params, load_params,
equilibrium, simulate, sweep, compare, fit_dynamic, run_report, study, tune, export``.
Each takes files (CSV or xlsx, parameter files, built-in names) or the objects read from
them, and returns a result object with ``.summary()``, ``.to_dict()`` (the ``--json`` object)
and ``.to_pandas()`` (columns named and unit-suffixed as in the CSVs: ``x [mm]``, ``K [N/mm]``,
``phi_K [deg]``).  Amplitudes are in mm as on the command line; inside, everything stays SI.

Nothing heavy is imported before a verb is called: ``import hydromount`` stays cheap.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "build_params",
    "compare",
    "equilibrium",
    "export",
    "fit_compliance",
    "fit_dynamic",
    "fit_rubber",
    "fit_track",
    "load_params",
    "run_report",
    "simulate",
    "study",
    "sweep",
    "tune",
]


def _read_all(data: Any, reader) -> list:
    items = [data] if isinstance(data, (str, Path)) or not isinstance(data, Sequence) else data
    return [reader(d) if isinstance(d, (str, Path)) else d for d in items]


def fit_compliance(
    data: Any, exponents: Any = None, confidence: float | None = None, solver: str = "qr"
):
    """``fit compliance``: the chamber law of one chamber's test files (or ComplianceData).

    See :func:`hydromount.identify.compliance.fit_compliance`.
    """
    from .datasets.compliance import read_compliance
    from .identify.compliance import fit_compliance as fit

    return fit(_read_all(data, read_compliance), exponents, confidence, solver)


def fit_track(
    data: Any, law: str = "quadratic", weights: str = "none", confidence: float | None = None
):
    """``fit track``: TrackFits (a list of TrackFit, one per channel and path of the test files,
    with ``to_pandas()``: one row per path).

    See :func:`hydromount.identify.track.fit_track`.
    """
    from .datasets.track import read_track
    from .identify.track import fit_track as fit

    return fit(_read_all(data, read_track), law, weights, confidence)


def fit_rubber(data: Any):
    """``fit rubber``: the rubber table of one test file (or RubberData)."""
    from .datasets.rubber import read_rubber
    from .identify.rubber import fit_rubber as fit

    return fit(read_rubber(data) if isinstance(data, (str, Path)) else data)


def build_params(upper: Any, lower: Any, track: Any, rubber: Any = None, **options):
    """``build``: one MountParams from fit results, fragment tables or fragment files.

    See :func:`hydromount.identify.build.build_params` (``preload_N``, ``p_atm_kPa``,
    ``trapped_air_cc``, ``piston_area_m2``, ``name``).
    """
    from .identify.build import build_params as build

    return build(upper, lower, track, rubber, **options)


def equilibrium(params: Any, method: str = "paper"):
    """``equilibrium``: V̄1, V̄2, p̄, x̄ under the preload (section 4.1)."""
    from .datasets import load_params
    from .simulate.equilibrium import equilibrium as solve

    return solve(load_params(params), method)


def simulate(params: Any, frequency_hz: float, amplitude_mm: float, **options):
    """``simulate``: the periodic steady state at f [Hz], X [mm] (SteadyState)."""
    from .simulate import simulate as run

    return run(params, frequency_hz, amplitude_mm, **options)


def sweep(params: Any, frequencies_hz: Any, amplitudes_mm: Any, **options):
    """``sweep``: K, φ_K and the rest over frequencies [Hz] × amplitudes [mm] (SweepResult)."""
    import numpy as np

    from .datasets import load_params
    from .simulate.sweep import sweep as run

    amps = np.atleast_1d(np.asarray(amplitudes_mm, dtype=float)) * 1e-3
    return run(load_params(params), np.atleast_1d(frequencies_hz), amps, **options)


def compare(measured: Any, predicted: Any, **options):
    """``compare``: scores of a prediction (file, record or parameter set) against a record."""
    from .compare import compare as run

    return run(measured, predicted, **options)


def fit_dynamic(params: Any, measured: Any, free: Any, **options):
    """``fit dynamic``: free entries of a parameter set fitted to records and spectra.

    ``free`` is a list of dotted names or one comma-separated string.
    """
    from .identify.dynamic import fit_dynamic as fit

    names = free.split(",") if isinstance(free, str) else list(free)
    files = [measured] if isinstance(measured, (str, Path)) else list(measured)
    return fit(params, files, names, **options)


def run_report(manifest: Any, out_dir: Any, jobs: int = 1):
    """``report``: every case of a manifest, written as HTML, CSV and PDF (ReportResult)."""
    from .reports.batch import run_report as run

    return run(manifest, out_dir, jobs)


def load_params(source: Any):
    """A parameter set (MountParams) from a TOML file or a built-in name (``hydromount sets``).

    See :func:`hydromount.datasets.paramfile.load_params`.
    """
    from .datasets import load_params as load

    return load(source)


def study(study_file: Any, out_dir: Any, **options):
    """``study``: every variant of a STUDY.toml swept over its map, written to ``out_dir``.

    Options as :func:`hydromount.study.run_study` (``scheduler``, ``workers``, ``jobs``,
    ``figure``); returns a StudyResult (``.to_pandas()`` is ``results.csv``'s table).
    """
    from .study.run import run_study
    from .study.spec import read_study

    return run_study(read_study(study_file), out_dir, **options)


def tune(params: Any, free: Any, targets: Any, amplitude_mm: float = 1.0, **options):
    """``tune``: bounded design values that meet targets, at the stroke X [mm].

    ``free`` is a list of dotted names or one comma-separated string; ``targets`` a mapping
    ``{"peak_loss_frequency_Hz": 12}`` or a list of ``"NAME=VALUE"`` strings as on the command
    line.  Options as :func:`hydromount.study.tune.tune` (``bounds``, ``search_hz``,
    ``tolerance_percent``); returns a TuneResult.
    """
    from .datasets import load_params as load
    from .study.targets import parse_target
    from .study.tune import tune as run

    names = free.split(",") if isinstance(free, str) else list(free)
    if isinstance(targets, str):
        targets = [targets]
    items = [f"{k}={v}" for k, v in targets.items()] if hasattr(targets, "items") else targets
    parsed = [parse_target(t) if isinstance(t, str) else t for t in items]
    return run(load(params), names, parsed, amplitude_m=amplitude_mm * 1e-3, **options)


def export(
    params: Any,
    path: Any,
    format: str = "table",
    frequencies_hz: Any = None,
    amplitudes_mm: Any = None,
):
    """``export``: the K(ω, X) table (a CSV) or an FMI 2.0 co-simulation FMU, written to ``path``.

    Parameters
    ----------
    params : path, str or MountParams
        A parameter file, a built-in name or a parameter set.
    path : path
        The file to write (``.csv`` or ``.xlsx`` for the table, ``.fmu`` for the FMU).
    format : {"table", "fmu"}
        What to write, as ``--format``.
    frequencies_hz, amplitudes_mm : sequence of float, optional
        The table's grid [Hz], [mm]; default 1–50 Hz in 50 steps at 0.1, 0.5 and 1.0 mm.

    Returns
    -------
    TableResult or Path
        The table (written to ``path``) or the FMU's path.
    """
    import numpy as np

    from .datasets import load_params as load
    from .errors import InputError

    source = str(params) if isinstance(params, (str, Path)) else None
    mount = load(params)
    if format == "fmu":
        if frequencies_hz is not None or amplitudes_mm is not None:
            raise InputError("an FMU takes any x(t): the grid is for format='table'")
        from .export import write_fmu

        return write_fmu(mount, path, source=source)
    if format != "table":
        raise InputError(f"format: expected 'table' or 'fmu', got {format!r}")
    from .export import stiffness_table

    freqs = np.linspace(1.0, 50.0, 50) if frequencies_hz is None else frequencies_hz
    amps = np.array([0.1, 0.5, 1.0]) if amplitudes_mm is None else amplitudes_mm
    amps_m = np.atleast_1d(np.asarray(amps, dtype=float)) * 1e-3
    table = stiffness_table(mount, np.atleast_1d(freqs), amps_m, source=source)
    from .datasets.workbook import write_in_format

    write_in_format(path, None, table.to_csv)  # a .xlsx path: a workbook of the same table
    return table
