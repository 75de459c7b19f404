"""The report as a PDF to print and sign: cover, overview, one page per case (A4 portrait).

The cover carries the title, the date, the hydromount version, the manifest (with its hash), the
default thresholds and the summary table with each case's state; the summary runs on to more
pages when there are many cases.  Then the overview figure, the specimens' figure when cases
name their specimen, then one page per case, worst first:
its figure drawn as vectors (the worker's figure, pickled) over its key scores.  Text is embedded
as TrueType (``pdf.fonttype`` 42) so a PDF reader can search and copy it.
"""

from __future__ import annotations

import pickle
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import __version__
from ..datasets.provenance import now_iso, sha256
from .html import format_value
from .pdftable import ROW, draw_table, row_heights, wrap_cells
from .render import ERROR, case_thresholds, summary_columns, verdict_banner, written
from .scoretable import PathNames, flag_badges, key_rows, score_label, short_hash, threshold_text

if TYPE_CHECKING:
    from ..datasets.manifest import Manifest

__all__ = ["write_pdf"]

_A4 = (8.27, 11.69)  # [in]
_ROW = ROW
_STATE_COLOURS = {"pass": "#e3f5e1", "fail": "#fde2e1", "error": "#fff1cc"}
_TEXT_COLOURS = {"pass": "#155724", "fail": "#8a1c1c", "error": "#7a5500"}
_FIRST_PAGE_ROWS = 24
_NEXT_PAGE_ROWS = 40
_FONTTYPE = 42  # TrueType: a reader can search and copy the text


def _clip(text: str, n: int) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def _table(fig: Any, top: float, header: list[str], rows: list[list[str]], colours=None) -> float:
    """Draw a table whose top edge is at ``top`` (figure fraction); returns its bottom edge."""
    return draw_table(fig, top, header, rows, colours)


#: Characters per line of the summary's case and why columns, and of a key row's cells.
_CASE_CHARS, _WHY_CHARS = 24, 40
_KEY_CHARS = (22, None, None, 22, None, None, 26)


def _summary_rows(manifest: Manifest, outcomes: list, names: PathNames) -> tuple[list, list, list]:
    columns = summary_columns(manifest, outcomes)
    header = ["case", "state"] + [h.split(" (")[0] for _s, h in columns] + ["why / flags"]
    rows, colours = [], []
    for o in outcomes:
        why = "; ".join(o.failures) if o.failures else names.text((o.message or "").split("\n")[0])
        note = ", ".join(b for b, _full in flag_badges(o))
        cells = [o.name, o.state.upper()]
        cells += [format_value(o.scores.get(s)) for s, _h in columns]
        cells.append("; ".join(x for x in (why, note) if x))
        rows.append(cells)
        colours.append(["white", _STATE_COLOURS[o.state]] + ["white"] * (len(cells) - 2))
    widths = [_CASE_CHARS, None] + [None] * len(columns) + [_WHY_CHARS]
    return header, wrap_cells(rows, widths), colours


def _fit_rows(header: list, rows: list, room: float) -> int:
    """How many of the rows fit in ``room`` [fraction of the page] under the header (≥ 1)."""
    heights = row_heights(header, rows)
    used, n = heights[0], 0
    for h in heights[1:]:
        if used + h > room:
            break
        used, n = used + h, n + 1
    return max(n, 1)


def _verdict(fig: Any, y: float, outcomes: list) -> float:
    """The campaign's verdict in a coloured box at ``y`` (its top); returns its bottom."""
    from matplotlib.patches import Rectangle

    state, text = verdict_banner(outcomes)
    lines = textwrap.wrap(text, 90)
    height = 0.018 * len(lines) + 0.016
    fig.patches.append(
        Rectangle((0.07, y - height), 0.86, height, transform=fig.transFigure,
                  facecolor=_STATE_COLOURS[state], edgecolor=_TEXT_COLOURS[state], lw=0.8)
    )  # fmt: skip
    fig.text(0.085, y - 0.008, "\n".join(lines), fontsize=11, fontweight="bold", va="top",
             color=_TEXT_COLOURS[state], linespacing=1.3)  # fmt: skip
    return y - height


