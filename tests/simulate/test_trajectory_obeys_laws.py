"""The simulated cycle against truths computed here, independently of the simulator.

Each test goes through the public API only (``steady_state``, ``sweep``, ``linear_stiffness``,
``laws.*``, ``reference_laws.*``), so it survives a rewrite of the kernel (issue 8) and pins
what the rewrite must keep:

* the higher harmonics 2–5 that the kernel integrates as quadratures, against an FFT of the
  sampled cycle (an independent filter on an independent re-integration);
* every sample of the stored cycle obeys the governing equations written with the references
  (Eqs. 14–16, 19–26): a sign error in the simulator's own copy of a law cannot pass;
* the units of the derived outputs (φ_K in degrees where promised), on the linear limit
  whose phase is known analytically;
* Newton's method converges quadratically, to a periodic state that an independent
  integrator confirms.
"""

import itertools
import warnings
from dataclasses import replace

import numpy as np
import pytest
from reference_laws import chamber_gauge, track_drop, upper_chamber
from scipy.integrate import cumulative_trapezoid, solve_ivp

from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import ConvergenceWarning
from hydromount.simulate import equilibrium, linear_stiffness, steady_state, sweep
from hydromount.simulate.periodic import JACOBIAN_RESIDUAL

N_SAMPLES = 4096  # samples of the stored cycle: trapezoid errors ~ (2π/N)² ≈ 2e-6


def _power_law(params):
    """The same mount with Δp = k |q|^1.8 sign(q) + a q on its paths (the general form)."""
    paths = tuple(
        replace(p, law="power", k_kPa_per_lpm_n=0.6, exponent=1.8, k_kPa_per_lpm2=None)
        for p in params.track
    )
    return replace(params, track=paths)


@pytest.fixture(scope="module", params=["quadratic", "power"])
def cycle(request, params_n):
    """A strongly nonlinear cycle (15 Hz, 1 mm: p1 dips onto the trapped-air branch)."""
    p = params_n if request.param == "quadratic" else _power_law(params_n)
    return p, steady_state(p, 15.0, 1.0e-3, samples_per_cycle=N_SAMPLES)


def test_higher_harmonics_match_an_fft_of_the_sampled_cycle(cycle):
    """Harmonics 1–5 of F_T (kernel quadratures, Eqs. 28–32) against numpy's FFT of the cycle
    re-integrated and sampled at 4096 points: y = Σ A_m sin(mθ + φ_m) has rfft coefficient
    c_m = N A_m e^{jφ_m} / (2j).  Tolerance 1e-5 F̂_T1: the sampled filter is limited by the
    kinks of the trapped-air branch (~1e-6 measured); a wrong recurrence for m ≥ 2 errs by
    the size of those harmonics, which this point makes 0.1–10 % of F̂_T1."""
    _p, ss = cycle
    h = ss.harmonics
    c = np.fft.rfft(ss.F_T[:-1])  # the stored cycle repeats its first sample at t = T
    z = 2j * c[1:6] / N_SAMPLES
    f1 = h.amplitude[0]
    assert np.all(h.amplitude[1:5] > 1e-3 * f1)  # the check has teeth: harmonics 2-5 are there
    for m in range(1, 6):
        assert abs(z[m - 1] - h.complex(m)) < 1e-5 * f1, f"harmonic {m}"
    assert abs(c[0].real / N_SAMPLES - h.mean) < 1e-5 * f1


