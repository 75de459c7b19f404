"""``hydromount sets``: the built-in parameter sets, one line each."""

from __future__ import annotations

import re
from importlib import resources

from .common import EXIT_OK, _common, _emit, command

#: The end of a sentence: a full stop before a space or the end, not after "Eq", "Eqs" or "Fig".
_SENTENCE_END = re.compile(r"(?<!\bEq)(?<!\bEqs)(?<!\bFig)\.(?=\s|$)")


def first_sentence(text: str) -> str:
    r"""The first whole sentence of a file's leading comment block (its ``#`` lines joined).

    >>> first_sentence("# Code N, plus a plate (docs/decoupler.md). The paper's\n# had one.")
    'Code N, plus a plate (docs/decoupler.md).'
    >>> first_sentence("# As printed: Eqs. (15)-(16). More.")
    'As printed: Eqs. (15)-(16).'
    """
    lines = []
    for ln in text.splitlines():
        if not ln.startswith("#"):
            break
        lines.append(ln.lstrip("#").strip())
    joined = " ".join(lines)
    end = _SENTENCE_END.search(joined)
    return joined[: end.end()] if end else joined


def builtin_sets() -> list[dict]:
    """Name, description (the first sentence of the file's leading comment) and main values
    of each built-in set."""
    from ..datasets.paramfile import BUILTIN_SETS, builtin_params

    out = []
    for name, file in BUILTIN_SETS.items():
        text = resources.files("hydromount.datasets").joinpath("data", file).read_text("utf-8")
        p = builtin_params(name)
        out.append(
            {
                "name": name,
                "description": first_sentence(text),
                "track_paths": [t.name for t in p.track],
                "trapped_air_cc": p.upper_chamber.trapped_air_cc,
                "preload_N": p.operating.preload_N,
                "file": f"hydromount/datasets/data/{file}",
            }
        )
    return out


@command
def _add_sets(sub):
    p = _common(
        sub.add_parser(
            "sets",
            help="list the built-in parameter sets",
            description="The built-in parameter sets (usable wherever a command takes a "
            "parameter file), one line each: name, track paths, trapped air, preload and "
            "where the values come from. --json: a list of {name, description, track_paths, "
            "trapped_air_cc, preload_N, file}.",
        )
    )
    p.set_defaults(handler=_run_sets)


def _run_sets(args) -> int:
    sets = builtin_sets()
    width = max(len(s["name"]) for s in sets)
    lines = [
        f"{s['name']:<{width}}  paths {'+'.join(s['track_paths'])}, trapped air "
        f"{s['trapped_air_cc']:g} cc, preload {s['preload_N']:g} N  ({s['description']})"
        for s in sets
    ]
    _emit(args, "\n".join(lines), sets)
    return EXIT_OK
