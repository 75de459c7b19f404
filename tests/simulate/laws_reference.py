"""The base model's equations (14)–(26) written with ``laws.py`` and the independent references
of ``tests/reference_laws.py`` alone (no simulator code), for tests that check the simulator
against them."""

import numpy as np
from reference_laws import chamber_gauge, track_drop, upper_chamber

from hydromount import laws


def laws_rhs(p, eq, f_hz, y, x, xd):
    """dy/dt, p1, p2, V1, V2, F_T, the track and the rubber loss rates at states ``y`` (S, ...)
    for the stroke x and its velocity ẋ (k_r, b_r interpolated at ``f_hz`` for a table)."""
    up, lo = p.upper_chamber, p.lower_chamber
    p_atm = p.operating.p_atm_pa
    if p.rubber.frequency_Hz is None:
        k_r, b_r = float(p.rubber.stiffness_N_m), float(p.rubber.damping_N_s_m)
    else:
        k_r = np.interp(f_hz, p.rubber.frequency_Hz, p.rubber.stiffness_N_m)
        b_r = np.interp(f_hz, p.rubber.frequency_Hz, p.rubber.damping_N_s_m)
    a_p = p.rubber.piston_area_m2
    V1 = eq.V1_m3 + y[0] - a_p * x  # Eq. (25)
    V2 = eq.V2_m3 - y[0]  # Eq. (23)
    p1 = upper_chamber(V1, up.exponents, up.coefficients_kPa, p_atm,
                                     up.trapped_air_cc * laws.CC_M3)  # fmt: skip
    p2 = p_atm + chamber_gauge(V2, lo.exponents, lo.coefficients_kPa)
    f = np.empty_like(np.asarray(y, float))
    f[0] = y[1:].sum(axis=0)  # Eq. (22)
    loss = 0.0
    for j, path in enumerate(p.track):
        inert = laws.inertance(p.fluid.density_kg_m3, path.length_cm * 1e-2, path.area_cm2 * 1e-4)
        drop = track_drop(y[1 + j], *path.law_si())
        f[1 + j] = (p2 - p1 - drop) / inert  # Eqs. (19)-(21)
        loss = loss + y[1 + j] * drop
    F = k_r * x + b_r * xd + a_p * (eq.p_pa - p1)  # Eq. (14)
    return f, p1, p2, V1, V2, F, loss, b_r * xd**2
