"""The K(ω, X) table of a parameter set for a vehicle model (SAE J1085 names).

The table is a ``sweep`` CSV (so ``hydromount compare`` reads it back as a spectrum) with the
columns ``frequency [Hz]``, ``amplitude [mm]``, ``K [N/mm]``, ``phi_K [deg]``, then the storage
and loss stiffnesses ``K' [N/mm]`` = K cos φ_K and ``K'' [N/mm]`` = K sin φ_K and the loss
factor ``tan_phi_K [-]``.  Its metadata lines say which parameter file made it (its name and
SHA-256, and a summary of its ``[provenance]``: :func:`provenance_summary`), what each quantity
means, and the test condition.  Every line is short enough for the reader
(:data:`~hydromount.datasets._cells.MAX_CELL_CHARS`), however much provenance a fitted file
carries.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..datasets.provenance import now_iso, sha256
from ..datasets.sweepfile import write_sweep
from ..params import MountParams
from ..simulate import sweep

__all__ = ["DEFINITIONS", "TableResult", "provenance_summary", "stiffness_table"]

#: The longest metadata value and key written [characters]: with the ``# ``, the ``: `` and
#: the key, a line stays far inside the reader's limit of 1000 (``MAX_CELL_CHARS``).
_MAX_VALUE_CHARS, _MAX_KEY_CHARS = 600, 200

#: The metadata lines that define the columns (SAE J1085 terms; Kim & Singh Eqs. 33–34).
DEFINITIONS = {
    "definition.K": "dynamic stiffness |K*| = F_T1 / X, first harmonic of the transmitted force "
    "over the stroke amplitude (SAE J1085; Kim & Singh Eq. 34)",
    "definition.phi_K": "loss angle, phase lead of the first harmonic of F_T over x (SAE J1085)",
    "definition.K'": "storage (elastic) stiffness K' = K cos(phi_K), the real part of K*",
    "definition.K''": "loss stiffness K'' = K sin(phi_K), the imaginary part of K*",
    "definition.tan_phi_K": "loss factor tan(phi_K) = K'' / K'",
    "excitation": "x = X sin(2 pi f t) about the static equilibrium under the preload, periodic "
    "steady state of the nonlinear model (hydromount sweep)",
}


class TableResult:
    """A computed table: the sweep's SI values plus K′, K″ and the metadata lines."""

    def __init__(self, values: dict[str, np.ndarray], metadata: dict[str, str], converged):
        self.values = values
        self.metadata = metadata
        self.converged = np.asarray(converged, bool)

    def extra_columns(self) -> list[tuple[str, str, float, np.ndarray]]:
        """(name, unit, SI → unit scale, SI values) of the columns after the sweep's."""
        k, phi = self.values["K"], self.values["phi_K"]
        return [
            ("K'", "N/mm", 1e-3, k * np.cos(phi)),
            ("K''", "N/mm", 1e-3, k * np.sin(phi)),
            ("tan_phi_K", "-", 1.0, np.tan(phi)),
        ]

    def to_csv(self, path: str | Path) -> Path:
        """Write the table (a ``sweep`` CSV with the extra columns) to a temporary name, then
        rename it."""
        out = Path(path)
        partial = out.with_name(f".{out.name}.partial")
        keep = ("frequency", "amplitude", "K", "phi_K")
        try:
            write_sweep(partial, {k: self.values[k] for k in keep}, self.metadata,
                        extra=self.extra_columns())  # fmt: skip
            partial.replace(out)
        finally:
            partial.unlink(missing_ok=True)
        return out

    def to_dict(self) -> dict:
        """The ``export --json`` object: the grid, the columns in their units, the metadata."""
        d = {
            "frequency_Hz": self.values["frequency"].tolist(),
            "amplitude_mm": (self.values["amplitude"] * 1e3).tolist(),
            "K_N_per_mm": (self.values["K"] * 1e-3).tolist(),
            "phi_K_deg": np.degrees(self.values["phi_K"]).tolist(),
        }
        for name, unit, scale, v in self.extra_columns():
            key = {"K'": "K_storage", "K''": "K_loss"}.get(name, name)
            d[f"{key}_{unit.replace('/', '_per_')}" if unit != "-" else key] = (v * scale).tolist()
        d["converged"] = self.converged.tolist()
        d["metadata"] = dict(self.metadata)
        return d

    def summary(self) -> str:
        """The table with units, one row per point."""
        head = (f"{'f [Hz]':>8} {'X [mm]':>7} {'K [N/mm]':>9} {'phi_K [deg]':>11} "
                f"{'K_storage':>10} {'K_loss':>9}")  # fmt: skip
        lines = [head, " " * 37 + f"{'[N/mm]':>10} {'[N/mm]':>9}"]
        extra = self.extra_columns()
        for i in range(len(self.values["K"])):
            v = self.values
            lines.append(
                f"{v['frequency'][i]:8.3g} {v['amplitude'][i] * 1e3:7.3g} {v['K'][i] * 1e-3:9.4g} "
                f"{math.degrees(v['phi_K'][i]):11.4g} {extra[0][3][i] * 1e-3:10.4g} "
                f"{extra[1][3][i] * 1e-3:9.4g}"
            )
        return "\n".join(lines)


