"""Free parameters of a dynamic fit: dotted names, lmfit-safe identifiers, units, bounds, noise.

A free parameter is addressed by its dotted path in the parameter file
(``upper_chamber.trapped_air_cc``, ``rubber.damping_N_s_m``, ``track.paths.0.length_cm``);
lmfit wants identifiers, so each dotted name maps one-to-one to ``upper_chamber__trapped_air_cc``
(dots → double underscores).  Default bounds follow from what the key holds: volumes, lengths,
areas, densities and exponents are positive, stiffness, damping and resistances non-negative;
polynomial coefficients, the preload and the equilibrium overrides are unbounded.  A key of a
component's own section (``decoupler.*``, ``upper_chamber.gas.*``) has the bounds and unit its
component declares (:class:`hydromount.components.section.Field`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence

from ...components import sections
from ...errors import InputError
from ...params import MountParams

__all__ = [
    "TABLE_SCALES",
    "default_bounds",
    "free_names",
    "lmfit_name",
    "parse_bounds",
    "parse_noise",
    "scale_of",
    "start_value",
    "unit_of",
    "validate_free",
    "with_free",
]

#: Keys whose values must stay strictly positive (the parameter file rejects 0).
_POSITIVE = ("trapped_air_cc", "length_cm", "area_cm2", "density_kg_m3", "piston_area_m2",
             "exponents", "p_atm_kPa", "stiffness_scale", "damping_scale")  # fmt: skip
#: One factor on a whole tabulated rubber curve k_r(f) or b_r(f): the names a tabulated rubber
#: is freed by (its table entries are not free one by one).
TABLE_SCALES = {"rubber.stiffness_scale": "stiffness_N_m", "rubber.damping_scale": "damping_N_s_m"}
#: Entries that describe a fitted law, its data or its uncertainty, not parameters to free
#: (a key containing one of these words).
_NOT_FREE = ("exponents", "volume_range_cc", "flow_range_lpm", "stderr", "covariance")
_RUBBER_TABLE = ("frequency_Hz", "stiffness_N_m", "damping_N_s_m")
#: Keys whose values must not be negative.
_NON_NEGATIVE = ("stiffness_N_m", "damping_N_s_m", "k_kPa_per_lpm2", "linear_kPa_per_lpm",
                 "k_kPa_per_lpm_n", "exponent", "discharge_coefficient", "volume_range_cc",
                 "flow_range_lpm", "stderr")  # fmt: skip
#: A strictly positive quantity may go down to this fraction of its start value.
POSITIVE_FLOOR = 1e-3

#: Unit of a key suffix, for tables.
_UNITS = (
    ("_kPa_per_lpm2", "kPa/lpm^2"), ("_kPa_per_lpm_n", "kPa/lpm^n"),
    ("_kPa_per_lpm", "kPa/lpm"), ("_kg_m3", "kg/m^3"), ("_N_s_m", "N s/m"), ("_N_m", "N/m"),
    ("_cm2", "cm^2"), ("_m2", "m^2"), ("_cm", "cm"), ("_cc", "cc"), ("_lpm", "lpm"),
    ("_kPa", "kPa"), ("_Hz", "Hz"), ("_N", "N"), ("_mm", "mm"), ("_g", "g"), ("_ms", "ms"),
    ("_s", "s"),
)  # fmt: skip


def _declared(dotted: str):
    """The declared field of a key in a component's own section (an item of a list key by
    its index), or None."""
    parts = dotted.split(".")
    if len(parts) > 1 and parts[-1].isdigit():
        parts = parts[:-1]
    head, key = ".".join(parts[:-1]), parts[-1]
    for sec in sections():
        if head == sec.table and key in sec.keys:
            return sec.field(key)
    return None


def lmfit_name(dotted: str) -> str:
    """The lmfit parameter name of a dotted path: ``track.paths.0.length_cm`` →
    ``track__paths__0__length_cm``.

    >>> lmfit_name("upper_chamber.trapped_air_cc")
    'upper_chamber__trapped_air_cc'
    """
    ident = dotted.replace(".", "__")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", ident):
        raise InputError("cannot be used as a fit parameter name", key=dotted)
    return ident


def _key(dotted: str) -> str:
    """The last non-index part of a dotted path (``coefficients_kPa`` of ``...kPa.1``)."""
    parts = [p for p in dotted.split(".") if not p.isdigit()]
    return parts[-1] if parts else dotted


def unit_of(dotted: str) -> str:
    """The unit a dotted key carries in its suffix (``-`` for none).

    >>> unit_of("rubber.damping_N_s_m"), unit_of("upper_chamber.coefficients_kPa.1")
    ('N s/m', 'kPa/cc^e')
    """
    declared = _declared(dotted)
    if declared is not None:
        return declared.unit or "-"
    key = _key(dotted)
    if key == "coefficients_kPa":
        return "kPa/cc^e"
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return unit
    return "-"


#: Scale of a parameter that starts at 0 (its finite-difference steps are 1e-3 of it).
_ZERO_START_SCALE = {"damping_N_s_m": 100.0, "stiffness_N_m": 1e5, "linear_kPa_per_lpm": 0.1,
                     "preload_N": 100.0, "coefficients_kPa": 1.0, "gap_mm": 0.1,
                     "bunsen_coefficient": 0.02, "vapour_pressure_kPa": 7.4}  # fmt: skip


def scale_of(dotted: str, start: float, bounds: tuple[float, float]) -> float:
    """The scale of a free parameter: |start|, else a typical magnitude of its key, else
    a tenth of a finite bound range, else 1."""
    if start != 0:
        return abs(start)
    key = _key(dotted)
    if key in _ZERO_START_SCALE:
        return _ZERO_START_SCALE[key]
    lo, hi = bounds
    return (hi - lo) / 10.0 if math.isfinite(hi - lo) else 1.0


def default_bounds(dotted: str, start: float) -> tuple[float, float]:
    """Default (low, high) of a free parameter (module docstring); ``-inf``/``inf`` if open."""
    declared = _declared(dotted)
    if declared is not None:
        if declared.fit == "positive":
            return (POSITIVE_FLOOR * start if start > 0 else 0.0, math.inf)
        return (0.0, math.inf) if declared.fit == "non-negative" else (-math.inf, math.inf)
    key = _key(dotted)
    if key in _POSITIVE:
        return (POSITIVE_FLOOR * start if start > 0 else 0.0, math.inf)
    if key in _NON_NEGATIVE:
        return (0.0, math.inf)
    return (-math.inf, math.inf)


def _tabulated(params: MountParams) -> bool:
    return params.rubber.frequency_Hz is not None


def free_names(params: MountParams) -> list[str]:
    """The dotted names ``fit dynamic`` can free on this parameter set.

    Every numeric entry but exponents and data ranges; for a tabulated rubber, its two scale
    factors instead of its table entries.
    """
    tab = _tabulated(params)
    out = []
    for n in params.numeric_paths():
        parts = n.split(".")
        if any(word in p for p in parts for word in _NOT_FREE):
            continue
        if tab and parts[0] == "rubber" and parts[1] in _RUBBER_TABLE:
            continue
        out.append(n)
    return out + (list(TABLE_SCALES) if tab else [])


def start_value(params: MountParams, name: str) -> float:
    """A free name's start value (1 for a table's scale factor)."""
    return 1.0 if name in TABLE_SCALES else params.get(name)


def with_free(params: MountParams, values: Mapping[str, float]) -> MountParams:
    """``params`` with the free names' values (scale factors multiply their rubber table)."""
    rest = {k: v for k, v in values.items() if k not in TABLE_SCALES}
    p = params.with_values(rest) if rest else params
    scales = {TABLE_SCALES[k]: v for k, v in values.items() if k in TABLE_SCALES}
    if not scales:
        return p
    d = p.to_dict()
    for key, factor in scales.items():
        d["rubber"][key] = [float(v) * float(factor) for v in d["rubber"][key]]
    return MountParams.from_dict(d)


