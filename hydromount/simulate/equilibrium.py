"""Static equilibrium of the mount under the preload F̄ (section 4.1, Eqs. 9, 15, 16, 18).

At rest p1 = p2 = p̄.  The force balance of Eq. (9), k̄_r x̄ + A_p (p_atm − p̄) = F̄, with the
volume the piston displaces, −A_p x̄ = V̄1 + V̄2, gives

    −F̄ = A_p (p2(V̄2) − p_atm) + k̄_r (V̄1 + V̄2) / A_p .

The paper (Eq. 18) drops V̄1 ("V̄1 + V̄2 ≈ V̄2 since C1 ≪ C2"), solves for V̄2, takes p̄ from
Eq. (16) and V̄1 from Eq. (15): ``method="paper"``.  ``method="exact"`` keeps V̄1 in the balance
(one equation in V̄2 with V̄1 = V1(p2(V̄2))).  An ``[equilibrium]`` section of the parameter file
overrides the computed values.  With ``[upper_chamber.gas]`` the free air V̄_air is compressed
at p̄ too: V̄1 = V_wall(p̄) + V̄_air (1 − p_atm/p̄) (docs/gas-release.md,
:func:`hydromount.components.gas.static_upper_volume`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import laws
from ..components.gas import static_upper_volume
from ..errors import DomainError, InputError
from ..params import MountParams
from ..plausibility import check_static_state

__all__ = ["EQUILIBRIUM_METHODS", "Equilibrium", "equilibrium"]

EQUILIBRIUM_METHODS = ("paper", "exact")


def brentq(*args, **kwargs):
    """scipy's brentq, imported where it is used (scipy.optimize costs ~0.8 s to import)."""
    from scipy.optimize import brentq as _brentq

    return _brentq(*args, **kwargs)


@dataclass(frozen=True)
class Equilibrium:
    """The static state about which the mount is excited.

    Attributes
    ----------
    V1_m3, V2_m3 : float
        V̄1, V̄2, chamber volume increments from p = p_atm [m^3].
    p_pa : float
        p̄, the common absolute chamber pressure [Pa].
    x_m : float
        x̄, static deflection of the top element from its unloaded position, from Eq. (9):
        x̄ = (F̄ + A_p (p̄ − p_atm)) / k̄_r (negative: downward) [m].
    method : str
        ``paper``, ``exact``, or ``override`` when the parameter file set any value.
    overridden : tuple of str
        Which of ``V1_cc``, ``V2_cc``, ``p_kPa`` the parameter file set.
    """

    V1_m3: float
    V2_m3: float
    p_pa: float
    x_m: float
    method: str
    overridden: tuple[str, ...] = ()

    def __repr__(self) -> str:
        from .._frames import short_repr

        return short_repr(
            self,
            V1_cc=self.V1_m3 * 1e6,
            V2_cc=self.V2_m3 * 1e6,
            p_kPa=self.p_pa / 1e3,
            x_mm=self.x_m * 1e3,
            method=self.method,
        )

    def to_pandas(self):
        """One row: ``V1 [cc]``, ``V2 [cc]``, ``p [kPa]`` (absolute), ``x [mm]``."""
        from .._frames import frame

        return frame(
            {
                "V1 [cc]": [self.V1_m3 * 1e6],
                "V2 [cc]": [self.V2_m3 * 1e6],
                "p [kPa]": [self.p_pa / 1e3],
                "x [mm]": [self.x_m * 1e3],
            }
        )

    def to_dict(self) -> dict:
        """``{"V1_cc", "V2_cc", "p_kPa"}`` (absolute pressure), the ``--json`` keys."""
        return {
            "V1_cc": self.V1_m3 / laws.CC_M3,
            "V2_cc": self.V2_m3 / laws.CC_M3,
            "p_kPa": self.p_pa / laws.KPA_PA,
        }

    def summary(self) -> str:
        """A short table of the equilibrium."""
        d = self.to_dict()
        lines = [
            f"static equilibrium ({self.method}"
            + (f"; set in the file: {', '.join(self.overridden)}" if self.overridden else "")
            + ")",
            f"  V1 = {d['V1_cc']:.4f} cc   upper chamber volume increment",
            f"  V2 = {d['V2_cc']:.4f} cc   lower chamber volume increment",
            f"  p  = {d['p_kPa']:.3f} kPa  chamber pressure (absolute)",
            f"  x  = {self.x_m * 1e3:.4f} mm  static deflection (Eq. 9)",
        ]
        return "\n".join(lines)


