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
from dataclasses import dataclass, field

import numpy as np

from ..datasets.sweepfile import write_sweep
from ..errors import RangeWarning
from ..params import MountParams
from . import kernel, periodic
from .cavitation import cavitates, vapour_pressure
from .equilibrium import Equilibrium, equilibrium
from .march import PREDICTOR_ORDER, Grids, march, record  # noqa: F401 (the order: re-exported)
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

__all__ = [
    "STATUS_FAILED",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "SweepResult",
    "plot_sweeps",
    "sweep",
]


@dataclass
class SweepResult:
    """A sweep's results in SI, as grids over (frequency, amplitude).

    Attributes
    ----------
    params_name : str or None
    frequencies_hz : numpy.ndarray, shape (nf,)  [Hz], ascending
    amplitudes_m : numpy.ndarray, shape (na,)  [m]
    K, phi_K, F_T0, p1_min, p1_max : numpy.ndarray, shape (nf, na)
        [N/m], [rad], [N], [Pa], [Pa]
    Q : numpy.ndarray of complex, shape (nf, na, J)
        Q_j* = q̂_j / (jωX) [m^2]
    converged, cycles, delta_F, steps : numpy.ndarray, shape (nf, na)
        Convergence per point: met ``tol``, cycles integrated, last cycle-to-cycle change of
        F_T, accepted steps of the last cycle.
    status : numpy.ndarray of str, shape (nf, na)
        ``ok``, ``not-converged`` or ``failed: <reason>`` per point (a failed point's K, φ_K,
        F_T0, Q, p1 are NaN).
    tol : float
    seconds : float
        Wall time of the sweep [s].
    vapour_pressure_pa : float
        The cavitation threshold [Pa] (:mod:`.cavitation`; set it to change the check).
    """

    params_name: str | None
    frequencies_hz: np.ndarray
    amplitudes_m: np.ndarray
    K: np.ndarray
    phi_K: np.ndarray
    F_T0: np.ndarray
    Q: np.ndarray
    p1_min: np.ndarray
    p1_max: np.ndarray
    converged: np.ndarray
    cycles: np.ndarray
    delta_F: np.ndarray
    steps: np.ndarray
    tol: float
    seconds: float
    equilibrium: Equilibrium | None = None
    metadata: dict = field(default_factory=dict)
    status: np.ndarray | None = None
    gas_mean: np.ndarray | None = None  # (nf, na) the gas model's mean free air [m^3]
    vapour_pressure_pa: float = field(default_factory=vapour_pressure)
    X_d: np.ndarray | None = None  # (nf, na) the decoupler plate's first harmonic [m]
    evaluations: np.ndarray | None = None  # (nf, na, 2) rhs evaluations: plain, variational
    threads: int = 1  # threads the amplitudes were dealt out to (sweep_points.sweep_threads)

    def __post_init__(self) -> None:
        if self.status is None:
            self.status = np.where(self.converged, STATUS_OK, STATUS_NOT_CONVERGED).astype(object)

    @property
    def cavitation(self) -> np.ndarray:
        """(nf, na) True where p1 reaches the vapour pressure (:func:`.cavitation.cavitates`)."""
        return cavitates(self.p1_min, self.vapour_pressure_pa)

    def status_counts(self) -> dict[str, int]:
        """How many points are ``ok``, ``not-converged`` and ``failed``."""
        kinds = [str(v).split(":")[0] for v in self.status.ravel()]
        return {k: kinds.count(k) for k in (STATUS_OK, STATUS_NOT_CONVERGED, STATUS_FAILED)}

    @property
    def values(self) -> dict[str, np.ndarray]:
        """The sweep table in SI, one row per point (frequency-major), keyed by SWEEP_COLUMNS."""
        nf, na = self.K.shape
        f = np.repeat(self.frequencies_hz, na)
        x = np.tile(self.amplitudes_m, nf)
        J = self.Q.shape[2]
        q1 = self.Q[:, :, 0].ravel()
        q2 = self.Q[:, :, 1].ravel() if J > 1 else np.zeros_like(q1)
        out = {
            "frequency": f,
            "amplitude": x,
            "K": self.K.ravel(),
            "phi_K": self.phi_K.ravel(),
            "F_T0": self.F_T0.ravel(),
            "Q_i1": np.abs(q1),
            "phi_qi1": np.angle(q1),
            "Q_i2": np.abs(q2),
            "phi_qi2": np.angle(q2),
            "p1_min": self.p1_min.ravel(),
            "p1_max": self.p1_max.ravel(),
        }
        if self.X_d is not None:
            out["X_d"] = self.X_d.ravel()
        if self.gas_mean is not None:
            out["gas_mean"] = self.gas_mean.ravel()
        return out

    def to_csv(self, path):
        """Write the ``sweep`` CSV (docs/formats.md) with provenance metadata; returns the path."""
        meta = {"source": "predicted", "generator": "hydromount sweep"}
        if self.params_name:
            meta["params"] = self.params_name
        meta["tol"] = f"{self.tol:g}"
        meta["converged"] = f"{int(self.converged.sum())} of {self.converged.size} points"
        meta["status"] = ", ".join(f"{n} {k}" for k, n in self.status_counts().items())
        meta["vapour_pressure"] = f"{self.vapour_pressure_pa / 1e3:g} kPa"
        meta["cavitation"] = f"{int(self.cavitation.sum())} of {self.cavitation.size} points"
        meta.update(self.metadata)
        extra = [("cavitation", "-", 1.0, self.cavitation.ravel())]  # 1: p1 ≤ p_v
        return write_sweep(path, self.values, meta, extra, status=list(self.status.ravel()))

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            params=self.params_name,
            frequencies=len(self.frequencies_hz),
            amplitudes_mm=tuple(float(a) * 1e3 for a in self.amplitudes_m),
            converged=f"{int(self.converged.sum())} of {self.converged.size}",
        )

    def to_pandas(self):
        """One row per point, the ``sweep`` CSV's columns (``K [N/mm]``, ``phi_K [deg]``, ...)."""
        from .._frames import frame
        from ..datasets.sweepfile import SWEEP_COLUMNS

        values = self.values
        return frame({f"{n} [{u}]": values[n] * s for n, u, _q, s in SWEEP_COLUMNS if n in values})

    def to_dict(self) -> dict:
        """Summary numbers for ``--json``."""
        i, j = _argmax(self.phi_K)
        return {
            "params": self.params_name,
            "points": int(self.K.size),
            "frequencies_Hz": [float(self.frequencies_hz[0]), float(self.frequencies_hz[-1]),
                               len(self.frequencies_hz)],
            "amplitudes_mm": [float(self.amplitudes_m[0] * 1e3), float(self.amplitudes_m[-1] * 1e3),
                              len(self.amplitudes_m)],
            "converged_points": int(self.converged.sum()),
            "status": self.status_counts(),
            "cavitation_points": int(self.cavitation.sum()),
            "vapour_pressure_kPa": self.vapour_pressure_pa / 1e3,
            "failed": [
                {"frequency_Hz": float(self.frequencies_hz[i]),
                 "amplitude_mm": float(self.amplitudes_m[j] * 1e3),
                 "status": str(self.status[i, j])}
                for i, j in zip(*np.nonzero(self.failed), strict=True)
            ],
            "max_delta_F": _finite_max(self.delta_F),
            "tol": self.tol,
            "peak_phi_K_deg": _finite_max(np.degrees(self.phi_K)),
            "peak_phi_K_frequency_Hz": float(self.frequencies_hz[i]),
            "peak_phi_K_amplitude_mm": float(self.amplitudes_m[j] * 1e3),
            "seconds": self.seconds,
        }  # fmt: skip

    @property
    def failed(self) -> np.ndarray:
        """(nf, na) bool: points without a result (status ``failed: …``)."""
        return np.array([str(v).startswith(STATUS_FAILED) for v in self.status.ravel()]).reshape(
            self.status.shape
        )

    def peak_loss_angle(self, amplitude_index: int = -1) -> tuple[float, float]:
        """(f̂_φ [Hz], φ̂_K [rad]) of one amplitude's curve: the peak loss angle and where."""
        col = self.phi_K[:, amplitude_index]
        i = int(np.nanargmax(col)) if np.isfinite(col).any() else 0
        return float(self.frequencies_hz[i]), float(col[i])

    def summary(self) -> str:
        d = self.to_dict()
        return (
            f"sweep of {self.params_name or 'mount'}: {d['points']} points "
            f"({len(self.frequencies_hz)} frequencies × {len(self.amplitudes_m)} amplitudes) in "
            f"{self.seconds:.2f} s; {d['converged_points']} converged (tol {self.tol:.0e}, "
            f"largest cycle-to-cycle change of F_T {d['max_delta_F'] or np.nan:.1e}); "
            + ", ".join(f"{n} {k}" for k, n in d["status"].items())
            + "; peak loss angle "
            + (
                f"{d['peak_phi_K_deg']:.2f} deg at {d['peak_phi_K_frequency_Hz']:g} Hz, "
                f"X = {d['peak_phi_K_amplitude_mm']:g} mm"
                if d["peak_phi_K_deg"] is not None
                else "none (no point has a result)"
            )
        )

    def plot(self, path=None, others=(), labels=None):
        """K(ω) and φ_K(ω) per amplitude (Figs. 9–10); ``others`` overlays more sweeps."""
        return plot_sweeps([self, *others], path, labels=labels)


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


