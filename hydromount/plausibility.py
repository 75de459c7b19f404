"""Physical plausibility: the values a hydraulic engine mount and its bench tests can have.

A parameter file or bench file can be well-formed and still describe no mount: a density of
1e308 kg/m^3, a discharge coefficient of 2, a rubber of 1e308 N/mm.  Such a file is an
:class:`~hydromount.errors.InputError` naming the key (or the file and row) and the range, so it
cannot produce a silently wrong map.  The ranges are deliberately wide — a decade or more beyond
any mount in the literature — so that they reject impossible values, not unusual designs; they
are listed, with their reasons, in ``docs/formats.md`` ("Plausible values").

:func:`check_params` runs at the end of :meth:`hydromount.params.MountParams.from_dict`;
:func:`check_compliance`, :func:`check_track` and :func:`check_rubber` at the start of the bench
fits; :func:`check_static_state` after the static equilibrium.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from . import laws
from .components import sections
from .errors import InputError, RangeWarning

if TYPE_CHECKING:  # pragma: no cover
    from .params import MountParams

__all__ = [
    "RANGES",
    "Range",
    "check_compliance",
    "check_params",
    "check_record",
    "check_rubber",
    "check_static_state",
    "check_sweep",
    "check_track",
]


@dataclass(frozen=True)
class Range:
    """A closed (or, with ``lo_open``, half-open) range in a key's stored unit, and why."""

    lo: float
    hi: float
    unit: str
    why: str
    lo_open: bool = False

    def holds(self, value: float) -> bool:
        above = value > self.lo if self.lo_open else value >= self.lo
        return math.isfinite(value) and above and value <= self.hi

    def text(self) -> str:
        return f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}] {self.unit}".strip()


#: Plausible ranges by the name of the quantity (docs/formats.md, "Plausible values").
RANGES = {
    "density": Range(500.0, 2500.0, "kg/m^3",
                     "the liquids a mount is filled with: water-glycol 1000-1100, silicone and "
                     "mineral oils 760-980; no liquid at room temperature is outside"),
    "track_length": Range(0.05, 500.0, "cm",
                          "from a 0.5 mm orifice plate to a 5 m coiled track (Table 1: 5.0 and "
                          "16.1 cm)"),
    "track_area": Range(1e-4, 100.0, "cm^2",
                        "from 1 mm^2 to twice a typical piston area (Table 1: 0.27 cm^2)"),
    "piston_area": Range(1e-4, 0.1, "m^2",
                         "1 cm^2 to 1000 cm^2 (the paper's A_p is 50.3 cm^2)"),
    "discharge_coefficient": Range(0.0, 1.0, "",
                                   "the ratio of the actual to the ideal flow (Eq. 17) cannot "
                                   "exceed 1", lo_open=True),
    "rubber_stiffness": Range(1.0, 1e8, "N/m",
                              "engine mounts are 1e5-1e6 N/m (the paper: 2e5); 1e8 N/m is a "
                              "steel block; below 1 N/m it holds no load"),
    "rubber_damping": Range(0.0, 1e6, "N s/m",
                            "rubber b_r is 10-1000 N s/m; 1e6 would lock the mount"),
    "exponent": Range(0.0, 20.0, "", "Eqs. 15-16 use 1 to 6.5; V^e beyond 20 overflows soon"),
    "trapped_air": Range(1e-6, 1e3, "cc",
                         "a bubble (the paper's 0.025 cc), not a litre, nor a picolitre"),
    "chamber_volume": Range(0.0, 1e5, "cc",
                            "a chamber holds 10-500 cc; 100 litres is no mount"),
    "preload": Range(-1e5, 1e5, "N",
                     "a car's mount carries 0.5-5 kN (the paper: -1200 N); 100 kN is ten "
                     "tonnes on one mount"),
    "p_atm": Range(30.0, 120.0, "kPa",
                   "the barometer from 9000 m altitude (31 kPa) to the highest sea-level "
                   "record (108.5 kPa)"),
    "gauge_pressure": Range(-101.325, 1e4, "kPa",
                            "down to vacuum, up to 10 MPa; mount chambers see < 1 MPa"),
    "static_pressure": Range(0.0, 1e4, "kPa", "absolute; up to 10 MPa, mount chambers see < 1 MPa",
                             lo_open=True),
    "time": Range(-1e6, 1e6, "s", "a record's clock: under twelve days either side of zero"),
    "stroke": Range(-1.0, 1.0, "m", "a mount's stroke is a few mm, a rig's at most 100 mm"),
    "record_pressure": Range(-100.0, 1e4, "kPa",
                             "p1 is absolute: above vacuum (less a sensor's noise), below 10 MPa"),
    "test_frequency": Range(0.0, 1e4, "Hz", "a mount is tested from 0.1 Hz to a few hundred Hz",
                            lo_open=True),
    "test_amplitude": Range(0.0, 0.1, "m", "a stroke of 0.01-5 mm; 100 mm is no mount test",
                            lo_open=True),
    "dynamic_stiffness": Range(1.0, 1e9, "N/m",
                               "a mount's |K| is 1e5-1e7 N/m; 1e9 is a steel column, 1 a hair"),
    "phase": Range(-360.0, 360.0, "deg", "a phase lies within one turn either way"),
    "force": Range(-1e6, 1e6, "N", "a mount transmits a few kN; 1 MN is a press"),
    "pressure_drop": Range(-1e4, 1e4, "kPa", "a track's Δp is < 1 MPa either way"),
    "flow": Range(-1e4, 1e4, "lpm", "a track's flow is < 100 lpm"),
    "tube_diameter": Range(0.01, 100.0, "cm", "a sight-glass tube (the paper: 1.0 and 3.0 cm)"),
}  # fmt: skip


