"""The rubber's Maxwell branches: its frequency table in the time domain (docs/time-domain.md).

A rubber given as a table k_r(f), b_r(f) has no single Voigt element in the time domain.  There
it is a spring k_0 in parallel with Maxwell branches (a spring k_j in series with a damper
k_j τ_j):

    K*(ω) = k_0 + Σ_j k_j iωτ_j / (1 + iωτ_j),   k_j ≥ 0
    df_j/dt = k_j ẋ − f_j / τ_j,                  F_T += Σ_j f_j

and Eq. (14)'s k_r is k_0, its b_r 0 (the branches carry the rest).  Each branch is one state,
its force f_j [N], zero at the static state.  The frequency-domain commands keep the table; the
time domain (a drive x(t), the FMU) uses the branches.  :func:`fit_branches` fits them to a
table (τ_j two per decade over its band, k_j by non-negative least squares weighted by
1/|K*|); a file's ``[rubber]`` may hold them (``fit rubber`` writes them), else they are fitted
when first needed.  Section ``branches`` of ``c``: ``[k_1 … k_J, 1/τ_1 … 1/τ_J]`` (SI).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .kernelfn import kernel_function
from .section import Field, ParamSection
from .spec import Component, Slot, State

__all__ = ["COMPONENT", "PARAMS", "BranchFit", "MaxwellBranches", "branches", "fit_branches",
           "maxwell_force", "maxwell_modulus", "maxwell_rows"]  # fmt: skip

#: τ_j per decade of the table's band (the contract: two).
PER_DECADE = 2
#: The branches reach this factor above the table's highest frequency (:func:`fit_branches`).
ABOVE = 10.0


def _check(values) -> tuple[str, str] | None:
    """k_0 and one k_j per τ_j: J + 1 stiffnesses for J times."""
    n_k, n_t = len(values.maxwell_stiffness_N_m), len(values.maxwell_time_s)
    if n_k != n_t + 1:
        return ("maxwell_stiffness_N_m",
                f"expected k_0 and one stiffness per time: {n_t + 1} numbers for the {n_t} "
                f"values of maxwell_time_s, got {n_k}")  # fmt: skip
    return None


#: The Maxwell branches' keys, written in ``[rubber]`` (docs/formats.md, "Rubber").
PARAMS = ParamSection(
    path="rubber.maxwell",
    within="rubber",
    class_name="MaxwellBranches",
    module=__name__,
    check=_check,
    title="The rubber's Maxwell branches: k_0 and the branches' k_j, τ_j (the time domain).",
    fields=(
        Field(
            "maxwell_stiffness_N_m",
            "k_j",
            "N/m",
            "stiffness_N_m",
            1.0,
            0.0,
            (0.0, 1e8),
            "k_0 first, then one k_j per branch; a mount's rubber is 1e4-1e7 N/m in all "
            "(the paper's: 2e5), so no branch exceeds 1e8 N/m",
            "non-negative",
            "the static spring k_0, then each branch's spring",
            is_list=True,
        ),
        Field(
            "maxwell_time_s",
            "τ_j",
            "s",
            "time_s",
            1.0,
            0.0,
            (1e-7, 1e3),
            "relaxation times of a table between 1e-3 Hz and 1 MHz (two per decade of its band)",
            "positive",
            "each branch's relaxation time (its damper's coefficient / k_j)",
            lo_open=True,
            is_list=True,
        ),
    ),
)
MaxwellBranches = PARAMS.values


@dataclass(frozen=True)
class BranchFit:
    """Maxwell branches fitted to a rubber table (:func:`fit_branches`).

    Attributes
    ----------
    stiffness_N_m : tuple of float
        k_0, then k_1 … k_J [N/m].
    time_s : tuple of float
        τ_1 … τ_J [s].
    max_error_percent : float
        Largest 100 ||K*_branches| / |K*_table| − 1| over the band [%].
    max_phase_error_deg : float
        Largest |φ_branches − φ_table| over the band [deg].
    band_hz : (float, float)
        The table's band [Hz].
    """

    stiffness_N_m: tuple[float, ...]
    time_s: tuple[float, ...]
    max_error_percent: float
    max_phase_error_deg: float
    band_hz: tuple[float, float]

    def values(self) -> MaxwellBranches:
        """As the ``[rubber]`` keys' values."""
        return MaxwellBranches(maxwell_stiffness_N_m=self.stiffness_N_m,
                               maxwell_time_s=self.time_s)  # fmt: skip


def maxwell_modulus(frequency_hz, stiffness_N_m, time_s) -> np.ndarray:
    """K*(ω) = k_0 + Σ_j k_j iωτ_j / (1 + iωτ_j) [N/m] at the frequencies [Hz]."""
    w = 2.0 * np.pi * np.asarray(frequency_hz, float)[..., None]
    k = np.asarray(stiffness_N_m, float)
    tau = np.asarray(time_s, float)
    iwt = 1j * w * tau
    return k[0] + np.sum(k[1:] * iwt / (1.0 + iwt), axis=-1)