def _notes(fig: Any, y: float, outcomes: list, names: PathNames, bottom: float) -> float:
    """The failures, errors and flags of the cases in full, as far as the page has room."""
    items = []
    for o in outcomes:
        why = list(o.failures)
        if o.state == ERROR and o.message:
            why.append(names.text(o.message.split("\n")[0]))
        why += [f"flag: {full}" for _b, full in flag_badges(o)]
        if why:
            items.append((o, why))
    if not items or y - 0.03 - 0.0135 * (len(items[0][1]) + 1) < bottom:
        return y  # no room even for the first case: the case pages say it all
    fig.text(0.07, y, "Failures and flags in full", fontsize=11, fontweight="bold", va="top")
    y -= 0.03
    for o, why in items:
        lines = [f"{o.name} — {o.state.upper()}"] + [
            "\n".join(textwrap.wrap(w, 100, initial_indent="  ", subsequent_indent="    "))
            for w in why
        ]
        text = "\n".join(lines)
        n = text.count("\n") + 1
        if y - 0.0135 * n < bottom:
            fig.text(0.07, y, "… continued on the case pages", fontsize=8, va="top", color="0.4")
            return y - 0.02
        fig.text(0.07, y, text, fontsize=8, va="top", linespacing=1.35,
                 color=_TEXT_COLOURS.get(o.state, "black"))  # fmt: skip
        y -= 0.0135 * n + 0.008
    return y


def _footer(fig: Any, manifest: Manifest, page: int) -> None:
    fig.text(
        0.07,
        0.02,
        f"{_clip(manifest.title, 80)} — hydromount {__version__}",
        fontsize=7,
        color="0.4",
    )
    fig.text(0.93, 0.02, f"page {page}", fontsize=7, color="0.4", ha="right")


def _cover(pdf: Any, manifest: Manifest, outcomes: list, names: PathNames) -> int:
    from matplotlib.figure import Figure

    counts = {s: sum(o.state == s for o in outcomes) for s in ("pass", "fail", "error")}
    fig = Figure(figsize=_A4)
    title = textwrap.fill(manifest.title, 60)
    fig.text(0.07, 0.95, title, fontsize=16, fontweight="bold", va="top")
    y = 0.95 - 0.028 * (title.count("\n") + 1) - 0.01
    fig.text(0.07, y, "Batch validation report", fontsize=12, va="top")
    meta = [
        f"Date: {now_iso().split(' (')[0]} (UTC)",
        f"hydromount version: {__version__}",
        f"Manifest: {manifest.path.name} (sha256 {short_hash(sha256(manifest.path))})",
        f"Cases: {len(outcomes)} — {counts['pass']} passed, {counts['fail']} failed, "
        f"{counts['error']} could not run",
    ]
    y -= 0.035
    for line in meta:
        fig.text(0.07, y, line, fontsize=10, va="top")
        y -= 0.02
    y = _verdict(fig, y - 0.005, outcomes) - 0.025
    fig.text(
        0.07,
        y,
        "Thresholds (defaults; a case may set its own)",
        fontsize=11,
        fontweight="bold",
        va="top",
    )
    y -= 0.024
    rows = [[score_label(t.score), threshold_text(t), t.key] for t in manifest.thresholds.values()]
    for c in manifest.cases:
        for k in sorted(c.own_thresholds):
            t = c.thresholds[k]
            rows.append([f"{score_label(t.score)}, case {c.name}", threshold_text(t), t.key])
    if rows:
        y = _table(fig, y, ["score", "limit", "manifest key"], rows[:12]) - 0.02
    else:
        fig.text(0.07, y - 0.01, "none: every case passes when it runs", fontsize=9, va="top")
        y -= 0.04
    fig.text(0.07, y, "Summary (worst first)", fontsize=11, fontweight="bold", va="top")
    y -= 0.024
    header, srows, colours = _summary_rows(manifest, outcomes, names)
    room = min(_FIRST_PAGE_ROWS, _fit_rows(header, srows, y - 0.06))
    y = _table(fig, y, header, srows[:room], colours[:room]) - 0.03
    if room == len(srows):  # the whole summary fits: the reasons in full below it
        _notes(fig, y, outcomes, names, bottom=0.06)
    page = 1
    _footer(fig, manifest, page)
    pdf.savefig(fig)
    rest, rest_colours = srows[room:], colours[room:]
    while rest:
        page += 1
        fig = Figure(figsize=_A4)
        fig.text(0.07, 0.95, "Summary (continued)", fontsize=11, fontweight="bold", va="top")
        n = min(_NEXT_PAGE_ROWS, _fit_rows(header, rest, 0.93 - 0.06))
        y = _table(fig, 0.93, header, rest[:n], rest_colours[:n]) - 0.03
        rest, rest_colours = rest[n:], rest_colours[n:]
        if not rest:
            _notes(fig, y, outcomes, names, bottom=0.06)
        _footer(fig, manifest, page)
        pdf.savefig(fig)
    return page


def _overview_page(pdf: Any, manifest: Manifest, outcomes: list, page: int) -> int:
    from .overview import plot_overview

    fig = plot_overview(
        outcomes, manifest.thresholds, case_limits={c.name: c.thresholds for c in manifest.cases}
    )
    return _figure_page(pdf, manifest, fig, page)


def _specimens_page(pdf: Any, manifest: Manifest, outcomes: list, page: int) -> int:
    from .specimens import plot_specimens

    return _figure_page(pdf, manifest, plot_specimens(outcomes), page)


