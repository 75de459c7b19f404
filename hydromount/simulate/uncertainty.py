"""Uncertainty of K(ω, X) and φ_K(ω, X) from the covariance of the parameters (a band per sweep).

Linearized propagation: Σ = R Rᵀ with R's columns r_k the principal 1σ directions of the
covariance; the sweep is repeated at θ̂ ± r_k (two sweeps per direction) and the central
differences d_k = (K(θ̂ + r_k) − K(θ̂ − r_k))/2 give var K = Σ_k d_k² (the same for φ_K),
which is diag(S Σ Sᵀ) for S = ∂K/∂θ.  Stepping along principal directions, not entry by entry,
keeps strongly correlated coefficients (a chamber law's) on laws the bench data allow; a 1σ
step spans the range the uncertainty does and stands well above the simulator's tolerance.
A Monte-Carlo check draws θ ~ N(θ̂, Σ) (``samples`` sweeps, seeded) and takes the sample
standard deviations; draws that leave the parameter file's valid range (a negative volume, ...)
are counted and left out.  The covariance is read from the parameter file
(:func:`hydromount.covariance.recorded_covariance`) unless given.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..covariance import RecordedCovariance, recorded_covariance
from ..errors import ConvergenceWarning, DomainError, InputError, RangeWarning
from ..params import MountParams
from .sweep import SweepResult, sweep

__all__ = ["BAND_COLUMNS", "SweepBand", "sweep_uncertainty"]

#: Extra sweep-CSV columns of a band: (name, unit, SI → unit scale), after DESIGN's columns.
BAND_COLUMNS = (
    ("K_std", "N/mm", 1e-3),
    ("phi_K_std", "deg", 180.0 / np.pi),
    ("K_std_mc", "N/mm", 1e-3),
    ("phi_K_std_mc", "deg", 180.0 / np.pi),
)


@dataclass
class SweepBand:
    """A sweep with its 1σ band (arrays of shape (nf, na), SI: N/m and rad).

    Attributes
    ----------
    nominal : SweepResult
    names : list of str
        The uncertain entries (dotted), in the order of ``covariance``.
    covariance : numpy.ndarray
        Their covariance (keys' units).
    sources : dict
        Where each entry's uncertainty was recorded.
    K_std, phi_std : numpy.ndarray
        Linearized standard deviations of K [N/m] and φ_K [rad].
    dK, dphi : numpy.ndarray, shape (nf, na, p)
        Sensitivities ∂K/∂θ_j [N/m per unit], ∂φ_K/∂θ_j [rad per unit] (from the directional
        differences; exact for a full-rank covariance).
    K_std_mc, phi_std_mc : numpy.ndarray or None
        Monte-Carlo standard deviations (None without samples).
    samples_used, samples_left_out : int
    """

    nominal: SweepResult
    names: list[str]
    covariance: np.ndarray
    sources: dict[str, str]
    K_std: np.ndarray
    phi_std: np.ndarray
    dK: np.ndarray
    dphi: np.ndarray
    K_std_mc: np.ndarray | None = None
    phi_std_mc: np.ndarray | None = None
    samples_used: int = 0
    samples_left_out: int = 0
    seconds: float = 0.0
    metadata: dict = field(default_factory=dict)

    def columns(self) -> dict[str, np.ndarray]:
        """The band columns in SI, one row per point (frequency-major, as ``nominal.values``)."""
        out = {"K_std": self.K_std.ravel(), "phi_K_std": self.phi_std.ravel()}
        if self.K_std_mc is not None:
            out["K_std_mc"] = self.K_std_mc.ravel()
            out["phi_K_std_mc"] = self.phi_std_mc.ravel()
        return out

    def to_csv(self, path: str | Path) -> Path:
        """The sweep CSV (DESIGN's columns first, unchanged) with the band columns after them."""
        from ..datasets.sweepfile import write_sweep

        extra = [(n, u, s, self.columns()[n]) for n, u, s in BAND_COLUMNS if n in self.columns()]
        meta = {"source": "predicted", "generator": "hydromount sweep --uncertainty"}
        if self.nominal.params_name:
            meta["params"] = self.nominal.params_name
        meta["uncertain"] = ", ".join(self.names)
        meta["band"] = "1 sigma, linearized (K_std, phi_K_std)" + (
            f"; Monte-Carlo of {self.samples_used} draws (K_std_mc, phi_K_std_mc)"
            if self.K_std_mc is not None
            else ""
        )
        return write_sweep(path, self.nominal.values, meta, extra=extra)

    def to_dict(self) -> dict[str, Any]:
        """Summary numbers for ``--json``: the entries, and the band at its widest."""
        i = np.unravel_index(np.argmax(self.K_std / self.nominal.K), self.K_std.shape)
        out = {
            "uncertain": {
                n: {"stderr": float(np.sqrt(self.covariance[j, j])), "source": self.sources[n]}
                for j, n in enumerate(self.names)
            },
            "max_K_std_percent": float(100 * (self.K_std / self.nominal.K)[i]),
            "max_K_std_at": {
                "frequency_Hz": float(self.nominal.frequencies_hz[i[0]]),
                "amplitude_mm": float(self.nominal.amplitudes_m[i[1]] * 1e3),
            },
            "max_phi_K_std_deg": float(np.degrees(self.phi_std.max())),
            "samples_used": self.samples_used,
            "samples_left_out": self.samples_left_out,
            "seconds": self.seconds,
        }
        if self.K_std_mc is not None:
            out["mc_over_linear_K_std"] = list(_ratio_range(self.K_std_mc, self.K_std))
            out["mc_over_linear_phi_K_std"] = list(_ratio_range(self.phi_std_mc, self.phi_std))
        return out

    def summary(self) -> str:
        d = self.to_dict()
        lines = [
            f"uncertainty band of {self.nominal.params_name or 'mount'} from "
            f"{len(self.names)} uncertain entries ({self.seconds:.1f} s):",
            *(f"  {n}: ±{v['stderr']:.4g} ({v['source']})" for n, v in d["uncertain"].items()),
            f"  widest K band: ±{d['max_K_std_percent']:.3g} % (1σ) at "
            f"{d['max_K_std_at']['frequency_Hz']:g} Hz, {d['max_K_std_at']['amplitude_mm']:g} mm; "
            f"widest phi_K band ±{d['max_phi_K_std_deg']:.3g} deg",
        ]
        if self.K_std_mc is not None:
            lo, hi = d["mc_over_linear_K_std"]
            plo, phi = d["mc_over_linear_phi_K_std"]
            lines.append(
                f"  Monte-Carlo check ({self.samples_used} draws, {self.samples_left_out} left "
                f"out): MC/linearized sigma of K {lo:.3f}..{hi:.3f}, of phi_K {plo:.3f}..{phi:.3f}"
            )
        return "\n".join(lines)

    def plot(self, path: Any = None):
        """K(ω) and φ_K(ω) per amplitude with their ±1σ (and ±2σ) bands."""
        from .uncertainty_plot import plot_band

        return plot_band(self, path)


def _ratio_range(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    ok = b > 0
    r = a[ok] / b[ok]
    return (float(r.min()), float(r.max())) if r.size else (float("nan"), float("nan"))


def _sweep_at(params, values, freqs, amps, kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)
        warnings.simplefilter("ignore", ConvergenceWarning)
        return sweep(params.with_values(values), freqs, amps, on_failure="raise", **kw)


def sweep_uncertainty(
    params: MountParams,
    frequencies_hz,
    amplitudes_m,
    names: list[str] | None = None,
    cov: np.ndarray | None = None,
    samples: int = 0,
    seed: int = 0,
    **sweep_kw: Any,
) -> SweepBand:
    """Sweep a parameter set and propagate its covariance into K and φ_K bands.

    Parameters
    ----------
    params : MountParams
    frequencies_hz, amplitudes_m : array_like
        The map, as for :func:`~hydromount.simulate.sweep` [Hz], [m].
    names : list of str, optional
        Uncertain entries (dotted); default: all that the file records.
    cov : numpy.ndarray, optional
        Their covariance (keys' units); default: read from the file.
    samples : int, optional
        Monte-Carlo draws for the check (0: none).
    seed : int, optional
        Seed of the draws.
    **sweep_kw
        Passed to :func:`~hydromount.simulate.sweep` (``equilibrium_method``, ``tol`` ...).

    Returns
    -------
    SweepBand
    """
    import time

    t0 = time.perf_counter()
    if cov is None:
        rec = recorded_covariance(params, names)
    else:
        if names is None:
            raise InputError("a covariance matrix needs the names of its entries")
        cov = np.asarray(cov, float)
        if cov.shape != (len(names), len(names)):
            raise InputError(f"covariance must be {len(names)}×{len(names)}, got {cov.shape}")
        for n in names:
            params.get(n)
        rec = RecordedCovariance(list(names), cov, {n: "given" for n in names})
    nominal = sweep(params, frequencies_hz, amplitudes_m, on_failure="raise", **sweep_kw)
    f, X = nominal.frequencies_hz, nominal.amplitudes_m
    theta = np.array([params.get(n) for n in rec.names])
    root = _root(rec.matrix)
    q = root.shape[1]
    dK_dir = np.zeros((*nominal.K.shape, q))
    dphi_dir = np.zeros_like(dK_dir)
    for k in range(q):
        got = []
        for sign in (1.0, -1.0):
            step = dict(zip(rec.names, theta + sign * root[:, k], strict=True))
            try:
                got.append((sign, _sweep_at(params, step, f, X, sweep_kw)))
            except (InputError, DomainError):
                got.append((sign, None))
        (_, up), (_, dn) = got
        if up is not None and dn is not None:
            dK_dir[..., k] = (up.K - dn.K) / 2
            dphi_dir[..., k] = (up.phi_K - dn.phi_K) / 2
        elif up is not None or dn is not None:
            s, r = next((s, r) for s, r in got if r is not None)
            dK_dir[..., k] = s * (r.K - nominal.K)
            dphi_dir[..., k] = s * (r.phi_K - nominal.phi_K)
        else:
            raise InputError(
                "cannot step the parameters by one standard deviation along principal "
                f"direction {k + 1}: both steps leave the model's valid range"
            )
    K_std = np.sqrt(np.sum(dK_dir**2, axis=-1))
    phi_std = np.sqrt(np.sum(dphi_dir**2, axis=-1))
    pinv = np.linalg.pinv(root)  # (q, p): per-entry sensitivities from the directional ones
    dK, dphi = dK_dir @ pinv, dphi_dir @ pinv
    band = SweepBand(nominal, rec.names, rec.matrix, rec.sources, K_std, phi_std, dK, dphi)
    if samples > 0:
        _monte_carlo(band, params, theta, samples, seed, sweep_kw)
    band.seconds = time.perf_counter() - t0
    return band


def _root(cov: np.ndarray) -> np.ndarray:
    """R with R Rᵀ = Σ, columns the principal 1σ directions (zero ones dropped).

    Eigenvectors of the correlation matrix, scaled back by σ: entries of very different
    magnitude (1e-9 kPa/cc^6.5 beside 150 N s/m) do not spoil the decomposition.
    """
    sd = np.sqrt(np.diag(cov))
    corr = cov / np.outer(sd, sd)
    w, v = np.linalg.eigh(corr)
    keep = w > 1e-12 * max(float(w.max()), 1e-300)
    return (sd[:, None] * v[:, keep]) * np.sqrt(w[keep])


def _monte_carlo(band: SweepBand, params, theta, samples: int, seed: int, sweep_kw) -> None:
    """Fill the Monte-Carlo standard deviations of ``band`` from ``samples`` draws."""
    rng = np.random.default_rng(seed)
    root = _root(band.covariance)
    f, X = band.nominal.frequencies_hz, band.nominal.amplitudes_m
    Ks, phis = [], []
    left = 0
    for _ in range(samples):
        draw = theta + root @ rng.standard_normal(root.shape[1])
        try:
            r = _sweep_at(params, dict(zip(band.names, draw, strict=True)), f, X, sweep_kw)
        except (InputError, DomainError):
            left += 1
            continue
        Ks.append(r.K)
        phis.append(r.phi_K)
    if len(Ks) < 2:
        raise InputError(f"Monte-Carlo: {left} of {samples} draws left the model's valid range")
    band.K_std_mc = np.std(np.array(Ks), axis=0, ddof=1)
    band.phi_std_mc = np.std(np.unwrap(np.array(phis), axis=0), axis=0, ddof=1)
    band.samples_used, band.samples_left_out = len(Ks), left
