"""The cycle integrator: adaptive Dormand–Prince 5(4) in phase, one source for two paths.

The function made by :func:`make_cycle` integrates θ = ωt from 0 to 2π for each lane (an
amplitude) of one system, with the state augmented by quadratures and, on request, the
variational equations dΦ/dθ = J Φ / ω (J from the model's right-hand side, :mod:`.rhs`; see
:mod:`.kernel` for the layouts).  The step size is controlled on the states and on the F_T
quadratures, so the Fourier filter is exact to the integrator's tolerance even across the
sharp features of the trapped-air branch; the kink of p1(V1) at V1 = 0 is handled by the error
control (steps shrink where it is crossed).

The cycle is one function calling the right-hand side ``_rhs`` (a global name that
:func:`~.jit.build` binds per combination of components), so that numba compiles it as one
unit (``cache=True``).  When numba is absent, or ``backend="python"`` is asked for, the very
same function runs interpreted (same formulas, same step sequence; ~100× slower).
"""

from __future__ import annotations

import math

import numpy as np

from ..components.kernelfn import kernel_function
from ..components.spec import (
    IC_HTAB,
    IC_NH,
    IC_NL,
    IC_S,
    N_ROWS_EXTRA,
    R_F,
    SIG_F,
    SIG_HEAD,
    SIG_P1,
    SIG_P2,
    SIG_V1,
    SIG_V2,
)

__all__ = [
    "CYCLE_JAC", "CYCLE_M", "CYCLE_MAX_STEPS", "CYCLE_OMEGA", "CYCLE_REPLAY", "CYCLE_RTOL",
    "CYCLE_SAMPLES", "N_CYCLE_CTRL", "N_CYCLE_OPTS", "N_RECORD", "cycle_settings", "cycle_sizes",
    "cycle_work", "make_cycle",
]  # fmt: skip

#: The entries of the cycle's float settings ``ctrl``: the step control's relative tolerance
#: [-], the angular frequency ω [rad/s].
CYCLE_RTOL, CYCLE_OMEGA = 0, 1
N_CYCLE_CTRL = 2
#: The entries of the cycle's integer settings ``opts``: the harmonics M of F_T integrated, the
#: variational equations on (1) or off (0), the sample points per cycle (0: none), the most
#: steps (accepted + rejected) per lane, a replay of the given grid (1) or adaptive steps (0).
CYCLE_M, CYCLE_JAC, CYCLE_SAMPLES, CYCLE_MAX_STEPS, CYCLE_REPLAY = 0, 1, 2, 3, 4
N_CYCLE_OPTS = 5

# Dormand–Prince 5(4) tableau
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = (
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
)
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4, _E5, _E6, _E7 = (
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
)
_TWO_PI = 2.0 * math.pi
#: The nodes and rows of the tableau for stages 0-5 (one loop for the combinations of stages
#: 2-5: ~1 s less to compile than four unrolled ones, the same time per stage and bits)
_CS = (0.0, _C2, _C3, _C4, _C5, 1.0)
_AS = (
    (0.0, 0.0, 0.0, 0.0, 0.0),
    (_A21, 0.0, 0.0, 0.0, 0.0),
    (_A31, _A32, 0.0, 0.0, 0.0),
    (_A41, _A42, _A43, 0.0, 0.0),
    (_A51, _A52, _A53, _A54, 0.0),
    (_A61, _A62, _A63, _A64, _A65),
)
#: Steps up to this [rad] take sin, cos at their inner stages by rotation: the Taylor series
#: below (to a^11, a^12) are then exact to ~1e-18 (a ≤ 8/9 of it)
_ROTATE_MAX = 0.25
_S3, _S5, _S7, _S9, _S11 = -1 / 6, 1 / 120, -1 / 5040, 1 / 362880, -1 / 39916800
_K4, _K6, _K8, _K10, _K12 = 1 / 24, -1 / 720, 1 / 40320, -1 / 3628800, 1 / 479001600
_N_INFO_FIXED = 5  # p1, V1, V2, F, bad; then |h_i| of the harmonic signals
#: Signals recorded with the states at each sample: p1, p2, V1, V2, F_T.
N_RECORD = 5