def _upper_volume(params: MountParams, gauge_pa: float) -> float:
    """V̄1 from p̄ by Eq. (15) (positive branch), or Eq. (26b) for p̄ below p_atm [m^3]."""
    upper = params.upper_chamber
    p_atm = params.operating.p_atm_pa
    if upper.gas is not None:  # the gas model's static state, V_wall(p̄) + V̄_air (1 − p_atm/p̄)
        return static_upper_volume(
            p_atm + gauge_pa, upper.trapped_air_m3, upper.exponents, upper.coefficients_kPa, p_atm
        )
    if gauge_pa <= 0.0:  # the trapped-air branch, Eq. (26b), inverted
        air = upper.trapped_air_m3
        return -air * (p_atm / (p_atm + gauge_pa) - 1.0)
    hi = upper.volume_range_m3[1]
    while float(upper.gauge_pa(hi)) < gauge_pa and hi < 1.0:
        hi *= 2.0
    if not float(upper.gauge_pa(hi)) >= gauge_pa:
        top = upper.volume_range_cc[1]
        raise InputError(
            "no static V̄1: the upper chamber law (Eq. 15) never reaches the static pressure "
            f"p̄ − p_atm = {gauge_pa / laws.KPA_PA:.4g} kPa for V1 up to 1 m^3 (it gives "
            f"{float(upper.gauge_pa(top * laws.CC_M3)) / laws.KPA_PA:.4g} kPa at V1 = {top:g} cc, "
            "the top of its fitted range); a chamber's pressure must rise as it fills",
            key="upper_chamber.coefficients_kPa",
            file=params.file,
        )
    # Eq. (15) dips below zero gauge for V1 < (6.4/34.07)^6 cc; bracket above the dip.
    lo = _zero_crossing(upper)
    if float(upper.gauge_pa(lo)) >= gauge_pa:
        return lo  # within the dip of Eq. (15) just above V1 = 0 (below 1e-4 cc)
    return float(brentq(lambda v: float(upper.gauge_pa(v)) - gauge_pa, lo, hi, xtol=1e-18))


def _zero_crossing(chamber) -> float:
    """The smallest V > 0 above which the chamber law is positive (tiny for Eq. 15) [m^3]."""
    v = 1e-15
    while float(chamber.gauge_pa(v)) <= 0.0 and v < 1e-3:
        v *= 2.0
    return v


def _solve_v2(params: MountParams, include_v1: bool) -> float:
    lower = params.lower_chamber
    a_p = params.rubber.piston_area_m2
    k_r = params.rubber.static_stiffness()
    load = -params.operating.preload_N  # −F̄ > 0 for a compressive preload

    def balance(v2: float) -> float:
        gauge = float(lower.gauge_pa(v2))
        v_total = v2 + (_upper_volume(params, gauge) if include_v1 else 0.0)
        return a_p * gauge + k_r * v_total / a_p - load

    lo = max(_zero_crossing(lower), 1e-15)
    hi = lower.volume_range_m3[1]
    if balance(lo) >= 0.0 and load > 0.0:  # the law is negative up to lo: not the preload's fault
        neg = ", ".join(
            f"lower_chamber.coefficients_kPa.{i} = {c:g}"
            for i, c in enumerate(lower.coefficients_kPa)
            if c < 0
        )
        neg = f" (negative coefficients: {neg})" if neg else ""
        raise InputError(
            "no static equilibrium: the lower chamber law (Eq. 16) gives p2 < p_atm for V2 "
            f"below {lo / laws.CC_M3:.4g} cc{neg}, and there the rubber alone, k̄_r V2 / A_p = "
            f"{k_r * lo / a_p:.4g} N, already exceeds the load −F̄ = {load:g} N; a lower "
            "chamber's pressure rises from p_atm as it fills",
            key="lower_chamber.coefficients_kPa",
            file=params.file,
        )
    if balance(lo) >= 0.0:
        raise DomainError(
            f"no static equilibrium with V2 > 0: the preload F̄ = {params.operating.preload_N} N "
            "does not compress the mount (Eq. 18 needs −F̄ > 0)"
        )
    while balance(hi) < 0.0:
        if hi > 1.0:
            raise DomainError("no static equilibrium: Eq. (18) has no root below V2 = 1 m^3")
        hi *= 1.5
    return float(brentq(balance, lo, hi, xtol=1e-18, rtol=1e-14))


