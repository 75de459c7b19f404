"""SweepResult's table, CSV, frame, summary and peak against the per-point values it was built
from (a synthetic result: every number is known, nothing is integrated), and the predictor of
the continuation against exact polynomial extrapolation."""

import csv

import numpy as np
import pytest

from hydromount.simulate.sweep import (
    PREDICTOR_ORDER,
    STATUS_FAILED,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    SweepResult,
    _predict,
)
from hydromount.simulate.sweep_result import _argmax, _finite_max

F = np.array([5.0, 10.0, 20.0])
X = np.array([0.5e-3, 2e-3])
P_V = 7.4e3  # the default vapour pressure (water at 40 °C) [Pa]


def _result(J=2, failed=True, **kw):
    """3 frequencies × 2 amplitudes with distinct numbers in every cell; (0, 1) failed (NaN),
    (2, 0) not converged; p1_min at or below p_v at (1, 0) and (1, 1) (cavitation)."""
    nf, na = len(F), len(X)
    idx = np.arange(nf * na, dtype=float).reshape(nf, na)
    K = 2e5 + 1e4 * idx  # [N/m]
    phi = np.radians(5.0 + 7.0 * idx)  # peak at (2, 1): 40 deg
    phi[1, 1] = np.radians(80.0)  # ... made the peak at 10 Hz, 2 mm
    f0 = -3.0 - idx
    Q = (1e-3 + 1e-4 * idx)[:, :, None] * np.exp(1j * (0.1 + 0.2 * np.arange(J)))[None, None, :]
    Q = Q * (1 + 0.1 * idx)[:, :, None]
    pmin = 5e4 + 1e4 * idx
    pmin[1, 0] = P_V  # exactly at the floor: cavitates
    pmin[1, 1] = 1e3
    pmax = 2e5 + 1e3 * idx
    conv = np.ones((nf, na), bool)
    conv[2, 0] = False
    cyc = 3 + idx.astype(int)
    dlt = 1e-9 * (1 + idx)
    dlt[2, 0] = 3e-6  # the not-converged point's change: the largest
    steps = 100 + idx.astype(int)
    status = np.where(conv, STATUS_OK, STATUS_NOT_CONVERGED).astype(object)
    if failed:
        for a in (K, phi, f0, pmin, pmax, dlt):
            a[0, 1] = np.nan
        Q[0, 1] = np.nan
        conv[0, 1] = False
        status[0, 1] = f"{STATUS_FAILED}: the lower chamber law (Eq. 16) holds for V2 > 0 only"
    return SweepResult(
        "code-x", F.copy(), X.copy(), K, phi, f0, Q, pmin, pmax, conv, cyc, dlt, steps, 1e-7,
        1.25, status=status, **kw,
    )  # fmt: skip


def test_status_defaults_from_converged_and_counts():
    """Without a status, a point is 'ok' where it converged and 'not-converged' elsewhere; the
    counts are those of the status column, 'failed: <reason>' counted as failed."""
    r = _result(failed=False)
    r2 = SweepResult(*[getattr(r, n) for n in (
        "params_name", "frequencies_hz", "amplitudes_m", "K", "phi_K", "F_T0", "Q", "p1_min",
        "p1_max", "converged", "cycles", "delta_F", "steps", "tol", "seconds")])  # fmt: skip
    assert r2.status.tolist() == [["ok", "ok"], ["ok", "ok"], ["not-converged", "ok"]]
    assert r2.status_counts() == {"ok": 5, "not-converged": 1, "failed": 0}
    assert not r2.failed.any()
    f = _result()
    assert f.status_counts() == {"ok": 4, "not-converged": 1, "failed": 1}
    assert f.failed.tolist() == [[False, True], [False, False], [False, False]]


