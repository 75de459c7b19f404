"""The gas model in the simulator (issue 9): the component's Jacobian, the analytic limits, the
vapour floor on a wide map, the energy balance, Newton carrying n, and an independent
integration of the same equations."""

import numpy as np
import pytest
from gas_reference import reference_cycle
from numpy.testing import assert_allclose
from reference_laws import gas_chamber_pressure, trapped_air
from test_spec import _fd_jacobian

from hydromount import laws
from hydromount.components.spec import N_ROWS_EXTRA, R_F, R_P1, R_P2, R_V1, R_V2
from hydromount.datasets import load_params
from hydromount.simulate import steady_state, sweep
from hydromount.simulate.assemble import layout
from hydromount.simulate.model import evaluate, system

GAS = "kim-singh-1993-N-gas"
OFF = {
    "upper_chamber.gas.release_time_ms": 1e15,
    "upper_chamber.gas.absorption_time_s": 1e12,
    "upper_chamber.gas.vapour_pressure_kPa": 0.0,
}  # fmt: skip  (τ → ∞, p_v = 0)


@pytest.fixture(scope="module")
def gas_set():
    return load_params(GAS)


def test_layout_adds_the_free_air(gas_set):
    lay = layout(gas_set)
    assert lay.state_names == ("V", "q_i1", "q_i2", "dn")
    assert lay.losses[-1] == "gas"
    assert lay.rates[-2:] == ("gas", "free_air")  # n's integral, for its mean: not a loss
    assert lay.means == ("free_air",)
    assert lay.key != layout(load_params("kim-singh-1993-N")).key  # compiled apart


@pytest.mark.parametrize("regime", ["above-p_atm", "below-p_atm", "absorbing"])
def test_jacobian_against_central_differences(gas_set, regime):
    """∂f/∂(y, x, ẋ) and the scratch rows with the gas component, away from its kinks
    (the jump at p_atm, D = 0, the floor), to 1e-6 of each row's size (as test_spec)."""
    params = gas_set.with_values({"upper_chamber.trapped_air_cc": 1.0})
    s = system(params, 17.0)
    S = s.n_states
    i_n = s.layout.slot("dn")
    rng = np.random.default_rng(9)
    sc = s.scales(0.5e-3)[0]
    cols = np.concatenate([sc, [0.5e-3, 0.5e-3 * s.omega]])
    # V1 [m^3] that puts p1 just above p_atm, below it (release), well above it (absorption)
    target_v1 = {"above-p_atm": 0.6e-6, "below-p_atm": -0.4e-6, "absorbing": 4.0e-6}[regime]
    for _ in range(4):
        x = rng.uniform(-0.5e-3, 0.5e-3)
        y = rng.uniform(-1, 1, S) * sc * 0.3
        y[i_n] = rng.uniform(-0.3e-6, 0.1e-6)  # n = 0.7 … 1.1 cc
        y[0] = target_v1 - s.V1_bar_m3 + s.piston_area_m2 * x  # puts V1 at the target
        ev = evaluate(s, y, x, 0.2 * s.omega * 0.5e-3, jacobian=True)
        assert ev.status == 0
        assert ev.p1 > params.upper_chamber.gas.vapour_pressure_pa * 1.01  # off the floor
        rate = ev.f[i_n]
        if regime == "below-p_atm":
            assert ev.p1 < s.p_atm_pa
            assert rate > 0
        else:
            assert ev.p1 > s.p_atm_pa * 1.01
            assert regime != "absorbing" or rate < 0
        h = 1e-6 * cols
        fd = _fd_jacobian(s, y, x, 0.2 * s.omega * 0.5e-3, h)
        rows = np.concatenate([np.arange(S), S + np.array([R_F, R_P1, R_P2, R_V1, R_V2])])
        Jm = ev.J[rows]
        assert Jm.shape == (S + N_ROWS_EXTRA, S + 2)
        for r in range(len(rows)):
            size = np.abs(Jm[r] * cols).max()
            assert_allclose(fd[r] * cols, Jm[r] * cols, rtol=0, atol=1e-6 * size,
                            err_msg=f"{regime}: row {r}")  # fmt: skip