_steps = None  # bound by jit.build to the compiled (or interpreted) steps of make_cycle
_rhs = _rhs_jac = None  # bound by jit.build to the combination's right-hand side (without,
# and with the Jacobian)


@kernel_function
def cycle_sizes(ic, M, want_jac):
    """The cycle's sizes: states S, harmonic signals NH, loss rates NL, quadratures NQ, the
    components the right-hand side depends on ND (the state, and Φ with the variational
    equations), the quadratures' sensitivity rows NSENS, and the integrated vector's NZ."""
    S = ic[IC_S]
    NH = ic[IC_NH]
    NL = ic[IC_NL]
    NQ = 2 + 2 * M + 2 * NH + NL
    ND = S + (S * S if want_jac else 0)
    # with the variational equations, also the quadratures' sensitivities to the start
    # state: d/dy0 of ∫F_T, ∫F_T sin mθ, ∫F_T cos mθ, ∫s sin θ, ∫s cos θ (NSENS rows of S)
    NSENS = 1 + 2 * M + 2 * NH
    NZ = ND + NQ + (NSENS * S if want_jac else 0)
    return S, NH, NL, NQ, ND, NSENS, NZ


@kernel_function
def cycle_work(ic, M):
    """The step loop's work arrays (see ``steps`` in :func:`make_cycle`), sized for the
    variational equations (so that one set serves cycles with and without them): the stages
    ``k``, their signals ``info``, the integrated vector ``z``, a stage's state ``zt``, the
    step's end ``zn``, the right-hand side ``f``, dF_T/dy0 ``gF``, the Jacobian ``Jm`` (its
    entries no component writes stay 0) and the signals ``sig``."""
    S, NH, NL, _NQ, ND, _NSENS, NZ = cycle_sizes(ic, M, True)
    return (
        np.zeros((7, NZ)), np.zeros((7, _N_INFO_FIXED + NH + N_RECORD)), np.zeros(NZ),
        np.zeros(ND), np.zeros(NZ), np.zeros(S), np.zeros(S),
        np.zeros((S + N_ROWS_EXTRA, S + 2)), np.zeros(SIG_HEAD + NL),
    )  # fmt: skip


def cycle_settings(rtol, omega, harmonics, jacobian, n_samples, max_steps, replay) -> tuple:
    """The cycle's settings as its kernels take them: ``ctrl`` (float64, indexed by
    ``CYCLE_RTOL``, ``CYCLE_OMEGA``) and ``opts`` (int64, indexed by ``CYCLE_M``, ``CYCLE_JAC``,
    ``CYCLE_SAMPLES``, ``CYCLE_MAX_STEPS``, ``CYCLE_REPLAY``)."""
    ctrl = np.empty(N_CYCLE_CTRL)
    ctrl[CYCLE_RTOL], ctrl[CYCLE_OMEGA] = rtol, omega
    opts = np.empty(N_CYCLE_OPTS, np.int64)
    opts[CYCLE_M], opts[CYCLE_JAC], opts[CYCLE_SAMPLES] = harmonics, jacobian, n_samples
    opts[CYCLE_MAX_STEPS], opts[CYCLE_REPLAY] = max_steps, replay
    return ctrl, opts


