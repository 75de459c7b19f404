"""Independent numpy references of laws the package writes once, as kernel functions
(hydromount/components/): the tests compare the package against these.

Written from the paper, docs/simulate.md and docs/gas-release.md, not from the package's code.
"""

from __future__ import annotations

import numpy as np


def track_drop(q_m3_s, a: float, k: float, n: float = 2.0) -> np.ndarray:
    """Δp = a q + k sign(q)|q|^n of one track path [Pa] (Eqs. 19–20, Table 1 for a = 0, n = 2)."""
    q = np.asarray(q_m3_s, dtype=float)
    return a * q + k * np.sign(q) * np.abs(q) ** n


def track_drop_slope(q_m3_s, a: float, k: float, n: float = 2.0) -> np.ndarray:
    """dΔp/dq of :func:`track_drop` [Pa s/m^3]."""
    q = np.asarray(q_m3_s, dtype=float)
    return a + k * n * np.abs(q) ** (n - 1.0)


def chamber_gauge(volume_m3, exponents, coefficients_kpa) -> np.ndarray:
    """p − p_atm = Σ c_k V^e_k of a chamber [Pa] (Eqs. 15–16; c_k in kPa/cc^e, V in cc)."""
    v_cc = np.asarray(volume_m3, dtype=float) / 1e-6
    e = np.asarray(exponents, dtype=float)
    c = np.asarray(coefficients_kpa, dtype=float)
    return 1e3 * (c * np.power(v_cc[..., None], e)).sum(axis=-1)


def chamber_slope(volume_m3, exponents, coefficients_kpa) -> np.ndarray:
    """dp/dV = Σ e_k c_k V^(e_k − 1) of :func:`chamber_gauge` [Pa/m^3]."""
    v_cc = np.asarray(volume_m3, dtype=float) / 1e-6
    e = np.asarray(exponents, dtype=float)
    c = np.asarray(coefficients_kpa, dtype=float)
    keep = e != 0
    terms = c[keep] * e[keep] * np.power(v_cc[..., None], e[keep] - 1.0)
    return terms.sum(axis=-1) * 1e3 / 1e-6


def trapped_air(volume_m3, p_atm_pa: float, air_m3: float) -> np.ndarray:
    """Eq. (26b), isothermal trapped air for V1 ≤ 0: p1 = p_atm V̄_air / (V̄_air + |V1|) [Pa]."""
    v = np.asarray(volume_m3, dtype=float)
    return p_atm_pa * air_m3 / (air_m3 + np.abs(v))


def upper_chamber(volume_m3, exponents, coefficients_kpa, p_atm_pa, air_m3) -> np.ndarray:
    """Absolute p1, Eq. (15) for V1 > 0 and Eq. (26b) for V1 ≤ 0 (Eq. 26a–b) [Pa]."""
    v = np.asarray(volume_m3, dtype=float)
    law = p_atm_pa + chamber_gauge(np.maximum(v, 0.0), exponents, coefficients_kpa)
    return np.where(v > 0, law, trapped_air(np.minimum(v, 0.0), p_atm_pa, air_m3))


def _wall(v_cc, e, c_pa):
    """Σ c_k v^e_k [Pa] and d/dv [Pa/cc] of the wall law at v ≥ 0 [cc] (a scalar)."""
    g = dg = 0.0
    for ek, ck in zip(e, c_pa, strict=True):
        if ek == 0.0:
            g += ck
        else:
            pw = v_cc ** (ek - 1.0)
            g += ck * pw * v_cc
            dg += ck * ek * pw
    return g, dg


def _wall_onset_cc(e, c_pa):
    """Where the wall law crosses zero gauge, by bisection [cc] (0 if positive from 0 on)."""
    lo, hi = 0.0, 1e-12
    while _wall(hi, e, c_pa)[0] <= 0.0:
        lo, hi = hi, 2.0 * hi
    if lo == 0.0:
        return 0.0
    while hi - lo > 1e-15 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _wall(mid, e, c_pa)[0] <= 0.0 else (lo, mid)
    return hi


def _gas_p1(t_cc, n_cc, p_atm, v0_cc, e, c_pa):
    """T = V_wall(p1) − p_atm n / p1 solved for p1 (Newton in w = V_wall, bisection guarded):
    p1 [Pa], dp1/dT, dp1/dn [Pa/cc]."""
    if t_cc <= -n_cc:  # below p_atm: the free air alone (Eq. 26b for n = V̄_air)
        if t_cc >= 0.0:
            return 0.0, 0.0, 0.0
        return -p_atm * n_cc / t_cc, p_atm * n_cc / t_cc**2, -p_atm / t_cc
    if t_cc <= v0_cc - n_cc:
        return p_atm, 0.0, 0.0
    lo, hi = v0_cc, t_cc + n_cc
    w = hi
    for _ in range(60):
        g, dg = _wall(w, e, c_pa)
        p = p_atm + g
        h = w - p_atm * n_cc / p - t_cc
        dh = 1.0 + p_atm * n_cc * dg / (p * p)
        lo, hi = (lo, w) if h > 0.0 else (w, hi)
        w_new = w - h / dh if dh > 0.0 else 0.5 * (lo + hi)
        if not lo < w_new < hi:
            w_new = 0.5 * (lo + hi)
        done = abs(w_new - w) <= 1e-14 * (1.0 + abs(w))
        w = w_new
        if done:
            break
    g, dg = _wall(w, e, c_pa)
    p = p_atm + g
    dh = 1.0 + p_atm * n_cc * dg / (p * p)
    return p, dg / dh, dg * (p_atm / p) / dh


def gas_chamber_pressure(v1_m3, n_m3, air_m3, exponents, coefficients_kpa, p_atm_pa,
                         vapour_pressure_pa=0.0, derivatives=False):  # fmt: skip
    """Absolute p1 with free air n (normal volume) and the vapour floor (docs/gas-release.md):
    V1 = V_wall(p1) + V̄_air − p_atm n / p1, p1 ← max(p1, p_v) [Pa]; with ``derivatives``
    also dp1/dV1, dp1/dn [Pa/m^3] (0 on the floor)."""
    e = np.asarray(exponents, dtype=float)
    c_pa = np.asarray(coefficients_kpa, dtype=float) * 1e3
    v0 = _wall_onset_cc(e, c_pa)
    v1, n = np.broadcast_arrays(np.asarray(v1_m3, float), np.asarray(n_m3, float))
    out = np.empty((3, *v1.shape))
    for i in np.ndindex(v1.shape):
        t_cc = (v1[i] - air_m3) / 1e-6
        out[(slice(None), *i)] = _gas_p1(t_cc, max(n[i], 0.0) / 1e-6, p_atm_pa, v0, e, c_pa)
    p, dv, dn = out
    floored = p < vapour_pressure_pa
    p = np.where(floored, vapour_pressure_pa, p)
    if not derivatives:
        return p
    return p, np.where(floored, 0.0, dv / 1e-6), np.where(floored, 0.0, dn / 1e-6)
