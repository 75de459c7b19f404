"""The shipped sample data is what scripts/make_sample_data.py makes, and is marked synthetic."""

import importlib.util
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose

from hydromount.datasets.table import read_table
from hydromount.datasets.timehistory import read_timehistory
from hydromount.reports.demo import sample_files

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "make_sample_data.py"


def _script():
    spec = importlib.util.spec_from_file_location("make_sample_data", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_shipped_file_is_marked_synthetic():
    files = sorted(sample_files().rglob("*.csv"))
    # 2 compliance, 4 track, 1 rubber, 5 rig records, 1 sweep drive record, 1 spectrum
    assert len(files) == 14
    for f in files:
        assert (
            read_table(f, ("compliance", "track", "rubber", "timehistory", "sweep")).meta(
                "synthetic"
            )
            == "true"
        ), f.name


def test_bench_samples_are_reproduced_exactly(tmp_path):
    for made in _script().write_bench_samples(tmp_path):
        assert (sample_files() / made.name).read_bytes() == made.read_bytes(), made.name


def test_a_rig_sample_is_reproduced(tmp_path):
    made, *others = _script().write_rig_samples(
        tmp_path, tests=[(15.0, 0.5)], spectrum=False, drive=False
    )
    assert not others
    new = read_timehistory(made)
    old = read_timehistory(sample_files() / "measured" / made.name)
    for name in ("x", "F_T"):
        a, b = getattr(new, name), getattr(old, name)
        # the simulator's numba and interpreted paths agree to 1e-12 and the file keeps 10
        # significant digits: 1e-8 of the signal's range is far above both
        assert_allclose(a, b, rtol=0, atol=1e-8 * np.ptp(b))
    assert_allclose(new.p1, old.p1, rtol=1e-8)


def test_the_drive_sample_is_reproduced(tmp_path):
    (made,) = _script().write_rig_samples(tmp_path, tests=[], spectrum=False, drive=True)
    new = read_timehistory(made)
    old = read_timehistory(sample_files() / "measured" / made.name)
    assert new.excitation == old.excitation == "drive"
    assert_allclose(new.t, old.t, rtol=0, atol=1e-12)
    for name in ("x", "F_T", "p1"):
        a, b = getattr(new, name), getattr(old, name)
        # the compiled drive loop is deterministic here; elsewhere another roundoff may change
        # the step sequence, and at the trapped-air kinks (V1 crossing 0, where F_T is ~1e3
        # times as sensitive to V1) the integrator's own error at rtol 1e-8 is up to 2.2e-4 of
        # F_T's range (benchmarks/drive.py): 1e-3 of the range holds that; a changed model
        # moves F_T by per cent
        assert_allclose(a, b, rtol=0, atol=1e-3 * np.ptp(b))
