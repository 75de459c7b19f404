"""The model's packing and its array wrappers against the laws of ``tests/reference_laws.py``.

``system()`` must carry every number of the parameter set at the frequency asked for, in SI;
``evaluate`` and the wrappers (``upper_pressure``, ``lower_pressure``, ``chamber_volumes``,
``track_drops``, ``transmitted_force``, ``rhs``) must give Eqs. (14)–(26) as the references write
them, for any array shape.  Every path, chamber and rubber number differs from the others, so a
swapped or dropped one shows.
"""

from dataclasses import replace

import numpy as np
import pytest
from laws_reference import laws_rhs
from numpy.testing import assert_allclose, assert_array_equal
from reference_laws import chamber_gauge, chamber_slope, track_drop, upper_chamber

from hydromount.components.spec import C_AIR, C_AP, C_BR, C_KR, C_PATM, C_PBAR, C_V1B, C_V2B
from hydromount.datasets import load_params
from hydromount.params import Rubber
from hydromount.simulate.equilibrium import Equilibrium, equilibrium
from hydromount.simulate.model import (
    chamber_volumes,
    evaluate,
    lower_pressure,
    rhs,
    system,
    track_drops,
    transmitted_force,
    upper_pressure,
)

# rounding only: the same formulas evaluated in another order (relative 1e-12 of each value)
RT = 1e-12


@pytest.fixture(scope="module")
def mixed():
    """Code N with a different law on each path (power 1.75 with its own k; linear-quadratic
    with a ≠ 0), a rubber table (k_r, b_r change with f) and b_r > 0."""
    p = load_params("kim-singh-1993-N")
    t1, t2 = p.track
    t1 = replace(t1, law="power", k_kPa_per_lpm_n=0.61, exponent=1.75, k_kPa_per_lpm2=None)
    t2 = replace(t2, law="linear-quadratic", linear_kPa_per_lpm=0.3)
    rubber = Rubber(5.027e-3, (1.8e5, 2.2e5, 2.6e5), (50.0, 120.0, 200.0), (1.0, 20.0, 50.0))
    return replace(p, track=(t1, t2), rubber=rubber)


def test_system_carries_the_parameter_set_in_si(mixed):
    """Every field of System against the file's numbers converted by hand (k_r, b_r
    interpolated in the table at 10 Hz: 180 + (220 − 180) · 9/19 kN/m, 50 + 70 · 9/19 N s/m)."""
    eq = equilibrium(mixed)
    s = system(mixed, 10)
    assert type(s.frequency_hz) is float
    assert s.frequency_hz == 10.0
    assert s.omega == 2 * np.pi * 10.0
    assert_allclose(s.k_r_N_m, 1.8e5 + 0.4e5 * 9 / 19, rtol=RT)
    assert_allclose(s.b_r_N_s_m, 50.0 + 70.0 * 9 / 19, rtol=RT)
    assert type(s.k_r_N_m) is float
    assert type(s.b_r_N_s_m) is float
    assert s.piston_area_m2 == 5.027e-3
    assert s.p_atm_pa == 101_325.0
    assert (s.p_bar_pa, s.V1_bar_m3, s.V2_bar_m3) == (eq.p_pa, eq.V1_m3, eq.V2_m3)
    assert_allclose(s.air_m3, 0.025e-6, rtol=RT)
    assert_array_equal(s.upper_exponents, [1.0, 7 / 6])
    assert_allclose(s.upper_coefficients_pa, [-6.4e3, 29.2e3], rtol=RT)
    assert_array_equal(s.lower_exponents, [2.5, 6.0, 6.5])
    assert_allclose(s.lower_coefficients_pa, [5.26, -8.9e-5, 1.41e-5], rtol=RT)
    # I = ρ l / A (Eq. 21): 1059 kg/m^3 · 0.161 m / 0.2726e-4 m^2, and 0.05 m for path 2
    assert_allclose(s.inertance, [1059 * 0.161 / 0.2726e-4, 1059 * 0.05 / 0.2726e-4], rtol=RT)
    lpm = 1e-3 / 60
    assert_allclose(s.track_a, [0.0, 0.3e3 / lpm], rtol=RT)
    assert_allclose(s.track_k, [0.61e3 / lpm**1.75, 0.958e3 / lpm**2], rtol=RT)
    assert_array_equal(s.track_n, [1.75, 2.0])
    assert_allclose(s.upper_range_m3, (0.0, 7.07e-6), rtol=RT)
    assert_allclose(s.lower_range_m3, (0.0, 63.6e-6), rtol=RT)
    assert s.path_names == ("N1", "N2")
    # whole exponents written as integers are still held as floats (as every other law's)
    ints = replace(mixed, upper_chamber=replace(mixed.upper_chamber, exponents=(1, 2)),
                   lower_chamber=replace(mixed.lower_chamber, exponents=(2, 6, 7)))  # fmt: skip
    si = system(ints, 10.0, eq)
    assert si.upper_exponents.dtype == float
    assert si.lower_exponents.dtype == float
    assert s.n_paths == 2
    assert s.n_states == 3
    # the float table's head: the kernel reads these slots
    head = {C_AP: 5.027e-3, C_KR: s.k_r_N_m, C_BR: s.b_r_N_s_m, C_PATM: 101_325.0,
            C_PBAR: eq.p_pa, C_V1B: eq.V1_m3, C_V2B: eq.V2_m3, C_AIR: 0.025e-6}  # fmt: skip
    for slot, value in head.items():
        assert_allclose(s.c[slot], value, rtol=RT, err_msg=f"c[{slot}]")
    assert s.layout.state_names == ("V", "q_i1", "q_i2")


