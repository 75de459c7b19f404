"""``--vapour-pressure`` of ``simulate`` and ``sweep``: say where p1 reaches the vapour pressure.

Not a sub-command: the option and the per-point notes that the simulate commands share
(:mod:`hydromount.simulate.cavitation` holds the check).
"""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import InputError
from .common import _note

#: Where the warning sends a reader: what cavitation means for the model and what to do.
_SEE = "see docs/gas-release.md"


def add_vapour_pressure_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--vapour-pressure",
        metavar="KPA",
        type=float,
        default=None,
        help="flag points where p1 falls to this absolute pressure [kPa] (cavitation); "
        "default: the set's upper_chamber.gas.vapour_pressure_kPa, else 7.4 (water at 40 C)",
    )


def _override_pa(args) -> float | None:
    kpa = getattr(args, "vapour_pressure", None)
    if kpa is None:
        return None
    if not kpa >= 0.0 or kpa == float("inf"):
        raise InputError(f"--vapour-pressure: expected a finite pressure ≥ 0 kPa, got {kpa}")
    return kpa * 1e3


def note_steady(args, params, ss, data: dict) -> None:
    """Add ``cavitation`` to the ``simulate --json`` data and warn on stderr where it occurs."""
    from ..simulate.cavitation import cavitates, cavitation_message, vapour_pressure

    p_v = vapour_pressure(params, _override_pa(args))
    flag = bool(cavitates(ss.p1_min_pa, p_v))
    data["cavitation"] = {"cavitates": flag, "vapour_pressure_kPa": p_v / 1e3}
    if flag:
        _note("warning: " + cavitation_message(ss.p1_min_pa, p_v) + f"; {_SEE}")


def note_sweeps(args, results) -> None:
    """Set each sweep's threshold (before its CSV is written) and count the points on stderr."""
    override = _override_pa(args)
    for r in results:
        if override is not None:
            r.vapour_pressure_pa = override
        count = int(r.cavitation.sum())
        if count:  # one line for the map; the points are in the CSV's column
            low = float(np.nanmin(r.p1_min))
            _note(
                f"warning: {r.params_name or 'sweep'}: cavitation at {count} of "
                f"{r.cavitation.size} points (p1 ≤ {r.vapour_pressure_pa / 1e3:g} kPa): p1 "
                f"reaches {low / 1e3:.3g} kPa; per point in column 'cavitation' of the sweep "
                f"CSV; {_SEE}"
            )
