"""Unit conversion at the file boundary, with one pint registry for the process.

Numbers inside hydromount are plain SI floats; pint is used only here, to read a unit written in
a CSV header or a metadata value and to give the factor (and offset) to SI.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pint

__all__ = ["UnitProblem", "parse_quantity", "pressure_reference", "registry", "to_si"]

#: What each quantity is converted to inside hydromount, and how to say it in an error.
SI_UNITS = {
    "pressure": ("Pa", "a pressure (kPa, Pa, psi, bar, ...)"),
    "volume": ("m**3", "a volume (cc, ml, m^3, in^3, ...)"),
    "flow": ("m**3/s", "a volume flow rate (lpm, gpm, m^3/s, ...)"),
    "length": ("m", "a length (mm, cm, m, in, ...)"),
    "area": ("m**2", "an area (cm^2, mm^2, m^2, ...)"),
    "density": ("kg/m**3", "a density (kg/m^3, g/cm^3, ...)"),
    "time": ("s", "a time (s, ms, ...)"),
    "frequency": ("Hz", "a frequency (Hz, rad/s, rpm, ...)"),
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
            "cm**3": 1e-6,
            "mm**3": 1e-9,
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


#: Spellings a lab writes for the units above, by lower-case text: only those that cannot mean
#: another unit (``mpa`` could be MPa or mPa, ``mbar`` mbar or Mbar: those stay case-sensitive).
_ALIASES: dict[tuple[str, str], str] = {
    **{
        ("pressure", a): u
        for a, u in {"pa": "Pa", "kpa": "kPa", "bar": "bar", "psi": "psi"}.items()
    },
    **{
        ("flow", a): u
        for a, u in {"lpm": "lpm", "gpm": "gpm", "l/min": "l/min", "ccm": "ccm"}.items()
    },
    **{
        ("volume", a): u
        for a, u in {
            "cc": "cc",
            "ml": "ml",
            "l": "l",
            "cm**3": "cm**3",
            "in**3": "in**3",
            "mm**3": "mm**3",
            "m**3": "m**3",
        }.items()
    },
    **{("length", a): u for a, u in {"mm": "mm", "cm": "cm", "in": "in"}.items()},
    **{("area", a): u for a, u in {"mm**2": "mm**2", "cm**2": "cm**2", "m**2": "m**2"}.items()},
    ("frequency", "hz"): "Hz",
    **{("force", a): u for a, u in {"n": "N", "kn": "kN", "lbf": "lbf"}.items()},
    **{("stiffness", a): u for a, u in {"n/mm": "N/mm", "n/m": "N/m", "kn/m": "kN/m"}.items()},
    ("angle", "deg"): "deg",
    ("angle", "rad"): "rad",
    # pint's 'mil' is the angular mil (2π/6400 rad); as a length a lab means a thousandth inch
    **{("length", a): "thou" for a in ("mil", "mils")},
    **{("temperature", a): "degC" for a in ("degc", "c", "celsius")},
}

#: A pressure unit's gauge or absolute mark: ``psig``, ``barg``, ``kPa(g)``, ``kPa g``, ``psia``,
#: ``bar(a)``, ``kPa abs``.  Only after one of these units, so that no other unit loses a letter.
_REFERENCE = re.compile(
    r"^(?P<unit>pa|kpa|mpa|bar|mbar|psi)\s*(?:(?P<g>g|\(g\)|gauge|\(gauge\))|"
    r"(?P<a>a|\(a\)|abs|\(abs\)|absolute|\(absolute\)))$",
    re.IGNORECASE,
)
#: ``cm3`` → ``cm**3``: a 2 or 3 that ends a unit's letters (not the 2 of ``cmH2O``).
_POWER = re.compile(r"(?<=[a-zA-Z])([23])(?![0-9.a-zA-Z])")


def pressure_reference(unit: str) -> tuple[str, str | None]:
    """Split a gauge or absolute mark off a pressure unit.

    >>> pressure_reference("psig"), pressure_reference("kPa(a)"), pressure_reference("bar")
    (('psi', 'gauge'), ('kPa', 'absolute'), ('bar', None))
    """
    m = _REFERENCE.match(unit.strip())
    if m is None:
        return unit.strip(), None
    return m.group("unit"), "gauge" if m.group("g") else "absolute"


def _clean(unit: str) -> str:
    text = (
        unit.strip().replace("^", "**").replace("³", "**3").replace("²", "**2").replace("°", "deg")
    )
    return _POWER.sub(r"**\1", text) if "**" not in text else text  # cm3 -> cm**3


@lru_cache(maxsize=256)
def _factor(unit: str, quantity: str) -> tuple[float, float]:
    """(scale, offset) with SI = scale * value + offset."""
    target, what = SI_UNITS[quantity]
    text = _clean(pressure_reference(unit)[0] if quantity == "pressure" else unit)
    if (quantity, text) not in _COMMON:
        text = _ALIASES.get((quantity, text.lower()), text)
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
    # pint treats the radian as 1, so an angle could hide in any unit (rad*l/min as a flow) and
    # any plain number pass for an angle (%, 1): count the unit's radians, as a dimension.
    radians = ureg.get_root_units(u)[1]._units.get("radian", 0)
    if quantity == "angle" and radians != 1:
        raise UnitProblem(f"unit '{unit}' is not {what}: an angle's unit is deg, rad or turn")
    turns = 1.0
    if quantity == "frequency" and radians == 1:  # rad/s or rpm: ω / 2π is the frequency
        u, turns = u / ureg.radian, 2 * np.pi
    elif quantity != "angle" and radians != 0:
        raise UnitProblem(f"unit '{unit}' is not {what}: it holds an angle (rad, deg, rev)")
    try:
        zero = ureg.Quantity(0.0, u).to(target).magnitude
        one = ureg.Quantity(1.0, u).to(target).magnitude
    except pint.errors.DimensionalityError:
        raise UnitProblem(f"unit '{unit}' is not {what}") from None
    return float(one - zero) / turns, float(zero) / turns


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
    figure = parts[0]
    if "," in figure and "." not in figure:
        figure = figure.replace(",", ".")  # a decimal comma: '98,7 kPa'
    try:
        if "_" in figure or not figure.isascii():  # float() reads '1_0' as 10, '١٢' as 12
            raise ValueError(figure)
        number = float(figure)
    except ValueError:
        raise UnitProblem(
            f"expected a number with a unit ({SI_UNITS[quantity][1]}), got '{text}'"
        ) from None
    if not np.isfinite(number):
        raise UnitProblem(f"expected a finite number, got '{text}'")
    unit = parts[1] if len(parts) > 1 else default_unit
    if unit is None:
        raise UnitProblem(f"'{text}' has no unit: expected {SI_UNITS[quantity][1]}")
    value = to_si(number, unit, quantity)
    if not np.isfinite(value) or (value != 0 and abs(value) < 1e-300):
        raise UnitProblem(f"'{text}' is out of range once converted to SI units")
    return value
