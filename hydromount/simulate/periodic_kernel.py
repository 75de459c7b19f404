"""Newton's method on the periodic orbit, lane by lane, in one compiled call.

The function made by :func:`make_periodic` runs, for each lane (an amplitude) of one system,
the iteration that :mod:`.periodic` describes: one cycle of the integrator
(:mod:`.kernel_dopri`: its step loop, the global ``_steps`` bound by :func:`~.jit.build`,
in work arrays allocated once per call) from the lane's
state, the periodicity residual, Newton's step on P(y) − y = 0 with the monodromy matrix (or,
with ``reuse``, that matrix kept and improved by Broyden's rank-one update), a line search, the
plain map as the fallback, and the stopping rule, until the lane has converged or used its
cycles.  The lanes are independent of each other, so a sweep may split them over threads (the
compiled function releases the GIL) and get the serial numbers bit for bit.

Like the cycle it is plain Python that numba compiles (``cache=True``, one compile per model
structure); with ``backend="python"`` the same function runs interpreted.  A sweep's
continuation over frequencies around it: :mod:`.march_kernel`.
"""

from __future__ import annotations

import math

import numpy as np

from ..components.kernelfn import kernel_function
from .kernel_dopri import (
    CYCLE_JAC,
    CYCLE_M,
    CYCLE_MAX_STEPS,
    CYCLE_OMEGA,
    CYCLE_REPLAY,
    CYCLE_RTOL,
    CYCLE_SAMPLES,
    N_CYCLE_CTRL,
    N_CYCLE_OPTS,
    cycle_work,
)

__all__ = [
    "NEWTON_BUDGET", "NEWTON_JAC_RESIDUAL", "NEWTON_M", "NEWTON_MAX_CYCLES", "NEWTON_MAX_STEPS",
    "NEWTON_OMEGA", "NEWTON_READAPT_RESIDUAL", "NEWTON_REPLAY_ERROR", "NEWTON_REUSE",
    "NEWTON_RTOL", "NEWTON_STEP_TOL", "NEWTON_TOL", "N_NEWTON_CTRL", "N_NEWTON_OPTS",
    "make_periodic",
]  # fmt: skip

#: The entries of the Newton iteration's float settings ``ctrl``: the integrator's relative
#: tolerance [-], the convergence tolerance [-], the angular frequency ω [rad/s], the residual
#: [-] down to which a cycle integrates the monodromy matrix, the residual [-] above which the
#: grid is adapted again, the replayed grid's largest error estimate [-] before it is, and the
#: bound on Newton's step [-] (× the tolerance) for a stop on the corrected cycle.
NEWTON_RTOL, NEWTON_TOL, NEWTON_OMEGA = 0, 1, 2
NEWTON_JAC_RESIDUAL, NEWTON_READAPT_RESIDUAL, NEWTON_REPLAY_ERROR, NEWTON_STEP_TOL = 3, 4, 5, 6
N_NEWTON_CTRL = 7
#: The entries of its integer settings ``opts``: the harmonics M, the most cycles per lane,
#: Newton's matrix kept between cycles (1) or not (0), the cycle's step budget (the grid's
#: length) and its most steps (accepted + rejected).
NEWTON_M, NEWTON_MAX_CYCLES, NEWTON_REUSE, NEWTON_BUDGET, NEWTON_MAX_STEPS = 0, 1, 2, 3, 4
N_NEWTON_OPTS = 5

_steps = None  # bound by jit.build to the combination's step loop (kernel_dopri.make_cycle)

STATUS_OK, STATUS_READAPT = 0, 4
_TWO_PI = 2.0 * math.pi


