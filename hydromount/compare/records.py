"""One record, measured or predicted, reduced to its settled whole cycles.

:func:`analyse_record` checks a :class:`~hydromount.datasets.timehistory.TimeHistory`, fits the
sine of x(t) (:mod:`.sine`), cuts the record into whole cycles counted back from its end, keeps
the trailing cycles that are settled, and computes on them what the scores need: the harmonics
of F_T against x (Eqs. 27–34), the loop area and the energy-based loss angle.

Settledness test
----------------
Each whole cycle j gets the complex amplitudes c_j = (F̂_m e^{jφ_m}, m = 1..M) of F_T against
x (and F_T0 too when the mean is kept), and x̂_j, the complex first harmonic of x.  With the
last cycle as reference, cycle j is settled when

    ‖c_j − c_last‖ / ‖c_last‖ ≤ max(tol, 3 σ_F √(8M/N) / ‖c_last‖)  and
    |x̂_j − x̂_last| / |x̂_last| ≤ max(tol, 3 σ_x √(8/N) / |x̂_last|),

where σ_F, σ_x are the rms residuals of the last cycle's harmonic fit and N its samples:
3σ√(8M/N) is three standard deviations of the difference of two cycles' coefficient vectors under
white noise alone (each sine or cosine coefficient has variance 2σ²/N), so noise is not read as a
transient.  The settled cycles are the unbroken run of settled cycles that ends the record (at
least the last cycle).  Default tol = 1 %: a decaying transient then biases K by well under 1 %.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..datasets.timehistory import TimeHistory
from ..errors import InputError, MetadataWarning
from ..plausibility import check_record
from ..simulate.fourier import Harmonics, fourier_filter
from .loops import energy_loss_angle, loop_area
from .sine import SineFit, fit_sine

__all__ = [
    "AMPLITUDE_TOLERANCE",
    "FREQUENCY_TOLERANCE",
    "GAP_INTERVALS",
    "SETTLE_TOLERANCE",
    "SINE_RESIDUAL_LIMIT",
    "RecordAnalysis",
    "analyse_record",
    "find_gaps",
]

#: Largest relative cycle-to-cycle change of the harmonics counted as settled [-].
SETTLE_TOLERANCE = 0.01
#: Largest rms(x − sine fit)/(X/√2) accepted as "x is sinusoidal" [-].  A triangle wave leaves
#: 12 %, a servo rig's displacement typically under 2 % with sensor noise: 5 % separates them,
#: and at 5 % distortion the harmonics of x still move F̂_T1 by well under 1 %.
SINE_RESIDUAL_LIMIT = 0.05
#: Largest relative difference between the fitted and the metadata frequency [-].
FREQUENCY_TOLERANCE = 0.02
#: Largest relative difference between the fitted and the metadata amplitude before a warning.
AMPLITUDE_TOLERANCE = 0.02
#: Longest sample interval, in median intervals, of an evenly sampled record (one missing row
#: makes 2; a dropout of a few ms at 2 kHz makes dozens).  Shorter than half an interval is
#: uneven too.  (The 1e-3 absorbs the rounding of t written with 10 digits.)
GAP_INTERVALS = 2.0
_NOISE_SIGMAS = 3.0


@dataclass
class RecordAnalysis:
    """A record reduced to its settled whole cycles (SI).

    Attributes
    ----------
    role : str
        ``measured`` or ``predicted``.
    label : str
        The file it came from, or ``<measured record>`` for one built in memory.
    history : TimeHistory
        The record as read.
    sine : SineFit
        The sine fit of x on the settled window.
    t, x, F_T : numpy.ndarray
        Samples of the settled window [s], [m], [N]; F_T without its mean unless kept.
    p1 : numpy.ndarray or None
        Upper-chamber pressure in the window, absolute [Pa].
    F_T_mean_n : float
        The mean F_T0 of the window (Eq. 28), removed from ``F_T`` unless ``keep_mean`` [N].
    window_s : tuple of float
        Start and end of the settled window [s].
    cycles_in_record : float
        Length of the record in cycles (N samples cover N sample intervals) [-].
    cycles_used : int
        Whole settled cycles in the window [-].
    cycle_changes : numpy.ndarray
        Relative change of each whole cycle's F_T harmonics against the last (oldest first) [-].
    harmonics : Harmonics
        Mean and harmonics of ``F_T`` against x (Eqs. 27–32) [N], [rad].
    keep_mean : bool
        Whether the mean of F_T was kept.
    """

    role: str
    label: str
    history: TimeHistory
    sine: SineFit
    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    p1: np.ndarray | None
    F_T_mean_n: float
    window_s: tuple[float, float]
    cycles_in_record: float
    cycles_used: int
    cycle_changes: np.ndarray
    harmonics: Harmonics
    keep_mean: bool
    gaps: list[dict] = field(default_factory=list)

    @property
    def K_n_per_m(self) -> float:
        """Dynamic stiffness K = F̂_T1 / X (Eq. 34) [N/m]."""
        return float(self.harmonics.amplitude[0] / self.sine.amplitude_m)

    @property
    def phi_rad(self) -> float:
        """Loss angle φ_K = φ_1, the phase lead of F̂_T1 over x (Eq. 34) [rad]."""
        return float(self.harmonics.phase[0])

    @property
    def loop_area_j(self) -> float:
        """Loop area per cycle W = ∮ F_T dx, from the samples, polygon bias removed [J]."""
        step = self.sine.omega * float(np.median(np.diff(self.t)))
        return loop_area(self.x, self.F_T, self.cycles_used, step)

    @property
    def loss_angle_energy_rad(self) -> float:
        """asin(W / (π F̂_T1 X)), the loss angle the loop area gives [rad]."""
        return energy_loss_angle(
            self.loop_area_j, float(self.harmonics.amplitude[0]), self.sine.amplitude_m
        )

    @property
    def p1_min_pa(self) -> float | None:
        """Lowest p1 in the window, absolute [Pa] (noise biases it low by ~2–3 σ)."""
        return None if self.p1 is None else float(np.min(self.p1))


def _cycle_fit(basis: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Least-squares coefficients of y on one cycle's Fourier basis.

    Over a whole cycle the columns 1, sin mωt, cos mωt are near-orthogonal (κ(BᵀB) ≈ 2), so the
    normal equations lose nothing against ``lstsq``, and ``einsum`` + an (2M+1)² solve cost
    ~30 µs where ``lstsq`` costs ms per call through a multithreaded BLAS on a busy machine.
    """
    return np.linalg.solve(np.einsum("ni,nj->ij", basis, basis), np.einsum("ni,n->i", basis, y))