def _check(
    value: float, name: str, where: dict[str, Any], what: str, scale: float = 1.0, si: str = ""
):
    """Raise an InputError if ``value`` (SI; ``scale`` turns it into the range's unit) is out."""
    r = RANGES[name]
    v = value * scale
    if not r.holds(v):
        if math.isfinite(v):
            shown = f"{v:.6g} {r.unit}".strip()
        elif math.isfinite(value):
            shown = f"{value:.6g} {si or 'in SI units'}"
        else:
            shown = f"{value} (the value overflowed: beyond ±1.8e308 in SI units)"
        raise InputError(f"{what} = {shown} is not plausible; expected {r.text()}: {r.why}",
                         **where)  # fmt: skip


# --------------------------------------------------------------------------- parameter file
def check_params(params: MountParams, file: str | None = None) -> None:
    """Check a parameter set against :data:`RANGES` and the chamber laws' shape.

    Raises
    ------
    InputError
        Naming the file and the dotted key of the first implausible value.
    """

    def at(key: str) -> dict[str, Any]:
        return {"file": file, "key": key}

    _check(params.fluid.density_kg_m3, "density", at("fluid.density_kg_m3"), "ρ")
    for name, ch in (("upper_chamber", params.upper_chamber), ("lower_chamber",
                                                               params.lower_chamber)):  # fmt: skip
        for v in ch.volume_range_cc:
            _check(v, "chamber_volume", at(f"{name}.volume_range_cc"), "a bound")
        for i, e in enumerate(ch.exponents):
            _check(e, "exponent", at(f"{name}.exponents.{i}"), "e")
        _check_law(ch, name, file)
    air = params.upper_chamber.trapped_air_cc
    if air is not None:
        _check(air, "trapped_air", at("upper_chamber.trapped_air_cc"), "V̄_air")
    for i, path in enumerate(params.track):
        key = f"track.paths.{i}"
        _check(path.length_cm, "track_length", at(f"{key}.length_cm"), "l")
        _check(path.area_cm2, "track_area", at(f"{key}.area_cm2"), "A")
        if path.discharge_coefficient is not None:
            _check(path.discharge_coefficient, "discharge_coefficient",
                   at(f"{key}.discharge_coefficient"), "C_du")  # fmt: skip
    rub = params.rubber
    _check(rub.piston_area_m2, "piston_area", at("rubber.piston_area_m2"), "A_p")
    for k in np.atleast_1d(rub.stiffness_N_m):
        _check(float(k), "rubber_stiffness", at("rubber.stiffness_N_m"), "k_r")
    for b in np.atleast_1d(rub.damping_N_s_m):
        _check(float(b), "rubber_damping", at("rubber.damping_N_s_m"), "b_r")
    if rub.static_stiffness_N_m is not None:
        _check(rub.static_stiffness_N_m, "rubber_stiffness", at("rubber.static_stiffness_N_m"),
               "k̄_r")  # fmt: skip
    _check(params.operating.preload_N, "preload", at("operating.preload_N"), "F̄")
    _check(params.operating.p_atm_kPa, "p_atm", at("operating.p_atm_kPa"), "p_atm")
    over = params.equilibrium
    if over.V1_cc is not None and not over.V1_cc >= 0.0:
        raise InputError(
            f"{over.V1_cc!r} is out of range: expected ≥ 0 (V̄1 is a volume of liquid in the "
            "upper chamber; Eq. 15 is defined for V1 ≥ 0)",
            **at("equilibrium.V1_cc"),
        )
    for key in ("V1_cc", "V2_cc"):
        v = getattr(over, key)
        if v is not None:
            _check(v, "chamber_volume", at(f"equilibrium.{key}"), key[:2])
    if over.p_kPa is not None:
        _check(over.p_kPa, "static_pressure", at("equilibrium.p_kPa"), "p̄")
    for section in sections():  # the components' own sections, as they declare them
        values = params.section(section.path)
        if values is None:
            continue
        for f, v in section.implausible(values):
            items = list(enumerate(v)) if f.is_list else [(None, v)]
            i, bad = next((i, x) for i, x in items if not f.holds([x] if f.is_list else x))
            shown = f"{bad:.6g} {f.unit}".strip()
            what = f.symbol if i is None else f"{f.symbol}[{i}]"
            message = f"{what} = {shown} is not plausible; expected {f.plausible_text()}"
            key = f"{section.table}.{f.key}" + ("" if i is None else f".{i}")
            raise InputError(f"{message}: {f.why}", **at(key))