def test_switched_off_is_the_constant_air_law_and_eq26b(gas_set):
    """τ → ∞ and p_v = 0: dn/dt = 0, and p1 is the constant-air consistent law (tests/
    reference_laws.py, an independent Newton code) everywhere and Eq. (26b) for V1 < 0."""
    params = gas_set.with_values({**OFF, "upper_chamber.trapped_air_cc": 0.5})
    s = system(params, 15.0)
    up = params.upper_chamber
    v1 = np.array([-2.0, -0.7, -0.05, 0.02, 0.4, 1.5, 4.0]) * laws.CC_M3
    y = np.zeros((s.n_states, v1.size))
    y[0] = v1 - s.V1_bar_m3  # x = 0
    ev = evaluate(s, y, 0.0, 0.0)
    assert_allclose(ev.f[s.layout.slot("dn")], 0.0, atol=1e-18)  # 1e-18 m^3/s: τ = 1e12 s
    air = up.trapped_air_m3
    ref = gas_chamber_pressure(v1, air, air, up.exponents, up.coefficients_kPa,
                                        s.p_atm_pa)  # fmt: skip
    assert_allclose(ev.p1, ref, rtol=1e-12)  # two Newton codes, each to ~1e-14
    neg = v1 < 0
    assert_allclose(ev.p1[neg], trapped_air(v1[neg], s.p_atm_pa, air), rtol=1e-13)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::hydromount.errors.RangeWarning")  # 4 mm leaves the ranges
def test_floor_holds_on_a_wide_map(gas_set):
    """1–500 Hz × 0.01–4 mm (the issue's map, 16 × 5 points): p1 ≥ p_v everywhere."""
    r = sweep(gas_set, np.geomspace(1, 500, 16), np.geomspace(0.01e-3, 4e-3, 5))
    assert r.converged.all()
    p_v = gas_set.upper_chamber.gas.vapour_pressure_pa
    assert (r.p1_min >= p_v * (1 - 1e-12)).all()
    assert r.outputs["gas_mean"].min() > 0


def test_energy_balance_and_newton_carries_n(gas_set):
    """∮F_T dx = track + rubber + gas losses, and Newton's method (carrying n) finds the orbit
    in a few cycles although absorption is slow (τ_a = 7.5 and 750 periods at 15 Hz; measured:
    7 and 8 cycles at tol 1e-10; plain time stepping, test below, needs ~45 with τ_a = 50 s)."""
    for tau_a in (0.5, 50.0):
        p = gas_set.with_values({"upper_chamber.gas.absorption_time_s": tau_a})
        ss = steady_state(p, 15.0, 0.5e-3, rtol=1e-10, tol=1e-10)
        assert ss.converged
        assert ss.cycles <= 15
        assert ss.losses_J["gas"] > 0  # released at low pressure, absorbed at high: dissipative
        # the imbalance is the integrator's error: 1e-6 at the default rtol 1e-8, 4e-10 here
        assert abs(ss.energy_balance) < 1e-8
        n = ss.outputs["gas"][:-1]  # 512 samples
        assert_allclose(ss.values["gas_mean"], np.mean(n), rtol=1e-3)


@pytest.mark.slow
def test_against_an_independent_integration(gas_set):
    """scipy LSODA on the plain laws, 20 cycles of time stepping (drift < 1e-8), against the
    kernel's Newton orbit: min p1, mean n and the loop area agree to 1e-4 (LSODA at rtol 1e-9
    and 2001 samples of the loop by the trapezoidal rule)."""
    ref = reference_cycle(gas_set, 15.0, 0.5e-3, cycles=20)
    assert ref.drift < 1e-8
    # plain time stepping with slow absorption (τ_a = 50 s): still moving after 15 cycles,
    # where Newton's method has converged (the test above)
    slow = gas_set.with_values({"upper_chamber.gas.absorption_time_s": 50.0})
    assert reference_cycle(slow, 15.0, 0.5e-3, cycles=15, samples=11).drift > 1e-4
    ss = steady_state(gas_set, 15.0, 0.5e-3)
    assert_allclose(ss.p1_min_pa, ref.p1.min(), rtol=1e-4)
    assert_allclose(ss.values["gas_mean"], np.mean(ref.n[:-1]), rtol=1e-4)
    assert_allclose(ss.loop_area_J, ref.loop_area_J, rtol=1e-4)