def fit_branches(frequency_hz, stiffness_N_m, damping_N_s_m) -> BranchFit:
    """Maxwell branches for a rubber table k_r(f), b_r(f) (the contract's fit).

    τ_j = 1 / (2π f_j) with f_j log-spaced :data:`PER_DECADE` per decade from the table's
    lowest frequency to :data:`ABOVE` × its highest (both ends included: a branch above the
    band acts inside it as a damper k_j τ_j, which a table with b_r > 0 at its top needs; on
    the shipped table, ending at its top frequency leaves 6.1 % and 5.4°, ending a decade
    above it 1.43 % and 0.61°); k_0, k_j ≥ 0 by non-negative least squares on the real and
    imaginary parts of K*(ω) = k_r(ω) + iω b_r(ω) at the table's frequencies, each row
    weighted by 1/|K*|.  The errors are the largest over the band: at the table's
    frequencies and at the linear interpolation between them that the frequency-domain
    commands use, on a log grid of 20 points per decade.

    Parameters
    ----------
    frequency_hz, stiffness_N_m, damping_N_s_m : array_like
        The table: f [Hz] strictly increasing, k_r [N/m], b_r [N s/m].

    Returns
    -------
    BranchFit
    """
    from scipy.optimize import nnls

    f = np.asarray(frequency_hz, float)
    k_r = np.asarray(stiffness_N_m, float)
    b_r = np.asarray(damping_N_s_m, float)
    lo, hi = float(f[0]), float(f[-1])
    n = math.ceil(PER_DECADE * math.log10(ABOVE * hi / lo) - 1e-9) + 1
    f_tau = np.geomspace(lo, ABOVE * hi, n)
    tau = 1.0 / (2.0 * np.pi * f_tau)
    target = k_r + 1j * 2.0 * np.pi * f * b_r
    basis = _basis(f, tau)
    weight = 1.0 / np.abs(target)
    A = np.vstack([basis.real * weight[:, None], basis.imag * weight[:, None]])
    b = np.concatenate([target.real * weight, target.imag * weight])
    k, _res = nnls(A, b)
    grid = _band_grid(f)  # the errors: over the band, as the frequency domain interpolates
    target = np.interp(grid, f, k_r) + 1j * 2.0 * np.pi * grid * np.interp(grid, f, b_r)
    got = _basis(grid, tau) @ k
    mag = 100.0 * np.max(np.abs(np.abs(got) / np.abs(target) - 1.0))
    phase = np.degrees(np.max(np.abs(np.angle(got / target))))
    return BranchFit(tuple(float(v) for v in k), tuple(float(v) for v in tau), float(mag),
                     float(phase), (lo, hi))  # fmt: skip


def _basis(f: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """K* per unit k_0, k_j at the frequencies [Hz]: columns 1, iωτ_j / (1 + iωτ_j)."""
    iwt = 1j * 2.0 * np.pi * f[:, None] * tau
    return np.column_stack([np.ones(len(f), dtype=complex), iwt / (1.0 + iwt)])


def _band_grid(f: np.ndarray) -> np.ndarray:
    """The table's frequencies and a log grid of 20 points per decade between its ends."""
    lo, hi = float(f[0]), float(f[-1])
    if hi <= lo:
        return f.copy()
    dense = np.geomspace(lo, hi, max(2, math.ceil(20 * math.log10(hi / lo)) + 1))
    return np.unique(np.concatenate([f, dense]))


def branches(params) -> MaxwellBranches | None:
    """The branches of a parameter set's rubber: its ``[rubber]`` keys, else fitted to its
    table (once per table); None for a rubber of constants (a Voigt element)."""
    got = params.section(PARAMS.path)
    if got is not None:
        return got
    r = params.rubber
    if r.frequency_Hz is None:
        return None
    return _fitted(tuple(r.frequency_Hz), tuple(r.stiffness_N_m), tuple(r.damping_N_s_m))


@functools.lru_cache(maxsize=32)
def _fitted(f: tuple, k: tuple, b: tuple) -> MaxwellBranches:
    return fit_branches(f, k, b).values()


@kernel_function
def maxwell_rows(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """Phase ``rows``: df_j/dt = k_j ẋ − f_j / τ_j; their rows of J (ẋ in the last column)."""
    i0 = ic[F_1]
    n = ic[COUNT]
    o = ic[SECTION]
    for j in range(n):
        i = i0 + j
        k_j = c[o + j]
        per_tau = c[o + n + j]
        f[i] = k_j * xd - y[i] * per_tau
        if jac:
            for col in range(ncol):
                J[i, col] = 0.0
            J[i, i] = -per_tau
            J[i, ncol - 1] = k_j


@kernel_function
def maxwell_force(F, x, xd, p1, y, c, ic, J, jac, sig, r_f, r_p1, ncol):
    """Phase ``force``: F_T + Σ_j f_j; with ``jac`` the gradient's f_j columns."""
    i0 = ic[F_1]
    total = F
    for j in range(ic[COUNT]):
        total += y[i0 + j]
        if jac:
            J[r_f, i0 + j] += 1.0
    return total


def _states(params):
    br = branches(params)
    scale_k = sum(br.stiffness_N_m)

    def force(X, omega, s):  # every branch on the whole rubber's scale: k_j may be 0
        return scale_k * X

    return tuple(State(f"f_m{j + 1}", "N", force) for j in range(len(br.time_s)))


def _pack(params, system):
    br = branches(params)
    return {"branches": np.concatenate([br.stiffness_N_m[1:], 1.0 / np.asarray(br.time_s)])}


def _head(params):
    return {"k_r_N_m": branches(params).stiffness_N_m[0], "b_r_N_s_m": 0.0}


COMPONENT = Component(
    name="maxwell",
    order=35,
    states=_states,
    slots=(
        Slot("f_1", "state", "f_m1"),
        Slot("branches", "section", "branches"),
        Slot("count", "count", lambda params: len(branches(params).time_s)),
    ),
    pack=_pack,
    phases=(("rows", maxwell_rows), ("force", maxwell_force)),
    optional=True,
    domains=("time",),
    active=lambda params: branches(params) is not None,
    head=_head,
    describes="with the rubber's Maxwell branches",
)
F_1, SECTION, COUNT = (COMPONENT.slot(n) for n in ("f_1", "branches", "count"))
