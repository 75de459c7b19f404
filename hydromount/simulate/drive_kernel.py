"""The model driven by a sampled x(t): adaptive Dormand–Prince 5(4) on the time axis.

:func:`make_drive` makes, for one combination of components, the loop that
:func:`hydromount.simulate.drive.simulate_drive` hands a whole record to: from the state
``y0`` at the first sample over the whole record, with x and ẋ at every stage from the
record's cubic spline (coefficients per interval in the local time s = t − t_i, highest order
first, as :class:`scipy.interpolate.CubicSpline` holds them), the steps controlled on every
state to ``atol + rtol |y|`` (the periodic solver's kind of error control) and free of the
sample grid: a step spans as many samples as the physics allows, and each sample inside it is
read off the step's continuous extension (Dormand & Prince's 4th-order dense output, Hairer,
Nørsett & Wanner, *Solving ODEs I*, II.6), the right-hand side's signals evaluated there.  The
last step lands on the last sample.  The right-hand side ``_rhs`` is bound by
:func:`~.jit.build` (inlined by numba).  Plain Python that numba compiles (``cache=True``), or
runs interpreted with ``backend="python"``.

The arguments are grouped: the drive (``spline``, ``t``), the model (``c``, ``ic``), the
control (``y0``, ``atol``, ``ctrl`` = [rtol, first step [s], step budget]) and the outputs
(``y_out``, ``sig_out``, ``stats``).
"""

from __future__ import annotations

import math

import numpy as np

from ..components.spec import (
    IC_NL,
    IC_S,
    N_ROWS_EXTRA,
    SIG_F,
    SIG_HEAD,
    SIG_P1,
    SIG_P2,
    SIG_V1,
    SIG_V2,
)
from .kernel_dopri import _AS, _B1, _B3, _B4, _B5, _B6, _CS, _E1, _E3, _E4, _E5, _E6, _E7

__all__ = ["N_SIGNALS", "STATS", "make_drive"]

#: The signals recorded per sample: p1, p2, V1, V2, F_T.
N_SIGNALS = 5
_SIGS = (SIG_P1, SIG_P2, SIG_V1, SIG_V2, SIG_F)
#: The entries of ``stats``: status (0 ok, 1 outside the lower law's domain, 2 a value not
#: finite, 3 the step budget spent), the time it happened [s], V2 there [m^3], accepted steps,
#: rejected steps, the step the control proposes next [s].
STATS = ("status", "t_fail", "V2_fail", "accepted", "rejected", "h_next")

# Dormand–Prince 5(4): the cycle integrator's tableau (.kernel_dopri), as rows for a loop
_C = (*_CS, 1.0)
_A = (*((*row, 0.0) for row in _AS), (_B1, 0.0, _B3, _B4, _B5, _B6))
_E = (_E1, 0.0, _E3, _E4, _E5, _E6, _E7)
#: The continuous extension's coefficients (dopri5's d1..d7; d2 = 0).
_D = (-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
      -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
      -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)  # fmt: skip

_rhs = None  # bound by jit.build to the combination's right-hand side (no Jacobian)


