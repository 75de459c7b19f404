"""Run a study: each variant's map as one task, results written per variant, then assembled.

A variant's map is one task (its frequencies are solved in order by the sweep's continuation,
so the map cannot be split without changing the numbers); the tasks run serially, in a local
pool, on a :class:`distributed.LocalCluster` or on an existing Dask cluster
(:func:`hydromount.execute.run_tasks`).  The parent process writes each finished variant to
``DIR/variants/KEY.parquet`` under a temporary name and renames it, so an interrupted study
leaves only whole variant files, and a rerun into the same folder reuses every variant whose
key (base set, map and values) it finds.  When all are done it writes ``results.parquet``,
``results.csv``, ``study.toml`` and ``study.png``.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .. import __version__
from ..datasets.paramfile import write_toml
from ..datasets.sweepfile import sweep_columns
from ..datasets.text import metadata_value
from ..errors import RangeWarning
from ..execute import atomic_path, run_tasks
from ..params import MountParams
from .spec import StudySpec, Variant

__all__ = ["StudyResult", "VariantRun", "run_study", "run_variant"]


def sweep_headers() -> tuple[str, ...]:
    """The sweep columns of a study's tables, as written (``K [N/mm]``), in the sweep CSV's
    order."""
    return tuple(f"{name} [{unit}]" for name, unit, _q, _s in sweep_columns())


@dataclass
class VariantRun:
    """One variant's map in file units (the columns of :func:`sweep_headers` plus ``status``)."""

    index: int
    key: str
    columns: dict[str, np.ndarray]
    status: list[str]
    seconds: float
    warnings: list[str]
    error: str | None = None

    def frame(self) -> pd.DataFrame:
        df = pd.DataFrame({h: self.columns[h] for h in sweep_headers()})
        df["status"] = self.status
        return df


def run_variant(task: tuple[MountParams, Variant, np.ndarray, np.ndarray]) -> VariantRun:
    """Sweep one variant's map (the task a worker runs); never raises for the variant's own
    failure (a sweep that stops is a ``failed: …`` variant with empty values)."""
    from ..simulate import sweep

    base, variant, f_hz, x_m = task
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RangeWarning)
        try:
            result = sweep(base.with_values(variant.values), f_hz, x_m)
        except Exception as exc:  # a variant's failure is its row's status, not the study's end
            n = len(f_hz) * len(x_m)
            headers = sweep_headers()
            cols = {h: np.full(n, np.nan) for h in headers}
            cols[headers[0]] = np.repeat(np.asarray(f_hz, float), len(x_m))
            cols[headers[1]] = np.tile(np.asarray(x_m, float), len(f_hz)) * 1e3
            why = f"failed: {type(exc).__name__}: {exc}".replace("\n", " ")
            return VariantRun(variant.index, variant.key, cols, [why] * n,
                              time.perf_counter() - t0, [], why)  # fmt: skip
    values = result.values
    n = len(f_hz) * len(x_m)
    cols = {  # a column the model does not have (X_d without a decoupler, gas_mean) is empty
        h: np.asarray(values[name], float).ravel() * scale if name in values else np.full(n, np.nan)
        for h, (name, _u, _q, scale) in zip(sweep_headers(), sweep_columns(), strict=True)
    }
    status = [str(s) for s in result.status.ravel()]  # ok, not-converged or failed: … (sweep)
    msgs = [str(w.message) for w in caught if issubclass(w.category, RangeWarning)]
    return VariantRun(variant.index, variant.key, cols, status, time.perf_counter() - t0, msgs)


