"""The nonlinear model at a small amplitude against the analytic linear model of the same set."""

import numpy as np
import pytest

from hydromount.simulate import linear_flows, linear_stiffness, steady_state, track_resonance_hz

X_SMALL = 1e-5  # 0.01 mm: A_p X = 0.05 cc ≪ V1 = 0.71 cc, so p1 stays on Eq. (15)


@pytest.mark.parametrize("f", [2.0, 9.0, 14.0, 21.0, 30.0, 48.0])
def test_damped_linear_law(params_n, with_track_law, f):
    # a = 2 kPa/lpm dominates k q|q| at these flows (k q / a < 1e-3), so the only nonlinearity
    # left is the curvature of the chamber laws over ±0.05 cc: well under 0.5 %
    p = with_track_law(params_n, 2.0, 1e-3)
    ss = steady_state(p, f, X_SMALL, samples_per_cycle=64)
    k_lin = linear_stiffness(p, f)
    np.testing.assert_allclose(ss.K_N_m, abs(k_lin), rtol=5e-3)
    np.testing.assert_allclose(ss.phi_K_rad, np.angle(k_lin), atol=5e-3)  # 0.3°
    q_lin = linear_flows(p, f)
    np.testing.assert_allclose(ss.Q, q_lin, rtol=5e-3)


@pytest.mark.parametrize("f", [2.0, 6.0, 40.0, 50.0])
def test_quadratic_law_away_from_resonance(params_n, f):
    # R = dΔp/dq = 0 at q = 0 for Δp = k q|q|: the linear model is undamped, which the
    # nonlinear one approaches at small flows, away from the track resonance (21.5 Hz)
    assert abs(f - track_resonance_hz(params_n)) > 15.0
    ss = steady_state(params_n, f, X_SMALL, samples_per_cycle=64)
    np.testing.assert_allclose(ss.K_N_m, abs(linear_stiffness(params_n, f)), rtol=5e-3)


def test_static_limit(params_n):
    # f → 0: K* → k_r + A_p² / (C1 + C2), the chambers in series through the track
    from hydromount.simulate import equilibrium

    eq = equilibrium(params_n)
    c1 = 1.0 / float(params_n.upper_chamber.slope(eq.V1_m3))
    c2 = 1.0 / float(params_n.lower_chamber.slope(eq.V2_m3))
    expect = params_n.rubber.stiffness_N_m + params_n.rubber.piston_area_m2**2 / (c1 + c2)
    np.testing.assert_allclose(abs(linear_stiffness(params_n, 1e-6)), expect, rtol=1e-9)


def test_rubber_table_and_power_law(params_n, with_track_law):
    """k_r(f), b_r(f) from an interpolated table enter both models alike (Eq. 14)."""
    from dataclasses import replace

    from hydromount.params import Rubber

    table = Rubber(5.027e-3, (1.8e5, 2.2e5, 2.6e5), (50.0, 120.0, 200.0), (1.0, 20.0, 50.0))
    p = replace(with_track_law(params_n, 2.0, 1e-3), rubber=table)
    for f in (4.0, 33.0):
        ss = steady_state(p, f, X_SMALL, samples_per_cycle=64)
        np.testing.assert_allclose(ss.K_N_m, abs(linear_stiffness(p, f)), rtol=5e-3)
        np.testing.assert_allclose(ss.phi_K_rad, np.angle(linear_stiffness(p, f)), atol=5e-3)


def test_power_law_energy_balance(params_n):
    from dataclasses import replace

    paths = tuple(
        replace(t, law="power", k_kPa_per_lpm_n=t.k_kPa_per_lpm2, exponent=1.75)
        for t in params_n.track
    )
    ss = steady_state(replace(params_n, track=paths), 12.0, 0.7e-3, samples_per_cycle=2048)
    assert ss.converged
    np.testing.assert_allclose(np.trapezoid(ss.F_T, ss.x), ss.track_loss_J, rtol=1e-3)
