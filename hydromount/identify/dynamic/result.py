"""The result of a dynamic fit: values, uncertainties, scores; as JSON, a table, a parameter file.

``to_params()`` writes the fit into ``[provenance.dynamic_fit]`` of the fitted parameter set:

- ``fit`` = ``"dynamic"``, ``method``, ``date``, ``converged``, ``message``, ``evaluations``,
  ``seconds``;
- ``files``: ``[{file, sha256}]`` of the measured records;
- ``free``: the dotted names, in the order of the matrices below;
- ``parameters``: ``{NAME: {value, stderr, start, unit, low, high}}``;
- ``covariance``: the covariance matrix in the keys' own units (what
  :func:`hydromount.covariance.recorded_covariance` reads), ``correlations``: the correlation
  matrix;
- ``noise``: per test and signal the σ used and the rms residual; ``scores_before``,
  ``scores_after``: the comparator's scores per test (``None`` entries left out: TOML has none).
- an earlier ``dynamic_fit`` of the start file is kept under ``dynamic_fit.previous``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...params import MountParams
from .names import unit_of

__all__ = ["DynamicFit"]


def _clean(obj: Any) -> Any:
    """A copy without None (TOML has no null) and with plain floats."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj if v is not None]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


@dataclass
class DynamicFit:
    """Values, standard errors, correlations and scores of :func:`fit_dynamic`.

    Attributes
    ----------
    start, fitted : MountParams
        The parameter set before and after (``fitted`` without the fit's provenance; see
        :meth:`to_params`).
    names : list of str
        The free dotted names.
    start_values, values : list of float
        Start and fitted values, in the keys' units.
    stderr : list of float or None
        Standard errors (None: not determined).
    covariance, correlation : numpy.ndarray or None
        (p, p), in the keys' units.
    bounds : dict of str to (float, float)
    confidence_intervals : dict or None
        ``{NAME: {"1sigma": [lo, hi], "2sigma": [lo, hi]}}`` from ``lmfit.conf_interval``.
    scores_before, scores_after : dict
        The comparator's scores per test (file label → keys of ``compare --json``).
    noise : list of dict
        Per test and signal: σ used for the error bars, whether it was given, rms residual.
    evaluations : int
        Model evaluations (each simulates every test).
    seconds : float
        Wall time of the whole fit [s].
    """

    start: MountParams
    fitted: MountParams
    names: list[str]
    start_values: list[float]
    values: list[float]
    stderr: list[float | None]
    covariance: np.ndarray | None
    correlation: np.ndarray | None
    bounds: dict[str, tuple[float, float]]
    confidence_intervals: dict[str, dict[str, list[float]]] | None
    targets: list = field(repr=False)
    predictions_before: list = field(repr=False)
    predictions_after: list = field(repr=False)
    scores_before: dict[str, dict[str, Any]]
    scores_after: dict[str, dict[str, Any]]
    noise: list[dict[str, Any]]
    evaluations: int
    seconds: float
    method: str
    success: bool
    message: str
    warnings: list[str] = field(default_factory=list)

    # ---- machine-readable
    def _matrix(self, m: np.ndarray | None) -> dict[str, dict[str, float]] | None:
        if m is None:
            return None
        return {
            a: {b: float(m[i, j]) for j, b in enumerate(self.names)}
            for i, a in enumerate(self.names)
        }

    def files(self) -> list[dict[str, str]]:
        """``[{file, sha256}]`` of the measured records read from files."""
        return [{"file": t.file, "sha256": t.sha256} for t in self.targets if t.file]

    def __repr__(self) -> str:
        from ..._frames import short_repr

        return short_repr(
            self,
            free=self.names,
            values=tuple(float(v) for v in self.values),
            success=self.success,
            evaluations=self.evaluations,
        )

    def to_pandas(self):
        """One row per free name: ``name``, ``start``, ``value``, ``stderr`` (the key's unit)."""
        from ..._frames import frame

        return frame(
            {
                "name": list(self.names),
                "start": list(self.start_values),
                "value": list(self.values),
                "stderr": [float("nan") if s is None else s for s in self.stderr],
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``fit dynamic --json`` object: DESIGN's keys first, then extras.

        ``parameters`` (dotted name → ``{value, stderr}`` plus ``start``, ``unit``, ``low``,
        ``high`` and, on request, ``confidence``), ``correlations`` (name → name → r, None
        where undetermined), ``scores_before``, ``scores_after``, ``evaluations``,
        ``seconds``; then ``covariance``, ``noise``, ``files``, ``method``, ``converged``,
        ``message``, ``warnings``.
        """
        pars = {}
        for j, n in enumerate(self.names):
            lo, hi = self.bounds[n]
            d = {
                "value": self.values[j],
                "stderr": self.stderr[j],
                "start": self.start_values[j],
                "unit": unit_of(n),
                "low": lo if math.isfinite(lo) else None,
                "high": hi if math.isfinite(hi) else None,
            }
            if self.confidence_intervals is not None:
                d["confidence"] = self.confidence_intervals.get(n)
            pars[n] = d
        return {
            "parameters": pars,
            "correlations": self._matrix(self.correlation),
            "scores_before": self.scores_before,
            "scores_after": self.scores_after,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "covariance": self._matrix(self.covariance),
            "noise": self.noise,
            "files": self.files(),
            "method": self.method,
            "converged": self.success,
            "message": self.message,
            "warnings": list(self.warnings),
        }

    # ---- table
    def summary(self) -> str:
        """The fitted values with standard errors and units, correlations, scores before/after."""
        from .text import fit_table

        return fit_table(self)

    # ---- parameter file
    def to_params(self) -> MountParams:
        """The fitted parameter set with the fit recorded in ``[provenance.dynamic_fit]``."""
        from ...datasets.provenance import now_iso

        prov = copy.deepcopy(dict(self.start.provenance))
        record: dict[str, Any] = {
            "fit": "dynamic",
            "method": self.method,
            "date": now_iso(),
            "converged": self.success,
            "message": self.message,
            "evaluations": self.evaluations,
            "seconds": round(self.seconds, 3),
            "files": self.files(),
            "free": list(self.names),
            "parameters": {
                n: {
                    "value": self.values[j],
                    "stderr": self.stderr[j],
                    "start": self.start_values[j],
                    "unit": unit_of(n),
                    "low": self.bounds[n][0] if math.isfinite(self.bounds[n][0]) else None,
                    "high": self.bounds[n][1] if math.isfinite(self.bounds[n][1]) else None,
                }
                for j, n in enumerate(self.names)
            },
            "covariance": None if self.covariance is None else self.covariance.tolist(),
            "correlations": None if self.correlation is None else self.correlation.tolist(),
            "noise": self.noise,
            "scores_before": self.scores_before,
            "scores_after": self.scores_after,
        }
        if self.confidence_intervals is not None:
            record["confidence_intervals"] = self.confidence_intervals
        if self.warnings:
            record["warnings"] = list(self.warnings)
        if "dynamic_fit" in prov:
            record["previous"] = prov.pop("dynamic_fit")
        prov["dynamic_fit"] = _clean(record)
        d = self.fitted.to_dict()
        d["provenance"] = prov
        return MountParams.from_dict(d)

    def plot(self, path: Any = None):
        """Measured, initial and fitted F_T–x loops per time history; K and φ_K per spectrum.

        Returns
        -------
        matplotlib.figure.Figure (saved to ``path`` when given)
        """
        from .plot import plot_fit

        return plot_fit(self, path)
