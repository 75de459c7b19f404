"""The same maps timed on two checkouts of hydromount, alternately, in one run.

For a refactor that must not change speed: each round runs, for each checkout in turn, a child
process that imports that checkout, compiles (untimed, its own numba cache) and then times the
50 × 10 map (1–50 Hz × 0.1–1.0 mm, on ``--threads``, default one) of each built-in set asked
for, ``--repeat`` times, keeping the least.  The rounds alternate the checkouts, so a slow
minute of this shared machine hits both.  Timed is the process's CPU time
(``time.process_time``; with one thread, the map's compute), and the wall time beside it.  On a
2-core machine shared with other jobs neither is a measure (the same code on both sides has
differed by 1.7×): run it on an otherwise idle machine.  Prints the median over the rounds per
set and checkout and the ratio (this checkout / the other).

Usage: ``python benchmarks/side_by_side.py OTHER_CHECKOUT [--rounds N] [--sets A,B]
[--threads T]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
SETS = ("kim-singh-1993-N", "kim-singh-1993-N-decoupler", "kim-singh-1993-N-gas")

_CHILD = """
import json, sys, time, warnings
sys.path.insert(0, {root!r})
import numpy as np
from hydromount.datasets import builtin_params
from hydromount.simulate import sweep
F, X = np.linspace(1.0, 50.0, 50), np.linspace(0.1e-3, 1.0e-3, 10)
out = {{}}
warnings.simplefilter("ignore")
for name in {sets!r}:
    p = builtin_params(name)
    sweep(p, F[:3], X[:2], threads={threads})  # compile (or load the cache)
    best = (float("inf"), float("inf"))
    for _ in range({repeat}):
        c0, t0 = time.process_time(), time.perf_counter()
        sweep(p, F, X, threads={threads})
        best = min(best, (time.process_time() - c0, time.perf_counter() - t0))
    out[name] = best
print(json.dumps(out))
"""


def _run(root: Path, sets, cache: Path, repeat: int, threads: int) -> dict[str, list[float]]:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONPATH": str(root)}
    code = _CHILD.format(root=str(root), sets=tuple(sets), repeat=repeat, threads=threads)
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True, cwd=root)  # fmt: skip
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("other", type=Path, help="the other checkout (e.g. a git worktree)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=3, help="maps per child (the least counts)")
    ap.add_argument("--threads", type=int, default=1, help="the sweep's threads (default 1)")
    ap.add_argument("--sets", default=",".join(SETS))
    args = ap.parse_args()
    sets = args.sets.split(",")
    roots = {"this": HERE, "other": args.other.resolve()}
    times: dict[str, dict[str, list]] = {k: {s: [] for s in sets} for k in roots}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            order = list(roots) if r % 2 == 0 else list(reversed(roots))
            for label in order:
                got = _run(roots[label], sets, Path(tmp) / label, args.repeat, args.threads)
                for s in sets:
                    times[label][s].append(got[s])
            print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    print(f"load average: {os.getloadavg()[0]:.2f}; {args.rounds} rounds of {args.repeat}; "
          "medians [s] of CPU time (wall time)")  # fmt: skip
    print(f"{'set':28s} {'this':>15s} {'other':>15s} {'this/other':>11s}")
    for s in sets:
        a = [statistics.median(t[i] for t in times["this"][s]) for i in (0, 1)]
        b = [statistics.median(t[i] for t in times["other"][s]) for i in (0, 1)]
        print(f"{s:28s} {a[0]:6.3f} ({a[1]:6.3f}) {b[0]:6.3f} ({b[1]:6.3f}) {a[0] / b[0]:11.3f}")


if __name__ == "__main__":
    main()
