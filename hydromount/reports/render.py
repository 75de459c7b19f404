"""Rendering of the batch report: the self-contained HTML page (the PDF is in :mod:`.pdf`).

The page reads top down as a reviewer signs off a campaign: the counts and what ran, the
summary table (state, why, the thresholded scores beside their limits), the overview figure,
then one section per case, worst first — its figure, the key scores with units and thresholds,
and every other score in a collapsed ``<details>``.  Paths are relative to the manifest's folder,
each file with a short sha256.
"""

from __future__ import annotations

import html
import pickle
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import tomli_w

from .. import __version__
from ..datasets.atomic import atomic_path
from ..datasets.manifest import Manifest
from ..datasets.provenance import now_iso, sha256
from .html import Markup, Page, figure_png, format_value
from .scoretable import (
    PathNames,
    flag_badges,
    flags,
    key_rows,
    margin_text,
    score_label,
    short_hash,
    threshold_text,
)

__all__ = ["keep_figure", "summary_columns", "write_html", "write_pdf", "written"]

#: The states of a case: passed its thresholds, failed one, or could not be run.
PASS, FAIL, ERROR = "pass", "fail", "error"


@contextmanager
def written(path: Path) -> Iterator[Path]:
    """A temporary name beside ``path``, renamed to it once the block succeeds (an interrupted
    run leaves no partial file): :func:`hydromount.datasets.atomic.atomic_path`."""
    with atomic_path(path) as tmp:
        yield tmp


def keep_figure(outcome: Any, alt: str, fig: Any) -> None:
    """Keep a case's figure twice: a compact PNG for the page, the pickled figure for the PDF
    (drawn there as vectors at print size).  Both are bytes, so they cross process bounds."""
    outcome.figures.append((alt, figure_png(fig)))
    outcome.vector_figures.append(pickle.dumps(fig))


def _anchor(i: int) -> str:
    return f"case-{i + 1}"


def _why(o: Any, names: PathNames) -> str:
    if o.state == PASS:
        return ""
    return "; ".join(o.failures) or names.text((o.message or "").splitlines()[0])


def case_thresholds(manifest: Manifest, o: Any) -> list:
    """The thresholds that apply to a case (the defaults it has scores for, and its own)."""
    case = next((c for c in manifest.cases if c.name == o.name), None)
    if case is None:
        return []
    if o.state == ERROR and not o.scores:
        return list(case.thresholds.values())
    return case.applicable(o.scores)[0]


def summary_columns(manifest: Manifest, outcomes: list) -> list[tuple[str, str]]:
    """(score, header) of the summary's score columns: every thresholded score, in the
    manifest's order, then K and φ_K errors if no threshold names them."""
    scores: list[str] = []
    for c in manifest.cases:
        for t in c.thresholds.values():
            if t.score not in scores:
                scores.append(t.score)
    for s in ("K_error_percent", "phi_error_deg"):
        if s not in scores:
            scores.append(s)
    out = []
    for s in scores:
        default = [t for t in manifest.thresholds.values() if t.score == s]
        limit = f" ({', '.join(threshold_text(t) for t in default)})" if default else ""
        out.append((s, score_label(s) + limit))
    return out


def _summary(page: Page, manifest: Manifest, outcomes: list, names: PathNames) -> None:
    columns = summary_columns(manifest, outcomes)
    any_flags = any(flags(o) for o in outcomes)
    rows, css, links = [], {}, {}
    for i, o in enumerate(outcomes):
        ts = {t.score: t for t in case_thresholds(manifest, o)}
        cells: list[Any] = [o.name, o.kind or "—", o.state.upper()]
        classes: list[str | None] = [None, None, o.state]
        for score, _header in columns:
            value = o.scores.get(score)
            t = ts.get(score)
            cls = None
            if t is not None and o.state != ERROR:
                cls = FAIL if t.check(value) else PASS
                margin = margin_text(t, value)
                default = manifest.thresholds.get(t.key)
                if default is None or default.limit != t.limit:  # the case's own limit
                    value = f"{format_value(value)} ({threshold_text(t)})"
                if margin:  # how close to the limit the failure is
                    value = Markup(
                        html.escape(format_value(value))
                        + f'<span class="margin">{html.escape(margin)}</span>'
                    )
            cells.append(value)
            classes.append(cls)
        cells.append(_why(o, names))
        if any_flags:  # a column only when some case raises a flag (docs: scoretable.flags)
            cells.append(_badges(o))
        rows.append(cells)
        css[i] = classes
        links[(i, 0)] = _anchor(i)
    header = ["case", "kind", "state", *(h for _s, h in columns), "why"]
    page.table(header + (["flags"] if any_flags else []), rows, css, links)


