"""``hydromount demo``: the whole line on the synthetic data that ships with the package.

1. fit the bench CSVs — both chambers' compliance (Eqs. 15–16), the two track paths of code N
   (Table 1, Eq. 17) and the rubber — and write the parameter fragments and their plots;
2. build the mount's parameter file from the fragments;
3. sweep it over 1–50 Hz at three amplitudes (Figs. 9–10);
4. compare it with the shipped synthetic measured time histories, sine-sweep drive record and
   spectrum, which were made (``scripts/make_sample_data.py``) from a model that is not
   exactly the fitted one: more trapped air, a damped rubber, sensor noise, no DC in F_T;
5. write the validation report (``index.html``, ``report.pdf``, ``scores.csv``,
   ``scores-all.csv``).
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..datasets.paramfile import save_params, write_toml
from .batch import ReportResult, run_report

__all__ = ["DEMO_FREQUENCIES_HZ", "DemoResult", "run_demo", "sample_files"]

#: The demo's sweep: 1–50 Hz in 1 Hz steps at three amplitudes [Hz], [m].
DEMO_FREQUENCIES_HZ = np.arange(1.0, 51.0, 1.0)
DEMO_AMPLITUDES_M = np.array([0.1e-3, 0.5e-3, 1.0e-3])

#: Report thresholds of the demo (a lab sets its own in its manifest).
DEMO_THRESHOLDS = {
    "max_abs_K_error_percent": 5.0,
    "max_abs_phi_error_deg": 2.0,
    "min_F_T_fit_percent": 90.0,
}
#: The measured spectrum's own limits: its worst point over 1-50 Hz is held to 10 % in K (as
#: in the manifest example of docs/formats.md), which the report's overview shades for it.
DEMO_SPECTRUM_THRESHOLDS = {"max_abs_K_error_percent": 10.0}
#: The sine-sweep record's: the medians of its FRF errors over the band with γ² ≥ 0.9, held as
#: the stepped-sine records' K and φ_K are.
DEMO_DRIVE_THRESHOLDS = {"max_frf_K_error_percent": 5.0, "max_frf_phi_error_deg": 2.0}


def sample_files() -> Path:
    """The folder of shipped sample data (``hydromount/datasets/data/samples``)."""
    return Path(str(resources.files("hydromount.datasets") / "data" / "samples"))


@dataclass
class DemoResult:
    """What the demo wrote, and how long each step took."""

    folder: Path
    report: ReportResult
    files: dict[str, Path] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(self, folder=str(self.folder), counts=self.report.counts(),
                          seconds=sum(self.seconds.values()))  # fmt: skip

    def to_dict(self) -> dict[str, Any]:
        return {
            "folder": str(self.folder),
            "files": {k: str(v) for k, v in self.files.items()},
            "seconds": self.seconds,
            "report": self.report.to_dict(),
        }

    def summary(self) -> str:
        c = self.report.counts()
        lines = ["hydromount demo: the whole line on the shipped synthetic data", ""]
        for key, path in self.files.items():
            lines.append(f"  {key:<18s} {path}")
        lines.append("")
        lines.append(
            f"  {len(self.report.outcomes)} validation cases: {c['pass']} passed, "
            f"{c['fail']} failed their thresholds, {c['error']} errored"
        )
        for o in self.report.outcomes:
            why = f"  ({'; '.join(o.failures)})" if o.failures else ""
            lines.append(f"    {o.state.upper():5s} {o.name}{why}")
        total = sum(self.seconds.values())
        lines.append(f"  took {total:.1f} s")
        lines.append("")
        lines.append(f"Open the report: {self.report.html_path}")
        return "\n".join(lines)


def _copy_samples(data: Path) -> dict[str, Path]:
    src = sample_files()
    if not (src / "compliance-upper.csv").exists():
        raise FileNotFoundError(f"the shipped sample data is missing from {src}")
    if data.exists():
        shutil.rmtree(data)
    shutil.copytree(src, data)
    return {p.name: p for p in data.rglob("*.csv")}


def run_demo(
    out_dir: str | Path = "reports/demo",
    jobs: int = 2,
    progress: Callable[[str], Any] | None = None,
) -> DemoResult:
    """Run the whole line on the shipped synthetic data; returns what it wrote.

    Parameters
    ----------
    out_dir : path
        Folder for everything the demo writes (made if missing; its ``data`` folder is
        replaced by a fresh copy of the samples).
    jobs : int
        Worker processes for the report's cases.
    progress : callable, optional
        Called with a line of text as each step starts.
    """
    import matplotlib

    matplotlib.use("Agg")
    from ..datasets.compliance import read_compliance
    from ..datasets.rubber import read_rubber
    from ..datasets.track import read_track
    from ..identify.build import build_params
    from ..identify.compliance import fit_compliance
    from ..identify.fragments import rubber_fragment, track_fragment
    from ..identify.rubber import fit_rubber
    from ..identify.track import fit_track
    from ..simulate import sweep
    from .compliance_plot import plot_compliance
    from .track_plot import plot_track_fits

    say = progress or (lambda _msg: None)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fits_dir = out / "fits"
    fits_dir.mkdir(exist_ok=True)
    files: dict[str, Path] = {}
    seconds: dict[str, float] = {}

    t0 = time.perf_counter()
    say("demo: copying the shipped synthetic bench and rig data")
    data = out / "data"
    _copy_samples(data)
    files["data"] = data

    say("demo: fitting chamber compliance (Eqs. 15-16), track (Table 1) and rubber")
    upper = fit_compliance(read_compliance(data / "compliance-upper.csv"), (1.0, 7.0 / 6.0))
    lower = fit_compliance(read_compliance(data / "compliance-lower.csv"), (2.5, 6.0, 6.5))
    files["upper fragment"] = write_toml(upper.to_fragment(), fits_dir / "upper.toml")
    files["lower fragment"] = write_toml(lower.to_fragment(), fits_dir / "lower.toml")
    files["compliance plot"] = fits_dir / "compliance.png"
    plot_compliance([upper, lower], files["compliance plot"])
    tracks = fit_track([read_track(data / "track-N1.csv"), read_track(data / "track-N2.csv")])
    files["track fragment"] = write_toml(track_fragment(tracks), fits_dir / "track.toml")
    files["track plot"] = Path(plot_track_fits(tracks, fits_dir / "track.png"))
    rubber = fit_rubber(read_rubber(data / "rubber.csv"))
    files["rubber fragment"] = write_toml(rubber_fragment(rubber), fits_dir / "rubber.toml")
    seconds["fit"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    say("demo: building the mount's parameter file")
    params = build_params(
        files["upper fragment"],
        files["lower fragment"],
        files["track fragment"],
        files["rubber fragment"],
        name="demo mount (fitted to synthetic bench data)",
    )
    files["parameters"] = save_params(params, out / "mount.toml")
    seconds["build"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    say(
        f"demo: sweeping {len(DEMO_FREQUENCIES_HZ)} frequencies x "
        f"{len(DEMO_AMPLITUDES_M)} amplitudes"
    )
    result = sweep(params, DEMO_FREQUENCIES_HZ, DEMO_AMPLITUDES_M)
    files["sweep"] = result.to_csv(out / "sweep.csv")
    files["sweep plot"] = out / "sweep.png"
    result.plot(files["sweep plot"])
    seconds["sweep"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    say("demo: comparing with the synthetic measurements and writing the report")
    cases = [
        {"name": p.stem, "measured": str(p.relative_to(out)), "params": "mount.toml"}
        for p in sorted((data / "measured").glob("*.csv"))
    ]
    for case in cases:
        if "spectrum" in case["name"]:
            case["thresholds"] = DEMO_SPECTRUM_THRESHOLDS
        elif "sweep" in case["name"]:
            case["thresholds"] = DEMO_DRIVE_THRESHOLDS
    manifest = {
        "title": "hydromount demo: fitted mount against synthetic rig measurements",
        "thresholds": DEMO_THRESHOLDS,
        "cases": cases,
    }
    files["manifest"] = write_toml(manifest, out / "manifest.toml")
    report = run_report(files["manifest"], out, jobs=jobs)
    files["report"] = report.html_path
    files["report PDF"] = report.pdf_path
    files["key scores"] = report.csv_path
    if report.all_scores_path is not None:
        files["every score"] = report.all_scores_path
    seconds["report"] = time.perf_counter() - t0
    return DemoResult(out, report, files, seconds)
