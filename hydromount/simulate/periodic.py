"""The periodic steady state: Newton's method on the one-cycle map.

The steady state of x = X sin ωt is the fixed point y* = P(y*) of the map P that integrates one
cycle (θ from 0 to 2π) from the state y at θ = 0.  Each iteration integrates one cycle from y
with its monodromy matrix Φ = ∂P/∂y and takes the Newton step y ← y − (Φ − I)⁻¹ (P(y) − y)
(the plain step y ← P(y) when Newton's would leave the neighbourhood).  The cycle count is not
fixed: iteration stops when both

* the cycle-to-cycle change of F_T between the last two cycles, measured on its Fourier series
  up to the M-th harmonic, |ΔF_T0| + Σ_m |ΔF̂*_m|, relative to F̂_T1 (a bound on the largest
  change of the filtered F_T over the cycle), and
* the periodicity residual of the last cycle, max |P(y) − y| with V scaled by A_p X and the
  flows by A_p X ω,

are below ``tol``.  The integrator's own tolerance ``rtol`` sits well below ``tol``.

With ``reuse`` (the sweep) a lane may stop one cycle earlier, on the cycle *corrected* by
Newton's next step n: the cycles with the variational equations also integrate the
quadratures' sensitivities G = ∂(∫F_T, ∫F_T sin mθ, ∫F_T cos mθ, ∫q sin θ, …)/∂y0, so the
quadratures of the orbit that starts at y + n are, to first order, those of the cycle plus G n
(G, like Newton's matrix, is then improved by Broyden's rank-one update from each cycle's change
of state and of the quadratures: 2.71 → 2.64 cycles a point on the benchmark map).
Their error is estimated from the last step: the previous cycle's corrected quadratures
predicted this cycle's; what they missed by (the linearisation's remainder, in the norm of
the cycle-to-cycle change) times |n| / |n_prev| bounds the error of the new correction
(linear convergence; Newton's is faster).  The lane stops when that estimate is below ``tol``
and |n| ≤ STEP_TOL · tol (the outputs not corrected, the extremes and the energies, move by
that much); it then reports the corrected quadratures, the start y + n, and the estimate as
``delta_F``.  On the benchmark map this took 2.72 cycles a point instead of 4.13, at the same
accuracy against the tight reference (second pass, docs/performance.md).

The iteration runs per lane in one compiled call (:mod:`.periodic_kernel`); the lanes are
independent, so a sweep may split them over threads.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from . import kernel
from . import periodic_kernel as pk

__all__ = [
    "DEFAULT_RTOL",
    "DEFAULT_TOL",
    "PeriodicOut",
    "kernel_inputs",
    "periodic_states",
    "series",
]

#: Default relative tolerance of the Dormand–Prince step control (see docs/performance.md).
DEFAULT_RTOL = 1e-8
#: Default tolerance of the cycle-to-cycle change of F_T and of the periodicity residual.
DEFAULT_TOL = 1e-7
#: A replayed step grid whose largest error estimate exceeds this many tolerances is re-adapted.
REPLAY_ERROR = 4.0
#: Below this periodicity residual the next cycle skips the variational equations.
JACOBIAN_RESIDUAL = 1e-9
#: While the periodicity residual is above this, every cycle adapts its own step grid.
READAPT_RESIDUAL = 1e-3
#: (reuse) A cycle corrected by Newton's step is accepted only when that step, scaled, is at
#: most this many ``tol`` (the outputs not corrected, the extremes and the energies, move by it).
STEP_TOL = 100.0


def series(quad: np.ndarray, harmonics: int) -> np.ndarray:
    """Fourier series of F_T from the quadratures: (F_T0, a_1..a_M, b_1..b_M) with
    F_T ≈ F_T0 + Σ a_m sin mθ + b_m cos mθ (Eqs. 28–30: a_m = 2 P_m, b_m = 2 Q_m)."""
    q = np.atleast_2d(quad)
    out = np.empty((*q.shape[:-1], 1 + 2 * harmonics))
    out[..., 0] = q[..., 0] / (2.0 * np.pi)
    out[..., 1:] = q[..., 1 : 1 + 2 * harmonics] / np.pi
    return out


@dataclass
class PeriodicOut:
    """Per lane: the periodic start state, the last cycle's kernel output, convergence info."""

    y0: np.ndarray  # (L, S) state at θ = 0 of the last cycle
    quad: np.ndarray  # (L, NQ) the last cycle's quadratures
    extremes: np.ndarray  # (L, 2, 6 + NH) the last cycle's extremes
    cycles: np.ndarray  # (L,) cycles integrated
    delta_F: np.ndarray  # (L,) last cycle-to-cycle change of F_T (relative)
    residual: np.ndarray  # (L,) last periodicity residual (scaled)
    converged: np.ndarray  # (L,) bool
    steps: np.ndarray  # (L,) accepted steps of the last cycle
    h_next: np.ndarray  # (L,) next step proposal [rad]
    matrix: np.ndarray | None = None  # (L, S, S) Newton's last matrix Φ − I (scaled)
    #: (L, 2) right-hand-side evaluations over all cycles: without, and with the variational
    #: equations
    evaluations: np.ndarray | None = None

    @classmethod
    def empty(cls, lead: tuple, L: int, S: int, nq: int, n_signals: int) -> PeriodicOut:
        """The kernel's output arrays, each with the leading axes ``lead`` (``()``: one
        frequency; ``(n,)``: a run of n frequencies), before the kernel fills them."""
        return cls(
            y0=np.empty((*lead, L, S)), quad=np.empty((*lead, L, nq)),
            extremes=np.full((*lead, L, 2, 6 + n_signals), np.nan),
            cycles=np.zeros((*lead, L), np.int64), delta_F=np.full((*lead, L), np.inf),
            residual=np.full((*lead, L), np.inf), converged=np.zeros((*lead, L), bool),
            steps=np.zeros((*lead, L), np.int64), h_next=np.empty((*lead, L)),
            matrix=np.empty((*lead, L, S, S)), evaluations=np.zeros((*lead, L, 2), np.int64),
        )  # fmt: skip

    def at(self, k: int) -> PeriodicOut:
        """Frequency ``k`` of a run's outputs (views)."""
        return PeriodicOut(**{f.name: getattr(self, f.name)[k] for f in fields(self)})


