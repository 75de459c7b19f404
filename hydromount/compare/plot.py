"""Figures of a comparison: time histories and loops (Figs. 6 and 8), spectra (Figs. 9–10).

Figures are built with :class:`matplotlib.figure.Figure` directly, not pyplot, so they need no
display and leave no global state (saving uses the Agg canvas).  Measured is drawn solid,
predicted dashed, as in the paper.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..datasets.figures import save_figure
from .align import loop_polyline

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .histories import CompareResult
    from .spectra import SpectraResult

__all__ = ["plot_histories", "plot_spectra"]

_MAX_CYCLES_SHOWN = 3
_MEAS = {"color": "k", "lw": 1.2}
_PRED = {"color": "tab:red", "lw": 1.2, "ls": "--"}
_X = {"color": "tab:blue", "lw": 1.0, "ls": ":"}
#: Figure width [in]: a print page's text width at 90 % scale, so 10 pt text stays ≥ 8 pt on paper.
_WIDTH_IN = 9.0


def _save(fig: Figure, path: Any) -> Figure:
    if path is None:
        return fig
    save_figure(fig, path)
    return fig


def _signal_row(ax_t, ax_loop, res: CompareResult, name: str, scale: float, unit: str) -> list:
    """One row: the signal against time with x, and its loop against x; returns the handles."""
    meas, pred = res.measured, res.predicted
    t0 = meas.window_s[1] - min(meas.cycles_used, _MAX_CYCLES_SHOWN) / meas.sine.frequency_hz
    shown = meas.t >= t0
    t_ms = (meas.t[shown] - t0) * 1e3
    y_meas = getattr(meas, name)
    (h_meas,) = ax_t.plot(t_ms, y_meas[shown] * scale, label="measured", **_MEAS)
    (h_pred,) = ax_t.plot(t_ms, res.aligned[name][shown] * scale, label="predicted", **_PRED)
    ax_t.set_xlabel("t [ms]")
    ax_t.set_ylabel(f"{name} [{unit}]")
    ax_x = ax_t.twinx()
    (h_x,) = ax_x.plot(t_ms, meas.x[shown] * 1e3, label="x(t) measured, right axis", **_X)
    ax_x.set_ylabel("x [mm]", color=_X["color"])
    ax_x.tick_params(axis="y", colors=_X["color"])
    ax_t.set_zorder(ax_x.get_zorder() + 1)  # the signals over the x trace
    ax_t.patch.set_visible(False)
    xm = meas.x - meas.sine.offset_m
    ax_loop.plot(xm * 1e3, y_meas * scale, label="measured", **_MEAS)
    xl, yl = loop_polyline(pred, getattr(pred, name))
    ax_loop.plot(
        np.append(xl, xl[0]) * 1e3, np.append(yl, yl[0]) * scale, label="predicted", **_PRED
    )
    ax_loop.set_xlabel("x [mm]")
    ax_loop.set_ylabel(f"{name} [{unit}]")
    return [h_meas, h_pred, h_x]


def plot_histories(res: CompareResult, path: Any = None) -> Figure:
    """F_T(t) with x(t) and the F_T–x loops; p1(t) and the p1–x loops where both have p1.

    One legend for the figure, below the axes (never over a trace), names the measured,
    predicted and x(t) lines.

    Parameters
    ----------
    res : CompareResult
        The comparison.
    path : str, path-like or file-like, optional
        Where to save the figure (PNG for a file-like object).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    with_p1 = "p1" in res.aligned
    rows = 2 if with_p1 else 1
    fig = Figure(figsize=(_WIDTH_IN, 3.3 * rows + 0.8), layout="constrained")
    axes = fig.subplots(rows, 2, squeeze=False, width_ratios=[1.6, 1])
    handles = _signal_row(axes[0, 0], axes[0, 1], res, "F_T", 1.0, "N")
    if with_p1:
        _signal_row(axes[1, 0], axes[1, 1], res, "p1", 1e-3, "kPa")
    fig.legend(handles=handles, loc="outside lower center", ncols=3, frameon=False)
    d = res.scores
    meas = res.measured
    fig.suptitle(
        f"{Path(meas.label).name}: {meas.sine.frequency_hz:.4g} Hz, "
        f"X = {meas.sine.amplitude_m * 1e3:.3g} mm\nK error "
        f"{_num(d['K_error_percent'], '+.3g')} %, φ_K error "
        f"{_num(d['phi_error_deg'], '+.3g')} deg, F_T fit {_num(d['F_T']['fit_percent'], '.3g')} %"
    )
    return _save(fig, path)


def _num(v: float | None, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def plot_spectra(res: SpectraResult, path: Any = None) -> Figure:
    """K and φ_K against frequency, measured (solid, markers) and predicted (dashed), per X.

    The legend sits below the axes.  One amplitude: the sides in the colours of the time
    histories' figure (measured black, predicted red).  Several: one colour per amplitude, the
    line style for the side.
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    fig = Figure(figsize=(_WIDTH_IN, 6.8), layout="constrained")
    ax_k, ax_p = fig.subplots(2, 1, sharex=True)
    mv, pv = res.measured.values, res.predicted.values
    colors = ("k", "tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple")
    amps = sorted({float(a) for a in mv["amplitude"]})
    one = len(amps) == 1
    for i, a in enumerate(amps):
        c = colors[i % len(colors)]
        lab = f"X = {a * 1e3:.3g} mm"
        for vals, style, what in ((mv, "-o", "measured"), (pv, "--", "predicted")):
            if one:
                c = (_MEAS if what == "measured" else _PRED)["color"]
            sel = np.abs(vals["amplitude"] - a) <= 1e-3 * a
            order = np.argsort(vals["frequency"][sel])
            f = vals["frequency"][sel][order]
            ax_k.plot(f, vals["K"][sel][order] * 1e-3, style, color=c, ms=3, label=f"{lab} {what}")
            ax_p.plot(f, np.degrees(vals["phi_K"][sel][order]), style, color=c, ms=3)
    ax_k.set_ylabel("K [N/mm]")
    ax_p.set_ylabel("φ_K [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    side = (_MEAS["color"], _PRED["color"]) if one else ("k", "k")
    handles = [Line2D([], [], color=side[0], ls="-", marker="o", ms=3, label="measured")]
    handles.append(Line2D([], [], color=side[1], ls="--", label="predicted"))
    if len(amps) > 1:
        handles += [
            Line2D([], [], color=colors[i % len(colors)], lw=4, label=f"X = {a * 1e3:.3g} mm")
            for i, a in enumerate(amps)
        ]
    fig.legend(
        handles=handles, loc="outside lower center", ncols=min(len(handles), 5), frameon=False
    )
    d = res.to_dict()
    only = f", X = {amps[0] * 1e3:.3g} mm" if len(amps) == 1 else ""
    fig.suptitle(
        f"dynamic stiffness{only}: worst K error {_num(d['K_error_percent'], '+.3g')} %, "
        f"worst φ_K error {_num(d['phi_error_deg'], '+.3g')} deg"
    )
    return _save(fig, path)
