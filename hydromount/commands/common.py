"""What every command shares: exit codes, printing a table or JSON, the command registries."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


def _emit(args: argparse.Namespace, text: str, data: Any) -> None:
    """Print the table, or the JSON when ``--json`` was given."""
    if getattr(args, "json", False):
        print(json.dumps(data, indent=2, allow_nan=False, default=_json_default))
    else:
        print(text)


def _json_default(obj: Any) -> Any:
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serializable: {type(obj).__name__}")


def _note(message: str) -> None:
    """A side note for the person at the terminal (stderr, so that --json stays clean)."""
    print(message, file=sys.stderr)


def _common(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    p.add_argument("--json", action="store_true", help="print machine-readable JSON, not a table")
    return p


Registrar = Callable[[argparse._SubParsersAction], None]
_COMMANDS: list[Registrar] = []
_FIT_COMMANDS: list[Registrar] = []


def command(fn: Registrar) -> Registrar:
    """Register a function that adds a top-level sub-command."""
    _COMMANDS.append(fn)
    return fn


def fit_command(fn: Registrar) -> Registrar:
    """Register a function that adds a ``fit`` sub-command."""
    _FIT_COMMANDS.append(fn)
    return fn


def _params(source: str):
    """A parameter set from a file or a built-in name (hydromount.datasets.load_params)."""
    from ..datasets import load_params

    return load_params(source)


def _distinct_files(paths: list[str]) -> list[str]:
    """The input files of one fit, each once: a file given twice (by any path, or a copy with
    the same bytes) would count its readings twice, so it is an error naming both."""
    import hashlib
    import os

    from ..datasets.source import check_input
    from ..errors import InputError

    seen: dict[object, str] = {}
    for path in paths:
        check_input(path, "a CSV file")
        real = os.path.realpath(path)
        with open(real, "rb") as fh:
            digest = hashlib.sha256(fh.read()).hexdigest()
        for key in (("path", real), ("bytes", digest)):
            if key in seen:
                how = "the same file as" if key[0] == "path" else "a copy (the same bytes) of"
                raise InputError(
                    f"given twice to one fit: this is {how} {seen[key]}; its readings "
                    "would count twice",
                    file=path,
                )
            seen[key] = path
    return list(paths)


def named_after_file(params: Any, path: str, base: Any = None) -> Any:
    """The set named after the file it is written to (``fitted.toml`` → ``fitted``) when nothing
    else names it: no name, or still the name of the set it was made from (``base``)."""
    import dataclasses
    from pathlib import Path

    if params.name is not None and (base is None or params.name != base.name):
        return params
    return dataclasses.replace(params, name=Path(path).stem)
