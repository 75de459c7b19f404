"""Work that would take hours or all memory is refused up front with an estimate, and
implausible excitations from the command line or a study file are refused naming the option
or key (issue 31).  The refusals cost nothing: the grids are priced before they are made."""

from __future__ import annotations

import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hostile import refused

from hydromount.errors import InputError
from hydromount.grid import (
    AMPLITUDE_MM,
    BYTES_PER_POINT,
    FREQUENCY_HZ,
    SECONDS_PER_POINT,
    estimate,
    grid_values,
    one_value,
)

sys.path.insert(0, str(Path(__file__).parents[1] / "study"))
from study_files import STUDY, write_study


def _peak_bytes(fn) -> int:
    tracemalloc.start()
    try:
        fn()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_a_1e8_point_grid_is_refused_with_its_estimate(capsys):
    argv = ["sweep", "kim-singh-1993-N", "--frequency", "1:50:100000000", "--amplitude", "1"]
    line = refused("work", argv, capsys, "--frequency 1:50:100000000: 100,000,000 points")
    # the estimate is the measured cost per point times the points: 7e5 s = 8.1 days, 5 TB
    assert 1e8 * SECONDS_PER_POINT / 86400 == pytest.approx(8.1, abs=0.05)
    assert 1e8 * BYTES_PER_POINT == 5e12
    assert "would take about 8.1 days and 5 TB (7 ms and 50 kB a point)" in line
    assert "at most 20,000 points" in line

    # priced, not made: np.linspace would take 800 MB; the refusal takes under 1 MB
    def refuse():
        with pytest.raises(InputError):
            grid_values("1:50:100000000", "--frequency", FREQUENCY_HZ)

    peak = _peak_bytes(refuse)
    assert peak < 1e6


@pytest.mark.parametrize(
    "argv",
    [
        ["export", "kim-singh-1993-N", "--format", "table", "--frequency", "1:50:10000000",
         "-o", "t.csv"],
        ["sweep", "kim-singh-1993-N", "--frequency", "1:50:200", "--amplitude", "0.1:1:101"],
    ],
)  # fmt: skip
def test_exports_and_maps_over_the_budget(tmp_path, capsys, argv, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = refused("work", argv, capsys, "points would take about")
    assert not (tmp_path / "t.csv").exists()
    if "0.1:1:101" in argv:  # 200 × 101 = 20,200 points, just over 20,000
        assert "--frequency 1:50:200 × --amplitude 0.1:1:101: 20,200 points" in line


def test_the_estimate_reads_in_the_right_units():
    assert estimate(1) == "about 0.007 s and 50 kB (7 ms and 50 kB a point)"
    assert estimate(20_000).startswith("about 2.33 minutes and 1 GB")


@pytest.mark.parametrize(
    ("argv", "culprit"),
    [
        (["simulate", "kim-singh-1993-N", "--frequency", "1e5", "--amplitude", "1"],
         "--frequency: frequency 100000 Hz is outside the plausible [0.01, 10000] Hz"),
        (["simulate", "kim-singh-1993-N", "--frequency", "1e-6", "--amplitude", "1"],
         "--frequency: frequency 1e-06 Hz is outside the plausible [0.01, 10000] Hz"),
        (["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "1000"],
         "--amplitude: amplitude 1000 mm is outside the plausible (0, 100] mm"),
        (["sweep", "kim-singh-1993-N", "--frequency", "5,1e5", "--amplitude", "1"],
         "--frequency: frequency 100000 Hz"),
        (["sweep", "kim-singh-1993-N", "--frequency", "5", "--amplitude", "0.5:1000:3"],
         "--amplitude: amplitude 1000 mm"),
        (["export", "kim-singh-1993-N", "--format", "table", "--frequency", "1e-6:1:3",
          "-o", "t.csv"], "--frequency: frequency 1e-06 Hz"),
        (["tune", "kim-singh-1993-N", "--free", "track.paths.0.length_cm",
          "--target", "K_at_1e5Hz=300"], "--target K_at_1e5Hz: frequency 100000 Hz"),
        (["tune", "kim-singh-1993-N", "--free", "track.paths.0.length_cm",
          "--target", "peak_loss_deg=40", "--amplitude", "1000"], "--amplitude: amplitude 1000"),
        (["tune", "kim-singh-1993-N", "--free", "track.paths.0.length_cm",
          "--target", "peak_loss_frequency_Hz=1e6"], "--target peak_loss_frequency_Hz"),
    ],
)  # fmt: skip
def test_implausible_excitations_name_the_option(tmp_path, capsys, monkeypatch, argv, culprit):
    monkeypatch.chdir(tmp_path)
    refused("work", argv, capsys, culprit)


def test_the_plausible_ranges_end_where_they_say():
    """Both ends of each range: the end itself is in (or out, for an open end), a hair
    beyond is out."""
    assert one_value("0.01", "--frequency", FREQUENCY_HZ) == 0.01
    assert one_value("1e4", "--frequency", FREQUENCY_HZ) == 1e4
    assert one_value("100", "--amplitude", AMPLITUDE_MM) == 100.0
    for text, q in (("0.00999", FREQUENCY_HZ), ("10000.1", FREQUENCY_HZ),
                    ("100.001", AMPLITUDE_MM), ("0", AMPLITUDE_MM)):  # fmt: skip
        with pytest.raises(InputError):
            one_value(text, "--x", q)
    np.testing.assert_array_equal(grid_values("1:3:3", "--frequency", FREQUENCY_HZ), [1, 2, 3])


@pytest.mark.parametrize(
    ("edit", "culprit"),
    [
        (('frequency = "4:24:6"', 'frequency = "1:50:100000000"'),
         "key 'grid.frequency': grid.frequency 1:50:100000000: 100,000,000 points would take"),
        (('frequency = "4:24:6"', 'frequency = "4:1e5:6"'),
         "key 'grid.frequency': frequency 100000 Hz is outside the plausible"),
        (("amplitude = [0.5, 1.0]", "amplitude = [0.5, 1000.0]"),
         "key 'grid.amplitude': amplitude 1000 mm is outside"),
        (("n = 2", "n = 1000000000"),
         "key 'grid': 3,000,000,000 variants × 12 map points: 36,000,000,000 points"),
    ],
)  # fmt: skip
def test_a_study_file_that_asks_too_much(tmp_path, capsys, edit, culprit):
    path = write_study(tmp_path, STUDY.replace(*edit))
    line = refused("work", ["study", path, "-o", tmp_path / "out"], capsys, culprit)
    assert str(path) in line
    assert not (tmp_path / "out").exists()
