"""A small manifest for the execution tests: N cases of mount N at several frequencies."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

from hydromount.datasets import builtin_params
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.simulate import steady_state


def write_cases(folder: Path, frequencies=(8.0, 12.0, 16.0), copies: int = 1) -> Path:
    """Measured records (the same model plus sensor noise, seeded) and their manifest."""
    params = builtin_params("kim-singh-1993-N")
    lines = ['title = "execution"', "[thresholds]", "max_abs_K_error_percent = 5.0"]
    for i, f in enumerate(frequencies):
        clean = steady_state(params, f, 0.5e-3).to_timehistory()
        rec = as_measured(clean, cycles=2.5, sample_rate_hz=600.0, seed=i, start_phase_rad=0.5)
        write_timehistory(folder / f"m{i}.csv", rec)
        for c in range(copies):
            lines += ["[[cases]]", f'name = "{f:g} Hz #{c}"', f'measured = "m{i}.csv"',
                      'params = "kim-singh-1993-N"']  # fmt: skip
    path = folder / "manifest.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def workers_up(pid: int) -> int:
    """Worker processes of ``pid`` that are up: a pool's, or Dask's once they have imported
    everything and named themselves (a Dask worker still importing when Ctrl-C comes prints
    its KeyboardInterrupt: see hydromount.execute)."""
    ps = subprocess.run(["ps", "--ppid", str(pid), "-o", "args="], capture_output=True, text=True)
    # a spawned process still importing shows as 'python -c ... spawn_main(...)' (whose path
    # may hold 'hydromount', as CI's venv does) until it names itself 'dask worker'
    lines = [ln for ln in ps.stdout.splitlines()
             if "resource_tracker" not in ln and "spawn_main" not in ln]  # fmt: skip
    return sum("dask worker" in ln or "hydromount" in ln for ln in lines)


def group_alive(pgid: int) -> bool:
    """Whether any process of the process group ``pgid`` is still there."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True
