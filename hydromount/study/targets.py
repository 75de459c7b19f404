"""Design targets of ``tune``: what a mount's map should show, computed from a parameter set.

Target names (the value's unit is in the name or given here):

- ``peak_loss_frequency_Hz``: f̂_φ, where φ_K(f) peaks at the amplitude X [Hz];
- ``peak_loss_deg``: φ̂_K, the peak loss angle [deg];
- ``K_at_<F>Hz``: |K*| at F Hz [N/mm] (``K_at_15Hz=300``; also written ``K_at_Hz=15:300``);
- ``phi_K_at_<F>Hz``: φ_K at F Hz [deg] (``phi_K_at_20Hz=30`` or ``phi_K_at_Hz=20:30``).

The peak is found on a coarse sweep over the search range (default 1–50 Hz, the paper's),
then refined by a bounded Brent search on φ_K(f) between the coarse neighbours of the largest
value, to 1e-5 Hz, so the peak moves smoothly with the design values (a fit needs that).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import InputError
from ..params import MountParams

__all__ = ["Target", "evaluate_targets", "parse_target"]

_AT = re.compile(r"^(K|phi_K)_at_([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)Hz$")
_PEAKS = {"peak_loss_frequency_Hz": "Hz", "peak_loss_deg": "deg"}
#: Coarse frequencies of the peak search and the refinement's tolerance [Hz].
COARSE_POINTS = 50
PEAK_XTOL_HZ = 1e-5


@dataclass(frozen=True)
class Target:
    """One design target: its name, the value wanted (in ``unit``), and F for ``*_at_<F>Hz``."""

    name: str
    value: float
    unit: str
    frequency_hz: float | None = None


def parse_target(text: str) -> Target:
    """``NAME=VALUE`` → Target (module docstring lists the names).

    >>> parse_target("K_at_15Hz=300")
    Target(name='K_at_15Hz', value=300.0, unit='N/mm', frequency_hz=15.0)
    >>> parse_target("K_at_Hz=15:300") == parse_target("K_at_15Hz=300")
    True
    """
    name, eq, val = text.partition("=")
    name = name.strip()
    if name in ("K_at_Hz", "phi_K_at_Hz") and ":" in val:  # the F:VALUE spelling
        f_text, _colon, val = val.partition(":")
        name = f"{name[:-3]}_{f_text.strip()}Hz"
    expected = ("expected NAME=VALUE with NAME one of peak_loss_frequency_Hz, peak_loss_deg, "
                "K_at_<F>Hz [N/mm], phi_K_at_<F>Hz [deg] (or K_at_Hz=F:VALUE)")  # fmt: skip
    if not eq:
        raise InputError(f"--target: {expected}, got {text!r}")
    try:
        value = float(val)
    except ValueError:
        raise InputError(f"--target {name}: expected a number, got {val!r}") from None
    if not math.isfinite(value):
        raise InputError(f"--target {name}: expected a finite number, got {val!r}")
    if name in _PEAKS:
        return Target(name, value, _PEAKS[name])
    m = _AT.match(name)
    if not m or not float(m.group(2)) > 0:
        raise InputError(f"--target: {expected}, got {text!r}")
    return Target(name, value, "N/mm" if m.group(1) == "K" else "deg", float(m.group(2)))


def _point(params: MountParams, eq, f_hz: float, x_m: float) -> tuple[float, float]:
    """(|K*| [N/m], φ_K [rad]) of the periodic steady state at one frequency."""
    from ..simulate.solve import solve_frequency

    sol = solve_frequency(params, eq, f_hz, np.array([x_m]))
    return float(sol.K[0]), float(sol.phi_K[0])


def peak_loss(params: MountParams, x_m: float, search_hz: tuple[float, float] = (1.0, 50.0),
              eq=None) -> tuple[float, float]:  # fmt: skip
    """(f̂_φ [Hz], φ̂_K [rad]) at amplitude ``x_m`` [m] (module docstring).

    Raises
    ------
    InputError
        When the peak is at an end of the search range (no interior maximum to tune).
    """
    from ..simulate import equilibrium, sweep

    eq = eq or equilibrium(params)
    f = np.linspace(search_hz[0], search_hz[1], COARSE_POINTS)
    coarse = sweep(params, f, [x_m])
    phi = coarse.phi_K[:, 0]
    i = int(np.argmax(phi))
    if i in (0, len(f) - 1):
        raise InputError(
            f"the loss angle peaks at the end of the search range ({f[i]:g} Hz): widen "
            f"--search LO:HI (now {search_hz[0]:g}:{search_hz[1]:g} Hz)"
        )
    res = minimize_scalar(lambda fz: -_point(params, eq, fz, x_m)[1], bounds=(f[i - 1], f[i + 1]),
                          method="bounded", options={"xatol": PEAK_XTOL_HZ})  # fmt: skip
    return float(res.x), float(-res.fun)


def evaluate_targets(params: MountParams, targets: list[Target], x_m: float,
                     search_hz: tuple[float, float] = (1.0, 50.0)) -> np.ndarray:  # fmt: skip
    """Each target's value for ``params`` at amplitude ``x_m`` [m], in the target's unit."""
    from ..simulate import equilibrium

    eq = equilibrium(params)
    peak = None
    out = []
    for t in targets:
        if t.name in _PEAKS:
            if peak is None:
                peak = peak_loss(params, x_m, search_hz, eq)
            out.append(peak[0] if t.unit == "Hz" else math.degrees(peak[1]))
        else:
            K, phi = _point(params, eq, t.frequency_hz, x_m)
            out.append(K / 1e3 if t.name.startswith("K_") else math.degrees(phi))
    return np.array(out)
