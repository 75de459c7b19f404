"""What the hostile-input corpora (issue 31) share: run a command in process, check the
contract (exit 2, one error line naming the culprit, no traceback, no result) and tally it.

The tally (inputs, exit codes, tracebacks, internal errors, accepted-bad, injected lines) is
printed at the end of a module with ``pytest -s``.
"""

from __future__ import annotations

from collections import Counter

from hydromount.cli import main

TALLY: Counter = Counter()


def run(argv: list[str], capsys) -> tuple[int, str, str]:
    """Run the command line in process: (exit code, stdout, stderr)."""
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def tally(cls: str, code: int, err: str, accepted_bad: bool = False) -> None:
    TALLY[f"{cls}: inputs"] += 1
    TALLY[f"{cls}: exit {code}"] += 1
    TALLY[f"{cls}: tracebacks"] += "Traceback" in err
    TALLY[f"{cls}: internal errors"] += code == 3 or "internal error" in err
    TALLY[f"{cls}: accepted bad"] += accepted_bad


def refused(cls: str, argv: list[str], capsys, culprit: str, *, result_printed: bool = False):
    """Exit 2 with one ``hydromount: error:`` line that names ``culprit``; returns that line."""
    code, out, err = run(argv, capsys)
    tally(cls, code, err, accepted_bad=code == 0)
    assert code == 2, (code, out[-500:], err[-1500:])
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if line.startswith("hydromount: error:")]
    assert len(errors) == 1, err
    assert culprit in errors[0], (culprit, errors[0])
    if not result_printed:
        assert out == ""
    return errors[0]


def print_tally() -> None:
    if TALLY:
        print("\nhostile-input tally:", dict(sorted(TALLY.items())))
