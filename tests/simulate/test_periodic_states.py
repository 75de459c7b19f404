"""periodic_states and series: the Fourier series from known quadratures, the argument checks,
the failure callback per lane, the default first step, and the iteration's output against the
single-point steady state."""

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.simulate import equilibrium, kernel, periodic, steady_state
from hydromount.simulate.model import system
from hydromount.simulate.solve import force_scale, solve_frequency


def test_series_of_known_quadratures():
    """F = c + Σ a_m sin mθ + b_m cos mθ has ∫F dθ = 2π c, ∫F sin mθ = π a_m, ∫F cos mθ = π b_m
    over a cycle (integrated here on a uniform periodic grid: exact for a trig polynomial);
    series recovers (c, a_1..a_M, b_1..b_M), one row per lane, later columns ignored."""
    M, n = 3, 64
    theta = 2 * np.pi * np.arange(n) / n
    rng = np.random.default_rng(5)
    rows, want = [], []
    for _lane in range(2):
        c, a, b = rng.normal(), rng.normal(size=M), rng.normal(size=M)
        F = c + sum(a[m] * np.sin((m + 1) * theta) + b[m] * np.cos((m + 1) * theta)
                    for m in range(M))  # fmt: skip
        quad = [F.sum() * 2 * np.pi / n]
        quad += [(F * np.sin((m + 1) * theta)).sum() * 2 * np.pi / n for m in range(M)]
        quad += [(F * np.cos((m + 1) * theta)).sum() * 2 * np.pi / n for m in range(M)]
        rows.append([*quad, 123.0, -7.0])  # the signals' and energies' quadratures after
        want.append([c, *a, *b])
    out = periodic.series(np.array(rows), M)
    np.testing.assert_allclose(out, want, rtol=0, atol=1e-13)
    one = periodic.series(np.array(rows[0]), M)  # one lane as a 1-D vector
    assert one.shape == (1, 1 + 2 * M)
    np.testing.assert_allclose(one[0], want[0], rtol=0, atol=1e-13)


@pytest.fixture(scope="module")
def sys10(params_n):
    s = system(params_n, 10.0, equilibrium(params_n))
    x = np.array([0.5e-3, 1e-3])
    return s, x, dict(harmonics=5, force_scale=force_scale(s, x))


def test_arguments_are_checked(sys10, monkeypatch):
    """A guess of the wrong state size names both sizes and the states; an unknown backend
    names the known ones; numba asked for where it is missing says why."""
    s, x, kw = sys10
    with pytest.raises(ValueError, match="y_guess has") as info:
        periodic.periodic_states(s, x, np.zeros((2, 4)), **kw)
    assert str(info.value) == "y_guess has 4 states, the layout 3 (('V', 'q_i1', 'q_i2'))"
    with pytest.raises(ValueError, match="backend") as info:
        periodic.periodic_states(s, x, np.zeros((2, 3)), backend="fortran", **kw)
    assert str(info.value) == "backend 'fortran' is not one of ('numba', 'python')"
    monkeypatch.setattr(kernel, "HAVE_NUMBA", False)
    monkeypatch.setattr(kernel, "NUMBA_ERROR", "No module named 'numba'")
    with pytest.raises(ImportError) as info:
        periodic.periodic_states(s, x, np.zeros((2, 3)), backend="numba", **kw)
    assert str(info.value) == "numba is not available: No module named 'numba'"