def test_values_are_frequency_major_rows_of_the_grids():
    """values: one row per point, frequency-major (row i·na + j is frequency i, amplitude j),
    Q_i* split into modulus and angle per path (SI: N/m, rad, m^2, Pa)."""
    r = _result()
    v = r.values
    assert v["frequency"].tolist() == [5.0, 5.0, 10.0, 10.0, 20.0, 20.0]
    assert v["amplitude"].tolist() == [0.5e-3, 2e-3] * 3
    for i in range(3):
        for j in range(2):
            row = 2 * i + j
            for name, grid in (("K", r.K), ("phi_K", r.phi_K), ("F_T0", r.F_T0),
                               ("p1_min", r.p1_min), ("p1_max", r.p1_max)):  # fmt: skip
                np.testing.assert_equal(v[name][row], grid[i, j])
            for p in (1, 2):
                q = r.Q[i, j, p - 1]
                # (numpy's and Python's modulus differ in the last bit)
                np.testing.assert_allclose(v[f"Q_i{p}"][row], abs(q), rtol=1e-15)
                np.testing.assert_allclose(v[f"phi_qi{p}"][row], np.angle(q), rtol=1e-15)
    assert "X_d" not in v
    assert "gas_mean" not in v


def test_one_path_has_a_zero_second_path_and_optional_columns_appear():
    """A one-path track: Q_i2 and φ_qi2 are 0 (not NaN, not the first path's); the plate's X_d
    and the gas model's mean are columns exactly when the result holds them."""
    xd, gas = np.full((3, 2), 1.5e-4), np.arange(6.0).reshape(3, 2) * 1e-7
    r = _result(J=1, outputs={"X_d": xd, "gas_mean": gas})
    v = r.values
    assert v["Q_i2"].tolist() == [0.0] * 6
    assert v["phi_qi2"].tolist() == [0.0] * 6
    np.testing.assert_equal(v["Q_i1"], np.abs(r.Q[:, :, 0].ravel()))
    assert v["X_d"].tolist() == xd.ravel().tolist()
    assert v["gas_mean"].tolist() == gas.ravel().tolist()


