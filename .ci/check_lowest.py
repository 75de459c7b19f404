"""The lower bounds that pyproject.toml declares are the versions that CI tests.

Every ``name>=X`` of the dependencies and of the test extra must be pinned ``name==X`` in
.ci/lowest.txt, and that version must be the one installed: a bound raised in one file and not
in the other, or a pin that pip could not honour, stops CI here with the names.
"""

from __future__ import annotations

import re
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from packaging.version import Version  # dask's dependency, so installed wherever we are

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
BOUND = re.compile(r"^\s*([A-Za-z0-9_.-]+)(?:\[[^\]]*\])?\s*>=\s*([0-9][^,;\s]*)\s*(;.*)?$")


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def main() -> int:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    declared: dict[str, str] = {}
    for req in [*project["dependencies"], *project["optional-dependencies"]["test"]]:
        m = BOUND.match(req.split("#")[0])
        if m is None:
            print(f"pyproject.toml: {req!r} has no lower bound 'name>=X'", file=sys.stderr)
            return 1
        if m.group(3) and "python_version" in m.group(3):
            continue  # a backport for older Pythons (tomli): not installed on CI's Python
        declared[_norm(m.group(1))] = m.group(2)
    pinned = {}
    for line in (ROOT / ".ci" / "lowest.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, _, ver = line.partition("==")
            pinned[_norm(name)] = ver.strip()
    problems = []
    for name, low in sorted(declared.items()):
        if name not in pinned or Version(pinned[name]) != Version(low):
            problems.append(f"{name}: pyproject.toml says >={low}, .ci/lowest.txt pins "
                            f"{pinned.get(name, 'nothing')}")  # fmt: skip
    for name, ver in sorted(pinned.items()):
        try:
            got = version(name)
        except PackageNotFoundError:
            got = "not installed"
        if got == "not installed" or Version(got) != Version(ver):
            problems.append(f"{name}: .ci/lowest.txt pins {ver}, installed {got}")
    for p in problems:
        print(p, file=sys.stderr)
    if not problems:
        print(f"lower bounds: {len(declared)} declared, each installed at its bound")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
