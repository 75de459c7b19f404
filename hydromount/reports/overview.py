"""The campaign at a glance: K and φ_K errors of every case against frequency.

:func:`case_points` takes what a case's comparison gave (the ``compare --json`` object) and
returns its points — one for a time history, one per frequency and amplitude for a spectrum —
so that the report can carry them from a worker process as plain numbers.
:func:`plot_overview` draws them all: the errors against frequency (one marker shape per
amplitude, the failed cases in red, the default threshold band shaded), and, below, the measured
and predicted K(f) and φ_K(f) of the spectra with the time-history cases as single points.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["case_points", "plot_overview"]

_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*", "<", ">")
_MAX_NAMED = 12
_NAME_CHARS = 24  # a failed case's name beside its marker, cut to this (the table has it all)
_PASS_COLOUR = "tab:blue"
_FAIL_COLOUR = "tab:red"
_BAND = {"color": "tab:green", "alpha": 0.13, "lw": 0}
#: A case's own band: hatched over its frequencies (fill_between takes no "lw" with hatch).
_OWN_BAND = {"facecolor": "none", "edgecolor": "tab:olive", "hatch": "///", "alpha": 0.5}
#: The lower row: measured filled black, solid; predicted open red, dashed — the colours of
#: the sides in every case's figure (hydromount.compare.plot).
_MEASURED = {"color": "k", "mfc": "k"}
_PREDICTED = {"color": "tab:red", "mfc": "none", "ls": "--"}
_NEUTRAL = "0.45"


def _get(d: Mapping[str, Any], *keys: str) -> float | None:
    for k in keys:
        if not isinstance(d, Mapping):
            return None
        d = d.get(k)  # type: ignore[assignment]
    if isinstance(d, bool) or not isinstance(d, (int, float)):
        return None
    return float(d)


def case_points(scores: Mapping[str, Any]) -> list[dict[str, float | None]]:
    """The overview's points of one case, from its ``compare --json`` object.

    Parameters
    ----------
    scores : mapping
        ``result.to_dict()`` of a time-history or spectrum comparison.

    Returns
    -------
    list of dict
        Keys ``frequency_hz`` [Hz], ``amplitude_mm`` [mm], ``K_error_percent`` [%],
        ``phi_error_deg`` [deg], ``K_measured_N_per_mm``, ``K_predicted_N_per_mm`` [N/mm],
        ``phi_K_measured_deg``, ``phi_K_predicted_deg`` [deg]; a missing value is None.

    Examples
    --------
    >>> case_points({"K_error_percent": 2.0, "phi_error_deg": -1.0,
    ...              "measured": {"frequency_hz": 10.0, "amplitude_mm": 0.5}})[0]["frequency_hz"]
    10.0
    """
    if isinstance(scores.get("points"), list):  # a spectrum: one point per (f, X)
        keys = (
            "frequency_hz",
            "amplitude_mm",
            "K_error_percent",
            "phi_error_deg",
            "K_measured_N_per_mm",
            "K_predicted_N_per_mm",
            "phi_K_measured_deg",
            "phi_K_predicted_deg",
        )
        return [{k: _get(p, k) for k in keys} for p in scores["points"]]
    return [
        {
            "frequency_hz": _get(scores, "measured", "frequency_hz"),
            "amplitude_mm": _get(scores, "measured", "amplitude_mm"),
            "K_error_percent": _get(scores, "K_error_percent"),
            "phi_error_deg": _get(scores, "phi_error_deg"),
            "K_measured_N_per_mm": _get(scores, "measured", "K_N_per_mm"),
            "K_predicted_N_per_mm": _get(scores, "predicted", "K_N_per_mm"),
            "phi_K_measured_deg": _get(scores, "measured", "phi_K_deg"),
            "phi_K_predicted_deg": _get(scores, "predicted", "phi_K_deg"),
        }
    ]


def _amplitude_key(a: float | None) -> str:
    return "?" if a is None else f"{a:.3g}"


def _limits(thresholds: Mapping[str, Any], score: str) -> tuple[float, float]:
    """The pass band (low, high) that the thresholds on one score allow (±inf if open)."""
    inf = float("inf")
    lo, hi = -inf, inf
    for t in thresholds.values():
        if t.score != score:
            continue
        if t.kind == "max_abs":
            lo, hi = max(lo, -t.limit), min(hi, t.limit)
        elif t.kind == "max":
            hi = min(hi, t.limit)
        elif t.kind == "min":
            lo = max(lo, t.limit)
    return lo, hi


def _band(ax: Axes, thresholds: Mapping[str, Any], score: str) -> bool:
    """Shade the pass band of a score's default threshold (after the points are drawn)."""
    inf = float("inf")
    lo, hi = _limits(thresholds, score)
    if lo == -inf and hi == inf:
        return False
    finite = [v for v in (lo, hi) if abs(v) < inf]
    pad = 0.2 * (hi - lo) if len(finite) == 2 else 0.2 * max(abs(finite[0]), 1.0)
    ylo, yhi = ax.get_ylim()
    ylo = min(ylo, lo - pad) if lo > -inf else ylo
    yhi = max(yhi, hi + pad) if hi < inf else yhi
    ax.axhspan(max(lo, ylo), min(hi, yhi), **_BAND)
    for v in finite:
        ax.axhline(v, color=_BAND["color"], lw=0.8, ls="--")
    ax.set_ylim(ylo, yhi)
    return True


