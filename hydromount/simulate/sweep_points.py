"""One frequency's sweep points, each on its own when one fails; the status of each point.

:func:`~hydromount.simulate.sweep` integrates all amplitudes of a frequency together; when that
fails (a state leaves a law's domain, the step control gives up) :func:`solve_points` runs each
amplitude alone, so that one point cannot take the map with it ("sweep never loses a
map to one point").  :func:`warn_status` says what did not converge or failed.
"""

from __future__ import annotations

import os
import warnings

import numpy as np

from ..errors import ConvergenceWarning, DomainError
from .solve import solve_frequency
from .steady import frequency_rtol

__all__ = [
    "STATUS_FAILED",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "compiled_pays",
    "solve_points",
    "sweep_threads",
    "warn_status",
]

#: The ``status`` of a sweep point (docs/formats.md, "sweep"): met the tolerance; integrated
#: but did not meet it in ``max_cycles`` (K and φ_K are those of the last cycle); no result,
#: followed by the reason (``failed: the lower chamber law ... V2 = -0.3 cc ...``; K, φ_K NaN).
STATUS_OK, STATUS_NOT_CONVERGED, STATUS_FAILED = "ok", "not-converged", "failed"


def solve_points(params, eq, frequency_hz, X, guess, h, on_failure, solver, *, like=None):
    """One frequency's points: ``[(lanes, solution or None, reason), ...]``.

    All amplitudes are integrated together; if that fails, each alone (from the predicted
    start, then from rest), so that one point that leaves a law's domain does not take the
    others with it, and a bad extrapolated start does not fail a point that has a solution.
    ``like``: the system packed at another frequency (:func:`~.model.system`).
    """
    lanes = np.arange(len(X))
    if len(X) > 1:
        try:
            sol = solve_frequency(params, eq, frequency_hz, X, y_guess=guess, h0=h, like=like,
                                  **_at(solver, frequency_hz))  # fmt: skip
            return [(lanes, sol, None)]
        except _POINT_ERRORS:
            if on_failure == "raise":
                raise
    out = []
    for j in lanes:
        one = slice(j, j + 1)
        # from the continuation's start, then (if that fails) from rest, as the first
        # frequency starts: an extrapolated start can itself leave a law's domain
        starts = [None] if guess is None else [guess[one], None]
        for k, y0 in enumerate(starts):
            try:
                sol = solve_frequency(
                    params, eq, frequency_hz, X[one], y_guess=y0,
                    h0=None if h is None or y0 is None else h[one], like=like,
                    **_at(solver, frequency_hz),
                )  # fmt: skip
                out.append((lanes[one], sol, None))
                break
            except _POINT_ERRORS as exc:
                if on_failure == "raise":
                    raise
                if k == len(starts) - 1:
                    text = (str(exc) if isinstance(exc, DomainError)
                            else f"{type(exc).__name__}: {exc}")  # fmt: skip
                    out.append((lanes[one], None, " ".join(text.split())))
    return out


#: The smallest map whose Newton iteration runs compiled (:func:`compiled_pays`), and that
#: :func:`sweep_threads` then deals out to two threads by default: below it the iteration runs
#: interpreted around the compiled cycle (~0.4 ms more per point; no compile), above it the
#: compiled iteration (~4 s of CPU to compile once per machine, then cached) releases the GIL
#: (docs/performance.md, "Both cores").
COMPILED_MIN_POINTS = 400


def compiled_pays(threads: int, n_frequencies: int, n_amplitudes: int) -> bool:
    """Whether a sweep runs its Newton iteration compiled: on more than one thread (only the
    compiled iteration releases the GIL), or for maps of :data:`COMPILED_MIN_POINTS` points or
    more.  The numbers do not depend on it."""
    return threads > 1 or n_frequencies * n_amplitudes >= COMPILED_MIN_POINTS


def sweep_threads(threads: int | None, n_frequencies: int, n_amplitudes: int, backend: str) -> int:
    """How many threads a sweep deals its amplitudes out to (each share runs the whole
    continuation over the frequencies on its own thread).

    ``threads`` if given, else the ``HYDROMOUNT_THREADS`` environment variable, else 2 on a
    machine with two cores or more for maps of at least two amplitudes and
    :data:`COMPILED_MIN_POINTS` points; smaller maps stay serial.  Never more than the
    amplitudes; 1 with the interpreted backend (only numba's compiled code releases the GIL).
    The numbers do not depend on it, only the wall time.
    """
    if threads is None:
        env = os.environ.get("HYDROMOUNT_THREADS", "").strip()
        if env:
            try:
                threads = int(env)
            except ValueError:
                raise ValueError(f"HYDROMOUNT_THREADS must be an integer, got {env!r}") from None
    if threads is None:
        points = n_frequencies * n_amplitudes
        big = n_amplitudes >= 2 and points >= COMPILED_MIN_POINTS
        threads = 2 if big and (os.cpu_count() or 1) >= 2 else 1
    if threads < 1:
        raise ValueError(f"threads must be at least 1, got {threads}")
    return 1 if backend == "python" else min(int(threads), n_amplitudes)


def _at(solver: dict, frequency_hz: float) -> dict:
    """The solver options at one frequency (rtol tied to it, :func:`.steady.frequency_rtol`)."""
    return {**solver, "rtol": frequency_rtol(solver["rtol"], frequency_hz)}


#: What one point's integration can raise without the rest of the map being wrong.
_POINT_ERRORS = (DomainError, ArithmeticError, ValueError, np.linalg.LinAlgError)


def warn_status(result) -> None:
    """ConvergenceWarnings for the points that did not converge and those that failed."""
    st = result.status
    bad = (st == STATUS_NOT_CONVERGED) & np.isfinite(result.delta_F)
    n_nc = int((st == STATUS_NOT_CONVERGED).sum())
    if n_nc:
        where = ""
        if bad.any():
            i, j = np.unravel_index(np.argmax(np.where(bad, result.delta_F, -np.inf)), st.shape)
            where = (
                f"; worst at f = {result.frequencies_hz[i]:g} Hz, X = "
                f"{result.amplitudes_m[j] * 1e3:g} mm (cycle-to-cycle change of F_T "
                f"{result.delta_F[i, j]:.1e} after {result.cycles[i, j]} cycles)"
            )
        warnings.warn(
            f"{n_nc} of {st.size} sweep points did not converge to tol {result.tol:.0e}{where}; "
            "their status is 'not-converged'",
            ConvergenceWarning,
            stacklevel=3,
        )
    failed = result.failed
    if failed.any():
        i, j = np.argwhere(failed)[0]
        warnings.warn(
            f"{int(failed.sum())} of {st.size} sweep points failed (K and phi_K left empty); "
            f"the first, f = {result.frequencies_hz[i]:g} Hz, X = "
            f"{result.amplitudes_m[j] * 1e3:g} mm: {str(st[i, j])[len(STATUS_FAILED) + 2 :]}",
            ConvergenceWarning,
            stacklevel=3,
        )
