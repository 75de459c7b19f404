"""Rendering of the batch report: the self-contained HTML page and the PDF of its figures."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import tomli_w

from ..datasets.atomic import atomic_path, atomic_write
from ..datasets.manifest import Manifest
from ..datasets.provenance import now_iso
from .html import Page

__all__ = ["write_html", "write_pdf"]

#: The states of a case: passed its thresholds, failed one, or could not be run.
PASS, FAIL, ERROR = "pass", "fail", "error"


def _anchor(i: int) -> str:
    return f"case-{i + 1}"


def _verdict(o: Any, t: Any) -> str:
    if o.state == ERROR:
        return "—"
    return "fail" if t.check(o.scores.get(t.score)) else "pass"


def write_html(path: Path, manifest: Manifest, outcomes: list, versions: dict) -> Path:
    """Write the report page (summary worst first, one section per case, parameters, versions)."""
    page = Page(manifest.title)
    counts = {s: sum(o.state == s for o in outcomes) for s in (PASS, FAIL, ERROR)}
    page.paragraph(
        f"{len(outcomes)} cases: {counts[PASS]} passed, {counts[FAIL]} failed, "
        f"{counts[ERROR]} errored. Written {now_iso()} from {manifest.path.name}.",
        css="note",
    )
    page.heading("Summary (worst first)")
    rows, css, links = [], {}, {}
    for i, o in enumerate(outcomes):
        why = "; ".join(o.failures) or (o.message or "").splitlines()[0] if o.state != PASS else ""
        rows.append(
            [
                o.name,
                o.state.upper(),
                o.scores.get("K_error_percent"),
                o.scores.get("phi_error_deg"),
                o.scores.get("F_T_fit_percent"),
                why,
            ]
        )
        css[i] = [None, o.state]
        links[(i, 0)] = _anchor(i)
    page.table(
        ["case", "state", "K error [%]", "φ_K error [deg]", "F_T fit [%]", "why"],
        rows,
        css,
        links,
    )
    if manifest.thresholds:
        page.heading("Default thresholds", level=3)
        page.table(["threshold", "limit"], [[t.key, t.limit] for t in manifest.thresholds.values()])
    for i, o in enumerate(outcomes):
        page.heading(f"{o.name} — {o.state.upper()}", anchor=_anchor(i))
        page.table(["measured", "parameters", "kind"], [[o.measured, o.params, o.kind or "—"]])
        if o.message:
            page.paragraph("This case errored:", css="error")
            page.preformatted(o.message)
        if o.failures:
            page.paragraph("Failed thresholds: " + "; ".join(o.failures), css="fail")
        for alt, png in o.figures:
            page.image(png, alt)
        if o.scores:
            page.heading("Scores", level=3)
            page.table(["score", "value"], [[k, v] for k, v in o.scores.items()])
        case = next(c for c in manifest.cases if c.name == o.name)
        case_thresholds = {k: t for k, t in case.thresholds.items() if t.score in o.scores}
        if case_thresholds:
            page.table(
                ["threshold", "limit", "value", "result"],
                [
                    [
                        t.key,
                        t.limit,
                        o.scores.get(t.score),
                        "—"
                        if o.state == ERROR
                        else ("fail" if t.check(o.scores.get(t.score)) else "pass"),
                    ]
                    for t in case_thresholds.values()
                ],
            )
        if o.summary:
            page.preformatted(o.summary)
    page.heading("Parameter sets used")
    done = set()
    for o in outcomes:
        if o.params in done or not o.params_info:
            continue
        done.add(o.params)
        page.heading(o.params_info.get("name") or o.params, level=3)
        unc = o.params_info.get("uncertainties") or {}
        if unc:
            page.table(
                ["parameter", "value", "standard error"],
                [[k, str(v["value"]), str(v["stderr"])] for k, v in unc.items()],
            )
        prov = o.params_info.get("provenance") or {}
        if prov:
            page.preformatted(tomli_w.dumps(prov))
    page.heading("Inputs and versions")
    hashes = {}
    for o in outcomes:
        hashes.update(o.inputs)
    page.table(["input file", "sha256"], sorted(hashes.items()))
    page.table(["package", "version"], list(versions.items()))
    with atomic_write(path) as fh:
        fh.write(page.render())
    return path


def write_pdf(path: Path, manifest: Manifest, outcomes: list) -> Path:
    """Write the PDF: a summary page, then every figure of every case (matplotlib's PdfPages)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    with atomic_path(path) as tmp, PdfPages(tmp) as pdf:
        fig = plt.figure(figsize=(8.27, 11.69))
        lines = [manifest.title, ""] + [
            f"{o.state.upper():5s}  {o.name}"
            + (f"  ({'; '.join(o.failures)})" if o.failures else "")
            for o in outcomes
        ]
        fig.text(0.08, 0.95, "\n".join(lines), va="top", family="monospace", fontsize=9)
        pdf.savefig(fig)
        plt.close(fig)
        for o in outcomes:
            for alt, png in o.figures:
                img = mpimg.imread(io.BytesIO(png), format="png")
                h, w = img.shape[:2]
                fig = plt.figure(figsize=(11.69, 11.69 * h / w + 0.6))
                ax = fig.add_axes((0, 0, 1, h / (h + 0.6 * w / 11.69)))
                ax.imshow(img)
                ax.axis("off")
                fig.suptitle(f"{alt} — {o.state.upper()}", fontsize=11)
                pdf.savefig(fig)
                plt.close(fig)
        d = pdf.infodict()
        d["Title"] = manifest.title
        d["Creator"] = "hydromount"
    return path