def stiffness_table(
    params: MountParams,
    frequencies_hz,
    amplitudes_m,
    *,
    source: str | None = None,
    progress: bool = False,
    equilibrium_method: str = "paper",
) -> TableResult:
    """K, φ_K, K′, K″ of a parameter set on a frequency × amplitude grid.

    Parameters
    ----------
    params : MountParams
    frequencies_hz : sequence of float
        Frequencies [Hz].
    amplitudes_m : sequence of float
        Stroke amplitudes X [m].
    source : str, optional
        The parameter file (its SHA-256 goes into the metadata) or built-in name.
    progress : bool
        A tqdm bar over the frequencies.
    equilibrium_method : {"paper", "exact"}

    Returns
    -------
    TableResult
    """
    res = sweep(params, list(frequencies_hz), list(amplitudes_m), progress=progress,
                equilibrium_method=equilibrium_method)  # fmt: skip
    values = {k: np.asarray(v, float) for k, v in res.values.items()}
    meta = {"source": "predicted", "table": f"hydromount export --format table ({__version__})",
            "created": now_iso(), "params": params.name or (source or "")}  # fmt: skip
    if source and Path(source).is_file():
        meta["params_file"] = str(source)
        meta["params_sha256"] = sha256(source)
    elif source:
        meta["params_builtin"] = source
    meta["preload"] = f"{params.operating.preload_N:g} N"
    meta["equilibrium_method"] = equilibrium_method
    meta["converged"] = f"{int(res.converged.sum())} of {res.converged.size} points"
    meta.update(DEFINITIONS)
    if params.provenance:
        if "params_file" in meta:
            where = f"the parameter file {Path(source).name} (params_sha256)"
        else:
            where = f"the built-in set {source}" if source else "the parameter set"
        meta["provenance"] = (
            "the provenance.* lines summarise the parameters' [provenance] (files with their "
            f"SHA-256, fits, dates); all of it, with uncertainties and data ranges, is in {where}"
        )
        meta.update(provenance_summary(params.provenance))
    meta = {_key(k): _short(v, _MAX_VALUE_CHARS) for k, v in meta.items()}
    return TableResult(values, meta, res.converged.ravel())


def provenance_summary(provenance: Mapping[str, Any]) -> dict[str, str]:
    """Metadata lines that summarise a parameter file's ``[provenance]``: which data, which fits,
    when.

    One line per entry, keyed by the entry's dotted path in the parameter file (so that the
    whole entry can be looked up there):

    - the table's own values (``provenance.built``, ``provenance.defaults_from``; a built-in
      set's ``source`` and ``notes``);
    - every file recorded with its hash (a ``{file, sha256}`` table): ``FILE sha256 HEX`` —
      the bench files, the fragments a mount was built from, the records of a dynamic fit;
    - every fit (a table with ``date`` and ``fit`` or ``command``): which fit, when, and the
      free parameters of a dynamic fit.

    Uncertainties, covariances, data ranges, noise and scores are not repeated: they are in the
    parameter file, which the table names with its SHA-256.

    Examples
    --------
    >>> prov = {"built": "2026-01-05", "dynamic_fit": {"fit": "dynamic", "date": "2026-01-06",
    ...         "free": ["rubber.damping_N_s_m"], "files": [{"file": "r.csv", "sha256": "ab"}]}}
    >>> for key, value in provenance_summary(prov).items():
    ...     print(f"{key}: {value}")
    provenance.built: 2026-01-05
    provenance.dynamic_fit: fit dynamic; 2026-01-06; free rubber.damping_N_s_m
    provenance.dynamic_fit.files.0: r.csv sha256 ab
    """
    out: dict[str, str] = {}

    def walk(node: Any, path: str) -> None:
        if isinstance(node, Mapping):
            if "file" in node and "sha256" in node:
                out[path] = f"{node['file']} sha256 {node['sha256']}"
            elif "date" in node and ("fit" in node or "command" in node):
                out[path] = _fit_line(node)
            items = node.items()
        else:
            items = enumerate(node)
        for key, value in items:
            if isinstance(value, (Mapping, list)):
                walk(value, f"{path}.{key}")

    for key, value in provenance.items():
        if isinstance(value, Mapping) or (isinstance(value, list) and _nested(value)):
            walk(value, f"provenance.{key}")
        else:  # the table's own scalar (or list of scalars)
            out[f"provenance.{key}"] = (
                ", ".join(map(str, value)) if isinstance(value, list) else str(value)
            )
    return out


def _nested(values: list) -> bool:
    return any(isinstance(v, (Mapping, list)) for v in values)


def _fit_line(node: Mapping[str, Any]) -> str:
    """``fit NAME; DATE[; free A, B]`` of a fit's provenance record."""
    what = node.get("fit", node.get("command"))
    if isinstance(what, Mapping):  # fit compliance: {command, method, ...}
        what = what.get("command", "fit")
    what = str(what)
    parts = [what if what.startswith("fit") else f"fit {what}", str(node["date"])]
    if isinstance(node.get("free"), list):
        parts.append("free " + ", ".join(map(str, node["free"])))
    return "; ".join(parts)


def _key(key: str) -> str:
    """A metadata key: no blank, ``:`` or ``#`` (the reader splits a line at its first ``:``)."""
    return _short(re.sub(r"[\s:#]+", "_", key), _MAX_KEY_CHARS)


def _short(text: Any, limit: int) -> str:
    """One line (whitespace collapsed) of at most ``limit`` characters: a longer one keeps its
    start and end around an ellipsis."""
    text = " ".join(str(text).split())
    if len(text) > limit:
        text = f"{text[: limit // 2 - 1]} … {text[-(limit // 2 - 2) :]}"
    return text
