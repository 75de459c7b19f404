"""The mount's parameter set as typed, validated objects (what a parameter file holds).

A parameter file (``schema = "hydromount/1"``, see ``docs/formats.md``) maps one-to-one onto
:class:`MountParams`; each section onto one small frozen dataclass.  Keys carry their unit as a
suffix; the objects keep those stored units and give SI through their methods and properties.

Every missing, misspelled or out-of-range key is an :class:`~hydromount.errors.InputError` that
names the dotted key (``track.paths.0.length_cm``) and, when known, the file.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import laws
from ._tables import Section, drop_none, listify
from .components import chambers
from .components import sections as component_sections
from .components.gas import PARAMS as GAS_SECTION
from .components.gas import GasParams
from .components.track import pressure_drop as track_pressure_drop
from .errors import InputError

__all__ = [
    "SCHEMA",
    "Chamber",
    "EquilibriumOverride",
    "Fluid",
    "MountParams",
    "Operating",
    "Rubber",
    "TrackPath",
]

SCHEMA = "hydromount/1"


# --------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class Fluid:
    """The working fluid.  ``density_kg_m3`` ρ [kg/m^3] (paper: 1059, glycol mixture)."""

    density_kg_m3: float = laws.GLYCOL_DENSITY_KG_M3

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "fluid") -> Fluid:
        s = Section(d, prefix, file)
        out = cls(density_kg_m3=s.number("density_kg_m3", lo=0.0, lo_open=True))
        s.done()
        return out

    def to_dict(self) -> dict:
        return {"density_kg_m3": self.density_kg_m3}


@dataclass(frozen=True)
class Chamber:
    """One chamber's p–V power series (Eqs. 15–16) and, for the upper one, the trapped air.

    Attributes
    ----------
    exponents : tuple of float
        Exponents e_k [-].
    coefficients_kPa : tuple of float
        Coefficients c_k of p − p_atm = Σ c_k V^e_k with p in kPa and V in cc [kPa/cc^e].
    volume_range_cc : (float, float)
        Volume range of the data the law was fitted on [cc].
    trapped_air_cc : float or None
        V̄_air of Eq. (26b) [cc]; upper chamber only.
    stderr_kPa : tuple of float or None
        Standard errors of the coefficients [kPa/cc^e].
    covariance_kPa2 : tuple of tuples or None
        Covariance matrix of the coefficients.
    """

    exponents: tuple[float, ...]
    coefficients_kPa: tuple[float, ...]
    volume_range_cc: tuple[float, float]
    trapped_air_cc: float | None = None
    stderr_kPa: tuple[float, ...] | None = None
    covariance_kPa2: tuple[tuple[float, ...], ...] | None = None
    gas: GasParams | None = None  # [upper_chamber.gas] (hydromount.components.gas)

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "chamber") -> Chamber:
        s = Section(d, prefix, file)
        exps = s.numbers("exponents")
        coefs = s.numbers("coefficients_kPa", length=len(exps))
        vr = s.numbers("volume_range_cc", length=2)
        if not vr[0] < vr[1]:
            raise s.error(
                "volume_range_cc", f"expected [low, high] with low < high, got {list(vr)}"
            )
        air = s.number("trapped_air_cc", required=False, lo=0.0, lo_open=True)
        se = s.numbers("stderr_kPa", required=False, length=len(exps))
        cov = s.raw("covariance_kPa2", required=False)
        if cov is not None:
            try:
                arr = np.asarray(cov, dtype=float)
            except (TypeError, ValueError):
                raise s.error("covariance_kPa2", "expected a square table of numbers") from None
            if arr.shape != (len(exps), len(exps)):
                raise s.error(
                    "covariance_kPa2", f"expected {len(exps)}×{len(exps)}, got {arr.shape}"
                )
            cov = tuple(tuple(float(x) for x in row) for row in arr)
        gas = s.raw("gas", required=False)
        gas = None if gas is None else GAS_SECTION.read(gas, file, f"{prefix}.gas")
        s.done()
        return cls(exps, coefs, (vr[0], vr[1]), air, se, cov, gas)

    def to_dict(self) -> dict:
        d = {
            "exponents": list(self.exponents),
            "coefficients_kPa": list(self.coefficients_kPa),
            "volume_range_cc": list(self.volume_range_cc),
            "trapped_air_cc": self.trapped_air_cc,
            "stderr_kPa": None if self.stderr_kPa is None else list(self.stderr_kPa),
            "covariance_kPa2": None
            if self.covariance_kPa2 is None
            else [list(r) for r in self.covariance_kPa2],
            "gas": None if self.gas is None else self.gas.to_dict(),
        }
        return drop_none(d)

    @property
    def volume_range_m3(self) -> tuple[float, float]:
        """The fitted data range [m^3]."""
        return (self.volume_range_cc[0] * laws.CC_M3, self.volume_range_cc[1] * laws.CC_M3)

    @property
    def trapped_air_m3(self) -> float | None:
        """V̄_air [m^3] or None."""
        return None if self.trapped_air_cc is None else self.trapped_air_cc * laws.CC_M3

    def gauge_pa(self, volume_m3: ArrayLike) -> NDArray[np.float64]:
        """p − p_atm at a volume increment, positive branch (Eqs. 15–16; the chambers
        component's law) [Pa]."""
        return chambers.chamber_pressure(volume_m3, self.exponents, self.coefficients_kPa)

    def slope(self, volume_m3: ArrayLike) -> NDArray[np.float64]:
        """dp/dV for V > 0 [Pa/m^3]."""
        return chambers.chamber_slope(volume_m3, self.exponents, self.coefficients_kPa)

    def compliance(self, volume_m3: ArrayLike) -> NDArray[np.float64]:
        """C(V) = dV/dp for V > 0 [m^3/Pa]."""
        return chambers.chamber_compliance(volume_m3, self.exponents, self.coefficients_kPa)

    def volume_m3(self, gauge_pa: ArrayLike, bracket_m3: tuple[float, float] | None = None):
        """V(p), the inverse law, searched on ``bracket_m3`` (default: the data range) [m^3]."""
        return chambers.chamber_volume(
            gauge_pa, self.exponents, self.coefficients_kPa, bracket_m3 or self.volume_range_m3
        )


_TRACK_KEYS = {
    "quadratic": ("k_kPa_per_lpm2",),
    "power": ("k_kPa_per_lpm_n", "exponent"),
    "linear-quadratic": ("linear_kPa_per_lpm", "k_kPa_per_lpm2"),
}


@dataclass(frozen=True)
class TrackPath:
    """One inertia-track path (Fig. 5, Table 1) and its steady-flow resistance law.

    Attributes
    ----------
    name : str
        Path name, e.g. ``N1``.
    length_cm, area_cm2 : float
        l_i [cm] and A_i [cm^2].
    law : str
        ``quadratic`` (Δp = k q|q|, Table 1), ``power`` (Δp = k |q|^n sign q) or
        ``linear-quadratic`` (Δp = a q + k q|q|).
    k_kPa_per_lpm2 : float or None
        k of the quadratic and linear-quadratic laws [kPa/lpm^2].
    linear_kPa_per_lpm : float or None
        a of the linear-quadratic law [kPa/lpm].
    k_kPa_per_lpm_n : float or None
        k of the power law [kPa/lpm^n].
    exponent : float or None
        n of the power law [-].
    discharge_coefficient : float or None
        C_du of Eq. (17) [-].
    k_stderr_kPa_per_lpm2 : float or None
        Standard error of k [kPa/lpm^2] (more uncertainties go into the provenance).
    flow_range_lpm : (float, float) or None
        |q| range of the data the law was fitted on [lpm].
    """

    name: str
    length_cm: float
    area_cm2: float
    law: str = "quadratic"
    k_kPa_per_lpm2: float | None = None
    linear_kPa_per_lpm: float | None = None
    k_kPa_per_lpm_n: float | None = None
    exponent: float | None = None
    discharge_coefficient: float | None = None
    k_stderr_kPa_per_lpm2: float | None = None
    flow_range_lpm: tuple[float, float] | None = None

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "track.paths.0") -> TrackPath:
        s = Section(d, prefix, file)
        name = s.text("name")
        length = s.number("length_cm", lo=0.0, lo_open=True)
        area = s.number("area_cm2", lo=0.0, lo_open=True)
        law = s.text("law", required=False, choices=tuple(_TRACK_KEYS)) or "quadratic"
        values = {}
        for key in _TRACK_KEYS[law]:
            values[key] = s.number(key, lo=0.0, lo_open=key.startswith("k_"))
        if law == "power" and not 1.0 <= values["exponent"] <= 3.0:
            raise s.error("exponent", f"{values['exponent']} is out of range: expected 1 ≤ n ≤ 3")
        cdu = s.number("discharge_coefficient", required=False, lo=0.0, lo_open=True)
        kse = s.number("k_stderr_kPa_per_lpm2", required=False, lo=0.0)
        fr = s.numbers("flow_range_lpm", required=False, length=2)
        s.done()
        return cls(
            name=name,
            length_cm=length,
            area_cm2=area,
            law=law,
            discharge_coefficient=cdu,
            k_stderr_kPa_per_lpm2=kse,
            flow_range_lpm=None if fr is None else (fr[0], fr[1]),
            **values,
        )

    def to_dict(self) -> dict:
        d = {
            "name": self.name,
            "length_cm": self.length_cm,
            "area_cm2": self.area_cm2,
            "law": self.law,
            "k_kPa_per_lpm2": self.k_kPa_per_lpm2,
            "linear_kPa_per_lpm": self.linear_kPa_per_lpm,
            "k_kPa_per_lpm_n": self.k_kPa_per_lpm_n,
            "exponent": self.exponent,
            "discharge_coefficient": self.discharge_coefficient,
            "k_stderr_kPa_per_lpm2": self.k_stderr_kPa_per_lpm2,
            "flow_range_lpm": None if self.flow_range_lpm is None else list(self.flow_range_lpm),
        }
        return drop_none(d)

    @property
    def length_m(self) -> float:
        return self.length_cm * laws.CM_M

    @property
    def area_m2(self) -> float:
        return self.area_cm2 * laws.CM2_M2

    def inertance(self, density_kg_m3: float) -> float:
        """I = ρ l / A (Eq. 21) [kg/m^4]."""
        return laws.inertance(density_kg_m3, self.length_m, self.area_m2)

    def law_si(self) -> tuple[float, float, float]:
        """Coefficients (a [Pa s/m^3], k [Pa (s/m^3)^n], n) of Δp = a q + k sign(q)|q|^n."""
        if self.law == "power":
            n = float(self.exponent)
            return 0.0, laws.k_kpa_lpm_to_si(self.k_kPa_per_lpm_n, n), n
        a = 0.0
        if self.law == "linear-quadratic":
            a = self.linear_kPa_per_lpm * laws.KPA_PA / laws.LPM_M3_S
        return a, laws.k_kpa_lpm_to_si(self.k_kPa_per_lpm2, 2.0), 2.0

    def pressure_drop(self, q_m3_s: ArrayLike) -> NDArray[np.float64]:
        """Steady-flow pressure drop Δp_f(q) [Pa] (Table 1; the track component's law)."""
        return track_pressure_drop(q_m3_s, *self.law_si())[0]