def _badges(o: Any) -> Markup:
    """A case's flags as short badges, each with its full text on hover."""
    return Markup(
        "".join(
            f'<span class="badge" title="{html.escape(full)}">{html.escape(badge)}</span>'
            for badge, full in flag_badges(o)
        )
    )


def verdict_banner(outcomes: list) -> tuple[str, str]:
    """(state, text) of the campaign's verdict: ``error`` if a case could not run, ``fail`` if
    one failed, else ``pass``; the text names the cases that did not pass."""
    counts = {s: sum(o.state == s for o in outcomes) for s in (PASS, FAIL, ERROR)}
    n = len(outcomes)
    bad = [o.name for o in outcomes if o.state != PASS]
    if not bad:
        return PASS, f"PASS — all {n} cases passed their thresholds"
    state = ERROR if counts[ERROR] else FAIL
    parts = [f"{counts[FAIL]} failed"] if counts[FAIL] else []
    parts += [f"{counts[ERROR]} could not run"] if counts[ERROR] else []
    head = f"{state.upper()} — {len(bad)} of {n} cases did not pass ({', '.join(parts)})"
    shown = ", ".join(bad[:6]) + (f" and {len(bad) - 6} more" if len(bad) > 6 else "")
    return state, f"{head}: {shown}"


def _inputs(o: Any, names: PathNames) -> list[list[str]]:
    """(role, file relative to the manifest, short sha256) of a case's files."""
    rows = []
    for role, path in (("measured", o.measured), ("parameters", o.params)):
        digest = o.inputs.get(str(path))
        rows.append([role, names.name(path), short_hash(digest) if digest else "—"])
    return rows


def _case_section(page: Page, manifest: Manifest, i: int, o: Any, names: PathNames) -> None:
    page.raw(f'<section class="case" id="{_anchor(i)}">')
    page.heading(f"{o.name} — {o.state.upper()}")
    inputs = _inputs(o, names)
    page.raw(
        '<table class="meta"><tbody>'
        + "".join(
            f"<tr><td>{html.escape(r)}</td><td><code>{html.escape(f)}</code></td>"
            f'<td class="muted">sha256 {html.escape(h)}</td></tr>'
            for r, f, h in inputs
        )
        + f"<tr><td>kind</td><td>{html.escape(o.kind or '—')}</td><td></td></tr>"
        + (
            f"<tr><td>specimen</td><td>{html.escape(o.specimen)}</td><td></td></tr>"
            if getattr(o, "specimen", None)
            else ""
        )
        + "</tbody></table>"
    )
    if o.message:
        first, _, rest = names.text(o.message).partition("\n")
        page.paragraph("This case could not run: " + first, css="error")
        if rest.strip():
            page.open_details("where it failed")
            page.preformatted(rest)
            page.close_details()
    if o.failures:
        page.paragraph("Failed thresholds: " + "; ".join(o.failures), css="fail")
    badges = flag_badges(o)
    if badges:
        page.raw(
            '<p class="note">Flags (not failures):</p><ul class="flags">'
            + "".join(
                f'<li><span class="badge">{html.escape(b)}</span> {html.escape(full)}</li>'
                for b, full in badges
            )
            + "</ul>"
        )
    for alt, png in o.figures:
        page.image(png, alt)
    ts = case_thresholds(manifest, o)
    rows = key_rows(o.scores, ts, o.state == ERROR, o.points) if o.scores else []
    if rows:
        page.table(
            ["quantity", "measured", "predicted", "score", "value", "threshold", "result"],
            [
                [r.quantity, r.measured, r.predicted, r.score, r.value, r.threshold,
                 _result(r.verdict, r.margin)]
                for r in rows
            ],
            {j: [None] * 6 + [r.verdict or None] for j, r in enumerate(rows)},
        )  # fmt: skip
    if o.scores:
        page.open_details(f"All {len(o.scores)} scores of this case")
        page.table(["score", "value", "unit"], [[k, v, _unit(k)] for k, v in o.scores.items()])
        if o.summary:
            page.preformatted(names.text(o.summary))
        page.close_details()
    page.raw("</section>")


def _result(verdict: str, margin: str | None) -> Any:
    if not margin:
        return verdict
    return Markup(f'{html.escape(verdict)}<span class="margin">{html.escape(margin)}</span>')


def _unit(name: str) -> str:
    label = score_label(name)
    return label[label.rindex("[") + 1 : -1]


