"""The inertia track: the transferred volume V and one flow q_j per path (Eqs. 19–22).

    dV/dt = Σ_j q_j                                   (Eq. 22)
    I_j dq_j/dt = p2 − p1 − Δp_j(q_j)                 (Eqs. 19–20), I_j = ρ l_j / A_j (Eq. 21)
    Δp_j(q) = a_j q + k_j sign(q) |q|^n_j             (Table 1 for a = 0, n = 2)

Loss rate Σ_j q_j Δp_j(q_j).  Section ``paths`` of ``c``: ``[a_j, k_j, n_j, 1 / I_j]`` per
path.
"""

from __future__ import annotations

import numpy as np

from .kernelfn import kernel_function, numpy_form
from .spec import SIG_HEAD, Component, Slot, State

__all__ = ["COMPONENT", "path_drop", "pressure_drop", "track_rows"]

#: Numbers per path in the section.
_PER_PATH = 4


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


#: Δp and dΔp/dq of :func:`path_drop` on arrays (q broadcast against a, k, n) [Pa, Pa s/m^3]:
#: the law as the simulator has it, for the fits, the synthetic bench data and the plots.
pressure_drop = numpy_form(path_drop, outputs=2)


@kernel_function
def track_rows(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """Phase ``rows``: f_V = Σ q_j and f_qj = (p2 − p1 − Δp_j)/I_j; their rows of J from the
    pressures' gradients (rows ``r_p1``, ``r_p2``); the loss rate Σ q_j Δp_j into ``sig``."""
    iv = ic[V_SLOT]
    iq = ic[Q_SLOT]
    o = ic[PATHS]
    qsum = 0.0
    loss = 0.0
    for j in range(ic[N_PATHS]):
        q = y[iq + j]
        base = o + _PER_PATH * j
        per_inert = c[base + 3]  # 1 / I_j (a product costs ~1/4 of a division)
        drop, slope = path_drop(q, c[base], c[base + 1], c[base + 2])
        qsum += q
        loss += q * drop
        f[iq + j] = (dp - drop) * per_inert
        if jac:
            for col in range(ncol):
                J[iq + j, col] = (J[r_p2, col] - J[r_p1, col]) * per_inert
            J[iq + j, iq + j] -= slope * per_inert
            J[iv, iq + j] = 1.0
    f[iv] = qsum
    sig[SIG_HEAD + ic[LOSS]] = loss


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
    sec = np.column_stack([system.track_a, system.track_k, system.track_n, 1.0 / inertance])
    return {"paths": sec.ravel()}


COMPONENT = Component(
    name="track",
    order=10,
    states=_states,
    signals=lambda params: tuple(f"q_i{j + 1}" for j in range(len(params.track))),
    losses=("track",),
    slots=(
        Slot("V", "state", "V"),
        Slot("q", "state", "q_i1"),
        Slot("paths", "section", "paths"),
        Slot("n_paths", "count", lambda params: len(params.track)),
        Slot("loss", "rate", "track"),
    ),
    pack=_pack,
    phases=(("rows", track_rows),),
)
V_SLOT, Q_SLOT, PATHS, N_PATHS, LOSS = (
    COMPONENT.slot(n) for n in ("V", "q", "paths", "n_paths", "loss")
)