def test_every_sample_obeys_the_laws(cycle):
    """p1, p2, F_T, V1 + V2 of each sample against Eqs. 14–16, 23, 25–26 written with laws.py
    (rtol 1e-12: the same arithmetic in another order)."""
    p, ss = cycle
    up, lo = p.upper_chamber, p.lower_chamber
    p_atm = p.operating.p_atm_pa
    p1 = upper_chamber(ss.V1, up.exponents, up.coefficients_kPa, p_atm, up.trapped_air_m3)
    np.testing.assert_allclose(ss.p1, p1, rtol=1e-12)
    assert ss.V1.min() < 0 < ss.V1.max()  # both branches of Eq. (26) are sampled
    p2 = p_atm + chamber_gauge(ss.V2, lo.exponents, lo.coefficients_kPa)
    np.testing.assert_allclose(ss.p2, p2, rtol=1e-12)
    eq = ss.equilibrium
    a_p = p.rubber.piston_area_m2
    # Eqs. 23, 25: V1 = V̄1 + V − A_p x, V2 = V̄2 − V
    np.testing.assert_allclose(
        ss.V1 + ss.V2 + a_p * ss.x, eq.V1_m3 + eq.V2_m3, rtol=0, atol=1e-12 * eq.V2_m3
    )
    w = 2 * np.pi * ss.frequency_hz
    xdot = ss.amplitude_m * w * np.cos(w * ss.t)
    f = 15.0
    force = (
        p.rubber.stiffness(f) * ss.x + p.rubber.damping(f) * xdot + a_p * (eq.p_pa - ss.p1)
    )  # Eq. (14)
    np.testing.assert_allclose(ss.F_T, force, rtol=0, atol=1e-10 * np.ptp(ss.F_T))


def test_flows_obey_the_track_and_continuity_laws(cycle):
    """The sampled flows integrate the governing equations written with laws.py:
    V2(t) − V2(0) = −∫ Σ q dt, and I_j (q_j(t) − q_j(0)) = ∫ (p2 − p1 − Δp_j(q_j)) dt
    (Eqs. 19–22).  Trapezoid rule on 4096 samples: its error is set by the trapped-air edge,
    where p1 climbs 60 kPa in 3 samples (6e-5 of the flow's range measured on path 2); 3e-4
    allowed.  A sign or exponent slip in the kernel's track or chamber law moves the integrals
    by O(1) of the range; 10 % on k already by 5e-2 (path 1) and 0.3 (path 2), measured."""
    p, ss = cycle
    flows = [ss.q[f"q_i{j + 1}"] for j in range(len(p.track))]
    dv2 = cumulative_trapezoid(-sum(flows), ss.t, initial=0.0)
    np.testing.assert_allclose(ss.V2 - ss.V2[0], dv2, rtol=0, atol=2e-5 * np.ptp(ss.V2))
    rho = p.fluid.density_kg_m3
    for path, q in zip(p.track, flows, strict=True):
        a, k, n = path.law_si()
        drive = ss.p2 - ss.p1 - track_drop(q, a, k, n)
        dq = cumulative_trapezoid(drive, ss.t, initial=0.0) / path.inertance(rho)
        np.testing.assert_allclose(q - q[0], dq, rtol=0, atol=3e-4 * np.ptp(q))


def test_phase_outputs_are_in_degrees_where_promised(params_n, with_track_law, tmp_path):
    """At 1 µm a mount with a linear track term (a = 2 kPa/lpm) is linear: φ_K is angle(K*)
    of the linearized model (rad), so every output promised in degrees must be its degrees
    (0.01°: the 1-µm nonlinearity moves φ_K by ~1e-4°), and K in N/mm is |K*| / 1000 (1e-4:
    ~6e-6 measured)."""
    p = with_track_law(params_n, 2.0, 1e-3)
    f = 10.0
    k_star = linear_stiffness(p, f)
    phi_deg = float(np.degrees(np.angle(k_star)))
    assert 20.0 < phi_deg < 89.0  # radians (< 1.6) could not pass for degrees here
    ss = steady_state(p, f, 1e-6, samples_per_cycle=64)
    d = ss.to_dict()
    assert d["phi_K_deg"] == pytest.approx(phi_deg, abs=0.01)
    assert d["harmonics"][0]["phase_deg"] == pytest.approx(phi_deg, abs=0.01)
    assert d["K_N_per_mm"] == pytest.approx(abs(k_star) / 1e3, rel=1e-4)
    res = sweep(p, [f], [1e-6])
    assert float(np.degrees(res.phi_K[0, 0])) == pytest.approx(phi_deg, abs=0.01)
    assert res.to_dict()["peak_phi_K_deg"] == pytest.approx(phi_deg, abs=0.01)
    path = res.to_csv(tmp_path / "sweep.csv")
    assert "phi_K [deg]" in path.read_text(encoding="utf-8")
    # read back in SI (rad, N/m) through the header's units: written in degrees, as labelled
    back = read_sweep(path)
    np.testing.assert_allclose(back.values["phi_K"], np.radians(phi_deg), atol=2e-4)
    np.testing.assert_allclose(back.values["K"], abs(k_star), rtol=1e-4)


