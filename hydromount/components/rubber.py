"""The rubber top element and the transmitted force (Eq. 14, Voigt model of section 2.2).

    F_T = k_r x + b_r ẋ + A_p (p̄ − p1)                (Eq. 14)

Loss rate b_r ẋ².  k_r and b_r are taken at the excitation frequency (the head of ``c``).
"""

from __future__ import annotations

from .kernelfn import kernel_function
from .spec import C_AP, C_BR, C_KR, C_PBAR, SIG_HEAD, Component, Slot

__all__ = ["COMPONENT", "rubber_force", "transmitted_force"]


@kernel_function
def transmitted_force(x, xd, p1, c):
    """F_T = k_r x + b_r ẋ + A_p (p̄ − p1) (Eq. 14) [N]."""
    return c[C_KR] * x + c[C_BR] * xd + c[C_AP] * (c[C_PBAR] - p1)


@kernel_function
def rubber_force(F, x, xd, p1, y, c, ic, J, jac, sig, r_f, r_p1, ncol):
    """Phase ``force``: F_T (Eq. 14; the first contribution, so ``F`` is not read); with
    ``jac`` its gradient into row ``r_f`` (states, then x, ẋ in the last two columns); the loss
    rate b_r ẋ² into ``sig``."""
    if jac:
        for col in range(ncol):
            J[r_f, col] = -c[C_AP] * J[r_p1, col]
        J[r_f, ncol - 2] += c[C_KR]
        J[r_f, ncol - 1] += c[C_BR]
    sig[SIG_HEAD + ic[LOSS]] = c[C_BR] * xd * xd
    return transmitted_force(x, xd, p1, c)


COMPONENT = Component(
    name="rubber",
    order=30,
    losses=("rubber",),
    slots=(Slot("loss", "rate", "rubber"),),
    phases=(("force", rubber_force),),
)
LOSS = COMPONENT.slot("loss")
