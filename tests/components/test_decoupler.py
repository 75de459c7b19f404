"""The decoupler (DESIGN.md, "Model extensions"): limits, switching, Fig. 9's observation,
the linear model, the energy balance, the outputs."""

from dataclasses import replace

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.datasets.timehistory import read_timehistory, write_timehistory
from hydromount.simulate import equilibrium, linear_stiffness, steady_state, sweep


@pytest.fixture(scope="module")
def params_d():
    return load_params("kim-singh-1993-N-decoupler")


def test_parameter_section(params_d):
    d = params_d.section("decoupler")
    assert (d.area_cm2, d.gap_mm, d.mass_g) == (12.0, 0.5, 10.0)
    assert (d.damping_N_s_m, d.stiffness_N_m, d.stop_stiffness_N_m) == (5.0, 2000.0, 5e5)
    assert params_d.get("decoupler.gap_mm") == 0.5
    assert "decoupler.area_cm2" in params_d.numeric_paths()
    # the static state has x_d = 0: the same V̄1, V̄2, p̄ as the plain mount
    base = load_params("kim-singh-1993-N")
    assert equilibrium(params_d).to_dict() == equilibrium(base).to_dict()


def test_bad_key_names_the_key(params_d):
    from hydromount.errors import InputError

    d = params_d.to_dict()
    d["decoupler"]["stiffness_N_m"] = 0.0
    with pytest.raises(InputError, match=r"decoupler\.stiffness_N_m.*> 0"):
        type(params_d).from_dict(d)
    d["decoupler"]["stiffness_N_m"] = 2000.0
    d["decoupler"]["gap_m"] = 1.0
    with pytest.raises(InputError, match=r"decoupler\.gap_m.*unknown key"):
        type(params_d).from_dict(d)


@pytest.mark.parametrize(("f", "x"), [(10.0, 0.5e-3), (15.0, 1e-3)])
def test_vanishing_plate_is_the_base_model(params_n, params_d, f, x):
    """A_d → 0: the plate moves no volume, so K and φ_K are the plain mount's (to the
    integrators' accuracy at rtol 1e-10: the two models take different steps)."""
    # (built directly: 1e-6 cm^2 is no plate a parameter file may hold, which is the point)
    plate = replace(params_d.section("decoupler"), area_cm2=1e-6)
    tiny = replace(params_d, sections=(("decoupler", plate),))
    a = steady_state(params_n, f, x, samples_per_cycle=64, rtol=1e-10, tol=1e-9)
    b = steady_state(tiny, f, x, samples_per_cycle=64, rtol=1e-10, tol=1e-9)
    np.testing.assert_allclose(b.K_N_m, a.K_N_m, rtol=1e-6)
    np.testing.assert_allclose(b.phi_K_rad, a.phi_K_rad, atol=1e-6)


def test_small_amplitude_short_circuit(params_n, params_d):
    """X = 0.01 mm ≪ A_d δ / A_p = 0.12 mm: the plate passes the volume, the track stays idle,
    and K(30 Hz) falls from the track's 1500 N/mm to near the static stiffness (227 N/mm)."""
    eq = equilibrium(params_n)
    c1 = 1.0 / float(params_n.upper_chamber.slope(eq.V1_m3))
    c2 = 1.0 / float(params_n.lower_chamber.slope(eq.V2_m3))
    k_static = params_n.rubber.stiffness_N_m + params_n.rubber.piston_area_m2**2 / (c1 + c2)
    base = steady_state(params_n, 30.0, 1e-5, samples_per_cycle=64)
    dec = steady_state(params_d, 30.0, 1e-5, samples_per_cycle=64)
    assert dec.K_N_m < base.K_N_m
    assert dec.K_N_m - k_static < 0.05 * (base.K_N_m - k_static)  # actual 0.02
    assert dec.values["X_d"] < params_d.section("decoupler").gap_m  # never on a stop
    assert abs(dec.Q_i1_m2) < 0.1 * abs(base.Q_i1_m2)  # the track carries almost nothing