def periodic_states(
    system,
    X: np.ndarray,
    y_guess: np.ndarray,
    *,
    harmonics: int,
    force_scale: np.ndarray,
    h0: np.ndarray | None = None,
    tol: float = DEFAULT_TOL,
    rtol: float = DEFAULT_RTOL,
    max_cycles: int = 60,
    backend: str | None = None,
    on_failure=None,
    matrix: np.ndarray | None = None,
    reuse: bool = False,
    compiled: bool = False,
) -> PeriodicOut:
    """Periodic steady states for the lanes ``X`` of one system (one frequency).

    Parameters
    ----------
    system : System
        The model at one frequency (:func:`~.model.system`), with its layout.
    X : numpy.ndarray, shape (L,)
        Amplitudes [m].
    y_guess : numpy.ndarray, shape (L, S)
        Start guesses (rest, or the periodic state at a neighbouring frequency).
    harmonics : int
        Harmonics of F_T to integrate.
    force_scale : numpy.ndarray, shape (L,)
        A scale of F_T's amplitude per lane (sets the quadratures' absolute tolerance) [N].
    h0 : numpy.ndarray, optional
        First step per lane [rad].
    tol, rtol, max_cycles
        Convergence tolerance, integrator tolerance, most cycles per lane.
    backend : str, optional
        Kernel backend.
    on_failure : callable(lane, status_row, X_lane, cycle)
        Called (and expected to raise) when a lane leaves a law's domain.
    matrix : numpy.ndarray, shape (L, S, S), optional
        Newton's matrix Φ − I (scaled) to start from, e.g. ``out.matrix`` of the neighbouring
        frequency (NaN rows: none); default: the monodromy matrix of the first cycle.
    reuse : bool, optional
        Keep Newton's matrix between cycles (see the notes; the sweep does).  Default: a
        monodromy matrix on every cycle until the residual is below 1e-9 (the steady state at
        one point, whose numbers are then those of the simulator before issue 8).
    compiled : bool, optional
        With numba, run the Newton iteration compiled (it then releases the GIL, and costs
        ~1 ms less per point, but ~4 s of CPU to compile once per machine) instead of
        interpreted around the compiled cycle; the numbers are the same.

    Notes
    -----
    With ``reuse``, Newton's matrix is the monodromy matrix of the variational equations only
    where it is needed: on the first cycle (unless ``matrix`` is given), and after a step that
    failed to reduce the residual.  Between those, the matrix is kept and improved by Broyden's
    rank-one update from each cycle's change of state and residual (and the quadratures'
    sensitivities from their change), so most cycles integrate the state and the quadratures
    alone, and a lane may stop on a cycle corrected by Newton's next step (the module notes).
    Carrying the matrix from one frequency to the next instead was measured slower: Broyden's
    updates from an old matrix converge linearly and cost more cycles than the one variational
    cycle saves.
    """
    X = np.ascontiguousarray(X, float)
    L, S = y_guess.shape
    lay = system.layout
    if S != lay.n_states:
        raise ValueError(f"y_guess has {S} states, the layout {lay.n_states} ({lay.state_names})")
    backend = backend or kernel.default_backend()
    if backend not in kernel.BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {kernel.BACKENDS}")
    if backend == "numba" and not kernel.HAVE_NUMBA:
        raise ImportError(f"numba is not available: {kernel.NUMBA_ERROR}")
    fn = kernel.build(lay.key, backend).periodic_for(system.ic, harmonics, compiled)
    scale, atol_y, atol_f, budget, max_steps = kernel_inputs(system, X, rtol, force_scale)
    h = np.full(L, kernel.FIRST_STEP) if h0 is None else np.array(h0, float)
    B = np.full((L, S, S), np.nan) if matrix is None else np.array(matrix, float)
    nq = lay.quad_layout(harmonics)["size"]
    out = PeriodicOut.empty((), L, S, nq, len(lay.signals))
    fail = np.zeros((L, 4))
    lanes = (np.ascontiguousarray(y_guess, float), X, h, scale, atol_y, atol_f, B)
    ctrl, opts = _settings(float(rtol), float(tol), float(system.omega), int(harmonics),
                           int(max_cycles), bool(reuse), int(budget), int(max_steps))  # fmt: skip
    fn(lanes, ctrl, opts, _sens_rows(lay, harmonics), system.c, system.ic, _outputs(out, fail))
    if on_failure is not None:
        for lane in np.flatnonzero(fail[:, 0] != 0):
            on_failure(int(lane), fail[lane], X[lane], int(fail[lane, 3]))
    return out