@dataclass
class StudyResult:
    """A finished study: the table (one row per variant × point) and the files written."""

    spec: StudySpec
    table: pd.DataFrame
    runs: list[VariantRun]
    reused: int
    seconds: float
    paths: dict[str, Path]
    where: str

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(self, variants=len(self.runs), rows=len(self.table),
                          reused=self.reused, seconds=self.seconds,
                          csv=str(self.paths.get("csv", "")))  # fmt: skip

    def to_pandas(self) -> pd.DataFrame:
        """The ``results.csv`` table: the varied keys, then the sweep columns and ``status``."""
        return self.table.copy()

    def variant_summary(self) -> list[dict[str, Any]]:
        """Per variant: values, status counts, peak φ_K [deg] and its frequency [Hz] for the
        smallest and the largest amplitude."""
        out = []
        x_mm = self.spec.amplitudes_m * 1e3
        for v, run in zip(self.spec.variants, self.runs, strict=True):
            df = run.frame()
            row: dict[str, Any] = {"index": v.index, "values": dict(v.values), "key": v.key,
                                   "seconds": run.seconds,
                                   "ok_points": int(sum(s == "ok" for s in run.status)),
                                   "error": run.error}  # fmt: skip
            for tag, xa in (("smallest", x_mm[0]), ("largest", x_mm[-1])):
                curve = df[np.isclose(df["amplitude [mm]"], xa)]
                phi = curve["phi_K [deg]"].to_numpy()
                if np.isfinite(phi).any():
                    i = int(np.nanargmax(phi))
                    row[f"peak_phi_K_deg_{tag}_X"] = float(phi[i])
                    row[f"peak_phi_K_frequency_Hz_{tag}_X"] = float(
                        curve["frequency [Hz]"].to_numpy()[i]
                    )
                else:
                    row[f"peak_phi_K_deg_{tag}_X"] = None
                    row[f"peak_phi_K_frequency_Hz_{tag}_X"] = None
            out.append(row)
        return out

    def to_dict(self) -> dict[str, Any]:
        """The ``study --json`` object."""
        return {
            "title": self.spec.title,
            "base": self.spec.base_source,
            "method": self.spec.method,
            "variants": len(self.runs),
            "points_per_variant": self.spec.points,
            "rows": len(self.table),
            "reused_variants": self.reused,
            "failed_variants": sum(r.error is not None for r in self.runs),
            "not_converged_points": int((self.table["status"] == "not-converged").sum()),
            "seconds": self.seconds,
            "ran_on": self.where,
            "files": {k: str(p) for k, p in self.paths.items()},
            "per_variant": self.variant_summary(),
        }

    def summary(self) -> str:
        d = self.to_dict()
        x = self.spec.amplitudes_m * 1e3
        lines = [
            f"study {self.spec.title!r}: {d['variants']} variants ({self.spec.method}) × "
            f"{self.spec.points} points = {d['rows']} rows in {self.seconds:.1f} s on "
            f"{self.where}; {self.reused} reused from an earlier run, {d['failed_variants']} "
            f"failed, {d['not_converged_points']} points not converged",
            f"  {'#':>3}  {'values':<40} {'peak φ_K [deg] @ f [Hz]':>26} "
            f"(X = {x[0]:g} mm / {x[-1]:g} mm)",
        ]
        for row in d["per_variant"]:
            peaks = []
            for tag in ("smallest", "largest"):
                p, f = row[f"peak_phi_K_deg_{tag}_X"], row[f"peak_phi_K_frequency_Hz_{tag}_X"]
                peaks.append("—" if p is None else f"{p:6.2f} @ {f:5.3g}")
            label = self.spec.variants[row["index"]].label()
            state = f"  {row['error']}" if row["error"] else ""
            lines.append(f"  {row['index']:>3}  {label:<40} {' / '.join(peaks):>26}{state}")
        lines.append(f"results: {self.paths['parquet']}, {self.paths['csv']}")
        return "\n".join(lines)


def _variant_file(out: Path, v: Variant) -> Path:
    return out / "variants" / f"{v.key}.parquet"


def _save_run(out: Path, v: Variant, run: VariantRun) -> None:
    df = run.frame()
    df.attrs = {}
    path = _variant_file(out, v)
    with atomic_path(path) as tmp:
        df.to_parquet(tmp, engine="pyarrow", index=False)
    meta = path.with_suffix(".toml")
    with atomic_path(meta) as tmp:
        write_toml({"index": v.index, "values": v.values, "seconds": run.seconds,
                    "warnings": run.warnings, "error": run.error or ""}, tmp)  # fmt: skip


def _load_run(out: Path, v: Variant) -> VariantRun | None:
    """A variant's earlier result if both of its files are complete, else None."""
    from ..datasets.paramfile import read_toml

    path, meta = _variant_file(out, v), _variant_file(out, v).with_suffix(".toml")
    if not (path.exists() and meta.exists()):
        return None
    try:
        df = pd.read_parquet(path, engine="pyarrow")
        info = read_toml(meta)
    except Exception:  # a damaged file from elsewhere: run the variant again
        return None
    headers = sweep_headers()
    if list(df.columns) != [*headers, "status"]:
        return None
    cols = {h: df[h].to_numpy(float) for h in headers}
    return VariantRun(v.index, v.key, cols, list(df["status"]), float(info["seconds"]),
                      list(info["warnings"]), info["error"] or None)  # fmt: skip