def make_drive(key: tuple):
    """The drive loop for a layout key (see the module's docstring)."""
    KEY = key

    def drive(spline, t, c, ic, y0, atol, ctrl, y_out, sig_out, stats):
        """Integrate over the record; returns the samples done (all of them unless a step
        failed: ``stats`` says why and where)."""
        _ = KEY  # part of the compiled function's cache key
        S = ic[IC_S]
        n = t.shape[0]
        rtol = ctrl[0]
        h_free = ctrl[1]
        budget = ctrl[2]
        z = np.empty(S)
        zt = np.empty(S)
        zn = np.empty(S)
        zd = np.empty(S)
        k = np.empty((7, S))
        f = np.empty(S)
        fd = np.empty(S)
        J = np.zeros((S + N_ROWS_EXTRA, S + 2))
        sig = np.empty(SIG_HEAD + ic[IC_NL] + 1)
        sigd = np.empty(SIG_HEAD + ic[IC_NL] + 1)
        for i in range(6):
            stats[i] = 0.0
        for i in range(S):
            z[i] = y0[i]
        bad = _rhs(spline[0, 3], spline[0, 2], z, c, ic, f, J, False, sig)
        if bad != 0 or n < 1:
            stats[0] = 1.0
            stats[1] = t[0]
            stats[2] = sig[SIG_V2]
            return 0
        for i in range(S):
            k[0, i] = f[i]
            y_out[0, i] = z[i]
        for m in range(N_SIGNALS):
            sig_out[0, m] = sig[_SIGS[m]]
        t_end = t[n - 1]
        tol_t = 1e-12 * (t_end - t[0])
        tt = t[0]  # the time the state z is at
        seg0 = 0  # the spline's interval holding tt
        done = 1  # samples written
        accepted = 0
        rejected = 0
        last_rejected = False
        while done < n:
            h = min(h_free, t_end - tt)
            landed = h >= (t_end - tt) - tol_t
            if landed:
                h = t_end - tt
            # ---- stages 1..6 (stage 0 is the last stage of the previous step)
            failed_v2 = 1.0
            for st in range(1, 7):
                for i in range(S):
                    acc = 0.0
                    for j in range(st):
                        acc += _A[st][j] * k[j, i]
                    zt[i] = z[i] + h * acc
                if st == 6:
                    for i in range(S):
                        zn[i] = zt[i]
                u_abs = tt + _C[st] * h
                seg = seg0
                while seg < n - 2 and t[seg + 1] <= u_abs:
                    seg += 1
                u = u_abs - t[seg]
                x = ((spline[seg, 0] * u + spline[seg, 1]) * u + spline[seg, 2]) * u + spline[
                    seg, 3
                ]
                xd = (3.0 * spline[seg, 0] * u + 2.0 * spline[seg, 1]) * u + spline[seg, 2]
                bad = _rhs(x, xd, zt, c, ic, f, J, False, sig)
                if bad != 0:
                    failed_v2 = sig[SIG_V2]
                    break
                for i in range(S):
                    k[st, i] = f[i]
            if failed_v2 <= 0.0 or not failed_v2 == failed_v2:
                rejected += 1
                last_rejected = True
                h_free = 0.25 * h
                if h_free < 1e-12 * (t[min(done, n - 1)] - t[done - 1]):
                    stats[0] = 1.0
                    stats[1] = tt
                    stats[2] = failed_v2
                    stats[3] = accepted
                    stats[4] = rejected
                    return done
                continue
            err = 0.0
            for i in range(S):
                e = 0.0
                for j in range(7):
                    e += _E[j] * k[j, i]
                e *= h
                r = abs(e) / (atol[i] + rtol * max(abs(z[i]), abs(zn[i])))
                if r > err:
                    err = r
            if not math.isfinite(err):
                err = 1e10
            if err <= 1.0:
                accepted += 1
                t_new = t_end if landed else tt + h
                # ---- the samples inside the step, from its continuous extension
                while done < n - 1 and t[done] < t_new - tol_t:
                    th = (t[done] - tt) / h
                    th1 = 1.0 - th
                    for i in range(S):
                        r2 = zn[i] - z[i]
                        r3 = h * k[0, i] - r2
                        r4 = r2 - h * k[6, i] - r3
                        r5 = 0.0
                        for j in range(7):
                            r5 += _D[j] * k[j, i]
                        r5 *= h
                        zd[i] = z[i] + th * (r2 + th1 * (r3 + th * (r4 + th1 * r5)))
                    bad = _rhs(spline[done, 3], spline[done, 2], zd, c, ic, fd, J, False, sigd)
                    if bad != 0:
                        stats[0] = 1.0
                        stats[1] = t[done]
                        stats[2] = sigd[SIG_V2]
                        stats[3] = accepted
                        stats[4] = rejected
                        return done
                    for i in range(S):
                        y_out[done, i] = zd[i]
                    for m in range(N_SIGNALS):
                        sig_out[done, m] = sigd[_SIGS[m]]
                    done += 1
                tt = t_new
                for i in range(S):
                    z[i] = zn[i]
                    k[0, i] = k[6, i]
                    if not math.isfinite(z[i]):
                        stats[0] = 2.0
                        stats[1] = tt
                        stats[3] = accepted
                        stats[4] = rejected
                        return done
                if done < n and t[done] <= tt + tol_t:  # a sample at the step's end
                    for i in range(S):
                        y_out[done, i] = z[i]
                    for m in range(N_SIGNALS):  # the last stage's signals, at zn
                        sig_out[done, m] = sig[_SIGS[m]]
                    done += 1
                while seg0 < n - 2 and t[seg0 + 1] <= tt:
                    seg0 += 1
                fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2))
                if last_rejected and fac > 1.0:  # no growth right after a rejection
                    fac = 1.0
                last_rejected = False
                if not landed or h * fac > h_free:  # a step cut to land keeps its size
                    h_free = h * fac
            else:
                rejected += 1
                last_rejected = True
                h_free = h * max(0.2, 0.9 * err**-0.2)
            if accepted + rejected > budget:
                stats[0] = 3.0
                stats[1] = tt
                stats[3] = accepted
                stats[4] = rejected
                return done
        stats[3] = accepted
        stats[4] = rejected
        stats[5] = h_free
        return n

    return drive
