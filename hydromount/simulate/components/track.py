"""The inertia track: the transferred volume V and one flow q_j per path (Eqs. 19–22).

    dV/dt = Σ_j q_j                                   (Eq. 22)
    I_j dq_j/dt = p2 − p1 − Δp_j(q_j)                 (Eqs. 19–20), I_j = ρ l_j / A_j (Eq. 21)
    Δp_j(q) = a_j q + k_j sign(q) |q|^n_j             (Table 1 for a = 0, n = 2)

Loss rate Σ_j q_j Δp_j(q_j).  Section of ``c``: ``[I_j, a_j, k_j, n_j, 1 / I_j]`` per path.
"""

from __future__ import annotations

import numpy as np

from ..jit import kernel_function
from ..spec import IC_IQ, IC_IV, IC_J, IC_L_TRACK, IC_TRACK, SIG_HEAD, Component, State

__all__ = ["COMPONENT", "path_drop", "track_terms"]


@kernel_function
def path_drop(q, a, k, n):
    """Δp = a q + k sign(q)|q|^n [Pa] and its slope dΔp/dq [Pa s/m^3] (the slope at q = 0
    is a, plus k for n = 1)."""
    aq = abs(q)
    if n == 2.0:
        return a * q + k * q * aq, a + 2.0 * k * aq
    pw = aq**n
    drop = a * q + (k * pw if q >= 0.0 else -k * pw)
    return drop, a + k * n * aq ** (n - 1.0)


@kernel_function
def track_terms(dp, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """f_V = Σ q_j and f_qj = (p2 − p1 − Δp_j)/I_j; their rows of J from the pressures'
    gradients (rows ``r_p1``, ``r_p2``); the loss rate Σ q_j Δp_j into ``sig``."""
    iv = ic[IC_IV]
    iq = ic[IC_IQ]
    o = ic[IC_TRACK]
    qsum = 0.0
    loss = 0.0
    for j in range(ic[IC_J]):
        q = y[iq + j]
        per_inert = c[o + 5 * j + 4]  # 1 / I_j (a product costs ~1/4 of a division)
        drop, slope = path_drop(q, c[o + 5 * j + 1], c[o + 5 * j + 2], c[o + 5 * j + 3])
        qsum += q
        loss += q * drop
        f[iq + j] = (dp - drop) * per_inert
        if jac:
            for col in range(ncol):
                J[iq + j, col] = (J[r_p2, col] - J[r_p1, col]) * per_inert
            J[iq + j, iq + j] -= slope * per_inert
            J[iv, iq + j] = 1.0
    f[iv] = qsum
    sig[SIG_HEAD + ic[IC_L_TRACK]] = loss


def _states(params):
    def volume(X, omega, s):
        return s.piston_area_m2 * X

    def flow(X, omega, s):
        return s.piston_area_m2 * X * omega

    names = [State("V", "m^3", volume)]
    names += [State(f"q_i{j + 1}", "m^3/s", flow) for j in range(len(params.track))]
    return tuple(names)


def _pack(params, system):
    inertance = np.asarray(system.inertance, float)
    sec = np.column_stack([inertance, system.track_a, system.track_k, system.track_n,
                           1.0 / inertance])  # fmt: skip
    return [(IC_TRACK, sec.ravel())]


COMPONENT = Component(
    name="track",
    states=_states,
    signals=lambda params: tuple(f"q_i{j + 1}" for j in range(len(params.track))),
    losses=("track",),
    pack=_pack,
    loss_slot=IC_L_TRACK,
)