def kernel_inputs(system, X: np.ndarray, rtol: float, force_scale: np.ndarray) -> tuple:
    """What the Newton iteration is given for the lanes ``X`` of one system: the states'
    scales (L, S) (A_p X for V, A_p X ω for a flow, …), their absolute tolerances ``rtol`` ×
    scale, the F_T quadratures' (L,) ``rtol`` 2π × ``force_scale``, the cycle's step budget
    and its most steps."""
    scale = np.ascontiguousarray(system.scales(X), float)
    atol_f = np.ascontiguousarray(rtol * 2.0 * np.pi * np.asarray(force_scale, float))
    budget = kernel.step_budget(system)
    return scale, rtol * scale, atol_f, budget, max(10 * kernel.MAX_GRID, 2 * budget)


def _settings(rtol, tol, omega, harmonics, max_cycles, reuse, budget, max_steps) -> tuple:
    """The Newton iteration's settings as its kernel takes them (:mod:`.periodic_kernel`):
    ``ctrl`` (float64, by the ``NEWTON_*`` float indices) and ``opts`` (int64, by the integer
    ones), with this module's constants for the rest; ``rtol``, ``omega``, ``budget`` and
    ``max_steps`` may be arrays (one per frequency of a run), the settings then rows."""
    lead = np.broadcast(rtol, omega, budget, max_steps).shape
    ctrl = np.empty((*lead, pk.N_NEWTON_CTRL))
    ctrl[..., pk.NEWTON_RTOL], ctrl[..., pk.NEWTON_TOL], ctrl[..., pk.NEWTON_OMEGA] = (
        rtol, tol, omega)  # fmt: skip
    ctrl[..., pk.NEWTON_JAC_RESIDUAL] = JACOBIAN_RESIDUAL
    ctrl[..., pk.NEWTON_READAPT_RESIDUAL] = READAPT_RESIDUAL
    ctrl[..., pk.NEWTON_REPLAY_ERROR] = REPLAY_ERROR
    ctrl[..., pk.NEWTON_STEP_TOL] = STEP_TOL
    opts = np.empty((*lead, pk.N_NEWTON_OPTS), np.int64)
    opts[..., pk.NEWTON_M], opts[..., pk.NEWTON_MAX_CYCLES] = harmonics, max_cycles
    opts[..., pk.NEWTON_REUSE] = reuse
    opts[..., pk.NEWTON_BUDGET], opts[..., pk.NEWTON_MAX_STEPS] = budget, max_steps
    return ctrl, opts


def _outputs(out: PeriodicOut, fail: np.ndarray) -> tuple:
    """The Newton iteration's outputs in the order its kernel takes them (``fail``: the
    failing cycles' status rows)."""
    return (out.y0, out.quad, out.extremes, out.cycles, out.delta_F, out.residual,
            out.converged, out.steps, out.h_next, out.matrix, out.evaluations, fail)  # fmt: skip


def _sens_rows(lay, harmonics: int) -> np.ndarray:
    """The quadratures whose sensitivities the kernel integrates (:class:`.kernel.CycleOut`
    ``sens``): F_T's series, then each harmonic signal's sin and cos."""
    ql = lay.quad_layout(harmonics)
    rows = list(range(1 + 2 * harmonics))
    for name in lay.signals:
        rows += [ql[f"{name}_sin"], ql[f"{name}_cos"]]
    return np.array(rows, np.int64)
