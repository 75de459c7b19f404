"""The batch validation report: run every case of a manifest, score it, write HTML, CSV and PDF.

``run_report(manifest_path, out_dir, jobs=1)`` runs the cases (in parallel processes when
``jobs > 1``, as Dask tasks with ``scheduler=``; results in the manifest's order either way),
checks each against its thresholds and writes ``DIR/index.html`` (one self-contained file),
``DIR/scores.csv`` (one row per case, its key scores; ``DIR/scores-all.csv`` every score of
``compare --json`` flattened: :mod:`.scorefile`) and ``DIR/report.pdf`` (the same figures).
A case that errors is reported with its message and the other cases still run.
"""

from __future__ import annotations

import math
import platform
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from ..datasets.manifest import Case, Manifest, read_manifest
from ..datasets.provenance import sha256
from ..errors import InputError
from ..execute import run_tasks
from .cavitation import cavitation_warnings
from .overview import case_points
from .render import ERROR, FAIL, PASS, keep_figure, summary_columns, write_html, write_pdf
from .scorefile import write_scores_csv
from .scoretable import PathNames

__all__ = ["CaseOutcome", "ReportResult", "evaluate_case", "flatten_scores", "run_report"]

_STATE_ORDER = {ERROR: 0, FAIL: 1, PASS: 2}
_PACKAGES = ("hydromount", "numpy", "scipy", "pandas", "lmfit", "matplotlib", "pint", "tomli-w")


#: ``compare --json`` keys that hold text or None (never a number): not scores of the table.
TEXT_SCORES = frozenset({"frf_reason"})


