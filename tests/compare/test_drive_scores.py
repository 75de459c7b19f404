"""drive_scores and plot_drive against constructed truth (no simulator)."""

import io
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.compare.drive import COHERENCE_MIN, drive_scores
from hydromount.compare.drive_plot import plot_drive
from hydromount.compare.scores import fit_percent, nrmse
from hydromount.errors import InputError

FS_HZ = 2000.0
K_N_M, B_N_S_M = 2.0e5, 300.0
LINES_HZ = np.arange(4, 101, 2)  # a 1 s periodic multisine, even lines only (test_frf says why)


def record(periods=6, seed=7):
    """t, x and a measured {F_T, p1} of a Kelvin–Voigt mount on a 4–100 Hz multisine."""
    rng = np.random.default_rng(seed)
    t = np.arange(round(periods * FS_HZ)) / FS_HZ
    w = 2 * np.pi * LINES_HZ
    arg = np.outer(t, w) + rng.uniform(0, 2 * np.pi, len(w))
    amp = 0.5e-3 * np.sqrt(2.0 / len(w))
    x = amp * np.cos(arg).sum(axis=1)
    v = -(amp * w * np.sin(arg)).sum(axis=1)
    return t, x, {"F_T": K_N_M * x + B_N_S_M * v + 800.0, "p1": 101.3e3 - 4e7 * x}


def test_a_perfect_prediction_scores_perfectly():
    t, x, meas = record()
    res = drive_scores(t, x, meas, dict(meas))
    d = res.to_dict()
    assert d["F_T"] == {"nrmse": 0.0, "fit_percent": 100.0}
    assert d["p1"] == {"nrmse": 0.0, "fit_percent": 100.0}
    assert d["frf_K_error_percent"] == 0.0
    assert d["frf_phi_error_deg"] == 0.0
    lo, hi = d["frf_band_Hz"]
    # the estimated band: the lines 4–100 Hz and their Hann skirts one bin either side
    assert d["frf_drive_band_Hz"] == [3.0, 101.0]
    assert 3.0 <= lo <= 4.0
    assert 100.0 <= hi <= 101.0
    assert d["frf_reason"] is None
    assert d["frf_frequencies_used"] == 99  # 3..101 Hz: noise-free, every bin γ² = 1
    json.dumps(d)  # a JSON object as it stands: no NaN, no arrays


def test_a_prediction_two_percent_stiffer():
    """F_pred = 1.02 F_meas: H1 is linear in F, so K_pred / K_meas = 1.02 at every bin, to
    roundoff; the time-domain scores are those of the existing laws on the mean-free F_T."""
    t, x, meas = record()
    pred = {"F_T": 1.02 * meas["F_T"]}
    d = drive_scores(t, x, meas, pred).to_dict()
    assert_allclose(d["frf_K_error_percent"], 2.0, rtol=1e-9)
    assert_allclose(d["frf_phi_error_deg"], 0.0, atol=1e-9)
    keep = t >= 0.1
    m = meas["F_T"][keep] - meas["F_T"][keep].mean()
    assert_allclose(d["F_T"]["nrmse"], nrmse(m, 1.02 * m), rtol=1e-12)
    assert_allclose(d["F_T"]["fit_percent"], 98.0, rtol=1e-12)  # ‖0.02 m‖ / ‖m‖
    assert_allclose(d["F_T"]["fit_percent"], fit_percent(m, 1.02 * m), rtol=1e-12)
    assert d["p1"] is None  # the prediction has no p1


def test_a_delayed_prediction_has_the_phase_error_of_its_delay():
    """White x (flat S_xx), F = k x, the prediction F delayed by τ = 1 ms (2 samples).

    Per bin Δφ = −360 f τ: for a flat spectrum the Welch average keeps the phase centred, and
    the windowed segments of F(t − τ) and F(t) differ by the window's shift, a relative
    mismatch ‖w(t + τ) − w(t)‖/‖w‖ = √(4π²/3) τ/L = 3.6e-3 per segment (Hann); tolerance: that
    much phase (0.21°) per bin, no credit taken for the ~60 segments' averaging.  |K| is off by
    the same order: K error under 0.36 %."""
    n, tau_samples = 60 * int(FS_HZ), 2
    tau = tau_samples / FS_HZ
    rng = np.random.default_rng(11)
    x = 1e-4 * rng.standard_normal(n)
    t = np.arange(n) / FS_HZ
    meas = {"F_T": K_N_M * x}
    pred = {"F_T": np.roll(meas["F_T"], tau_samples)}  # the wrapped samples fall in the skip
    res = drive_scores(t, x, meas, pred, band_hz=(5.0, 200.0))
    d = res.to_dict()
    f = res.measured_frf.f[res.used]
    assert_allclose([f[0], f[-1]], [5.0, 200.0], rtol=1e-12)  # the given band, all coherent
    assert len(f) == 196
    tol_deg = np.degrees(np.sqrt(4 * np.pi**2 / 3) * tau / 1.0)
    assert_allclose(res.phi_error_deg[res.used], -360 * f * tau, atol=tol_deg)
    assert_allclose(d["frf_phi_error_deg"], 360 * np.median(f) * tau, atol=tol_deg)
    assert d["frf_K_error_percent"] < 100 * np.sqrt(4 * np.pi**2 / 3) * tau
    assert_allclose(d["frf_band_Hz"], [5.0, 200.0], rtol=1e-12)
    assert d["frf_drive_band_given"] is True


