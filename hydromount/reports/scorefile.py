"""The report's score tables: ``scores.csv`` (the key scores, readable) and ``scores-all.csv``.

``scores.csv`` is what a reviewer opens in a spreadsheet: one row per case, worst first — case,
state, kind, the measured and parameter files relative to the manifest's folder (and the
specimen, when the manifest names any), then the
thresholded scores in the manifest's order, then the other key scores (K, φ_K, loop area, the
F_T and p1 fits, the measured and predicted K and φ_K, the test point), each to 5 significant
digits, then the failed thresholds and the message.  ``scores-all.csv`` has the same first
columns and every score of ``compare --json`` flattened, at full precision (``repr`` of the
float: it reads back to the same number).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..datasets.atomic import atomic_write
from .scoretable import PathNames

__all__ = ["KEY_SCORES", "key_score_names", "write_scores_csv"]

#: The key scores of ``scores.csv`` after the thresholded ones, in this order (a column only
#: when some case has the score).
KEY_SCORES = (
    "K_error_percent",
    "phi_error_deg",
    "F_T_fit_percent",
    "p1_fit_percent",
    "frf_K_error_percent",
    "frf_phi_error_deg",
    "loop_area_error_percent",
    "p1_min_error_kPa",
    "K_error_rms_percent",
    "phi_error_rms_deg",
    "measured_frequency_hz",
    "measured_amplitude_mm",
    "measured_K_N_per_mm",
    "predicted_K_N_per_mm",
    "measured_phi_K_deg",
    "predicted_phi_K_deg",
    "points_compared",
)
#: Significant digits of ``scores.csv`` (4 would show 89.86 against a limit of 90; 5 keeps
#: one more for a K error in per cent of a few hundred N/mm).
DIGITS = 5


def key_score_names(outcomes: Sequence[Any], thresholded: Sequence[str]) -> list[str]:
    """The score columns of ``scores.csv``: the thresholded ones, then :data:`KEY_SCORES`,
    each only when some case has it."""
    have = {k for o in outcomes for k in o.scores}
    names: list[str] = []
    for s in (*thresholded, *KEY_SCORES):
        if s in have and s not in names:
            names.append(s)
    return names


def _all_names(outcomes: Sequence[Any]) -> list[str]:
    names: list[str] = []
    for o in outcomes:
        for k in o.scores:
            if k not in names:
                names.append(k)
    return names


def _cell(value: Any, digits: int | None) -> str:
    """A cell: empty for a missing score, true/false, the float to ``digits`` significant
    digits (``None``: its repr, every digit)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if digits is None else f"{value:.{digits}g}"


def write_scores_csv(
    path: Path,
    outcomes: Sequence[Any],
    names: PathNames | None = None,
    thresholded: Sequence[str] = (),
    everything: bool = False,
) -> Path:
    """Write one score table (under a temporary name, renamed when complete).

    Parameters
    ----------
    path : Path
        The CSV to write.
    outcomes : sequence of CaseOutcome
        The cases, worst first.
    names : PathNames, optional
        Paths relative to the manifest's folder (absolute without it).
    thresholded : sequence of str
        The scores the manifest thresholds, in its order (the first score columns).
    everything : bool
        True: every score at full precision (``scores-all.csv``); False: the key scores to
        :data:`DIGITS` significant digits (``scores.csv``).
    """
    scores = _all_names(outcomes) if everything else key_score_names(outcomes, thresholded)
    digits = None if everything else DIGITS
    show = names.name if names is not None else str
    specimen = any(getattr(o, "specimen", None) for o in outcomes)  # a column when named
    with atomic_write(path, newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["case", "state", "kind", "measured", "params"] + ["specimen"] * specimen
                   + [*scores, "failures", "message"])  # fmt: skip
        for o in outcomes:
            w.writerow(
                [o.name, o.state, o.kind or "", show(o.measured), show(o.params)]
                + [getattr(o, "specimen", None) or ""] * specimen
                + [_cell(o.scores.get(n), digits) for n in scores]
                + ["; ".join(o.failures), (o.message or "").replace("\n", " ")]
            )
    return path
