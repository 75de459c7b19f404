"""Exponents of the chamber laws as people write them: ``1,7/6``, ``2.5,6,6.5`` or ``auto``."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np

from ..errors import InputError

__all__ = ["format_exponent", "parse_exponents"]


def format_exponent(e: float) -> str:
    """``7/6`` for 1.1666…, ``2.5`` for 2.5, ``1`` for 1.0 (fractions up to twelfths)."""
    f = Fraction(e).limit_denominator(12)
    if abs(float(f) - e) < 1e-12 and f.denominator not in (1, 2):
        return f"{f.numerator}/{f.denominator}"
    return f"{e:.10g}"


def _term(e: float) -> str:
    return "offset" if e == 0 else ("V" if e == 1 else f"V^({format_exponent(e)})")


def parse_exponents(text: str) -> tuple[float, ...] | str:
    """Parse ``"1,7/6"`` (numbers or fractions, comma-separated) or ``"auto"``.

    Raises
    ------
    InputError
        If an item is not a number or fraction, is negative, or is repeated.
    """
    if text.strip().lower() == "auto":
        return "auto"
    out = []
    for item in text.split(","):
        item = item.strip()
        try:
            value = float(Fraction(item))
        except (ValueError, ZeroDivisionError):
            raise InputError(
                f"--exponents: '{item}' is not a number or fraction: expected e.g. "
                "'1,7/6' or 'auto'"
            ) from None
        out.append(value)
    return _check_exponents(out)


#: Largest exponent of a chamber law term accepted [-]: 100 cc^20 = 1e40 still fits a double.
MAX_EXPONENT = 20.0


def _check_exponents(exponents: Sequence[float]) -> tuple[float, ...]:
    exps = tuple(float(e) for e in exponents)
    if not exps:
        raise InputError("no exponents given: expected e.g. '1,7/6' or 'auto'")
    for e in exps:
        if not np.isfinite(e) or e < 0:
            raise InputError(f"exponent {e!r}: expected a finite number ≥ 0 (0 is an offset)")
        if e > MAX_EXPONENT:  # V^1000 overflows on any chamber's data; Eq. (16) stops at 6.5
            raise InputError(
                f"exponent {e!r}: expected at most {MAX_EXPONENT:g} (the paper's largest is 6.5; "
                "V^e of a larger e spans more orders of magnitude than a fit can use)"
            )
    if len(set(exps)) != len(exps):
        raise InputError(f"exponents {', '.join(map(format_exponent, exps))}: each only once")
    return exps
