"""Frequencies and amplitudes asked for on the command line or in a study file: parsed, checked
for plausibility and priced before any work is done.

A value is one number, a comma list (``5,10,20``) or ``LO:HI:N`` (N values from LO to HI).
Every value must lie in its plausible range (:data:`FREQUENCY_HZ`, :data:`AMPLITUDE_MM`), so
that ``--frequency 1e5``, ``--frequency 1e-6`` or ``--amplitude 1000`` (a 1 m stroke) is an
error naming the option, as the same value in a bench file would be.  A map of more than
:data:`MAX_MAP_POINTS` points is refused before it is built, with its estimated time and
memory (``--frequency 1:50:100000000`` would take days and terabytes).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import InputError
from .plausibility import Range

__all__ = [
    "AMPLITUDE_MM",
    "FREQUENCY_HZ",
    "MAX_MAP_POINTS",
    "MAX_STUDY_POINTS",
    "check_points",
    "estimate",
    "grid_values",
    "one_value",
]


#: The frequencies a mount is simulated at [Hz].
FREQUENCY_HZ = Range(
    0.01, 1e4, "Hz",
    "a mount is tested from 0.1 Hz to a few hundred Hz; below 0.01 Hz a cycle lasts minutes "
    "(the static state, not a dynamic test), above 10 kHz no lumped model holds",
)  # fmt: skip
#: The stroke amplitudes X a mount is simulated at [mm].
AMPLITUDE_MM = Range(
    0.0, 100.0, "mm",
    "a stroke of 0.01-5 mm; 100 mm is no mount test (1000 mm is a 1 m stroke)", lo_open=True,
)  # fmt: skip

#: Most points one map may have (a sweep, an export table, one study variant): at the
#: measured cost below about 2.5 minutes and 1 GB.
MAX_MAP_POINTS = 20_000
#: Most points a whole study may have (variants × map points): about 2 hours.
MAX_STUDY_POINTS = 1_000_000
#: Measured cost of one sweep point (code N, 1-50 Hz, on the project's 2-core machine): the
#: periodic steady state takes 5-10 ms; the result and its CSV row about 50 kB.
SECONDS_PER_POINT = 7e-3
BYTES_PER_POINT = 50e3

_FORMS = " (a range is LO:HI:N, e.g. 1:50:50; a list is 1,2,5)"


def _duration(seconds: float) -> str:
    for unit, scale in (("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if seconds >= 2 * scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def _bytes(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def estimate(points: float) -> str:
    """The estimated cost of ``points`` steady states, as text (``about 8.1 days and 5 TB``)."""
    return (
        f"about {_duration(points * SECONDS_PER_POINT)} and {_bytes(points * BYTES_PER_POINT)} "
        f"({SECONDS_PER_POINT * 1e3:g} ms and {BYTES_PER_POINT / 1e3:g} kB a point)"
    )


def check_points(points: float, what: str, limit: int = MAX_MAP_POINTS, **where: Any) -> None:
    """Refuse a map (or study) of more than ``limit`` points, with its estimated cost.

    Raises
    ------
    InputError
        Naming ``what`` (the options or keys that made the points), the count and the estimate.
    """
    if points > limit:
        raise InputError(
            f"{what}: {points:,.0f} points would take {estimate(points)}: refused before "
            f"starting (at most {limit:,} points; split the work or take fewer points)",
            **where,
        )


def _error(what: str, message: str, where: dict) -> InputError:
    return InputError(message if "key" in where else f"{what}: {message}", **where)


def _number(text: Any, what: str, q: Range, where: dict) -> float:
    if isinstance(text, bool):
        raise _error(what, f"expected a number{_FORMS}, got {text!r}", where)
    try:
        if isinstance(text, str) and ("_" in text or not text.isascii()):
            raise ValueError(text)  # float() reads '1_0' as 10 and '١٢' as 12
        v = float(text)
    except (TypeError, ValueError):
        raise _error(what, f"expected a number{_FORMS}, got {text!r}", where) from None
    if not (math.isfinite(v) and v > 0):
        raise _error(what, f"expected a positive number, got {text!r}", where)
    if not q.holds(v):
        name = "frequency" if q.unit == "Hz" else "amplitude"
        raise _error(
            what, f"{name} {v:g} {q.unit} is outside the plausible {q.text()} ({q.why})", where
        )
    return v


def one_value(text: Any, what: str, q: Range, **where: Any) -> float:
    """One plausible positive number (``simulate --frequency 15``); ``what`` names the option.

    ``where`` (``file=``, ``key=``) places the error in a file instead of on the command line.
    """
    return _number(text, what, q, where)


def grid_values(
    value: Any, what: str, q: Range, limit: int = MAX_MAP_POINTS, **where: Any
) -> np.ndarray:
    """``LO:HI:N``, a comma list (or, from a file, a list of numbers), or one number.

    Every value must be plausible (``q``); N is checked against ``limit`` before the values are
    made (so ``1:50:100000000`` costs nothing).

    Examples
    --------
    >>> grid_values("1:3:3", "--frequency", FREQUENCY_HZ)
    array([1., 2., 3.])
    >>> grid_values("0.5,1", "--amplitude", AMPLITUDE_MM)
    array([0.5, 1. ])
    """
    if isinstance(value, str) and ":" in value:
        parts = value.split(":")
        if len(parts) != 3:
            raise _error(what, f"expected LO:HI:N, got {value!r}", where)
        lo, hi = _number(parts[0], what, q, where), _number(parts[1], what, q, where)
        try:
            n = int(parts[2])
        except ValueError:
            raise _error(
                what, f"N in LO:HI:N must be a whole number, got {parts[2]!r}", where
            ) from None
        if n < 1 or (n > 1 and not hi > lo):
            raise _error(what, f"expected LO < HI and N ≥ 1 in LO:HI:N, got {value!r}", where)
        check_points(n, f"{what} {value}", limit, **where)
        return np.linspace(lo, hi, n)
    if isinstance(value, str):
        items = [v for v in value.split(",") if v.strip()] or [""]
    else:
        items = value if isinstance(value, list) else [value]
    check_points(len(items), what, limit, **where)
    return np.array([_number(v, what, q, where) for v in items], dtype=float)
