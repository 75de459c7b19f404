"""Synthetic chamber compliance tests with known truth, as the bench of Fig. 3 reads them.

The regulator is set to pressures in steps (loading), then back down (unloading); at each step
the chamber takes the volume V(p) of the true law, and the sight glass shows the level drop
h = V / (π d²/4).  The operator reads h to the glass's resolution (default 0.5 mm) with a reading
noise (default σ = 0.3 mm), and the pressure gauge reads the set-point with its own noise
(default σ = 0.05 kPa).  Tube diameters default to the paper's: 1.0 cm for the upper chamber,
3.0 cm for the lower (section 3.1).  The default laws are the paper's Eqs. (15) and (16).

The file is a ``compliance`` CSV marked ``# synthetic: true`` that also carries the true law in
its metadata, so that the reader and the fit run on it as on real bench data.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ... import laws
from ...components.chambers import chamber_pressure, chamber_volume
from ..atomic import atomic_write
from ..units import to_si

__all__ = ["PAPER_LAWS", "ComplianceTruth", "write_compliance_csv"]

#: The paper's chamber laws (exponents, coefficients in kPa/cc^e): Eqs. (15) and (16).
PAPER_LAWS = {
    "upper": ((1.0, 7.0 / 6.0), (-6.4, 29.2)),
    "lower": ((2.5, 6.0, 6.5), (5.26e-3, -8.9e-8, 1.41e-8)),
}
#: Sight-glass diameters of section 3.1 [cm].
PAPER_TUBE_DIAMETER_CM = {"upper": 1.0, "lower": 3.0}
#: Default highest regulator set-point per chamber [kPa gauge]: keeps the level drop of the
#: paper's laws within the 9 cm measuring length of the sight glass.
DEFAULT_P_MAX_KPA = {"upper": 100.0, "lower": 100.0}


@dataclass(frozen=True)
class ComplianceTruth:
    """What a synthetic compliance file was made from.

    Attributes
    ----------
    chamber : str
    exponents, coefficients_kPa : tuple of float
        The true law p − p_atm = Σ c_k V^e_k [kPa, cc].
    tube_diameter_cm : float
        d [cm].
    resolution_mm, noise_mm : float
        Sight-glass reading resolution and reading noise σ [mm].
    pressure_noise_kPa : float
        Gauge noise σ [kPa].
    setpoints_kPa : tuple of float
        Regulator set-points of the loading run [kPa gauge].
    runs : tuple of str
        Run labels written.
    seed : int
    volume_noise_cc : float
        σ of the volume read, reading noise and resolution together,
        π d²/4 · sqrt(noise² + resolution²/12) [cc].
    rows : int
        Data rows written.
    """

    chamber: str
    exponents: tuple[float, ...]
    coefficients_kPa: tuple[float, ...]
    tube_diameter_cm: float
    resolution_mm: float
    noise_mm: float
    pressure_noise_kPa: float
    setpoints_kPa: tuple[float, ...]
    runs: tuple[str, ...]
    seed: int
    volume_noise_cc: float
    rows: int


def _unit_scale(unit: str, quantity: str) -> float:
    """SI per one ``unit`` (for writing SI values in that unit)."""
    return float(to_si(1.0, unit, quantity))


def write_compliance_csv(
    path: str | Path,
    chamber: str = "upper",
    exponents: Sequence[float] | None = None,
    coefficients_kPa: Sequence[float] | None = None,
    *,
    seed: int = 0,
    p_max_kPa: float | None = None,
    step_kPa: float = 5.0,
    runs: Sequence[str] = ("loading", "unloading"),
    resolution_mm: float = 0.5,
    noise_mm: float = 0.3,
    pressure_noise_kPa: float = 0.05,
    tube_diameter_cm: float | None = None,
    p_atm_kPa: float = 101.325,
    pressure: str = "p_gauge",
    pressure_unit: str = "kPa",
    volume: str = "level_drop",
    volume_unit: str | None = None,
    specimen: str | None = "synthetic",
) -> tuple[Path, ComplianceTruth]:
    """Write a synthetic ``compliance`` CSV with known truth.

    Parameters
    ----------
    path : str or path-like
        Where to write.
    chamber : {"upper", "lower"}
        Which chamber (sets the default law, tube diameter and pressure range).
    exponents, coefficients_kPa : sequence of float, optional
        The true law [kPa/cc^e]; default the paper's Eq. (15) (upper) or Eq. (16) (lower).
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    p_max_kPa : float, optional
        Highest set-point [kPa gauge]; default 100 kPa.
    step_kPa : float
        Regulator step [kPa].
    runs : sequence of str
        Run labels; runs alternate loading (up the set-points) and unloading (down).
    resolution_mm, noise_mm : float
        Sight-glass resolution and reading noise σ [mm]; resolution 0 reads exactly.
    pressure_noise_kPa : float
        Gauge noise σ [kPa].
    tube_diameter_cm : float, optional
        d [cm]; default 1.0 (upper) or 3.0 (lower).
    p_atm_kPa : float
        Barometer [kPa]; written as ``# p_atm`` when ``pressure="p_abs"``.
    pressure : {"p_gauge", "p_abs"}
        Which pressure column to write.
    pressure_unit : str
        Unit of the pressure column (any pint pressure unit: kPa, psi, bar, ...).
    volume : {"level_drop", "volume"}
        Write the level drop (with ``# tube_diameter``) or the volume itself.
    volume_unit : str, optional
        Unit of the volume column; default ``mm`` for ``level_drop``, ``cc`` for ``volume``.
    specimen : str or None
        ``# specimen`` metadata.

    Returns
    -------
    path : pathlib.Path
    truth : ComplianceTruth

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> path, truth = write_compliance_csv(d / "upper.csv", "upper", seed=1)
    >>> truth.coefficients_kPa, truth.rows
    ((-6.4, 29.2), 42)
    """
    if chamber not in PAPER_LAWS:
        raise ValueError(f"chamber {chamber!r}: expected 'upper' or 'lower'")
    e_default, c_default = PAPER_LAWS[chamber]
    exps = tuple(float(e) for e in (exponents if exponents is not None else e_default))
    coefs = tuple(
        float(c) for c in (coefficients_kPa if coefficients_kPa is not None else c_default)
    )
    d_cm = float(
        tube_diameter_cm if tube_diameter_cm is not None else PAPER_TUBE_DIAMETER_CM[chamber]
    )
    p_max = float(p_max_kPa if p_max_kPa is not None else DEFAULT_P_MAX_KPA[chamber])
    n_steps = round(p_max / step_kPa)
    setpoints = np.linspace(0.0, n_steps * step_kPa, n_steps + 1)
    area_cm2 = math.pi * d_cm**2 / 4.0

    # Bracket of the inverse law: grow until the law passes the highest set-point.
    hi = 1e-6
    while float(chamber_pressure(hi, exps, coefs)) < setpoints[-1] * laws.KPA_PA:
        hi *= 1.5
        if hi > 1.0:
            raise ValueError("the law does not reach the highest set-point below 1 m^3")
    lo = 0.0
    v_true_cc = np.empty_like(setpoints)
    for i, p in enumerate(setpoints):
        v_true_cc[i] = (
            0.0
            if p == 0
            else float(chamber_volume(p * laws.KPA_PA, exps, coefs, (lo, hi))) / laws.CC_M3
        )

    rng = np.random.default_rng(seed)
    rows = []
    for k, label in enumerate(runs):
        order = np.arange(len(setpoints)) if k % 2 == 0 else np.arange(len(setpoints))[::-1]
        for i in order:
            drop_mm = v_true_cc[i] / area_cm2 * 10.0 + rng.normal(0.0, noise_mm)
            if resolution_mm > 0:
                drop_mm = round(drop_mm / resolution_mm) * resolution_mm
            p_read = setpoints[i] + rng.normal(0.0, pressure_noise_kPa)
            rows.append((p_read, drop_mm, label))

    p_unit_si = _unit_scale(pressure_unit, "pressure")
    if volume == "level_drop":
        v_unit = volume_unit or "mm"
        v_scale = 1e-3 / _unit_scale(v_unit, "length")  # mm -> unit
    elif volume == "volume":
        v_unit = volume_unit or "cc"
        v_scale = area_cm2 / 10.0 * laws.CC_M3 / _unit_scale(v_unit, "volume")  # mm drop -> unit
    else:
        raise ValueError(f"volume {volume!r}: expected 'level_drop' or 'volume'")
    if pressure not in ("p_gauge", "p_abs"):
        raise ValueError(f"pressure {pressure!r}: expected 'p_gauge' or 'p_abs'")
    offset_kpa = p_atm_kPa if pressure == "p_abs" else 0.0

    p = Path(path)
    law = " ".join(f"{c:+.6g} V^{e:.6g}" for e, c in zip(exps, coefs, strict=True)).lstrip("+")
    with atomic_write(p) as fh:
        fh.write("# hydromount: compliance\n")
        fh.write(f"# chamber: {chamber}\n")
        if volume == "level_drop":
            fh.write(f"# tube_diameter: {d_cm:.10g} cm\n")
        if pressure == "p_abs":
            fh.write(f"# p_atm: {p_atm_kPa:.10g} kPa\n")
        if specimen is not None:
            fh.write(f"# specimen: {specimen}\n")
        fh.write("# synthetic: true\n")
        fh.write(f"# true_law: p - p_atm [kPa] = {law} (V in cc)\n")
        fh.write(f"# true_exponents: {', '.join(repr(e) for e in exps)}\n")
        fh.write(f"# true_coefficients_kPa: {', '.join(repr(c) for c in coefs)}\n")
        fh.write(
            f"# synthetic_reading: resolution {resolution_mm:g} mm, noise sigma {noise_mm:g} mm, "
            f"gauge noise sigma {pressure_noise_kPa:g} kPa, seed {seed}\n"
        )
        fh.write(f"{pressure} [{pressure_unit}],{volume} [{v_unit}],run\n")
        for p_read, drop_mm, label in rows:
            p_out = (p_read + offset_kpa) * laws.KPA_PA / p_unit_si
            fh.write(f"{p_out:.10g},{drop_mm * v_scale:.10g},{label}\n")

    sigma_mm = math.sqrt(noise_mm**2 + resolution_mm**2 / 12.0)
    truth = ComplianceTruth(
        chamber=chamber,
        exponents=exps,
        coefficients_kPa=coefs,
        tube_diameter_cm=d_cm,
        resolution_mm=resolution_mm,
        noise_mm=noise_mm,
        pressure_noise_kPa=pressure_noise_kPa,
        setpoints_kPa=tuple(float(s) for s in setpoints),
        runs=tuple(runs),
        seed=seed,
        volume_noise_cc=area_cm2 * sigma_mm / 10.0,
        rows=len(rows),
    )
    return p, truth