def flatten_scores(scores: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"F_T": {"nrmse": 0.1}}`` → ``{"F_T_nrmse": 0.1}``: numeric (or None) leaves only
    (text, and :data:`TEXT_SCORES` when None, left out)."""
    out: dict[str, Any] = {}
    for k, v in scores.items():
        name = f"{prefix}{k}"
        if name in TEXT_SCORES:
            continue
        if isinstance(v, Mapping):
            out.update(flatten_scores(v, name + "_"))
        elif v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)):
            out[name] = None if v is None or not math.isfinite(float(v)) else float(v)
        elif isinstance(v, bool):
            out[name] = v
    return out


@dataclass
class CaseOutcome:
    """What one case gave: state, scores, the reasons it failed, figures, what it used."""

    name: str
    state: str
    measured: str
    params: str
    kind: str | None = None
    scores: dict[str, Any] = field(default_factory=dict)
    failures: list[str] = field(default_factory=list)
    message: str | None = None
    summary: str | None = None
    figures: list[tuple[str, bytes]] = field(default_factory=list)
    vector_figures: list[bytes] = field(default_factory=list)
    points: list[dict[str, float | None]] = field(default_factory=list)
    seconds: float = 0.0
    inputs: dict[str, str] = field(default_factory=dict)
    params_info: dict[str, Any] = field(default_factory=dict)
    badness: float = 0.0
    warnings: list[str] = field(default_factory=list)  # e.g. cavitation (not a failure)
    specimen: str | None = None  # the manifest's specimen of the case (grouped in the report)


def _params_info(params: Any) -> dict[str, Any]:
    """Name, provenance and the uncertainties recorded in a parameter set, for the report."""
    info: dict[str, Any] = {"name": params.name, "provenance": dict(params.provenance)}
    unc = {}
    for side in ("upper_chamber", "lower_chamber"):
        ch = getattr(params, side)
        if ch.stderr_kPa is not None:
            unc[f"{side}.coefficients_kPa"] = {
                "value": list(ch.coefficients_kPa),
                "stderr": list(ch.stderr_kPa),
            }
    for i, path in enumerate(params.track):
        if path.k_stderr_kPa_per_lpm2 is not None:
            unc[f"track.paths.{i}.k_kPa_per_lpm2"] = {
                "value": path.k_kPa_per_lpm2,
                "stderr": path.k_stderr_kPa_per_lpm2,
            }
    info["uncertainties"] = unc
    return info


def _compare_case(measured: Path, params: Any) -> tuple[str, Any]:
    """Run the comparison a case asks for; returns (kind, result with to_dict/summary/plot)."""
    from ..compare import DriveScores, SpectraResult, compare

    result = compare(measured, params)
    if isinstance(result, SpectraResult):
        return "sweep", result
    return ("drive" if isinstance(result, DriveScores) else "timehistory"), result


def evaluate_case(case: Case) -> CaseOutcome:
    """Run one case; never raises (an error becomes the ``error`` state with its message)."""
    import matplotlib

    matplotlib.use("Agg")
    from ..datasets.figures import PLAIN_TEXT

    out = CaseOutcome(case.name, ERROR, str(case.measured), case.params, specimen=case.specimen)
    start = time.perf_counter()
    try:
        with matplotlib.rc_context(PLAIN_TEXT):  # a '$' in a name is text (in any worker)
            _evaluate(case, out)
    except Exception as exc:  # the report's boundary: any failure of a case is shown, not raised
        out.state = ERROR
        out.message = str(exc) if isinstance(exc, InputError) else f"{type(exc).__name__}: {exc}"
        if not isinstance(exc, InputError):
            out.message += "\n" + "".join(traceback.format_tb(exc.__traceback__)[-2:])
        out.badness = math.inf
    out.seconds = time.perf_counter() - start
    return out


def _evaluate(case: Case, out: CaseOutcome) -> None:
    """The body of :func:`evaluate_case`: fills ``out`` or raises."""
    from ..datasets import load_params

    if case.measured.exists():
        out.inputs[str(case.measured)] = sha256(case.measured)
    params = load_params(case.params)
    if Path(case.params).exists():
        out.inputs[case.params] = sha256(case.params)
    out.params_info = _params_info(params)
    out.kind, result = _compare_case(case.measured, params)
    scores = result.to_dict()
    out.scores = flatten_scores(scores)
    out.points = case_points(scores)
    out.summary = result.summary()
    out.warnings = cavitation_warnings(result, params)
    keep_figure(out, f"{case.name}: measured and predicted", result.plot())
    use, unknown = case.applicable(out.scores)
    if unknown:
        raise InputError(
            f"threshold {', '.join(unknown)} names no score of this case; its scores are: "
            + ", ".join(out.scores)
        )
    out.failures = [why for t in use if (why := t.check(out.scores.get(t.score)))]
    out.badness = max((t.badness(out.scores.get(t.score)) for t in use), default=0.0)
    out.state = FAIL if out.failures else PASS


@dataclass
class ReportResult:
    """The written report: its files and the outcomes, worst first."""

    manifest: Manifest
    outcomes: list[CaseOutcome]
    html_path: Path
    csv_path: Path
    pdf_path: Path
    all_scores_path: Path | None = None
    workbooks: tuple[Path, ...] = ()  # scores.xlsx, scores-all.xlsx when asked for

    def files(self) -> dict[str, Path]:
        """Every file the report wrote, by what it is."""
        out = {"page": self.html_path, "PDF": self.pdf_path, "key scores": self.csv_path}
        if self.all_scores_path is not None:
            out["every score"] = self.all_scores_path
        for what, path in zip(("key scores", "every score"), self.workbooks, strict=False):
            out[f"{what}, xlsx"] = path
        return out

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self, cases=len(self.outcomes), counts=self.counts(), html=str(self.html_path)
        )

    def to_pandas(self):
        """The ``scores.csv`` table, one row per case."""
        import pandas as pd

        return pd.read_csv(self.csv_path)

    def to_dict(self) -> dict[str, Any]:
        """The ``report --json`` object: counts, files and one entry per case (worst first)."""
        return {
            "title": self.manifest.title,
            "counts": self.counts(),
            "index_html": str(self.html_path),
            "scores_csv": str(self.csv_path),
            "report_pdf": str(self.pdf_path),
            "scores_all_csv": str(self.all_scores_path) if self.all_scores_path else None,
            "workbooks": [str(p) for p in self.workbooks],
            "cases": [
                {
                    "name": o.name,
                    "state": o.state,
                    "kind": o.kind,
                    "measured": o.measured,
                    "params": o.params,
                    "scores": o.scores,
                    "failures": o.failures,
                    "message": o.message,
                }
                for o in self.outcomes
            ],
        }

    @property
    def any_failed(self) -> bool:
        return any(o.state != PASS for o in self.outcomes)

    def counts(self) -> dict[str, int]:
        return {s: sum(o.state == s for o in self.outcomes) for s in (PASS, FAIL, ERROR)}

    def summary(self) -> str:
        c = self.counts()
        lines = [
            f"{self.manifest.title}: {len(self.outcomes)} cases — "
            f"{c[PASS]} passed, {c[FAIL]} failed, {c[ERROR]} errored",
        ]
        width = max(len(o.name) for o in self.outcomes)
        for o in self.outcomes:
            why = "; ".join(o.failures) if o.failures else (o.message or "").splitlines()[0:1]
            why = why if isinstance(why, str) else "".join(why)
            lines.append(f"  {o.state.upper():5s}  {o.name:<{width}}  {why}")
        lines.append("wrote:")
        for what, path in self.files().items():
            lines.append(f"  {what + ':':<19s} {path}")
        return "\n".join(lines)


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for pkg in _PACKAGES:
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _order(outcomes: list[CaseOutcome]) -> list[CaseOutcome]:
    return sorted(outcomes, key=lambda o: (_STATE_ORDER[o.state], -o.badness, o.name))


def run_report(
    manifest_path: str | Path,
    out_dir: str | Path,
    jobs: int = 1,
    progress: Callable[[int], Any] | None = None,
    scheduler: Any = None,
    workers: int | None = None,
    allow_outside: bool = False,
    xlsx: bool = False,
) -> ReportResult:
    """Run every case of a manifest; write ``index.html``, ``scores.csv``, ``scores-all.csv``,
    ``report.pdf``.

    Parameters
    ----------
    manifest_path : path
        The manifest TOML (see :mod:`hydromount.datasets.manifest`).
    out_dir : path
        Folder to write into (made if missing).
    jobs : int, optional
        Parallel worker processes, default 1 (in this process).
    progress : callable, optional
        Called with 1 each time a case finishes (e.g. ``tqdm.update``).
    scheduler, workers : optional
        Run the cases as Dask tasks: ``"local"`` (a LocalCluster of ``workers``), a scheduler
        address or a ``distributed.Client`` (:func:`hydromount.execute.run_tasks`).  The
        report is the same whichever runs it: the cases are ordered worst first by name.
    allow_outside : bool, optional
        Let cases read files outside the manifest's folder
        (:func:`~hydromount.datasets.manifest.read_manifest`).
    xlsx : bool, optional
        Also write the score tables as workbooks, ``scores.xlsx`` and ``scores-all.xlsx``.

    Raises
    ------
    InputError
        For a bad manifest (the cases' own errors are reported in the page instead).
    """
    manifest = read_manifest(manifest_path, allow_outside=allow_outside)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tick = (lambda _i, _r: progress(1)) if progress else None
    outcomes = run_tasks(
        evaluate_case, manifest.cases, jobs=jobs, scheduler=scheduler, workers=workers,
        on_result=tick,
    )  # fmt: skip
    outcomes = _order(outcomes)
    versions = _versions()
    # each writer puts its file under a temporary name and renames it when complete
    # (datasets.atomic: Ctrl-C leaves no partial file)
    html_path, csv_path, pdf_path = out / "index.html", out / "scores.csv", out / "report.pdf"
    all_path = out / "scores-all.csv"
    import matplotlib

    from ..datasets.figures import PLAIN_TEXT

    with matplotlib.rc_context(PLAIN_TEXT):  # the title and names are text in every figure
        write_html(html_path, manifest, outcomes, versions)
        _write_scores_csv(csv_path, outcomes, manifest)
        _write_scores_csv(all_path, outcomes, manifest, everything=True)
        write_pdf(pdf_path, manifest, outcomes)
    books: tuple[Path, ...] = ()
    if xlsx:
        from ..datasets.workbook import csv_to_xlsx

        books = tuple(
            csv_to_xlsx(p, p.with_suffix(".xlsx"), "scores") for p in (csv_path, all_path)
        )
    return ReportResult(manifest, outcomes, html_path, csv_path, pdf_path, all_path, books)


def _write_scores_csv(
    path: Path, outcomes: list[CaseOutcome], manifest: Manifest | None = None, everything=False
) -> Path:
    """``scores.csv`` (or, ``everything``, ``scores-all.csv``): :mod:`.scorefile`."""
    names = PathNames(manifest.path) if manifest is not None else None
    scores = [s for s, _h in summary_columns(manifest, outcomes)] if manifest is not None else []
    return write_scores_csv(path, outcomes, names, scores, everything)