def _laws_rhs(p, eq, f, X):
    """dy/dt of y = (V2, q_1..q_J) written from laws.py alone (Eqs. 19–26)."""
    up, lo = p.upper_chamber, p.lower_chamber
    p_atm, a_p = p.operating.p_atm_pa, p.rubber.piston_area_m2
    w = 2 * np.pi * f
    coef = [path.law_si() for path in p.track]
    inert = np.array([path.inertance(p.fluid.density_kg_m3) for path in p.track])

    def fun(t, y):
        v2, q = y[0], y[1:]
        v1 = eq.V1_m3 + (eq.V2_m3 - v2) - a_p * X * np.sin(w * t)
        p1 = upper_chamber(v1, up.exponents, up.coefficients_kPa, p_atm, up.trapped_air_m3)
        p2 = p_atm + chamber_gauge(v2, lo.exponents, lo.coefficients_kPa)
        drops = np.array([track_drop(qj, *c) for qj, c in zip(q, coef, strict=True)])
        return np.concatenate([[-q.sum()], (p2 - p1 - drops) / inert])

    return fun


def test_newton_converges_quadratically_to_the_true_orbit(params_n):
    """The residual of the periodicity condition, cycle by cycle (``max_cycles`` = 1, 2, …),
    falls superlinearly once Newton's method takes over (r_{k+1} ≤ 2 r_k^1.5; a quadratic
    method gives ~r_k², a plain fixed-point map ~0.5 r_k), and the state it returns is the
    fixed point of one cycle integrated by scipy's DOP853 at rtol 1e-12 with laws.py's
    equations, to 20·tol in the solver's own scaling (V by A_p X, q by A_p X ω)."""
    f, X, tol = 15.0, 1.0e-3, 1e-9
    resid = []
    for k in range(1, 9):
        with warnings.catch_warnings():  # cut short on purpose: "did not converge" is expected
            warnings.simplefilter("ignore", ConvergenceWarning)
            ss = steady_state(params_n, f, X, max_cycles=k, tol=tol, rtol=1e-11,
                              samples_per_cycle=8)  # fmt: skip
        resid.append(ss.residual)
        if ss.converged:
            break
    assert ss.converged
    assert ss.residual < tol
    assert ss.delta_F < tol
    r = np.array(resid)
    # Newton's steps: from a residual below 0.1 (its basin) and at or above JACOBIAN_RESIDUAL,
    # below which the iteration takes the plain map by design, and where the residual is at
    # the integration's floor (~1e-10 of the scale at rtol 1e-11: the adaptive grid moves the
    # discrete map's fixed point by that much; measured 3.8e-10 -> 2.8e-10 there)
    pairs = [(a, b) for a, b in itertools.pairwise(r) if JACOBIAN_RESIDUAL <= a < 0.1]
    assert len(pairs) >= 2  # the Newton phase is observed, not skipped
    for a, b in pairs:
        assert b <= 2.0 * a**1.5, f"residual {a:.3e} -> {b:.3e}: not superlinear"
    assert len(resid) <= 7  # from rest: a few plain cycles, then Newton's ~3

    eq = equilibrium(params_n)
    y0 = np.concatenate([[ss.V2[0]], [ss.q[f"q_i{j + 1}"][0] for j in range(len(params_n.track))]])
    sol = solve_ivp(
        _laws_rhs(params_n, eq, f, X), (0.0, 1.0 / f), y0, method="DOP853", rtol=1e-12,
        atol=1e-14 * np.maximum(np.abs(y0), 1e-6),
    )  # fmt: skip
    a_p = params_n.rubber.piston_area_m2
    scale = np.array([a_p * X] + [a_p * X * 2 * np.pi * f] * len(params_n.track))
    assert np.max(np.abs(sol.y[:, -1] - y0) / scale) < 20 * tol
