"""The decoupler: a plate between the chambers, in parallel with the track (docs/decoupler.md).

States x_d (up positive, toward chamber #1) and v_d = ẋ_d.  With dz(x) = x − δ for x > δ,
x + δ for x < −δ, else 0:

    V1 += A_d x_d,   V2 −= A_d x_d
    m_d dv_d/dt = A_d (p2 − p1) − b_d v_d − k_d x_d − k_s dz(x_d)

Loss rate b_d v_d² (the centring spring and the stops are elastic).  Section ``plate`` of
``c``: ``[A_d, 1/m_d, b_d, k_d, k_s, δ]`` (SI).
"""

from __future__ import annotations

import numpy as np

from .. import laws
from .kernelfn import kernel_function
from .section import Field, ParamSection
from .spec import SIG_HEAD, Component, Output, Slot, State

__all__ = ["COMPONENT", "PARAMS", "Decoupler", "decoupler_rows", "decoupler_volumes",
           "stop_travel"]  # fmt: skip

#: The ``[decoupler]`` section of a parameter file (docs/decoupler.md).
PARAMS = ParamSection(
    path="decoupler",
    class_name="Decoupler",
    module=__name__,
    title="The decoupler plate: its area, gap, mass, damping, centring and stop stiffness.",
    fields=(
        Field(
            "area_cm2",
            "A_d",
            "cm^2",
            "area_m2",
            laws.CM2_M2,
            0.0,
            (0.1, 100.0),
            "from a 0.1 cm^2 membrane to twice the paper's piston area (A_p = 50.3 cm^2; the "
            "built-in plate: 12 cm^2)",
            "positive",
            "the plate's effective area",
            lo_open=True,
        ),
        Field(
            "gap_mm",
            "δ",
            "mm",
            "gap_m",
            1e-3,
            0.0,
            (0.0, 10.0),
            "decoupler gaps are 0.1-2 mm (the built-in: 0.5 mm); 0 is a plate always on a "
            "stop; beyond 10 mm it is no decoupler",
            "non-negative",
            "free travel from the centre to either stop",
        ),
        Field(
            "mass_g",
            "m_d",
            "g",
            "mass_kg",
            1e-3,
            0.0,
            (0.01, 1000.0),
            "from a 10 mg membrane to a 1 kg plate with its entrained fluid (the built-in: 10 g)",
            "positive",
            "the plate plus its entrained fluid",
            lo_open=True,
        ),
        Field(
            "damping_N_s_m",
            "b_d",
            "N s/m",
            "damping_N_s_m",
            1.0,
            0.0,
            (0.0, 1e4),
            "a plate's viscous damping is 1-100 N s/m (the built-in: 5); 1e4 N s/m locks it",
            "non-negative",
            "viscous damping of the plate's motion",
        ),
        Field(
            "stiffness_N_m",
            "k_d",
            "N/m",
            "stiffness_N_m",
            1.0,
            0.0,
            (1.0, 1e7),
            "a membrane's centring stiffness is 1e2-1e5 N/m (the built-in: 2000); > 0 keeps "
            "the plate's mean position defined",
            "positive",
            "the centring stiffness (a membrane's)",
            lo_open=True,
        ),
        Field(
            "stop_stiffness_N_m",
            "k_s",
            "N/m",
            "stop_stiffness_N_m",
            1.0,
            0.0,
            (1e3, 1e9),
            "rubber-coated stops are 1e5-1e7 N/m (the built-in: 5e5); below 1e3 N/m no stop "
            "holds the plate, above 1e9 N/m it is steel on steel",
            "non-negative",
            "the stiffness of either stop beyond ±δ",
        ),
    ),
)
Decoupler = PARAMS.values

#: The section's entries.
PLATE = ("area_m2", "per_mass_1_kg", "damping_N_s_m", "stiffness_N_m", "stop_stiffness_N_m",
         "gap_m")  # fmt: skip
D_AREA, D_PER_MASS, D_DAMP, D_STIFF, D_STOP, D_GAP = range(len(PLATE))