@dataclass(frozen=True)
class Rubber:
    """The top element (Voigt model, section 2.2): A_p, k_r(ω), b_r(ω).

    Either constants or a table over frequency (linear interpolation, held constant beyond
    the ends).  ``stiffness_N_m`` k_r [N/m], ``damping_N_s_m`` b_r [N s/m],
    ``piston_area_m2`` A_p [m^2], ``frequency_Hz`` the table's frequencies [Hz].
    ``static_stiffness_N_m`` (optional) is k̄_r of the static equilibrium (Eq. 9) [N/m]; without
    it the constant k_r, or the table's lowest-frequency entry, serves.  Setting it keeps the
    static state fixed while a dynamic fit moves k_r.
    """

    piston_area_m2: float
    stiffness_N_m: float | tuple[float, ...]
    damping_N_s_m: float | tuple[float, ...]
    frequency_Hz: tuple[float, ...] | None = None
    static_stiffness_N_m: float | None = None

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "rubber") -> Rubber:
        s = Section(d, prefix, file)
        area = s.number("piston_area_m2", lo=0.0, lo_open=True)
        static = s.number("static_stiffness_N_m", required=False, lo=0.0, lo_open=True)
        if s.has("frequency_Hz"):
            f = s.numbers("frequency_Hz")
            if any(b <= a for a, b in itertools.pairwise(f)):
                raise s.error("frequency_Hz", "expected strictly increasing frequencies")
            k = s.numbers("stiffness_N_m", length=len(f))
            b = s.numbers("damping_N_s_m", length=len(f))
            if min(k) < 0 or min(b) < 0:
                raise s.error("stiffness_N_m", "expected non-negative stiffness and damping")
            s.done()
            return cls(area, k, b, f, static)
        k = s.number("stiffness_N_m", lo=0.0)
        b = s.number("damping_N_s_m", lo=0.0)
        s.done()
        return cls(area, k, b, None, static)

    def to_dict(self) -> dict:
        return drop_none(
            {
                "piston_area_m2": self.piston_area_m2,
                "frequency_Hz": listify(self.frequency_Hz),
                "stiffness_N_m": listify(self.stiffness_N_m),
                "damping_N_s_m": listify(self.damping_N_s_m),
                "static_stiffness_N_m": self.static_stiffness_N_m,
            }
        )

    def stiffness(self, frequency_hz: ArrayLike) -> NDArray[np.float64]:
        """k_r at a frequency [N/m]."""
        if self.frequency_Hz is None:
            return np.full(np.shape(frequency_hz), float(self.stiffness_N_m))
        return np.interp(frequency_hz, self.frequency_Hz, self.stiffness_N_m)

    def damping(self, frequency_hz: ArrayLike) -> NDArray[np.float64]:
        """b_r at a frequency [N s/m]."""
        if self.frequency_Hz is None:
            return np.full(np.shape(frequency_hz), float(self.damping_N_s_m))
        return np.interp(frequency_hz, self.frequency_Hz, self.damping_N_s_m)

    def static_stiffness(self) -> float:
        """k̄_r of the static equilibrium: ``static_stiffness_N_m`` if given, else the constant
        k_r or the table's lowest-frequency entry [N/m]."""
        if self.static_stiffness_N_m is not None:
            return float(self.static_stiffness_N_m)
        if self.frequency_Hz is None:
            return float(self.stiffness_N_m)
        return float(self.stiffness_N_m[0])


