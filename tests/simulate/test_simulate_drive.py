"""``simulate --drive``: the model driven by a sampled x(t) (issue 27, DESIGN.md "Drives").

A sine through the drive is, after its transient, the periodic steady state of ``simulate``;
the command writes every time-history column on the drive's sample times; bad drives name
the sample."""

from __future__ import annotations

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.datasets.timehistory import read_timehistory
from hydromount.errors import InputError
from hydromount.simulate import steady_state
from hydromount.simulate.drive import simulate_drive

F, X, N, SECONDS = 15.0, 1.0e-3, 400, 3.0


@pytest.mark.parametrize(
    "name",
    ["kim-singh-1993-N", "kim-singh-1993-A", "kim-singh-1993-N-decoupler", "kim-singh-1993-N-gas"],
)
def test_a_sine_through_the_drive_is_the_periodic_steady_state(name):
    """The issue's criterion: the last cycle within 1e-4 of F_T's range, sample for sample.
    Both solvers step at rtol 1e-8 and the periodic one stops at a cycle change below 1e-7;
    measured 7.6e-6 (N), 2.0e-7 (A), 1.0e-6 (decoupler), 1.6e-6 (gas) after 45 cycles from the
    static state."""
    params = builtin_params(name)
    t = np.arange(int(SECONDS * F) * N + 1) / (F * N)
    got = simulate_drive(params, t, X * np.sin(2 * np.pi * F * t))
    ss = steady_state(params, F, X, samples_per_cycle=N)
    last = got.F_T[-N - 1 :]
    ref = ss.F_T  # the cycle's N + 1 samples, both ends
    assert np.max(np.abs(last - ref)) <= 1e-4 * np.ptp(ref)
    p1 = ss.p1
    assert np.max(np.abs(got.p1[-N - 1 :] - p1)) <= 1e-4 * np.ptp(p1)


def test_the_command_writes_every_column_on_the_drive_times(tmp_path, capsys):
    drive = tmp_path / "sweep.csv"
    argv = ["drive", "sweep", "--from", "5", "--to", "20", "--amplitude", "0.5", "--duration",
            "1", "-o", str(drive)]  # fmt: skip
    assert main(argv) == 0
    out = tmp_path / "predicted.csv"
    plot = tmp_path / "predicted.png"
    argv = ["simulate", "kim-singh-1993-N-decoupler", "--drive", str(drive), "-o", str(out),
            "--plot", str(plot)]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    d, p = read_timehistory(drive), read_timehistory(out)
    assert p.source == "predicted"
    np.testing.assert_array_equal(p.t, d.t)  # the drive's own sample times
    np.testing.assert_allclose(p.x, d.x, rtol=0, atol=1e-12)  # x as driven (to its digits)
    assert p.F_T is not None
    assert p.p1 is not None
    assert plot.stat().st_size > 10_000
    header = out.read_text(encoding="utf-8").splitlines()
    columns = next(line for line in header if not line.startswith("#"))
    assert "x_d [mm]" in columns  # the decoupler's declared output


@pytest.mark.parametrize(
    ("t", "x", "words"),
    [
        ([0.0], [0.0], "two"),
        ([0.0, 1e-3, 1e-3], [0.0, 1.0, 2.0], "sample 2 .* is not after sample 1"),
        ([0.0, 1e-3, 2e-3], [0.0, np.nan, 0.0], "finite"),
    ],
)
def test_bad_drives_name_what_is_wrong(t, x, words):
    with pytest.raises(InputError, match=words):
        simulate_drive(builtin_params("kim-singh-1993-N"), t, x)
