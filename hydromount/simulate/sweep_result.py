"""A sweep's result: K(ω, X), φ_K(ω, X) and the rest over a map, its table, CSV and plots.

:func:`~hydromount.simulate.sweep` (:mod:`.sweep`) fills a :class:`SweepResult`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..datasets.sweepfile import write_sweep
from .cavitation import cavitates, vapour_pressure
from .equilibrium import Equilibrium
from .sweep_points import STATUS_FAILED, STATUS_NOT_CONVERGED, STATUS_OK

__all__ = ["SweepResult", "plot_sweeps"]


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
    vapour_pressure_pa: float = field(default_factory=vapour_pressure)
    #: (nf, na) each: the components' declared amplitudes and means by name (SI: the
    #: decoupler plate's first harmonic X_d [m], the gas model's mean free air gas_mean [m^3])
    outputs: dict = field(default_factory=dict)
    declared: tuple = ()  # their declarations (hydromount.components.spec.Output)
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
        """The sweep table in SI, one row per point (frequency-major), keyed by the sweep columns
        (:func:`~hydromount.datasets.sweepfile.sweep_columns`)."""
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
        for name, grid in self.outputs.items():
            out[name] = grid.ravel()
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
        return write_sweep(path, self.values, meta, self._extra_columns(),
                           status=list(self.status.ravel()))  # fmt: skip

    def _extra_columns(self) -> list:
        """The CSV's columns after the sweep columns: (name, unit, SI → unit, values)."""
        return [("cavitation", "-", 1.0, self.cavitation.ravel())]  # 1: p1 ≤ p_v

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
        """One row per point, the ``sweep`` CSV's columns in its order and units (``K [N/mm]``,
        ``phi_K [deg]``, …, ``cavitation [-]``, ``status``)."""
        from .._frames import frame
        from ..datasets.sweepfile import sweep_columns

        values = self.values
        cols = {f"{n} [{u}]": values[n] * s for n, u, _q, s in sweep_columns() if n in values}
        for name, unit, scale, v in self._extra_columns():
            cols[f"{name} [{unit}]"] = np.asarray(v, float) * scale
        cols["status"] = [str(v) for v in self.status.ravel()]
        return frame(cols)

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
