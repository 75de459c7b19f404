"""The periodic steady state: Newton's method on the one-cycle map.

The steady state of x = X sin ωt is the fixed point y* = P(y*) of the map P that integrates one
cycle (θ from 0 to 2π) from the state y at θ = 0.  Each iteration integrates one cycle from y
with its monodromy matrix Φ = ∂P/∂y and takes the Newton step y ← y − (Φ − I)⁻¹ (P(y) − y)
(the plain step y ← P(y) when Newton's would leave the neighbourhood).  The cycle count is not
fixed: iteration stops when both

* the cycle-to-cycle change of F_T between the last two cycles, measured on its Fourier series
  up to the M-th harmonic, |ΔF_T0| + Σ_m |ΔF̂*_m|, relative to F̂_T1 (a bound on the largest
  change of the filtered F_T over the cycle), and
* the periodicity residual of the last cycle, max |P(y) − y| with V scaled by A_p X and the
  flows by A_p X ω,

are below ``tol``.  The integrator's own tolerance ``rtol`` sits well below ``tol``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernel

__all__ = ["DEFAULT_RTOL", "DEFAULT_TOL", "PeriodicOut", "periodic_states", "series"]

#: Default relative tolerance of the Dormand–Prince step control (see docs/performance.md).
DEFAULT_RTOL = 1e-8
#: Default tolerance of the cycle-to-cycle change of F_T and of the periodicity residual.
DEFAULT_TOL = 1e-7
#: A replayed step grid whose largest error estimate exceeds this many tolerances is re-adapted.
REPLAY_ERROR = 4.0
#: Below this periodicity residual the next cycle skips the variational equations.
JACOBIAN_RESIDUAL = 1e-9
#: While the periodicity residual is above this, every cycle adapts its own step grid.
READAPT_RESIDUAL = 1e-3


def series(quad: np.ndarray, harmonics: int) -> np.ndarray:
    """Fourier series of F_T from the quadratures: (F_T0, a_1..a_M, b_1..b_M) with
    F_T ≈ F_T0 + Σ a_m sin mθ + b_m cos mθ (Eqs. 28–30: a_m = 2 P_m, b_m = 2 Q_m)."""
    q = np.atleast_2d(quad)
    out = np.empty((q.shape[0], 1 + 2 * harmonics))
    out[:, 0] = q[:, 0] / (2.0 * np.pi)
    out[:, 1:] = q[:, 1 : 1 + 2 * harmonics] / np.pi
    return out


@dataclass
class PeriodicOut:
    """Per lane: the periodic start state, the last cycle's kernel output, convergence info."""

    y0: np.ndarray  # (L, S) state at θ = 0 of the last cycle
    quad: np.ndarray  # (L, NQ) the last cycle's quadratures
    extremes: np.ndarray  # (L, 2, 6 + NH) the last cycle's extremes
    cycles: np.ndarray  # (L,) cycles integrated
    delta_F: np.ndarray  # (L,) last cycle-to-cycle change of F_T (relative)
    residual: np.ndarray  # (L,) last periodicity residual (scaled)
    converged: np.ndarray  # (L,) bool
    steps: np.ndarray  # (L,) accepted steps of the last cycle
    h_next: np.ndarray  # (L,) next step proposal [rad]


