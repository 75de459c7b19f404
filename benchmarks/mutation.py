"""Mutation score of the test suite, per module (mutmut 3; a development tool, not CI).

Run from the repository root::

    python benchmarks/mutation.py                    # the default subset (docs/testing.md)
    python benchmarks/mutation.py laws compare/scores simulate/fourier
    python benchmarks/mutation.py --all              # every module of [tool.mutmut] (~2 h)
    python benchmarks/mutation.py --report           # the table of the last run, no new run
    python benchmarks/mutation.py --survivors laws   # names of the mutants that survived
    python benchmarks/mutation.py --all --sample 60  # 60 not-yet-run mutants a module, at random

Modules are named by their path under ``hydromount/`` without ``.py``.  The script copies the
repository's files into ``.mutation/`` (git-ignored) with ``[tool.mutmut]``'s ``only_mutate``
narrowed to the chosen modules (mutant generation and the first, tracing run of the suite
then cost only what those modules need), and runs mutmut there: it mutates the modules, runs
the suite once to learn which tests reach which function, then runs, for each mutant, only the
tests that reach it.  Results are cached in ``.mutation/mutants/``: a rerun after new tests
re-tests only the survivors those tests reach, and a changed module only its changed
functions; ``--fresh`` deletes the cache.  ``cd .mutation && python -m mutmut show NAME``
prints one mutant's diff.  (``python -m mutmut run`` from the root also works, on every
module of ``[tool.mutmut]``, into ``mutants/``.)

``--sample N`` (with ``--seed``) runs, of each chosen module, N of the mutants that have no
verdict yet, drawn at random, instead of all of them (plus any ``--also`` name patterns, e.g. the
mutants of a function new tests reach); the table then gives the score over the mutants tested
and, where some are not run, the 95 % lower bound of the score without equivalents (Clopper–
Pearson): a measured estimate for modules whose full run does not fit the time at hand.

The run is niced (19) and uses ``--max-children`` workers (default 2).  The score is
killed / (mutants − skipped − not yet run), the one mutmut prints: a mutant that no test
reaches counts as survived; a run stopped early leaves some "not run" (a column of its own).
Mutants judged equivalent (no test can tell them apart) are listed, with their reasons, in
benchmarks/mutation_equivalent.txt and docs/testing.md; "w/o eq." leaves them out.  A listed
mutant without a verdict (never run, or reset by mutmut because new tests reach its function,
and not run again) counts in "equiv." and in neither score (it cannot lower them); "not run"
is then only what a stopped run or a sample left out.
"""

from __future__ import annotations

import argparse
import filecmp
import fnmatch
import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / ".mutation"
MUTANTS = WORK / "mutants"
#: What the copy in WORK holds: the package, the tests and what the tests read.
COPIED = ("hydromount", "tests", "docs", "scripts", "benchmarks", "examples", "README.md")

#: The modules of issue 15's gaps that docs/testing.md gives scores for (issue 15's run).
DEFAULT_SUBSET = (
    "laws",
    "compare/scores",
    "compare/align",
    "simulate/fourier",
    "simulate/equilibrium",
    "datasets/units",
)

#: mutmut's exit codes (mutmut/stats.py) folded into the columns printed here; -6 and -11
#: (a test run aborted or segfaulted: the compiled kernel written out of its arrays by the
#: mutant, mutmut's "suspicious") are failed tests, so killed.
STATUS = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 33: "no tests",
          34: "skipped", 36: "timeout", 24: "timeout", -24: "timeout", 152: "timeout",
          255: "timeout", 37: "killed", None: "not run", -6: "killed", -11: "killed"}  # fmt: skip
#: Mutants judged equivalent (docs/testing.md gives the reason for each), by exact name.
EQUIVALENT_FILE = ROOT / "benchmarks" / "mutation_equivalent.txt"