def _read(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    meta = dict(line[2:].split(": ", 1) for line in lines if line.startswith("# ") and ": " in line)
    rows = list(csv.reader([line for line in lines if not line.startswith("#")]))
    return meta, rows[0], rows[1:]


def test_csv_in_its_units_with_status_cavitation_and_metadata(tmp_path):
    """The CSV's cells are the SI values in the header's units (K in N/mm, φ in degrees, X in
    mm, Q in cm^2, p in kPa), a failed point's numbers empty and its reason in 'status'; the
    cavitation column is 1 where p1_min ≤ p_v; the metadata count what the grids hold."""
    r = _result(metadata={"note": "synthetic", "tol": "overridden"})
    path = r.to_csv(tmp_path / "s.csv")
    meta, header, rows = _read(path)
    assert header == ["frequency [Hz]", "amplitude [mm]", "K [N/mm]", "phi_K [deg]", "F_T0 [N]",
                      "Q_i1 [cm^2]", "phi_qi1 [deg]", "Q_i2 [cm^2]", "phi_qi2 [deg]",
                      "p1_min [kPa]", "p1_max [kPa]", "cavitation [-]", "status"]  # fmt: skip
    assert len(rows) == 6
    scale = {"frequency [Hz]": 1, "amplitude [mm]": 1e3, "K [N/mm]": 1e-3, "phi_K [deg]": None,
             "F_T0 [N]": 1, "Q_i1 [cm^2]": 1e4, "phi_qi1 [deg]": None, "Q_i2 [cm^2]": 1e4,
             "phi_qi2 [deg]": None, "p1_min [kPa]": 1e-3, "p1_max [kPa]": 1e-3}  # fmt: skip
    v = r.values
    for k, row in enumerate(rows):
        for c, name in enumerate(header[:11]):
            si = v[name.split(" ")[0]][k]
            if not np.isfinite(si):
                assert row[c] == ""
                continue
            want = np.degrees(si) if scale[name] is None else si * scale[name]
            # written with 10 significant digits
            assert float(row[c]) == pytest.approx(want, rel=1e-9, abs=1e-12)
        assert row[-1] == str(r.status.ravel()[k])
    assert [row[11] for row in rows] == ["0", "0", "1", "1", "0", "0"]  # p1_min <= 7.4 kPa
    assert meta["source"] == "predicted"
    assert meta["generator"] == "hydromount sweep"
    assert meta["params"] == "code-x"
    assert meta["tol"] == "overridden"  # the caller's metadata wins
    assert meta["note"] == "synthetic"
    assert meta["converged"] == "4 of 6 points"
    assert meta["status"] == "4 ok, 1 not-converged, 1 failed"
    assert meta["vapour_pressure"] == "7.4 kPa"
    assert meta["cavitation"] == "2 of 6 points"
    # without a name or metadata: no params line, the tol as given
    r.params_name, r.metadata = None, {}
    meta, _h, _r = _read(r.to_csv(tmp_path / "t.csv"))
    assert "params" not in meta
    assert meta["tol"] == "1e-07"


def test_to_pandas_columns_are_the_csv_units():
    """to_pandas: the CSV's columns, all of them in its order (cavitation and status last, as
    the CSV has them), with the same SI → unit scales (φ_K in degrees, K in N/mm)."""
    pytest.importorskip("pandas")
    r = _result(outputs={"X_d": np.full((3, 2), 2e-4)})
    df = r.to_pandas()
    assert list(df.columns) == ["frequency [Hz]", "amplitude [mm]", "K [N/mm]", "phi_K [deg]",
                                "F_T0 [N]", "Q_i1 [cm^2]", "phi_qi1 [deg]", "Q_i2 [cm^2]",
                                "phi_qi2 [deg]", "p1_min [kPa]", "p1_max [kPa]",
                                "X_d [mm]", "cavitation [-]", "status"]  # fmt: skip
    assert df["status"].tolist() == [str(v) for v in r.status.ravel()]
    assert df["cavitation [-]"].tolist() == r.cavitation.ravel().astype(float).tolist()
    np.testing.assert_allclose(df["K [N/mm]"], r.K.ravel() / 1e3, rtol=1e-12)
    np.testing.assert_allclose(df["phi_K [deg]"], np.degrees(r.phi_K.ravel()), rtol=1e-12)
    np.testing.assert_allclose(df["amplitude [mm]"], [0.5, 2.0] * 3, rtol=1e-12)
    np.testing.assert_allclose(df["X_d [mm]"], 0.2, rtol=1e-12)


def test_to_dict_and_summary_against_the_arrays():
    """to_dict: counts, ranges, the failed points, the largest finite Δ and φ_K and where (the
    NaN of the failed point is skipped); summary says the same numbers."""
    r = _result()
    d = r.to_dict()
    assert d["params"] == "code-x"
    assert d["points"] == 6
    assert d["frequencies_Hz"] == [5.0, 20.0, 3]
    assert d["amplitudes_mm"] == [0.5, 2.0, 2]
    assert d["converged_points"] == 4
    assert d["status"] == {"ok": 4, "not-converged": 1, "failed": 1}
    assert d["cavitation_points"] == 2
    assert d["vapour_pressure_kPa"] == pytest.approx(7.4)
    assert d["failed"] == [{"frequency_Hz": 5.0, "amplitude_mm": 2.0,
                            "status": str(r.status[0, 1])}]  # fmt: skip
    assert d["max_delta_F"] == 3e-6
    assert d["tol"] == 1e-7
    assert d["peak_phi_K_deg"] == pytest.approx(80.0, rel=1e-12)
    assert (d["peak_phi_K_frequency_Hz"], d["peak_phi_K_amplitude_mm"]) == (10.0, 2.0)
    assert d["seconds"] == 1.25
    s = r.summary()
    assert s == (
        "sweep of code-x: 6 points (3 frequencies × 2 amplitudes) in 1.25 s; 4 converged "
        "(tol 1e-07, largest cycle-to-cycle change of F_T 3.0e-06); 4 ok, 1 not-converged, "
        "1 failed; peak loss angle 80.00 deg at 10 Hz, X = 2 mm"
    )
    assert repr(r) == (
        "SweepResult(params='code-x', frequencies=3, amplitudes_mm=(0.5, 2), converged='4 of 6')"
    )


def test_a_map_without_results_says_so():
    """Every point failed: no peak (None, 'none'), no Δ (None, printed nan), the peak's
    location the first point (0, 0), the loss-angle curve's peak the first frequency."""
    r = _result()
    for a in (r.K, r.phi_K, r.delta_F, r.p1_min):
        a[:] = np.nan
    r.status[:] = f"{STATUS_FAILED}: x"
    r.converged[:] = False
    r.params_name = None
    d = r.to_dict()
    assert d["peak_phi_K_deg"] is None
    assert d["max_delta_F"] is None
    assert (d["peak_phi_K_frequency_Hz"], d["peak_phi_K_amplitude_mm"]) == (5.0, 0.5)
    assert len(d["failed"]) == 6
    s = r.summary()
    assert s.startswith("sweep of mount: 6 points")
    assert "change of F_T nan)" in s
    assert s.endswith("; 0 ok, 0 not-converged, 6 failed; peak loss angle none (no point has a "
                      "result)")  # fmt: skip
    f, phi = r.peak_loss_angle()
    assert f == 5.0
    assert np.isnan(phi)


def test_peak_loss_angle_is_the_argmax_of_its_column():
    """peak_loss_angle(j): the frequency of the largest φ_K of amplitude j (NaN skipped),
    default the last amplitude."""
    r = _result()
    for j in (0, 1, -1):
        col = r.phi_K[:, j]
        i = int(np.nanargmax(col))
        assert r.peak_loss_angle(j) == (F[i], col[i])
    assert r.peak_loss_angle() == (10.0, pytest.approx(np.radians(80.0)))
    assert r.peak_loss_angle(0) == (20.0, pytest.approx(np.radians(5.0 + 7.0 * 4)))


def test_cavitation_follows_the_vapour_pressure_set():
    """cavitation: p1_min ≤ p_v, with the threshold the result holds (7.4 kPa by default)."""
    r = _result()
    assert r.vapour_pressure_pa == P_V
    assert r.cavitation.sum() == 2
    r.vapour_pressure_pa = 1e5  # every finite p1_min is below 100 kPa
    assert r.cavitation.tolist() == [[True, False], [True, True], [True, True]]


def test_finite_max_and_argmax_skip_nan():
    """The largest finite entry and its index; None and (0, 0) when there is none."""
    a = np.array([[np.nan, 2.0], [7.0, -np.inf]])
    assert _finite_max(a) == 7.0
    assert _argmax(a) == (1, 0)
    assert _argmax(np.array([[1.0, np.nan], [3.0, 9.0]])) == (1, 1)
    assert _finite_max(np.full((2, 2), np.nan)) is None
    assert _argmax(np.full((2, 2), np.nan)) == (0, 0)


def test_predictor_is_exact_lagrange_extrapolation():
    """_predict through k points reproduces a polynomial of degree k − 1 exactly: a cubic in f
    from 4 frequencies (PREDICTOR_ORDER + 1), per state entry, to rounding (1e-10 relative:
    weights of a few units on values of order 1e2)."""
    assert PREDICTOR_ORDER == 3
    assert _predict([], [], 10.0) is None
    fs = [4.0, 5.5, 7.0, 9.0]

    def y(f):  # (2 lanes, 3 states): a different cubic in each entry
        c = np.arange(24.0).reshape(4, 2, 3) / 7.0 - 1.0
        return sum(c[p] * f**p for p in range(4))

    ys = [y(f) for f in fs]
    for f_next in (11.0, 9.5, 4.0):
        np.testing.assert_allclose(_predict(fs, ys, f_next), y(f_next), rtol=1e-10, atol=1e-9)
    # one point: the constant; two: the line through them
    np.testing.assert_array_equal(_predict([4.0], [ys[0]], 11.0), ys[0])
    lin = _predict(fs[:2], ys[:2], 11.0)
    np.testing.assert_allclose(lin, ys[0] + (ys[1] - ys[0]) * (11.0 - 4.0) / 1.5, rtol=1e-12)
    # fewer frequencies than states: a caller's slip, refused
    with pytest.raises(ValueError, match="zip"):
        _predict(fs[:2], ys[:3], 11.0)


def test_plot_overlays_this_sweep_and_the_others(monkeypatch, tmp_path):
    """plot(path, others, labels): one figure of this sweep first, then the others, with the
    labels, drawn by plots.plot_sweep_results (recorded here, not drawn)."""
    import hydromount.simulate.plots as plots

    drawn = []
    monkeypatch.setattr(plots, "plot_sweep_results", lambda *a: drawn.append(a) or "fig")
    r, o = _result(), _result(J=1)
    assert r.plot(tmp_path / "k.png", others=(o,), labels=["a", "b"]) == "fig"
    assert r.plot() == "fig"
    (res1, path1, lab1), (res2, path2, lab2) = drawn
    assert res1[0] is r
    assert res1[1] is o
    assert len(res1) == 2
    assert (path1, lab1) == (tmp_path / "k.png", ["a", "b"])
    assert len(res2) == 1
    assert res2[0] is r
    assert path2 is None
    assert lab2 is None
