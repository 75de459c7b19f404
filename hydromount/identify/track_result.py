"""The result of :func:`~.track.fit_track`: one fitted Δp–q law per channel and path, with its
discharge coefficient C_du (Eq. 17), confidence intervals, table rows and summary."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError, LeftOutRow
from ..params import TrackPath
from ._track_solvers import model

__all__ = ["TrackFit", "TrackFits", "summarize"]

_FORMULA = {
    "quadratic": "Δp = k q|q|",
    "power": "Δp = k |q|^n sign(q)",
    "linear-quadratic": "Δp = a q + b q|q|",
}
_UNITS = {
    "k_kPa_per_lpm2": "kPa/lpm²",
    "linear_kPa_per_lpm": "kPa/lpm",
    "k_kPa_per_lpm_n": "kPa/lpm^n",
    "exponent": "",
}


@dataclass
class TrackFit:
    """The fitted resistance law of one inertia-track path.

    Attributes
    ----------
    channel : str
        Channel code.
    path : int
        1 or 2.
    length_cm, area_cm2 : float
        l_i [cm], A_i [cm^2].
    density_kg_m3 : float
        ρ used for C_du [kg/m^3].
    law, weights : str
        As passed to :func:`fit_track`.
    coefficients, stderr : dict of str to float
        The law's coefficients and standard errors under the parameter file's keys:
        ``k_kPa_per_lpm2`` [kPa/lpm²] (quadratic; b of linear-quadratic), ``linear_kPa_per_lpm``
        [kPa/lpm], ``k_kPa_per_lpm_n`` [kPa/lpm^n], ``exponent`` [-].
    covariance : numpy.ndarray
        Covariance of the coefficients, in the order of ``coefficients``.
    k_kPa_per_lpm2, k_stderr_kPa_per_lpm2 : float
        The quadratic coefficient behind C_du [kPa/lpm²]: k (quadratic), b (linear-quadratic,
        the high-flow limit of Δp/q²), or for the power law the secant Δp̂(q_max)/q_max² at the
        highest flow fitted (for n = 2 that is k itself).
    discharge_coefficient, discharge_coefficient_stderr : float
        C_du of Eq. (17) from that k, A_i and ρ, and its standard error (propagated) [-].
    flow_range_lpm, dp_range_kPa : (float, float)
        |q| and |Δp| range of the rows fitted [lpm], [kPa].
    rows_used : int
        Rows fitted.
    rows_left_out : list of LeftOutRow
        Rows the readers and the fit left out; the reason starts with the file's name.
    rms_residual_kPa : float
        Root mean square of Δp − Δp̂ [kPa].
    sources : list of str
        The files.
    result : object
        The solver's result: :class:`~hydromount.identify.regression.LinearFit` for the linear
        laws, lmfit's ``MinimizerResult`` for the power law.
    confidence : dict or None
        ``{"level": c, key: [low, high], ...}`` when asked for (t-distribution, n − p dof).
    q_lpm, dp_kPa : numpy.ndarray
        The rows fitted; ``out_of_range_q_lpm``, ``out_of_range_dp_kPa`` the readings left out
        for being outside their flowmeter's range (for plots).
    """

    channel: str
    path: int
    length_cm: float
    area_cm2: float
    density_kg_m3: float
    law: str
    weights: str
    coefficients: dict[str, float]
    stderr: dict[str, float]
    covariance: np.ndarray
    k_kPa_per_lpm2: float
    k_stderr_kPa_per_lpm2: float
    discharge_coefficient: float
    discharge_coefficient_stderr: float
    flow_range_lpm: tuple[float, float]
    dp_range_kPa: tuple[float, float]
    rows_used: int
    rows_left_out: list[LeftOutRow]
    rms_residual_kPa: float
    sources: list[str]
    result: Any
    q_lpm: np.ndarray
    dp_kPa: np.ndarray
    out_of_range_q_lpm: np.ndarray = field(default_factory=lambda: np.empty(0))
    out_of_range_dp_kPa: np.ndarray = field(default_factory=lambda: np.empty(0))
    confidence: dict[str, Any] | None = None
    metadata: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        """``N1``: channel and path."""
        return f"{self.channel}{self.path}"

    def predict_kPa(self, q_lpm: np.ndarray) -> np.ndarray:
        """Δp̂(q) of the fitted law [kPa] for q [lpm]."""
        return model(self.law, self.coefficients, np.asarray(q_lpm, dtype=float))

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            name=self.name,
            law=self.law,
            coefficients=self.coefficients,
            discharge_coefficient=self.discharge_coefficient,
            rows_used=self.rows_used,
        )

    def to_pandas(self):
        """The rows fitted: ``q [lpm]``, ``dp [kPa]``."""
        from .._frames import frame

        return frame({"q [lpm]": self.q_lpm, "dp [kPa]": self.dp_kPa})

    def to_dict(self) -> dict[str, Any]:
        """The ``fit track --json`` entry (the keys of docs/cli.md first, then more)."""
        d: dict[str, Any] = {
            "channel": self.channel,
            "path": self.path,
            "length_cm": self.length_cm,
            "area_cm2": self.area_cm2,
            "k_kPa_per_lpm2": self.k_kPa_per_lpm2,
            "k_stderr_kPa_per_lpm2": self.k_stderr_kPa_per_lpm2,
            "discharge_coefficient": self.discharge_coefficient,
            "rows_used": self.rows_used,
            "rows_left_out": [r.to_dict() for r in self.rows_left_out],
            "name": self.name,
            "law": self.law,
            "weights": self.weights,
            "coefficients": dict(self.coefficients),
            "stderr": dict(self.stderr),
            "discharge_coefficient_stderr": self.discharge_coefficient_stderr,
            "density_kg_m3": self.density_kg_m3,
            "flow_range_lpm": list(self.flow_range_lpm),
            "dp_range_kPa": list(self.dp_range_kPa),
            "rms_residual_kPa": self.rms_residual_kPa,
            "files": list(self.sources),
        }
        if self.confidence is not None:
            d["confidence"] = dict(self.confidence)
        return d

    def to_path(self) -> TrackPath:
        """The path's entry of a parameter file (``[[track.paths]]``), validated.

        Raises
        ------
        InputError
            If the linear-quadratic fit gives a negative linear coefficient (no physical
            laminar resistance: the data show no linear term).
        """
        a = self.coefficients.get("linear_kPa_per_lpm")
        if a is not None and a < 0:
            raise InputError(
                f"path {self.name}: the linear-quadratic fit gives a = {a:.4g} ± "
                f"{self.stderr['linear_kPa_per_lpm']:.2g} kPa/lpm < 0, which is not a laminar "
                "resistance and which a parameter file does not take; the data show no linear "
                "term: fit the quadratic law",
                file=self.sources[0],
            )
        d: dict[str, Any] = {
            "name": self.name,
            "length_cm": self.length_cm,
            "area_cm2": self.area_cm2,
            "law": self.law,
            **self.coefficients,
            "discharge_coefficient": self.discharge_coefficient,
            "flow_range_lpm": list(self.flow_range_lpm),
        }
        if self.law != "power":
            d["k_stderr_kPa_per_lpm2"] = self.k_stderr_kPa_per_lpm2
        return TrackPath.from_dict(d, prefix=f"track.paths[{self.name}]")

    def summary(self) -> str:
        """A table of the fitted law, with units and the rows left out."""
        lines = [
            f"{self.name}  (channel {self.channel}, path {self.path}; l = {self.length_cm:.4g} cm, "
            f"A = {self.area_cm2:.4g} cm²; {len(self.sources)} file"
            + ("s" if len(self.sources) != 1 else "")
            + ")",
            f"  law        {_FORMULA[self.law]}  ({self.law}; weights: {self.weights})",
        ]
        for key, value in self.coefficients.items():
            label = {"linear_kPa_per_lpm": "a", "exponent": "n"}.get(key, "k")
            if self.law == "linear-quadratic" and key == "k_kPa_per_lpm2":
                label = "b"
            lines.append(
                f"  {label:<10} {value:.6g} ± {self.stderr[key]:.3g} {_UNITS[key]}"
                + _interval(self.confidence, key)
            )
        note = {
            "power": f", from the secant k = {self.k_kPa_per_lpm2:.5g} kPa/lpm² at |q|max",
            "linear-quadratic": ", from b",
        }.get(self.law, "")
        lines += [
            f"  C_du       {self.discharge_coefficient:.4f} ± "
            f"{self.discharge_coefficient_stderr:.2g}  (Eq. 17, ρ = {self.density_kg_m3:.5g} "
            f"kg/m³{note})",
            f"  range      |q| {self.flow_range_lpm[0]:.4g}..{self.flow_range_lpm[1]:.4g} lpm, "
            f"|Δp| {self.dp_range_kPa[0]:.4g}..{self.dp_range_kPa[1]:.4g} kPa",
            f"  rows       {self.rows_used} used, {len(self.rows_left_out)} left out; "
            f"rms residual {self.rms_residual_kPa:.3g} kPa",
        ]
        for r in self.rows_left_out:
            file, _, why = r.reason.partition(": ")
            lines.append(f"  left out   {file}:{r.row}: {why}")
        return "\n".join(lines)


def _interval(confidence: dict | None, key: str) -> str:
    if not confidence or key not in confidence:
        return ""
    lo, hi = confidence[key]
    return f"   ({confidence['level']:.0%} interval {lo:.6g}..{hi:.6g})"


def summarize(fits: Sequence[TrackFit]) -> str:
    """The summaries of several fits, one block per path."""
    return "\n\n".join(f.summary() for f in fits)


class TrackFits(list):
    """What ``fit_track`` returns: a list of TrackFit, one per channel and path, that also
    shows itself as a table (``to_pandas()``), a text (``summary()``) and the ``--json``
    list (``to_dict()``)."""

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            paths=[f.name for f in self],
            law=self[0].law if self else None,
            rows_used=[f.rows_used for f in self],
        )

    def summary(self) -> str:
        """The summaries of the fits, one block per path."""
        return summarize(self)

    def to_dict(self) -> list[dict[str, Any]]:
        """The ``fit track --json`` list."""
        return [f.to_dict() for f in self]

    def to_pandas(self):
        """One row per path: ``path``, ``channel``, ``length [cm]``, ``area [cm^2]``,
        ``k [kPa/lpm^2]``, ``k stderr [kPa/lpm^2]``, ``C_du [-]`` (Eq. 17), ``rms residual
        [kPa]``, ``rows used``, ``rows left out`` (the fitted readings of one path are
        ``fits[i].to_pandas()``)."""
        from .._frames import frame

        return frame(
            {
                "path": [f.name for f in self],
                "channel": [f.channel for f in self],
                "length [cm]": [f.length_cm for f in self],
                "area [cm^2]": [f.area_cm2 for f in self],
                "k [kPa/lpm^2]": [f.k_kPa_per_lpm2 for f in self],
                "k stderr [kPa/lpm^2]": [f.k_stderr_kPa_per_lpm2 for f in self],
                "C_du [-]": [f.discharge_coefficient for f in self],
                "rms residual [kPa]": [f.rms_residual_kPa for f in self],
                "rows used": [f.rows_used for f in self],
                "rows left out": [len(f.rows_left_out) for f in self],
            }
        )


# --------------------------------------------------------------------------- grouping
