"""Checks shared by the report tests: a self-contained page and its scores file."""

from __future__ import annotations

import base64
import csv
import io
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image as mpimg

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class _Collect(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def check_self_contained(path: Path) -> int:
    """Assert the page loads nothing from outside and every image decodes; returns #images."""
    text = path.read_text(encoding="utf-8")
    parser = _Collect()
    parser.feed(text)
    images = 0
    for tag, attrs in parser.tags:
        assert tag not in ("script", "link", "iframe", "object", "embed"), tag
        for name in ("src", "href", "data", "action"):
            value = attrs.get(name)
            if value is None:
                continue
            if tag == "a" and name == "href":
                assert value.startswith("#"), value  # in-page anchors only
                continue
            assert value.startswith("data:image/png;base64,"), value[:60]
            png = base64.b64decode(value.split(",", 1)[1], validate=True)
            assert png.startswith(PNG_SIGNATURE)
            pixels = mpimg.imread(io.BytesIO(png), format="png")
            assert pixels.shape[0] > 100
            assert pixels.shape[1] > 100
            images += 1
    assert "url(" not in text  # no style sheet fetches either
    assert "@import" not in text
    return images


def read_scores(path: Path) -> dict[str, dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        return {row["case"]: row for row in csv.DictReader(fh)}