def periodic_states(
    system,
    X: np.ndarray,
    y_guess: np.ndarray,
    *,
    harmonics: int,
    force_scale: np.ndarray,
    h0: np.ndarray | None = None,
    tol: float = DEFAULT_TOL,
    rtol: float = DEFAULT_RTOL,
    max_cycles: int = 60,
    backend: str | None = None,
    on_failure=None,
) -> PeriodicOut:
    """Periodic steady states for the lanes ``X`` of one system (one frequency).

    Parameters
    ----------
    system : System
        The model at one frequency (:func:`~.model.system`), with its layout.
    X : numpy.ndarray, shape (L,)
        Amplitudes [m].
    y_guess : numpy.ndarray, shape (L, S)
        Start guesses (rest, or the periodic state at a neighbouring frequency).
    harmonics : int
        Harmonics of F_T to integrate.
    force_scale : numpy.ndarray, shape (L,)
        A scale of F_T's amplitude per lane (sets the quadratures' absolute tolerance) [N].
    h0 : numpy.ndarray, optional
        First step per lane [rad].
    tol, rtol, max_cycles
        Convergence tolerance, integrator tolerance, most cycles per lane.
    backend : str, optional
        Kernel backend.
    on_failure : callable(lane, status_row, X_lane, cycle)
        Called (and expected to raise) when a lane leaves a law's domain.
    """
    X = np.asarray(X, float)
    L, S = y_guess.shape
    lay = system.layout
    scale = system.scales(X)  # each state's own scale (A_p X for V, A_p X ω for a flow, …)
    atol_y = rtol * scale
    atol_f = rtol * 2.0 * np.pi * np.asarray(force_scale, float)
    y = np.array(y_guess, float)
    h = np.full(L, 2.0 * np.pi / 256) if h0 is None else np.array(h0, float)
    cycles = np.zeros(L, int)
    delta = np.full(L, np.inf)
    resid = np.full(L, np.inf)
    steps = np.zeros(L, int)
    done = np.zeros(L, bool)
    adapt = np.ones(L, bool)  # adapt the step grid on the next cycle
    grids: list[np.ndarray | None] = [None] * L  # each lane's step grid (a view)
    grid_n = np.zeros(L, np.int64)
    prev = np.full((L, 1 + 2 * harmonics), np.nan)
    base_y = y.copy()  # line search: where the current Newton step was taken
    base_r = np.full(L, np.inf)  # ... the residual there
    step = np.zeros((L, S))  # ... the step, scaled
    lam = np.ones(L)  # ... and the fraction of it being tried
    quad = np.zeros((L, lay.quad_layout(harmonics)["size"]))
    extremes = np.zeros((L, 2, 6 + len(lay.signals)))
    while not done.all():
        for adaptive in (True, False):
            lanes = np.flatnonzero(~done & (adapt == adaptive))
            if lanes.size == 0:
                continue
            grid = None
            if not adaptive:
                width = int(grid_n[lanes].max())
                grid = np.stack([grids[lane][:width] for lane in lanes])
            # the monodromy matrix is needed for Newton's step only: not on a cycle that will
            # most likely be the last (residual already far below the tolerance's square root)
            jac = not np.all(resid[lanes] < JACOBIAN_RESIDUAL)
            out = kernel.cycle(
                y[lanes], X[lanes], harmonics, system, rtol=rtol, atol_y=atol_y[lanes],
                atol_f=atol_f[lanes], h0=h[lanes], jacobian=jac, backend=backend,
                grid=grid, grid_n=None if adaptive else grid_n[lanes],
            )  # fmt: skip
            cycles[lanes] += 1
            code = out.status[:, 0]
            if adaptive:
                grid_n[lanes] = out.grid_n
                for i, lane in enumerate(lanes):
                    grids[lane] = out.grid[i]  # the full row: the stack above pads
                h[lanes] = out.h_next
            # a replayed step that left the domain: adapt again from the same y
            again = (code == kernel.STATUS_READAPT) & (not adaptive)
            adapt[lanes[again]] = True
            keep = ~again
            for i in np.flatnonzero(keep & (code != kernel.STATUS_OK)):
                if on_failure is not None:
                    on_failure(lanes[i], out.status[i], X[lanes[i]], int(cycles[lanes[i]]))
            lanes, out_i = lanes[keep], np.flatnonzero(keep)
            if lanes.size == 0:
                continue
            coef = series(out.quad[out_i], harmonics)
            d = coef - prev[lanes]
            f1 = np.hypot(coef[:, 1], coef[:, 1 + harmonics])
            f1 = np.where(f1 > 0, f1, 1.0)
            change = np.abs(d[:, 0]) + np.hypot(d[:, 1 : 1 + harmonics], d[:, 1 + harmonics :]).sum(
                1
            )
            delta[lanes] = np.where(np.isfinite(change), change / f1, np.inf)
            prev[lanes] = coef
            y_end = out.y_end[out_i]
            r = (y_end - y[lanes]) / scale[lanes]
            resid[lanes] = np.abs(r).max(axis=1)
            steps[lanes] = out.steps[out_i, 0]
            quad[lanes] = out.quad[out_i]
            extremes[lanes] = out.extremes[out_i]
            finished = ((delta[lanes] < tol) & (resid[lanes] < tol)) | (cycles[lanes] >= max_cycles)
            done[lanes[finished]] = True
            go = ~finished
            lanes, y_end, r = lanes[go], y_end[go], r[go]
            err_max = out.status[out_i[go], 3]
            jac_m = None if out.jac is None else out.jac[out_i[go]]
            # adapt the grid again while the orbit still moves, or when the grid no longer
            # meets the tolerance on it; otherwise replay it (a smooth, deterministic map)
            adapt[lanes] = (resid[lanes] > READAPT_RESIDUAL) | (
                (not adaptive) & (err_max > REPLAY_ERROR)
            )
            prev[lanes[adapt[lanes]]] = np.nan
            # Newton's step did not reduce the residual: halve it (a line search), and after
            # a few halvings fall back on the plain map y <- P(y)
            worse = resid[lanes] > (1.0 - 0.1 * lam[lanes]) * base_r[lanes]
            halve = worse & (lam[lanes] > 1.0 / 16.0)
            hl = lanes[halve]
            lam[hl] *= 0.5
            y[hl] = base_y[hl] + lam[hl, None] * step[hl] * scale[hl]
            if jac_m is None:  # a cycle without the matrix: the plain map
                newton, ok = None, np.zeros(len(lanes), bool)
            else:
                newton = _newton_steps(r, jac_m, scale[lanes])
                size = np.abs(np.where(np.isfinite(newton), newton, np.inf)).max(axis=1)
                ok = ~worse & (size <= 10.0)
            plain = (worse & ~halve) | (~worse & ~ok)
            pl = lanes[plain]
            y[pl] = y_end[plain]
            base_r[pl] = np.inf
            lam[pl] = 1.0
            nl = lanes[ok]
            if nl.size:
                base_y[nl] = y[nl]
                base_r[nl] = resid[nl]
                step[nl] = newton[ok]
                lam[nl] = 1.0
                y[nl] = y[nl] + newton[ok] * scale[nl]
    conv = (delta < tol) & (resid < tol)
    return PeriodicOut(y, quad, extremes, cycles, delta, resid, conv, steps, h)


def _newton_steps(r, phi, scale):
    """Newton's steps (Φ − I) Δ = −r on P(y) − y = 0 in scaled variables, per lane (NaN rows
    where the matrix is singular)."""
    a = phi * scale[:, None, :] / scale[:, :, None] - np.eye(r.shape[1])
    try:
        return np.linalg.solve(a, -r[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full_like(r, np.nan)
        for i in range(len(r)):
            try:
                out[i] = np.linalg.solve(a[i], -r[i])
            except np.linalg.LinAlgError:
                pass
        return out
