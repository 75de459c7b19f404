"""Write the synthetic sample data that ships with hydromount (all marked synthetic).

Run from the repository root:  ``python scripts/make_sample_data.py``.  Files go to
``hydromount/datasets/data/samples/``:

- ``compliance-upper.csv``, ``compliance-lower.csv`` — sight-glass tests of the paper's
  Eqs. (15)–(16), loading and unloading runs;
- ``track-N1.csv`` … ``track-A2.csv`` — steady-flow tests of Table 1's four paths through the
  three flowmeters of section 3.2;
- ``rubber.csv`` — a top-element test, K and φ at six frequencies;
- ``measured/*.csv`` — rig time histories, one sine-sweep drive record and one measured
  spectrum, simulated from the "true mount" below, with sensor noise and no DC in F_T (a
  piezoelectric transducer).

The true mount is the paper's code N set with V̄_air = 0.040 cc (the paper: 0.025 cc) and the
rubber of ``rubber.csv`` (k_r rising 2 % per e-fold of frequency, b_r = 150 N s/m).  A mount
fitted to the bench files and built with the paper's default V̄_air therefore differs from it
mainly in the trapped air — what ``fit dynamic`` is for.  Everything is seeded: running the
script again writes the same bytes (a test checks this).
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from hydromount.datasets import builtin_params  # noqa: E402
from hydromount.datasets.sweepfile import write_sweep  # noqa: E402
from hydromount.datasets.synthetic.compliance import write_compliance_csv  # noqa: E402
from hydromount.datasets.synthetic.rubber import rubber_truth, write_rubber_csv  # noqa: E402
from hydromount.datasets.synthetic.timehistory import as_measured  # noqa: E402
from hydromount.datasets.synthetic.track import write_paper_track_samples  # noqa: E402
from hydromount.datasets.timehistory import write_timehistory  # noqa: E402
from hydromount.params import Rubber  # noqa: E402

SAMPLES = ROOT / "hydromount" / "datasets" / "data" / "samples"
TRUE_AIR_CC = 0.040
RUBBER_FREQUENCIES_HZ = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 50.0])
#: The rig tests: (frequency [Hz], amplitude [mm]) — as in Figs. 6, 7 and 8 of the paper.
RIG_TESTS = [(7.0, 0.5), (10.0, 0.5), (15.0, 0.5), (20.0, 0.5), (15.0, 1.0)]
SPECTRUM_FREQUENCIES_HZ = np.arange(2.0, 51.0, 4.0)
SPECTRUM_AMPLITUDE_MM = 1.0
#: The drive record: an exponential sine sweep 5-50 Hz of 0.5 mm over 8 s at 1 kHz (20 samples
#: per cycle at its top), the sensors' noise of ``drive_as_measured``.
SWEEP_DRIVE = {"f1": 5.0, "f2": 50.0, "amplitude_m": 0.5e-3, "duration_s": 8.0,
               "sample_rate_hz": 1000.0}  # fmt: skip


def true_mount():
    """The mount the synthetic rig measurements are made from (see the module docstring)."""
    p = builtin_params("kim-singh-1993-N")
    k, b = rubber_truth(RUBBER_FREQUENCIES_HZ)
    rubber = Rubber(
        p.rubber.piston_area_m2,
        tuple(k.tolist()),
        tuple(b.tolist()),
        tuple(RUBBER_FREQUENCIES_HZ.tolist()),
    )
    p = replace(p, rubber=rubber, name="synthetic true mount (code N, 0.040 cc air)")
    return p.with_values({"upper_chamber.trapped_air_cc": TRUE_AIR_CC})


def write_bench_samples(folder: Path = SAMPLES) -> list[Path]:
    """The bench files: compliance (both chambers), track (Table 1's four paths), rubber."""
    return [
        # the upper test up to 240 kPa (7.2 cc): the range the simulated rig tests reach
        write_compliance_csv(folder / "compliance-upper.csv", "upper", seed=1501, p_max_kPa=240.0)[
            0
        ],
        write_compliance_csv(folder / "compliance-lower.csv", "lower", seed=1601)[0],
        *write_paper_track_samples(folder),
        write_rubber_csv(folder / "rubber.csv", RUBBER_FREQUENCIES_HZ, noise_rel=0.01, seed=7),
    ]


def write_rig_samples(
    folder: Path = SAMPLES, tests=RIG_TESTS, spectrum: bool = True, drive: bool = True
):
    """The synthetic rig measurements of the true mount: time histories, a sweep drive record
    and a spectrum."""
    from hydromount.datasets.drive import sweep_drive
    from hydromount.datasets.synthetic.timehistory import drive_as_measured
    from hydromount.simulate import steady_state, sweep
    from hydromount.simulate.drive import simulate_drive

    written = []
    mount = true_mount()
    note = f"code N, trapped air {TRUE_AIR_CC} cc, rubber of rubber.csv"
    for i, (f, x_mm) in enumerate(RIG_TESTS):  # seeds and phases follow the full list
        if (f, x_mm) not in tests:
            continue
        clean = steady_state(mount, f, x_mm * 1e-3).to_timehistory()
        rec = as_measured(
            clean,
            cycles=6.4,
            sample_rate_hz=2048.0,
            start_phase_rad=0.7 + 0.9 * i,
            seed=100 + i,
            note=note,
        )
        written.append(write_timehistory(folder / "measured" / f"N_{f:g}Hz_{x_mm:g}mm.csv", rec))
    if drive:
        x = sweep_drive(**SWEEP_DRIVE)
        sim = simulate_drive(mount, x.t, x.x).to_timehistory(dict(x.metadata))
        rec = drive_as_measured(sim, seed=200, note=f"{note}; {x.metadata['drive']}")
        name = f"N_sweep_{SWEEP_DRIVE['f1']:g}-{SWEEP_DRIVE['f2']:g}Hz_0.5mm.csv"
        written.append(write_timehistory(folder / "measured" / name, rec))
    if not spectrum:
        return written
    spec = sweep(mount, SPECTRUM_FREQUENCIES_HZ, [SPECTRUM_AMPLITUDE_MM * 1e-3])
    rng = np.random.default_rng(2024)
    n = len(spec.values["frequency"])
    values = {
        "frequency": spec.values["frequency"],
        "amplitude": spec.values["amplitude"],
        # the rig's K and phi_K, read to 1 % and 0.3 degrees (1 sigma)
        "K": spec.values["K"] * (1.0 + 0.01 * rng.standard_normal(n)),
        "phi_K": spec.values["phi_K"] + np.deg2rad(0.3) * rng.standard_normal(n),
    }
    meta = {
        "source": "measured",
        "synthetic": "true",
        "truth": note,
        "noise": "K 1 %, phi_K 0.3 deg (1 sigma)",
    }
    name = f"N_spectrum_{SPECTRUM_AMPLITUDE_MM:g}mm.csv"
    written.append(write_sweep(folder / "measured" / name, values, meta))
    return written


if __name__ == "__main__":
    for path in write_bench_samples() + write_rig_samples():
        print(path.relative_to(ROOT))
