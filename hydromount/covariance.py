"""The parameter covariance a parameter file records, gathered into one matrix.

Where the uncertainties live (all in the keys' own units):

- ``[provenance.joint_covariance]`` — ``names`` (dotted) and ``matrix``: a joint covariance of
  any entries.  When present it is used as it is and nothing else is read.
- ``[provenance.dynamic_fit]`` — ``free`` (dotted names) and ``covariance`` (the matrix in that
  order), written by ``hydromount fit dynamic``.
- ``[upper_chamber]`` / ``[lower_chamber]`` — ``covariance_kPa2`` of the p–V coefficients
  (``fit compliance``), or only their ``stderr_kPa`` (then uncorrelated); the names are
  ``upper_chamber.coefficients_kPa.K``.
- ``[[track.paths]]`` — ``k_stderr_kPa_per_lpm2`` of ``k_kPa_per_lpm2`` (``fit track``).

Blocks from different fits are taken as independent (zero cross-covariance).  An entry that the
dynamic fit freed takes its variance from the dynamic fit (the bench value is dropped); note
that the dynamic fit's covariance is conditional on the other entries held at their values.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InputError
from .params import MountParams

__all__ = ["RecordedCovariance", "recorded_covariance"]


@dataclass
class RecordedCovariance:
    """Dotted names, their covariance matrix (keys' units) and where each block came from."""

    names: list[str]
    matrix: np.ndarray
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def stderr(self) -> np.ndarray:
        """Standard deviations, in the order of ``names``."""
        return np.sqrt(np.diag(self.matrix))

    def subset(self, names: Sequence[str]) -> RecordedCovariance:
        """The covariance of some of the names (an unknown one is an InputError)."""
        missing = [n for n in names if n not in self.names]
        if missing:
            raise InputError(
                "no uncertainty recorded for this entry; recorded: " + ", ".join(self.names),
                key=missing[0],
            )
        idx = [self.names.index(n) for n in names]
        return RecordedCovariance(
            list(names), self.matrix[np.ix_(idx, idx)], {n: self.sources[n] for n in names}
        )


def _matrix(value: Any, n: int, key: str) -> np.ndarray:
    try:
        m = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError("expected a square table of numbers", key=key) from None
    if m.shape != (n, n) or not np.all(np.isfinite(m)):
        raise InputError(f"expected a finite {n}×{n} matrix, got shape {m.shape}", key=key)
    if not np.allclose(m, m.T, rtol=1e-8, atol=0.0):
        raise InputError("expected a symmetric matrix", key=key)
    return 0.5 * (m + m.T)


def _bench_blocks(params: MountParams) -> list[tuple[list[str], np.ndarray, str]]:
    blocks = []
    for sec in ("upper_chamber", "lower_chamber"):
        ch = getattr(params, sec)
        names = [f"{sec}.coefficients_kPa.{k}" for k in range(len(ch.coefficients_kPa))]
        if ch.covariance_kPa2 is not None:
            blocks.append((names, np.asarray(ch.covariance_kPa2, float), f"{sec}.covariance_kPa2"))
        elif ch.stderr_kPa is not None:
            var = np.asarray(ch.stderr_kPa, float) ** 2
            blocks.append((names, np.diag(var), f"{sec}.stderr_kPa"))
    for j, path in enumerate(params.track):
        if path.k_stderr_kPa_per_lpm2 is not None and path.k_kPa_per_lpm2 is not None:
            blocks.append(
                (
                    [f"track.paths.{j}.k_kPa_per_lpm2"],
                    np.array([[path.k_stderr_kPa_per_lpm2**2]]),
                    f"track.paths.{j}.k_stderr_kPa_per_lpm2",
                )
            )
    return blocks


def recorded_covariance(
    params: MountParams, names: Sequence[str] | None = None
) -> RecordedCovariance:
    """Gather the covariance a parameter set records (module docstring).

    Parameters
    ----------
    params : MountParams
    names : sequence of str, optional
        Keep only these entries (each must have a recorded uncertainty).

    Returns
    -------
    RecordedCovariance
        Entries with zero variance are left out.

    Raises
    ------
    InputError
        If nothing is recorded, a matrix is malformed, or it names an unknown entry.
    """
    prov = params.provenance
    blocks: list[tuple[list[str], np.ndarray, str]] = []
    joint = prov.get("joint_covariance")
    if joint is not None:
        jn = list(joint.get("names", []))
        blocks.append(
            (jn, _matrix(joint.get("matrix"), len(jn), "provenance.joint_covariance.matrix"),
             "provenance.joint_covariance")
        )  # fmt: skip
    else:
        dyn = prov.get("dynamic_fit") or {}
        dyn_names = list(dyn.get("free", [])) if dyn.get("covariance") is not None else []
        if dyn_names:
            m = _matrix(dyn["covariance"], len(dyn_names), "provenance.dynamic_fit.covariance")
            blocks.append((dyn_names, m, "provenance.dynamic_fit"))
        for bnames, m, src in _bench_blocks(params):
            keep = [i for i, n in enumerate(bnames) if n not in dyn_names]
            if keep:
                blocks.append(([bnames[i] for i in keep], m[np.ix_(keep, keep)], src))
    all_names: list[str] = []
    sources: dict[str, str] = {}
    for bnames, _m, src in blocks:
        for n in bnames:
            params.get(n)  # an unknown entry is an InputError listing the valid ones
            all_names.append(n)
            sources[n] = src
    if not all_names:
        raise InputError(
            "the parameter file records no uncertainty (no [provenance.dynamic_fit] covariance, "
            "no chamber stderr_kPa/covariance_kPa2, no track k_stderr_kPa_per_lpm2)"
        )
    n = len(all_names)
    cov = np.zeros((n, n))
    i = 0
    for bnames, m, _src in blocks:
        k = len(bnames)
        cov[i : i + k, i : i + k] = m
        i += k
    keep = [j for j in range(n) if cov[j, j] > 0]
    kept = [all_names[j] for j in keep]
    out = RecordedCovariance(kept, cov[np.ix_(keep, keep)], {n: sources[n] for n in kept})
    return out.subset(list(names)) if names is not None else out
