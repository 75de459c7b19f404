"""A pytest plugin with synthetic bench files of known truth, for a lab's own test suite.

Installed with hydromount and registered under the ``pytest11`` entry point, so a lab that
pytests its own fitting scripts gets these fixtures without any import::

    def test_our_fit_recovers_eq15(hydromount_bench):
        path, truth = hydromount_bench.compliance("upper", seed=3)
        fit = our_lab_script.fit(path)
        assert abs(fit.c1 - truth.coefficients_kPa[0]) < 4 * fit.c1_stderr

Fixtures
--------
hydromount_bench
    A :class:`BenchFiles` that writes synthetic bench CSVs into the test's ``tmp_path``.
paper_bench_files
    The full set for the paper's mount (code N): ``upper``, ``lower``, ``track1``, ``track2``,
    ``rubber`` → paths.

``BenchFiles.drive_record`` writes a rig's drive record (a sine sweep, a multi-sine or a
two-tone stroke) of a mount of known parameters, with sensor noise.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from .datasets.synthetic.compliance import ComplianceTruth, write_compliance_csv
from .datasets.synthetic.rubber import write_rubber_csv
from .datasets.synthetic.track import TABLE_1, TrackReadings, track_readings, write_track_csv

__all__ = ["BenchFiles", "hydromount_bench", "paper_bench_files"]


class BenchFiles:
    """Writes synthetic bench files with known truth into one folder.

    Parameters
    ----------
    folder : path
        Where the files go (the test's ``tmp_path``).
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)

    def compliance(
        self, chamber: str = "upper", name: str | None = None, **kwargs: Any
    ) -> tuple[Path, ComplianceTruth]:
        """A chamber's p–V test as a sight glass reads it (default law: Eq. 15 or 16).

        Keyword arguments go to
        :func:`hydromount.datasets.synthetic.compliance.write_compliance_csv` (``seed``,
        ``exponents``, ``coefficients_kPa``, noise, units ...).
        """
        return write_compliance_csv(self.folder / (name or f"{chamber}.csv"), chamber, **kwargs)

    def track(
        self, code: str = "N1", name: str | None = None, **kwargs: Any
    ) -> tuple[Path, TrackReadings]:
        """A track path's steady-flow test through three flowmeters (default: Table 1's law).

        ``code`` is one of Table 1's paths (N1, N2, A1, A2); keyword arguments go to
        :func:`hydromount.datasets.synthetic.track.track_readings` and override it (``law``,
        ``truth``, ``seed``, noise ...).
        """
        if code not in TABLE_1:
            raise ValueError(f"unknown path code {code!r}: expected one of {', '.join(TABLE_1)}")
        channel, path, length, k = TABLE_1[code]
        options = {
            "truth": {"k_kPa_per_lpm2": k},
            "channel": channel,
            "path": path,
            "length_cm": length,
            **kwargs,
        }
        readings = track_readings(**options)
        return write_track_csv(self.folder / (name or f"{code}.csv"), readings), readings

    def rubber(self, name: str = "rubber.csv", **kwargs: Any) -> Path:
        """A top-element test (K, φ over frequency); see ``write_rubber_csv`` for the truth."""
        return write_rubber_csv(self.folder / name, **kwargs)

    def drive_record(
        self,
        name: str = "drive.csv",
        params: Any = "kim-singh-1993-N",
        kind: str = "sweep",
        seed: int = 0,
        noise: dict[str, float] | None = None,
        **drive: Any,
    ) -> tuple[Path, Any]:
        """A measured drive record of a mount of known parameters (the truth): the drive of
        ``kind`` (``sweep``, ``multisine``, ``twotone``; keyword arguments go to
        :mod:`hydromount.datasets.drive`'s ``sweep_drive``, ``multisine_drive``,
        ``twotone_drive``), simulated from the static state (``simulate --drive``), with
        sensor noise (``noise``: ``x_noise_m``, ``force_noise_N``, ``p1_noise_pa`` of
        :func:`~hydromount.datasets.synthetic.timehistory.drive_as_measured`).

        Returns the file and the parameter set it was made from.
        """
        from .datasets import drive as drives
        from .datasets import load_params
        from .datasets.synthetic.timehistory import drive_as_measured
        from .datasets.timehistory import write_timehistory
        from .simulate.drive import simulate_drive

        makers = {"sweep": drives.sweep_drive, "multisine": drives.multisine_drive,
                  "twotone": drives.twotone_drive}  # fmt: skip
        if kind not in makers:
            raise ValueError(f"unknown drive {kind!r}: expected one of {', '.join(makers)}")
        options = {"sweep": {"f1": 5.0, "f2": 50.0, "amplitude_m": 0.5e-3, "duration_s": 4.0,
                             "sample_rate_hz": 2000.0}}.get(kind, {})  # fmt: skip
        options.update(drive)
        truth = load_params(params)
        x = makers[kind](**options)
        sim = simulate_drive(truth, x.t, x.x).to_timehistory(dict(x.metadata))
        rec = drive_as_measured(sim, seed=seed, note=f"{truth.name}; {x.metadata.get('drive')}",
                                **(noise or {}))  # fmt: skip
        return write_timehistory(self.folder / name, rec), truth

    def paper_mount(self, channel: str = "N", seed: int = 0) -> dict[str, Path]:
        """Every bench file of the paper's mount: both chambers, both track paths, the rubber."""
        return {
            "upper": self.compliance("upper", seed=seed)[0],
            "lower": self.compliance("lower", seed=seed + 1)[0],
            "track1": self.track(f"{channel}1", seed=seed + 2)[0],
            "track2": self.track(f"{channel}2", seed=seed + 3)[0],
            "rubber": self.rubber(seed=seed + 4),
        }


@pytest.fixture
def hydromount_bench(tmp_path: Path) -> BenchFiles:
    """Synthetic bench files with known truth, written into ``tmp_path``."""
    return BenchFiles(tmp_path)


@pytest.fixture
def paper_bench_files(hydromount_bench: BenchFiles) -> dict[str, Path]:
    """The paper's mount (code N) as bench files: upper, lower, track1, track2, rubber."""
    return hydromount_bench.paper_mount("N")
