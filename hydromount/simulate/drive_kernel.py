"""The model driven by a sampled x(t): adaptive Dormand–Prince 5(4) on the time axis.

:func:`make_drive` makes, for one combination of components, the loop that
:func:`hydromount.simulate.drive.simulate_drive` hands a whole record to: from the state
``y0`` at the first sample, interval by interval of the samples, with x and ẋ over each
interval the cubic of the record's spline (coefficients in the local time s = t − t_i, highest
order first, as :class:`scipy.interpolate.CubicSpline` holds them), the steps controlled on
every state to ``atol + rtol |y|`` (the periodic solver's kind of error control), landing on
each sample, where the state and the right-hand side's signals are recorded.  The right-hand
side ``_rhs`` is bound by :func:`~.jit.build` (inlined by numba).  Plain Python that numba
compiles (``cache=True``), or runs interpreted with ``backend="python"``.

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
#: The entries of ``stats``: status (0 ok, 1 outside the lower law's domain, 2 a value not
#: finite, 3 the step budget spent), the time it happened [s], V2 there [m^3], accepted steps,
#: rejected steps, the step the control proposes next [s].
STATS = ("status", "t_fail", "V2_fail", "accepted", "rejected", "h_next")

# Dormand–Prince 5(4): the cycle integrator's tableau (.kernel_dopri), as rows for a loop
_C = (*_CS, 1.0)
_A = (*((*row, 0.0) for row in _AS), (_B1, 0.0, _B3, _B4, _B5, _B6))
_E = (_E1, 0.0, _E3, _E4, _E5, _E6, _E7)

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
        k = np.empty((7, S))
        f = np.empty(S)
        J = np.zeros((S + N_ROWS_EXTRA, S + 2))
        sig = np.empty(SIG_HEAD + ic[IC_NL] + 1)
        for i in range(6):
            stats[i] = 0.0
        for i in range(S):
            z[i] = y0[i]
        d0 = spline[0, 3]
        v0 = spline[0, 2]
        bad = _rhs(d0, v0, z, c, ic, f, J, False, sig)
        if bad != 0 or n < 1:
            stats[0] = 1.0
            stats[1] = t[0]
            stats[2] = sig[SIG_V2]
            return 0
        for i in range(S):
            k[0, i] = f[i]
            y_out[0, i] = z[i]
        sig_out[0, 0] = sig[SIG_P1]
        sig_out[0, 1] = sig[SIG_P2]
        sig_out[0, 2] = sig[SIG_V1]
        sig_out[0, 3] = sig[SIG_V2]
        sig_out[0, 4] = sig[SIG_F]
        accepted = 0
        rejected = 0
        last_rejected = False
        for seg in range(n - 1):
            a3 = spline[seg, 0]
            a2 = spline[seg, 1]
            a1 = spline[seg, 2]
            a0 = spline[seg, 3]
            length = t[seg + 1] - t[seg]
            s = 0.0
            while True:
                h = min(h_free, length - s)
                landed = h >= (length - s) * (1.0 - 1e-12)
                if landed:
                    h = length - s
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
                    u = s + _C[st] * h
                    x = ((a3 * u + a2) * u + a1) * u + a0
                    xd = (3.0 * a3 * u + 2.0 * a2) * u + a1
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
                    if h_free < 1e-12 * length:
                        stats[0] = 1.0
                        stats[1] = t[seg] + s
                        stats[2] = failed_v2
                        stats[3] = accepted
                        stats[4] = rejected
                        return seg + 1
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
                    s = length if landed else s + h
                    for i in range(S):
                        z[i] = zn[i]
                        k[0, i] = k[6, i]
                    fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2))
                    if last_rejected and fac > 1.0:  # no growth right after a rejection
                        fac = 1.0
                    last_rejected = False
                    if not landed or h * fac > h_free:  # a step cut to land keeps its size
                        h_free = h * fac
                    if landed:
                        break
                else:
                    rejected += 1
                    last_rejected = True
                    h_free = h * max(0.2, 0.9 * err**-0.2)
                if accepted + rejected > budget:
                    stats[0] = 3.0
                    stats[1] = t[seg] + s
                    stats[3] = accepted
                    stats[4] = rejected
                    return seg + 1
            # ---- a sample: the state and the last stage's signals (at t[seg + 1], zn)
            for i in range(S):
                y_out[seg + 1, i] = z[i]
                if not math.isfinite(z[i]):
                    stats[0] = 2.0
                    stats[1] = t[seg + 1]
                    stats[3] = accepted
                    stats[4] = rejected
                    return seg + 1
            sig_out[seg + 1, 0] = sig[SIG_P1]
            sig_out[seg + 1, 1] = sig[SIG_P2]
            sig_out[seg + 1, 2] = sig[SIG_V1]
            sig_out[seg + 1, 3] = sig[SIG_V2]
            sig_out[seg + 1, 4] = sig[SIG_F]
        stats[3] = accepted
        stats[4] = rejected
        stats[5] = h_free
        return n

    return drive
