"""One excitation cycle of the model in phase θ = ωt: layouts, packing and the backend switch.

The state (V, q_1 … q_J) is integrated over θ ∈ [0, 2π] by the adaptive Dormand–Prince 5(4)
kernel of :mod:`.kernel_dopri`, augmented with quadratures that the same steps integrate, so
that the Fourier filter of Eqs. (27)–(32) and the energy balance are exact to the integrator's
own accuracy (no sampling error at the sharp features of the trapped-air branch):

    ∫ F_T dθ,  ∫ F_T sin mθ dθ,  ∫ F_T cos mθ dθ  (m = 1…M)
    ∫ q_j sin θ dθ,  ∫ q_j cos θ dθ                (Eqs. 35–36)
    ∫ F_T ẋ dt,  ∫ Σ_j q_j Δp_j(q_j) dt,  ∫ b_r ẋ² dt   (loop area and dissipation)

and, on request, the variational equations dΦ/dθ = A(θ) Φ / ω (the monodromy matrix for the
Newton iteration on the periodic orbit, see :mod:`.periodic`).

Backends: ``numba`` (compiled, the ``fast`` extra) and ``python`` (the same function run by
the interpreter, for machines without numba).  Set ``HYDROMOUNT_NO_NUMBA=1`` to force the
latter.  Packed constants ``c``: 0 A_p, 1 k_r, 2 b_r, 3 p_atm, 4 p̄, 5 V̄1, 6 V̄2, 7 V̄_air,
8 ω (SI).  Status per lane: 0 ok, 1 V2 ≤ 0 (outside the lower chamber law), 2 a non-finite
value, 3 too many steps.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .model import System

__all__ = [
    "BACKENDS",
    "EXT_P1MAX",
    "EXT_P1MIN",
    "EXT_Q",
    "EXT_V1MAX",
    "EXT_V1MIN",
    "EXT_V2MAX",
    "EXT_V2MIN",
    "CycleOut",
    "cycle",
    "default_backend",
    "pack",
    "quad_layout",
]

BACKENDS = ("numba", "python")

#: Columns of the extremes (values, and the phases θ where they occurred): p1 min/max,
#: V1 min/max, V2 min/max, then max |q_j| from column EXT_Q on.
EXT_P1MIN, EXT_P1MAX, EXT_V1MIN, EXT_V1MAX, EXT_V2MIN, EXT_V2MAX, EXT_Q = range(7)

STATUS_OK, STATUS_DOMAIN, STATUS_NONFINITE, STATUS_STEPS, STATUS_READAPT = 0, 1, 2, 3, 4
#: Most steps one cycle may take (the length of the step grid).
MAX_GRID = 20_000


def quad_layout(n_harmonics: int, n_paths: int) -> dict[str, slice | int]:
    """Index map of the quadrature vector (see the module notes)."""
    m, j = n_harmonics, n_paths
    return {
        "F0": 0,
        "Fsin": slice(1, 1 + m),
        "Fcos": slice(1 + m, 1 + 2 * m),
        "qsin": slice(1 + 2 * m, 1 + 2 * m + 2 * j, 2),
        "qcos": slice(2 + 2 * m, 2 + 2 * m + 2 * j, 2),
        "work": 1 + 2 * m + 2 * j,
        "track_loss": 2 + 2 * m + 2 * j,
        "rubber_loss": 3 + 2 * m + 2 * j,
        "size": 4 + 2 * m + 2 * j,
    }


@dataclass
class CycleOut:
    """What one integrated cycle returns (lane axis first)."""

    y_end: np.ndarray  # (L, S) state at θ = 2π
    quad: np.ndarray  # (L, NQ) the quadratures
    extremes: np.ndarray  # (L, 2, 6 + J): values, and the phases where they occurred
    status: np.ndarray  # (L, 4): code, phase, value (V2 at failure), largest step error / tol
    steps: np.ndarray  # (L, 2): accepted and rejected steps
    h_next: np.ndarray  # (L,) the step size the controller proposes next [rad]
    jac: np.ndarray | None = None  # (L, S, S) monodromy matrix
    record: np.ndarray | None = None  # (L, n_samples + 1, S) state at θ_i = 2π i / n_samples
    grid: np.ndarray | None = None  # (L, G) the step sizes taken [rad]
    grid_n: np.ndarray | None = None  # (L,) how many


def _kinds(exponents: np.ndarray) -> np.ndarray:
    """2e for exponents that are whole or half numbers (fast powers), else −1 (pow)."""
    two_e = 2.0 * np.asarray(exponents, float)
    whole = (np.abs(two_e - np.round(two_e)) < 1e-12) & (two_e >= 0)
    return np.where(whole, np.round(two_e), -1).astype(np.int64)


def pack(s: System) -> tuple:
    """The constants of a :class:`~.model.System` in the kernel's layout."""
    c = np.array(
        [
            s.piston_area_m2,
            s.k_r_N_m,
            s.b_r_N_s_m,
            s.p_atm_pa,
            s.p_bar_pa,
            s.V1_bar_m3,
            s.V2_bar_m3,
            s.air_m3,
            s.omega,
        ]
    )
    return (
        c,
        np.ascontiguousarray(s.upper_exponents, float),
        np.ascontiguousarray(s.upper_coefficients_pa, float),
        _kinds(s.upper_exponents),
        np.ascontiguousarray(s.lower_exponents, float),
        np.ascontiguousarray(s.lower_coefficients_pa, float),
        _kinds(s.lower_exponents),
        np.ascontiguousarray(s.inertance, float),
        np.ascontiguousarray(s.track_a, float),
        np.ascontiguousarray(s.track_k, float),
        np.ascontiguousarray(s.track_n, float),
    )


