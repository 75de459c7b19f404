"""The ``[upper_chamber.gas]`` section: released/absorbed air and the vapour floor.

Keys (DESIGN.md "Model extensions"), all required when the section is present:

    liquid_volume_cc      V_l, liquid that exchanges air with the upper chamber [cc]
    bunsen_coefficient    Ba, normal volume of dissolved air per liquid volume at 1 atm [-]
    release_time_ms       τ_r, time constant of release (supersaturated liquid) [ms]
    absorption_time_s     τ_a, time constant of absorption [s]
    vapour_pressure_kPa   p_v, the floor of p1 (absolute) [kPa]

``upper_chamber.trapped_air_cc`` (V̄_air) is the free air of the static state.  The equations
are in :mod:`hydromount.laws_gas`; a file without the section is the paper's model, unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from . import laws
from ._tables import Section

__all__ = ["GAS_KEYS", "GasParams"]

#: The section's keys, in file order.
GAS_KEYS = (
    "liquid_volume_cc",
    "bunsen_coefficient",
    "release_time_ms",
    "absorption_time_s",
    "vapour_pressure_kPa",
)


@dataclass(frozen=True)
class GasParams:
    """Gas release, absorption and vapour cavitation in the upper chamber.

    Attributes
    ----------
    liquid_volume_cc : float
        V_l [cc] (the paper's section 3.1: "40 cc").
    bunsen_coefficient : float
        Ba [-], Henry's law: dissolved normal volume = V_l Ba p / p_atm.
    release_time_ms : float
        τ_r [ms].
    absorption_time_s : float
        τ_a [s].
    vapour_pressure_kPa : float
        p_v, absolute [kPa] (water at 40 °C: 7.4).
    """

    liquid_volume_cc: float
    bunsen_coefficient: float
    release_time_ms: float
    absorption_time_s: float
    vapour_pressure_kPa: float

    @classmethod
    def from_dict(
        cls, d: Any, file: str | None = None, prefix: str = "upper_chamber.gas"
    ) -> GasParams:
        s = Section(d, prefix, file)
        out = cls(
            liquid_volume_cc=s.number("liquid_volume_cc", lo=0.0, lo_open=True),
            bunsen_coefficient=s.number("bunsen_coefficient", lo=0.0),
            release_time_ms=s.number("release_time_ms", lo=0.0, lo_open=True),
            absorption_time_s=s.number("absorption_time_s", lo=0.0, lo_open=True),
            vapour_pressure_kPa=s.number("vapour_pressure_kPa", lo=0.0),
        )
        s.done()
        return out

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in GAS_KEYS}

    # ---- SI
    @property
    def liquid_volume_m3(self) -> float:
        """V_l [m^3]."""
        return self.liquid_volume_cc * laws.CC_M3

    @property
    def release_time_s(self) -> float:
        """τ_r [s]."""
        return self.release_time_ms * 1e-3

    @property
    def vapour_pressure_pa(self) -> float:
        """p_v [Pa]."""
        return self.vapour_pressure_kPa * laws.KPA_PA
