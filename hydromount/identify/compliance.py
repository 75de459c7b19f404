"""Chamber compliance regression: p − p_atm = Σ c_k V^e_k (Eqs. 15–16) from bench tests.

The fit is the paper's multiple regression: ordinary least squares of the gauge pressure [kPa]
on the power terms V^e_k [cc^e] (an exponent 0 adds an offset: a gauge's zero error), by the
numerically sound solver of :mod:`hydromount.identify.regression` (scaled columns, Householder
QR, iterative refinement; never the normal equations).  Any OLS on the same data reproduces the
coefficients; the standard errors are s² (AᵀA)⁻¹ with s² = RSS/(n − p), from lmfit.  Files of
one chamber are fitted together; repeated runs (loading, unloading) are fitted together and
their spread is reported (:class:`RunSpread`).

Coefficients are kept in kPa per cc^e as in the paper and the parameter file; the SI law is
:meth:`ComplianceFit.to_chamber` (a :class:`hydromount.params.Chamber`, whose ``gauge_pa``,
``compliance`` C(V) = dV/dp and ``volume_m3`` V(p) take and give SI).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from ..datasets.compliance import ComplianceData
from ..errors import InputError, LeftOutRow
from ..laws import CC_M3, KPA_PA
from ..params import SCHEMA, Chamber
from .regression import LinearFit, RankDeficient, linear_least_squares

__all__ = [
    "PAPER_EXPONENTS",
    "ComplianceFit",
    "RunSpread",
    "fit_compliance",
    "format_exponent",
    "parse_exponents",
]

#: The exponents of the paper's laws, the default per chamber: Eq. (15) and Eq. (16).
PAPER_EXPONENTS = {"upper": (1.0, 7.0 / 6.0), "lower": (2.5, 6.0, 6.5)}
_GRID = 200


def format_exponent(e: float) -> str:
    """``7/6`` for 1.1666…, ``2.5`` for 2.5, ``1`` for 1.0 (fractions up to twelfths)."""
    f = Fraction(e).limit_denominator(12)
    if abs(float(f) - e) < 1e-12 and f.denominator not in (1, 2):
        return f"{f.numerator}/{f.denominator}"
    return f"{e:.10g}"


def _term(e: float) -> str:
    return "offset" if e == 0 else ("V" if e == 1 else f"V^({format_exponent(e)})")


def parse_exponents(text: str) -> tuple[float, ...] | str:
    """Parse ``"1,7/6"`` (numbers or fractions, comma-separated) or ``"auto"``.

    Raises
    ------
    InputError
        If an item is not a number or fraction, is negative, or is repeated.
    """
    if text.strip().lower() == "auto":
        return "auto"
    out = []
    for item in text.split(","):
        item = item.strip()
        try:
            value = float(Fraction(item))
        except (ValueError, ZeroDivisionError):
            raise InputError(
                f"--exponents: '{item}' is not a number or fraction: expected e.g. "
                "'1,7/6' or 'auto'"
            ) from None
        out.append(value)
    return _check_exponents(out)


def _check_exponents(exponents: Sequence[float]) -> tuple[float, ...]:
    exps = tuple(float(e) for e in exponents)
    if not exps:
        raise InputError("no exponents given: expected e.g. '1,7/6' or 'auto'")
    for e in exps:
        if not np.isfinite(e) or e < 0:
            raise InputError(f"exponent {e!r}: expected a finite number ≥ 0 (0 is an offset)")
    if len(set(exps)) != len(exps):
        raise InputError(f"exponents {', '.join(map(format_exponent, exps))}: each only once")
    return exps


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
        v = np.asarray(volume_cc, dtype=float)
        return np.power(v[..., None], np.asarray(self.exponents)) @ np.asarray(
            self.coefficients_kPa
        )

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
    def to_dict(self) -> dict:
        """The ``fit compliance --json`` object (DESIGN.md keys first, then more)."""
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
def _gather(datasets: Sequence[ComplianceData]):
    several = len(datasets) > 1
    v, p, lines, runs, left = [], [], [], [], []
    for d in datasets:
        tag = f"{Path(d.path).name}: " if several else ""
        v.append(d.volume_m3 / CC_M3)
        p.append(d.gauge_pa / KPA_PA)
        lines.append(d.lines)
        for r in d.run:
            label = r if r else "(no run)"
            runs.append(f"{Path(d.path).name}:{label}" if several else r)
        left += [LeftOutRow(r.row, tag + r.reason) for r in d.rows_left_out]
    return np.concatenate(v), np.concatenate(p), np.concatenate(lines), runs, left


def fit_compliance(
    data: ComplianceData | Sequence[ComplianceData],
    exponents: Sequence[float] | str | None = None,
    confidence: float | None = None,
    solver: str = "qr",
) -> ComplianceFit:
    """Fit p − p_atm = Σ c_k V^e_k (Eqs. 15–16) to one chamber's compliance tests.

    Parameters
    ----------
    data : ComplianceData or sequence of ComplianceData
        One or more tests of the same chamber (fitted together).
    exponents : sequence of float, "auto" or None
        The exponents e_k (0 adds an offset term); ``"auto"`` chooses 1 to 3 terms V^(k/6) by
        BIC (:mod:`hydromount.identify.compliance_select`); None (default) takes the paper's
        law for the chamber: (1, 7/6) upper, Eq. (15); (2.5, 6, 6.5) lower, Eq. (16).
    confidence : float, optional
        Level (e.g. 0.95) of t-based confidence intervals on the coefficients.
    solver : {"qr", "lmfit"}
        Where the standard errors come from: ``qr`` (default), s²(AᵀA)⁻¹ from the QR factor
        of the scaled basis, or ``lmfit``'s covariance of the same least-squares problem in
        scaled coordinates (same numbers to ≥ 7 digits; importing lmfit costs 1.5–2.5 s).

    Returns
    -------
    ComplianceFit

    Raises
    ------
    InputError
        Files of different chambers; bad exponents; fewer usable readings than terms; terms
        that are linearly dependent on the readings; an ``auto`` search that finds no law.

    Notes
    -----
    A reading with V < 0 (sight-glass noise near zero) is left out and reported when a
    non-integer exponent makes V^e undefined.
    """
    datasets = [data] if isinstance(data, ComplianceData) else list(data)
    if not datasets:
        raise InputError("no compliance data to fit")
    chambers = {d.chamber for d in datasets}
    if len(chambers) > 1:
        listing = ", ".join(f"{d.path} ({d.chamber})" for d in datasets)
        raise InputError(f"files of different chambers cannot be fitted together: {listing}")
    chamber = datasets[0].chamber
    if confidence is not None and not 0.0 < confidence < 1.0:
        raise InputError(f"confidence level {confidence!r}: expected a number between 0 and 1")
    v, p, lines, runs, left = _gather(datasets)
    sources = [d.path for d in datasets]

    if isinstance(exponents, str):
        exps = parse_exponents(exponents)
    else:
        exps = _check_exponents(PAPER_EXPONENTS[chamber] if exponents is None else exponents)
    auto = exps == "auto"

    non_integer = auto or any(e != int(e) for e in exps)
    keep = np.ones(len(v), dtype=bool)
    if non_integer:
        for i in np.flatnonzero(v < 0):
            keep[i] = False
            src = f"{Path(_source_of(i, datasets)).name}: " if len(datasets) > 1 else ""
            left.append(
                LeftOutRow(
                    int(lines[i]),
                    f"{src}volume {v[i]:.4g} cc is negative: V^e with a non-integer exponent "
                    "is not real",
                )
            )
    v, p, lines = v[keep], p[keep], lines[keep]
    runs = [r for r, k in zip(runs, keep, strict=True) if k]

    selection = None
    if auto:
        from .compliance_select import select_exponents

        if not np.any(v > 0):
            raise InputError("no reading with a positive volume: nothing to fit", file=sources[0])
        try:
            sel = select_exponents(v, p)
        except ValueError as exc:
            raise InputError(f"--exponents auto: {exc}", file=sources[0]) from None
        exps = sel.exponents
        selection = sel.to_dict()

    n_terms = len(exps)
    if len(v) <= n_terms:
        raise InputError(
            f"{len(v)} usable readings for {n_terms} terms: need at least {n_terms + 1}",
            file=sources[0],
        )
    design = np.power(v[:, None], np.asarray(exps))
    names = [_term(e) for e in exps]
    try:
        reg = linear_least_squares(design, p, names=names, solver=solver)
    except RankDeficient as exc:
        raise InputError(
            f"the law cannot be determined from these readings: {exc}", file=sources[0]
        ) from None

    fit_cov = reg.covariance
    ci = reg.confidence_intervals(confidence) if confidence is not None else None
    run_spread, max_diff = _runs(v, p, reg.residuals, runs, exps)
    c_pos, c_min = _compliance_check(v, exps, reg.coefficients)
    # per file (the reason starts with the file name when there are several), then by line
    left.sort(key=lambda r: (r.reason.split(": ", 1)[0] if len(datasets) > 1 else "", r.row))
    return ComplianceFit(
        chamber=chamber,
        exponents=tuple(float(e) for e in exps),
        coefficients_kPa=tuple(float(c) for c in reg.coefficients),
        stderr_kPa=tuple(float(s) for s in reg.stderr),
        covariance=fit_cov,
        volume_range_cc=(float(v.min()), float(v.max())),
        pressure_range_kPa=(float(p.min()), float(p.max())),
        rows_used=len(v),
        rows_left_out=left,
        rms_residual_kPa=reg.rms_residual,
        dof=reg.dof,
        runs=run_spread,
        max_run_curve_difference_kPa=max_diff,
        confidence=confidence,
        confidence_intervals_kPa=ci,
        compliance_positive=c_pos,
        min_compliance_cc_per_kPa=c_min,
        selection=selection,
        sources=sources,
        solver=solver,
        solver_result=reg.solver_result,
        regression=reg,
        volume_cc=v,
        gauge_kPa=p,
        residual_kPa=reg.residuals,
        run_labels=runs,
    )


def _source_of(i: int, datasets: Sequence[ComplianceData]) -> str:
    for d in datasets:
        if i < len(d):
            return d.path
        i -= len(d)
    return datasets[-1].path  # pragma: no cover


def _runs(v, p, residuals, runs, exps):
    """Per-run spread: residual statistics and the runs' own fitted curves."""
    labels = list(dict.fromkeys(runs))
    if len(labels) < 2:
        return [], None
    out, curves, ranges = [], [], []
    for label in labels:
        idx = np.array([i for i, r in enumerate(runs) if r == label])
        res = residuals[idx]
        coefs = None
        if len(idx) > len(exps):
            try:
                own = linear_least_squares(
                    np.power(v[idx, None], np.asarray(exps)), p[idx], solver="qr"
                )
                coefs = tuple(float(c) for c in own.coefficients)
            except (RankDeficient, ValueError):
                coefs = None
        vr = (float(v[idx].min()), float(v[idx].max()))
        out.append(
            RunSpread(
                run=label,
                rows=len(idx),
                rms_residual_kPa=float(np.sqrt(np.mean(res**2))),
                mean_residual_kPa=float(np.mean(res)),
                coefficients_kPa=coefs,
                volume_range_cc=vr,
            )
        )
        if coefs is not None:
            curves.append(coefs)
            ranges.append(vr)
    if len(curves) < 2:
        return out, None
    lo = max(r[0] for r in ranges)
    hi = min(r[1] for r in ranges)
    if not lo < hi:
        lo, hi = min(r[0] for r in ranges), max(r[1] for r in ranges)
    grid = np.linspace(lo, hi, _GRID)
    basis = np.power(grid[:, None], np.asarray(exps))
    values = np.array([basis @ np.asarray(c) for c in curves])
    return out, float(np.max(values.max(axis=0) - values.min(axis=0)))


def _compliance_check(v, exps, coefs) -> tuple[bool, float | None]:
    """Is dV/dp > 0 at 200 volumes from the smallest positive volume to the largest?

    Returns the verdict and the smallest compliance there [cc/kPa] (None when not positive).
    """
    positive = v[v > 0]
    if positive.size == 0:
        return False, None
    grid = np.linspace(positive.min(), positive.max(), _GRID)
    e = np.asarray(exps)
    c = np.asarray(coefs)
    nz = e != 0
    slope = (c[nz] * e[nz] * grid[:, None] ** (e[nz] - 1.0)).sum(axis=1)  # kPa/cc
    if not np.all(slope > 0):
        return False, None
    return True, float(np.min(1.0 / slope))