def _march(params, eq, f, X, lanes, g: Grids, solver, on_failure, stop, bar) -> dict:
    """The continuation over the frequencies ``f`` for the amplitudes ``X[lanes]``: each
    frequency from the predicted states of the previous ones, its results into ``g``; stops
    early when ``stop`` is set.  Returns the worst excess of each law's fitted range
    (key → (excess, message)).

    With the compiled Newton iteration, runs of up to :data:`MARCH_RUN` frequencies go to one
    compiled call (:mod:`.march`; the same numbers, less Python under the GIL); a frequency
    where a lane fails is solved here, point by point (:func:`.solve_points`)."""
    worst: dict[str, tuple[float, str]] = {}
    ys: list[np.ndarray] = []
    h = None
    Xs = X[lanes]
    n = len(lanes)
    like = system(params, f[0], eq)  # packed once; each frequency re-packs k_r, b_r, ω only
    compiled = solver["compiled"] and (solver["backend"] or kernel.default_backend()) == "numba"
    i = 0
    try:
        while i < len(f) and not stop.is_set():
            if compiled:
                end = min(i + MARCH_RUN, len(f))
                j, sols = march(params, eq, f, Xs, i, end, ys, h, like, solver)
                for sol in sols:
                    ys, h = record(params, g, i, lanes, [(np.arange(n), sol, None)], None, h,
                                    ys, worst)  # fmt: skip
                    i += 1
                    if bar is not None:
                        bar.update(1)
                if j == end:
                    continue
            guess = _predict(f[max(i - len(ys), 0) : i], ys, f[i])
            parts = solve_points(params, eq, f[i], Xs, guess, h, on_failure, solver, like=like)
            ys, h = record(params, g, i, lanes, parts, guess, h, ys, worst)
            i += 1
            if bar is not None:
                bar.update(1)
    except BaseException:
        stop.set()  # the other shares stop too
        raise
    return worst


