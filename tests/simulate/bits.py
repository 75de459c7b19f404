"""What the four built-in sets compute, as arrays: the record that a refactor of the simulator
must reproduce bit for bit (tests/simulate/test_bits_unchanged.py).

``record()`` runs, for each built-in set (codes N and A, the decoupler and the gas set):

- a sweep map of 8 frequencies × 3 amplitudes (every numeric field of the SweepResult);
- the periodic steady state at three points (its scalars, and the sampled cycle: every
  time-history column);
- the linear K*(ω) at 8 frequencies.

``python tests/simulate/bits.py`` writes ``tests/simulate/data/bits.npz`` (done once, before a
change of the simulator's structure, on the code that the change must reproduce).  The keys
name the quantities as the results held them then (``X_d_m``, ``gas_mean_m3``,
``decoupler_loss_J``); ``record`` reads the same quantities from today's results.
"""

from __future__ import annotations

import platform
import sys
from pathlib import Path

import numpy as np

SETS = ("kim-singh-1993-N", "kim-singh-1993-A", "kim-singh-1993-N-decoupler",
        "kim-singh-1993-N-gas")  # fmt: skip
FREQUENCIES_HZ = np.array([1.0, 4.0, 8.0, 12.0, 16.0, 22.0, 30.0, 45.0])
AMPLITUDES_M = np.array([0.1e-3, 0.5e-3, 1.5e-3])
POINTS = ((5.0, 0.2e-3), (15.0, 1.0e-3), (30.0, 0.5e-3))
RECORD = Path(__file__).resolve().parent / "data" / "bits.npz"


def environment() -> str:
    """What the bits depend on besides the code: the numerical libraries and the CPU."""
    import numba
    import scipy
    from llvmlite import binding

    return (f"{platform.machine()} {binding.get_host_cpu_name()} numpy {np.__version__} "
            f"scipy {scipy.__version__} numba {numba.__version__}")  # fmt: skip


def record() -> dict[str, np.ndarray]:
    """Every array of the runs above, keyed ``<set>/<run>/<field>``."""
    from hydromount.datasets import builtin_params
    from hydromount.simulate import steady_state, sweep
    from hydromount.simulate.linear import linear_response

    out: dict[str, np.ndarray] = {}
    for name in SETS:
        params = builtin_params(name)
        res = sweep(params, FREQUENCIES_HZ, AMPLITUDES_M, threads=1)
        for field in ("K", "phi_K", "F_T0", "Q", "p1_min", "p1_max", "converged", "cycles",
                      "delta_F", "steps", "evaluations"):  # fmt: skip
            out[f"{name}/sweep/{field}"] = np.asarray(getattr(res, field))
        for field, output in (("gas_mean", "gas_mean"), ("X_d", "X_d")):  # declared outputs
            if output in res.outputs:
                out[f"{name}/sweep/{field}"] = np.asarray(res.outputs[output])
        out[f"{name}/sweep/status"] = np.asarray(res.status, dtype=str)
        for f, X in POINTS:
            ss = steady_state(params, f, X)
            tag = f"{name}/steady {f:g} Hz {X * 1e3:g} mm"
            th = ss.to_timehistory()
            for col, value in {"t": th.t, "x": th.x, "F_T": th.F_T, **th.signals}.items():
                out[f"{tag}/th/{col}"] = np.asarray(value)
            for field in ("K_N_m", "phi_K_rad", "F_T0_N", "p1_min_pa", "p1_max_pa", "cycles",
                          "delta_F", "residual", "steps_per_cycle", "loop_area_J",
                          "track_loss_J", "rubber_loss_J"):  # fmt: skip
                out[f"{tag}/{field}"] = np.asarray(getattr(ss, field))
            for field in ("decoupler", "gas"):  # a component's loss: 0 where the model has none
                out[f"{tag}/{field}_loss_J"] = np.asarray(ss.losses_J.get(field, 0.0))
            for field, output in (("X_d_m", "X_d"), ("gas_mean_m3", "gas_mean")):
                if output in ss.values:
                    out[f"{tag}/{field}"] = np.asarray(ss.values[output])
            out[f"{tag}/Q"] = np.asarray(ss.Q)
            out[f"{tag}/harmonics"] = np.asarray(ss.harmonics.amplitude)
            out[f"{tag}/phases"] = np.asarray(ss.harmonics.phase)
        K, states, _lay = linear_response(params, FREQUENCIES_HZ)
        out[f"{name}/linear/K"] = np.asarray(K)
        out[f"{name}/linear/states"] = np.asarray(states)
    return out


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    arrays = record()
    RECORD.parent.mkdir(exist_ok=True)
    np.savez_compressed(RECORD, __environment__=np.asarray(environment()), **arrays)
    print(f"wrote {RECORD} ({len(arrays)} arrays, {RECORD.stat().st_size / 1e3:.0f} kB)")