@dataclass(frozen=True)
class Operating:
    """The test condition: static load F̄ (negative: compressive, the paper's −1200 N) [N] and
    the barometer p_atm [kPa]."""

    preload_N: float = -1200.0
    p_atm_kPa: float = laws.P_ATM_PA / laws.KPA_PA

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "operating") -> Operating:
        s = Section(d, prefix, file)
        out = cls(
            preload_N=s.number("preload_N"),
            p_atm_kPa=s.number("p_atm_kPa", lo=0.0, lo_open=True),
        )
        s.done()
        return out

    def to_dict(self) -> dict:
        return {"preload_N": self.preload_N, "p_atm_kPa": self.p_atm_kPa}

    @property
    def p_atm_pa(self) -> float:
        return self.p_atm_kPa * laws.KPA_PA


@dataclass(frozen=True)
class EquilibriumOverride:
    """Optional V̄1 [cc], V̄2 [cc], p̄ [kPa, absolute] that override the computed equilibrium."""

    V1_cc: float | None = None
    V2_cc: float | None = None
    p_kPa: float | None = None

    @classmethod
    def from_dict(
        cls, d: Any, file: str | None = None, prefix: str = "equilibrium"
    ) -> EquilibriumOverride:
        s = Section(d, prefix, file)
        out = cls(
            V1_cc=s.number("V1_cc", required=False),
            V2_cc=s.number("V2_cc", required=False, lo=0.0, lo_open=True),
            p_kPa=s.number("p_kPa", required=False, lo=0.0, lo_open=True),
        )
        s.done()
        return out

    def to_dict(self) -> dict:
        return drop_none({"V1_cc": self.V1_cc, "V2_cc": self.V2_cc, "p_kPa": self.p_kPa})

    @property
    def is_empty(self) -> bool:
        return self.V1_cc is None and self.V2_cc is None and self.p_kPa is None


