"""Parameter files (TOML, ``schema = "hydromount/1"``) and the built-in parameter sets.

Wherever a command takes a parameter file it also takes a built-in name; both go through
:func:`load_params`.
"""

from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w

from ..errors import InputError
from ..params import MountParams
from .atomic import atomic_write
from .source import MAX_TOML_BYTES, read_input

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "BUILTIN_SETS",
    "PAPER_SETS",
    "builtin_params",
    "load_params",
    "read_toml",
    "save_params",
    "write_toml",
]

#: The parameter sets of the paper that ship with the package (name -> file in datasets/data).
BUILTIN_SETS = {
    "kim-singh-1993-N": "kim-singh-1993-N.toml",
    "kim-singh-1993-A": "kim-singh-1993-A.toml",
    "kim-singh-1993-N-decoupler": "kim-singh-1993-N-decoupler.toml",  # + a decoupler (issue 8)
    "kim-singh-1993-N-gas": "kim-singh-1993-N-gas.toml",  # code N + [upper_chamber.gas]
}
#: The paper's own channel codes among them (``sweep --compare-codes``, Fig. 10).
PAPER_SETS = ("kim-singh-1993-N", "kim-singh-1993-A")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; a missing or malformed file is an :class:`InputError`."""
    raw = read_input(path, "a TOML file", limit=MAX_TOML_BYTES, count_lines=False)
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}", file=str(path)) from None
    except UnicodeDecodeError:
        raise InputError("not valid TOML: not UTF-8 text", file=str(path)) from None
    except RecursionError:  # tomllib recurses once per level of nested arrays or tables
        raise InputError(
            "not valid TOML here: arrays or inline tables nested too deeply "
            f"(more than Python's {sys.getrecursionlimit()} levels; a parameter file has 3)",
            file=str(path),
        ) from None


def write_toml(data: dict[str, Any], path: str | Path) -> Path:
    """Write a table as TOML (parent folders are made); returns the path."""
    p = Path(path)
    with atomic_write(p, "wb") as fh:
        tomli_w.dump(data, fh)
    return p


def builtin_params(name: str) -> MountParams:
    """A built-in parameter set by name.

    Raises
    ------
    InputError
        If the name is not one of ``BUILTIN_SETS`` (the message lists them).
    """
    if name not in BUILTIN_SETS:
        raise InputError(
            f"'{name}' is neither a parameter file nor a built-in set; built-in sets are: "
            + ", ".join(BUILTIN_SETS)
        )
    ref = resources.files("hydromount.datasets") / "data" / BUILTIN_SETS[name]
    with ref.open("rb") as fh:
        data = tomllib.load(fh)
    return MountParams.from_dict(data, file=f"<built-in {name}>")


def load_params(source: str | Path | MountParams) -> MountParams:
    """A parameter set from a TOML file path or a built-in name (or passed through).

    Raises
    ------
    InputError
        Naming the file and the dotted key of any missing, unknown or out-of-range entry.
    """
    if isinstance(source, MountParams):
        return source
    text = str(source)
    if text in BUILTIN_SETS:
        return builtin_params(text)
    p = Path(text)
    if not p.exists():
        raise InputError(
            "no such parameter file, and not a built-in set (built-in sets are: "
            + ", ".join(BUILTIN_SETS)
            + ")",
            file=text,
        )
    return MountParams.from_dict(read_toml(p), file=text)


def save_params(params: MountParams, path: str | Path) -> Path:
    """Write a parameter set as a ``hydromount/1`` TOML file; returns the path."""
    return write_toml(params.to_dict(), path)
