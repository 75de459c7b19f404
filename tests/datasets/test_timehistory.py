"""Time-history and sweep files: write, read back, units, bad input."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets.sweepfile import read_sweep, write_sweep
from hydromount.datasets.timehistory import TimeHistory, read_timehistory, write_timehistory
from hydromount.errors import InputError


def test_timehistory_round_trip(tmp_path):
    t = np.linspace(0, 0.2, 101)
    th = TimeHistory(
        t=t,
        x=0.5e-3 * np.sin(2 * np.pi * 10 * t),
        F_T=300 * np.sin(2 * np.pi * 10 * t + 0.3),
        frequency_hz=10.0,
        amplitude_m=0.5e-3,
        signals={"p1": 1.1e5 + 1e4 * np.sin(20 * t), "q_i1": 1e-4 * np.cos(20 * t)},
        preload_n=-1200.0,
        channel="N",
        source="predicted",
    )
    back = read_timehistory(write_timehistory(tmp_path / "th.csv", th))
    # 10 significant digits are written
    assert_allclose(back.x, th.x, rtol=1e-9, atol=1e-15)
    assert_allclose(back.F_T, th.F_T, rtol=1e-9, atol=1e-9)
    assert_allclose(back.p1, th.signals["p1"], rtol=1e-9)
    assert_allclose(back.signals["q_i1"], th.signals["q_i1"], rtol=1e-9, atol=1e-16)
    assert (back.frequency_hz, back.amplitude_m, back.preload_n) == (10.0, 0.5e-3, -1200.0)
    assert (back.channel, back.source) == ("N", "predicted")


def test_timehistory_units_and_left_out_rows(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text(
        "# hydromount: timehistory\n# frequency: 15 Hz\n# amplitude: 0.02 in\n"
        "t [ms],x [in],F_T [lbf],p1 [psi]\n0,0,0,14.7\n1,0.001,1,\n2,0.002,2,14.0\n"
    )
    th = read_timehistory(f)
    assert_allclose(th.amplitude_m, 0.508e-3)
    assert_allclose(th.t, [0.0, 0.002])
    assert_allclose(th.F_T, [0.0, 2 * 4.4482216152605])
    assert [(r.row, r.reason) for r in th.rows_left_out] == [(6, "column 'p1 [psi]': empty")]


def test_timehistory_needs_frequency(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text(
        "# hydromount: timehistory\n# amplitude: 1 mm\nt [s],x [mm],F_T [N]\n0,0,0\n1,1,1\n"
    )
    with pytest.raises(InputError, match=r"m\.csv: missing metadata line '# frequency: \.\.\.'"):
        read_timehistory(f)


def test_sweep_round_trip(tmp_path):
    vals = {
        "frequency": np.array([1.0, 2.0]),
        "amplitude": np.array([1e-3, 1e-3]),
        "K": np.array([3e5, 3.2e5]),
        "phi_K": np.array([0.1, 0.2]),
    }
    back = read_sweep(write_sweep(tmp_path / "s.csv", vals))
    for k, v in vals.items():
        assert_allclose(back.values[k], v, rtol=1e-9)
