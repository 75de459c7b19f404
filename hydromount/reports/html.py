"""A self-contained HTML page: inline style, figures embedded as base64 PNG, no external link.

Figures are palette PNGs (:func:`figure_png`): line plots need few colours, and a 64-colour
palette with no dithering keeps them sharp at a quarter of the bytes of a full-colour PNG.

The page must open in a browser with no network, so nothing here references a URL: no script,
no style sheet, no font.  Text is escaped with :func:`html.escape`.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

__all__ = ["Markup", "Page", "figure_png", "format_value"]

#: Pixels per inch of the page's figures: 9 in wide figures become 864 px, 10 pt text 13 px.
HTML_DPI = 96
_PALETTE_COLOURS = 64

_STYLE = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 72em; color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; border-bottom: 2px solid #444; padding-bottom: .2em; }
h2 { font-size: 1.3em; margin-top: 2em; border-bottom: 1px solid #bbb; }
h3 { font-size: 1.05em; margin-bottom: .3em; }
table { border-collapse: collapse; margin: .5em 0 1em 0; font-size: .92em; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { background: #e3f5e1; color: #155724; font-weight: bold; }
.fail { background: #fde2e1; color: #8a1c1c; font-weight: bold; }
.error { background: #fff1cc; color: #7a5500; font-weight: bold; }
.note { color: #555; font-size: .9em; }
.muted { color: #777; }
td.pass, td.fail, td.error { text-align: center; }
td.num.pass { font-weight: normal; }
.meta code { font-size: 1em; }
details { margin: .4em 0 1em 0; }
summary { cursor: pointer; color: #345; }
.meta td { border: none; padding: .1em .8em .1em 0; }
.case { border-top: 1px solid #bbb; margin-top: 2em; }
img { max-width: 100%; height: auto; border: 1px solid #ddd; margin: .3em 0; }
pre { background: #f7f7f7; padding: .6em; overflow-x: auto; font-size: .85em; }
code { font-size: .92em; overflow-wrap: anywhere; }
.verdict { font-size: 1.25em; padding: .6em 1em; border-radius: 4px; margin: .6em 0 .4em 0; }
.verdict small { display: block; font-size: .72em; font-weight: normal; margin-top: .2em; }
.badge { display: inline-block; padding: 0 .5em; margin: 0 .25em .15em 0; border-radius: .8em;
         font-size: .82em; white-space: nowrap; background: #fff1cc; color: #7a5500;
         border: 1px solid #e5c86e; cursor: help; }
.margin { display: block; font-size: .82em; font-weight: normal; color: #8a1c1c; }
ul.flags { margin: .3em 0 1em 0; padding-left: 1.2em; }
ul.flags li { margin: .15em 0; }
@media (max-width: 640px) {
  body { margin: 1em auto; padding: 0 .5em; }
  table.reflow, table.reflow tbody, table.reflow tr, table.reflow td { display: block; }
  table.reflow { border: none; width: 100%; }
  table.reflow thead { display: none; }
  table.reflow tr { border: 1px solid #ccc; margin: 0 0 .7em 0; }
  table.reflow td { border: none; border-bottom: 1px solid #eee; text-align: left;
                    overflow-wrap: anywhere; }
  table.reflow td::before { content: attr(data-label); display: block; font-size: .8em;
                            font-weight: bold; color: #555; }
  table.reflow td:empty { display: none; }
}
"""


class Markup(str):
    """A table cell's text that is already HTML (the caller built it from escaped pieces)."""


def format_value(value: Any) -> str:
    """A table cell's text: numbers to 4 significant digits, None as an em dash."""
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def figure_png(fig: Any, dpi: int = HTML_DPI) -> bytes:
    """Render a matplotlib figure to compact PNG bytes: a 64-colour palette, no dithering.

    On the demo's figures this is 3-4x smaller than matplotlib's RGBA PNG at the same size,
    with the lines and text unchanged to the eye (anti-aliased edges use the palette's greys).
    """
    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    image = Image.open(io.BytesIO(buf.getvalue())).convert("RGB")
    palette = image.quantize(
        colors=_PALETTE_COLOURS, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    out = io.BytesIO()
    palette.save(out, format="png", optimize=True)
    return out.getvalue()


class Page:
    """Builds one HTML document from headings, paragraphs, tables and PNG figures."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.parts: list[str] = []

    def heading(self, text: str, level: int = 2, anchor: str | None = None) -> None:
        ident = f' id="{html.escape(anchor)}"' if anchor else ""
        self.parts.append(f"<h{level}{ident}>{html.escape(text)}</h{level}>")

    def paragraph(self, text: str, css: str | None = None) -> None:
        cls = f' class="{css}"' if css else ""
        self.parts.append(f"<p{cls}>{html.escape(text)}</p>")

    def raw(self, markup: str) -> None:
        """Insert markup that the caller built from escaped pieces."""
        self.parts.append(markup)

    def preformatted(self, text: str) -> None:
        self.parts.append(f"<pre>{html.escape(text)}</pre>")

    def open_details(self, summary: str) -> None:
        """Start a collapsed section (closed by :meth:`close_details`)."""
        self.parts.append(f"<details><summary>{html.escape(summary)}</summary>")

    def close_details(self) -> None:
        self.parts.append("</details>")

    def table(
        self,
        header: Sequence[str],
        rows: Iterable[Sequence[Any]],
        css: Mapping[int, Sequence[str | None]] | None = None,
        links: Mapping[tuple[int, int], str] | None = None,
        table_class: str | None = None,
    ) -> None:
        """A table; ``css[row]`` gives per-cell classes, ``links[(row, col)]`` an anchor.

        Every table reflows on a narrow window (``reflow``: each row becomes a block, each cell
        labelled with its header); a :class:`Markup` cell is inserted as it is.
        """
        classes_attr = " ".join(c for c in ("reflow", table_class) if c)
        out = [f'<table class="{classes_attr}"><thead><tr>']
        out += [f"<th>{html.escape(h)}</th>" for h in header]
        out.append("</tr></thead><tbody>")
        for i, row in enumerate(rows):
            out.append("<tr>")
            classes = (css or {}).get(i, [None] * len(row))
            for j, cell in enumerate(row):
                cls = [c for c in (classes[j] if j < len(classes) else None,) if c]
                if isinstance(cell, (int, float)) and not isinstance(cell, bool):
                    cls.append("num")
                attr = f' class="{" ".join(cls)}"' if cls else ""
                if j < len(header):
                    attr += f' data-label="{html.escape(header[j])}"'
                text = str(cell) if isinstance(cell, Markup) else html.escape(format_value(cell))
                anchor = (links or {}).get((i, j))
                if anchor:
                    text = f'<a href="#{html.escape(anchor)}">{text}</a>'
                out.append(f"<td{attr}>{text}</td>")
            out.append("</tr>")
        out.append("</tbody></table>")
        self.parts.append("".join(out))

    def image(self, png: bytes, alt: str) -> None:
        data = base64.b64encode(png).decode("ascii")
        self.parts.append(f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">')

    def render(self) -> str:
        body = "\n".join(self.parts)
        return (
            '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            f"<title>{html.escape(self.title)}</title>\n<style>{_STYLE}</style>\n</head>\n"
            f"<body>\n<h1>{html.escape(self.title)}</h1>\n{body}\n</body>\n</html>\n"
        )
