"""Uncertainty bands of K(ω), φ_K(ω): the covariance reader, linearized vs Monte-Carlo, CSV."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.covariance import recorded_covariance
from hydromount.datasets import builtin_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import InputError
from hydromount.params import MountParams
from hydromount.simulate.uncertainty import sweep_uncertainty

DYN = ["upper_chamber.trapped_air_cc", "rubber.damping_N_s_m", "rubber.stiffness_N_m"]
#: A dynamic fit's covariance as `fit dynamic` records it (σ 0.4 µl, 3 N s/m, 1 kN/m; r −0.3)
SD = np.array([4e-4, 3.0, 1e3])
CORR = np.array([[1.0, -0.3, 0.1], [-0.3, 1.0, 0.2], [0.1, 0.2, 1.0]])
COV = CORR * np.outer(SD, SD)


@pytest.fixture(scope="module")
def fitted() -> MountParams:
    d = (
        builtin_params("kim-singh-1993-N")
        .with_values({"upper_chamber.trapped_air_cc": 0.040, "rubber.damping_N_s_m": 150.0})
        .to_dict()
    )
    d["upper_chamber"]["stderr_kPa"] = [0.3, 0.2]  # a bench fit's (uncorrelated) errors
    d["track"]["paths"][0]["k_stderr_kPa_per_lpm2"] = 0.004
    d["provenance"] = {"dynamic_fit": {"free": DYN, "covariance": COV.tolist()}}
    return MountParams.from_dict(d)


def test_reader_joins_independent_blocks(fitted):
    rec = recorded_covariance(fitted)
    bench = ["upper_chamber.coefficients_kPa.0", "upper_chamber.coefficients_kPa.1",
             "track.paths.0.k_kPa_per_lpm2"]  # fmt: skip
    assert rec.names == [*DYN, *bench]
    assert_allclose(rec.matrix[:3, :3], COV)
    assert_allclose(np.diag(rec.matrix)[3:], [0.09, 0.04, 0.004**2])
    assert_allclose(rec.matrix[:3, 3:], 0.0)  # independent fits
    assert rec.sources["track.paths.0.k_kPa_per_lpm2"] == "track.paths.0.k_stderr_kPa_per_lpm2"
    sub = rec.subset(["rubber.damping_N_s_m"])
    assert_allclose(sub.matrix, [[9.0]])


def test_reader_joint_covariance_overrides(fitted):
    d = fitted.to_dict()
    d["provenance"]["joint_covariance"] = {"names": DYN[:2], "matrix": [[1e-8, 0.0], [0.0, 4.0]]}
    rec = recorded_covariance(MountParams.from_dict(d))
    assert rec.names == DYN[:2]
    with pytest.raises(InputError, match="no uncertainty"):
        recorded_covariance(builtin_params("kim-singh-1993-N"))
    d["provenance"]["joint_covariance"]["names"] = ["rubber.nope", DYN[0]]
    with pytest.raises(InputError, match="valid names"):
        recorded_covariance(MountParams.from_dict(d))


@pytest.fixture(scope="module")
def band(fitted):
    # three frequencies below, near and above the track resonance, at 1 mm
    return sweep_uncertainty(fitted, [5.0, 12.0, 20.0], [1e-3], names=DYN, samples=200, seed=0)


def test_linearized_band_matches_monte_carlo(band):
    assert band.samples_used == 200
    # 10 %: the sample σ of 200 draws scatters by 1/√(2·199) = 5 % (1σ) around the true σ; the
    # linearization itself is good to ~1 % for these error bars
    assert_allclose(band.K_std_mc, band.K_std, rtol=0.10)
    assert_allclose(band.phi_std_mc, band.phi_std, rtol=0.10)
    assert np.all(band.K_std > 0)


def test_band_is_the_sensitivity_times_sigma_for_one_entry(fitted):
    """One entry: the band is |∂K/∂θ| σ, and ∂K/∂b_r at 20 Hz is close to ω sin φ_K."""
    b = sweep_uncertainty(fitted, [20.0], [1e-3], names=["rubber.damping_N_s_m"])
    assert_allclose(b.K_std, np.abs(b.dK[..., 0]) * 3.0, rtol=1e-12)
    # F_T = ... + b_r ẋ: ∂K/∂b_r = ω sin φ_K if only the rubber term moved; the fluid path
    # responds too, so allow 20 %
    w = 2 * np.pi * 20.0
    assert_allclose(b.dK[0, 0, 0], w * np.sin(b.nominal.phi_K[0, 0]), rtol=0.2)


def test_csv_keeps_design_columns_first(band, tmp_path):
    path = band.to_csv(tmp_path / "band.csv")
    header = next(line for line in path.read_text().splitlines() if not line.startswith("#"))
    cols = header.split(",")
    assert cols[:11] == ["frequency [Hz]", "amplitude [mm]", "K [N/mm]", "phi_K [deg]",
                         "F_T0 [N]", "Q_i1 [cm^2]", "phi_qi1 [deg]", "Q_i2 [cm^2]",
                         "phi_qi2 [deg]", "p1_min [kPa]", "p1_max [kPa]"]  # fmt: skip
    assert cols[11:] == ["K_std [N/mm]", "phi_K_std [deg]", "K_std_mc [N/mm]",
                         "phi_K_std_mc [deg]"]  # fmt: skip
    back = read_sweep(path)  # still a valid sweep file
    assert_allclose(back.values["K"], band.nominal.K.ravel(), rtol=1e-9)
    lines = path.read_text().splitlines()
    rows = [r for r in lines if not r.startswith("#")][1:]
    data = np.array([[float(v) for v in r.split(",")] for r in rows])
    assert_allclose(data[:, 11], band.K_std.ravel() * 1e-3, rtol=1e-9)


def test_cli_sweep_uncertainty(fitted, tmp_path, capsys):
    import json

    from hydromount.cli import main
    from hydromount.datasets import save_params

    src = save_params(fitted, tmp_path / "fitted.toml")
    out, png = tmp_path / "s.csv", tmp_path / "s.png"
    argv = ["sweep", str(src), "--frequency", "5,12,20", "--amplitude", "1", "--uncertainty",
            "-o", str(out), "--plot", str(png), "--json"]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d["uncertainty"]["uncertain"]) == {*DYN, "upper_chamber.coefficients_kPa.0",
                                                   "upper_chamber.coefficients_kPa.1",
                                                   "track.paths.0.k_kPa_per_lpm2"}  # fmt: skip
    assert "K_std [N/mm]" in out.read_text()
    assert png.stat().st_size > 10_000
    assert main(["sweep", "kim-singh-1993-N", "--frequency", "5", "--amplitude", "1",
                 "--uncertainty"]) == 2  # fmt: skip
    assert "records no uncertainty" in capsys.readouterr().err