def _check_law(ch: Any, name: str, file: str | None) -> None:
    """A chamber's pressure must rise with its volume: p − p_atm > 0 and dp/dV > 0 at the top
    of the fitted range (Eqs. 15–16; a law that is never positive has no static state)."""
    hi = ch.volume_range_m3[1]
    with np.errstate(over="ignore", invalid="ignore"):  # a coefficient of 1e308: said below
        gauge, slope = float(ch.gauge_pa(hi)), float(ch.slope(hi))
    law = " ".join(f"{c:+g} V^{e:g}" for e, c in zip(ch.exponents, ch.coefficients_kPa,
                                                      strict=True))  # fmt: skip
    if not (math.isfinite(gauge) and math.isfinite(slope)):
        raise InputError(f"the law p − p_atm = {law} [kPa, V in cc] is not finite at the top of "
                         f"its range, V = {ch.volume_range_cc[1]:g} cc",
                         file=file, key=f"{name}.coefficients_kPa")  # fmt: skip
    if not (gauge > 0.0 and slope > 0.0):
        raise InputError(
            f"the law p − p_atm = {law} [kPa, V in cc] gives {gauge / laws.KPA_PA:.4g} kPa with "
            f"slope {slope * laws.CC_M3 / laws.KPA_PA:.4g} kPa/cc at the top of its fitted range "
            f"(V = {ch.volume_range_cc[1]:g} cc): a chamber's pressure rises as it fills, so "
            "both must be positive (check the coefficients' signs)",
            file=file,
            key=f"{name}.coefficients_kPa",
        )


# --------------------------------------------------------------------------- the static state
def check_static_state(params: MountParams, V1_m3: float, V2_m3: float, given: Sequence[str]):
    """The static state against the chambers' fitted ranges (after the equilibrium).

    Inside: nothing.  Outside by up to the range's own width: a :class:`RangeWarning` naming
    both numbers (the laws are extrapolated).  Farther: an :class:`InputError` — the laws are
    then evaluated where no data exist, and every result would be a guess.
    """
    for label, v, ch, key, override in (
        ("V̄1", V1_m3, params.upper_chamber, "upper_chamber.volume_range_cc", "V1_cc"),
        ("V̄2", V2_m3, params.lower_chamber, "lower_chamber.volume_range_cc", "V2_cc"),
    ):
        lo, hi = ch.volume_range_cc
        vcc = v / laws.CC_M3
        if lo <= vcc <= hi:
            continue
        cause = "equilibrium.p_kPa" if "p_kPa" in given else "operating.preload_N"
        if override in given:
            cause = f"equilibrium.{override}"
        text = (
            f"the static state {label} = {vcc:.4g} cc is outside the range the law was fitted on, "
            f"{lo:g}..{hi:g} cc ({key}; set by {cause} = "
            f"{_value_of(params, cause):g})"
        )
        if vcc < lo - (hi - lo) or vcc > hi + (hi - lo):
            raise InputError(text + ": more than the range's width away; no result would mean "
                             "anything", key=cause, file=params.file)  # fmt: skip
        warnings.warn(text, RangeWarning, stacklevel=3)


def _value_of(params: MountParams, key: str) -> float:
    section, name = key.split(".")
    return float(getattr(getattr(params, section), name))