@pytest.mark.slow
def test_fig9_peak_loss_angle_falls_and_moves(params_n, params_d):
    """At X = 1 mm the plate passes δ A_d of each stroke's volume before it hits a stop: the
    peak loss angle falls and moves (the paper's Fig. 9 remark, "the discrepancy is due to the
    decoupler effect")."""
    f = np.arange(8.0, 12.01, 0.5)
    (fa, pa), (fb, pb) = (sweep(p, f, [1e-3]).peak_loss_angle() for p in (params_n, params_d))
    assert np.degrees(pa - pb) > 5.0  # 76.7° → 67.1°
    assert fb != fa  # 10.0 → 9.5 Hz on this grid (10.25 → 9.75 Hz on a 0.25 Hz grid)


@pytest.mark.parametrize("f", [3.0, 12.0, 25.0, 45.0])
def test_linear_against_nonlinear_at_small_amplitude(params_d, with_track_law, f):
    """X = 0.01 mm: the plate stays inside its gap (the stops inactive) and a = 2 kPa/lpm
    dominates the tracks' k q|q|, so the nonlinear model is the linear one to the chambers'
    curvature over ±0.05 cc (under 0.5 %, as for the plain mount)."""
    p = with_track_law(params_d, 2.0, 1e-3)
    ss = steady_state(p, f, 1e-5, samples_per_cycle=64)
    k_lin = linear_stiffness(p, f)
    np.testing.assert_allclose(ss.K_N_m, abs(k_lin), rtol=5e-3)
    np.testing.assert_allclose(ss.phi_K_rad, np.angle(k_lin), atol=5e-3)  # 0.3°
    assert ss.values["X_d"] < p.section("decoupler").gap_m


def test_linear_static_limit(params_d):
    """f → 0: the track equalizes p1 and p2, so the plate stays centred (A_d (p2 − p1) = k_d x_d)
    and K is the plain mount's static stiffness k_r + A_p² / (C1 + C2)."""
    k0 = abs(linear_stiffness(params_d, 1e-6))
    base = abs(linear_stiffness(load_params("kim-singh-1993-N"), 1e-6))
    np.testing.assert_allclose(k0, base, rtol=1e-9)  # the flow at 1e-6 Hz: ~1e-12 off


@pytest.mark.parametrize(("f", "x"), [(15.0, 1e-3), (6.0, 0.3e-3)])
def test_energy_balance(params_d, f, x):
    """∮F_T dx over a cycle equals what the tracks, the rubber and the plate's damping
    dissipate (the centring spring and the stops are elastic)."""
    p = params_d.with_values({"rubber.damping_N_s_m": 80.0})
    ss = steady_state(p, f, x, samples_per_cycle=4096)
    assert ss.losses_J["decoupler"] > 0
    loop = np.trapezoid(ss.F_T, ss.x)  # from the sampled loop, independent of the quadratures
    np.testing.assert_allclose(loop, ss.dissipated_J, rtol=1e-3)
    assert abs(ss.energy_balance) < 1e-6  # the integrated work against the integrated losses


def test_outputs_carry_the_plate(params_d, tmp_path):
    ss = steady_state(params_d, 10.0, 0.5e-3, samples_per_cycle=256)
    gap = params_d.section("decoupler").gap_m
    assert ss.values["X_d"] > gap  # 0.5 mm stroke: the plate reaches its stops
    assert np.abs(ss.outputs["x_d"]).max() > gap
    th = read_timehistory(write_timehistory(tmp_path / "th.csv", ss.to_timehistory()))
    np.testing.assert_allclose(th.signals["x_d"], ss.outputs["x_d"], rtol=1e-8, atol=1e-12)
    assert "x_d [mm]" in (tmp_path / "th.csv").read_text()
    d = ss.to_dict()
    np.testing.assert_allclose(d["X_d_mm"], ss.values["X_d"] * 1e3)
    r = sweep(params_d, [10.0], [0.5e-3])
    np.testing.assert_allclose(r.outputs["X_d"][0, 0], ss.values["X_d"], rtol=1e-5)
    back = read_sweep(r.to_csv(tmp_path / "s.csv"))
    np.testing.assert_allclose(back.values["X_d"], r.outputs["X_d"].ravel(), rtol=1e-9)
    assert "X_d [mm]" in (tmp_path / "s.csv").read_text()
