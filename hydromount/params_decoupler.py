"""The ``[decoupler]`` section of a parameter file: a plate between the chambers (DESIGN.md,
"Model extensions").

A decoupler is a plate (or membrane) in parallel with the inertia track.  Inside its gap it
moves with little resistance and lets small volumes pass from one chamber to the other without
pushing fluid through the track; beyond ±δ it rests on a stop and the track takes the flow.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from . import laws
from ._tables import Section

__all__ = ["Decoupler"]


@dataclass(frozen=True)
class Decoupler:
    """The decoupler plate: its area, gap, mass, damping, centring and stop stiffness.

    Attributes
    ----------
    area_cm2 : float
        A_d, the plate's effective area [cm^2].
    gap_mm : float
        δ, the free travel from the centre to either stop [mm].
    mass_g : float
        m_d, the plate plus its entrained fluid [g].
    damping_N_s_m : float
        b_d, viscous damping of the plate's motion [N s/m].
    stiffness_N_m : float
        k_d, the centring stiffness (a membrane's); > 0, which keeps the plate's mean position
        defined (a free plate makes the periodic orbit non-unique) [N/m].
    stop_stiffness_N_m : float
        k_s, the stiffness of either stop beyond ±δ [N/m].
    """

    area_cm2: float
    gap_mm: float
    mass_g: float
    damping_N_s_m: float
    stiffness_N_m: float
    stop_stiffness_N_m: float

    @classmethod
    def from_dict(cls, d: Any, file: str | None = None, prefix: str = "decoupler") -> Decoupler:
        s = Section(d, prefix, file)
        out = cls(
            area_cm2=s.number("area_cm2", lo=0.0, lo_open=True),
            gap_mm=s.number("gap_mm", lo=0.0),
            mass_g=s.number("mass_g", lo=0.0, lo_open=True),
            damping_N_s_m=s.number("damping_N_s_m", lo=0.0),
            stiffness_N_m=s.number("stiffness_N_m", lo=0.0, lo_open=True),
            stop_stiffness_N_m=s.number("stop_stiffness_N_m", lo=0.0),
        )
        s.done()
        return out

    def to_dict(self) -> dict:
        return {
            "area_cm2": self.area_cm2,
            "gap_mm": self.gap_mm,
            "mass_g": self.mass_g,
            "damping_N_s_m": self.damping_N_s_m,
            "stiffness_N_m": self.stiffness_N_m,
            "stop_stiffness_N_m": self.stop_stiffness_N_m,
        }

    @property
    def area_m2(self) -> float:
        """A_d [m^2]."""
        return self.area_cm2 * laws.CM2_M2

    @property
    def gap_m(self) -> float:
        """δ [m]."""
        return self.gap_mm * 1e-3

    @property
    def mass_kg(self) -> float:
        """m_d [kg]."""
        return self.mass_g * 1e-3