# --------------------------------------------------------------------------- bench files
def _rows(values: np.ndarray, lines: np.ndarray, name: str, file: str, what: str,
          scale: float = 1.0) -> None:  # fmt: skip
    """Every value of a bench file's column within RANGES[name], else an error naming the row."""
    r = RANGES[name]
    for v, line in zip(np.asarray(values, float), np.asarray(lines), strict=True):
        if not r.holds(v * scale):
            _check(float(v), name, {"file": file, "row": int(line)}, what, scale)


def check_record(t: np.ndarray, x: np.ndarray, F_T: np.ndarray, file: str,
                 p1: np.ndarray | None = None, frequency_hz: float | None = None,
                 amplitude_m: float | None = None) -> None:  # fmt: skip
    """A time history's x [m], F_T [N] and p1 [Pa] within what a mount and its rig can do (a
    corrupt cell of 1e308 mm is refused, not left to overflow in the scores); names the t."""
    if frequency_hz is not None:
        _check(frequency_hz, "test_frequency", {"file": file}, "metadata 'frequency'")
    if amplitude_m:  # (0: not given)
        _check(amplitude_m, "test_amplitude", {"file": file}, "metadata 'amplitude'", si="m")
    series = [(t, "time", "t", 1.0), (x, "stroke", "x", 1.0), (F_T, "force", "F_T", 1.0)]
    if p1 is not None:
        series.append((np.asarray(p1, float), "record_pressure", "p1", 1 / laws.KPA_PA))
    for values, name, what, scale in series:
        r = RANGES[name]
        v = np.asarray(values) * scale
        bad = np.flatnonzero(~((v >= r.lo) & (v <= r.hi)))
        if bad.size:
            i = int(bad[0])
            what_at = f"{what} at t = {float(t[i]):.6g} s ({bad.size} such samples)"
            _check(float(values[i]), name, {"file": file, "column": what}, what_at, scale)


def check_sweep(values: dict, lines: np.ndarray, file: str) -> None:
    """A sweep's rows (SI): plausible frequency, amplitude, |K| and φ_K; names the row."""
    _rows(values["frequency"], lines, "test_frequency", file, "f")
    _rows(values["amplitude"], lines, "test_amplitude", file, "X")
    _rows(np.abs(values["K"]), lines, "dynamic_stiffness", file, "|K|")
    _rows(values["phi_K"], lines, "phase", file, "φ_K", 180.0 / math.pi)


def check_compliance(data: Any) -> None:
    """A compliance test (:class:`~hydromount.datasets.compliance.ComplianceData`): finite,
    plausible pressures and volumes, a plausible tube diameter."""
    file = str(data.path)
    _rows(data.gauge_pa, data.lines, "gauge_pressure", file, "p − p_atm", 1 / laws.KPA_PA)
    _rows(np.abs(data.volume_m3), data.lines, "chamber_volume", file, "|V|", 1 / laws.CC_M3)
    d = getattr(data, "tube_diameter_m", None)
    if d is not None:
        _check(d, "tube_diameter", {"file": file}, "metadata 'tube_diameter'", 100.0)


def check_track(data: Any) -> None:
    """A steady-flow test (:class:`~hydromount.datasets.track.TrackData`): plausible track
    length, area and fluid density (metadata), finite, plausible q and Δp."""
    file = str(data.source)
    where = {"file": file}
    _check(data.length_m, "track_length", where, "metadata 'length'", 100.0, "m")
    _check(data.area_m2, "track_area", where, "metadata 'area'", 1e4, "m^2")
    _check(data.density_kg_m3, "density", where, "metadata 'density'")
    _rows(data.q_m3_s, data.lines, "flow", file, "q", 1 / laws.LPM_M3_S)
    _rows(data.dp_pa, data.lines, "pressure_drop", file, "Δp", 1 / laws.KPA_PA)


def check_rubber(data: Any) -> None:
    """A rubber test (:class:`~hydromount.datasets.rubber.RubberData`): plausible k_r, b_r and
    piston area."""
    file = str(data.source)
    _rows(data.frequency_hz, data.lines, "test_frequency", file, "f")
    _rows(data.stiffness_N_m, data.lines, "rubber_stiffness", file, "k_r")
    _rows(data.damping_N_s_m, data.lines, "rubber_damping", file, "b_r")
    if data.piston_area_m2 is not None:
        _check(data.piston_area_m2, "piston_area", {"file": file}, "metadata 'piston_area'")