def run_study(
    spec: StudySpec,
    out_dir: str | Path,
    *,
    scheduler: Any = None,
    workers: int | None = None,
    jobs: int = 1,
    progress: Callable[[int], Any] | None = None,
    figure: bool = True,
) -> StudyResult:
    """Run the variants that ``out_dir`` does not hold yet, and write the study's files.

    Parameters
    ----------
    spec : StudySpec
        From :func:`~hydromount.study.read_study`.
    out_dir : path
        Folder for ``results.parquet``, ``results.csv``, ``study.toml``, ``study.png`` and
        ``variants/`` (made if missing; a rerun into it skips the variants done).
    scheduler, workers, jobs
        Where the variants run: see :func:`hydromount.execute.run_tasks`.
    progress : callable, optional
        Called with 1 as each variant finishes (reused ones first), e.g. ``tqdm.update``.
    figure : bool, optional
        Write ``study.png`` (default True).

    Returns
    -------
    StudyResult

    Warns
    -----
    RangeWarning
        Per variant whose map leaves a law's fitted range (the variant named).
    """
    t0 = time.perf_counter()
    out = Path(out_dir)
    (out / "variants").mkdir(parents=True, exist_ok=True)
    runs: list[VariantRun | None] = [_load_run(out, v) for v in spec.variants]
    reused = sum(r is not None for r in runs)
    if progress and reused:
        progress(reused)
    todo = [v for v, r in zip(spec.variants, runs, strict=True) if r is None]

    def finished(i: int, run: VariantRun) -> None:
        v = todo[i]
        _save_run(out, v, run)
        runs[v.index] = run
        if progress:
            progress(1)

    tasks = [(spec.base, v, spec.frequencies_hz, spec.amplitudes_m) for v in todo]
    run_tasks(run_variant, tasks, jobs=jobs, scheduler=scheduler, workers=workers,
              on_result=finished)  # fmt: skip
    done: list[VariantRun] = [r for r in runs if r is not None]
    table = assemble(spec, done)
    where = _where(scheduler, workers, jobs)
    seconds = time.perf_counter() - t0
    paths = {"parquet": out / "results.parquet", "csv": out / "results.csv",
             "toml": out / "study.toml"}  # fmt: skip
    with atomic_path(paths["parquet"]) as tmp:
        table.to_parquet(tmp, engine="pyarrow", index=False)
    with atomic_path(paths["csv"]) as tmp:
        _write_csv(tmp, spec, table)
    with atomic_path(paths["toml"]) as tmp:
        write_toml(_record(spec, done, reused, where, seconds), tmp)
    if figure:
        from .plot import plot_study

        paths["figure"] = out / "study.png"
        with atomic_path(paths["figure"]) as tmp:
            plot_study(spec, table, tmp)
    for v, run in zip(spec.variants, done, strict=True):  # after the files: -W error keeps them
        for message in run.warnings:
            warnings.warn(f"variant {v.index} ({v.label()}): {message}", RangeWarning,
                          stacklevel=2)  # fmt: skip
    return StudyResult(spec, table, done, reused, seconds, paths, where)


def assemble(spec: StudySpec, runs: list[VariantRun]) -> pd.DataFrame:
    """One row per variant × point: ``variant``, the varied names, the sweep columns, status."""
    frames = []
    for v, run in zip(spec.variants, runs, strict=True):
        df = run.frame()
        head = pd.DataFrame({"variant": np.full(len(df), v.index, dtype=np.int64)})
        for name in spec.names:
            head[name] = float(v.values[name])
        frames.append(pd.concat([head, df], axis=1))
    return pd.concat(frames, ignore_index=True)


def _write_csv(path: Path, spec: StudySpec, table: pd.DataFrame) -> None:
    with path.open("w", encoding="utf-8", newline="") as fh:
        fh.write("# hydromount: study\n")
        fh.write(f"# title: {metadata_value(spec.title)}\n")
        fh.write(f"# base: {metadata_value(spec.base_source)}\n")
        fh.write(f"# method: {spec.method}\n# generator: hydromount {__version__} study\n")
        table.to_csv(fh, index=False, lineterminator="\n")


def _where(scheduler: Any, workers: int | None, jobs: int) -> str:
    if scheduler is None:
        return "this process" if jobs <= 1 else f"a local pool of {jobs} processes"
    if scheduler == "local":
        return f"a Dask LocalCluster of {workers or 'all cores'} workers"
    return f"the Dask scheduler {getattr(scheduler, 'scheduler', None) or scheduler}"


def _record(spec: StudySpec, runs: list[VariantRun], reused: int, where: str,
            seconds: float) -> dict[str, Any]:  # fmt: skip
    """study.toml: what ran (the study file as read, the map, every variant and its state)."""

    def clean(v: float) -> float | str:
        return float(v) if math.isfinite(v) else "nan"

    return {
        "study": {
            "title": spec.title, "file": spec.path, "base": spec.base_source,
            "method": spec.method, "variants": len(runs), "points_per_variant": spec.points,
            "reused_variants": reused, "ran_on": where, "seconds": seconds,
            "hydromount": __version__,
            "written": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        },
        "grid": {"frequency_Hz": [clean(f) for f in spec.frequencies_hz],
                 "amplitude_mm": [clean(x * 1e3) for x in spec.amplitudes_m]},
        "variants": [
            {"index": v.index, "key": v.key, "values": dict(v.values),
             "seconds": r.seconds, "ok_points": sum(s == "ok" for s in r.status),
             "error": r.error or ""}
            for v, r in zip(spec.variants, runs, strict=True)
        ],
        "source": spec.raw,
    }  # fmt: skip