def default_backend() -> str:
    """``numba`` when installed (and not disabled by HYDROMOUNT_NO_NUMBA), else ``python``."""
    if os.environ.get("HYDROMOUNT_NO_NUMBA", "").strip() not in ("", "0"):
        return "python"
    from . import kernel_dopri

    return "numba" if kernel_dopri.HAVE_NUMBA else "python"


def cycle(
    y0: np.ndarray,
    X: np.ndarray,
    harmonics: int,
    packed: tuple,
    *,
    rtol: float,
    atol_y: np.ndarray,
    atol_f: np.ndarray,
    h0: np.ndarray | None = None,
    jacobian: bool = False,
    n_samples: int = 0,
    max_steps: int = 200_000,
    grid: np.ndarray | None = None,
    grid_n: np.ndarray | None = None,
    backend: str | None = None,
) -> CycleOut:
    """Integrate one cycle θ ∈ [0, 2π] from ``y0`` for each lane.

    Parameters
    ----------
    y0 : numpy.ndarray, shape (L, 1 + J)
        Start state per lane: V [m^3], q_j [m^3/s].
    X : numpy.ndarray, shape (L,)
        Stroke amplitude per lane [m].
    harmonics : int
        Highest harmonic M of F_T to integrate.
    packed : tuple
        :func:`pack` of the system.
    rtol : float
        Relative tolerance of the step control [-].
    atol_y : numpy.ndarray, shape (L, 1 + J)
        Absolute tolerances of the states [m^3, m^3/s].
    atol_f : numpy.ndarray, shape (L,)
        Absolute tolerance of the F_T quadratures [N rad].
    h0 : numpy.ndarray, shape (L,), optional
        First step [rad]; default 2π/256.
    jacobian : bool
        Also integrate the monodromy matrix.
    n_samples : int
        If > 0, steps land on θ_i = 2π i / n_samples and the states there are returned.
    max_steps : int
        Steps (accepted + rejected) per lane before giving up (status 3).
    grid, grid_n : numpy.ndarray, optional
        A step grid of an earlier cycle (``out.grid``, ``out.grid_n``): replay those steps
        without step control (a smooth, deterministic one-cycle map for Newton's method; the
        largest normalized error estimate is returned in ``status[:, 3]``).  Default: adapt
        the steps and return their grid.
    backend : {"numba", "python"}, optional
        Default :func:`default_backend`.
    """
    from . import kernel_dopri

    backend = backend or default_backend()
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {BACKENDS}")
    if backend == "numba" and not kernel_dopri.HAVE_NUMBA:
        raise ImportError(f"numba is not available: {kernel_dopri.NUMBA_ERROR}")
    fn = (
        kernel_dopri.integrate_cycles
        if backend == "numba"
        else kernel_dopri.integrate_cycles_python
    )
    y0 = np.ascontiguousarray(y0, dtype=float)
    X = np.ascontiguousarray(X, dtype=float)
    L, S = y0.shape
    J = S - 1
    NQ = 4 + 2 * harmonics + 2 * J
    h0 = np.full(L, 2.0 * np.pi / 256) if h0 is None else np.ascontiguousarray(h0, float)
    replay = grid is not None
    if replay and n_samples > 0:
        raise ValueError("a replayed grid cannot also land on sample points")
    if replay:
        grid = np.ascontiguousarray(grid, float)
        grid_n = np.ascontiguousarray(grid_n, np.int64)
    else:
        grid = np.empty((L, MAX_GRID))
        grid_n = np.zeros(L, np.int64)
    out = CycleOut(
        y_end=np.empty((L, S)),
        quad=np.empty((L, NQ)),
        extremes=np.empty((L, 2, 6 + J)),
        status=np.zeros((L, 4)),
        steps=np.zeros((L, 2)),
        h_next=np.empty(L),
        jac=np.empty((L, S, S)) if jacobian else np.empty((L, 1, 1)),
        record=np.empty((L, n_samples + 1, S)) if n_samples > 0 else np.empty((L, 1, 1)),
    )
    fn(
        y0, X, h0, float(rtol), np.ascontiguousarray(atol_y, float),
        np.ascontiguousarray(atol_f, float), int(harmonics), bool(jacobian), int(n_samples),
        int(max_steps), replay, grid, grid_n, *packed, out.y_end, out.quad, out.extremes,
        out.status, out.jac, out.record, out.steps, out.h_next,
    )  # fmt: skip
    out.grid, out.grid_n = grid, grid_n
    if not jacobian:
        out.jac = None
    if n_samples <= 0:
        out.record = None
    return out