def _specimens(page: Page, outcomes: list) -> None:
    """The specimens' section: their cases and states, the spread at each shared test point,
    and the figure (:mod:`.specimens`); nothing when no case names a specimen."""
    from .specimens import plot_specimens, specimen_groups, spread_rows

    groups = specimen_groups(outcomes)
    if not groups:
        return
    page.heading("Specimens", anchor="specimens")
    page.table(
        ["specimen", "cases", "passed", "failed", "could not run"],
        [
            [s, len(cs), *(sum(o.state == st for o in cs) for st in (PASS, FAIL, ERROR))]
            for s, cs in groups.items()
        ],
    )
    rows = spread_rows(outcomes)
    if rows:
        page.paragraph(
            "Spread of the specimens at each test point two or more of them were measured at "
            "(measured values; the model's prediction beside them).",
            css="note",
        )
        page.table(
            ["f [Hz]", "X [mm]", "specimens", "K min [N/mm]", "K max [N/mm]", "K spread [%]",
             "K model [N/mm]", "φ_K min [deg]", "φ_K max [deg]", "φ_K spread [deg]",
             "φ_K model [deg]"],
            [[r.frequency_hz, r.amplitude_mm, r.specimens, r.K_min, r.K_max, r.K_spread_percent,
              r.K_model, r.phi_min, r.phi_max, r.phi_spread_deg, r.phi_model] for r in rows],
        )  # fmt: skip
    fig = plot_specimens(outcomes)
    if fig is not None:
        page.image(figure_png(fig), "specimens: measured K and phi_K against frequency")


def _parameter_sets(page: Page, outcomes: list, names: PathNames) -> None:
    done = set()
    for o in outcomes:
        if o.params in done or not o.params_info:
            continue
        done.add(o.params)
        page.open_details(f"Parameter set: {o.params_info.get('name') or names.name(o.params)}")
        unc = o.params_info.get("uncertainties") or {}
        if unc:
            page.table(
                ["parameter", "value", "standard error"],
                [[k, str(v["value"]), str(v["stderr"])] for k, v in unc.items()],
            )
        prov = o.params_info.get("provenance") or {}
        if prov:
            page.preformatted(names.text(tomli_w.dumps(prov)))
        page.close_details()


def write_html(path: Path, manifest: Manifest, outcomes: list, versions: dict) -> Path:
    """Write the report page: overview (summary table and figure), one section per case
    (worst first), the parameter sets, the inputs with their hashes and the versions."""
    from .overview import plot_overview

    names = PathNames(manifest.path)
    page = Page(manifest.title)
    counts = {s: sum(o.state == s for o in outcomes) for s in (PASS, FAIL, ERROR)}
    state, verdict = verdict_banner(outcomes)
    head, _, rest = verdict.partition(": ")
    page.raw(
        f'<div class="verdict {state}" role="status">{html.escape(head)}'
        + (f"<small>{html.escape(rest)}</small>" if rest else "")
        + "</div>"
    )
    page.paragraph(
        f"{len(outcomes)} cases: {counts[PASS]} passed, {counts[FAIL]} failed, "
        f"{counts[ERROR]} could not run. Written {now_iso()} from "
        f"{manifest.path.name} (sha256 {short_hash(sha256(manifest.path))}); paths are "
        "relative to the manifest's folder.",
        css="note",
    )
    page.heading("Overview (worst first)", anchor="overview")
    _summary(page, manifest, outcomes, names)
    if manifest.thresholds:
        page.paragraph(
            "Default thresholds: "
            + "; ".join(
                f"{score_label(t.score)} {threshold_text(t)}" for t in manifest.thresholds.values()
            )
            + ". A limit shown in a cell is the case's own.",
            css="note",
        )
    fig = plot_overview(
        outcomes, manifest.thresholds, case_limits={c.name: c.thresholds for c in manifest.cases}
    )
    if fig is not None:
        page.image(figure_png(fig), "overview: K and phi_K errors against frequency")
    _specimens(page, outcomes)
    for i, o in enumerate(outcomes):
        _case_section(page, manifest, i, o, names)
    page.heading("Parameter sets used")
    _parameter_sets(page, outcomes, names)
    page.heading("Inputs and versions")
    hashes = {}
    for o in outcomes:
        hashes.update(o.inputs)
    page.table(
        ["input file", "sha256 (first 12 hex digits)"],
        sorted((names.name(k), short_hash(v)) for k, v in hashes.items()),
    )
    page.table(
        ["package", "version"],
        [["hydromount", __version__]] + [[k, v] for k, v in versions.items() if k != "hydromount"],
    )
    with written(path) as tmp:
        tmp.write_text(page.render(), encoding="utf-8")
    return path


def write_pdf(path: Path, manifest: Manifest, outcomes: list) -> Path:
    """Write the PDF (cover, overview, one page per case): see :func:`.pdf.write_pdf`."""
    from .pdf import write_pdf as _write_pdf

    return _write_pdf(path, manifest, outcomes)