def _own_bands(
    ax: Axes,
    outcomes: Sequence[Any],
    defaults: Mapping[str, Any],
    case_limits: Mapping[str, Mapping[str, Any]],
    score: str,
) -> bool:
    """Shade, over each case's own frequencies, the band of a case whose limit on ``score``
    is not the default one (hatched, so that it reads apart from the default band)."""
    inf = float("inf")
    default = _limits(defaults, score)
    f_all = [p["frequency_hz"] for o in outcomes for p in o.points or [] if p.get("frequency_hz")]
    if not f_all:
        return False
    pad = 0.015 * (max(f_all) - min(f_all) or max(f_all))
    drawn = False
    ylo, yhi = ax.get_ylim()
    for o in outcomes:
        lo, hi = _limits(case_limits.get(o.name, {}), score)
        if (lo, hi) == default or (lo == -inf and hi == inf):
            continue
        fs = [p["frequency_hz"] for p in o.points or [] if p.get("frequency_hz") is not None]
        if not fs:
            continue
        span = [min(fs) - pad, max(fs) + pad]
        top, bottom = min(hi, 1e300), max(lo, -1e300)
        ax.fill_between(span, bottom, top, **_OWN_BAND)
        for v in (lo, hi):
            if abs(v) < inf:
                ax.plot(span, [v, v], color=_OWN_BAND["edgecolor"], lw=0.8, ls=":")
                ylo, yhi = min(ylo, v - 0.1 * abs(v)), max(yhi, v + 0.1 * abs(v))
        drawn = True
    ax.set_ylim(ylo, yhi)
    return drawn


def _series(outcomes: Sequence[Any]) -> list[tuple[Any, str, list[dict]]]:
    """(outcome, amplitude key, points sorted by frequency) for every case and amplitude."""
    out = []
    for o in outcomes:
        by_amp: dict[str, list[dict]] = {}
        for p in getattr(o, "points", None) or []:
            if p.get("frequency_hz") is None:
                continue
            by_amp.setdefault(_amplitude_key(p.get("amplitude_mm")), []).append(p)
        for amp, pts in by_amp.items():
            out.append((o, amp, sorted(pts, key=lambda p: p["frequency_hz"])))
    return out


def _xy(pts: list[dict], key: str) -> tuple[list[float], list[float]]:
    sel = [p for p in pts if p.get(key) is not None]
    return [p["frequency_hz"] for p in sel], [p[key] for p in sel]


