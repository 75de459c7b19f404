"""The result of a chamber compliance fit: law, errors, runs, table, fragment (Eqs. 15–16)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..components.chambers import power_series
from ..errors import LeftOutRow
from ..params import SCHEMA, Chamber
from .exponents import _term, format_exponent
from .regression import LinearFit

__all__ = ["ComplianceFit", "RunSpread"]


@dataclass
class RunSpread:
    """How one run (loading, unloading, a repeat) sits against the joint fit.

    Attributes
    ----------
    run : str
        The run label (with the file name when several files were fitted).
    rows : int
        Readings of this run used in the fit.
    rms_residual_kPa : float
        rms of the joint fit's residuals on this run [kPa].
    mean_residual_kPa : float
        Mean residual on this run: loading and unloading of opposite sign show hysteresis [kPa].
    coefficients_kPa : tuple of float or None
        The same law fitted to this run alone (None with too few readings) [kPa/cc^e].
    volume_range_cc : (float, float)
        The run's volume range [cc].
    """

    run: str
    rows: int
    rms_residual_kPa: float
    mean_residual_kPa: float
    coefficients_kPa: tuple[float, ...] | None
    volume_range_cc: tuple[float, float]

    def to_dict(self) -> dict:
        d = {
            "run": self.run,
            "rows": self.rows,
            "rms_residual_kPa": self.rms_residual_kPa,
            "mean_residual_kPa": self.mean_residual_kPa,
            "volume_range_cc": list(self.volume_range_cc),
        }
        if self.coefficients_kPa is not None:
            d["coefficients_kPa"] = list(self.coefficients_kPa)
        return d


@dataclass
class ComplianceFit:
    """A fitted chamber law p − p_atm = Σ c_k V^e_k [kPa, cc] with its uncertainty and data.

    Attributes
    ----------
    chamber : str
        ``upper`` or ``lower``.
    exponents : tuple of float
        e_k [-].
    coefficients_kPa, stderr_kPa : tuple of float
        c_k and their standard errors [kPa/cc^e].
    covariance : numpy.ndarray
        Covariance of the coefficients [kPa²/cc^(e_i+e_j)].
    volume_range_cc, pressure_range_kPa : (float, float)
        Range of the readings used [cc], [kPa gauge].
    rows_used : int
    rows_left_out : list of LeftOutRow
        By the reader and by the fit, each with its reason.
    rms_residual_kPa : float
        sqrt(RSS/n) [kPa].
    dof : int
        n − p.
    runs : list of RunSpread
        One per run (empty when there is a single run).
    max_run_curve_difference_kPa : float or None
        Largest difference between the runs' own fitted curves over the volumes all runs cover
        [kPa]; None with fewer than two runs fitted alone.
    confidence : float or None
        Level of ``confidence_intervals_kPa``.
    confidence_intervals_kPa : numpy.ndarray or None
        (p, 2) t-based intervals c ± t·stderr (exact for the linear model).
    compliance_positive : bool
        dV/dp > 0 at 200 volumes over the positive part of the data range.
    min_compliance_cc_per_kPa : float or None
        The smallest dV/dp there [cc/kPa]; None when it is not positive.
    selection : dict or None
        What ``exponents="auto"`` tried and chose.
    sources : list of str
        The files.
    solver : str
    solver_result : lmfit.minimizer.MinimizerResult or None
        lmfit's own result (scaled coordinates).
    regression : LinearFit
    volume_cc, gauge_kPa, residual_kPa : numpy.ndarray
        The readings used and their residuals [cc], [kPa].
    run_labels : list of str
        Run of each reading used.
    metadata : dict
        The test files' metadata lines (specimen, operator, temperature, ...), merged.
    """

    chamber: str
    exponents: tuple[float, ...]
    coefficients_kPa: tuple[float, ...]
    stderr_kPa: tuple[float, ...]
    covariance: np.ndarray
    volume_range_cc: tuple[float, float]
    pressure_range_kPa: tuple[float, float]
    rows_used: int
    rows_left_out: list[LeftOutRow]
    rms_residual_kPa: float
    dof: int
    runs: list[RunSpread]
    max_run_curve_difference_kPa: float | None
    confidence: float | None
    confidence_intervals_kPa: np.ndarray | None
    compliance_positive: bool
    min_compliance_cc_per_kPa: float | None
    selection: dict | None
    sources: list[str]
    solver: str
    solver_result: Any
    regression: LinearFit
    volume_cc: np.ndarray = field(repr=False)
    gauge_kPa: np.ndarray = field(repr=False)
    residual_kPa: np.ndarray = field(repr=False)
    run_labels: list[str] = field(repr=False, default_factory=list)
    metadata: dict[str, Any] = field(repr=False, default_factory=dict)

    # ------------------------------------------------------------------ the law
    @property
    def law(self) -> str:
        """The law as text, ``p − p_atm [kPa] = c1·V^1 + c2·V^(7/6)  (V in cc)``."""
        terms = []
        for e, c in zip(self.exponents, self.coefficients_kPa, strict=True):
            v = "" if e == 0 else ("·V" if e == 1 else f"·V^({format_exponent(e)})")
            terms.append(f"{c:+.6g}{v}")
        return "p − p_atm [kPa] = " + " ".join(terms).lstrip("+") + "   (V in cc)"

    def gauge_kpa(self, volume_cc) -> np.ndarray:
        """p − p_atm of the fitted law [kPa] at volumes [cc]."""
        return np.array(power_series(volume_cc, self.exponents, self.coefficients_kPa)[0])[()]

    def to_chamber(self) -> Chamber:
        """The fitted law as a :class:`hydromount.params.Chamber` (SI methods, stored units)."""
        return Chamber(
            exponents=tuple(self.exponents),
            coefficients_kPa=tuple(self.coefficients_kPa),
            volume_range_cc=tuple(self.volume_range_cc),
            stderr_kPa=tuple(self.stderr_kPa),
            covariance_kPa2=tuple(tuple(float(x) for x in row) for row in self.covariance),
        )

    # ------------------------------------------------------------------ output
    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            chamber=self.chamber,
            law=self.law,
            rows_used=self.rows_used,
            rms_residual_kPa=self.rms_residual_kPa,
        )

    def to_pandas(self):
        """The readings fitted: ``volume [cc]``, ``p_gauge [kPa]``, ``residual [kPa]``, ``run``."""
        from .._frames import frame

        return frame(
            {
                "volume [cc]": self.volume_cc,
                "p_gauge [kPa]": self.gauge_kPa,
                "residual [kPa]": self.residual_kPa,
                "run": list(self.run_labels) if self.run_labels else [""] * len(self.volume_cc),
            }
        )

    def to_dict(self) -> dict:
        """The ``fit compliance --json`` object (the keys of docs/cli.md first, then more)."""
        d: dict[str, Any] = {
            "chamber": self.chamber,
            "exponents": list(self.exponents),
            "coefficients_kPa": list(self.coefficients_kPa),
            "stderr_kPa": list(self.stderr_kPa),
            "volume_range_cc": list(self.volume_range_cc),
            "rows_used": self.rows_used,
            "rows_left_out": [r.to_dict() for r in self.rows_left_out],
            "rms_residual_kPa": self.rms_residual_kPa,
            "covariance_kPa2": self.covariance.tolist(),
            "pressure_range_kPa": list(self.pressure_range_kPa),
            "dof": self.dof,
            "law": self.law,
            "compliance_positive": self.compliance_positive,
            "min_compliance_cc_per_kPa": self.min_compliance_cc_per_kPa,
            "runs": [r.to_dict() for r in self.runs],
            "max_run_curve_difference_kPa": self.max_run_curve_difference_kPa,
            "sources": list(self.sources),
            "solver": self.solver,
        }
        if self.confidence is not None:
            d["confidence"] = {
                "level": self.confidence,
                "method": "t-based: c ± t(1 − α/2, n − p)·stderr (exact for linear OLS)",
                "intervals_kPa": self.confidence_intervals_kPa.tolist(),
            }
        if self.selection is not None:
            d["selection"] = self.selection
        return d

    def summary(self) -> str:
        """A printed table with units: law, coefficients ± stderr, data range, rows, residual."""
        name = {"upper": "upper chamber (C_1)", "lower": "lower chamber (C_2)"}[self.chamber]
        out = [
            f"fit compliance: {name}, {self.rows_used} readings from "
            + ", ".join(Path(s).name for s in self.sources),
            f"law:  {self.law}",
            f"      ordinary least squares (scaled QR); standard errors from {self.solver}",
            "",
        ]
        head = f"  {'term':10} {'coefficient [kPa/cc^e]':>24} {'std. error':>12}"
        if self.confidence is not None:
            head += f"   {f'{self.confidence:.0%} interval (t)':>28}"
        out.append(head)
        for i, (e, c, s) in enumerate(
            zip(self.exponents, self.coefficients_kPa, self.stderr_kPa, strict=True)
        ):
            term = _term(e)
            row = f"  {term:10} {c:>24.6g} {s:>12.3g}"
            if self.confidence is not None:
                lo, hi = self.confidence_intervals_kPa[i]
                row += f"   {f'{lo:.5g} .. {hi:.5g}':>28}"
            out.append(row)
        v0, v1 = self.volume_range_cc
        p0, p1 = self.pressure_range_kPa
        n_left = len(self.rows_left_out)
        out += [
            "",
            f"data range:    V {v0:.4g} .. {v1:.4g} cc,  p − p_atm {p0:.4g} .. {p1:.4g} kPa",
            f"rows used:     {self.rows_used} ({n_left} left out)",
        ]
        out += [f"  line {r.row}: {r.reason}" for r in self.rows_left_out]
        s_res = self.regression.residual_std
        out.append(
            f"rms residual:  {self.rms_residual_kPa:.4g} kPa "
            f"(s = {s_res:.4g} kPa, {self.dof} degrees of freedom)"
        )
        if self.runs:
            out.append("runs:")
            for r in self.runs:
                out.append(
                    f"  {r.run:14} {r.rows:4d} readings, rms residual {r.rms_residual_kPa:.3g} kPa,"
                    f" mean residual {r.mean_residual_kPa:+.3g} kPa"
                )
            if self.max_run_curve_difference_kPa is not None:
                out.append(
                    "  largest difference between the runs' own fitted curves: "
                    f"{self.max_run_curve_difference_kPa:.3g} kPa"
                )
        if self.compliance_positive:
            out.append(
                "compliance:    dV/dp positive over the data range "
                f"(smallest {self.min_compliance_cc_per_kPa:.4g} cc/kPa)"
            )
        else:
            out.append(
                "compliance:    WARNING: dV/dp is not positive everywhere over the data range; "
                "the simulator cannot use this law there"
            )
        if self.selection is not None:
            sel = self.selection
            out.append(
                f"exponents:     chosen by BIC from {sel['laws_tried']} laws "
                f"({sel['rejected_non_positive_compliance']} rejected for dV/dp ≤ 0, "
                f"{sel['rejected_dependent_terms']} for dependent terms)"
            )
        return "\n".join(out)

    def to_fragment(self, date: str | None = None) -> dict:
        """A parameter-file fragment: ``schema``, the chamber section and its provenance.

        The provenance sits under ``[provenance.upper_chamber]`` (or ``lower_chamber``) so that
        fragments of several fits can be joined without clashing.
        """
        from ..datasets.provenance import file_record, now_iso

        section = f"{self.chamber}_chamber"
        prov: dict[str, Any] = {
            "sources": [file_record(s) for s in self.sources],
            "date": date or now_iso(),
            "fit": {
                "command": "fit compliance",
                "method": "ordinary least squares of p − p_atm [kPa] on V^e [cc^e], scaled "
                "Householder QR with iterative refinement",
                "standard_errors": f"s²(AᵀA)⁻¹, s² = RSS/(n − p), from {self.solver}",
                "exponents": [format_exponent(e) for e in self.exponents],
            },
            "uncertainties": {
                "stderr_kPa": list(self.stderr_kPa),
                "covariance_kPa2": self.covariance.tolist(),
                "rms_residual_kPa": self.rms_residual_kPa,
                "dof": self.dof,
            },
            "data_range": {
                "volume_range_cc": list(self.volume_range_cc),
                "pressure_range_kPa": list(self.pressure_range_kPa),
            },
            "rows_used": self.rows_used,
            "rows_left_out": [r.to_dict() for r in self.rows_left_out],
        }
        if self.metadata:
            prov["metadata"] = dict(self.metadata)
        if self.selection is not None:
            prov["fit"]["selection"] = {k: v for k, v in self.selection.items() if k != "ranking"}
        if self.confidence is not None:
            prov["uncertainties"]["confidence_level"] = self.confidence
            prov["uncertainties"]["confidence_intervals_kPa"] = (
                self.confidence_intervals_kPa.tolist()
            )
        if self.max_run_curve_difference_kPa is not None:
            prov["uncertainties"]["max_run_curve_difference_kPa"] = (
                self.max_run_curve_difference_kPa
            )
        return {
            "schema": SCHEMA,
            section: self.to_chamber().to_dict(),
            "provenance": {section: prov},
        }


# ---------------------------------------------------------------------- the fit