def _config_modules() -> list[str]:
    """The modules that [tool.mutmut] mutates (only_mutate minus do_not_mutate)."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mutmut"]
    files = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "hydromount").rglob("*.py"))
    keep = [f for f in files if any(fnmatch.fnmatch(f, g) for g in cfg.get("only_mutate", ["*"]))]
    skip = cfg.get("do_not_mutate", [])
    keep = [f for f in keep if not any(fnmatch.fnmatch(f, g) for g in skip)]
    return [f[len("hydromount/") : -len(".py")] for f in keep if not f.endswith("__init__.py")]


def _equivalent() -> set[str]:
    if not EQUIVALENT_FILE.exists():
        return set()
    lines = EQUIVALENT_FILE.read_text(encoding="utf-8").splitlines()
    return {ln.split("#")[0].strip() for ln in lines if ln.split("#")[0].strip()}


def results(modules: list[str]) -> dict[str, dict]:
    """Per module: counts by status and the names of survivors, from mutants/*.meta."""
    equivalent = _equivalent()
    out = {}
    for module in modules:
        meta = MUTANTS / "hydromount" / (module + ".py.meta")
        if not meta.exists():
            continue
        codes = json.loads(meta.read_text(encoding="utf-8")).get("exit_code_by_key", {})
        # a listed equivalent without a verdict (never run, or reset because new tests reach its
        # function, and not run again): neither tested nor a sample gap; it lowers no score
        counts = Counter(
            "eq. reset" if c is None and k in equivalent else STATUS.get(c, "suspicious")
            for k, c in codes.items()
        )
        survivors = sorted(k for k, c in codes.items() if STATUS.get(c) in ("survived", "no tests"))
        out[module] = {"mutants": len(codes), **counts, "survivors": survivors}
    return out


def _tested(row) -> int:
    """Mutants with a verdict: all but the skipped, the not run and the listed equivalents
    without a verdict."""
    return row["mutants"] - row.get("skipped", 0) - row.get("not run", 0) - row.get("eq. reset", 0)


def score(row: dict, equivalent: set[str]) -> tuple[float | None, float | None]:
    tested = _tested(row)
    if tested <= 0:
        return None, None
    killed = row.get("killed", 0) + row.get("timeout", 0)
    eq = len(equivalent & set(row["survivors"]))
    return 100.0 * killed / tested, 100.0 * killed / (tested - eq) if tested > eq else None


def table(res: dict[str, dict]) -> str:
    equivalent = _equivalent()
    head = (f"{'module':24} {'mutants':>7} {'killed':>6} {'surv.':>5} {'no test':>7} "
            f"{'t/o':>4} {'not run':>7} {'equiv.':>6} {'score %':>7} {'w/o eq. %':>9} "
            f"{'95% low':>7}")  # fmt: skip
    lines = [head, "-" * len(head)]
    tot = Counter()
    for module, row in res.items():
        s, s_eq = score(row, equivalent)
        eq = len(equivalent & set(row["survivors"]))
        for k in (
            "mutants",
            "killed",
            "survived",
            "no tests",
            "timeout",
            "skipped",
            "not run",
            "eq. reset",
        ):
            tot[k] += row.get(k, 0)
        tot["equivalent"] += eq
        lines.append(
            f"{module:24} {row['mutants']:7d} {row.get('killed', 0):6d} "
            f"{row.get('survived', 0):5d} {row.get('no tests', 0):7d} {row.get('timeout', 0):4d} "
            f"{row.get('not run', 0):7d} {eq + row.get('eq. reset', 0):6d} {_pct(s):>7} "
            f"{_pct(s_eq):>9} {_pct(_low(row, eq)):>7}"
        )
    if len(res) > 1:
        tested = _tested(tot)
        killed = tot["killed"] + tot["timeout"]
        s = 100.0 * killed / tested if tested else None
        s_eq = 100.0 * killed / (tested - tot["equivalent"]) if tested > tot["equivalent"] else None
        lines += ["-" * len(head), f"{'all':24} {tot['mutants']:7d} {tot['killed']:6d} "
                  f"{tot['survived']:5d} {tot['no tests']:7d} {tot['timeout']:4d} "
                  f"{tot['not run']:7d} {tot['equivalent'] + tot['eq. reset']:6d} "
                  f"{_pct(s):>7} {_pct(s_eq):>9} "
                  f"{_pct(_low(tot, tot['equivalent'])):>7}"]  # fmt: skip
    return "\n".join(lines)


def _low(row, eq: int) -> float | None:
    """Where some mutants are not run (a sample): the 95 % Clopper–Pearson lower bound of the
    score without equivalents, as if the tested ones were a random sample [%]; else None."""
    if not row.get("not run", 0):
        return None
    tested = _tested(row) - eq
    killed = row.get("killed", 0) + row.get("timeout", 0)
    if tested <= 0:
        return None
    if killed >= tested:
        return 100.0 * 0.025 ** (1.0 / tested)
    from scipy.stats import beta

    return 100.0 * float(beta.ppf(0.025, killed, tested - killed + 1))


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}"


def _sync(modules: list[str]) -> None:
    """Copy the repository into WORK (changed files only: mutmut's cache keys on mtimes) with
    only_mutate narrowed to ``modules``; files gone from the repository go from WORK too."""
    wanted = set()
    for top in COPIED:
        src = ROOT / top
        files = [src] if src.is_file() else [p for p in src.rglob("*") if p.is_file()]
        for f in files:
            if "__pycache__" in f.parts or f.suffix in (".pyc", ".nbi", ".nbc"):
                continue
            rel = f.relative_to(ROOT)
            wanted.add(rel)
            dst = WORK / rel
            if not dst.exists() or not filecmp.cmp(f, dst, shallow=False):
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(f, dst)
    for top in ("hydromount", "tests"):
        for f in list((WORK / top).rglob("*.py")):
            if "__pycache__" not in f.parts and f.relative_to(WORK) not in wanted:
                f.unlink()
    listed = "".join(f'    "hydromount/{m}.py",\n' for m in modules)
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    text = re.sub(r"only_mutate = \[[^\]]*\]", f"only_mutate = [\n{listed}]", text, count=1)
    old = WORK / "pyproject.toml"
    if not old.exists() or old.read_text(encoding="utf-8") != text:
        (WORK / "pyproject.toml").write_text(text, encoding="utf-8")


def sample_names(modules: list[str], n: int, seed: int) -> list[str]:
    """Up to ``n`` mutants of each module that have no verdict yet, drawn at random."""
    import random

    rng = random.Random(seed)
    names = []
    for module in modules:
        meta = MUTANTS / "hydromount" / (module + ".py.meta")
        if not meta.exists():
            continue
        codes = json.loads(meta.read_text(encoding="utf-8")).get("exit_code_by_key", {})
        todo = sorted(k for k, c in codes.items() if c is None)
        names += rng.sample(todo, min(n, len(todo)))
    return names


def run(modules: list[str], max_children: int, nice: int, names: list[str] | None = None) -> float:
    """Run mutmut on the modules' mutants in WORK (only ``names``, patterns allowed, if given);
    returns the wall time [s]."""
    _sync(modules)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # mutmut sets the path
    # no mutant names: only_mutate already holds just these modules, and named mutants would
    # all be re-run (mutmut keeps cached results only for a run without names)
    cmd = ["nice", "-n", str(nice), sys.executable, "-m", "mutmut", "run",
           "--max-children", str(max_children), *(names or [])]  # fmt: skip
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=WORK, env=env, check=False)
    if proc.returncode not in (0, 1):
        raise SystemExit(f"mutmut run failed (exit code {proc.returncode}): {' '.join(cmd)}")
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("modules", nargs="*", help="modules under hydromount/ (default: a subset)")
    ap.add_argument("--all", action="store_true", help="every module of [tool.mutmut]")
    ap.add_argument("--report", action="store_true", help="print the last results, run nothing")
    ap.add_argument("--survivors", action="store_true", help="also list the surviving mutants")
    ap.add_argument("--fresh", action="store_true", help="delete .mutation/ first")
    ap.add_argument("--max-children", type=int, default=2, help="parallel workers (default 2)")
    ap.add_argument("--nice", type=int, default=19, help="niceness of the run (default 19)")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    ap.add_argument(
        "--sample",
        type=int,
        default=0,
        help="run only N not-yet-run mutants of each module, drawn at random",
    )
    ap.add_argument("--seed", type=int, default=20261216, help="seed of --sample's draw")
    ap.add_argument(
        "--also",
        nargs="*",
        default=[],
        help="mutant name patterns to run as well (fnmatch, with --sample)",
    )
    args = ap.parse_args(argv)

    known = _config_modules()
    modules = known if args.all else (args.modules or list(DEFAULT_SUBSET))
    unknown = [m for m in modules if m not in known]
    if unknown:
        ap.error(f"not mutated by [tool.mutmut]: {', '.join(unknown)} (known: {', '.join(known)})")
    seconds = None
    if not args.report:
        if args.fresh and WORK.exists():
            shutil.rmtree(WORK)
        names = None
        if args.sample > 0 or args.also:
            names = sample_names(modules, args.sample, args.seed) if args.sample > 0 else []
            names += args.also
            if not names:
                ap.error("nothing to run: every chosen module's mutants have a verdict")
        seconds = run(modules, args.max_children, args.nice, names)
    res = results(modules)
    if args.json:
        eq = _equivalent()
        for row in res.values():
            row["score_percent"], row["score_without_equivalent_percent"] = score(row, eq)
        print(json.dumps({"modules": res, "seconds": seconds}, indent=2))
        return 0
    print(table(res))
    if seconds is not None:
        print(f"\n{len(modules)} modules in {seconds / 60:.1f} min")
    if args.survivors:
        eq = _equivalent()
        for module, row in res.items():
            for name in row["survivors"]:
                print(f"{module:24} {name}{'  (equivalent)' if name in eq else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
