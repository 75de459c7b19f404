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
    matrix: np.ndarray | None = None  # (L, S, S) Newton's last matrix Φ − I (scaled)
    #: (L, 2) right-hand-side evaluations over all cycles: without, and with the variational
    #: equations
    evaluations: np.ndarray | None = None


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
    matrix: np.ndarray | None = None,
    reuse: bool = False,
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
    matrix : numpy.ndarray, shape (L, S, S), optional
        Newton's matrix Φ − I (scaled) to start from, e.g. ``out.matrix`` of the neighbouring
        frequency (NaN rows: none); default: the monodromy matrix of the first cycle.
    reuse : bool, optional
        Keep Newton's matrix between cycles (see the notes; the sweep does).  Default: a
        monodromy matrix on every cycle until the residual is below 1e-9 (the steady state at
        one point, whose numbers are then those of the simulator before issue 8).

    Notes
    -----
    With ``reuse``, Newton's matrix is the monodromy matrix of the variational equations only
    where it is needed: on the first cycle (unless ``matrix`` is given), and after a step that
    failed to reduce the residual.  Between those, the matrix is kept and improved by Broyden's
    rank-one update from each cycle's change of state and residual, so most cycles integrate the
    state and the quadratures alone (3 of 4 on the benchmark map).  Carrying the matrix from one
    frequency to the next instead was measured slower: Broyden's updates from an old matrix
    converge linearly and cost more cycles than the one variational cycle saves.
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
    B = np.full((L, S, S), np.nan) if matrix is None else np.array(matrix, float)
    have_B = np.isfinite(B).all(axis=(1, 2))
    fresh = np.zeros(L, bool)  # the matrix is this point's own monodromy matrix
    step_fresh = np.zeros(L, bool)  # ... and was when the step under test was taken
    want_jac = ~have_B  # integrate the variational equations on the next cycle
    last_y = np.full((L, S), np.nan)  # the previous cycle's start and residual (scaled),
    last_r = np.full((L, S), np.nan)  # for Broyden's update
    quad = np.zeros((L, lay.quad_layout(harmonics)["size"]))
    extremes = np.zeros((L, 2, 6 + len(lay.signals)))
    evaluations = np.zeros((L, 2), np.int64)
    while not done.all():
        for adaptive in (True, False):
            for jac in (True, False):
                group = ~done & (adapt == adaptive)
                # not on a cycle that will most likely be the last (residual already far
                # below the tolerance's square root)
                group &= (want_jac & (resid >= JACOBIAN_RESIDUAL)) == jac
                lanes = np.flatnonzero(group)
                if lanes.size:
                    _cycle_lanes(locals())
    conv = (delta < tol) & (resid < tol)
    out = PeriodicOut(y, quad, extremes, cycles, delta, resid, conv, steps, h)
    out.matrix = B
    out.evaluations = evaluations
    return out


