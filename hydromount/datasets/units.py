"""Unit conversion at the file boundary, with one pint registry for the process.

Numbers inside hydromount are plain SI floats; pint is used only here, to read a unit written in
a CSV header or a metadata value and to give the factor (and offset) to SI.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pint

__all__ = ["UnitProblem", "parse_quantity", "registry", "to_si"]

#: What each quantity is converted to inside hydromount, and how to say it in an error.
SI_UNITS = {
    "pressure": ("Pa", "a pressure (kPa, Pa, psi, bar, ...)"),
    "volume": ("m**3", "a volume (cc, ml, m^3, in^3, ...)"),
    "flow": ("m**3/s", "a volume flow rate (lpm, gpm, m^3/s, ...)"),
    "length": ("m", "a length (mm, cm, m, in, ...)"),
    "area": ("m**2", "an area (cm^2, mm^2, m^2, ...)"),
    "density": ("kg/m**3", "a density (kg/m^3, g/cm^3, ...)"),
    "time": ("s", "a time (s, ms, ...)"),
    "frequency": ("Hz", "a frequency (Hz, ...)"),
    "force": ("N", "a force (N, kN, lbf, ...)"),
    "stiffness": ("N/m", "a stiffness (N/m, N/mm, ...)"),
    "damping": ("N*s/m", "a damping coefficient (N s/m, ...)"),
    "angle": ("rad", "an angle (deg, rad)"),
    "temperature": ("K", "a temperature (degC, K, degF)"),
    "dimensionless": ("", "a plain number"),
}


class UnitProblem(ValueError):
    """A unit that pint does not know or that is of the wrong dimension (message says which)."""


_LBF_N = 4.4482216152605  # pound-force [N] (pint's value: 0.45359237 kg × 9.80665 m/s²)
_INCH_M = 0.0254
_GALLON_M3 = 231 * _INCH_M**3  # US liquid gallon

#: (scale, offset) to SI of the units a lab writes most, so that a command reading only these
#: does not pay ~0.6 s for importing pint and building its registry.  Each entry equals pint's
#: conversion (tests/datasets/test_units_fast.py checks it); any other unit goes through pint.
_COMMON: dict[tuple[str, str], tuple[float, float]] = {
    **{
        ("pressure", u): (f, 0.0)
        for u, f in {
            "Pa": 1.0,
            "kPa": 1e3,
            "MPa": 1e6,
            "bar": 1e5,
            "mbar": 100.0,
            "psi": _LBF_N / _INCH_M**2,
        }.items()
    },
    **{
        ("flow", u): (f, 0.0)
        for u, f in {
            "lpm": 1e-3 / 60,
            "LPM": 1e-3 / 60,
            "l/min": 1e-3 / 60,
            "L/min": 1e-3 / 60,
            "gpm": _GALLON_M3 / 60,
            "GPM": _GALLON_M3 / 60,
            "ccm": 1e-6 / 60,
            "m**3/s": 1.0,
        }.items()
    },
    **{
        ("volume", u): (f, 0.0)
        for u, f in {
            "cc": 1e-6,
            "ml": 1e-6,
            "mL": 1e-6,
            "m**3": 1.0,
            "l": 1e-3,
            "L": 1e-3,
            "in**3": _INCH_M**3,
        }.items()
    },
    **{
        ("length", u): (f, 0.0)
        for u, f in {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "in": _INCH_M}.items()
    },
    **{("area", u): (f, 0.0) for u, f in {"m**2": 1.0, "cm**2": 1e-4, "mm**2": 1e-6}.items()},
    **{("density", u): (f, 0.0) for u, f in {"kg/m**3": 1.0, "g/cm**3": 1e3}.items()},
    **{("time", u): (f, 0.0) for u, f in {"s": 1.0, "ms": 1e-3}.items()},
    ("frequency", "Hz"): (1.0, 0.0),
    **{("force", u): (f, 0.0) for u, f in {"N": 1.0, "kN": 1e3}.items()},
    **{("stiffness", u): (f, 0.0) for u, f in {"N/m": 1.0, "N/mm": 1e3, "kN/m": 1e3}.items()},
    ("damping", "N*s/m"): (1.0, 0.0),
    ("angle", "rad"): (1.0, 0.0),
    ("angle", "deg"): (0.017453292519943295, 0.0),
    ("temperature", "degC"): (1.0, 273.15),
    ("temperature", "K"): (1.0, 0.0),
    ("dimensionless", ""): (1.0, 0.0),
}


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The process's single unit registry, with the lab's flow units added."""
    import pint

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    ureg.define("lpm = liter / minute = LPM")
    ureg.define("gpm = gallon / minute = GPM")
    ureg.define("ccm = cubic_centimeter / minute")
    return ureg


def _clean(unit: str) -> str:
    return (
        unit.strip().replace("^", "**").replace("³", "**3").replace("²", "**2").replace("°", "deg")
    )


@lru_cache(maxsize=256)
def _factor(unit: str, quantity: str) -> tuple[float, float]:
    """(scale, offset) with SI = scale * value + offset."""
    target, what = SI_UNITS[quantity]
    text = _clean(unit)
    if quantity == "temperature" and text in ("C", "degC", "celsius"):
        text = "degC"
    if (quantity, text) in _COMMON:
        return _COMMON[(quantity, text)]
    import pint

    ureg = registry()
    try:
        u = ureg.Unit(text) if text else ureg.Unit("")
    except (
        pint.errors.UndefinedUnitError,
        pint.errors.DefinitionSyntaxError,
        AttributeError,
        TypeError,
        ValueError,
        AssertionError,
    ) as exc:
        raise UnitProblem(f"unknown unit '{unit}': expected {what}") from exc
    try:
        zero = ureg.Quantity(0.0, u).to(target).magnitude
        one = ureg.Quantity(1.0, u).to(target).magnitude
    except pint.errors.DimensionalityError:
        raise UnitProblem(f"unit '{unit}' is not {what}") from None
    return float(one - zero), float(zero)


def to_si(values, unit: str, quantity: str):
    """Convert numbers in ``unit`` to the SI unit of ``quantity`` (see ``SI_UNITS``).

    Raises
    ------
    UnitProblem
        If the unit is unknown or of another dimension.
    """
    scale, offset = _factor(unit, quantity)
    return (
        np.asarray(values, dtype=float) * scale + offset
        if np.ndim(values)
        else (float(values) * scale + offset)
    )


def parse_quantity(text: str, quantity: str, default_unit: str | None = None) -> float:
    """Parse ``'10 mm'`` (number, then unit) into SI; a bare number takes ``default_unit``.

    Raises
    ------
    UnitProblem
        If the text is not a number followed by a unit of the right dimension.
    """
    parts = text.strip().split(None, 1)
    if not parts:
        raise UnitProblem(f"expected a number with a unit ({SI_UNITS[quantity][1]}), got nothing")
    try:
        number = float(parts[0])
    except ValueError:
        raise UnitProblem(
            f"expected a number with a unit ({SI_UNITS[quantity][1]}), got '{text}'"
        ) from None
    if not np.isfinite(number):
        raise UnitProblem(f"expected a finite number, got '{text}'")
    unit = parts[1] if len(parts) > 1 else default_unit
    if unit is None:
        raise UnitProblem(f"'{text}' has no unit: expected {SI_UNITS[quantity][1]}")
    return to_si(number, unit, quantity)