def test_system_takes_the_given_static_state_and_the_decoupler_area(params_n):
    """An Equilibrium passed in is the one packed (p̄, V̄1, V̄2: made-up numbers, so nothing
    recomputes them); the decoupler's A_d = 12 cm^2 is carried in m^2."""
    eq = Equilibrium(0.5e-6, 20e-6, 111_000.0, -4e-3, "override")
    s = system(params_n, 7.0, eq)
    assert (s.p_bar_pa, s.V1_bar_m3, s.V2_bar_m3) == (111_000.0, 0.5e-6, 20e-6)
    assert s.c[C_PBAR] == 111_000.0
    dec = system(load_params("kim-singh-1993-N-decoupler"), 7.0)
    assert dec.n_states == 5


def _points(s, rng, n, X=0.6e-3):
    sc = s.scales(X)[0]
    y = rng.uniform(-0.6, 0.6, (s.n_states, n)) * sc[:, None]
    x = rng.uniform(-X, X, n)
    xd = rng.uniform(-1, 1, n) * X * s.omega
    return y, x, xd


def test_evaluate_is_the_laws_at_every_point_and_keeps_the_shape(mixed):
    """f, p1, p2, V1, V2, F_T and both loss rates at 24 random points (2 × 3 × 4 lanes, x
    broadcast along the last axis) against the laws; V1 < 0 at some (both branches of Eq. 26)."""
    eq = equilibrium(mixed)
    s = system(mixed, 31.0, eq)
    rng = np.random.default_rng(3)
    y, x, xd = _points(s, rng, 24, X=1.5e-3)  # 1.5 mm: A_p X = 7.5 cc > V̄1 = 0.7 cc
    y = y.reshape(3, 2, 3, 4)
    x = x[:4]  # broadcast over (2, 3, 4)
    xd = xd.reshape(2, 3, 4)
    ev = evaluate(s, y, x, xd, jacobian=True)
    assert ev.f.shape == (3, 2, 3, 4)
    for sig in (ev.p1, ev.p2, ev.V1, ev.V2, ev.F_T, ev.status):
        assert sig.shape == (2, 3, 4)
    assert ev.J.shape == (3 + 5, 3 + 2, 2, 3, 4)
    assert_array_equal(ev.status, 0)
    xb = np.broadcast_to(x, (2, 3, 4))
    f, p1, p2, V1, V2, F, loss, rub = laws_rhs(mixed, eq, 31.0, y, xb, xd)
    assert (V1 < 0).any()
    assert (V1 > 0).any()
    assert_allclose(ev.V1, V1, rtol=RT, atol=1e-20)
    assert_allclose(ev.V2, V2, rtol=RT)
    assert_allclose(ev.p1, p1, rtol=RT)
    assert_allclose(ev.p2, p2, rtol=RT)
    assert_allclose(ev.F_T, F, rtol=1e-9, atol=1e-9 * np.abs(F).max())  # a difference of 1e5 Pa
    for k in range(3):
        assert_allclose(ev.f[k], f[k], rtol=1e-9, atol=1e-9 * np.abs(f[k]).max())
    assert set(ev.losses) == {"track", "rubber"}
    assert_allclose(ev.losses["track"], loss, rtol=1e-9)
    assert_allclose(ev.losses["rubber"], rub, rtol=RT)
    assert_array_equal(rhs(0.0, y, (xb, xd), s), ev.f)  # rhs is evaluate's f
    assert evaluate(s, y, x, xd).J is None  # only when asked


def test_evaluate_gives_the_same_numbers_on_both_backends(mixed):
    """The interpreted and the compiled kernel run the same source: the same values."""
    s = system(mixed, 12.0)
    y, x, xd = _points(s, np.random.default_rng(4), 5)
    a = evaluate(s, y, x, xd, jacobian=True, backend="python")
    b = evaluate(s, y, x, xd, jacobian=True)
    assert_allclose(a.f, b.f, rtol=1e-12)
    assert_allclose(a.J, b.J, rtol=1e-12, atol=1e-300)


