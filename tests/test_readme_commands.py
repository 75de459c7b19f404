"""Every command of the README's command list runs as written, on the shipped files.

The block under ``## Commands`` is read from the README, line by line, and run in a temporary
folder laid out as a clone is (``examples/`` and ``hydromount/datasets/data/samples/`` copied
there), through :func:`hydromount.cli.main` in this process: one process keeps numba's compiled
kernels loaded, which saves about a minute over one process per line.  A shell's work is done
here: ``NAME=value`` lines set a variable, ``$NAME`` is expanded and a ``*`` pattern is
globbed, as bash does.  Each line must exit 0 unless its comment says ``exit 1``, and every
``-o`` or ``--plot`` file it names must exist afterwards.
"""

import glob
import os
import re
import shlex
import shutil
from pathlib import Path

import pytest

from hydromount.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SAMPLES = Path("hydromount") / "datasets" / "data" / "samples"


def command_lines() -> list[str]:
    """The README's command list: the ``sh`` block of its ``## Commands`` section."""
    section = README.read_text(encoding="utf-8").split("\n## Commands\n", 1)[1]
    section = section.split("\n## ", 1)[0]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    return [ln for ln in block.splitlines() if ln.strip()]


def _argv(line: str, env: dict[str, str]) -> list[str] | None:
    """The line's argv after ``hydromount`` (None for a variable assignment)."""
    words = shlex.split(line, comments=True)
    if len(words) == 1 and re.fullmatch(r"[A-Za-z_]\w*=.*", words[0]):
        name, value = words[0].split("=", 1)
        env[name] = value
        return None
    assert words[0] == "hydromount", line
    out = []
    for w in words[1:]:
        w = re.sub(r"\$(\w+)", lambda m: env[m.group(1)], w)
        out += sorted(glob.glob(w)) if "*" in w else [w]
    return out


def _outputs(argv: list[str]) -> list[str]:
    return [argv[i + 1] for i, a in enumerate(argv[:-1]) if a in ("-o", "--plot", "--junit")]


def test_command_list_names_shipped_files():
    """Every input the list names exists in a clone (the outputs of earlier lines aside)."""
    env: dict[str, str] = {}
    made: set[str] = set()
    for line in command_lines():
        argv = _argv(line, env)
        if argv is None:
            continue
        for a in argv:
            if re.search(r"\.(csv|toml|xlsx)$", a) and a not in _outputs(argv) and "=" not in a:
                if a.startswith("kim-singh"):
                    continue
                assert a in made or (ROOT / a).exists(), f"{line}: {a} does not exist"
        made.update(_outputs(argv))


@pytest.mark.slow
def test_every_readme_command_runs(tmp_path, monkeypatch, capsys):
    (tmp_path / SAMPLES).parent.mkdir(parents=True)
    shutil.copytree(ROOT / SAMPLES, tmp_path / SAMPLES)
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    env: dict[str, str] = {}
    failed = []
    for line in command_lines():
        argv = _argv(line, env)
        if argv is None:
            continue
        expected = 1 if re.search(r"#.*\bexit 1\b", line) else 0
        code = main(argv)
        err = capsys.readouterr().err
        if code != expected:
            failed.append(f"{line}\n  exit {code}, expected {expected}: {err.strip()[-300:]}")
            continue
        missing = [p for p in _outputs(argv) if not os.path.exists(p)]
        if missing:
            failed.append(f"{line}\n  wrote no {', '.join(missing)}")
    assert not failed, "\n".join(failed)
    # a built or fitted file names itself after its path when nothing else names it, so its
    # sweeps and plots say which file they are (not the base set's name)
    from hydromount.datasets import load_params

    assert load_params("mount.toml").name == "mount"
    assert load_params("fitted.toml").name == "fitted"
    assert "# params: mount\n" in Path("predicted.csv").read_text(encoding="utf-8")


def test_the_example_records_are_the_shipped_ones():
    """examples/records/ holds copies of the shipped rig records (a manifest reads only its own
    folder): the same bytes, so that a regenerated sample cannot leave the example behind."""
    shipped = ROOT / SAMPLES / "measured"
    copies = sorted((ROOT / "examples" / "records").glob("*.csv"))
    assert [p.name for p in copies] == sorted(p.name for p in shipped.glob("*.csv"))
    for p in copies:
        assert p.read_bytes() == (shipped / p.name).read_bytes(), p.name