@kernel_function
def stop_travel(xp, gap):
    """dz(x_d) [m] and ddz/dx_d [-]: the travel beyond the stops (with no gap the plate
    is always on a stop)."""
    if gap == 0.0:
        return xp, 1.0
    if xp > gap:
        return xp - gap, 1.0
    if xp < -gap:
        return xp + gap, 1.0
    return 0.0, 0.0


@kernel_function
def decoupler_volumes(V1, V2, x, y, c, ic, J, jac, r_v1, r_v2, col_x):
    """Phase ``volumes``: V1 + A_d x_d and V2 − A_d x_d; with ``jac`` their gradients' x_d
    column."""
    i = ic[X_D]
    a_d = c[ic[SECTION] + D_AREA]
    if jac:
        J[r_v1, i] += a_d
        J[r_v2, i] -= a_d
    return V1 + a_d * y[i], V2 - a_d * y[i]


@kernel_function
def decoupler_rows(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """Phase ``rows``: f_xd = v_d and f_vd = (A_d (p2 − p1) − b_d v_d − k_d x_d − k_s dz)/m_d;
    their rows of J; the loss rate b_d v_d² into ``sig``."""
    i = ic[X_D]
    o = ic[SECTION]
    a_d, per_m, b_d = c[o + D_AREA], c[o + D_PER_MASS], c[o + D_DAMP]  # (1/m_d: a product
    k_d, k_s = c[o + D_STIFF], c[o + D_STOP]  # costs ~1/4 of a division)
    xp = y[i]
    vd = y[i + 1]
    dz, ddz = stop_travel(xp, c[o + D_GAP])
    f[i] = vd
    f[i + 1] = (a_d * dp - b_d * vd - k_d * xp - k_s * dz) * per_m
    sig[SIG_HEAD + ic[LOSS]] = b_d * vd * vd
    if jac:
        for col in range(ncol):
            J[i, col] = 0.0
            J[i + 1, col] = a_d * (J[r_p2, col] - J[r_p1, col]) * per_m
        J[i, i + 1] = 1.0
        J[i + 1, i] -= (k_d + k_s * ddz) * per_m
        J[i + 1, i + 1] -= b_d * per_m


def _states(params):
    a_d = params.section("decoupler").area_m2

    def stroke(X, omega, s):
        return s.piston_area_m2 * X / a_d

    def velocity(X, omega, s):
        return s.piston_area_m2 * X * omega / a_d

    return (State("x_d", "m", stroke), State("v_d", "m/s", velocity))


def _pack(params, system):
    d = params.section("decoupler")
    sec = np.empty(len(PLATE))
    sec[D_AREA] = d.area_m2
    sec[D_PER_MASS] = 1.0 / d.mass_kg
    sec[D_DAMP] = d.damping_N_s_m
    sec[D_STIFF] = d.stiffness_N_m
    sec[D_STOP] = d.stop_stiffness_N_m
    sec[D_GAP] = d.gap_m
    return {"plate": sec}


COMPONENT = Component(
    name="decoupler",
    order=40,
    states=_states,
    signals=lambda params: ("x_d",),
    losses=("decoupler",),
    slots=(
        Slot("x_d", "state", "x_d"),
        Slot("plate", "section", "plate"),
        Slot("loss", "rate", "decoupler"),
    ),
    pack=_pack,
    phases=(("volumes", decoupler_volumes), ("rows", decoupler_rows)),
    optional=True,
    describes="with a decoupler",
    active=lambda params: params.section("decoupler") is not None,
    outputs=(
        Output(
            "x_d",
            "cycle",
            lambda states, system: states["x_d"],
            "length",
            "mm",
            "m",
            "decoupler plate travel from its centre, up positive (toward chamber 1)",
            fmu_name="x_d",
        ),
        Output(
            "X_d",
            "amplitude",
            "x_d",
            "length",
            "mm",
            "m",
            "the decoupler plate's first-harmonic amplitude",
        ),
    ),
)
X_D, SECTION, LOSS = (COMPONENT.slot(n) for n in ("x_d", "plate", "loss"))