#: Most frequencies of one compiled call of :func:`.march.march` (Ctrl-C and the other
#: share's errors are seen between the calls).
MARCH_RUN = 10


def _finite_max(a: np.ndarray) -> float | None:
    """The largest finite entry, or None (failed points are NaN)."""
    finite = np.asarray(a)[np.isfinite(a)]
    return float(finite.max()) if finite.size else None


def _argmax(a: np.ndarray) -> tuple[int, int]:
    """Index of the largest finite entry (failed points are NaN); (0, 0) if there is none."""
    if not np.isfinite(a).any():
        return 0, 0
    i, j = np.unravel_index(np.nanargmax(a), a.shape)
    return int(i), int(j)


def plot_sweeps(results, path=None, labels=None):
    """Overlay several sweeps (e.g. channel codes N and A, Fig. 10) on one K/φ_K figure."""
    from .plots import plot_sweep_results

    return plot_sweep_results(list(results), path, labels)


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
        Threads to deal the amplitudes out to, each share running the whole continuation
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
    x_d = np.full((nf, na), np.nan) if params.decoupler is not None else None
    gas = np.full((nf, na), np.nan) if params.upper_chamber.gas is not None else None
    evals = np.zeros((nf, na, 2), np.int64)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=nf, unit="freq", desc=f"sweep {params.name or ''}".strip(), leave=False)
    n_threads = sweep_threads(threads, nf, na, backend or kernel.default_backend())
    # with two threads or more, the amplitudes are dealt out (interleaved: the cost rises with
    # X) and each share runs the whole continuation on its own thread: the lanes are
    # independent, so the numbers are the serial ones
    shares = [np.arange(k, na, n_threads) for k in range(n_threads)]
    grids = Grids(K, phi, f0, Q, pmin, pmax, conv, cyc, dlt, steps, status, x_d, gas, evals)
    solver = dict(harmonics=harmonics, tol=tol, rtol=rtol, max_cycles=max_cycles, backend=backend,
                  reuse=True, compiled=compiled_pays(n_threads, nf, na))  # fmt: skip
    stop = threading.Event()
    pool = ThreadPoolExecutor(n_threads - 1) if n_threads > 1 else None
    t0 = time.perf_counter()
    try:
        futures = [
            pool.submit(_march, params, eq, f, X, share, grids, solver, on_failure, stop, None)
            for share in shares[1:]
        ]
        found = [_march(params, eq, f, X, shares[0], grids, solver, on_failure, stop, bar)]
        found += [fut.result() for fut in futures]
    finally:
        stop.set()  # (an error or Ctrl-C here: the other shares stop at their next frequency)
        if pool is not None:
            pool.shutdown(wait=True)
        if bar is not None:
            bar.close()
    worst: dict[str, tuple[float, str]] = {}
    for share_worst in found:
        for key, (excess, message) in share_worst.items():
            if key not in worst or excess > worst[key][0]:
                worst[key] = (excess, message)
    seconds = time.perf_counter() - t0
    for key, (_excess, message) in worst.items():
        warnings.warn(f"{message} (worst point of the sweep; {key})", RangeWarning, stacklevel=2)
    result = SweepResult(
        params.name, f, X, K, phi, f0, Q, pmin, pmax, conv, cyc, dlt, steps, tol, seconds, eq,
        status=status, X_d=x_d, evaluations=evals, gas_mean=gas, threads=n_threads,
        vapour_pressure_pa=vapour_pressure(params),
    )  # fmt: skip
    warn_status(result)
    return result