# --------------------------------------------------------------------------- the whole set
def _top_sections():
    """The top-level parameter sections the components declare (``[decoupler]``, …)."""
    return [sec for sec in component_sections() if "." not in sec.path and sec.within is None]


def split_within(raw: Any, table: str) -> tuple[Any, dict[str, Any]]:
    """A base table (``rubber``) split into its own keys and those of the components'
    sections written in it (:attr:`~.components.section.ParamSection.within`, the Maxwell
    branches'): (the rest, {section path: its keys})."""
    out = {}
    for sec in component_sections():
        if sec.within == table:
            raw, own = sec.split(raw)
            if own is not None:
                out[sec.path] = own
    return raw, out


def _within(raw: Any, table: str, file: str | None) -> tuple[Any, list]:
    """:func:`split_within`, each section's keys read: (the rest, [(path, values)])."""
    raw, own = split_within(raw, table)
    by_path = {sec.path: sec for sec in component_sections()}
    return raw, [(path, by_path[path].read(keys, file)) for path, keys in own.items()]


@dataclass(frozen=True)
class MountParams:
    """A complete parameter set of the mount: what one parameter file holds.

    Build it with :meth:`from_dict` (validating) from a parsed TOML table; read and write files
    with :func:`hydromount.datasets.load_params` and :func:`hydromount.datasets.save_params`.
    """

    fluid: Fluid
    upper_chamber: Chamber
    lower_chamber: Chamber
    track: tuple[TrackPath, ...]
    rubber: Rubber
    operating: Operating = field(default_factory=Operating)
    equilibrium: EquilibriumOverride = field(default_factory=EquilibriumOverride)
    provenance: Mapping[str, Any] = field(default_factory=dict)
    name: str | None = None
    #: The components' own sections present in the file, as (path, values) pairs: those
    #: written in a base table first (``rubber.maxwell``), then the top-level ones, each in
    #: the components' order (``[decoupler]``: hydromount.components.decoupler).
    sections: tuple[tuple[str, Any], ...] = ()
    #: The file it was read from, for errors found later (e.g. by the equilibrium).
    file: str | None = field(default=None, compare=False, repr=False)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], file: str | None = None) -> MountParams:
        """Validate a parsed parameter file.

        Raises
        ------
        InputError
            Naming the dotted key (and the file) of the first missing, unknown or bad entry.
        """
        s = Section(d, "", file)
        schema = s.text("schema")
        if schema != SCHEMA:
            raise s.error("schema", f"{schema!r} is not supported: expected {SCHEMA!r}")
        name = s.text("name", required=False)
        fluid = Fluid.from_dict(s.raw("fluid"), file)
        upper = Chamber.from_dict(s.raw("upper_chamber"), file, "upper_chamber")
        if upper.trapped_air_cc is None:
            raise InputError("missing (required)", file=file, key="upper_chamber.trapped_air_cc")
        lower = Chamber.from_dict(s.raw("lower_chamber"), file, "lower_chamber")
        if lower.trapped_air_cc is not None:
            raise InputError(
                "trapped air is a property of the upper chamber only (Eq. 26b)",
                file=file,
                key="lower_chamber.trapped_air_cc",
            )
        if lower.gas is not None:
            raise InputError(
                "gas release is modelled in the upper chamber only",
                file=file,
                key="lower_chamber.gas",
            )
        t = Section(s.raw("track"), "track", file)
        paths_raw = t.raw("paths")
        t.done()
        if not isinstance(paths_raw, list) or not paths_raw:
            raise InputError(
                "expected at least one [[track.paths]] entry", file=file, key="track.paths"
            )
        paths = tuple(
            TrackPath.from_dict(p, file, f"track.paths.{i}") for i, p in enumerate(paths_raw)
        )
        rubber_raw, within = _within(s.raw("rubber"), "rubber", file)
        rubber = Rubber.from_dict(rubber_raw, file)
        operating = Operating.from_dict(s.raw("operating"), file)
        eq_raw = s.raw("equilibrium", required=False)
        equilibrium = (
            EquilibriumOverride() if eq_raw is None else EquilibriumOverride.from_dict(eq_raw, file)
        )
        extra = list(within)
        for sec in _top_sections():
            raw = s.raw(sec.path, required=False)
            if raw is not None:
                extra.append((sec.path, sec.read(raw, file)))
        prov = s.raw("provenance", required=False) or {}
        if not isinstance(prov, Mapping):
            raise s.error("provenance", "expected a table")
        s.done()
        out = cls(
            fluid,
            upper,
            lower,
            paths,
            rubber,
            operating,
            equilibrium,
            dict(prov),
            name,
            tuple(extra),
        )
        object.__setattr__(out, "file", file)  # (frozen; not part of the set's identity)
        from .plausibility import check_params  # (plausibility reads MountParams' fields)

        check_params(out, file)
        return out

    def to_dict(self) -> dict:
        """The parameter file as a TOML-ready table (inverse of :meth:`from_dict`)."""
        d: dict[str, Any] = {"schema": SCHEMA}
        if self.name is not None:
            d["name"] = self.name
        d["fluid"] = self.fluid.to_dict()
        d["upper_chamber"] = self.upper_chamber.to_dict()
        d["lower_chamber"] = self.lower_chamber.to_dict()
        d["track"] = {"paths": [p.to_dict() for p in self.track]}
        d["rubber"] = self.rubber.to_dict()
        d["operating"] = self.operating.to_dict()
        if not self.equilibrium.is_empty:
            d["equilibrium"] = self.equilibrium.to_dict()
        for path, values in self.sections:
            sec = values.section
            if sec.within is None:
                d[path] = values.to_dict()
            else:  # (its keys sit in another section's table)
                d[sec.within].update(values.to_dict())
        if self.provenance:
            d["provenance"] = copy.deepcopy(dict(self.provenance))
        return d

    # ---- dotted paths: the names that `fit dynamic --free` and `sweep --uncertainty` use
    def __repr__(self) -> str:
        from ._frames import short_repr

        return short_repr(
            self,
            name=self.name,
            paths=len(self.track),
            sections=tuple(path for path, _values in self.sections)
            + (("upper_chamber.gas",) if self.upper_chamber.gas is not None else ()),
            preload_N=self.operating.preload_N,
            file=self.file,
        )

    def section(self, path: str) -> Any:
        """A component's own section by its dotted path (``"decoupler"``,
        ``"upper_chamber.gas"``), or None if the set has none."""
        head, _, rest = path.partition(".")
        got = dict(self.sections).get(path)
        if got is not None or not rest:
            return got
        node: Any = getattr(self, head, None)
        for part in rest.split("."):
            node = getattr(node, part, None)
        return node

    def numeric_paths(self) -> list[str]:
        """Every dotted path to a numeric scalar entry (provenance excluded)."""
        out: list[str] = []

        def walk(node: Any, prefix: str) -> None:
            if isinstance(node, Mapping):
                for k, v in node.items():
                    walk(v, f"{prefix}.{k}" if prefix else str(k))
            elif isinstance(node, list):
                for i, v in enumerate(node):
                    walk(v, f"{prefix}.{i}")
            elif isinstance(node, (int, float)) and not isinstance(node, bool):
                out.append(prefix)

        d = self.to_dict()
        d.pop("provenance", None)
        walk(d, "")
        return out

    def get(self, path: str) -> float:
        """The numeric entry at a dotted path, e.g. ``upper_chamber.trapped_air_cc``."""
        node: Any = self.to_dict()
        for part in path.split("."):
            node = _step(node, part, path, self)
        if isinstance(node, bool) or not isinstance(node, (int, float)):
            raise self._unknown(path)
        return float(node)

    def with_values(self, values: Mapping[str, float]) -> MountParams:
        """A copy with the entries at the given dotted paths replaced (and re-validated)."""
        d = self.to_dict()
        for path, value in values.items():
            self.get(path)  # raises for an unknown path
            parts = path.split(".")
            node: Any = d
            for part in parts[:-1]:
                node = node[int(part)] if isinstance(node, list) else node[part]
            last = parts[-1]
            if isinstance(node, list):
                node[int(last)] = float(value)
            else:
                node[last] = float(value)
        return MountParams.from_dict(d)

    def _unknown(self, path: str) -> InputError:
        return InputError(
            "unknown parameter; valid names are: " + ", ".join(self.numeric_paths()), key=path
        )


def _step(node: Any, part: str, path: str, params: MountParams) -> Any:
    if isinstance(node, list):
        try:
            return node[int(part)]
        except (ValueError, IndexError):
            raise params._unknown(path) from None
    if isinstance(node, Mapping) and part in node and part != "provenance":
        return node[part]
    raise params._unknown(path)