def test_a_point_outside_the_lower_law_is_flagged_and_nan(params_n):
    """V2 ≤ 0 (V = V̄2 + 1 cc): status 1, NaN rates, pressures and force, but the volumes of
    Eqs. (23), (25) are still reported; its neighbour is computed."""
    s = system(params_n, 5.0)
    y = np.zeros((3, 2))
    y[0, 1] = s.V2_bar_m3 + 1e-6
    ev = evaluate(s, y, 0.0, 0.0, jacobian=True)
    assert_array_equal(ev.status, [0, 1])
    assert ev.status.dtype.kind == "i"  # a status code, not a number
    assert np.isnan(ev.f[:, 1]).all()
    assert np.isnan(ev.J[..., 1]).all()
    assert np.isnan(ev.p1[1])
    assert np.isnan(ev.p2[1])
    assert np.isnan(ev.F_T[1])
    assert np.isnan(ev.losses["track"][1])
    assert_allclose(ev.V2[1], -1e-6, rtol=1e-9)
    assert_allclose(ev.V1[1], s.V1_bar_m3 + y[0, 1], rtol=RT)
    assert np.isfinite(ev.f[:, 0]).all()
    assert np.isfinite(ev.J[..., 0]).all()
    assert_allclose(ev.F_T[0], 0.0, atol=1e-9)  # the static state: F_T = A_p (p̄ − p̄) = 0
    assert_allclose(ev.p1[0], s.p_bar_pa, rtol=1e-12)


def test_evaluate_names_a_wrong_state_size(params_n):
    """The message gives both sizes and the model's state names."""
    s = system(params_n, 5.0)
    with pytest.raises(
        ValueError, match=r"^state has 2 rows, the model 3 \(\('V', 'q_i1', 'q_i2'\)\)$"
    ):
        evaluate(s, np.zeros((2, 4)), 0.0, 0.0)


def test_chamber_pressure_wrappers_are_the_laws_with_their_slopes(params_n):
    """upper_pressure on both branches of Eq. (26) (V1 < 0: p_atm V̄_air / (V̄_air + |V1|), slope
    p_atm V̄_air / (V̄_air + |V1|)²), lower_pressure (Eq. 16), for a 2-D array, with and
    without the slope."""
    s = system(params_n, 5.0)
    up, lo = params_n.upper_chamber, params_n.lower_chamber
    air, p_atm = 0.025e-6, 101_325.0
    V1 = np.array([[-0.02e-6, -1e-9, 0.3e-6], [0.7e-6, 2.0e-6, 6.5e-6]])
    p, dp = upper_pressure(V1, s, slope=True)
    assert p.shape == dp.shape == (2, 3)
    assert_allclose(p, upper_chamber(V1, up.exponents, up.coefficients_kPa,
                                                   p_atm, air), rtol=RT)  # fmt: skip
    neg = V1 < 0
    assert_allclose(dp[neg], p_atm * air / (air - V1[neg]) ** 2, rtol=RT)
    assert_allclose(dp[~neg], chamber_slope(V1[~neg], up.exponents, up.coefficients_kPa),
                    rtol=1e-10)  # fmt: skip
    assert_array_equal(upper_pressure(V1, s), p)
    V2 = np.array([[5e-6, 28e-6], [40e-6, 63e-6]])
    p2, dp2 = lower_pressure(V2, s, slope=True)
    assert p2.shape == (2, 2)
    assert_allclose(p2, p_atm + chamber_gauge(V2, lo.exponents, lo.coefficients_kPa),
                    rtol=RT)  # fmt: skip
    assert_allclose(dp2, chamber_slope(V2, lo.exponents, lo.coefficients_kPa), rtol=1e-10)
    assert_array_equal(lower_pressure(V2, s), p2)
    assert np.ndim(upper_pressure(0.5e-6, s)) == 0  # a scalar in, a scalar out