@kernel_function
def _solve(A, r, out, W):
    """``out`` = −A⁻¹ r by Gaussian elimination with partial pivoting (A small and square,
    ``W`` its work matrix, shape (S, S + 1)); False, ``out`` untouched, when A is singular or
    not finite."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            W[i, j] = A[i, j]
        W[i, n] = -r[i]
    for col in range(n):
        piv = col
        best = abs(W[col, col])
        for i in range(col + 1, n):
            if abs(W[i, col]) > best:
                best = abs(W[i, col])
                piv = i
        if not best > 0.0 or not math.isfinite(best):
            return False
        if piv != col:
            for j in range(n + 1):
                W[col, j], W[piv, j] = W[piv, j], W[col, j]
        for i in range(col + 1, n):
            fac = W[i, col] / W[col, col]
            for j in range(col, n + 1):
                W[i, j] -= fac * W[col, j]
    for i in range(n - 1, -1, -1):
        acc = W[i, n]
        for j in range(i + 1, n):
            acc -= W[i, j] * out[j]
        out[i] = acc / W[i, i]
    return True


@kernel_function
def _broyden(A, d_new, d_old, x_new, x_old, ss):
    """Broyden's rank-one update of ``A`` (rows of the change of d with the change of x):
    A += (Δd − A Δx) Δxᵀ / ``ss``, Δd = ``d_new − d_old``, Δx = ``x_new − x_old``,
    ``ss`` = |Δx|²."""
    for i in range(A.shape[0]):
        acc = 0.0
        for j in range(A.shape[1]):
            acc += A[i, j] * (x_new[j] - x_old[j])
        u = (d_new[i] - d_old[i]) - acc
        for j in range(A.shape[1]):
            A[i, j] += u * (x_new[j] - x_old[j]) / ss


def make_periodic(key: tuple, ic_const: tuple | None = None):
    """The lane-by-lane Newton iteration for a layout key (see :func:`~.jit.build`).

    Returns ``periodic(lanes, ctrl, opts, sens_rows, c, ic, out)``:

    Parameters
    ----------
    lanes : tuple of numpy.ndarray
        Per lane (L of them): ``y_guess`` (L, S) the start states [their units], ``X`` (L,)
        the stroke amplitudes [m], ``h0`` (L,) the first steps [rad], ``scale`` (L, S) the
        states' scales [their units], ``atol_y`` (L, S) their absolute tolerances [their
        units], ``atol_f`` (L,) the F_T quadratures' [N rad], ``B_in`` (L, S, S) Newton's
        matrix to start from (scaled, [-]; NaN: none).
    ctrl : numpy.ndarray, float64, shape (N_NEWTON_CTRL,)
        The float settings, by ``NEWTON_RTOL``, ``NEWTON_TOL``, ``NEWTON_OMEGA``,
        ``NEWTON_JAC_RESIDUAL``, ``NEWTON_READAPT_RESIDUAL``, ``NEWTON_REPLAY_ERROR``,
        ``NEWTON_STEP_TOL`` (the module's constants).
    opts : numpy.ndarray, int64, shape (N_NEWTON_OPTS,)
        The integer settings, by ``NEWTON_M``, ``NEWTON_MAX_CYCLES``, ``NEWTON_REUSE``,
        ``NEWTON_BUDGET``, ``NEWTON_MAX_STEPS``.
    sens_rows : numpy.ndarray, int64
        The quadratures whose sensitivities the cycle integrates.
    c, ic : numpy.ndarray
        The model's float and integer tables (:func:`~.model.system`).
    out : tuple of numpy.ndarray
        Filled per lane: ``y0`` (L, S) [their units], ``quad`` (L, NQ), ``extremes``
        (L, 2, NE), ``cycles`` (L,), ``delta_F`` (L,) [-], ``residual`` (L,) [-],
        ``converged`` (L,) bool, ``steps`` (L,), ``h_next`` (L,) [rad], ``matrix`` (L, S, S)
        [-], ``evaluations`` (L, 2) and ``fail`` (L, 4): the failing cycle's status row (code,
        phase [rad], value, its number), code 0 when the lane did not fail (the others as
        :class:`.periodic.PeriodicOut`).
    """
    KEY = (key, ic_const)

    def periodic(lanes, ctrl, opts, sens_rows, c, ic, out):
        """See :func:`.periodic.periodic_states` and :func:`make_periodic`; the outputs are
        filled per lane."""
        _ = KEY  # part of the compiled function's cache key
        y_guess, X_all, h0, scale, atol_y, atol_f, B_in = lanes
        (y_out, quad_out, ext_out, cycles_out, delta_out, resid_out, conv_out, steps_out, h_out,
         B_out, evals_out, fail_out) = out  # fmt: skip
        rtol = float(ctrl[NEWTON_RTOL])
        tol = float(ctrl[NEWTON_TOL])
        w = float(ctrl[NEWTON_OMEGA])
        jac_residual = float(ctrl[NEWTON_JAC_RESIDUAL])
        readapt_residual = float(ctrl[NEWTON_READAPT_RESIDUAL])
        replay_error = float(ctrl[NEWTON_REPLAY_ERROR])
        step_tol = float(ctrl[NEWTON_STEP_TOL])
        M = int(opts[NEWTON_M])
        max_cycles = int(opts[NEWTON_MAX_CYCLES])
        reuse = opts[NEWTON_REUSE] != 0
        budget = int(opts[NEWTON_BUDGET])
        max_steps = int(opts[NEWTON_MAX_STEPS])
        L, S = y_guess.shape
        NQ = quad_out.shape[1]
        NE = ext_out.shape[2]
        NR = sens_rows.shape[0]
        # one lane's arguments and outputs of the cycle integrator (lanes run one at a time)
        y1 = np.zeros((1, S))
        x1 = np.zeros(1)
        h1 = np.zeros(1)
        ay1 = np.zeros((1, S))
        af1 = np.zeros(1)
        grid = np.empty((1, budget))  # (each adaptive cycle writes it before a replay reads it)
        grid_n = np.zeros(1, np.int64)
        yo = np.zeros((1, S))
        qo = np.zeros((1, NQ))
        eo = np.zeros((1, 2, NE))
        so = np.zeros((1, 4))
        jo = np.zeros((1, S, S))
        ro = np.zeros((1, 1, 1))
        sto = np.zeros((1, 2))
        ho = np.zeros(1)
        seo = np.zeros((1, NR, S))
        work = cycle_work(ic, M)  # the step loop's work arrays
        # the cycle's arguments grouped once (the arrays above are refilled per cycle)
        lanes1 = (y1, x1, h1, ay1, af1)
        grids1 = (grid, grid_n)
        out1 = (yo, qo, eo, so, jo, ro, sto, ho, seo)
        ctrl1 = np.empty(N_CYCLE_CTRL)
        ctrl1[CYCLE_RTOL] = rtol
        ctrl1[CYCLE_OMEGA] = w
        opts1 = np.zeros(N_CYCLE_OPTS, np.int64)
        opts1[CYCLE_M] = M
        opts1[CYCLE_SAMPLES] = 0
        opts1[CYCLE_MAX_STEPS] = max_steps
        # the iteration's state (one lane)
        y = np.zeros(S)
        r = np.zeros(S)
        ys = np.zeros(S)
        base_y = np.zeros(S)
        step = np.zeros(S)
        newton = np.zeros(S)
        last_y = np.zeros(S)
        last_r = np.zeros(S)
        last_q = np.zeros(NR)
        B = np.zeros((S, S))
        Aw = np.zeros((S, S + 1))  # the linear solve's work matrix
        G = np.zeros((NR, S))
        pred = np.zeros(NR)
        corrected = np.zeros(NR)
        qrow = np.zeros(NR)
        prev = np.zeros(1 + 2 * M)
        coef = np.zeros(1 + 2 * M)
        for lane in range(L):
            for i in range(S):
                y[i] = y_guess[lane, i]
                ay1[0, i] = atol_y[lane, i]
            x1[0] = X_all[lane]
            af1[0] = atol_f[lane]
            h = h0[lane]
            cycles = 0
            delta = math.inf
            resid = math.inf
            steps = 0
            adapt = True
            have_grid = False
            for i in range(1 + 2 * M):
                prev[i] = math.nan
            base_r = math.inf
            lam = 1.0
            have_B = True
            for i in range(S):
                for j in range(S):
                    B[i, j] = B_in[lane, i, j]
                    if not math.isfinite(B[i, j]):
                        have_B = False
            fresh = False
            step_fresh = False
            want_jac = not have_B
            have_last = False
            have_G = False
            have_pred = False
            n_prev = math.nan
            by_newton = False
            ev0 = 0
            ev1 = 0
            fail_out[lane, 0] = 0.0
            while True:
                jac = want_jac and resid >= jac_residual
                replay = (not adapt) and have_grid
                for i in range(S):
                    y1[0, i] = y[i]
                h1[0] = h
                opts1[CYCLE_JAC] = 1 if jac else 0
                opts1[CYCLE_REPLAY] = 1 if replay else 0
                _steps(lanes1, ctrl1, opts1, grids1, c, ic, out1, work)
                cycles += 1
                n_ev = 6 * int(sto[0, 0] + sto[0, 1]) + 1  # FSAL: 6 per step, 1 more first
                if jac:
                    ev1 += n_ev
                else:
                    ev0 += n_ev
                code = int(so[0, 0])
                if not replay:
                    have_grid = True
                    h = ho[0]
                if code == STATUS_READAPT and replay:  # a replayed step left the domain
                    adapt = True
                    if cycles >= max_cycles:
                        break
                    continue
                if code != STATUS_OK:
                    for i in range(4):
                        fail_out[lane, i] = so[0, i]
                    fail_out[lane, 3] = cycles
                    break
                # the cycle-to-cycle change of F_T's series (relative to F̂_T1)
                coef[0] = qo[0, 0] / _TWO_PI
                for i in range(1, 1 + 2 * M):
                    coef[i] = qo[0, i] / math.pi
                # (|a + jb| as sqrt(a² + b²): correctly rounded on both backends, where
                # Python's math.hypot and the C library's differ in the last bit)
                f1 = math.sqrt(coef[1] * coef[1] + coef[1 + M] * coef[1 + M])
                if not f1 > 0.0:
                    f1 = 1.0
                change = abs(coef[0] - prev[0])
                for m in range(M):
                    da = coef[1 + m] - prev[1 + m]
                    db = coef[1 + M + m] - prev[1 + M + m]
                    change += math.sqrt(da * da + db * db)
                delta = change / f1 if math.isfinite(change) else math.inf
                for i in range(1 + 2 * M):
                    prev[i] = coef[i]
                resid = 0.0
                for i in range(S):
                    r[i] = (yo[0, i] - y[i]) / scale[lane, i]
                    resid = max(resid, abs(r[i]))
                    ys[i] = y[i] / scale[lane, i]
                steps = int(sto[0, 0])
                for k in range(NR):  # the quadratures whose sensitivities G holds
                    qrow[k] = qo[0, sens_rows[k]]
                for i in range(NQ):
                    quad_out[lane, i] = qo[0, i]
                for a in range(2):
                    for i in range(NE):
                        ext_out[lane, a, i] = eo[0, a, i]
                # Newton's matrix: the monodromy matrix where it was integrated, else Broyden
                if jac:
                    for i in range(S):
                        for j in range(S):
                            B[i, j] = jo[0, i, j] * scale[lane, j] / scale[lane, i]
                        B[i, i] -= 1.0
                        for k in range(NR):
                            G[k, i] = seo[0, k, i] * scale[lane, i]
                    have_B = True
                    fresh = True
                    have_G = True
                elif reuse and have_B and have_last:
                    ss = 0.0
                    for i in range(S):
                        ss += (ys[i] - last_y[i]) ** 2
                    if math.isfinite(ss) and ss > 0.0:
                        _broyden(B, r, last_r, ys, last_y, ss)
                        # the quadratures' sensitivities by the same rank-one update (from
                        # the change of the quadratures): the corrected cycle's G then
                        # holds along the steps Newton takes, not only at the first cycle
                        if have_G:
                            _broyden(G, qrow, last_q, ys, last_y, ss)
                        fresh = False
                for i in range(S):
                    last_y[i] = ys[i]
                    last_r[i] = r[i]
                for k in range(NR):
                    last_q[k] = qrow[k]
                have_last = True
                want_jac = not reuse
                if not jac and not reuse:  # without the matrix: the plain map (no Broyden)
                    have_B = False
                # Newton's step from here and, with reuse, the cycle corrected by it
                n_size = math.inf
                if have_B and _solve(B, r, newton, Aw):  # (B) n = −r; False: singular
                    n_size = 0.0
                    for i in range(S):
                        n_size = max(n_size, abs(newton[i]))
                    if not math.isfinite(n_size):
                        n_size = math.inf
                est = math.inf
                if reuse and have_G and math.isfinite(n_size):
                    for k in range(NR):
                        acc = qrow[k]
                        for i in range(S):
                            acc += G[k, i] * newton[i]
                        corrected[k] = acc
                    if have_pred and n_prev > 0.0:
                        d0 = (qrow[0] - pred[0]) / _TWO_PI
                        dch = abs(d0)
                        for m in range(M):
                            da = (qrow[1 + m] - pred[1 + m]) / math.pi
                            db = (qrow[1 + M + m] - pred[1 + M + m]) / math.pi
                            dch += math.sqrt(da * da + db * db)
                        est = dch / f1 * n_size / n_prev
                        if not math.isfinite(est):
                            est = math.inf
                if est < tol and n_size <= step_tol * tol:
                    # converged on the corrected cycle: report it and the corrected start
                    for k in range(NR):
                        quad_out[lane, sens_rows[k]] = corrected[k]
                    for i in range(S):
                        y[i] = y[i] + newton[i] * scale[lane, i]
                    delta = est
                    by_newton = True
                    break
                if (delta < tol and resid < tol) or cycles >= max_cycles:
                    break
                err_max = so[0, 3]
                # adapt the grid again while the orbit still moves, or when the replayed grid
                # no longer meets the tolerance on it; otherwise replay it
                adapt = resid > readapt_residual or (replay and err_max > replay_error)
                if adapt:
                    for i in range(1 + 2 * M):
                        prev[i] = math.nan
                # the step did not reduce the residual: with a kept or updated matrix, go back
                # and take the monodromy matrix there; with a fresh one, halve the step (a line
                # search); after a few halvings, fall back on the plain map y <- P(y)
                worse = resid > (1.0 - 0.1 * lam) * base_r
                redo = worse and not step_fresh and resid >= jac_residual
                if redo:
                    for i in range(S):
                        y[i] = base_y[i]
                    want_jac = True
                    have_B = False
                    base_r = math.inf
                    have_last = False
                worse = worse and not redo
                halve = worse and lam > 1.0 / 16.0
                if halve:
                    lam *= 0.5
                    for i in range(S):
                        y[i] = base_y[i] + lam * step[i] * scale[lane, i]
                usable = have_B and not redo
                ok = (not worse) and (not redo) and usable and n_size <= 10.0
                plain = (worse and not halve) or ((not worse) and (not redo) and (not ok))
                if plain:
                    for i in range(S):
                        y[i] = yo[0, i]
                    base_r = math.inf
                    lam = 1.0
                    # without a matrix after the plain map: integrate one on the next cycle
                    want_jac = (not have_B) or fresh
                have_pred = False
                n_prev = math.nan
                if ok:
                    for i in range(S):
                        base_y[i] = y[i]
                        step[i] = newton[i]
                        y[i] = y[i] + newton[i] * scale[lane, i]
                    base_r = resid
                    step_fresh = fresh
                    lam = 1.0
                    if reuse and have_G:
                        for k in range(NR):
                            pred[k] = corrected[k]
                        have_pred = True
                        n_prev = n_size
            for i in range(S):
                y_out[lane, i] = y[i]
                for j in range(S):
                    B_out[lane, i, j] = B[i, j] if have_B else math.nan
            cycles_out[lane] = cycles
            delta_out[lane] = delta
            resid_out[lane] = resid
            conv_out[lane] = (delta < tol and resid < tol) or (by_newton and delta < tol)
            steps_out[lane] = steps
            h_out[lane] = h
            evals_out[lane, 0] = ev0
            evals_out[lane, 1] = ev1

    return periodic
