"""Steady state: convergence, periodicity, the Fourier filter, energy balance, domain and range."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydromount.datasets.timehistory import read_timehistory, write_timehistory
from hydromount.errors import DomainError, RangeWarning
from hydromount.params import EquilibriumOverride
from hydromount.simulate import equilibrium, fourier_filter, steady_state
from hydromount.simulate.model import rhs, system, transmitted_force, upper_pressure


@pytest.fixture(scope="module")
def ss15(params_n):
    return steady_state(params_n, 15.0, 0.5e-3, samples_per_cycle=2048)


def test_converges_automatically(ss15):
    assert ss15.converged
    assert ss15.delta_F < ss15.tol
    assert ss15.residual < ss15.tol
    assert 2 <= ss15.cycles < 20  # found by the criterion, not a fixed count
    for a in (ss15.t, ss15.F_T, ss15.p1, ss15.p2, ss15.V1, ss15.V2, ss15.q_i1, ss15.q_i2):
        assert np.all(np.isfinite(a))


def test_state_is_periodic_and_start_independent(params_n, ss15):
    # the stored cycle ends where it starts (periodic to the integrator's accuracy)
    for a in (ss15.V1, ss15.q_i1, ss15.q_i2):
        np.testing.assert_allclose(a[-1], a[0], atol=1e-6 * np.ptp(a))
    # a looser tolerance (more cycles from rest on a coarser integration) lands on the same K
    other = steady_state(params_n, 15.0, 0.5e-3, rtol=1e-9, tol=1e-8)
    np.testing.assert_allclose(other.K_N_m, ss15.K_N_m, rtol=1e-6)
    np.testing.assert_allclose(other.phi_K_rad, ss15.phi_K_rad, atol=1e-6)


def test_against_an_independent_integrator(params_n, ss15):
    """One cycle by scipy's DOP853 at rtol 1e-11 from our periodic state, filtered by
    quadrature: K and φ_K to 1e-6 (the targets of the map are 1e-4 and 0.01°)."""
    s = system(params_n, 15.0)
    w, X = s.omega, 0.5e-3

    def fun(t, y):
        x, xd = X * np.sin(w * t), X * w * np.cos(w * t)
        dy = rhs(t, y[:3], (x, xd), s)
        F = transmitted_force(
            x, xd, upper_pressure(s.V1_bar_m3 + y[0] - s.piston_area_m2 * x, s), s
        )
        return np.concatenate([dy, [F * np.sin(w * t), F * np.cos(w * t)]])

    y0 = np.array([ss15.V1[0] - s.V1_bar_m3, ss15.q_i1[0], ss15.q_i2[0], 0.0, 0.0])
    sol = solve_ivp(fun, (0, 1 / 15.0), y0, method="DOP853", rtol=1e-11, atol=1e-16)
    a, b = sol.y[3, -1] * 2 * 15.0, sol.y[4, -1] * 2 * 15.0
    np.testing.assert_allclose(np.hypot(a, b) / X, ss15.K_N_m, rtol=1e-6)
    np.testing.assert_allclose(np.arctan2(b, a), ss15.phi_K_rad, atol=1e-6)


def test_fourier_filter_on_known_harmonics():
    f = 12.5
    t = np.linspace(0.0, 3 / f, 3 * 997, endpoint=False)
    amp, ph = np.array([3.0, 0.7, 0.0, 0.25]), np.array([0.4, -2.0, 0.0, 3.0])
    y = 1.5 + sum(
        a * np.sin((m + 1) * 2 * np.pi * f * t + p)
        for m, (a, p) in enumerate(zip(amp, ph, strict=True))
    )
    h = fourier_filter(t, y, f, harmonics=4)
    np.testing.assert_allclose(h.mean, 1.5, atol=1e-12)
    np.testing.assert_allclose(h.amplitude, amp, atol=1e-12)
    np.testing.assert_allclose(h.phase[[0, 1, 3]], ph[[0, 1, 3]], atol=1e-12)
    # Eqs. 29-30: P_m = F_m cos φ_m / 2, Q_m = F_m sin φ_m / 2
    np.testing.assert_allclose(h.coincident, amp * np.cos(ph) / 2, atol=1e-12)


def test_quadrature_filter_matches_dense_sampling(ss15):
    # the harmonics integrated with the state against the least-squares filter on 2048
    # samples of the same cycle: the sharp trapped-air edges limit the sampled one to ~1e-5
    h = fourier_filter(ss15.t[:-1], ss15.F_T[:-1], ss15.frequency_hz, harmonics=5)
    np.testing.assert_allclose(h.amplitude[0], ss15.harmonics.amplitude[0], rtol=1e-4)
    np.testing.assert_allclose(h.phase[0], ss15.harmonics.phase[0], atol=1e-4)
    np.testing.assert_allclose(h.mean, ss15.F_T0_N, atol=1e-3 * ss15.harmonics.amplitude[0])


@pytest.mark.parametrize("damping", [0.0, 150.0])
def test_energy_balance(params_n, damping):
    """∮F_T dx over a cycle equals what the track resistances and b_r dissipate, to 1e-3."""
    p = params_n.with_values({"rubber.damping_N_s_m": damping})
    ss = steady_state(p, 12.0, 0.8e-3, samples_per_cycle=4096)
    loop = np.trapezoid(ss.F_T, ss.x)  # from the sampled loop, independent of the quadratures
    dissipated = ss.track_loss_J + ss.rubber_loss_J
    np.testing.assert_allclose(loop, dissipated, rtol=1e-3)
    assert abs(ss.energy_balance) < 1e-6  # the integrated work against the integrated losses
    if damping:
        expect = damping * (2 * np.pi * 12.0 * 0.8e-3) ** 2 * np.pi / (2 * np.pi * 12.0)
        np.testing.assert_allclose(ss.rubber_loss_J, expect, rtol=1e-8)  # b_r X² ω π


def test_trapped_air_branch_is_continuous(params_n):
    s = system(params_n, 10.0)
    eps = np.array([-1e-15, 0.0, 1e-15])
    p, slope = upper_pressure(eps, s, slope=True)
    # both branches meet at p_atm: within (largest slope) × |ε| of it on either side
    np.testing.assert_allclose(p, s.p_atm_pa, atol=1.01 * s.p_atm_pa / s.air_m3 * 1e-15)
    # the air branch's slope at 0- is p_atm / V_air (Eq. 26b); the law's is finite at 0+
    np.testing.assert_allclose(slope[0], s.p_atm_pa / s.air_m3, rtol=1e-6)  # 2ε/V_air off
    v = np.linspace(-1e-9, 1e-9, 2001)
    jumps = np.abs(np.diff(upper_pressure(v, s)))
    assert jumps.max() < 1e-12 * s.p_atm_pa / s.air_m3 * 2  # no step anywhere near V1 = 0


@pytest.mark.parametrize("amplitude_m", [0.5e-3, 1e-3])
def test_upper_chamber_below_atmosphere_during_upward_stroke(params_n, ss15, amplitude_m):
    """Fig. 8 (15 Hz): p1 is below p_atm for most of the upward stroke (and nowhere on the
    downward one), and its minimum falls there."""
    ss = ss15 if amplitude_m == 0.5e-3 else steady_state(params_n, 15.0, amplitude_m)
    xdot = np.cos(2 * np.pi * ss.frequency_hz * ss.t)
    up = xdot > 0
    below = ss.p1 < params_n.operating.p_atm_pa
    assert below[up].mean() > 0.5
    assert below[~up].mean() < below[up].mean() / 2
    assert xdot[np.argmin(ss.p1)] > 0
    assert ss.p1_min_pa < 0.5 * params_n.operating.p_atm_pa


def test_domain_error_names_law_volume_time(params_n):
    # an equilibrium with only 2 cc in the lower chamber: a 1 mm stroke empties it
    p = replace(params_n, equilibrium=EquilibriumOverride(V2_cc=2.0))
    with pytest.raises(DomainError, match=r"lower chamber law.*V2 = -?[0-9.e-]+ cc.*t = "):
        steady_state(p, 5.0, 1e-3)


def test_range_warning_once(params_a):
    with pytest.warns(RangeWarning, match=r"path A1.*lpm.*f = 30 Hz") as record:
        ss = steady_state(params_a, 30.0, 1e-3)
    assert sum("A1" in str(w.message) for w in record) == 1
    assert np.isfinite(ss.K_N_m)


def test_timehistory_round_trip(ss15, tmp_path):
    th = ss15.to_timehistory(cycles=2, samples_per_cycle=256)
    assert th.source == "predicted"
    assert len(th.t) == 2 * 256 + 1
    np.testing.assert_allclose(th.x, 0.5e-3 * np.sin(2 * np.pi * 15.0 * th.t), atol=1e-15)
    back = read_timehistory(write_timehistory(tmp_path / "th.csv", th))
    np.testing.assert_allclose(back.F_T, th.F_T, rtol=1e-9)
    assert set(back.signals) == {"p1", "p2", "q_i1", "q_i2", "V1", "V2"}
    np.testing.assert_allclose(back.frequency_hz, 15.0)


def test_equilibrium_method_option(params_n):
    ss = steady_state(params_n, 8.0, 0.3e-3, equilibrium_method="exact")
    np.testing.assert_allclose(ss.equilibrium.V2_m3, equilibrium(params_n, "exact").V2_m3)


def test_not_converged_is_reported(params_n):
    import json

    from hydromount.errors import ConvergenceWarning

    with pytest.warns(ConvergenceWarning, match=r"f = 15 Hz, X = 0.5 mm did not converge"):
        ss = steady_state(params_n, 15.0, 0.5e-3, max_cycles=2)
    assert not ss.converged
    assert ss.cycles == 2
    d = json.loads(json.dumps(ss.to_dict(), allow_nan=False))
    assert d["convergence"]["converged"] is False
    assert "NOT converged" in ss.summary()