def test_the_orbit_is_the_steady_states(params_n, sys10):
    """From rest, the lanes' periodic starts are those of steady_state at each amplitude (the
    same orbit, tol 1e-7 in the scaling A_p X, A_p X ω: 1e-5 of it allowed), converged; the
    default first step is the sweep's 2π/256 (the same numbers as passing it)."""
    s, x, kw = sys10
    out = periodic.periodic_states(s, x, np.zeros((2, 3)), **kw)
    assert out.converged.all()
    assert (out.residual < 1e-7).all()
    assert (out.delta_F < 1e-7).all()
    # the fields' types (PeriodicOut): counts are integers, converged is a bool per lane
    assert out.cycles.dtype == np.int64
    assert out.steps.dtype == np.int64
    assert out.evaluations.dtype == np.int64
    assert out.converged.dtype == bool
    assert (out.cycles >= 2).all()
    assert (out.evaluations.sum(axis=1) > out.steps).all()
    assert (out.steps > 0).all()
    a_p = params_n.rubber.piston_area_m2
    for j, xj in enumerate(x):
        ss = steady_state(params_n, 10.0, xj, samples_per_cycle=8)
        y = np.array([ss.V1[0] - s.V1_bar_m3, ss.q_i1[0], ss.q_i2[0]])
        scale = np.array([a_p * xj, a_p * xj * s.omega, a_p * xj * s.omega])
        assert np.max(np.abs(out.y0[j] - y) / scale) < 1e-5
        # F_T's series from the quadratures: K of the steady state (1e-6)
        c = periodic.series(out.quad[j], 5)[0]
        assert np.hypot(c[1], c[6]) / xj == pytest.approx(ss.K_N_m, rel=1e-6)
    # the defaults (no reuse: a monodromy matrix each cycle) are the single point's solver:
    # the same numbers as solve_frequency's, which steady_state runs
    ref = solve_frequency(params_n, equilibrium(params_n), 10.0, x)
    np.testing.assert_array_equal(out.y0, ref.y0)
    np.testing.assert_array_equal(out.evaluations, ref.evaluations)
    same = periodic.periodic_states(s, x, np.zeros((2, 3)), h0=np.full(2, 2 * np.pi / 256), **kw)
    np.testing.assert_array_equal(same.y0, out.y0)
    np.testing.assert_array_equal(same.evaluations, out.evaluations)


def test_at_most_60_cycles_by_default(sys10):
    """A tolerance no orbit meets (0: the cycles repeat to the last bit at best): the
    iteration stops after the default 60 cycles, not converged, the last changes finite."""
    s, x, kw = sys10
    out = periodic.periodic_states(s, x[:1], np.zeros((1, 3)), tol=0.0, **kw)
    assert out.cycles.tolist() == [60]
    assert not out.converged[0]
    assert np.isfinite(out.delta_F[0])
    assert np.isfinite(out.residual[0])


def test_failure_is_reported_per_lane():
    """The stiff rubber at 5 Hz: the 2 mm lane leaves V2's domain, the 0.5 mm lane does not;
    on_failure is called once, for that lane, with its status row (domain code, and the
    volume reached: V2 ≤ 0), its amplitude and the cycle it failed in."""
    p = load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})
    s = system(p, 5.0, equilibrium(p))
    x = np.array([0.5e-3, 2e-3])
    calls = []
    out = periodic.periodic_states(
        s, x, np.zeros((2, 3)), harmonics=5, force_scale=force_scale(s, x),
        on_failure=lambda *a: calls.append(a),
    )  # fmt: skip
    assert len(calls) == 1
    lane, row, x_lane, cycle = calls[0]
    assert (lane, x_lane) == (1, 2e-3)
    assert type(lane) is int
    assert type(cycle) is int
    assert cycle >= 1
    assert int(row[0]) == kernel.STATUS_DOMAIN
    assert row[2] <= 0.0  # the lower chamber's volume reached
    assert cycle == int(row[3])
    assert out.converged[0]
    assert not out.converged[1]


def test_sensitivity_rows_are_the_series_and_the_first_harmonics(params_n):
    """The quadratures with sensitivities: F_T's 1 + 2M series terms, then each harmonic
    signal's sin and cos (module notes: what the corrected cycle reports)."""
    lay = system(params_n, 10.0).layout
    ql = lay.quad_layout(3)
    rows = periodic._sens_rows(lay, 3)
    assert rows.dtype == np.int64
    want = list(range(7))
    for name in lay.signals:
        want += [ql[f"{name}_sin"], ql[f"{name}_cos"]]
    assert rows.tolist() == want
    assert len(lay.signals) >= 2  # the two track flows at least


def test_a_given_newton_matrix_spares_the_first_monodromy(sys10):
    """With reuse and Newton's matrix given (here the converged orbit's own), the iteration
    started on that orbit needs no variational equations; without the matrix, its first cycle
    integrates them (the documented default); both stay on the orbit (1e-5 of A_p X scale)."""
    s, x, kw = sys10
    out = periodic.periodic_states(s, x, np.zeros((2, 3)), reuse=True, **kw)
    again = periodic.periodic_states(s, x, out.y0, reuse=True, matrix=out.matrix, **kw)
    fresh = periodic.periodic_states(s, x, out.y0, reuse=True, **kw)
    assert again.converged.all()
    assert fresh.converged.all()
    assert (again.evaluations[:, 1] == 0).all()
    assert (fresh.evaluations[:, 1] > 0).all()
    scale = s.scales(x)
    assert np.max(np.abs(again.y0 - out.y0) / scale) < 1e-5
