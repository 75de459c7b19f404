"""What the report shows of a case's scores: labels with units, the key rows, thresholds.

The flattened scores of a case (``F_T_fit_percent``, ``measured_K_N_per_mm``, …) are many; a
reviewer needs a handful.  :func:`key_rows` picks the scores that carry a threshold plus K,
φ_K, the loop area and the F_T and p1 fits, each with its unit, its measured and predicted
values where it has them, its threshold and the verdict.  :func:`score_unit` reads the unit
from a score's name (the ``compare --json`` keys carry it as a suffix).
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "KeyRow",
    "PathNames",
    "flags",
    "key_rows",
    "score_label",
    "score_unit",
    "short_hash",
    "threshold_text",
]

#: Unit suffixes of score names, longest first.
_UNITS = (
    ("_N_per_mm", "N/mm"),
    ("_percent", "%"),
    ("_deg", "deg"),
    ("_hz", "Hz"),
    ("_mm", "mm"),
    ("_kPa", "kPa"),
    ("_J", "J"),
    ("_N", "N"),
    ("_s", "s"),
)

#: Readable names of the common scores (unit added from the name).
_LABELS = {
    "K_error_percent": "K error",
    "phi_error_deg": "φ_K error",
    "F_T_fit_percent": "F_T fit",
    "F_T_nrmse": "F_T nrmse",
    "p1_fit_percent": "p1 fit",
    "p1_nrmse": "p1 nrmse",
    "loop_area_error_percent": "loop area error",
    "loop_shape_distance": "loop shape distance",
    "p1_min_error_kPa": "p1 min error",
    "K_error_rms_percent": "K error, rms over points",
    "phi_error_rms_deg": "φ_K error, rms over points",
    "loss_angle_energy_error_deg": "loss angle from loop area, error",
}


def score_unit(name: str) -> str:
    """The unit a score's name carries (``"1"`` for a ratio or count).

    >>> score_unit("measured_K_N_per_mm"), score_unit("F_T_nrmse"), score_unit("phi_error_deg")
    ('N/mm', '1', 'deg')
    """
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return unit
    if re.search(r"_percent_\d+$", name):
        return "%"
    return "1"


def score_label(name: str) -> str:
    """``"K error [%]"`` for ``K_error_percent``; other names keep their key and get a unit."""
    unit = score_unit(name)
    return f"{_LABELS.get(name, name)} [{'–' if unit == '1' else unit}]"


def threshold_text(t: Any) -> str:
    """A threshold as a reviewer reads it: ``|·| ≤ 5``, ``≥ 90``, ``≤ 0.1``."""
    if t.kind == "max_abs":
        return f"|·| ≤ {t.limit:g}"
    return f"≥ {t.limit:g}" if t.kind == "min" else f"≤ {t.limit:g}"


@dataclass(frozen=True)
class KeyRow:
    """One visible row of a case's table (values SI-free, in the units of their labels)."""

    quantity: str
    measured: float | None
    predicted: float | None
    score: str
    value: float | None
    threshold: str
    verdict: str


#: (quantity [unit], measured key, predicted key, score key) of a time-history case.
_HISTORY_ROWS = (
    ("K [N/mm]", "measured_K_N_per_mm", "predicted_K_N_per_mm", "K_error_percent"),
    ("φ_K [deg]", "measured_phi_K_deg", "predicted_phi_K_deg", "phi_error_deg"),
    ("loop area W [J]", "measured_loop_area_J", "predicted_loop_area_J", "loop_area_error_percent"),
    ("F_T", None, None, "F_T_fit_percent"),
    ("F_T", None, None, "F_T_nrmse"),
    ("p1", None, None, "p1_fit_percent"),
    ("p1 min [kPa]", "measured_p1_min_kPa", "predicted_p1_min_kPa", "p1_min_error_kPa"),
)
_SPECTRUM_ROWS = (
    ("K, worst point", None, None, "K_error_percent"),
    ("K, all points", None, None, "K_error_rms_percent"),
    ("φ_K, worst point", None, None, "phi_error_deg"),
    ("φ_K, all points", None, None, "phi_error_rms_deg"),
)


def key_rows(scores: Mapping[str, Any], thresholds: Sequence[Any], errored: bool) -> list[KeyRow]:
    """The visible rows of a case: key quantities, then any other thresholded score.

    Parameters
    ----------
    scores : mapping
        The case's flattened scores.
    thresholds : sequence of Threshold
        The thresholds that apply to the case.
    errored : bool
        True when the case did not run (no verdicts).
    """
    by_score: dict[str, list[Any]] = {}
    for t in thresholds:
        by_score.setdefault(t.score, []).append(t)
    spectrum = "points_compared" in scores
    rows = []
    seen = set()
    for quantity, mk, pk, sk in _SPECTRUM_ROWS if spectrum else _HISTORY_ROWS:
        if sk not in scores and not by_score.get(sk):
            continue
        rows.append(_row(quantity, scores, mk, pk, sk, by_score.get(sk, []), errored))
        seen.add(sk)
    for sk, ts in by_score.items():
        if sk not in seen:
            rows.append(_row(_LABELS.get(sk, sk), scores, None, None, sk, ts, errored))
    return rows


def _row(quantity, scores, mk, pk, sk, ts, errored) -> KeyRow:
    value = scores.get(sk)
    verdict = ""
    if ts and not errored:
        verdict = "fail" if any(t.check(value) for t in ts) else "pass"
    return KeyRow(
        quantity,
        scores.get(mk) if mk else None,
        scores.get(pk) if pk else None,
        score_label(sk),
        value if not isinstance(value, bool) else None,
        ", ".join(threshold_text(t) for t in ts),
        verdict,
    )


def flags(o: Any) -> list[str]:
    """The notes a case raises beside its verdict (they do not fail it).

    Any true ``*_flag`` score — ``loss_angle_flag`` (the loop's energy and φ_K disagree by more
    than 2°, docs/scores.md) reads "loss angle check" — then the case's ``warnings`` and
    ``flags`` lists, where another part (the cavitation check, say) attaches its notes.
    """
    out = [
        k.removesuffix("_flag").replace("_", " ") + " check"
        for k, v in (o.scores or {}).items()
        if v is True and k.endswith("_flag") and not k.startswith(("measured_", "predicted_"))
    ]
    for attr in ("warnings", "flags"):
        out += [str(f) for f in getattr(o, attr, None) or []]
    return out


def short_hash(digest: str) -> str:
    """The first 12 hex digits of a sha256 (48 bits: a collision among a lab's files is
    vanishingly unlikely, and the full digest is in the provenance)."""
    return digest[:12]


class PathNames:
    """Paths as the report prints them: relative to the manifest's folder, never absolute.

    Free text (error messages, tracebacks, provenance) gets the same treatment: the manifest's
    folder, the package's folder and the home folder are cut out of it.
    """

    def __init__(self, manifest_path: str | Path) -> None:
        self.base = Path(manifest_path).resolve().parent
        package = Path(__file__).resolve().parents[2]
        self._prefixes = [
            (str(self.base) + os.sep, ""),
            (str(package) + os.sep, ""),
            (str(Path.home()) + os.sep, "~" + os.sep),
        ]

    def name(self, path: str | Path) -> str:
        """A file's name for the report (a built-in set's name stays as it is)."""
        p = Path(path)
        if not p.is_absolute():
            return str(path)
        try:
            return os.path.relpath(p, self.base)
        except ValueError:  # another drive (Windows)
            return p.name

    def text(self, text: str) -> str:
        """Free text with the machine's folders cut out."""
        for prefix, repl in self._prefixes:
            text = text.replace(prefix, repl)
        return text