def equilibrium(params: MountParams, method: str = "paper") -> Equilibrium:
    """Static equilibrium V̄1, V̄2, p̄ under the preload (section 4.1).

    Parameters
    ----------
    params : MountParams
        The parameter set; its ``[equilibrium]`` section, where present, overrides.
    method : {"paper", "exact"}, optional
        ``paper`` (default): Eq. (18) with V̄1 + V̄2 ≈ V̄2, as printed.  ``exact``: the balance
        with V̄1 + V̄2 = −A_p x̄.

    Returns
    -------
    Equilibrium

    Notes
    -----
    Eq. (18) is solved for V̄2 [the law of Eq. (16) in SI], p̄ = p_atm + p2(V̄2) (Eq. 16), and
    V̄1 inverts Eq. (15) at p̄.  A value given in the file replaces the computed one; the
    values it does not give follow from those it gives (p̄ from V̄2, V̄1 from p̄, V̄2 from p̄).

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> eq = equilibrium(load_params("kim-singh-1993-N"))
    >>> {k: round(v, 3) for k, v in eq.to_dict().items()}
    {'V1_cc': 0.715, 'V2_cc': 28.246, 'p_kPa': 116.487}
    """
    if method not in EQUILIBRIUM_METHODS:
        raise ValueError(f"method {method!r} is not one of {EQUILIBRIUM_METHODS}")
    p_atm = params.operating.p_atm_pa
    lower = params.lower_chamber
    over = params.equilibrium
    given = tuple(k for k in ("V1_cc", "V2_cc", "p_kPa") if getattr(over, k) is not None)
    if over.V2_cc is not None:
        v2 = over.V2_cc * laws.CC_M3
    elif over.p_kPa is not None:
        gauge = over.p_kPa * laws.KPA_PA - p_atm
        top = lower.volume_range_m3[1] * 4.0
        if not float(lower.gauge_pa(_zero_crossing(lower))) <= gauge <= float(lower.gauge_pa(top)):
            raise InputError(
                f"the lower chamber law (Eq. 16) does not reach p̄ − p_atm = "
                f"{gauge / laws.KPA_PA:.4g} kPa for V2 up to four times its fitted range",
                key="equilibrium.p_kPa",
                file=params.file,
            )
        v2 = float(
            brentq(
                lambda v: float(lower.gauge_pa(v)) - gauge,
                _zero_crossing(lower),
                lower.volume_range_m3[1] * 4.0,
                xtol=1e-18,
            )
        )
    else:
        v2 = _solve_v2(params, include_v1=(method == "exact"))
    p = over.p_kPa * laws.KPA_PA if over.p_kPa is not None else p_atm + float(lower.gauge_pa(v2))
    v1 = over.V1_cc * laws.CC_M3 if over.V1_cc is not None else _upper_volume(params, p - p_atm)
    a_p = params.rubber.piston_area_m2
    x = (params.operating.preload_N + a_p * (p - p_atm)) / params.rubber.static_stiffness()
    check_static_state(params, v1, v2, given)  # inside the fitted ranges, or say so
    return Equilibrium(v1, v2, p, x, "override" if given else method, given)
