"""Parameter fragments written by the bench fits (``fit track -o``, ``fit rubber -o``).

A fragment is a parameter file with only some sections, plus its ``[provenance]``: which files
(with their SHA-256), which fit and settings, when, the uncertainties and the data ranges.
``hydromount build`` joins fragments into one parameter file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ..datasets.provenance import file_record, now_iso
from ..errors import InputError
from ..params import SCHEMA
from .rubber import RubberFit
from .track import TrackFit

__all__ = ["rubber_fragment", "track_fragment"]


def track_fragment(fits: Sequence[TrackFit]) -> dict[str, Any]:
    """The track fragment of one ``fit track`` call: ``[fluid]``, ``[[track.paths]]``, provenance.

    Raises
    ------
    InputError
        If the paths were tested with different fluid densities (one ``[fluid]`` section).
    """
    if not fits:
        raise InputError("no track fits to write")
    rho = fits[0].density_kg_m3
    for f in fits[1:]:
        if not math.isclose(f.density_kg_m3, rho, rel_tol=1e-9):
            raise InputError(
                f"path {f.name} was tested at density {f.density_kg_m3:g} kg/m³ but "
                f"{fits[0].name} at {rho:g} kg/m³: one parameter file holds one fluid",
                file=f.sources[0],
            )
    files = [file_record(s) for f in fits for s in f.sources]
    uncertainties = {}
    for f in fits:
        u: dict[str, Any] = {"stderr": dict(f.stderr)}
        if f.law == "power":  # the secant k at |q|max behind C_du
            u["secant_k_kPa_per_lpm2"] = f.k_kPa_per_lpm2
            u["secant_k_stderr_kPa_per_lpm2"] = f.k_stderr_kPa_per_lpm2
        u["discharge_coefficient_stderr"] = f.discharge_coefficient_stderr
        u["rms_residual_kPa"] = f.rms_residual_kPa
        if len(f.covariance) > 1:
            u["covariance"] = [[float(x) for x in row] for row in f.covariance]
            u["covariance_order"] = list(f.coefficients)
        uncertainties[f.name] = u
    provenance = {
        "fit": "track",
        "files": files,
        "law": fits[0].law,
        "weights": fits[0].weights,
        "method": _method(fits[0]),
        "date": now_iso(),
        "uncertainties": uncertainties,
        "data_ranges": {
            f.name: {"flow_range_lpm": list(f.flow_range_lpm), "dp_range_kPa": list(f.dp_range_kPa)}
            for f in fits
        },
        "rows": {f.name: {"used": f.rows_used, "left_out": len(f.rows_left_out)} for f in fits},
    }
    metadata = {f.name: f.metadata for f in fits if f.metadata}
    if metadata:  # the test files' own lines: specimen, operator, temperature, date, ...
        provenance["metadata"] = metadata
    return {
        "schema": SCHEMA,
        "fluid": {"density_kg_m3": rho},
        "track": {"paths": [f.to_path().to_dict() for f in fits]},
        "provenance": provenance,
    }


def _method(fit: TrackFit) -> str:
    if fit.law == "power":
        return "nonlinear least squares (lmfit leastsq) from the log-log line"
    how = "ordinary" if fit.weights == "none" else "relative-weighted (1/|Δp̂|)"
    return f"{how} linear least squares, scaled columns and QR"


def rubber_fragment(fit: RubberFit) -> dict[str, Any]:
    """The rubber fragment: the ``[rubber]`` frequency table and its provenance."""
    return {
        "schema": SCHEMA,
        "rubber": fit.section(),
        "provenance": {
            "fit": "rubber",
            "files": [file_record(fit.source)],
            "method": "measured table, repeated frequencies averaged, linear interpolation",
            "form": fit.form,
            "date": now_iso(),
            "data_ranges": {
                "frequency_range_Hz": [float(fit.frequency_hz[0]), float(fit.frequency_hz[-1])]
            },
            "rows": {"used": fit.rows_used, "left_out": len(fit.rows_left_out)},
            "duplicates_averaged": list(fit.duplicates),
            **({"metadata": dict(fit.metadata)} if fit.metadata else {}),
        },
    }