def _cycle_vectors(t, x, F, sine: SineFit, harmonics: int, keep_mean: bool):
    """Harmonic vector, x first harmonic and residual rms of F and x for one cycle.

    The same least-squares filter as :func:`~hydromount.simulate.fourier.fourier_filter`.
    """
    m = np.arange(1, harmonics + 1)
    arg = np.outer(sine.omega * (t - sine.t0_s), m)
    basis = np.column_stack([np.ones_like(t), np.sin(arg), np.cos(arg)])
    cf = _cycle_fit(basis, F)
    cx = _cycle_fit(basis[:, [0, 1, harmonics + 1]], x)
    a, b = cf[1 : harmonics + 1], cf[harmonics + 1 :]
    c = np.hypot(a, b) * np.exp(1j * np.arctan2(b, a))
    if keep_mean:
        c = np.concatenate([[cf[0]], c])
    sig_f = float(np.sqrt(np.mean((F - basis @ cf) ** 2)))
    sig_x = float(np.sqrt(np.mean((x - basis[:, [0, 1, harmonics + 1]] @ cx) ** 2)))
    x1 = complex(np.hypot(cx[1], cx[2]) * np.exp(1j * np.arctan2(cx[2], cx[1])))
    return c, x1, sig_f, sig_x


def _settled_from(vectors, n_samples: int, harmonics: int, tol: float) -> tuple[int, np.ndarray]:
    """Index of the first cycle of the trailing settled run, and every cycle's change."""
    c_ref, x_ref, sig_f, sig_x = vectors[-1]
    norm_c = float(np.linalg.norm(c_ref)) or 1.0
    norm_x = abs(x_ref) or 1.0
    lim_f = max(tol, _NOISE_SIGMAS * sig_f * math.sqrt(8 * harmonics / n_samples) / norm_c)
    lim_x = max(tol, _NOISE_SIGMAS * sig_x * math.sqrt(8 / n_samples) / norm_x)
    changes = np.array([float(np.linalg.norm(v[0] - c_ref)) / norm_c for v in vectors])
    x_changes = np.array([abs(v[1] - x_ref) / norm_x for v in vectors])
    first = len(vectors) - 1
    while first > 0 and changes[first - 1] <= lim_f and x_changes[first - 1] <= lim_x:
        first -= 1
    return first, changes


