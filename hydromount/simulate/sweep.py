"""Frequency–amplitude sweeps: K(ω, X), φ_K(ω, X) and the rest over a map (section 5.5).

All amplitudes of one frequency are integrated together (one compiled call per cycle), and
each frequency starts from the periodic states of the previous ones (continuation with a
polynomial predictor in frequency), so a point usually needs three or four cycles.
"""

from __future__ import annotations

import threading
import time
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..errors import RangeWarning
from ..params import MountParams
from . import kernel, periodic
from .assemble import layout as make_layout
from .cavitation import vapour_pressure
from .equilibrium import equilibrium
from .march import (  # noqa: F401 (the order: re-exported)
    PREDICTOR_ORDER,
    Grids,
    MapInputs,
    keep_worst,
    map_inputs,
    march,
    record,
    record_run,
)
from .march_kernel import predict_states
from .model import system
from .sweep_points import (
    STATUS_FAILED,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    compiled_pays,
    solve_points,
    sweep_threads,
    warn_status,
)
from .sweep_result import SweepResult, plot_sweeps

__all__ = [
    "STATUS_FAILED",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "SweepResult",
    "plot_sweeps",
    "sweep",
]


def _predict(f_prev, ys, f_next):
    """Lagrange extrapolation of the periodic states to ``f_next`` from the previous ones (the
    compiled runs' predictor, :func:`.march_kernel.predict_states`, run interpreted)."""
    if not ys:
        return None
    if len(f_prev) != len(ys):
        raise ValueError(f"{len(f_prev)} frequencies for {len(ys)} states: they zip one to one")
    out = np.empty_like(ys[-1])
    predict_states(np.asarray(f_prev, float), np.stack(ys), len(ys), float(f_next), out)
    return out


def _march(params, eq, f, X, lanes, g: Grids, solver, on_failure, stop, progress,
           packed: MapInputs | None = None) -> dict:  # fmt: skip
    """The continuation over the frequencies ``f`` for the amplitudes ``X[lanes]``: each
    frequency from the predicted states of the previous ones, its results into ``g``; stops
    early when ``stop`` is set; calls ``progress`` with the points done.  Returns the worst
    excess of each law's fitted range (key → (excess, message)).

    With the compiled Newton iteration (``packed``: the map's inputs, packed once by
    :func:`.march.map_inputs`), runs of up to :func:`march_run` frequencies go to one compiled
    call (:mod:`.march`; the same numbers, less Python under the GIL); a frequency where a
    lane fails is solved here, point by point (:func:`.solve_points`)."""
    worst: dict[str, tuple[float, str]] = {}
    ys: list[np.ndarray] = []
    h = None
    Xs = X[lanes]
    n = len(lanes)
    # packed once; each frequency re-packs k_r, b_r, ω only
    like = system(params, f[0], eq) if packed is None else packed.systems[0]
    share = None if packed is None else packed.share(lanes)  # (packed: the compiled iteration)
    i = 0
    run_length = march_run(n)
    try:
        while i < len(f) and not stop.is_set():
            if share is not None:
                end = min(i + run_length, len(f))
                j, run = march(params, eq, f, Xs, i, end, ys, h, share, solver)
                if j > i:
                    ys, h = record_run(params, g, i, lanes, run, j - i, ys, worst)
                    progress(n * (j - i))
                    i = j
                if j == end:
                    continue
            guess = _predict(f[max(i - len(ys), 0) : i], ys, f[i])
            parts = solve_points(params, eq, f[i], Xs, guess, h, on_failure, solver, like=like)
            ys, h = record(params, g, i, lanes, parts, guess, h, ys, worst)
            i += 1
            progress(n)
    except BaseException:
        stop.set()  # the other shares stop too
        raise
    return worst


#: Most points (frequencies × lanes) of one compiled call of :func:`.march.march`: Ctrl-C,
#: the other share's errors and the progress bar are seen between the calls (a call: 11–22 ms
#: of one core for code N, ~0.6 s with the decoupler); each call costs ~0.2 ms of Python under
#: the GIL, so a share of one amplitude runs its 50 frequencies in one call (10 frequencies a
#: call before: the two-thread map 75 → 70 ms, medians of 15 alternated).
MARCH_POINTS = 100


