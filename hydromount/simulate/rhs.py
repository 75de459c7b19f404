"""The model's right-hand side, composed from the components' kernel functions.

:func:`make_rhs` returns, for one combination of components (the layout's key), the scalar
function

    status = rhs(x, xd, y, c, ic, f, J, jac, sig)

that writes dy/dt into ``f``, the signals of :mod:`.spec` (p1, p2, V1, V2, F_T, the loss rates)
into ``sig`` and, when ``jac`` is true, the Jacobian into ``J``: rows 0..S−1 are ∂f/∂(y, x, ẋ),
the scratch rows below them ∂F_T, ∂p1, ∂p2, ∂V1, ∂V2.  ``status`` is 0, or 1 when V2 ≤ 0 (the
lower chamber law's domain).  The cycle integrator calls it at every stage; :mod:`.model`,
:mod:`.linear` and the tests wrap it.  The order is the data flow: the volumes (each component
adds its own), the chamber pressures (a component may replace the law of p1), each
component's rows, the force.
"""

from __future__ import annotations

from .components.chambers import chamber_volumes, lower_pressure, upper_pressure
from .components.decoupler import decoupler_terms, decoupler_volumes
from .components.gas import gas_pressure, gas_terms
from .components.rubber import rubber_terms
from .components.track import track_terms
from .spec import (
    IC_IN,
    IC_S,
    N_ROWS_EXTRA,
    R_F,
    R_P1,
    R_P2,
    R_V1,
    R_V2,
    SIG_F,
    SIG_P1,
    SIG_P2,
    SIG_V1,
    SIG_V2,
)

__all__ = ["make_rhs"]


def make_rhs(key: tuple, with_jacobian: bool | None = None, ic_const: tuple | None = None):
    """The right-hand side for a layout key ``(decoupler, …, source hash)``.

    ``with_jacobian`` fixes the ``jac`` argument (the cycle integrator calls a copy without
    and a copy with the Jacobian, each straight-line code); None leaves it to the caller.
    ``ic_const`` fixes the integer table (every slot a constant for the compiler; the ``ic``
    argument is then ignored).
    """
    DEC = bool(key[0])
    GAS = bool(key[1])
    KEY = (key, ic_const)
    FIXED = with_jacobian is not None
    JAC = bool(with_jacobian)
    CONST = ic_const is not None
    ICT = tuple(int(i) for i in ic_const) if CONST else (0,)

    def rhs(x, xd, y, c, ic, f, J, jac, sig):
        _ = KEY  # part of the compiled function's cache key
        if FIXED:
            jac = JAC
        if CONST:
            ic = ICT
        S = ic[IC_S]
        ncol = S + 2
        r_f, r_p1, r_p2, r_v1, r_v2 = S + R_F, S + R_P1, S + R_P2, S + R_V1, S + R_V2
        if jac:
            for r in range(S + N_ROWS_EXTRA):
                for col in range(ncol):
                    J[r, col] = 0.0
        # ---- the volumes (Eqs. 23, 25), each component adding its own
        V1, V2 = chamber_volumes(x, y, c, ic, J, jac, r_v1, r_v2, S)
        if DEC:
            V1, V2 = decoupler_volumes(V1, V2, y, c, ic, J, jac, r_v1, r_v2)
        sig[SIG_V1] = V1
        sig[SIG_V2] = V2
        if not V2 > 0.0:
            return 1
        # ---- the chamber pressures (Eqs. 15-16, 26)
        p2, s2 = lower_pressure(V2, c, ic, jac)
        if GAS:  # the consistent law with the free air n, and the vapour floor
            p1, s1, s_n = gas_pressure(V1, y, c, ic)
        else:
            p1, s1 = upper_pressure(V1, c, ic, jac)
        if jac:
            for col in range(ncol):
                J[r_p1, col] = s1 * J[r_v1, col]
                J[r_p2, col] = s2 * J[r_v2, col]
            if GAS:
                J[r_p1, ic[IC_IN]] += s_n
        sig[SIG_P1] = p1
        sig[SIG_P2] = p2
        dp = p2 - p1
        # ---- each component's rows
        track_terms(dp, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol)
        if DEC:
            decoupler_terms(dp, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol)
        if GAS:
            gas_terms(p1, y, c, ic, f, J, jac, sig, r_p1, ncol)
        sig[SIG_F] = rubber_terms(x, xd, p1, c, ic, J, jac, sig, r_f, r_p1, ncol)
        return 0

    return rhs