def plot_overview(
    outcomes: Sequence[Any],
    thresholds: Mapping[str, Any],
    path: Any = None,
    case_limits: Mapping[str, Mapping[str, Any]] | None = None,
) -> Figure | None:
    """Draw the campaign's overview; None when no case has a frequency to plot.

    Parameters
    ----------
    outcomes : sequence of CaseOutcome
        The cases, each with ``points`` (:func:`case_points`), ``state`` and ``name``.
    thresholds : mapping of Threshold
        The manifest's default thresholds: the band of ``K_error_percent`` and ``phi_error_deg``
        is shaded over the whole axis.
    path : str, path-like or file-like, optional
        Where to save the figure.
    case_limits : mapping of str to mapping of Threshold, optional
        Each case's thresholds by case name (defaults merged with its own): a case whose band
        differs from the default gets its own, hatched, over its frequencies.

    Returns
    -------
    matplotlib.figure.Figure or None
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ..datasets.figures import save_figure

    series = _series(outcomes)
    if not series:
        return None
    amps = sorted(
        {a for _o, a, _p in series}, key=lambda a: (a == "?", float(a) if a != "?" else 0)
    )
    marker = {a: _MARKERS[i % len(_MARKERS)] for i, a in enumerate(amps)}
    spectra = any(len(p) > 1 for _o, _a, p in series)
    rows = 2 if spectra else 1
    fig = Figure(figsize=(9.0, 3.3 * rows + 1.0), layout="constrained")
    axes = fig.subplots(rows, 2, squeeze=False)
    labelled: set[str] = set()
    # failed single-point cases are named beside their marker, while that stays readable
    name_them = sum(o.state != "pass" and len(p) == 1 for o, _a, p in series) <= _MAX_NAMED
    for o, amp, pts in series:
        failed = o.state != "pass"
        colour = _FAIL_COLOUR if failed else _PASS_COLOUR
        style = {
            "marker": marker[amp],
            "color": colour,
            "ms": 7 if failed else 6,
            "mfc": colour if failed else "white",
            "mew": 1.3,
            "lw": 1.0 if len(pts) > 1 else 0,
            "zorder": 4 if failed else 3,  # a failure is never hidden under a pass
        }
        for ax, key in ((axes[0, 0], "K_error_percent"), (axes[0, 1], "phi_error_deg")):
            f, y = _xy(pts, key)
            ax.plot(f, y, **style)
            if name_them and failed and len(pts) == 1 and y and o.name not in labelled:
                label = o.name if len(o.name) <= _NAME_CHARS else o.name[: _NAME_CHARS - 1] + "…"
                ax.annotate(
                    label,
                    (f[0], y[0]),
                    xytext=(4, 4),
                    textcoords="offset points",
                    fontsize=7,
                    color=_FAIL_COLOUR,
                ).set_in_layout(False)  # a name near the edge must not shrink the axes
        if failed:
            labelled.add(o.name)
        if rows == 2:
            for ax, meas, pred in (
                (axes[1, 0], "K_measured_N_per_mm", "K_predicted_N_per_mm"),
                (axes[1, 1], "phi_K_measured_deg", "phi_K_predicted_deg"),
            ):
                for key, side in ((meas, _MEASURED), (pred, _PREDICTED)):
                    f, y = _xy(pts, key)
                    # one point: a marker, no line ("none", not lw=0: a dashed line of width
                    # 0 has a dash pattern of zeros, which matplotlib 3.9 refuses to draw)
                    style = side if len(pts) > 1 else {**side, "ls": "none"}
                    ax.plot(f, y, marker=marker[amp], ms=5, lw=1.0, **style)
    bands, own = [], []
    for ax, score, label in (
        (axes[0, 0], "K_error_percent", "K error [%]"),
        (axes[0, 1], "phi_error_deg", "φ_K error [deg]"),
    ):
        ax.axhline(0.0, color="0.6", lw=0.6)
        own.append(_own_bands(ax, outcomes, thresholds, case_limits or {}, score))
        bands.append(_band(ax, thresholds, score))
        ax.set_ylabel(label)
        ax.set_xlabel("frequency [Hz]")
        ax.grid(True, lw=0.3, alpha=0.6)
    if rows == 2:
        axes[1, 0].set_ylabel("K [N/mm]")
        axes[1, 1].set_ylabel("φ_K [deg]")
        for ax in axes[1]:
            ax.set_xlabel("frequency [Hz]")
            ax.grid(True, lw=0.3, alpha=0.6)
            ax.set_title("measured (black, filled) and predicted (red, open)", fontsize=9)
    handles: list[Any] = [
        Line2D([], [], marker=marker[a], color=_NEUTRAL, mfc="0.85", lw=0, label=f"X = {a} mm")
        for a in amps
    ]
    handles.append(
        Line2D([], [], marker="o", color=_PASS_COLOUR, mfc="white", lw=0, label="pass (open)")
    )
    handles.append(
        Line2D([], [], marker="o", color=_FAIL_COLOUR, lw=0, label="fail or error (filled)")
    )
    if rows == 2:
        handles.append(Line2D([], [], marker="o", lw=1.0, label="measured", **_MEASURED))
        handles.append(Line2D([], [], marker="o", lw=1.0, label="predicted", **_PREDICTED))
    if any(bands):
        handles.append(Patch(facecolor="tab:green", alpha=0.3, label="default limit band"))
    if any(own):
        handles.append(Patch(label="a case's own limit band", **_OWN_BAND))
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncols=min(len(handles), 5),
        frameon=False,
        fontsize=8,
    )
    n_fail = sum(o.state != "pass" for o in outcomes)
    fig.suptitle(f"Overview: {len(outcomes)} cases, {n_fail} not passed — errors against frequency")
    if path is not None:
        save_figure(fig, path)
    return fig