def test_the_skip_removes_the_start():
    """A prediction wrong only in its first 0.1 s (a start transient) scores perfectly with
    the default skip, and not without it; a sample at t0 + skip is kept."""
    t, x, meas = record()
    pred = {k: v.copy() for k, v in meas.items()}
    start = t < 0.1
    pred["F_T"][start] += 500.0 * np.exp(-t[start] / 0.02)
    pred["p1"][start] -= 20e3
    d = drive_scores(t, x, meas, pred).to_dict()
    assert d["F_T"] == {"nrmse": 0.0, "fit_percent": 100.0}
    assert d["p1"] == {"nrmse": 0.0, "fit_percent": 100.0}
    assert d["frf_K_error_percent"] == 0.0  # the FRF skips it too
    d0 = drive_scores(t, x, meas, pred, skip_s=0.0).to_dict()
    assert d0["F_T"]["nrmse"] > 0.01
    assert d0["frf_K_error_percent"] > 0.0
    pred["F_T"][200] += 1.0  # t = 0.1 s exactly: the first sample scored
    assert drive_scores(t, x, meas, pred).to_dict()["F_T"]["nrmse"] > 0.0


def test_no_coherent_frequency_gives_none_with_a_reason():
    """F independent of x: γ² ≈ 1/n_d ≪ 0.9 everywhere; the FRF scores are None, not an
    error, and the time-domain scores stand."""
    t, x, _meas = record()
    rng = np.random.default_rng(5)
    noise = {"F_T": 100.0 * rng.standard_normal(len(t))}
    res = drive_scores(t, x, noise, noise)
    d = res.to_dict()
    assert d["frf_K_error_percent"] is None
    assert d["frf_phi_error_deg"] is None
    assert d["frf_band_Hz"] is None
    assert d["frf_frequencies_used"] == 0
    assert f"γ² ≥ {COHERENCE_MIN:g}" in d["frf_reason"]
    assert res.reason == d["frf_reason"]
    assert d["F_T"]["fit_percent"] == 100.0
    json.dumps(d)
    assert "frf_K_error_percent=None" in repr(res)


def test_errors_name_what_is_wrong():
    t, x, meas = record(periods=1.05)
    with pytest.raises(InputError, match=r"shorter than one segment.*after the first 0\.1 s"):
        drive_scores(t, x, meas, meas, label="drive.csv")
    t, x, meas = record()
    with pytest.raises(InputError, match="predicted record has no F_T"):
        drive_scores(t, x, meas, {"p1": meas["p1"]})
    with pytest.raises(InputError, match="shape"):
        drive_scores(t, x, meas, {"F_T": meas["F_T"][:-1]})
    with pytest.raises(InputError, match="leaves 0 of"):
        drive_scores(t, x, meas, meas, skip_s=10.0)
    with pytest.raises(InputError, match="0 ≤ lo < hi"):
        drive_scores(t, x, meas, meas, band_hz=(50.0, 10.0))


def test_the_figure_draws_and_saves():
    t, x, meas = record()
    res = drive_scores(t, x, meas, {"F_T": 1.02 * meas["F_T"]})
    buf = io.BytesIO()
    fig = plot_drive(res, buf, title="data/drive.csv")
    assert buf.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"
    axes = fig.get_axes()
    assert [a.get_xscale() for a in axes[1:4]] == ["log"] * 3
    assert axes[0].get_xlabel() == "t [s]"
    assert axes[3].get_ylabel() == "γ² [-]"
    assert "drive.csv" in fig.get_suptitle()
    cols = res.to_pandas().columns
    assert "K_predicted [N/mm]" in cols
    assert "used" in cols
