"""One integrated cycle (``kernel.cycle``) against scipy and the laws, and its interface.

The end state against scipy's DOP853 on the base model written with ``laws.py``; every named
quadrature (``Layout.quad_layout``) against the trapezoid rule on the cycle's own samples; the
samples' signals against the laws; the monodromy matrix against central differences of the
replayed one-cycle map; the step budget's rule on made-up rates; the argument checks.
"""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from laws_reference import laws_rhs
from numpy.testing import assert_allclose, assert_array_equal

from hydromount.simulate import kernel
from hydromount.simulate.equilibrium import equilibrium
from hydromount.simulate.kernel_dopri import CYCLE_MAX_STEPS
from hydromount.simulate.model import system

F_HZ, X_M = 15.0, 0.06e-3  # A_p 2X = 0.6 cc < V̄1 = 0.715 cc: p1 stays on Eq. (15), smooth
N_SAMPLES = 1024


@pytest.fixture(scope="module")
def damped(params_n):
    """Code N with Δp = a q + k q|q| (a = 2 kPa/lpm) on both paths and b_r = 150 N s/m: smooth
    and damped, so 1024 samples resolve a cycle to ~1e-6 with the trapezoid rule."""
    paths = tuple(
        replace(t, law="linear-quadratic", linear_kPa_per_lpm=2.0) for t in params_n.track
    )
    rubber = replace(params_n.rubber, damping_N_s_m=150.0)
    return replace(params_n, track=paths, rubber=rubber)


@pytest.fixture(scope="module")
def sampled(damped):
    """One cycle from y0 (a small offset from rest, lanes X and 2X) sampled 1024 times."""
    s = system(damped, F_HZ)
    X = np.array([X_M, 2 * X_M])
    sc = s.scales(X)
    y0 = 0.1 * sc * np.array([1.0, -0.5, 0.3])
    out = kernel.cycle(y0, X, 3, s, rtol=1e-10, atol_y=1e-10 * sc,
                       atol_f=1e-10 * np.full(2, 300.0), n_samples=N_SAMPLES)  # fmt: skip
    return s, X, y0, out


def test_end_state_matches_dop853_on_the_laws(damped, sampled):
    """y(2π) from the kernel and from scipy's DOP853 (rtol 1e-12) on the laws' right-hand side
    agree to 1e-7 of each state's scale (both integrate to ~1e-10)."""
    from scipy.integrate import solve_ivp

    s, X, y0, out = sampled
    eq = equilibrium(damped)
    w = s.omega
    for lane in range(2):

        def f(t, y, X=X[lane]):
            x, xd = X * np.sin(w * t), X * w * np.cos(w * t)
            return laws_rhs(damped, eq, F_HZ, y, x, xd)[0]

        ref = solve_ivp(f, (0, 1 / F_HZ), y0[lane], method="DOP853", rtol=1e-12,
                        atol=1e-14 * s.scales(X[lane])[0])  # fmt: skip
        sc = s.scales(X[lane])[0]
        assert_allclose(out.y_end[lane] / sc, ref.y[:, -1] / sc, atol=1e-7)


def _trap(v, theta):
    return np.trapezoid(v, theta, axis=0)