def _not_free(params: MountParams, name: str) -> InputError:
    parts = name.split(".")
    tab = _tabulated(params)
    if tab and parts[0] == "rubber" and len(parts) > 1 and parts[1] in _RUBBER_TABLE:
        n = len(params.rubber.frequency_Hz)
        hint = {"stiffness_N_m": "rubber.stiffness_scale", "damping_N_s_m": "rubber.damping_scale"}
        how = (
            f"free its scale factor '{hint[parts[1]]}' (multiplies the whole table)"
            if parts[1] in hint
            else "its frequencies are not fitted"
        )
        return InputError(f"is a table ({n} frequencies): {how}", key=name)
    if name in TABLE_SCALES:
        return InputError(
            f"the rubber is not a table: free 'rubber.{TABLE_SCALES[name]}' itself", key=name
        )
    why = "unknown parameter"
    if name in params.numeric_paths():
        why = "cannot be freed (an exponent, a data range or an uncertainty of a fitted law)"
    return InputError(f"{why}; valid names are: " + ", ".join(free_names(params)), key=name)


def validate_free(params: MountParams, free: Sequence[str]) -> list[str]:
    """Check the free names: ones that can be freed (else the error lists those), unique."""
    names = [n.strip() for n in free if n.strip()]
    if not names:
        raise InputError("no free parameter given (--free NAME[,NAME...])")
    seen: set[str] = set()
    can = set(free_names(params))
    for n in names:
        if n not in can:
            raise _not_free(params, n)
        if n in seen:
            raise InputError("given twice as a free parameter", key=n)
        seen.add(n)
        lmfit_name(n)
    return names


