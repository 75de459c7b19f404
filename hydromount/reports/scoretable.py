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
    "flag_badges",
    "flags",
    "key_rows",
    "margin_text",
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
    "frf_K_error_percent": "FRF |K| error, median",
    "frf_phi_error_deg": "FRF φ_K error, median",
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


def margin_text(t: Any, value: float | None) -> str | None:
    """How far a failing value is from its limit (None when it passes or is missing).

    >>> from hydromount.datasets.manifest import Threshold
    >>> margin_text(Threshold("min_F_T_fit_percent", "F_T_fit_percent", "min", 90.0), 89.86)
    '0.14 short of ≥ 90 (0.16 % of the limit)'
    >>> margin_text(Threshold("max_abs_phi_error_deg", "phi_error_deg", "max_abs", 2.0), -2.41)
    '0.41 over |·| ≤ 2 (21 % of the limit)'
    """
    if value is None or isinstance(value, bool) or t.check(value) is None:
        return None
    if t.kind == "min":
        gap, word = t.limit - value, "short of"
    else:
        gap, word = (abs(value) if t.kind == "max_abs" else value) - t.limit, "over"
    share = f" ({100 * gap / abs(t.limit):.2g} % of the limit)" if t.limit else ""
    return f"{gap:.2g} {word} {threshold_text(t)}{share}"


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
    margin: str | None = None  # how far a failed value is from its limit


#: (quantity [unit], measured key, predicted key, score key) of a time-history case.  F̂_T1,
#: the first harmonic of F_T [N], is K·X of each side (:func:`_with_derived`).
_HISTORY_ROWS = (
    ("K [N/mm]", "measured_K_N_per_mm", "predicted_K_N_per_mm", "K_error_percent"),
    ("φ_K [deg]", "measured_phi_K_deg", "predicted_phi_K_deg", "phi_error_deg"),
    ("loop area W [J]", "measured_loop_area_J", "predicted_loop_area_J", "loop_area_error_percent"),
    ("F_T: F̂_T1 [N]", "measured_F_T1_N", "predicted_F_T1_N", "F_T_fit_percent"),
    ("F_T: F̂_T1 [N]", "measured_F_T1_N", "predicted_F_T1_N", "F_T_nrmse"),
    ("p1: min [kPa]", "measured_p1_min_kPa", "predicted_p1_min_kPa", "p1_fit_percent"),
    ("p1 min [kPa]", "measured_p1_min_kPa", "predicted_p1_min_kPa", "p1_min_error_kPa"),
)
#: A spectrum's rows: the worst point's measured and predicted values, from its points.
_SPECTRUM_ROWS = (
    ("K at the worst point [N/mm]", "worst_K_measured", "worst_K_predicted", "K_error_percent"),
    ("K, all points", None, None, "K_error_rms_percent"),
    ("φ_K at the worst point [deg]", "worst_phi_measured", "worst_phi_predicted",
     "phi_error_deg"),
    ("φ_K, all points", None, None, "phi_error_rms_deg"),
)  # fmt: skip


def _product(a: Any, b: Any) -> float | None:
    ok = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (a, b))
    return a * b if ok else None


def _worst(points: Sequence[Mapping[str, Any]], scores: Mapping[str, Any], what: str):
    """The point of a spectrum where ``what`` (``K`` or ``phi``) errs most (None if unknown)."""
    f = scores.get(f"worst_{what}_error_at_frequency_hz")
    x = scores.get(f"worst_{what}_error_at_amplitude_mm")
    for p in points:
        if p.get("frequency_hz") == f and p.get("amplitude_mm") == x:
            return p
    return None


def _with_derived(scores: Mapping[str, Any], points: Sequence[Mapping[str, Any]]) -> dict:
    """The scores plus the values the key rows show that are not scores themselves."""
    out = dict(scores)
    for side in ("measured", "predicted"):
        k, x = scores.get(f"{side}_K_N_per_mm"), scores.get(f"{side}_amplitude_mm")
        out[f"{side}_F_T1_N"] = _product(k, x)  # [N/mm] x [mm]
    for what, key in (("K", "K_{}_N_per_mm"), ("phi", "phi_K_{}_deg")):
        p = _worst(points, scores, what) or {}
        out[f"worst_{what}_measured"] = p.get(key.format("measured"))
        out[f"worst_{what}_predicted"] = p.get(key.format("predicted"))
    return out


def key_rows(
    scores: Mapping[str, Any],
    thresholds: Sequence[Any],
    errored: bool,
    points: Sequence[Mapping[str, Any]] = (),
) -> list[KeyRow]:
    """The visible rows of a case: key quantities, then any other thresholded score.

    Parameters
    ----------
    scores : mapping
        The case's flattened scores.
    thresholds : sequence of Threshold
        The thresholds that apply to the case.
    errored : bool
        True when the case did not run (no verdicts).
    points : sequence of mapping, optional
        The case's overview points (:func:`hydromount.reports.overview.case_points`): a
        spectrum's worst point gives its rows' measured and predicted values.
    """
    by_score: dict[str, list[Any]] = {}
    for t in thresholds:
        by_score.setdefault(t.score, []).append(t)
    spectrum = "points_compared" in scores
    values = _with_derived(scores, points)
    rows = []
    seen = set()
    for quantity, mk, pk, sk in _SPECTRUM_ROWS if spectrum else _HISTORY_ROWS:
        if sk not in scores and not by_score.get(sk):
            continue
        rows.append(_row(quantity, values, mk, pk, sk, by_score.get(sk, []), errored))
        seen.add(sk)
    for sk, ts in by_score.items():
        if sk not in seen:
            rows.append(_row(_LABELS.get(sk, sk), values, None, None, sk, ts, errored))
    return rows


def _row(quantity, scores, mk, pk, sk, ts, errored) -> KeyRow:
    value = scores.get(sk)
    verdict = ""
    margins: list[str] = []
    if ts and not errored:
        verdict = "fail" if any(t.check(value) for t in ts) else "pass"
        margins = [m for t in ts if (m := margin_text(t, value))]
    return KeyRow(
        quantity,
        scores.get(mk) if mk else None,
        scores.get(pk) if pk else None,
        score_label(sk),
        value if not isinstance(value, bool) else None,
        ", ".join(threshold_text(t) for t in ts),
        verdict,
        "; ".join(margins) or None,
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


#: Short names of the flags, by a word their full text holds (first match wins).
_BADGES = (("cavitation", "cavitation"), ("loss angle", "loss angle"), ("range", "out of range"))


def flag_badges(o: Any) -> list[tuple[str, str]]:
    """(badge, full text) of each flag of a case (:func:`flags`): a word or two for the
    summary table, the whole sentence for the hover text and the case's section.

    >>> class O: scores, warnings = {}, ["predicted cavitation: p1 falls to 0.4 kPa"]
    >>> flag_badges(O())
    [('cavitation', 'predicted cavitation: p1 falls to 0.4 kPa')]
    """
    out = []
    for text in flags(o):
        low = text.lower()
        badge = next((b for word, b in _BADGES if word in low), None)
        if badge is None:
            words = text.split(":")[0].split()
            badge = " ".join(words[:3]) + ("…" if len(words) > 3 else "")
        out.append((badge, text))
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
