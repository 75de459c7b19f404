"""The sweep's stopping rule on the cycle corrected by Newton's next step (simulate/periodic.py):
the quadratures' sensitivities that the variational cycles integrate, and what the rule gives."""

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.simulate import kernel, sweep
from hydromount.simulate.equilibrium import equilibrium
from hydromount.simulate.periodic import _sens_rows
from hydromount.simulate.solve import solve_frequency


@pytest.mark.parametrize("name", ["kim-singh-1993-N", "kim-singh-1993-N-decoupler"])
def test_quadrature_sensitivities_against_central_differences(name):
    """d/dy0 of ∫F_T, ∫F_T sin mθ, ∫F_T cos mθ and the flows' (the plate's) first harmonics,
    integrated with the variational equations, equal central differences of the quadratures
    over the same step grid replayed from y0 ± ε (ε = 1e-6 of each state's scale: the
    difference's truncation error ~ε² and its rounding ~1e-16/ε of the quadrature), within 1e-4
    of the largest sensitivity (the grid replayed at ±ε straddles the kink of p1 at V1 = 0 a
    little differently, measured 1e-5–7e-5)."""
    p = load_params(name)
    f, X = 15.0, np.array([0.3e-3, 1e-3])  # below and in the trapped-air regime
    sol = solve_frequency(p, equilibrium(p), f, X, harmonics=5, tol=1e-7, rtol=1e-8)
    s = sol.system
    sc = s.scales(X)
    kw = dict(rtol=1e-12, atol_y=1e-12 * sc, atol_f=np.full(len(X), 1e-9))
    out = kernel.cycle(sol.y0, X, 5, s, jacobian=True, **kw)
    rows = _sens_rows(s.layout, 5)
    assert out.sens.shape == (len(X), len(rows), s.n_states)
    for col in range(s.n_states):
        eps = 1e-6 * sc[:, col]
        up, down = sol.y0.copy(), sol.y0.copy()
        up[:, col] += eps
        down[:, col] -= eps
        qu = kernel.cycle(up, X, 5, s, grid=out.grid, grid_n=out.grid_n, **kw).quad[:, rows]
        qd = kernel.cycle(down, X, 5, s, grid=out.grid, grid_n=out.grid_n, **kw).quad[:, rows]
        fd = (qu - qd) / (2 * eps[:, None])
        an = out.sens[:, :, col]
        assert np.max(np.abs(fd - an)) <= 1e-4 * np.max(np.abs(an)), (name, col)


def test_corrected_cycles_meet_the_tolerance_against_a_tight_map():
    """A sweep that stops on corrected cycles (most of its points after two cycles) gives K, φ_K
    and Q̂ of the same map integrated at rtol 1e-11, tol 1e-10 within 1e-5 (the integrator's
    own error at rtol 1e-8 is a few 1e-6 over the benchmark map) and 0.005° (issue 8's
    accuracy targets); every point converged, and its reported delta_F (the estimate) < tol."""
    p = load_params("kim-singh-1993-N")
    f, X = np.arange(24.0, 34.0), [0.2e-3, 0.6e-3, 1e-3]  # 1 Hz apart, as the benchmark map
    fast = sweep(p, f, X, threads=1)
    tight = sweep(p, f, X, threads=1, rtol=1e-11, tol=1e-10)
    assert fast.converged.all()
    assert (fast.delta_F < fast.tol).all()
    assert (fast.cycles == 2).sum() >= fast.cycles.size // 3  # the rule is exercised
    assert np.max(np.abs(fast.K / tight.K - 1)) < 1e-5
    assert np.max(np.abs(np.degrees(fast.phi_K - tight.phi_K))) < 0.005
    assert np.max(np.abs(fast.Q / tight.Q - 1)) < 1e-4  # (Q̂: its own integrator error ~1e-5)