def _check_arrays(th: TimeHistory, label: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.asarray(th.t, dtype=float)
    x = np.asarray(th.x, dtype=float)
    F = np.asarray(th.F_T, dtype=float)
    if not (t.shape == x.shape == F.shape) or t.ndim != 1:
        raise InputError("t, x and F_T must be 1-D arrays of one length", file=label)
    for name, v in (("t", t), ("x", x), ("F_T", F)):
        if not np.all(np.isfinite(v)):
            raise InputError("has non-finite values", file=label, column=name)
    if len(t) < 4 or np.any(np.diff(t) <= 0):
        raise InputError("needs at least 4 samples at increasing times", file=label, column="t")
    check_record(t, x, F, label, th.p1, th.frequency_hz, th.amplitude_m)
    return t, x, F


def find_gaps(t: np.ndarray) -> list[dict]:
    """Sample intervals that break even sampling: longer than ``GAP_INTERVALS`` median
    intervals (a gap: dropped rows, a dropout) or shorter than half of one (uneven).

    Returns ``[{"t_s", "interval_s", "intervals", "index"}, ...]`` (``index`` of the sample
    after the interval, 0-based).
    """
    dt = np.diff(t)
    med = float(np.median(dt))
    with np.errstate(over="ignore"):  # an absurd interval is a gap like any other
        bad = np.flatnonzero((dt > GAP_INTERVALS * (1 + 1e-3) * med) | (dt < 0.5 * med))
    return [
        {"t_s": float(t[i]), "interval_s": float(dt[i]), "intervals": float(dt[i] / med),
         "index": int(i + 1)}
        for i in bad
    ]  # fmt: skip


def _gap_text(gaps: list[dict], label: str) -> str:
    g = max(gaps, key=lambda g: abs(np.log(g["intervals"])))
    kind = "a gap" if g["intervals"] > 1 else "uneven sampling"
    return (
        f"{len(gaps)} irregular sample interval(s); the worst is {kind} of "
        f"{g['interval_s'] * 1e3:.4g} ms ({g['intervals']:.3g} median intervals) after "
        f"t = {g['t_s']:.6g} s"
    )


def _check_cycles(cycles: float, f: float, what: str, label: str) -> None:
    if cycles < 1.0:
        raise InputError(
            f"the record covers {cycles:.2f} cycles at the {what} frequency {f:.6g} Hz; "
            "at least one whole cycle is needed",
            file=label,
        )


def analyse_record(
    th: TimeHistory,
    role: str,
    *,
    keep_mean: bool = False,
    harmonics: int = 5,
    settle_tolerance: float = SETTLE_TOLERANCE,
    label: str | None = None,
    allow_gaps: bool = False,
) -> RecordAnalysis:
    """Reduce a record to its settled whole cycles, checking it on the way.

    Parameters
    ----------
    th : TimeHistory
        The record.
    role : str
        ``measured`` or ``predicted`` (names the record in errors made in memory).
    keep_mean : bool, optional
        Keep the mean of F_T (default: remove it, as a piezoelectric transducer sees no DC).
    harmonics : int, optional
        Highest harmonic M of F_T to resolve, default 5.
    settle_tolerance : float, optional
        tol of the settledness test (module docstring), default 0.01 [-].
    label : str, optional
        How errors name the record (default: its file, else ``<ROLE record>``).
    allow_gaps : bool, optional
        Analyse a record with gaps or uneven sampling (``find_gaps``) instead of refusing it;
        the gaps are listed in ``gaps`` and the scores.

    Returns
    -------
    RecordAnalysis

    Raises
    ------
    InputError
        Naming the file: a record under one cycle, too few samples per cycle for M harmonics,
        x not sinusoidal (sine-fit residual over ``SINE_RESIDUAL_LIMIT``), or a fitted frequency
        more than ``FREQUENCY_TOLERANCE`` from the metadata frequency, gaps or uneven
        sampling (unless ``allow_gaps``).

    Warns
    -----
    MetadataWarning
        The fitted amplitude differs from the metadata amplitude by more than
        ``AMPLITUDE_TOLERANCE``.
    """
    label = label or th.path or f"<{role} record>"
    t, x, F = _check_arrays(th, label)
    gaps = find_gaps(t)
    if gaps and not allow_gaps:
        raise InputError(
            _gap_text(gaps, label) + ": the scores assume an evenly sampled record (a gap "
            "changes the loop area and the harmonics); pass --allow-gaps (allow_gaps=True) to "
            "compare anyway, with the gaps reported",
            file=label,
            column="t",
        )
    f_meta = th.frequency_hz
    dt = float(np.median(np.diff(t)))
    span = t[-1] - t[0] + dt
    _check_cycles(span * f_meta, f_meta, "metadata", label)
    first_fit = fit_sine(t, x, f_meta)
    _check_cycles(span * first_fit.frequency_hz, first_fit.frequency_hz, "fitted", label)
    period = 1.0 / first_fit.frequency_hz
    if period / dt < 2 * harmonics + 2:
        raise InputError(
            f"{period / dt:.1f} samples per cycle cannot resolve {harmonics} harmonics "
            f"(needs more than {2 * harmonics + 2})",
            file=label,
        )
    n_whole = math.floor(span / period + 1e-9)
    t_end = t[-1] + dt / 2.0
    bounds = t_end - period * np.arange(n_whole, -1, -1)
    # t is increasing: cycle j is the slice [edges[j], edges[j + 1]) (no mask per cycle)
    edges = np.searchsorted(t, bounds, side="left")
    vectors = [
        _cycle_vectors(t[lo:hi], x[lo:hi], F[lo:hi], first_fit, harmonics, keep_mean)
        for lo, hi in itertools.pairwise(edges)
    ]
    first, changes = _settled_from(vectors, int(edges[-1] - edges[-2]), harmonics, settle_tolerance)
    win = slice(int(edges[first]), int(np.searchsorted(t, t_end, side="left")))
    sine = fit_sine(t[win], x[win], first_fit.frequency_hz)
    if not sine.relative_residual <= SINE_RESIDUAL_LIMIT:  # also catches a flat x (inf)
        raise InputError(
            f"x is not sinusoidal: the sine fit leaves {100 * sine.relative_residual:.1f} % "
            f"rms residual (limit {100 * SINE_RESIDUAL_LIMIT:.0f} % of X/√2)",
            file=label,
            column="x",
        )
    if abs(sine.frequency_hz - f_meta) > FREQUENCY_TOLERANCE * f_meta:
        raise InputError(
            f"x oscillates at {sine.frequency_hz:.6g} Hz but the metadata says "
            f"{f_meta:.6g} Hz ({100 * (sine.frequency_hz / f_meta - 1):+.1f} %, limit "
            f"±{100 * FREQUENCY_TOLERANCE:.0f} %)",
            file=label,
        )
    a_meta = th.amplitude_m
    if a_meta > 0 and abs(sine.amplitude_m - a_meta) > AMPLITUDE_TOLERANCE * a_meta:
        warnings.warn(
            f"{label}: x has amplitude {sine.amplitude_m * 1e3:.4g} mm but the metadata says "
            f"{a_meta * 1e3:.4g} mm ({100 * (sine.amplitude_m / a_meta - 1):+.1f} %, more than "
            f"±{100 * AMPLITUDE_TOLERANCE:.0f} %); the scores use the fitted amplitude",
            MetadataWarning,
            stacklevel=3,
        )
    tw, xw, Fw = t[win], x[win], F[win]
    full = fourier_filter(tw, Fw, sine.frequency_hz, harmonics, sine.t0_s)
    mean = full.mean
    if not keep_mean:
        Fw = Fw - mean
    p1 = th.p1
    return RecordAnalysis(
        role=role,
        label=label,
        history=th,
        sine=sine,
        t=tw,
        x=xw,
        F_T=Fw,
        p1=None if p1 is None else np.asarray(p1, dtype=float)[win],
        F_T_mean_n=float(mean),
        window_s=(float(bounds[first]), float(t_end)),
        cycles_in_record=float(span * sine.frequency_hz),
        cycles_used=n_whole - first,
        cycle_changes=changes,
        # removing the mean changes only the constant term of the least-squares filter
        harmonics=full if keep_mean else replace(full, mean=0.0),
        keep_mean=keep_mean,
        gaps=gaps,
    )