def _cycle_lanes(v: dict) -> None:
    """One cycle for ``v["lanes"]`` of :func:`periodic_states` (its local variables), and the
    next start state of each (Newton's step, a line-search step, or the plain map)."""
    lanes, adaptive, jac = v["lanes"], v["adaptive"], v["jac"]
    y, X, h, scale = v["y"], v["X"], v["h"], v["scale"]
    grids, grid_n, adapt, cycles = v["grids"], v["grid_n"], v["adapt"], v["cycles"]
    harmonics, tol, prev = v["harmonics"], v["tol"], v["prev"]
    delta, resid, done, steps = v["delta"], v["resid"], v["done"], v["steps"]
    B, have_B, fresh, want_jac = v["B"], v["have_B"], v["fresh"], v["want_jac"]
    step_fresh = v["step_fresh"]
    last_y, last_r = v["last_y"], v["last_r"]
    base_y, base_r, step, lam = v["base_y"], v["base_r"], v["step"], v["lam"]
    grid = None
    if not adaptive:
        width = int(grid_n[lanes].max())
        grid = np.zeros((lanes.size, width))  # rows of different lengths: padded (unread)
        for i, lane in enumerate(lanes):
            n = int(grid_n[lane])
            grid[i, :n] = grids[lane][:n]
    out = kernel.cycle(
        y[lanes], X[lanes], harmonics, v["system"], rtol=v["rtol"], atol_y=v["atol_y"][lanes],
        atol_f=v["atol_f"][lanes], h0=h[lanes], jacobian=jac, backend=v["backend"],
        grid=grid, grid_n=None if adaptive else grid_n[lanes],
    )  # fmt: skip
    cycles[lanes] += 1
    # Dormand-Prince with FSAL: 6 evaluations per step, one more for the first
    v["evaluations"][lanes, int(jac)] += 6 * out.steps.sum(axis=1).astype(np.int64) + 1
    code = out.status[:, 0]
    if adaptive:
        grid_n[lanes] = out.grid_n
        for i, lane in enumerate(lanes):
            grids[lane] = out.grid[i]  # the call's steps taken (the replay above pads)
        h[lanes] = out.h_next
    # a replayed step that left the domain: adapt again from the same y
    again = (code == kernel.STATUS_READAPT) & (not adaptive)
    adapt[lanes[again]] = True
    keep = ~again
    for i in np.flatnonzero(keep & (code != kernel.STATUS_OK)):
        if v["on_failure"] is not None:
            v["on_failure"](lanes[i], out.status[i], X[lanes[i]], int(cycles[lanes[i]]))
    lanes, out_i = lanes[keep], np.flatnonzero(keep)
    if lanes.size == 0:
        return
    coef = series(out.quad[out_i], harmonics)
    d = coef - prev[lanes]
    f1 = np.hypot(coef[:, 1], coef[:, 1 + harmonics])
    f1 = np.where(f1 > 0, f1, 1.0)
    change = np.abs(d[:, 0]) + np.hypot(d[:, 1 : 1 + harmonics], d[:, 1 + harmonics :]).sum(1)
    delta[lanes] = np.where(np.isfinite(change), change / f1, np.inf)
    prev[lanes] = coef
    y_end = out.y_end[out_i]
    r = (y_end - y[lanes]) / scale[lanes]
    resid[lanes] = np.abs(r).max(axis=1)
    steps[lanes] = out.steps[out_i, 0]
    v["quad"][lanes] = out.quad[out_i]
    v["extremes"][lanes] = out.extremes[out_i]
    # Newton's matrix: the monodromy matrix where it was integrated, else Broyden's update
    ys = y[lanes] / scale[lanes]
    if jac:
        phi = out.jac[out_i]
        B[lanes] = phi * scale[lanes, None, :] / scale[lanes, :, None] - np.eye(r.shape[1])
        have_B[lanes] = True
        fresh[lanes] = True
    elif v["reuse"]:
        ds = ys - last_y[lanes]
        dr = r - last_r[lanes]
        ss = (ds * ds).sum(axis=1)
        upd = have_B[lanes] & np.isfinite(ss) & (ss > 0)
        if upd.any():
            li = lanes[upd]
            bs = np.einsum("lij,lj->li", B[li], ds[upd])
            B[li] += (dr[upd] - bs)[:, :, None] * ds[upd][:, None, :] / ss[upd][:, None, None]
            fresh[li] = False
    last_y[lanes] = ys
    last_r[lanes] = r
    want_jac[lanes] = not v["reuse"]
    if not jac and not v["reuse"]:  # without the matrix: the plain map (no Broyden)
        have_B[lanes] = False
    finished = ((delta[lanes] < tol) & (resid[lanes] < tol)) | (cycles[lanes] >= v["max_cycles"])
    done[lanes[finished]] = True
    go = ~finished
    lanes, y_end, r = lanes[go], y_end[go], r[go]
    err_max = out.status[out_i[go], 3]
    # adapt the grid again while the orbit still moves, or when the grid no longer meets the
    # tolerance on it; otherwise replay it (a smooth, deterministic map)
    adapt[lanes] = (resid[lanes] > READAPT_RESIDUAL) | ((not adaptive) & (err_max > REPLAY_ERROR))
    prev[lanes[adapt[lanes]]] = np.nan
    # the step did not reduce the residual: with a kept or updated matrix, go back and take the
    # monodromy matrix there; with a fresh one, halve the step (a line search), and after a few
    # halvings fall back on the plain map y <- P(y)
    worse = resid[lanes] > (1.0 - 0.1 * lam[lanes]) * base_r[lanes]
    redo = worse & ~step_fresh[lanes] & (resid[lanes] >= JACOBIAN_RESIDUAL)
    rl = lanes[redo]
    y[rl] = base_y[rl]
    want_jac[rl] = True
    have_B[rl] = False
    base_r[rl] = np.inf
    last_y[rl] = np.nan
    worse &= ~redo
    halve = worse & (lam[lanes] > 1.0 / 16.0)
    hl = lanes[halve]
    lam[hl] *= 0.5
    y[hl] = base_y[hl] + lam[hl, None] * step[hl] * scale[hl]
    usable = have_B[lanes] & ~redo
    newton = np.full_like(r, np.nan)
    if usable.any():
        newton[usable] = _newton_steps(r[usable], B[lanes[usable]])
    size = np.abs(np.where(np.isfinite(newton), newton, np.inf)).max(axis=1)
    ok = ~worse & ~redo & usable & (size <= 10.0)
    plain = (worse & ~halve) | (~worse & ~redo & ~ok)
    pl = lanes[plain]
    y[pl] = y_end[plain]
    base_r[pl] = np.inf
    lam[pl] = 1.0
    # a lane without a matrix that took the plain map: integrate one on the next cycle
    want_jac[pl] = ~have_B[pl] | fresh[pl]
    nl = lanes[ok]
    if nl.size:
        base_y[nl] = y[nl]
        base_r[nl] = resid[nl]
        step[nl] = newton[ok]
        step_fresh[nl] = fresh[nl]
        lam[nl] = 1.0
        y[nl] = y[nl] + newton[ok] * scale[nl]


def _newton_steps(r, a):
    """Newton's steps (Φ − I) Δ = −r on P(y) − y = 0 in scaled variables, per lane, for the
    matrices ``a`` = Φ − I (NaN rows where a matrix is singular)."""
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