def make_cycle(key: tuple, ic_const: tuple | None = None, harmonics: int | None = None):
    """The cycle integrator for a layout key (see :func:`~.jit.build`); ``ic_const`` fixes the
    integer table (see :func:`~.rhs.make_rhs`), ``harmonics`` the number of harmonics M (the
    ``M`` setting is then ignored: the loops' lengths are constants for the compiler).

    Returns ``cycle`` and ``steps``, which take the lanes' cycles in a few grouped arguments:

    Parameters
    ----------
    lanes : tuple of numpy.ndarray
        Per lane (L of them): ``y0`` (L, S) the start states [their units], ``X`` (L,) the
        stroke amplitudes [m], ``h0`` (L,) the first steps [rad], ``atol_y`` (L, S) the states'
        absolute tolerances [their units], ``atol_f`` (L,) the F_T quadratures' [N rad].
    ctrl : numpy.ndarray, float64, shape (N_CYCLE_CTRL,)
        The float settings, by ``CYCLE_RTOL`` [-] and ``CYCLE_OMEGA`` ω [rad/s].
    opts : numpy.ndarray, int64, shape (N_CYCLE_OPTS,)
        The integer settings, by ``CYCLE_M`` (harmonics), ``CYCLE_JAC`` (variational equations
        0/1), ``CYCLE_SAMPLES`` (sample points, 0: none), ``CYCLE_MAX_STEPS`` (accepted +
        rejected per lane) and ``CYCLE_REPLAY`` (replay ``grids``: 1, adapt the steps: 0).
    grids : tuple of numpy.ndarray
        ``grid`` (L, G) the step grid [rad] and ``grid_n`` (L,) int64 its steps per lane: read
        when replaying, written otherwise.
    c, ic : numpy.ndarray
        The model's float and integer tables (:func:`~.model.system`).
    out : tuple of numpy.ndarray
        Filled per lane: ``y_end`` (L, S), ``quad`` (L, NQ), ``extremes`` (L, 2, NE),
        ``status`` (L, 4), ``jac`` (L, S, S), ``record`` (L, n_samples + 1, S + N_RECORD),
        ``steps`` (L, 2) accepted and rejected, ``h_next`` (L,) [rad], ``sens`` (L, NSENS, S)
        (see :class:`~.kernel.CycleOut`; ``jac``, ``sens``, ``record`` of shape (L, 1, 1) when
        not asked for).
    work : tuple of numpy.ndarray
        ``steps`` only: the work arrays of :func:`cycle_work` (``cycle`` allocates them).
    """
    KEY = (key, ic_const, harmonics)
    CONST = ic_const is not None
    ICT = tuple(int(i) for i in ic_const) if CONST else (0,)
    M_FIXED = harmonics is not None
    MC = int(harmonics) if M_FIXED else 0

    def cycle(lanes, ctrl, opts, grids, c, ic, out):
        """The lanes' cycles (see :func:`make_cycle`)."""
        _ = KEY  # part of the compiled function's cache key
        M = opts[CYCLE_M]
        if M_FIXED:
            M = MC
        # This wrapper runs interpreted on both backends (compiled, it cost ~1 s of the first
        # sweep's compile): it allocates the work arrays, and the loops run in _steps, compiled
        # without numba's reference counting (its atomic increments on every array handed to an
        # inlined kernel function were half of a stage's time).  ``ic`` goes on as it came, an
        # array, as from the compiled Newton iteration, so that _steps is compiled once (with a
        # fixed table it uses its constants).
        _steps(lanes, ctrl, opts, grids, c, ic, out, cycle_work(ic, M))

    def steps(lanes, ctrl, opts, grids, c, ic, out, work):
        """The lanes' cycles (see :func:`make_cycle`), in the work arrays ``cycle`` made."""
        _ = KEY
        y0, X_all, h0, atol_y, atol_f = lanes
        grid, grid_n = grids
        y_out, quad_out, ext_out, status_out, jac_out, rec_out, steps_out, h_out, sens_out = out
        k, info, z, zt, zn, f, gF, Jm, sig = work
        rtol = ctrl[CYCLE_RTOL]
        w = ctrl[CYCLE_OMEGA]
        want_jac = opts[CYCLE_JAC] != 0
        n_samples = opts[CYCLE_SAMPLES]
        max_steps = opts[CYCLE_MAX_STEPS]
        replay = opts[CYCLE_REPLAY] != 0
        if CONST:
            ic = ICT
        M = opts[CYCLE_M]
        if M_FIXED:
            M = MC
        L = y0.shape[0]
        S, NH, NL, NQ, ND, NSENS, NZ = cycle_sizes(ic, M, want_jac)
        HT = ic[IC_HTAB]  # where the harmonic signals' slots start in ic
        BS = ND + NQ  # where the sensitivities start
        n_ctrl = 1 + 2 * M
        G = grid.shape[1]
        i_rec = _N_INFO_FIXED + NH  # where the recorded signals sit in info
        inv_w = 1.0 / w  # (products by 1/ω in the stages: a division costs ~4× a product)
        for lane in range(L):
            X = X_all[lane]
            for i in range(NZ):
                z[i] = 0.0
            for i in range(S):
                z[i] = y0[lane, i]
            if want_jac:
                for r in range(S):
                    z[S + r * S + r] = 1.0
            for i in range(ext_out.shape[2]):
                ext_out[lane, 0, i] = np.nan
                ext_out[lane, 1, i] = 0.0
            for i in range(4):
                status_out[lane, i] = 0.0
            theta = 0.0
            h_free = h0[lane]
            accepted = 0
            rejected = 0
            err_max = 0.0
            sample = 0
            next_sample = _TWO_PI
            if n_samples > 0:
                next_sample = _TWO_PI / n_samples
                for i in range(S):
                    rec_out[lane, 0, i] = z[i]
            n_grid = grid_n[lane] if replay else 0
            h = grid[lane, 0] if replay else min(h_free, next_sample)
            first = True
            failed = False
            sn0 = cs0 = sn_end = cs_end = 0.0
            last_rejected = False
            while True:
                # ---- stages: st = 0 only for the first step (FSAL after), then 1..6
                for st in range(7):
                    if st == 0 and not first:
                        continue
                    if st == 0:
                        th = theta
                        for i in range(ND):
                            zt[i] = z[i]
                    elif st == 1:  # (h a21 k0, as in the other stages' rounding before)
                        th = theta + _C2 * h
                        for i in range(ND):
                            zt[i] = z[i] + h * _A21 * k[0, i]
                    elif st < 6:
                        th = theta + _CS[st] * h
                        r0, r1, r2, r3, r4 = _AS[st]
                        for i in range(ND):  # Σ_{j<st} a_st,j k_j (the stages after: not read)
                            acc = r0 * k[0, i]
                            if st > 1:
                                acc += r1 * k[1, i]
                            if st > 2:
                                acc += r2 * k[2, i]
                            if st > 3:
                                acc += r3 * k[3, i]
                            if st > 4:
                                acc += r4 * k[4, i]
                            zt[i] = z[i] + h * acc
                    else:
                        th = theta + h
                        for i in range(NZ):
                            zn[i] = z[i] + h * (
                                _B1 * k[0, i]
                                + _B3 * k[2, i]
                                + _B4 * k[3, i]
                                + _B5 * k[4, i]
                                + _B6 * k[5, i]
                            )
                        for i in range(ND):
                            zt[i] = zn[i]
                    # ---- the right-hand side at (th, zt); sin and cos of th: from the
                    # library at θ (first step) and θ + h (stage 5, kept for 6 and the next
                    # step), by rotation of those at θ in between (Taylor series of c h)
                    if st == 6:
                        sn = sn_end
                        cs = cs_end
                    elif st == 0 or st == 5 or not h <= _ROTATE_MAX:
                        sn = math.sin(th)
                        cs = math.cos(th)
                        if st == 0:
                            sn0 = sn
                            cs0 = cs
                        elif st == 5:
                            sn_end = sn
                            cs_end = cs
                    else:
                        a = th - theta
                        a2 = a * a
                        sa = a * (
                            1.0 + a2 * (_S3 + a2 * (_S5 + a2 * (_S7 + a2 * (_S9 + a2 * _S11))))
                        )
                        ca = 1.0 + a2 * (
                            -0.5 + a2 * (_K4 + a2 * (_K6 + a2 * (_K8 + a2 * (_K10 + a2 * _K12))))
                        )
                        sn = sn0 * ca + cs0 * sa
                        cs = cs0 * ca - sn0 * sa
                    x = X * sn
                    xd = X * w * cs
                    if want_jac:
                        bad = _rhs_jac(x, xd, zt, c, ic, f, Jm, True, sig)
                    else:
                        bad = _rhs(x, xd, zt, c, ic, f, Jm, False, sig)
                    info[st, 1] = sig[SIG_V1]
                    info[st, 2] = sig[SIG_V2]
                    if bad != 0:
                        info[st, 4] = 1.0
                        break
                    info[st, 4] = 0.0
                    for i in range(S):
                        k[st, i] = f[i] * inv_w
                    if want_jac:  # dΦ/dθ = J Φ / ω, Φ row-major after the state
                        for r in range(S):
                            for col in range(S):
                                acc = 0.0
                                for m_ in range(S):
                                    acc += Jm[r, m_] * zt[S + m_ * S + col]
                                k[st, S + r * S + col] = acc * inv_w
                        for col in range(S):  # dF_T/dy0 = ∂F_T/∂y · Φ
                            acc = 0.0
                            for m_ in range(S):
                                acc += Jm[S + R_F, m_] * zt[S + m_ * S + col]
                            gF[col] = acc
                            k[st, BS + col] = acc
                    F = sig[SIG_F]
                    info[st, 0] = sig[SIG_P1]
                    info[st, 3] = F
                    if n_samples > 0:
                        info[st, i_rec] = sig[SIG_P1]
                        info[st, i_rec + 1] = sig[SIG_P2]
                        info[st, i_rec + 2] = sig[SIG_V1]
                        info[st, i_rec + 3] = sig[SIG_V2]
                        info[st, i_rec + 4] = F
                    k[st, ND] = F
                    s_m = sn
                    c_m = cs
                    for m in range(M):
                        k[st, ND + 1 + m] = F * s_m
                        k[st, ND + 1 + M + m] = F * c_m
                        if want_jac:
                            for col in range(S):
                                k[st, BS + (1 + m) * S + col] = gF[col] * s_m
                                k[st, BS + (1 + M + m) * S + col] = gF[col] * c_m
                        s_next = s_m * cs + c_m * sn
                        c_m = c_m * cs - s_m * sn
                        s_m = s_next
                    base = ND + 1 + 2 * M
                    for i in range(NH):
                        h_i = zt[ic[HT + i]]
                        k[st, base + 2 * i] = h_i * sn
                        k[st, base + 2 * i + 1] = h_i * cs
                        info[st, _N_INFO_FIXED + i] = abs(h_i)
                        if want_jac:
                            slot = ic[HT + i]
                            for col in range(S):
                                phi_ = zt[S + slot * S + col]
                                k[st, BS + (1 + 2 * M + 2 * i) * S + col] = phi_ * sn
                                k[st, BS + (2 + 2 * M + 2 * i) * S + col] = phi_ * cs
                    base += 2 * NH
                    k[st, base] = F * xd * inv_w
                    for i in range(NL):
                        k[st, base + 1 + i] = sig[SIG_HEAD + i] * inv_w
                # ---- a stage outside the lower law's domain: shrink the step, or fail
                bad_v2 = 1.0
                for st in range(7):
                    if (st > 0 or first) and info[st, 4] != 0.0 and bad_v2 > 0.0:
                        bad_v2 = info[st, 2]
                if bad_v2 <= 0.0 or not bad_v2 == bad_v2:
                    rejected += 1
                    h *= 0.25
                    if (first and info[0, 4] != 0.0) or h < 1e-9 or replay:
                        status_out[lane, 0] = 1.0 if not replay else 4.0
                        status_out[lane, 1] = theta
                        status_out[lane, 2] = bad_v2
                        failed = True
                        break
                    continue
                track_start = first
                first = False
                if track_start and n_samples > 0:
                    for i in range(N_RECORD):
                        rec_out[lane, 0, S + i] = info[0, i_rec + i]
                # ---- error estimate on the states and the F_T quadratures
                err = 0.0
                for ii in range(S + n_ctrl):
                    i = ii if ii < S else ND + ii - S
                    e = h * (
                        _E1 * k[0, i]
                        + _E3 * k[2, i]
                        + _E4 * k[3, i]
                        + _E5 * k[4, i]
                        + _E6 * k[5, i]
                        + _E7 * k[6, i]
                    )
                    a = atol_y[lane, ii] if ii < S else atol_f[lane]
                    r = abs(e) / (a + rtol * max(abs(z[i]), abs(zn[i])))
                    if r > err:
                        err = r
                if not math.isfinite(err):
                    err = 1e10
                accept = err <= 1.0 or replay
                for row in range(2):  # extremes: at the start point, then at each new point
                    if (row == 0 and not track_start) or (row == 1 and not accept):
                        continue
                    r_ = 0 if row == 0 else 6
                    th_ = theta if row == 0 else theta + h
                    for col in range(6):
                        v = info[r_, col // 2]
                        cur = ext_out[lane, 0, col]
                        if math.isnan(cur) or (v < cur if col % 2 == 0 else v > cur):
                            ext_out[lane, 0, col] = v
                            ext_out[lane, 1, col] = th_
                    for j in range(NH):
                        v = info[r_, _N_INFO_FIXED + j]
                        if math.isnan(ext_out[lane, 0, 6 + j]) or v > ext_out[lane, 0, 6 + j]:
                            ext_out[lane, 0, 6 + j] = v
                            ext_out[lane, 1, 6 + j] = th_
                clipped = h < h_free
                if accept:
                    if err > err_max:
                        err_max = err
                    if not replay:
                        if accepted >= G:
                            status_out[lane, 0] = 3.0
                            status_out[lane, 1] = theta
                            failed = True
                            break
                        grid[lane, accepted] = h
                    accepted += 1
                    if replay:
                        landed = accepted == n_grid
                        theta = _TWO_PI if landed else theta + h
                    elif theta + h >= next_sample * (1.0 - 1e-14):
                        theta = next_sample
                        landed = True
                    else:
                        theta += h
                        landed = False
                    for i in range(NZ):
                        z[i] = zn[i]
                        k[0, i] = k[6, i]
                    sn0 = sn_end
                    cs0 = cs_end
                    for i in range(info.shape[1]):
                        info[0, i] = info[6, i]
                    if landed and n_samples > 0:
                        sample += 1
                        for i in range(S):
                            rec_out[lane, sample, i] = z[i]
                        for i in range(N_RECORD):
                            rec_out[lane, sample, S + i] = info[0, i_rec + i]
                    if theta >= _TWO_PI * (1.0 - 1e-15):
                        break
                    if replay:
                        h = grid[lane, accepted]
                        continue
                    if landed:
                        next_sample = (
                            _TWO_PI * (sample + 1) / n_samples if n_samples > 0 else _TWO_PI
                        )
                    fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2))
                    if last_rejected and fac > 1.0:  # no growth right after a rejection (as
                        fac = 1.0  # Hairer's DOPRI5): 10 % of the steps were rejected, 14 % before
                    last_rejected = False
                    if not clipped or h * fac > h_free:
                        h_free = h * fac
                else:
                    rejected += 1
                    last_rejected = True
                    h_free = h * max(0.2, 0.9 * err**-0.2)
                h = min(h_free, next_sample - theta)
                if accepted + rejected > max_steps:
                    status_out[lane, 0] = 3.0
                    status_out[lane, 1] = theta
                    failed = True
                    break
            h_out[lane] = h_free
            if not replay:
                grid_n[lane] = accepted
            for i in range(S):
                y_out[lane, i] = z[i]
            for i in range(NQ):
                quad_out[lane, i] = z[ND + i]
            if want_jac:
                for r in range(S):
                    for col in range(S):
                        jac_out[lane, r, col] = z[S + r * S + col]
                for r in range(NSENS):
                    for col in range(S):
                        sens_out[lane, r, col] = z[BS + r * S + col]
            steps_out[lane, 0] = accepted
            steps_out[lane, 1] = rejected
            status_out[lane, 3] = err_max
            if not failed:
                for i in range(NZ):
                    if not math.isfinite(z[i]):
                        status_out[lane, 0] = 2.0
                        status_out[lane, 1] = theta

    return cycle, steps
