"""Frequency–amplitude sweeps: K(ω, X), φ_K(ω, X) and the rest over a map (section 5.5).

All amplitudes of one frequency are integrated together (one compiled call per cycle), and
each frequency starts from the periodic states of the previous ones (continuation with a
polynomial predictor in frequency), so a point usually needs three or four cycles.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..datasets.sweepfile import write_sweep
from ..errors import DomainError, RangeWarning
from ..params import MountParams
from . import kernel, periodic
from .cavitation import cavitates, vapour_pressure
from .equilibrium import Equilibrium, equilibrium
from .solve import range_problems, solve_frequency

__all__ = ["SweepResult", "plot_sweeps", "sweep"]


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
    X_d: np.ndarray | None = None  # (nf, na) the decoupler plate's first harmonic [m]
    evaluations: np.ndarray | None = None  # (nf, na, 2) rhs evaluations: plain, variational
    gas_mean: np.ndarray | None = None  # (nf, na) the gas model's mean free air [m^3]
    vapour_pressure_pa: float = field(default_factory=vapour_pressure)

    @property
    def cavitation(self) -> np.ndarray:
        """(nf, na) True where p1 reaches the vapour pressure (:func:`.cavitation.cavitates`)."""
        return cavitates(self.p1_min, self.vapour_pressure_pa)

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
        """Write the ``sweep`` CSV (DESIGN.md) with provenance metadata; returns the path."""
        meta = {"source": "predicted", "generator": "hydromount sweep"}
        if self.params_name:
            meta["params"] = self.params_name
        meta["tol"] = f"{self.tol:g}"
        meta["converged"] = f"{int(self.converged.sum())} of {self.converged.size} points"
        meta["vapour_pressure"] = f"{self.vapour_pressure_pa / 1e3:g} kPa"
        meta["cavitation"] = f"{int(self.cavitation.sum())} of {self.cavitation.size} points"
        meta.update(self.metadata)
        extra = [("cavitation", "-", 1.0, self.cavitation.ravel())]  # 1: p1 ≤ p_v
        return write_sweep(path, self.values, meta, extra)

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
        i, j = np.unravel_index(np.argmax(self.phi_K), self.phi_K.shape)
        return {
            "params": self.params_name,
            "points": int(self.K.size),
            "frequencies_Hz": [float(self.frequencies_hz[0]), float(self.frequencies_hz[-1]),
                               len(self.frequencies_hz)],
            "amplitudes_mm": [float(self.amplitudes_m[0] * 1e3), float(self.amplitudes_m[-1] * 1e3),
                              len(self.amplitudes_m)],
            "converged_points": int(self.converged.sum()),
            "cavitation_points": int(self.cavitation.sum()),
            "vapour_pressure_kPa": self.vapour_pressure_pa / 1e3,
            "max_delta_F": float(d) if np.isfinite(d := self.delta_F.max()) else None,
            "tol": self.tol,
            "peak_phi_K_deg": float(np.degrees(self.phi_K[i, j])),
            "peak_phi_K_frequency_Hz": float(self.frequencies_hz[i]),
            "peak_phi_K_amplitude_mm": float(self.amplitudes_m[j] * 1e3),
            "seconds": self.seconds,
        }  # fmt: skip

    def peak_loss_angle(self, amplitude_index: int = -1) -> tuple[float, float]:
        """(f̂_φ [Hz], φ̂_K [rad]) of one amplitude's curve: the peak loss angle and where."""
        col = self.phi_K[:, amplitude_index]
        i = int(np.argmax(col))
        return float(self.frequencies_hz[i]), float(col[i])

    def summary(self) -> str:
        d = self.to_dict()
        return (
            f"sweep of {self.params_name or 'mount'}: {d['points']} points "
            f"({len(self.frequencies_hz)} frequencies × {len(self.amplitudes_m)} amplitudes) in "
            f"{self.seconds:.2f} s; {d['converged_points']} converged (tol {self.tol:.0e}, "
            f"largest cycle-to-cycle change of F_T {self.delta_F.max():.1e}); peak loss angle "
            f"{d['peak_phi_K_deg']:.2f} deg at {d['peak_phi_K_frequency_Hz']:g} Hz, "
            f"X = {d['peak_phi_K_amplitude_mm']:g} mm"
        )

    def plot(self, path=None, others=(), labels=None):
        """K(ω) and φ_K(ω) per amplitude (Figs. 9–10); ``others`` overlays more sweeps."""
        return plot_sweeps([self, *others], path, labels=labels)


