"""Inertia-track resistance: fit Δp–q laws to steady-flow tests and C_du by Eq. (17).

One fit per channel and path (Table 1) over all the files given for it.  Three laws, all of the
form Δp = a q + k sign(q)|q|^n of :func:`hydromount.components.track.path_drop`:

``quadratic`` (default, Table 1)
    Δp = k q|q|, ordinary least squares through the origin, so that any OLS on the same data
    reproduces it.
``linear-quadratic``
    Δp = a q + b q|q|, linear least squares.
``power``
    Δp = k |q|^n sign q, nonlinear least squares (lmfit, Levenberg–Marquardt) started from the
    log–log line.

The fit works in the paper's units (q in lpm, Δp in kPa).  ``weights="relative"`` minimizes the
relative residuals (Δp − Δp̂)/Δp̂ instead of the absolute ones, so the high-q readings, whose
absolute errors are largest, do not dominate (the paper notes that its regression does).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .. import laws
from ..datasets.provenance import merged_metadata
from ..datasets.track import TrackData
from ..errors import InputError, LeftOutRow
from ..plausibility import check_track
from ._track_solvers import confidence_intervals, fit_linear, fit_power, model
from .track_result import TrackFit, TrackFits, summarize

__all__ = ["LAWS", "WEIGHTS", "TrackFit", "TrackFits", "fit_track", "summarize"]

LAWS = ("quadratic", "power", "linear-quadratic")
WEIGHTS = ("none", "relative")


def _group(datas: Sequence[TrackData]) -> dict[tuple[str, int], list[TrackData]]:
    groups: dict[tuple[str, int], list[TrackData]] = {}
    seen: set[str] = set()
    for d in datas:
        real = str(Path(d.source).resolve())
        if real in seen:
            raise InputError("the same file is given twice", file=d.source)
        seen.add(real)
        groups.setdefault((d.channel, d.path), []).append(d)
    for group in groups.values():
        first = group[0]
        for d in group[1:]:
            for attr, label in (
                ("length_m", "length"),
                ("area_m2", "area"),
                ("density_kg_m3", "density"),
            ):
                a, b = getattr(first, attr), getattr(d, attr)
                if not math.isclose(a, b, rel_tol=1e-9):
                    raise InputError(
                        f"metadata '{label}' is {b:.6g} (SI) here but {a:.6g} in {first.source}, "
                        f"another file of path {first.name}",
                        file=d.source,
                    )
    return groups


def fit_track(
    datas: TrackData | Sequence[TrackData],
    law: str = "quadratic",
    weights: str = "none",
    confidence: float | None = None,
) -> TrackFits:
    """Fit a Δp–q law to each channel and path of the given steady-flow tests.

    Parameters
    ----------
    datas : TrackData or sequence of TrackData
        Tests as read by :func:`hydromount.datasets.track.read_track`; files of one channel and
        path are fitted together.
    law : {"quadratic", "power", "linear-quadratic"}
        The resistance law (see the module docstring); default Table 1's Δp = k q|q|.
    weights : {"none", "relative"}
        ``none``: OLS on Δp.  ``relative``: residuals weighted by 1/|Δp̂| (readings with q = 0
        carry no relative information and are left out with a reason).
    confidence : float, optional
        Confidence level (e.g. 0.95) for intervals of the coefficients.

    Returns
    -------
    TrackFits
        A list of TrackFit, one per (channel, path), in the order first met, with
        ``to_pandas()`` (one row per path), ``summary()`` and ``to_dict()``.

    Raises
    ------
    InputError
        For an unknown law or weights, inconsistent metadata between files of one path, the
        same file twice, too few rows, or a failed nonlinear fit (with the solver's message).

    Notes
    -----
    Standard errors are s² (AᵀA)⁻¹ (s² = RSS/(n − p) of the weighted residuals) for the linear
    laws, computed by QR on scaled columns; lmfit's for the power law.  C_du by Eq. (17),
    C_du = (ρ / (2 k A²))^(1/2), with σ_C = C_du σ_k / (2 k).

    OLS's s² (AᵀA)⁻¹ assumes readings of equal variance.  Flowmeters and transducers err in
    proportion to their reading, and then it is optimistic: for the three-meter test of
    section 3.2 with 1 % relative noise it is ~3× too small, because the few highest readings
    carry the fit.  ``weights="relative"`` both spreads the weight over the range and gives
    honest standard errors for such noise (``tests/identify/test_track.py`` shows both).
    """
    if law not in LAWS:
        raise InputError(f"unknown law '{law}': expected one of {', '.join(LAWS)}")
    if weights not in WEIGHTS:
        raise InputError(f"unknown weights '{weights}': expected one of {', '.join(WEIGHTS)}")
    if confidence is not None and not 0 < confidence < 1:
        raise InputError(f"confidence {confidence} must be between 0 and 1")
    if isinstance(datas, TrackData):
        datas = [datas]
    if not datas:
        raise InputError("no track files given")
    for d in datas:
        check_track(d)  # plausible length, area, density; finite q, Δp (names file and row)
    return TrackFits(_fit_one(group, law, weights, confidence) for group in _group(datas).values())


def _fit_one(group: list[TrackData], law: str, weights: str, confidence) -> TrackFit:
    first = group[0]
    left: list[LeftOutRow] = []
    qs, dps = [], []
    for d in group:
        name = Path(d.source).name
        mine = list(d.rows_left_out)
        q, dp = d.q_m3_s / laws.LPM_M3_S, d.dp_pa / laws.KPA_PA
        keep = np.ones(len(q), dtype=bool)
        if weights == "relative":
            keep = q != 0
            mine += [
                LeftOutRow(int(line), "q = 0 carries no weight in a relative fit")
                for line in d.lines[~keep]
            ]
        left += [LeftOutRow(r.row, f"{name}: {r.reason}") for r in sorted(mine, key=_row)]
        qs.append(q[keep])
        dps.append(dp[keep])
    q, dp = np.concatenate(qs), np.concatenate(dps)
    where = f"path {first.name}"
    n_coef = 2 if law != "quadratic" else 1
    if len(q) <= n_coef:
        raise InputError(
            f"{where}: {len(q)} usable rows for {n_coef} coefficients: need at least {n_coef + 1}",
            file=first.source,
        )
    distinct = np.unique(np.abs(q))
    if law != "quadratic" and len(distinct) < n_coef:  # k and n (or a and b) from one |q|
        raise InputError(
            f"{where}: the {law} law has {n_coef} coefficients but the readings have "
            f"{len(distinct)} distinct |q| ({distinct[0]:.4g} lpm): a curve needs at least "
            f"{n_coef} flows",
            file=", ".join(sorted({str(d.source) for d in group})),
        )
    if law == "power":
        try:
            keys, beta, cov, result = fit_power(q, dp, weights, where)
        except InputError as exc:  # name the file(s), as every other error here does
            if exc.file is not None:
                raise
            files = ", ".join(sorted({str(d.source) for d in group}))
            raise InputError(exc.message, file=files) from None
    else:
        keys, beta, cov, result = fit_linear(law, q, dp, weights)
    coefs = {k: float(v) for k, v in zip(keys, beta, strict=True)}
    stderr = {k: float(math.sqrt(cov[i, i])) for i, k in enumerate(keys)}
    qmax = float(np.max(np.abs(q)))
    if law == "power":
        kn, n = coefs["k_kPa_per_lpm_n"], coefs["exponent"]
        k2 = kn * qmax ** (n - 2.0)
        grad = np.array([qmax ** (n - 2.0), k2 * math.log(qmax)])
        k2_se = float(math.sqrt(max(grad @ cov @ grad, 0.0)))
    else:
        k2, k2_se = coefs["k_kPa_per_lpm2"], stderr["k_kPa_per_lpm2"]
    if not k2 > 0:
        raise InputError(
            f"{where}: the fitted quadratic coefficient {k2:.4g} kPa/lpm² is not positive"
        )
    cdu = laws.discharge_coefficient(laws.k_kpa_lpm_to_si(k2), first.area_m2, first.density_kg_m3)
    residual = dp - model(law, coefs, q)
    return TrackFit(
        channel=first.channel,
        path=first.path,
        length_cm=first.length_m / laws.CM_M,
        area_cm2=first.area_m2 / laws.CM2_M2,
        density_kg_m3=first.density_kg_m3,
        law=law,
        weights=weights,
        coefficients=coefs,
        stderr=stderr,
        covariance=np.asarray(cov),
        k_kPa_per_lpm2=float(k2),
        k_stderr_kPa_per_lpm2=k2_se,
        discharge_coefficient=cdu,
        discharge_coefficient_stderr=cdu * k2_se / (2.0 * k2),
        flow_range_lpm=(float(np.min(np.abs(q))), qmax),
        dp_range_kPa=(float(np.min(np.abs(dp))), float(np.max(np.abs(dp)))),
        rows_used=len(q),
        rows_left_out=left,
        rms_residual_kPa=float(np.sqrt(np.mean(residual**2))),
        sources=[d.source for d in group],
        metadata=merged_metadata([d.all_metadata for d in group]),
        result=result,
        q_lpm=q,
        dp_kPa=dp,
        out_of_range_q_lpm=np.concatenate([d.out_of_range_q_m3_s for d in group]) / laws.LPM_M3_S,
        out_of_range_dp_kPa=np.concatenate([d.out_of_range_dp_pa for d in group]) / laws.KPA_PA,
        confidence=None
        if confidence is None
        else confidence_intervals(keys, beta, cov, len(q) - len(keys), confidence),
    )


def _row(r: LeftOutRow) -> int:
    return r.row
