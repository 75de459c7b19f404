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
from pathlib import Path

import numpy as np

from ..components.chambers import power_series
from ..datasets.compliance import ComplianceData
from ..datasets.provenance import merged_metadata
from ..errors import InputError, LeftOutRow
from ..laws import CC_M3, KPA_PA
from ..plausibility import check_compliance
from .compliance_result import ComplianceFit, RunSpread
from .exponents import _check_exponents, _term, format_exponent, parse_exponents
from .regression import RankDeficient, linear_least_squares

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


def _gather(datasets: Sequence[ComplianceData]):
    several = len(datasets) > 1
    v, p, lines, runs, left = [], [], [], [], []
    for d in datasets:
        tag = f"{Path(d.path).name}: " if several else ""
        v.append(d.volume_m3 / CC_M3)
        p.append(d.gauge_pa / KPA_PA)
        lines.append(d.lines)
        if several:
            runs += [f"{Path(d.path).name}:{r if r else '(no run)'}" for r in d.run]
        else:
            runs += d.run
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
    for d in datasets:
        check_compliance(d)  # finite, plausible readings (names the file and row)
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
            f"{len(v)} usable readings for {n_terms} terms: need at least {n_terms + 1} "
            "(fewer exponents, --exponents, or more readings)",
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
        metadata=merged_metadata([d.all_metadata for d in datasets]),
    )


def _source_of(i: int, datasets: Sequence[ComplianceData]) -> str:
    """The file of reading ``i`` of the readings of all the files, one file after another."""
    for d in datasets[:-1]:
        if i < len(d):
            return d.path
        i -= len(d)
    return datasets[-1].path


def _runs(v, p, residuals, runs, exps):
    """Per-run spread: residual statistics and the runs' own fitted curves."""
    labels = list(dict.fromkeys(runs))
    if len(labels) < 2:
        return [], None
    lookup = {label: code for code, label in enumerate(labels)}  # first-seen order
    run_codes = np.fromiter((lookup[r] for r in runs), dtype=int, count=len(runs))
    out, curves, ranges = [], [], []
    for code, label in enumerate(labels):
        idx = np.flatnonzero(run_codes == code)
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
    slope = power_series(grid, exps, coefs, slope=True)[1]  # kPa/cc (Eqs. 15–16)
    if not np.all(slope > 0):
        return False, None
    return True, float(np.min(1.0 / slope))