def _figure_page(pdf: Any, manifest: Manifest, fig: Any, page: int) -> int:
    """A figure of the report's own (overview, specimens) on a page of its own, if there is one."""
    if fig is None:
        return page
    w, h = fig.get_size_inches()
    fig.set_size_inches(_A4[0], _A4[0] * h / w + 1.0)
    fig.get_layout_engine().set(rect=(0.03, 0.15, 0.94, 0.83))  # the legend's rows below
    _legend_below(fig, 0.15)
    _footer(fig, manifest, page + 1)
    pdf.savefig(fig)
    return page + 1


def _legend_below(fig: Any, y: float) -> None:
    """Move the figure's legends (drawn at its bottom edge) to just under its axes at ``y``."""
    for legend in list(fig.legends):
        handles, labels = legend.legend_handles, [t.get_text() for t in legend.texts]
        legend.remove()
        fig.legend(
            handles,
            labels,
            loc="upper center",
            bbox_to_anchor=(0.5, y),
            ncols=min(len(labels), 5),
            frameon=False,
            fontsize=9,
        )


def _case_page(pdf: Any, manifest: Manifest, o: Any, names: PathNames, page: int) -> int:
    from matplotlib.figure import Figure

    fig = pickle.loads(o.vector_figures[0]) if o.vector_figures else Figure()
    fig.set_size_inches(*_A4)
    top = 0.40  # the figure above, the scores below
    if o.vector_figures:
        fig.get_layout_engine().set(rect=(0.03, top + 0.03, 0.94, 0.97 - top - 0.03))
        _legend_below(fig, top + 0.03)
        title = fig._suptitle.get_text() if fig._suptitle is not None else ""
        head = textwrap.fill(f"{o.name} — {o.state.upper()}", 90)
        fig.suptitle(f"{head}\n{title}".strip(), fontsize=11)
    else:
        fig.text(0.07, 0.95, o.name, fontsize=14, fontweight="bold", va="top")
    y = top - 0.01
    state = o.state.upper() + (": " + "; ".join(o.failures) if o.failures else "")
    if o.state == ERROR:
        state += ": " + names.text((o.message or "").split("\n")[0])
    fig.text(
        0.07,
        y,
        textwrap.fill(f"{o.name} — {state}", 95),
        fontsize=10,
        fontweight="bold",
        va="top",
        color={"pass": "#155724", "fail": "#8a1c1c"}.get(o.state, "#7a5500"),
    )
    y -= 0.035
    files = "; ".join(
        f"{role} {names.name(path)}"
        + (f" (sha256 {short_hash(o.inputs[str(path)])})" if str(path) in o.inputs else "")
        for role, path in (("measured", o.measured), ("parameters", o.params))
    )
    fig.text(0.07, y, textwrap.fill(files, 110), fontsize=8, va="top", color="0.3")
    y -= 0.035
    ts = case_thresholds(manifest, o)
    rows = key_rows(o.scores, ts, o.state == ERROR, o.points) if o.scores else []
    if rows:
        cells = [
            [
                r.quantity,
                format_value(r.measured),
                format_value(r.predicted),
                r.score,
                format_value(r.value),
                r.threshold or "—",
                (r.verdict + (f" ({r.margin})" if r.margin else "")) or "—",
            ]
            for r in rows
        ]
        colours = [["white"] * 6 + [_STATE_COLOURS.get(r.verdict, "white")] for r in rows]
        _table(
            fig,
            y,
            ["quantity", "measured", "predicted", "score", "value", "threshold", "result"],
            wrap_cells(cells, _KEY_CHARS),
            colours,
        )
    _footer(fig, manifest, page + 1)
    pdf.savefig(fig)
    return page + 1


def write_pdf(path: Path, manifest: Manifest, outcomes: list) -> Path:
    """Write the PDF report: cover with summary, overview figure, one page per case.

    Parameters
    ----------
    path : Path
        The PDF to write (written under a temporary name, then renamed).
    manifest : Manifest
        The manifest the cases came from (title, thresholds, its file for the hash).
    outcomes : list of CaseOutcome
        The cases, worst first.
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    names = PathNames(manifest.path)
    with (
        matplotlib.rc_context({"pdf.fonttype": _FONTTYPE}),
        written(path) as tmp,
        PdfPages(tmp) as pdf,
    ):
        page = _cover(pdf, manifest, outcomes, names)
        page = _overview_page(pdf, manifest, outcomes, page)
        page = _specimens_page(pdf, manifest, outcomes, page)
        for o in outcomes:
            page = _case_page(pdf, manifest, o, names, page)
        info = pdf.infodict()
        info["Title"] = manifest.title
        info["Subject"] = "hydromount batch validation report"
        info["Creator"] = f"hydromount {__version__}"
    return path
