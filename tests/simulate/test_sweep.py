"""Sweeps: the paper's Fig. 10 trends, agreement with single points, the CSV, the backends."""

import warnings

import numpy as np
import pytest

from hydromount.components import kernelfn
from hydromount.datasets.sweepfile import read_sweep, sweep_columns
from hydromount.errors import RangeWarning
from hydromount.simulate import plot_sweeps, steady_state, sweep

F_FIG10 = np.arange(4.0, 31.0, 1.0)


@pytest.fixture(scope="module")
def fig10(params_n, params_a):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)  # code A exceeds 23 lpm above ~25 Hz
        return sweep(params_n, F_FIG10, [1e-3]), sweep(params_a, F_FIG10, [1e-3])


def test_fig10_trends(fig10):
    """From code N to code A (shorter l_i): the peak-loss-angle frequency rises and the peak
    loss angle falls (section 5.5, Fig. 10), at X = 1 mm."""
    (f_n, phi_n), (f_a, phi_a) = (r.peak_loss_angle() for r in fig10)
    assert f_a > f_n
    assert phi_a < phi_n
    assert all(r.converged.all() for r in fig10)


def test_sweep_equals_single_points(params_n):
    f, x = [6.0, 13.0, 27.0], [0.2e-3, 0.9e-3]
    r = sweep(params_n, f, x)
    for i, fi in enumerate(f):
        for j, xj in enumerate(x):
            ss = steady_state(params_n, fi, xj)
            # continuation and a start from rest reach the same periodic state; both are
            # converged to tol = 1e-7, so K agrees far inside the 1e-4 target
            np.testing.assert_allclose(r.K[i, j], ss.K_N_m, rtol=1e-6)
            np.testing.assert_allclose(r.phi_K[i, j], ss.phi_K_rad, atol=1e-6)
            np.testing.assert_allclose(r.Q[i, j], ss.Q, rtol=1e-5)
            np.testing.assert_allclose(r.p1_min[i, j], ss.p1_min_pa, rtol=2e-3)


def test_csv_and_plot(params_n, tmp_path):
    r = sweep(params_n, [5.0, 10.0], [0.5e-3, 1e-3])
    back = read_sweep(r.to_csv(tmp_path / "s.csv"))
    assert set(back.values) == {c[0] for c in sweep_columns()} - {"X_d", "gas_mean"}  # base model
    np.testing.assert_allclose(back.values["K"], r.values["K"], rtol=1e-9)
    np.testing.assert_allclose(back.values["amplitude"], [0.5e-3, 1e-3, 0.5e-3, 1e-3])
    for v in r.values.values():
        assert np.all(np.isfinite(v))
    assert plot_sweeps([r, r], tmp_path / "k.png", labels=["a", "b"]).exists()


@pytest.mark.skipif(not kernelfn.HAVE_NUMBA, reason="numba not installed")
def test_numba_and_python_paths_agree(params_n):
    # the same function compiled and interpreted: same step sequence, same numbers
    a = steady_state(params_n, 45.0, 0.3e-3, backend="numba", samples_per_cycle=32)
    b = steady_state(params_n, 45.0, 0.3e-3, backend="python", samples_per_cycle=32)
    assert a.cycles == b.cycles
    assert a.steps_per_cycle == b.steps_per_cycle
    np.testing.assert_allclose(b.K_N_m, a.K_N_m, rtol=1e-12)
    np.testing.assert_allclose(b.phi_K_rad, a.phi_K_rad, atol=1e-12)
    np.testing.assert_allclose(b.harmonics.amplitude, a.harmonics.amplitude, rtol=1e-10)
    np.testing.assert_allclose(b.p1, a.p1, rtol=1e-12)


def test_backend_switch(monkeypatch):
    from hydromount.simulate import default_backend

    monkeypatch.setenv("HYDROMOUNT_NO_NUMBA", "1")
    assert default_backend() == "python"
    monkeypatch.setenv("HYDROMOUNT_NO_NUMBA", "0")
    assert default_backend() == ("numba" if kernelfn.HAVE_NUMBA else "python")
