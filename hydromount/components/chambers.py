"""The chambers: the volumes (Eqs. 23, 25) and the p–V laws (Eqs. 15, 16, 26a–b).

    V1 = V̄1 + V − A_p x (+ the other components' volumes)        (Eq. 25)
    V2 = V̄2 − V (+ …)                                             (Eq. 23)
    p1 = p_atm + Σ c_k V1^e_k for V1 > 0,  p_atm V̄_air / (V̄_air − V1) for V1 ≤ 0   (Eq. 26)
    p2 = p_atm + Σ c_k V2^e_k, defined for V2 > 0                  (Eqs. 16, 24)

A chamber law's section of ``c`` (``upper``, ``lower``) is ``[n, e_1..e_n, c_1..c_n (Pa per
cc^e), kind_1..kind_n]`` (kind = 2e for whole and half exponents, computed by products and
one square root so that both backends give the same bits; −1 for a general power).  The
transferred volume V is the track's state (its slot ``V``).
"""

from __future__ import annotations

import math

import numpy as np

from .kernelfn import kernel_function
from .spec import C_AIR, C_AP, C_PATM, C_V1B, C_V2B, Component, Slot
from .track import V_SLOT

__all__ = [
    "COMPONENT",
    "chamber_series",
    "chamber_volumes",
    "lower_law",
    "lower_pressure",
    "upper_law",
    "upper_pressure",
]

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
    tot, slope = chamber_series(V1 * PER_CC, c, ic[UPPER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def lower_pressure(V2, c, ic, jac=True):
    """Absolute p2 [Pa] and dp2/dV2 [Pa/m^3] for V2 > 0 (Eqs. 16, 24); the slope only with
    ``jac``."""
    tot, slope = chamber_series(V2 * PER_CC, c, ic[LOWER], jac)
    return c[C_PATM] + tot, slope * PER_CC


@kernel_function
def chamber_volumes(V1, V2, x, y, c, ic, J, jac, r_v1, r_v2, col_x):
    """Phase ``volumes``: V1 and V2 of the base model (Eqs. 23, 25) [m^3] (the first
    contribution: ``V1``, ``V2`` are not read); with ``jac`` their gradients into the scratch
    rows ``r_v1``, ``r_v2`` of J (states, then x at ``col_x``)."""
    iv = ic[V_SLOT]
    V = y[iv]
    if jac:
        J[r_v1, iv] = 1.0
        J[r_v1, col_x] = -c[C_AP]
        J[r_v2, iv] = -1.0
    return c[C_V1B] + V - c[C_AP] * x, c[C_V2B] - V


@kernel_function
def upper_law(V1, y, c, ic, J, jac, r_p1, r_v1, ncol):
    """Phase ``upper_law``: p1 [Pa] (Eqs. 15, 26); with ``jac`` its gradient into row
    ``r_p1`` from V1's (row ``r_v1``)."""
    p1, s1 = upper_pressure(V1, c, ic, jac)
    if jac:
        for col in range(ncol):
            J[r_p1, col] = s1 * J[r_v1, col]
    return p1


@kernel_function
def lower_law(V2, y, c, ic, J, jac, r_p2, r_v2, ncol):
    """Phase ``lower_law``: p2 [Pa] (Eqs. 16, 24) for V2 > 0; with ``jac`` its gradient into
    row ``r_p2`` from V2's (row ``r_v2``)."""
    p2, s2 = lower_pressure(V2, c, ic, jac)
    if jac:
        for col in range(ncol):
            J[r_p2, col] = s2 * J[r_v2, col]
    return p2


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
    return {
        "upper": law_section(system.upper_exponents, system.upper_coefficients_pa),
        "lower": law_section(system.lower_exponents, system.lower_coefficients_pa),
    }


COMPONENT = Component(
    name="chambers",
    order=20,
    slots=(Slot("upper", "section", "upper"), Slot("lower", "section", "lower")),
    pack=_pack,
    phases=(("volumes", chamber_volumes), ("upper_law", upper_law), ("lower_law", lower_law)),
)
UPPER, LOWER = COMPONENT.slot("upper"), COMPONENT.slot("lower")
