"""The study file (STUDY.toml): a base parameter set, a frequency × amplitude map, the variants.

Example::

    title = "Track length and area of mount N"   # optional
    base = "kim-singh-1993-N"                    # a parameter file (relative to this file)
                                                 # or a built-in set
    [grid]
    frequency = "1:50:50"                        # [Hz]: LO:HI:N, or a list of numbers
    amplitude = "0.1:1:10"                       # [mm]

    [[vary]]                                     # full factorial over every [[vary]] entry
    name = "track.paths.0.length_cm"
    values = [20.0, 25.0, 30.0]

    [sample]                                     # and/or a Latin hypercube
    method = "latin-hypercube"
    n = 8
    seed = 1
    [[sample.range]]
    name = "track.paths.0.area_cm2"
    low = 0.5
    high = 1.0

With both, every factorial combination is crossed with every sample.  Names are the dotted
paths of the parameter file (``hydromount fit dynamic --free`` uses the same).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..datasets import load_params
from ..datasets.paramfile import BUILTIN_SETS, read_toml
from ..datasets.text import check_name
from ..errors import InputError
from ..grid import AMPLITUDE_MM, FREQUENCY_HZ, MAX_STUDY_POINTS, check_points, grid_values
from ..params import MountParams
from .variants import factorial, latin_hypercube

__all__ = ["StudySpec", "Variant", "parse_grid", "read_study"]

_TOP_KEYS = ("title", "base", "grid", "vary", "sample")
MM_M = 1e-3  # [m/mm]


@dataclass(frozen=True)
class Variant:
    """One design of the study: its index, the dotted-name values, and a key for its result file.

    The key hashes the base parameter set, the map and the values, so a rerun recognises a
    variant it has done (and recomputes one whose inputs changed).
    """

    index: int
    values: dict[str, float]
    key: str

    def label(self) -> str:
        """``length_cm=25, area_cm2=0.7`` (last part of each dotted name)."""
        if not self.values:
            return "base"
        return ", ".join(f"{n.split('.')[-1]}={v:.4g}" for n, v in self.values.items())


@dataclass
class StudySpec:
    """A read study file: what to run."""

    path: str
    title: str
    base_source: str
    base: MountParams
    frequencies_hz: np.ndarray
    amplitudes_m: np.ndarray
    names: list[str]
    variants: list[Variant]
    method: str
    raw: dict[str, Any] = field(default_factory=dict)

    @property
    def points(self) -> int:
        """Map points per variant."""
        return int(self.frequencies_hz.size * self.amplitudes_m.size)


def parse_grid(value: Any, what: str, file: str | None = None) -> np.ndarray:
    """``"LO:HI:N"`` (N values from LO to HI), a list of numbers, or one number; each plausible
    (:mod:`hydromount.grid`: ``grid.frequency`` [Hz], ``grid.amplitude`` [mm]).

    >>> parse_grid("1:3:3", "grid.frequency")
    array([1., 2., 3.])
    """
    q = AMPLITUDE_MM if what.endswith("amplitude") else FREQUENCY_HZ
    return grid_values(value, what, q, file=file, key=what)


def _table(d: Mapping[str, Any], key: str, file: str, allowed: tuple[str, ...]) -> None:
    for k in d:
        if k not in allowed:
            raise InputError(f"unknown key; expected one of {', '.join(allowed)}", file=file,
                             key=f"{key}.{k}" if key else k)  # fmt: skip


def _number(v: Any, file: str, key: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"expected a finite number, got {v!r}", file=file, key=key)
    return float(v)


def _base(text: Any, folder: Path, file: str) -> tuple[str, MountParams]:
    if not isinstance(text, str) or not text:
        raise InputError("expected a parameter file or a built-in set name", file=file, key="base")
    if text in BUILTIN_SETS:
        return text, load_params(text)
    p = Path(text) if Path(text).is_absolute() else folder / text
    if not p.exists():
        raise InputError(f"no such parameter file {p}, and not a built-in set (built-in sets "
                         f"are: {', '.join(BUILTIN_SETS)})", file=file, key="base")  # fmt: skip
    return str(p), load_params(p)


def _check_name(base: MountParams, name: Any, file: str, key: str) -> str:
    if not isinstance(name, str):
        raise InputError(f"expected a dotted parameter name, got {name!r}", file=file, key=key)
    try:
        base.get(name)
    except InputError as exc:
        raise InputError(f"{name}: {exc.message}", file=file, key=key) from None
    return name


def _factorial_axes(raw: Any, base: MountParams, file: str) -> dict[str, list[float]]:
    if not isinstance(raw, list):
        raise InputError("expected [[vary]] entries", file=file, key="vary")
    axes: dict[str, list[float]] = {}
    for i, entry in enumerate(raw):
        key = f"vary.{i}"
        if not isinstance(entry, Mapping):
            raise InputError("expected a table with name and values", file=file, key=key)
        _table(entry, key, file, ("name", "values"))
        name = _check_name(base, entry.get("name"), file, f"{key}.name")
        vals = entry.get("values")
        if not isinstance(vals, list) or not vals:
            raise InputError("expected a non-empty list of numbers", file=file, key=f"{key}.values")
        if name in axes:
            raise InputError(f"{name} is varied twice", file=file, key=f"{key}.name")
        axes[name] = [_number(v, file, f"{key}.values.{j}") for j, v in enumerate(vals)]
    return axes


def _sample(raw: Any, base: MountParams, file: str) -> tuple[dict[str, tuple[float, float]],
                                                            int, int]:  # fmt: skip
    if not isinstance(raw, Mapping):
        raise InputError("expected a [sample] table", file=file, key="sample")
    _table(raw, "sample", file, ("method", "n", "seed", "range"))
    if raw.get("method") != "latin-hypercube":
        raise InputError(f"expected 'latin-hypercube', got {raw.get('method')!r}", file=file,
                         key="sample.method")  # fmt: skip
    n, seed = raw.get("n"), raw.get("seed", 0)
    for k, v in (("n", n), ("seed", seed)):
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if k == "n" else 0):
            raise InputError(f"expected a whole number ≥ {1 if k == 'n' else 0}, got {v!r}",
                             file=file, key=f"sample.{k}")  # fmt: skip
    ranges: dict[str, tuple[float, float]] = {}
    entries = raw.get("range")
    if not isinstance(entries, list) or not entries:
        raise InputError("expected [[sample.range]] entries (name, low, high)", file=file,
                         key="sample.range")  # fmt: skip
    for i, entry in enumerate(entries):
        key = f"sample.range.{i}"
        if not isinstance(entry, Mapping):
            raise InputError("expected a table with name, low, high", file=file, key=key)
        _table(entry, key, file, ("name", "low", "high"))
        name = _check_name(base, entry.get("name"), file, f"{key}.name")
        lo = _number(entry.get("low"), file, f"{key}.low")
        hi = _number(entry.get("high"), file, f"{key}.high")
        if not lo < hi:
            raise InputError(f"expected low < high, got {lo} and {hi}", file=file, key=key)
        if name in ranges:
            raise InputError(f"{name} is sampled twice", file=file, key=f"{key}.name")
        ranges[name] = (lo, hi)
    return ranges, int(n), int(seed)


def variant_key(base: MountParams, f_hz: np.ndarray, x_m: np.ndarray, values: dict) -> str:
    """A 16-hex-digit hash of what a variant's map depends on."""
    text = json.dumps(
        [base.to_dict(), [float(v) for v in f_hz], [float(v) for v in x_m],
         sorted((k, float(v)) for k, v in values.items())],
        sort_keys=True, default=str,
    )  # fmt: skip
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def read_study(path: str | Path) -> StudySpec:
    """Read and check a STUDY.toml (module docstring); every problem names the file and key.

    Raises
    ------
    InputError
        Unknown or missing keys, a bad grid, a dotted name the base set does not have, a value
        the parameter file rejects (each variant is validated before anything runs).
    """
    file = str(path)
    raw = read_toml(path)
    _table(raw, "", file, _TOP_KEYS)
    title = raw.get("title", Path(file).stem)
    if not isinstance(title, str):
        raise InputError("expected a string", file=file, key="title")
    check_name(title, "the title", file=file, key="title")  # written into results.csv
    if "base" not in raw:
        raise InputError("missing (required): the base parameter set", file=file, key="base")
    base_source, base = _base(raw["base"], Path(file).parent, file)
    grid = raw.get("grid")
    if not isinstance(grid, Mapping):
        raise InputError("missing [grid] table (frequency, amplitude)", file=file, key="grid")
    _table(grid, "grid", file, ("frequency", "amplitude"))
    for k in ("frequency", "amplitude"):
        if k not in grid:
            raise InputError("missing (required)", file=file, key=f"grid.{k}")
    f = np.unique(parse_grid(grid["frequency"], "grid.frequency", file))
    x = parse_grid(grid["amplitude"], "grid.amplitude", file) * MM_M
    axes = _factorial_axes(raw["vary"], base, file) if "vary" in raw else {}
    check_points(f.size * x.size, "[grid] frequency × amplitude", file=file, key="grid")
    n_rows = math.prod(len(v) for v in axes.values())  # priced before the rows are made
    sampled = _sample(raw["sample"], base, file) if "sample" in raw else None
    n_rows *= sampled[1] if sampled else 1
    check_points(n_rows * f.size * x.size, f"{n_rows:,} variants × {f.size * x.size:,} map "
                 "points", MAX_STUDY_POINTS, file=file, key="grid")  # fmt: skip
    rows = factorial(axes)
    method = "full-factorial" if axes else "base"
    if sampled:
        ranges, n, seed = sampled
        overlap = set(ranges) & set(axes)
        if overlap:
            raise InputError(f"{', '.join(sorted(overlap))} both varied and sampled", file=file,
                             key="sample.range")  # fmt: skip
        samples = latin_hypercube(ranges, n, seed)
        rows = [{**r, **s} for r in rows for s in samples]
        method = "latin-hypercube" if not axes else "full-factorial × latin-hypercube"
    names = list(rows[0])
    variants = []
    for i, values in enumerate(rows):
        try:
            base.with_values(values)
        except InputError as exc:
            raise InputError(f"variant {i} ({values}): {exc}", file=file) from None
        variants.append(Variant(i, values, variant_key(base, f, x, values)))
    return StudySpec(file, title, base_source, base, f, x, names, variants, method, raw)