#: Order of the polynomial predictor in frequency (continuation from the previous frequencies).
PREDICTOR_ORDER = 3  # cubic: 4.13 cycles per point on the benchmark map (linear: 4.46)


def _predict(f_prev, ys, f_next):
    """Lagrange extrapolation of the periodic states to ``f_next`` from the previous ones."""
    if not ys:
        return None
    out = np.zeros_like(ys[-1])
    for k, (fk, yk) in enumerate(zip(f_prev, ys, strict=True)):
        w = 1.0
        for m, fm in enumerate(f_prev):
            if m != k:
                w *= (f_next - fm) / (fk - fm)
        out += w * yk
    return out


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

    Returns
    -------
    SweepResult

    Raises
    ------
    DomainError
        A state leaves a law's domain (V2 ≤ 0).

    Warns
    -----
    RangeWarning
        Once per law whose fitted range the map leaves (with the worst point).
    """
    f = np.sort(np.unique(np.asarray(frequencies_hz, float)))
    X = np.asarray(amplitudes_m, float).ravel()
    if f.size == 0 or X.size == 0 or not (f > 0).all() or not (X > 0).all():
        raise ValueError("frequencies and amplitudes must be non-empty and positive")
    eq = equilibrium(params, equilibrium_method)
    nf, na, J = len(f), len(X), len(params.track)
    K = np.empty((nf, na))
    phi = np.empty((nf, na))
    f0 = np.empty((nf, na))
    Q = np.empty((nf, na, J), complex)
    pmin, pmax = np.empty((nf, na)), np.empty((nf, na))
    conv = np.empty((nf, na), bool)
    cyc = np.empty((nf, na), int)
    dlt = np.empty((nf, na))
    steps = np.empty((nf, na), int)
    x_d = np.empty((nf, na)) if params.decoupler is not None else None
    evals = np.zeros((nf, na, 2), np.int64)
    gas = np.empty((nf, na)) if params.upper_chamber.gas is not None else None
    worst: dict[str, tuple[float, str]] = {}
    iterator = range(nf)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=nf, unit="freq", desc=f"sweep {params.name or ''}".strip(), leave=False)
    t0 = time.perf_counter()
    ys: list[np.ndarray] = []
    h = None
    try:
        for i in iterator:
            guess = _predict(f[max(i - len(ys), 0) : i], ys, f[i])
            try:
                sol = solve_frequency(
                    params, eq, f[i], X, y_guess=guess, h0=h, harmonics=harmonics, tol=tol,
                    rtol=rtol, max_cycles=max_cycles, backend=backend, reuse=True,
                )  # fmt: skip
            except DomainError:  # a far extrapolation (coarse map) left the laws' domain
                if len(ys) < 2:
                    raise
                sol = solve_frequency(
                    params, eq, f[i], X, y_guess=ys[-1], h0=h, harmonics=harmonics, tol=tol,
                    rtol=rtol, max_cycles=max_cycles, backend=backend, reuse=True,
                )  # fmt: skip
            ys = [*ys[-(PREDICTOR_ORDER):], sol.y0]
            h = sol.h_next
            K[i], phi[i], f0[i], Q[i] = sol.K, sol.phi_K, sol.coef[:, 0], sol.Q
            pmin[i] = sol.extremes[:, 0, kernel.EXT_P1MIN]
            pmax[i] = sol.extremes[:, 0, kernel.EXT_P1MAX]
            conv[i], cyc[i], dlt[i], steps[i] = sol.converged, sol.cycles, sol.delta_F, sol.steps
            if x_d is not None:
                x_d[i] = sol.amplitude_of("x_d")
            evals[i] = sol.evaluations
            if gas is not None:
                gas[i] = sol.gas_mean_m3()
            for key, excess, message in range_problems(params, sol):
                if key not in worst or excess > worst[key][0]:
                    worst[key] = (excess, message)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    seconds = time.perf_counter() - t0
    for key, (_excess, message) in worst.items():
        warnings.warn(f"{message} (worst point of the sweep; {key})", RangeWarning, stacklevel=2)
    return SweepResult(
        params.name,
        f,
        X,
        K,
        phi,
        f0,
        Q,
        pmin,
        pmax,
        conv,
        cyc,
        dlt,
        steps,
        tol,
        seconds,
        eq,
        X_d=x_d,
        evaluations=evals,
        gas_mean=gas,
        vapour_pressure_pa=vapour_pressure(params),
    )
