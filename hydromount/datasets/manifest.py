"""The validation-report manifest (TOML): a title, default thresholds and the cases.

Example::

    title = "Mount N — validation against the rig, December 2026"

    [thresholds]                       # defaults for every case
    min_F_T_fit_percent = 70.0
    max_abs_K_error_percent = 10.0
    max_abs_phi_error_deg = 5.0

    [[cases]]
    name = "N, 15 Hz, 0.5 mm"
    measured = "measured/N_15Hz_0.5mm.csv"   # a timehistory or a sweep CSV
    params = "mount.toml"                    # a parameter file or a built-in name
    specimen = "S3"                          # optional: cases of one specimen are grouped
    [cases.thresholds]                       # optional, overrides the defaults
    max_abs_K_error_percent = 5.0

Paths are relative to the manifest's folder and must stay inside it (``allow_outside``
lifts that).  A default threshold applies to each case that
has its score; a case's own thresholds must name scores of that case.  A threshold key is
``min_SCORE``, ``max_SCORE`` or ``max_abs_SCORE`` where SCORE is a score name of
``compare --json`` with its dots written as underscores (``F_T.fit_percent`` → ``F_T_fit_percent``).
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError
from .paramfile import BUILTIN_SETS, read_toml
from .text import check_name

__all__ = ["SCORES", "Case", "Manifest", "Threshold", "parse_thresholds", "read_manifest"]

_PREFIXES = ("max_abs_", "min_", "max_")

#: The scores a threshold may name: the numeric keys of ``compare --json`` flattened, for a
#: time history, a drive record and a spectrum (docs/scores.md).  A threshold on any other
#: name would be checked against nothing and pass, so it is an error naming the key.
SCORES = (
    "F_T_fit_percent", "F_T_nrmse", "p1_fit_percent", "p1_nrmse", "p1_min_error_kPa",
    "K_error_percent", "phi_error_deg", "K_error_rms_percent", "phi_error_rms_deg",
    "loop_area_error_percent", "loop_shape_distance", "loss_angle_energy_error_deg",
    "points_compared", "points_interpolated",
    "frf_K_error_percent", "frf_phi_error_deg", "frf_frequencies_used", "frf_coherence_min",
    "frf_segment_s", "frf_segments", "skip_s",
    "conditions_preload_N", "conditions_params_preload_N",
    *(f"worst_{q}_error_at_{c}" for q in ("K", "phi") for c in ("frequency_hz", "amplitude_mm")),
    *(f"{side}_{name}" for side in ("measured", "predicted") for name in (
        "K_N_per_mm", "phi_K_deg", "amplitude_mm", "amplitude_metadata_mm", "frequency_hz",
        "frequency_metadata_hz", "F_T_mean_N", "loop_area_J", "loss_angle_energy_deg",
        "p1_min_kPa", "cycles_in_record", "cycles_used", "settled_from_s",
        "sine_fit_residual_percent")),
)  # fmt: skip
#: Score names numbered by harmonic (``harmonic_ratio_2``, ``measured_F_T_harmonics_percent_3``).
_NUMBERED = re.compile(r"^(harmonic_ratio|(measured|predicted)_F_T_harmonics_percent)_\d+$")
#: Scores that cannot be negative: a ``max_`` limit on them below 0 fails every case.
_NON_NEGATIVE = re.compile(r"(nrmse|distance|rms_percent|rms_deg|^points_\w+|cycles_\w+|^frf_\w+)$")


@dataclass(frozen=True)
class Threshold:
    """One pass/fail criterion on a score: ``kind`` is ``min``, ``max`` or ``max_abs``."""

    key: str
    score: str
    kind: str
    limit: float

    def check(self, value: float | None) -> str | None:
        """None if the value passes, else the reason it fails (a missing score fails)."""
        if value is None:
            return f"{self.score} is not available"
        if self.kind == "min" and not value >= self.limit:
            return f"{self.score} = {value:.4g} < {self.limit:.4g}"
        if self.kind == "max" and not value <= self.limit:
            return f"{self.score} = {value:.4g} > {self.limit:.4g}"
        if self.kind == "max_abs" and not abs(value) <= self.limit:
            return f"|{self.score}| = {abs(value):.4g} > {self.limit:.4g}"
        return None

    def badness(self, value: float | None) -> float:
        """How far the value is from failing: ≤ 1 passes, > 1 fails (for ordering rows)."""
        if value is None:
            return float("inf")
        if self.kind == "min":
            # distance below the limit, relative to the room between the limit and 100 %
            return (self.limit - value) / max(abs(self.limit), 1e-12) + 1.0
        if self.kind == "max_abs":
            value = abs(value)
        return value / self.limit if self.limit else float("inf")


def parse_thresholds(data: Any, file: str, key: str) -> dict[str, Threshold]:
    """Read a thresholds table; every key must be ``min_``/``max_``/``max_abs_`` + a score."""
    if not isinstance(data, Mapping):
        raise InputError("expected a table of thresholds", file=file, key=key)
    out = {}
    for name, value in data.items():
        prefix = next((p for p in _PREFIXES if name.startswith(p)), None)
        if prefix is None or len(name) == len(prefix):
            raise InputError(
                "a threshold key is min_SCORE, max_SCORE or max_abs_SCORE "
                "(e.g. max_abs_K_error_percent)",
                file=file,
                key=f"{key}.{name}",
            )
        score = name[len(prefix) :]
        where = {"file": file, "key": f"{key}.{name}"}
        if score not in SCORES and not _NUMBERED.match(score):
            near = difflib.get_close_matches(score, SCORES, n=1)
            hint = f" (did you mean '{prefix}{near[0]}'?)" if near else ""
            raise InputError(
                f"'{score}' is not a score of compare --json{hint}; a threshold on it would "
                "check nothing (the scores: docs/scores.md)",
                **where,
            )
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"expected a number, got {value!r}", **where)
        limit = float(value)
        if not math.isfinite(limit):
            raise InputError(f"expected a finite number, got {value!r}", **where)
        kind = prefix.rstrip("_")
        if limit < 0 and (kind == "max_abs" or (kind == "max" and _NON_NEGATIVE.search(score))):
            what = f"|{score}|" if kind == "max_abs" else score
            raise InputError(
                f"{what} is never negative: a limit of {value!r} fails every case "
                "(expected a number ≥ 0)",
                **where,
            )
        if kind == "min" and score.endswith("fit_percent") and limit > 100:
            raise InputError(
                f"a fit is at most 100 %: a limit of {value!r} fails every case "
                "(expected a number ≤ 100)",
                **where,
            )
        out[name] = Threshold(name, score, kind, limit)
    return out


@dataclass(frozen=True)
class Case:
    """One validation case: a measured file against a parameter set."""

    name: str
    measured: Path
    params: str
    thresholds: dict[str, Threshold] = field(default_factory=dict)
    own_thresholds: frozenset[str] = frozenset()
    specimen: str | None = None  # which specimen of the part was on the rig

    def applicable(self, scores: dict) -> tuple[list[Threshold], list[str]]:
        """The thresholds that apply to these scores, and the case's own that name none.

        A default threshold applies to the cases that have its score (a spectrum has no
        F_T fit, for instance); a case's own threshold must name one of its scores.
        """
        use = [t for t in self.thresholds.values() if t.score in scores]
        bad = [k for k in self.own_thresholds if self.thresholds[k].score not in scores]
        return use, sorted(bad)


@dataclass(frozen=True)
class Manifest:
    """A parsed manifest; ``cases[i].thresholds`` already merge the defaults."""

    title: str
    cases: tuple[Case, ...]
    thresholds: dict[str, Threshold]
    path: Path


def _inside(base: Path, text: str, allow_outside: bool, file: str, key: str) -> Path:
    """The case's file, resolved; it must lie in the manifest's folder (or below it).

    A path that leaves it — ``../secret/x.csv``, ``/etc/passwd``, a symbolic link pointing
    out — is refused unless ``allow_outside``: a report plots and hashes what it reads, so a
    manifest from elsewhere must not reach files beside or above its folder.
    """
    target = (base / text).resolve()
    if allow_outside or target.is_relative_to(base):
        return target
    how = ("an absolute path" if Path(text).is_absolute() else
           "through '..'" if ".." in Path(text).parts else "through a symbolic link")  # fmt: skip
    raise InputError(
        f"'{text}' leaves the manifest's folder {base} ({how}, to {target}); move the file "
        "into the folder, or give --allow-outside to read it there",
        file=file,
        key=key,
    )


def read_manifest(path: str | Path, allow_outside: bool = False) -> Manifest:
    """Read and validate a report manifest; errors name the file and the key.

    Parameters
    ----------
    path : str or path-like
        The manifest.
    allow_outside : bool, optional
        Let cases read files outside the manifest's folder (default False: a ``measured`` or
        ``params`` path that leaves it, by ``..``, an absolute path or a symbolic link, is an
        error naming the key).

    Raises
    ------
    InputError
        For a missing title or case list, a case without ``measured`` or ``params``, a duplicate
        case name, an unknown key, a bad threshold key, or a path that leaves the folder.  A
        measured or parameter file that does not exist is not an error here: that case is
        reported as errored and the others run.
    """
    p = Path(path)
    file = str(path)
    data = read_toml(p)
    base = p.parent.resolve()
    known = {"title", "thresholds", "cases"}
    for k in data:
        if k not in known:
            raise InputError(f"unknown key; expected {', '.join(sorted(known))}", file=file, key=k)
    title = data.get("title")
    if not isinstance(title, str) or not title.strip():
        raise InputError("missing (required): a non-empty string", file=file, key="title")
    check_name(title, "the title", file=file, key="title")  # it heads pages, XML and CSVs
    defaults = parse_thresholds(data.get("thresholds", {}), file, "thresholds")
    raw_cases = data.get("cases")
    if not isinstance(raw_cases, list) or not raw_cases:
        raise InputError("expected at least one [[cases]] entry", file=file, key="cases")
    cases = []
    seen = set()
    for i, c in enumerate(raw_cases):
        key = f"cases.{i}"
        if not isinstance(c, Mapping):
            raise InputError("expected a table", file=file, key=key)
        for k in c:
            if k not in ("name", "measured", "params", "thresholds", "specimen"):
                raise InputError(
                    "unknown key; expected name, measured, params, thresholds, specimen",
                    file=file,
                    key=f"{key}.{k}",
                )
        for k in ("measured", "params"):
            if not isinstance(c.get(k), str):
                raise InputError("missing (required): a path string", file=file, key=f"{key}.{k}")
        measured = _inside(base, c["measured"], allow_outside, file, f"{key}.measured")
        params = c["params"]
        if params not in BUILTIN_SETS:
            params = str(_inside(base, params, allow_outside, file, f"{key}.params"))
        name = c.get("name", Path(c["measured"]).stem)
        if not isinstance(name, str) or not name:
            raise InputError("expected a non-empty string", file=file, key=f"{key}.name")
        check_name(name, "the case name", file=file, key=f"{key}.name")
        if name in seen:
            raise InputError(f"case name '{name}' is used twice", file=file, key=f"{key}.name")
        seen.add(name)
        own = parse_thresholds(c.get("thresholds", {}), file, f"{key}.thresholds")
        specimen = c.get("specimen")
        if specimen is not None and (not isinstance(specimen, str) or not specimen.strip()):
            raise InputError("expected a non-empty string", file=file, key=f"{key}.specimen")
        specimen = specimen.strip() if specimen else None
        cases.append(Case(name, measured, params, {**defaults, **own}, frozenset(own), specimen))
    return Manifest(title.strip(), tuple(cases), defaults, p)
