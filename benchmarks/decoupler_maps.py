"""K and φ_K of code N with and without the decoupler plate (docs/decoupler.md).

Sweeps ``kim-singh-1993-N`` and ``kim-singh-1993-N-decoupler`` over 2–50 Hz (0.5 Hz steps) at
X = 0.1, 0.5 and 1 mm, writes the figure ``docs/decoupler-maps.png`` and prints, per amplitude,
the peak loss angle and where, K at 10 and 30 Hz, and the plate's first harmonic X_d.
Usage: ``python benchmarks/decoupler_maps.py [-o FIGURE.png]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hydromount.datasets import load_params
from hydromount.simulate import plot_sweeps, sweep

FREQS = np.arange(2.0, 50.01, 0.5)
AMPS = np.array([0.1e-3, 0.5e-3, 1.0e-3])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = Path(__file__).resolve().parents[1]
    ap.add_argument("-o", default=str(root / "docs" / "decoupler-maps.png"))
    args = ap.parse_args()
    res = {}
    for name in ("kim-singh-1993-N", "kim-singh-1993-N-decoupler"):
        t0 = time.perf_counter()
        res[name] = sweep(load_params(name), FREQS, AMPS)
        print(f"{name}: {time.perf_counter() - t0:.1f} s, "
              f"{res[name].converged.sum()} of {res[name].converged.size} converged")  # fmt: skip
    plot_sweeps(list(res.values()), args.o, labels=["code N", "code N + decoupler"])
    print("| X [mm] | set | peak φ_K [deg] | at f [Hz] | K(10 Hz) [N/mm] | K(30 Hz) [N/mm] "
          "| X_d(10 Hz) [mm] |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    i10, i30 = int(np.argmin(abs(FREQS - 10))), int(np.argmin(abs(FREQS - 30)))
    for j, x in enumerate(AMPS):
        for name, r in res.items():
            f, phi = r.peak_loss_angle(j)
            xd = f"{r.outputs['X_d'][i10, j] * 1e3:.3f}" if "X_d" in r.outputs else "—"
            print(f"| {x * 1e3:g} | {name} | {np.degrees(phi):.1f} | {f:g} | "
                  f"{r.K[i10, j] / 1e3:.0f} | {r.K[i30, j] / 1e3:.0f} | {xd} |")  # fmt: skip
    print(f"figure: {args.o}")


if __name__ == "__main__":
    main()