def _number(text: str, what: str, key: str | None = None) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"{what}: expected a number, got {text!r}", key=key) from None
    if math.isnan(v):
        raise InputError(f"{what}: expected a number, got {text!r}", key=key)
    return v


def parse_bounds(items: Sequence[str] | None) -> dict[str, tuple[float, float]]:
    """``["NAME=LO:HI", ...]`` → ``{NAME: (LO, HI)}``; an empty LO or HI is open.

    >>> parse_bounds(["rubber.damping_N_s_m=0:500", "upper_chamber.trapped_air_cc=0.001:"])
    {'rubber.damping_N_s_m': (0.0, 500.0), 'upper_chamber.trapped_air_cc': (0.001, inf)}
    """
    out: dict[str, tuple[float, float]] = {}
    for item in items or ():
        name, eq, rng = item.partition("=")
        lo_t, colon, hi_t = rng.partition(":")
        if not eq or not colon or not name.strip():
            raise InputError(f"--bounds: expected NAME=LO:HI, got {item!r}")
        name = name.strip()
        lo = _number(lo_t, "--bounds LO", name) if lo_t.strip() else -math.inf
        hi = _number(hi_t, "--bounds HI", name) if hi_t.strip() else math.inf
        if not lo < hi:
            raise InputError(f"--bounds: expected LO < HI, got {item!r}", key=name)
        out[name] = (lo, hi)
    return out


#: What --noise accepts: key → (unit written, factor to SI).  K is relative (percent).
NOISE_KEYS = {"F_T": ("N", 1.0), "p1": ("kPa", 1e3), "K": ("%", 1e-2),
              "phi_K": ("deg", math.pi / 180.0)}  # fmt: skip


def parse_noise(text: str | None) -> dict[str, float]:
    """``"F_T=2,p1=0.2"`` (N, kPa; also ``K=1`` %, ``phi_K=0.3`` deg) → SI ``{key: σ}``.

    >>> parse_noise("F_T=2,p1=0.2")
    {'F_T': 2.0, 'p1': 200.0}
    """
    out: dict[str, float] = {}
    for part in (text or "").split(","):
        if not part.strip():
            continue
        key, eq, val = part.partition("=")
        key = key.strip()
        if not eq or key not in NOISE_KEYS:
            raise InputError(
                f"--noise: expected KEY=VALUE with KEY one of {', '.join(NOISE_KEYS)} "
                f"(units {', '.join(u for u, _ in NOISE_KEYS.values())}), got {part!r}"
            )
        v = _number(val, f"--noise {key}")
        if not v > 0 or math.isinf(v):
            raise InputError(f"--noise {key}: expected a positive number, got {val!r}")
        out[key] = v * NOISE_KEYS[key][1]
    return out


def check_noise(noise: Mapping[str, float] | None) -> dict[str, float]:
    """Validate a library ``noise`` dict (SI: F_T [N], p1 [Pa], K [-] relative, phi_K [rad])."""
    out = {}
    for k, v in (noise or {}).items():
        if k not in NOISE_KEYS:
            raise InputError(f"noise: unknown key {k!r}; expected {', '.join(NOISE_KEYS)}")
        if not float(v) > 0 or math.isinf(float(v)):
            raise InputError(f"noise: {k} must be positive, got {v!r}")
        out[k] = float(v)
    return out