def march_run(lanes: int) -> int:
    """The frequencies of one compiled call for a share of ``lanes`` amplitudes (at least
    one; :data:`MARCH_POINTS` points)."""
    return max(1, MARCH_POINTS // max(1, int(lanes)))


#: With two threads or more, the amplitudes are dealt out to up to this many shares per
#: thread, which the threads take in turn (:func:`_deal`).
SHARES_PER_THREAD = 5


def _deal(X: np.ndarray, n_threads: int) -> list[np.ndarray]:
    """The shares of the amplitudes (lane indices) that the threads take in turn: all of them
    on one thread; with more, up to :data:`SHARES_PER_THREAD` shares per thread, the largest
    amplitudes (which cost the most) dealt out first, so that the shares the threads take last
    are small and the thread whose core is slower (a shared machine's) takes fewer."""
    if n_threads <= 1:
        return [np.arange(len(X))]
    n = min(len(X), SHARES_PER_THREAD * n_threads)
    order = np.argsort(-X, kind="stable")
    return [np.sort(order[k::n]) for k in range(n)]


def sweep(
    params: MountParams,
    frequencies_hz,
    amplitudes_m,
    *,
    progress: bool = False,
    harmonics: int = 5,
    tol: float = periodic.DEFAULT_TOL,
    rtol: float = periodic.DEFAULT_RTOL,
    max_cycles: int = 60,
    equilibrium_method: str = "paper",
    backend: str | None = None,
    on_failure: str = "flag",
    threads: int | None = None,
) -> SweepResult:
    """Steady states over a frequency × amplitude map.

    Parameters
    ----------
    params : MountParams
    frequencies_hz : array_like
        Frequencies [Hz]; the result holds them sorted ascending without repeats (the order
        of the continuation).
    amplitudes_m : array_like
        Amplitudes X [m].
    progress : bool, optional
        Show a tqdm progress bar on stderr (the CLI turns it on for a terminal only).
    harmonics, tol, rtol, max_cycles, equilibrium_method, backend
        As for :func:`~hydromount.simulate.steady_state`.
    on_failure : {"flag", "raise"}, optional
        A point whose integration fails (V2 leaves its domain, the step control gives up):
        ``"flag"`` (default) keeps the rest of the map and marks the point ``failed: …`` in
        ``status``; ``"raise"`` raises the :class:`DomainError` (what a fit wants).
    threads : int, optional
        Threads that take the shares of the amplitudes in turn (:func:`_deal`: up to
        :data:`SHARES_PER_THREAD` a thread), each share running the whole continuation
        (default: :func:`~.sweep_points.sweep_threads`, two for maps of 400 points or more on a
        machine with two cores); the numbers do not depend on it.

    Returns
    -------
    SweepResult

    Raises
    ------
    DomainError
        No static equilibrium; with ``on_failure="raise"``, a point's state leaves a law's
        domain (V2 ≤ 0).

    Warns
    -----
    RangeWarning
        Once per law whose fitted range the map leaves (with the worst point).
    ConvergenceWarning
        Once if points did not converge (how many, and the worst), once if points failed
        (how many, and the first reason).
    """
    f = np.sort(np.unique(np.asarray(frequencies_hz, float)))
    X = np.asarray(amplitudes_m, float).ravel()
    if f.size == 0 or X.size == 0 or not (np.isfinite(f).all() and np.isfinite(X).all()):
        raise ValueError("frequencies and amplitudes must be non-empty and finite")
    if not ((f > 0).all() and (X > 0).all()):
        raise ValueError("frequencies and amplitudes must be positive")
    if on_failure not in ("flag", "raise"):
        raise ValueError(f"on_failure must be 'flag' or 'raise', got {on_failure!r}")
    eq = equilibrium(params, equilibrium_method)
    nf, na, J = len(f), len(X), len(params.track)
    K = np.full((nf, na), np.nan)
    phi = np.full((nf, na), np.nan)
    f0 = np.full((nf, na), np.nan)
    Q = np.full((nf, na, J), np.nan, complex)
    pmin, pmax = np.full((nf, na), np.nan), np.full((nf, na), np.nan)
    conv = np.zeros((nf, na), bool)
    cyc = np.zeros((nf, na), int)
    dlt = np.full((nf, na), np.nan)
    steps = np.zeros((nf, na), int)
    status = np.full((nf, na), STATUS_OK, dtype=object)
    declared = make_layout(params).outputs_of("amplitude", "mean")
    outputs = {o.name: np.full((nf, na), np.nan) for o in declared}
    evals = np.zeros((nf, na, 2), np.int64)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=nf * na, unit="point", desc=f"sweep {params.name or ''}".strip(),
                   leave=False)  # fmt: skip
    n_threads = sweep_threads(threads, nf, na, backend or kernel.default_backend())
    grids = Grids(K, phi, f0, Q, pmin, pmax, conv, cyc, dlt, steps, status, outputs, evals)
    solver = dict(harmonics=harmonics, tol=tol, rtol=rtol, max_cycles=max_cycles, backend=backend,
                  reuse=True, compiled=compiled_pays(n_threads, nf, na))  # fmt: skip
    t0 = time.perf_counter()
    packed = None  # (the compiled Newton iteration: its inputs packed once for the map)
    if solver["compiled"] and (backend or kernel.default_backend()) == "numba":
        packed = map_inputs(params, eq, f, X, solver, system(params, f[0], eq))
    # the shares of amplitudes, each running the whole continuation on one thread; with two
    # threads or more, each thread takes the next share when it is done with one (the lanes
    # are independent, so the numbers are the serial ones)
    pending = list(_deal(X, n_threads))
    lock = threading.Lock()
    stop = threading.Event()

    def progressed(points: int) -> None:
        if bar is not None:
            with lock:
                bar.update(points)

    def work() -> list[dict]:
        done = []
        while not stop.is_set():
            with lock:
                if not pending:
                    break
                lanes = pending.pop(0)
            done.append(_march(params, eq, f, X, lanes, grids, solver, on_failure, stop,
                               progressed, packed))  # fmt: skip
        return done

    pool = ThreadPoolExecutor(n_threads - 1) if n_threads > 1 else None
    try:
        futures = [pool.submit(work) for _ in range(n_threads - 1)]
        found = work()
        for fut in futures:
            found += fut.result()
    finally:
        stop.set()  # (an error or Ctrl-C here: the other shares stop at their next frequency)
        if pool is not None:
            pool.shutdown(wait=True)
        if bar is not None:
            bar.close()
    worst: dict[str, tuple[float, str]] = {}
    for share_worst in found:
        keep_worst(worst, ((key, *got) for key, got in share_worst.items()))
    seconds = time.perf_counter() - t0
    for key, (_excess, message) in worst.items():
        warnings.warn(f"{message} (worst point of the sweep; {key})", RangeWarning, stacklevel=2)
    result = SweepResult(
        params.name, f, X, K, phi, f0, Q, pmin, pmax, conv, cyc, dlt, steps, tol, seconds, eq,
        status=status, outputs=outputs, declared=declared, evaluations=evals, threads=n_threads,
        vapour_pressure_pa=vapour_pressure(params),
    )  # fmt: skip
    warn_status(result)
    return result
