"""Helpers of the reader tests: a text written to a file and read, or refused."""

import pytest

from hydromount.errors import InputError


def write_and_read(tmp_path, text, reader, name):
    """Write ``text`` to ``tmp_path / name`` and read it: (the path, what ``reader`` returns)."""
    f = tmp_path / name
    f.write_text(text)
    return f, reader(f)


def write_and_refuse(tmp_path, text, reader, name):
    """Write ``text`` to ``tmp_path / name``; ``reader`` must refuse it: (the path as a string,
    the InputError)."""
    f = tmp_path / name
    f.write_text(text)
    with pytest.raises(InputError) as info:
        reader(f)
    return str(f), info.value
