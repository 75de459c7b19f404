"""Names and titles as text: one line in a CSV's metadata, never a forged line or markup.

A parameter set's ``name``, a study's title or ``build --name`` is written into the metadata
lines of the files it labels (``# params: NAME``).  A line break in it would start a new line
of the writer's choosing (``# frequency: 99 Hz``), and a control character makes XML
ill-formed.  :func:`metadata_value` escapes them so that the line stays one line and reads
back as written; :func:`check_name` refuses them where a name enters (a manifest, a study
file, the command line).
"""

from __future__ import annotations

import re

from ..errors import InputError

__all__ = ["CONTROL", "check_name", "escape_control", "metadata_value"]

#: C0 and C1 control characters, DEL, and Unicode's line and paragraph separators.
CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029]")
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
#: Longest metadata value written; the readers take lines of at most 1000 characters.
MAX_VALUE_CHARS = 900


def escape_control(text: str) -> str:
    r"""Every control character as a visible escape (``\n``, ``\x07``, ``\u2028``).

    >>> escape_control("a\nb\x07")
    'a\\nb\\x07'
    """
    return CONTROL.sub(lambda m: _NAMED.get(m[0]) or f"\\x{ord(m[0]):02x}"
                       if ord(m[0]) < 0x100 else f"\\u{ord(m[0]):04x}", text)  # fmt: skip


def metadata_value(value: object) -> str:
    """A value as one metadata line's text: control characters escaped, at most
    :data:`MAX_VALUE_CHARS` characters (longer is cut, with ``...``)."""
    text = escape_control(str(value)).strip()
    return text if len(text) <= MAX_VALUE_CHARS else text[: MAX_VALUE_CHARS - 3] + "..."


def check_name(value: str, what: str, **where) -> str:
    """A name or title as given: refused (naming ``what``) if it holds a control character."""
    m = CONTROL.search(value)
    if m:
        raise InputError(
            f"{what} holds a control character ({escape_control(m[0])} at position "
            f"{m.start() + 1}): a name is one line of text",
            **where,
        )
    return value
