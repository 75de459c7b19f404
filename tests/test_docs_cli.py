"""docs/cli.md lists the command line as it is: every command and option it names exists."""

import re
from pathlib import Path

from hydromount.cli import build_parser

DOC = Path(__file__).resolve().parents[1] / "docs" / "cli.md"


def _forms() -> list[str]:
    block = DOC.read_text(encoding="utf-8").split("## Commands", 1)[1].split("\n## ", 1)[0]
    return [ln.strip() for ln in block.splitlines() if ln.strip().startswith("hydromount ")]


def _subparsers(parser):
    action = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return action.choices


def test_every_documented_command_and_option_exists():
    commands = _subparsers(build_parser())
    forms = _forms()
    assert len(forms) >= 15
    for form in forms:
        words = form.split()[1:]
        parser = commands[words[0]]
        if words[0] in ("fit", "drive"):  # fit compliance | ...; drive sweep | ...
            parser = _subparsers(parser)[words[1]]
        known = {o for a in parser._actions for o in a.option_strings}
        for option in re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", form):
            assert option in known, f"{form}: {option}"


def test_every_command_is_documented():
    documented = {f.split()[1] for f in _forms()}
    assert set(_subparsers(build_parser())) <= documented
