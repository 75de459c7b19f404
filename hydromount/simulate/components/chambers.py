"""The chambers: the volumes (Eqs. 23, 25) and the p–V laws (Eqs. 15, 16, 26a–b).

    V1 = V̄1 + V − A_p x (+ the other components' volumes)        (Eq. 25)
    V2 = V̄2 − V (+ …)                                             (Eq. 23)
    p1 = p_atm + Σ c_k V1^e_k for V1 > 0,  p_atm V̄_air / (V̄_air − V1) for V1 ≤ 0   (Eq. 26)
    p2 = p_atm + Σ c_k V2^e_k, defined for V2 > 0                  (Eqs. 16, 24)

A chamber law's section of ``c`` is ``[n, e_1..e_n, c_1..c_n (Pa per cc^e), kind_1..kind_n]``
(kind = 2e for whole and half exponents, computed by products and one square root so that
both backends give the same bits; −1 for a general power).
"""

from __future__ import annotations

import math

import numpy as np

from ... import laws
from ..jit import kernel_function
from ..spec import C_AIR, C_AP, C_PATM, C_V1B, C_V2B, IC_IV, IC_LOWER, IC_UPPER, Component

__all__ = ["COMPONENT", "chamber_series", "chamber_volumes", "lower_pressure", "upper_pressure"]

CC = 1e-6  # one cubic centimetre [m^3]: the laws' coefficients are per cc^e
PER_CC = 1e6  # 1 / CC, exact (multiplied: a division costs ~4× a product)


@kernel_function
def chamber_series(v_cc, c, o, jac):
    """Σ c_k v^e_k [Pa] and, with ``jac``, its slope d/dv [Pa per cc] (else 0) for v > 0,
    section at ``o``."""
    n = int(c[o])
    tot = 0.0
    slope = 0.0
    for t in range(n):
        e = c[o + 1 + t]
        kind = int(c[o + 1 + 2 * n + t])
        if kind >= 0:  # whole or half power: products (the same in both backends, unlike pow)
            term = c[o + 1 + n + t]
            for _ in range(kind // 2):
                term *= v_cc
            if kind % 2 == 1:
                term *= math.sqrt(v_cc)
        else:
            term = c[o + 1 + n + t] * v_cc**e
        tot += term
        slope += term * e
    if not jac:
        return tot, 0.0
    return tot, slope / v_cc


@kernel_function
def upper_pressure(V1, c, ic, jac=True):
    """Absolute p1 [Pa] and dp1/dV1 [Pa/m^3] (Eqs. 15, 26a–b); the slope only with ``jac``."""
    if not V1 > 0.0:  # the trapped-air branch, Eq. (26b)
        d_air = c[C_AIR] - V1
        return c[C_PATM] * c[C_AIR] / d_air, c[C_PATM] * c[C_AIR] / (d_air * d_air)
    tot, slope = chamber_series(V1 * PER_CC, c, ic[IC_UPPER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def lower_pressure(V2, c, ic, jac=True):
    """Absolute p2 [Pa] and dp2/dV2 [Pa/m^3] for V2 > 0 (Eqs. 16, 24); the slope only with
    ``jac``."""
    tot, slope = chamber_series(V2 * PER_CC, c, ic[IC_LOWER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def chamber_volumes(x, y, c, ic, J, jac, r_v1, r_v2, col_x):
    """V1 and V2 of the base model (Eqs. 23, 25) [m^3]; with ``jac`` their gradients into the
    scratch rows ``r_v1``, ``r_v2`` of J (states, then x at ``col_x``)."""
    iv = ic[IC_IV]
    V = y[iv]
    if jac:
        J[r_v1, iv] = 1.0
        J[r_v1, col_x] = -c[C_AP]
        J[r_v2, iv] = -1.0
    return c[C_V1B] + V - c[C_AP] * x, c[C_V2B] - V


def _kinds(exponents) -> np.ndarray:
    two_e = 2.0 * np.asarray(exponents, float)
    whole = (np.abs(two_e - np.round(two_e)) < 1e-12) & (two_e >= 0)
    return np.where(whole, np.round(two_e), -1.0)


def law_section(exponents, coefficients_pa) -> np.ndarray:
    """A chamber law's section of ``c`` (see the module notes)."""
    e = np.asarray(exponents, float)
    cf = np.asarray(coefficients_pa, float)
    return np.concatenate([[float(e.size)], e, cf, _kinds(e)])


def _pack(params, system):
    return [
        (IC_UPPER, law_section(system.upper_exponents, system.upper_coefficients_pa)),
        (IC_LOWER, law_section(system.lower_exponents, system.lower_coefficients_pa)),
    ]


COMPONENT = Component(name="chambers", pack=_pack)

_ = laws  # the laws' reference scales (1 cc, 1 kPa) are those of laws.py
