"""One excitation cycle of the model in phase θ = ωt: the integrator's interface and backends.

The state (its layout: :mod:`.assemble`) is integrated over θ ∈ [0, 2π] by the adaptive
Dormand–Prince 5(4) kernel of :mod:`.kernel_dopri`, augmented with quadratures that the same
steps integrate, so that the Fourier filter of Eqs. (27)–(32) and the energy balance are exact
to the integrator's own accuracy (no sampling error at the sharp features of the trapped-air
branch):

    ∫ F_T dθ,  ∫ F_T sin mθ dθ,  ∫ F_T cos mθ dθ  (m = 1…M)
    ∫ s sin θ dθ,  ∫ s cos θ dθ  for each harmonic signal s (q_j, Eqs. 35–36; x_d)
    ∮ F_T dx,  and ∮ each component's loss rate dt (track, rubber, decoupler)

(:meth:`~.assemble.Layout.quad_layout` names them) and, on request, the variational equations
dΦ/dθ = J Φ / ω (the monodromy matrix for the Newton iteration, see :mod:`.periodic`).

Backends: ``numba`` (compiled) and ``python`` (the same functions run by the interpreter, for
machines without numba).  Set ``HYDROMOUNT_NO_NUMBA=1`` to force the latter.  Status per lane:
0 ok, 1 V2 ≤ 0 (outside the lower chamber law), 2 a non-finite value, 3 too many steps, 4 a
replayed step left the domain.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..components.kernelfn import HAVE_NUMBA, NUMBA_ERROR
from .jit import build, default_backend
from .kernel_dopri import cycle_settings

__all__ = [
    "BACKENDS",
    "EXT_P1MAX",
    "EXT_P1MIN",
    "EXT_Q",
    "EXT_V1MAX",
    "EXT_V1MIN",
    "EXT_V2MAX",
    "EXT_V2MIN",
    "FIRST_STEP",
    "REC_F",
    "REC_P1",
    "REC_P2",
    "REC_V1",
    "REC_V2",
    "CycleOut",
    "cycle",
    "default_backend",
    "step_budget",
]

BACKENDS = ("numba", "python")

#: Columns of the extremes (values, and the phases θ where they occurred): p1 min/max,
#: V1 min/max, V2 min/max, then max |s| of each harmonic signal (the layout's ``signals``:
#: q_1 … q_J, then x_d) from column EXT_Q on.
EXT_P1MIN, EXT_P1MAX, EXT_V1MIN, EXT_V1MAX, EXT_V2MIN, EXT_V2MAX, EXT_Q = range(7)
#: Signals recorded after the S states at each sample.
REC_P1, REC_P2, REC_V1, REC_V2, REC_F = range(5)

STATUS_OK, STATUS_DOMAIN, STATUS_NONFINITE, STATUS_STEPS, STATUS_READAPT = 0, 1, 2, 3, 4
#: The first step of a cycle with no step proposal from an earlier one [rad].
FIRST_STEP = 2.0 * np.pi / 256
#: Steps one cycle may take at least (the step grid's length wherever the period is short).
MAX_GRID = 20_000
#: Steps per cycle allowed per unit of ρ T (ρ the model's fastest rate, T the period); see
#: :func:`step_budget`.
STEPS_PER_RATE_PERIOD = 16.0
#: The budget's ceiling: 4e6 steps (a 32 MB step grid per lane; ~4 s of a compiled cycle).
MAX_BUDGET = 4_000_000


def step_budget(system) -> int:
    """Accepted steps one cycle of ``system`` may take: max(MAX_GRID, 16 ρ T), at most 4e6.

    Below ~0.1 Hz the explicit integrator's steps are set by the model's fastest mode, not by
    the excitation: the track resonance (base model, ρ = 135 1/s for code N, 177 for A) must be
    followed to the tolerance, the decoupler plate's mode (ρ ≈ 2000 1/s, damped) keeps the
    steps inside the stability region, so the steps per cycle grow as ρ T = ρ / f (ρ:
    :attr:`~.model.System.fastest_rate_1_s`).  Measured from rest at 0.01–0.1 Hz, X = 0.01 and
    1 mm: 8.0 ρ T (code N, the first cycle at 0.01 mm), 8.2 (A), 1.8 (gas), 1.3 (decoupler);
    the steady cycle takes 1.3–2.2 ρ T.  The budget allows twice the largest (16 ρ T); above
    ~1 Hz (code N) or ~13 Hz (decoupler) it is the fixed MAX_GRID of before.
    """
    rate = getattr(system, "fastest_rate_1_s", np.nan)
    need = STEPS_PER_RATE_PERIOD * rate / system.frequency_hz
    if not np.isfinite(need):
        return MAX_GRID
    return int(min(MAX_BUDGET, max(MAX_GRID, np.ceil(need))))


@dataclass
class CycleOut:
    """What one integrated cycle returns (lane axis first)."""

    y_end: np.ndarray  # (L, S) state at θ = 2π
    quad: np.ndarray  # (L, NQ) the quadratures
    extremes: np.ndarray  # (L, 2, 6 + NH): values, and the phases where they occurred
    status: np.ndarray  # (L, 4): code, phase, value (V2 at failure), largest step error / tol
    steps: np.ndarray  # (L, 2): accepted and rejected steps
    h_next: np.ndarray  # (L,) the step size the controller proposes next [rad]
    jac: np.ndarray | None = None  # (L, S, S) monodromy matrix
    #: (L, 1 + 2M + 2NH, S) with the monodromy matrix: d/dy0 of the quadratures ∫F_T,
    #: ∫F_T sin mθ, ∫F_T cos mθ (m = 1…M), then ∫s sin θ, ∫s cos θ per harmonic signal
    sens: np.ndarray | None = None
    record: np.ndarray | None = None  # (L, n + 1, S + 5): states, p1, p2, V1, V2, F_T at θ_i
    grid: np.ndarray | None = None  # (L, G) the step sizes taken [rad]
    grid_n: np.ndarray | None = None  # (L,) how many


def cycle(
    y0: np.ndarray,
    X: np.ndarray,
    harmonics: int,
    system,
    *,
    rtol: float,
    atol_y: np.ndarray,
    atol_f: np.ndarray,
    h0: np.ndarray | None = None,
    jacobian: bool = False,
    n_samples: int = 0,
    max_steps: int | None = None,
    grid: np.ndarray | None = None,
    grid_n: np.ndarray | None = None,
    backend: str | None = None,
) -> CycleOut:
    """Integrate one cycle θ ∈ [0, 2π] from ``y0`` for each lane.

    Parameters
    ----------
    y0 : numpy.ndarray, shape (L, S)
        Start state per lane, in the layout's order (V [m^3], q_j [m^3/s], …).
    X : numpy.ndarray, shape (L,)
        Stroke amplitude per lane [m].
    harmonics : int
        Highest harmonic M of F_T to integrate.
    system : System
        The model's numbers at one frequency (:func:`~.model.system`), with its layout.
    rtol : float
        Relative tolerance of the step control [-].
    atol_y : numpy.ndarray, shape (L, S)
        Absolute tolerances of the states [their units].
    atol_f : numpy.ndarray, shape (L,)
        Absolute tolerance of the F_T quadratures [N rad].
    h0 : numpy.ndarray, shape (L,), optional
        First step [rad]; default 2π/256.
    jacobian : bool
        Also integrate the monodromy matrix.
    n_samples : int
        If > 0, steps land on θ_i = 2π i / n_samples and the states there are returned.
    max_steps : int, optional
        Steps (accepted + rejected) per lane before giving up (status 3); default the larger
        of 200 000 and twice :func:`step_budget` (which bounds the accepted steps alone).
    grid, grid_n : numpy.ndarray, optional
        A step grid of an earlier cycle (``out.grid``, ``out.grid_n``): replay those steps
        without step control (a smooth, deterministic one-cycle map for Newton's method; the
        largest normalized error estimate is returned in ``status[:, 3]``).  Default: adapt
        the steps and return their grid.
    backend : {"numba", "python"}, optional
        Default :func:`default_backend`.
    """
    backend = backend or default_backend()
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {BACKENDS}")
    if backend == "numba" and not HAVE_NUMBA:
        raise ImportError(f"numba is not available: {NUMBA_ERROR}")
    lay = system.layout
    fn = build(lay.key, backend).cycle_for(system.ic, harmonics)
    y0 = np.ascontiguousarray(y0, dtype=float)
    X = np.ascontiguousarray(X, dtype=float)
    L, S = y0.shape
    if S != lay.n_states:
        raise ValueError(f"y0 has {S} states, the layout {lay.n_states} ({lay.state_names})")
    NQ = lay.quad_layout(harmonics)["size"]
    h0 = np.full(L, FIRST_STEP) if h0 is None else np.ascontiguousarray(h0, float)
    replay = grid is not None
    if replay and n_samples > 0:
        raise ValueError("a replayed grid cannot also land on sample points")
    if replay:
        grid = np.ascontiguousarray(grid, float)
        grid_n = np.ascontiguousarray(grid_n, np.int64)
    else:
        budget = step_budget(system)
        grid = np.empty((L, budget))  # untouched beyond the steps taken (trimmed below)
        grid_n = np.zeros(L, np.int64)
    if max_steps is None:  # (a replay takes its grid's steps)
        max_steps = max(10 * MAX_GRID, 2 * (int(grid_n.max()) if replay else budget))
    n_rec = S + 5
    out = CycleOut(
        y_end=np.empty((L, S)),
        quad=np.empty((L, NQ)),
        extremes=np.empty((L, 2, 6 + len(lay.signals))),
        status=np.zeros((L, 4)),
        steps=np.zeros((L, 2)),
        h_next=np.empty(L),
        jac=np.empty((L, S, S)) if jacobian else np.empty((L, 1, 1)),
        sens=np.empty((L, 1 + 2 * harmonics + 2 * len(lay.signals), S))
        if jacobian
        else np.empty((L, 1, 1)),
        record=np.empty((L, n_samples + 1, n_rec)) if n_samples > 0 else np.empty((L, 1, 1)),
    )
    lanes = (y0, X, h0, np.ascontiguousarray(atol_y, float), np.ascontiguousarray(atol_f, float))
    ctrl, opts = cycle_settings(float(rtol), float(system.omega), int(harmonics), bool(jacobian),
                                int(n_samples), int(max_steps), replay)  # fmt: skip
    fn(lanes, ctrl, opts, (grid, grid_n), system.c, system.ic,
       (out.y_end, out.quad, out.extremes, out.status, out.jac, out.record, out.steps,
        out.h_next, out.sens))  # fmt: skip
    if not replay:  # keep only the steps taken (the budget can be millions of rows)
        grid = grid[:, : max(int(grid_n.max()), 1)].copy()
    out.grid, out.grid_n = grid, grid_n
    if not jacobian:
        out.jac = out.sens = None
    if n_samples <= 0:
        out.record = None
    return out
