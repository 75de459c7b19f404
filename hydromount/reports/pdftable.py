"""Tables on a PDF page (matplotlib): cells wrapped to their column, rows as tall as their text.

A cell's text is never cut: :func:`wrap_cells` folds it onto as many lines as its column
allows, and :func:`draw_table` gives each row the height of its tallest cell.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import Any

__all__ = ["LINE", "ROW", "draw_table", "row_heights", "wrap_cells"]

ROW = 0.021  # a one-line row's height [fraction of an A4 page]: 8 pt text with room
LINE = 0.0118  # each further line of a row [fraction of the page]: 8 pt at 1.2 line spacing
_LEFT, _WIDTH = 0.07, 0.86  # the table's left edge and width [fraction of the page]


def wrap_cells(rows: Sequence[Sequence[str]], widths: Sequence[int | None]) -> list[list[str]]:
    """Each cell folded onto lines of at most ``widths[j]`` characters (None: as it is).

    >>> wrap_cells([["a long case name", "PASS"]], [8, None])
    [['a long\\ncase\\nname', 'PASS']]
    """
    out = []
    for row in rows:
        cells = []
        for j, cell in enumerate(row):
            w = widths[j] if j < len(widths) else None
            text = str(cell)
            if w and len(text) > w:
                text = "\n".join(textwrap.wrap(text, w, break_long_words=True)) or text
            cells.append(text)
        out.append(cells)
    return out


def row_heights(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[float]:
    """The height of the header row and of each row [fraction of the page]."""
    return [ROW + LINE * (max(str(c).count("\n") for c in r) if r else 0) for r in [header, *rows]]


def draw_table(
    fig: Any,
    top: float,
    header: Sequence[str],
    rows: Sequence[Sequence[str]],
    colours: Sequence[Sequence[str]] | None = None,
) -> float:
    """Draw a table whose top edge is at ``top`` (figure fraction); returns its bottom edge.

    Column widths follow the longest line of each column; rows are as tall as their lines.
    """
    heights = row_heights(header, rows)
    height = sum(heights)
    ax = fig.add_axes((_LEFT, top - height, _WIDTH, height))
    ax.axis("off")
    cols = list(zip(header, *rows, strict=True))
    widths = [max(len(line) for c in col for line in str(c).split("\n")) + 2 for col in cols]
    total = sum(widths)
    table = ax.table(
        cellText=[list(r) for r in rows] or [[""] * len(header)],
        colLabels=list(header),
        cellColours=colours,
        colWidths=[w / total for w in widths],
        bbox=(0, 0, 1, 1),  # the rows' heights below are scaled to fill it, in proportion
        cellLoc="left",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    for (r, _c), cell in table.get_celld().items():
        cell.set_edgecolor("#bbbbbb")
        if r < len(heights):
            cell.set_height(heights[r])
        cell.get_text().set_verticalalignment("center")
        if r == 0:
            cell.set_facecolor("#eeeeee")
            cell.get_text().set_fontweight("bold")
    return top - height