def test_chamber_volumes_are_eqs_23_and_25():
    """V1 = V̄1 + V − A_p x + A_d x_d, V2 = V̄2 − V − A_d x_d, broadcast over V, x and x_d."""
    p = load_params("kim-singh-1993-N-decoupler")
    s = system(p, 5.0)
    V = np.array([-1e-6, 0.0, 2e-6])
    x = np.array([[0.5e-3], [-0.2e-3]])
    V1, V2 = chamber_volumes(V, x, s, x_d_m=0.3e-3)
    assert V1.shape == V2.shape == (2, 3)
    a_p, a_d = 5.027e-3, 12e-4
    assert_allclose(V1, s.V1_bar_m3 + V - a_p * x + a_d * 0.3e-3, rtol=1e-12)
    assert_allclose(V2, s.V2_bar_m3 - V - a_d * 0.3e-3 + 0 * x, rtol=1e-12)
    # the plate centred by default; its travel broadcast with the other inputs
    V1c, V2c = chamber_volumes(V, 0.0, s)
    assert_allclose(V1c, s.V1_bar_m3 + V, rtol=1e-12)
    assert_allclose(V2c, s.V2_bar_m3 - V, rtol=1e-12)
    xd = np.array([-0.2e-3, 0.0, 0.4e-3])
    V1d, V2d = chamber_volumes(1e-6, 0.0, s, x_d_m=xd)
    assert V1d.shape == (3,)
    assert_allclose(V1d, s.V1_bar_m3 + 1e-6 + a_d * xd, rtol=1e-12)
    assert_allclose(V2d, s.V2_bar_m3 - 1e-6 - a_d * xd, rtol=1e-12)
    base = system(load_params("kim-singh-1993-N"), 5.0)
    V1, V2 = chamber_volumes(V, 0.4e-3, base)
    assert_allclose(V1, base.V1_bar_m3 + V - a_p * 0.4e-3, rtol=1e-12)
    assert_allclose(V2, base.V2_bar_m3 - V, rtol=1e-12)


def test_track_drops_follow_each_paths_own_law(mixed):
    """Δp_j(q) of Table 1's laws per path (power 1.75 on path 1, a q + k q|q| on path 2), both
    flow signs, a 2-D flow array per path."""
    s = system(mixed, 5.0)
    q = np.array([[-3e-4, -1e-5, 0.0], [2e-6, 1e-4, 4e-4]])
    qq = np.stack([q, -0.5 * q])
    out = track_drops(qq, s)
    assert out.shape == (2, 2, 3)
    for j, path in enumerate(mixed.track):
        assert_allclose(out[j], track_drop(qq[j], *path.law_si()), rtol=1e-12,
                        atol=1e-12)  # fmt: skip


def test_transmitted_force_is_eq_14(mixed):
    """F_T = k_r x + b_r ẋ + A_p (p̄ − p1) with k_r, b_r of the table at 31 Hz."""
    s = system(mixed, 31.0)
    x = np.array([1e-3, -0.5e-3, 0.0])
    xd = np.array([0.1, 0.2, -0.3])
    p1 = np.array([90e3, 120e3, s.p_bar_pa])
    k_r = 2.2e5 + 0.4e5 * 11 / 30
    b_r = 120.0 + 80.0 * 11 / 30
    F = transmitted_force(x, xd, p1, s)
    assert F.shape == (3,)
    assert_allclose(F, k_r * x + b_r * xd + 5.027e-3 * (s.p_bar_pa - p1), rtol=1e-12)


def test_every_wrapper_runs_on_the_backend_asked_for(params_n, monkeypatch):
    """backend="python" reaches the kernel builder as "python" from each wrapper (the backends
    give the same numbers, so only the builder can tell); with none given, the default."""
    import hydromount.simulate.model as model

    asked = []
    real = model.build

    def spy(key, backend):
        asked.append(backend)
        return real(key, backend)

    monkeypatch.setattr(model, "build", spy)
    monkeypatch.setattr(model, "default_backend", lambda: "python-default")
    s = system(params_n, 5.0)
    calls = [
        lambda b: evaluate(s, np.zeros(3), 0.0, 0.0, backend=b),
        lambda b: upper_pressure(0.5e-6, s, backend=b),
        lambda b: lower_pressure(20e-6, s, backend=b),
        lambda b: track_drops(np.zeros((2, 1)), s, backend=b),
        lambda b: transmitted_force(0.0, 0.0, 1e5, s, backend=b),
    ]
    for call in calls:
        asked.clear()
        call("python")
        assert asked == ["python"]
        asked.clear()
        monkeypatch.setattr(
            model, "build", lambda key, backend: asked.append(backend) or real(key, "python")
        )
        call(None)
        assert asked == ["python-default"]
        monkeypatch.setattr(model, "build", spy)


def test_track_drops_of_integer_flows_are_not_truncated(params_n):
    """Flows given as integers (0, 1, −2 m^3/s) with a tiny k (1e-12 kPa/lpm²: 3.6 Pa at
    1 m^3/s) give the law's fractional drops, not drops cut to whole pascals."""
    paths = tuple(replace(t, k_kPa_per_lpm2=1e-12 * (j + 1)) for j, t in enumerate(params_n.track))
    p = replace(params_n, track=paths)
    s = system(p, 5.0)
    q = np.array([[0, 1, -2], [1, 1, 3]])
    out = track_drops(q, s)
    for j, path in enumerate(paths):
        assert_allclose(out[j], track_drop(q[j].astype(float), *path.law_si()),
                        rtol=1e-12)  # fmt: skip
    assert out.dtype == float
