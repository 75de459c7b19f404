"""The FMU tests' helper: an exported FMU driven by a sine through fmpy."""

from __future__ import annotations

import numpy as np
from fmpy import simulate_fmu


def fmu_run(fmu, f, X, n, cycles, start_values=None, outputs=("F_T", "p1")) -> dict:
    """The FMU's outputs over its last cycle, x = X sin(2 pi f t) sampled n times per cycle.

    Parameters
    ----------
    fmu : path of the ``.fmu``
    f : the drive's frequency [Hz]
    X : the drive's amplitude [m]
    n : samples (communication steps) per cycle
    cycles : cycles simulated from rest at the static equilibrium
    start_values : FMU parameters set before the run (by FMI name)
    outputs : the FMU outputs returned

    Returns
    -------
    dict
        Each output's last ``n + 1`` samples (the last cycle, both ends included).
    """
    h = 1.0 / (f * n)
    t = np.arange(cycles * n + 1) * h
    signal = np.array(
        list(zip(t, X * np.sin(2 * np.pi * f * t), strict=True)),
        dtype=[("time", float), ("x", float)],
    )
    res = simulate_fmu(
        str(fmu), stop_time=t[-1], output_interval=h, input=signal, output=list(outputs),
        start_values=start_values or {},
    )  # fmt: skip
    assert np.allclose(res["time"], t)
    return {name: res[name][-n - 1 :] for name in outputs}