def test_named_quadratures_are_the_integrals_of_the_samples(damped, sampled):
    """Each entry of quad_layout (F0, Fsin, Fcos per harmonic, q_j sin and cos, work ∮F dx,
    the track and rubber losses ∫ rate dt) against the trapezoid rule on the 1025 samples:
    error ~ h²/12 · |f''| ~ 1e-5 of each integral's scale, far below the O(1) differences between
    entries that a wrong index would give."""
    s, X, y0, out = sampled
    eq = equilibrium(damped)
    ql = s.layout.quad_layout(3)
    assert ql["size"] == out.quad.shape[1]
    theta = np.linspace(0, 2 * np.pi, N_SAMPLES + 1)
    for lane in range(2):
        rec = out.record[lane]
        y = rec[:, :3].T
        x, xd = X[lane] * np.sin(theta), X[lane] * s.omega * np.cos(theta)
        _f, p1, p2, V1, V2, F, loss, rub = laws_rhs(damped, eq, F_HZ, y, x, xd)
        q = out.quad[lane]
        Fs = np.abs(F).max() * 2 * np.pi
        assert_allclose(q[ql["F0"]], _trap(F, theta), atol=2e-5 * Fs)
        for m in range(1, 4):
            assert_allclose(
                q[ql["Fsin"]][m - 1], _trap(F * np.sin(m * theta), theta), atol=2e-5 * Fs
            )
            assert_allclose(
                q[ql["Fcos"]][m - 1], _trap(F * np.cos(m * theta), theta), atol=2e-5 * Fs
            )
        for j in range(2):
            qj = y[1 + j]
            qs = np.abs(qj).max() * 2 * np.pi
            assert_allclose(
                q[ql[f"q_i{j + 1}_sin"]], _trap(qj * np.sin(theta), theta), atol=2e-5 * qs
            )
            assert_allclose(
                q[ql[f"q_i{j + 1}_cos"]], _trap(qj * np.cos(theta), theta), atol=2e-5 * qs
            )
            assert q[ql["qsin"]][j] == q[ql[f"q_i{j + 1}_sin"]]
            assert q[ql["qcos"]][j] == q[ql[f"q_i{j + 1}_cos"]]
        work = _trap(F * xd / s.omega, theta)  # ∮ F_T dx = ∫ F_T ẋ dθ/ω
        assert_allclose(q[ql["work"]], work, rtol=1e-4)
        assert_allclose(q[ql["track_rate"]], _trap(loss / s.omega, theta), rtol=1e-4)
        assert_allclose(q[ql["rubber_rate"]], _trap(rub / s.omega, theta), rtol=1e-4)
        # the samples' signals are the laws at the sampled states (REC_* columns)
        assert_allclose(rec[:, 3 + kernel.REC_P1], p1, rtol=1e-12)
        assert_allclose(rec[:, 3 + kernel.REC_P2], p2, rtol=1e-12)
        assert_allclose(rec[:, 3 + kernel.REC_V1], V1, rtol=1e-9, atol=1e-18)
        assert_allclose(rec[:, 3 + kernel.REC_V2], V2, rtol=1e-12)
        assert_allclose(rec[:, 3 + kernel.REC_F], F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
        # the first sample is the start state, the last the end state
        assert_array_equal(rec[0, :3], y0[lane])
        assert_allclose(rec[-1, :3], out.y_end[lane], rtol=1e-12)
        # the extremes bound the samples, and the samples reach them to the sampling's accuracy
        ext = out.extremes[lane, 0]
        pairs = ((kernel.EXT_P1MIN, p1, True), (kernel.EXT_P1MAX, p1, False),
                 (kernel.EXT_V1MIN, V1, True), (kernel.EXT_V1MAX, V1, False),
                 (kernel.EXT_V2MIN, V2, True), (kernel.EXT_V2MAX, V2, False))  # fmt: skip
        for col, sig, lo in pairs:
            edge = sig.min() if lo else sig.max()
            span = sig.max() - sig.min()
            assert_allclose(ext[col], edge, atol=1e-4 * span)
            assert (ext[col] <= edge + 1e-12 * span) if lo else (ext[col] >= edge - 1e-12 * span)
        for j in range(2):
            assert_allclose(ext[kernel.EXT_Q + j], np.abs(y[1 + j]).max(), rtol=1e-4)


def test_outputs_have_their_documented_shapes(sampled):
    """CycleOut's arrays per lane; the grid trimmed to the steps taken, which sum to 2π."""
    s, _X, _y0, out = sampled
    S = s.n_states
    assert out.y_end.shape == (2, S)
    assert out.extremes.shape == (2, 2, 6 + 2)
    assert out.status.shape == (2, 4)
    assert out.steps.shape == (2, 2)
    assert out.h_next.shape == (2,)
    assert out.quad.shape == (2, s.layout.quad_layout(3)["size"])
    assert_array_equal(out.status[:, 0], kernel.STATUS_OK)
    assert out.record.shape == (2, N_SAMPLES + 1, S + 5)
    assert out.jac is None
    n = out.grid_n
    assert n.dtype == np.int64  # a count of steps
    assert out.grid.shape == (2, n.max())
    assert_array_equal(n, out.steps[:, 0])
    for lane in range(2):
        assert_allclose(out.grid[lane, : n[lane]].sum(), 2 * np.pi, rtol=1e-12)
    assert np.all(out.h_next > 0)


def test_default_first_step_and_the_step_limit(damped):
    """Without h0 the first step tried is 2π/256 (the run is the one with h0 = 2π/256 given);
    a given h0 is the first step; max_steps = 5 stops the lane with status 3 (too many steps);
    no samples: no record."""
    s = system(damped, F_HZ)
    X = np.array([X_M])
    sc = s.scales(X)
    kw = dict(rtol=1e-6, atol_y=1e-6 * sc, atol_f=np.array([1e-3]))
    out = kernel.cycle(np.zeros((1, 3)), X, 1, s, **kw)
    given = kernel.cycle(np.zeros((1, 3)), X, 1, s, h0=np.array([2 * np.pi / 256]), **kw)
    assert_array_equal(out.grid, given.grid)  # the same steps from the same first try
    assert_array_equal(out.y_end, given.y_end)
    assert out.record is None
    out = kernel.cycle(np.zeros((1, 3)), X, 1, s, h0=np.array([0.01]), **kw)
    assert out.grid[0, 0] == 0.01
    out = kernel.cycle(np.zeros((1, 3)), X, 1, s, max_steps=5, **kw)
    assert out.status[0, 0] == kernel.STATUS_STEPS


def test_replayed_grid_and_monodromy_matrix(damped):
    """Replaying a cycle's own grid gives its end state (the same steps); the monodromy matrix
    of the replay is ∂y(2π)/∂y0 by central differences of the replayed map (steps 1e-4 of the
    scales: the map is smooth; truncation ~1e-8, rounding ~1e-9 relative)."""
    s = system(damped, F_HZ)
    X = np.array([X_M])
    sc = s.scales(X)
    kw = dict(rtol=1e-9, atol_y=1e-9 * sc, atol_f=np.array([1e-6]))
    y0 = np.zeros((1, 3))
    ad = kernel.cycle(y0, X, 1, s, **kw)
    rep = kernel.cycle(y0, X, 1, s, grid=ad.grid, grid_n=ad.grid_n, jacobian=True, **kw)
    assert_allclose(rep.y_end / sc, ad.y_end / sc, rtol=0, atol=1e-12)
    assert_array_equal(rep.grid_n, ad.grid_n)
    assert 0 < rep.status[0, 3] <= 1.0  # every replayed step was accepted once: error ≤ tol
    assert rep.jac.shape == (1, 3, 3)
    fd = np.empty((3, 3))
    for k in range(3):
        d = np.zeros((1, 3))
        d[0, k] = 1e-4 * sc[0, k]
        yp = kernel.cycle(y0 + d, X, 1, s, grid=ad.grid, grid_n=ad.grid_n, **kw).y_end[0]
        ym = kernel.cycle(y0 - d, X, 1, s, grid=ad.grid, grid_n=ad.grid_n, **kw).y_end[0]
        fd[:, k] = (yp - ym) / (2 * d[0, k])
    scaled = rep.jac[0] * sc[0][None, :] / sc[0][:, None]  # each entry in the states' scales
    assert_allclose(scaled, fd * sc[0][None, :] / sc[0][:, None], atol=1e-6)


def test_step_budget_rule():
    """max(20 000, ⌈16 ρ / f⌉) steps, at most 4e6; 20 000 when ρ is NaN or missing (the rule
    of kernel.step_budget's docstring, on made-up rates)."""
    sys_ = SimpleNamespace
    assert kernel.step_budget(sys_(fastest_rate_1_s=100.3, frequency_hz=0.07)) == 22926
    assert kernel.step_budget(sys_(fastest_rate_1_s=135.0, frequency_hz=10.0)) == 20_000
    assert kernel.step_budget(sys_(fastest_rate_1_s=135.0, frequency_hz=1e-4)) == 4_000_000
    assert kernel.step_budget(sys_(fastest_rate_1_s=np.nan, frequency_hz=0.01)) == 20_000
    assert kernel.step_budget(sys_(frequency_hz=0.01)) == 20_000
    # just above the floor and just below the ceiling
    assert kernel.step_budget(sys_(fastest_rate_1_s=1250.07, frequency_hz=1.0)) == 20_002
    assert kernel.step_budget(sys_(fastest_rate_1_s=249_999.9, frequency_hz=1.0)) == 3_999_999
    assert type(kernel.step_budget(sys_(fastest_rate_1_s=100.3, frequency_hz=0.07))) is int


def test_arguments_are_checked(damped, monkeypatch):
    """A backend not in BACKENDS, a state of the wrong size, a replay with samples, numba asked
    for where it is missing: each refused with a message that names what is wrong."""
    s = system(damped, F_HZ)
    X = np.array([X_M])
    kw = dict(rtol=1e-6, atol_y=np.ones((1, 3)), atol_f=np.ones(1))
    with pytest.raises(
        ValueError, match=r"^backend 'fortran' is not one of \('numba', 'python'\)$"
    ):
        kernel.cycle(np.zeros((1, 3)), X, 1, s, backend="fortran", **kw)
    with pytest.raises(
        ValueError, match=r"^y0 has 2 states, the layout 3 \(\('V', 'q_i1', 'q_i2'\)\)$"
    ):
        kernel.cycle(np.zeros((1, 2)), X, 1, s, **kw)
    with pytest.raises(ValueError, match=r"^a replayed grid cannot also land on sample points$"):
        kernel.cycle(np.zeros((1, 3)), X, 1, s, grid=np.ones((1, 3)), grid_n=np.array([3]),
                     n_samples=1, **kw)  # fmt: skip
    monkeypatch.setattr(kernel, "HAVE_NUMBA", False)
    monkeypatch.setattr(kernel, "NUMBA_ERROR", "no module named numba")
    with pytest.raises(ImportError, match=r"^numba is not available: no module named numba$"):
        kernel.cycle(np.zeros((1, 3)), X, 1, s, backend="numba", **kw)


def test_one_sample_is_the_start_and_the_end(damped):
    """n_samples = 1 records θ = 0 and θ = 2π: the start state and the end state."""
    s = system(damped, F_HZ)
    X = np.array([X_M])
    sc = s.scales(X)
    kw = dict(rtol=1e-8, atol_y=1e-8 * sc, atol_f=np.array([1e-4]))
    y0 = 0.1 * sc
    out = kernel.cycle(y0, X, 1, s, n_samples=1, **kw)
    assert out.record.shape == (1, 2, 3 + 5)
    assert_array_equal(out.record[0, 0, :3], y0[0])
    assert_allclose(out.record[0, 1, :3], out.y_end[0], rtol=1e-12)
    plain = kernel.cycle(y0, X, 1, s, **kw)
    assert_allclose(plain.y_end / sc, out.y_end / sc, atol=1e-7)  # landing on 2π changes steps


def test_a_lane_that_starts_outside_the_domain(damped):
    """A start with V2 ≤ 0 (V = V̄2 + 1 cc) stops that lane at once with status 1 and the V2
    reached; no step is taken, and the trimmed grid keeps one column; the other lane runs."""
    s = system(damped, F_HZ)
    X = np.array([X_M, X_M])
    sc = s.scales(X)
    y0 = np.zeros((2, 3))
    y0[0, 0] = s.V2_bar_m3 + 1e-6
    out = kernel.cycle(y0, X, 1, s, rtol=1e-6, atol_y=1e-6 * sc, atol_f=np.ones(2))
    assert out.status[0, 0] == kernel.STATUS_DOMAIN
    assert_allclose(out.status[0, 2], -1e-6, rtol=1e-9)
    assert out.grid_n[0] == 0
    assert out.status[1, 0] == kernel.STATUS_OK
    assert out.grid.shape == (2, out.grid_n[1])
    one = kernel.cycle(y0[:1], X[:1], 1, s, rtol=1e-6, atol_y=1e-6 * sc[:1], atol_f=np.ones(1))
    assert one.grid.shape == (1, 1)


def test_default_step_limit_is_the_larger_of_ten_grids_and_twice_the_budget(damped, monkeypatch):
    """max_steps, when not given, is max(10 · MAX_GRID, 2 · step_budget) for an adaptive cycle
    and max(10 · MAX_GRID, 2 · the replayed grid's steps) for a replay (kernel.cycle's
    docstring); MAX_GRID made small (10, then 100) so that each term is the larger once. The
    value reaching the compiled cycle is read on its way in."""
    seen = []
    real = kernel.build

    class Spy:
        def __init__(self, k):
            self.k = k

        def cycle_for(self, ic, harmonics):
            fn = self.k.cycle_for(ic, harmonics)

            def rec(*args):
                seen.append(args[2][CYCLE_MAX_STEPS])  # max_steps, of the integer settings
                return fn(*args)

            return rec

    monkeypatch.setattr(kernel, "build", lambda key, backend: Spy(real(key, backend)))
    s = system(damped, F_HZ)
    X = np.array([X_M])
    sc = s.scales(X)
    kw = dict(rtol=1e-10, atol_y=1e-10 * sc, atol_f=np.array([1e-8]))
    full = kernel.cycle(np.zeros((1, 3)), X, 1, s, **kw)  # the real grid (MAX_GRID as shipped)
    n = int(full.grid_n[0])
    # MAX_GRID = 10: 2 · budget (16 ρ T ≈ 143 steps) and 2 n win; 30: 10 · 30 beats 2 · 143,
    # and 2 n beats 300
    for grid_size in (10, 30):
        monkeypatch.setattr(kernel, "MAX_GRID", grid_size)
        budget = kernel.step_budget(s)
        seen.clear()
        kernel.cycle(np.zeros((1, 3)), X, 1, s, **kw)
        kernel.cycle(np.zeros((1, 3)), X, 1, s, grid=full.grid, grid_n=full.grid_n, **kw)
        assert seen == [max(10 * grid_size, 2 * budget), max(10 * grid_size, 2 * n)]
    assert 2 * budget < 10 * 30 < 2 * n
    assert 10 * 10 < 2 * budget
