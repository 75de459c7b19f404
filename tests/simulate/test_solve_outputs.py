"""What ``solve_frequency`` makes of the kernel's quadratures, against the sampled cycle:
harmonics (numpy's least squares on the samples), first harmonics of the flows, the energy
balance (∮ F_T dx = the losses), and the messages of range_problems and of a failed cycle."""

from dataclasses import replace

import numpy as np
import pytest
from laws_reference import laws_rhs
from numpy.testing import assert_allclose
from reference_laws import chamber_slope

from hydromount import laws
from hydromount.errors import DomainError
from hydromount.simulate import fourier_filter, kernel, periodic, solve
from hydromount.simulate.equilibrium import Equilibrium, equilibrium
from hydromount.simulate.model import system
from hydromount.simulate.solve import force_scale, range_problems, sample_cycle, solve_frequency

F_HZ = 15.0
X = np.array([0.06e-3, 0.3e-3])  # A_p X = 0.3 and 1.5 cc: p1 on Eq. (15), and on both branches
N = 2048
#: Agreement of a quadrature with the samples: lane 0 is smooth, so the trapezoid rule on 2048
#: samples of its periodic orbit is spectrally exact (1e-8, the integrator's accuracy); lane 1
#: crosses the kink of p1 at V1 = 0 (Eq. 26: the trapped-air slope is 100x Eq. 15's), where the
#: rule is O(h²): 1.5e-5 at 2048 samples, 1.2e-6 at 8192 (measured), so 1e-4.
SAMPLED = (1e-8, 1e-4)


@pytest.fixture(scope="module")
def damped(params_n):
    paths = tuple(
        replace(t, law="linear-quadratic", linear_kPa_per_lpm=2.0) for t in params_n.track
    )
    return replace(params_n, track=paths, rubber=replace(params_n.rubber, damping_N_s_m=150.0))


@pytest.fixture(scope="module")
def solved(damped):
    eq = equilibrium(damped)
    sol = solve_frequency(damped, eq, F_HZ, X, harmonics=3, tol=1e-10, rtol=1e-10)
    assert sol.converged.all()
    samples = [sample_cycle(sol, lane, N, 1e-10) for lane in range(2)]
    return eq, sol, samples


def test_samples_are_the_laws_on_the_periodic_orbit(damped, solved):
    """sample_cycle: t = i / (n f); every sample's p1, p2, V1, V2, F_T are the laws at the
    sampled state (rounding); the orbit closes (periodic to the solver's tolerance)."""
    eq, sol, samples = solved
    for lane, cs in enumerate(samples):
        assert_allclose(cs.t, np.arange(N + 1) / (N * F_HZ), rtol=1e-15)
        y = np.stack([cs.states["V"], cs.q["q_i1"], cs.q["q_i2"]])
        theta = 2 * np.pi * F_HZ * cs.t
        x, xd = X[lane] * np.sin(theta), X[lane] * sol.system.omega * np.cos(theta)
        _f, p1, p2, V1, V2, F, _loss, _rub = laws_rhs(damped, eq, F_HZ, y, x, xd)
        assert_allclose(cs.p1, p1, rtol=1e-12)
        assert_allclose(cs.p2, p2, rtol=1e-12)
        assert_allclose(cs.V1, V1, rtol=1e-9, atol=1e-18)
        assert_allclose(cs.V2, V2, rtol=1e-12)
        assert_allclose(cs.F_T, F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
        assert set(cs.q) == {"q_i1", "q_i2"}
        assert cs.outputs == {}  # the base model declares none
        sc = sol.system.scales(X[lane])[0]
        assert_allclose(y[:, -1] / sc, y[:, 0] / sc, atol=1e-6)
    assert (samples[1].V1 < 0).any()  # the larger lane reaches the trapped-air branch


def test_harmonics_and_flows_match_least_squares_on_the_samples(solved):
    """harmonics_of (mean, amplitude, phase per harmonic) and the first harmonics of q_j
    (ŝ with s ≈ Im(ŝ e^{jθ}); Q_j* = ŝ / (j X ω)) against fourier_filter on 2048 samples of the
    closed orbit, to SAMPLED of the first harmonic."""
    _eq, sol, samples = solved
    w = sol.system.omega
    for lane, cs in enumerate(samples):
        h = sol.harmonics_of(lane)
        ref = fourier_filter(cs.t[:-1], cs.F_T[:-1], F_HZ, harmonics=3)
        big = ref.amplitude[0]
        tol = SAMPLED[lane]
        assert h.frequency_hz == F_HZ
        assert_allclose(h.mean, ref.mean, atol=tol * big)
        assert_allclose(h.amplitude, ref.amplitude, atol=tol * big)
        for m in range(1, 4):
            assert_allclose(h.complex(m), ref.complex(m), atol=tol * big)
        assert_allclose(sol.K[lane], big / X[lane], rtol=tol)
        assert_allclose(sol.phi_K[lane], ref.phase[0], atol=tol)
        for j, name in enumerate(("q_i1", "q_i2")):
            rq = fourier_filter(cs.t[:-1], cs.q[name][:-1], F_HZ, harmonics=1)
            qbig = rq.amplitude[0]
            assert_allclose(sol.first[name][lane], rq.complex(1), atol=tol * qbig)
            assert_allclose(sol.amplitude_of(name)[lane], qbig, rtol=tol)
            assert_allclose(sol.Q[lane, j], rq.complex(1) / (1j * X[lane] * w), rtol=tol)


def test_energy_columns_and_their_balance(damped, solved):
    """energy = [∮ F_T dx, track loss, rubber loss] per cycle: each against the trapezoid rule
    on the samples (to SAMPLED), and over a periodic cycle the
    work done equals the energy dissipated (the chambers store and return theirs)."""
    eq, sol, samples = solved
    assert sol.energy.shape == (2, 3)
    for lane, cs in enumerate(samples):
        theta = 2 * np.pi * F_HZ * cs.t
        x = X[lane] * np.sin(theta)
        xd = X[lane] * sol.system.omega * np.cos(theta)
        y = np.stack([cs.states["V"], cs.q["q_i1"], cs.q["q_i2"]])
        *_, loss, rub = laws_rhs(damped, eq, F_HZ, y, x, xd)
        work = np.trapezoid(cs.F_T * xd, cs.t)
        tol = SAMPLED[lane]
        assert_allclose(sol.energy[lane, 0], work, rtol=tol)
        assert_allclose(sol.loss_J("track")[lane], np.trapezoid(loss, cs.t), rtol=tol)
        assert_allclose(sol.loss_J("rubber")[lane], np.trapezoid(rub, cs.t), rtol=tol)
        assert_allclose(sol.energy[lane, 1:].sum(), sol.energy[lane, 0], rtol=1e-6)


def test_force_scale_uses_the_slope_of_p1_at_the_static_state(damped):
    """(k_r + A_p² dp1/dV1) X with dp1/dV1 of Eq. (15) at V̄1 > 0, and of the trapped-air
    branch at V1 = 0 (p_atm / V̄_air) when V̄1 ≤ 0 (p̄ below p_atm)."""
    eq = equilibrium(damped)
    s = system(damped, 10.0, eq)
    up = damped.upper_chamber
    slope = chamber_slope(eq.V1_m3, up.exponents, up.coefficients_kPa)
    Xs = np.array([1e-4, 1e-3])
    assert_allclose(force_scale(s, Xs), (2e5 + 5.027e-3**2 * slope) * Xs, rtol=1e-12)
    low = system(damped, 10.0, Equilibrium(-0.01e-6, eq.V2_m3, 9e4, eq.x_m, "override"))
    assert_allclose(force_scale(low, Xs), (2e5 + 5.027e-3**2 * 101_325.0 / 0.025e-6) * Xs,
                    rtol=1e-12)  # fmt: skip


def test_range_problems_name_the_law_the_distance_and_the_time(damped, solved):
    """Ranges narrowed around the orbit: V1 beyond 1.5 cc, V2 outside 27.5..29 cc, path N2's
    flow beyond 5 lpm (N1 has no range: skipped, not the end of the list) are reported for the
    larger lane only, with the extremes, the distances and t = θ/ω of each."""
    _eq, sol, samples = solved
    up = replace(damped.upper_chamber, volume_range_cc=(0.0, 1.5))
    lo = replace(damped.lower_chamber, volume_range_cc=(27.5, 29.0))
    t1, t2 = damped.track
    track = (replace(t1, flow_range_lpm=None), replace(t2, flow_range_lpm=(0.19, 5.0)))
    narrow = replace(damped, upper_chamber=up, lower_chamber=lo, track=track)
    probs = range_problems(narrow, sol)
    ext = sol.extremes[1]
    w = sol.system.omega
    cc, lpm = 1e-6, laws.LPM_M3_S
    V1MAX, V2MIN, V2MAX, Q2 = kernel.EXT_V1MAX, kernel.EXT_V2MIN, kernel.EXT_V2MAX, kernel.EXT_Q + 1
    v1max, v2min, v2max = ext[0, V1MAX] / cc, ext[0, V2MIN] / cc, ext[0, V2MAX] / cc
    qmax = ext[0, Q2] / lpm
    assert v1max > 1.5
    assert v2min < 27.5
    assert v2max > 29.0
    assert qmax > 5.0
    assert np.abs(samples[0].q["q_i2"]).max() / lpm < 5.0  # the small lane stays inside
    keys = ["upper_chamber.volume_range_cc", "lower_chamber.volume_range_cc",
            "lower_chamber.volume_range_cc", "track.paths.1.flow_range_lpm"]  # fmt: skip
    assert [p[0] for p in probs] == keys
    far = [(v1max - 1.5) * cc, (27.5 - v2min) * cc, (v2max - 29.0) * cc, (qmax - 5) * lpm]
    assert_allclose([p[1] for p in probs], far, rtol=1e-9)
    where = "at f = 15 Hz, X = 0.3 mm"
    assert probs[0][2] == (
        f"the upper chamber law (Eq. 15) was fitted on V1 = 0..1.5 cc; the state reaches V1 = "
        f"{v1max:.4g} cc {where}, t = {ext[1, V1MAX] / w:.4g} s into the cycle")  # fmt: skip
    assert probs[1][2] == (
        f"the lower chamber law (Eq. 16) was fitted on V2 = 27.5..29 cc; the state reaches "
        f"V2 = {v2min:.4g} cc {where}, t = {ext[1, V2MIN] / w:.4g} s into the cycle")  # fmt: skip
    assert probs[2][2].endswith(
        f"V2 = {v2max:.4g} cc {where}, t = {ext[1, V2MAX] / w:.4g} s into the cycle"
    )
    assert probs[3][2] == (
        f"the track law of path N2 was fitted up to |q| = 5 lpm; the flow reaches "
        f"{qmax:.4g} lpm {where}, t = {ext[1, Q2] / w:.4g} s into the cycle")  # fmt: skip
    assert range_problems(damped, sol) == []  # the file's own ranges hold this orbit


@pytest.mark.parametrize(
    ("code", "says"),
    [
        (1, "the lower chamber law (Eq. 16, lower_chamber) is defined for V2 > 0 only; the state "
            "reaches V2 = -0.5 cc at"),
        (2, "the integration failed: a value became non-finite at"),
        (3, "the integration failed: the step control needed too many steps (more than the "
            "cycle's budget of 20000 accepted steps) at"),
    ],
)  # fmt: skip
def test_a_failed_cycle_says_where(damped, monkeypatch, code, says):
    """The kernel's failure status (code, θ, V2) becomes a DomainError naming f, X, the time
    t = θ/ω into the numbered cycle and the stroke x = X sin θ there (for V2 ≤ 0 also V̄2 and
    A_p X, in cc)."""
    eq = equilibrium(damped)
    theta = 1.0

    def fake(s, X, y_guess, *, on_failure, **kw):
        on_failure(0, np.array([code, theta, -0.5e-6, 0.0]), X[0], 3)

    monkeypatch.setattr(periodic, "periodic_states", fake)
    with pytest.raises(DomainError) as err:
        solve.solve_frequency(damped, eq, 20.0, np.array([2e-3]))
    msg = str(err.value)
    t = theta / (2 * np.pi * 20.0)
    where = (f"at f = 20 Hz, X = 2 mm, t = {t:.6g} s into integrated cycle 3 "
             f"(x = {2 * np.sin(theta):.4g} mm)")  # fmt: skip
    assert msg.startswith(says)
    assert where in msg
    if code == 1:
        assert msg.endswith(
            f"(V̄2 = {eq.V2_m3 / 1e-6:.4g} cc, A_p X = {5.027e-3 * 2e-3 / 1e-6:.4g} cc)"
        )


def test_solve_frequency_passes_its_documented_defaults_and_keeps_the_results(damped, monkeypatch):
    """Without options: 5 harmonics (F_T0 and 5 sine, 5 cosine terms), the periodic solver's
    default tolerances, 60 cycles, no reuse, and the force scale (k_r + A_p² dp1/dV1) X; the
    periodic solver's own outputs (states, matrix, evaluations, counters) are returned as they
    came."""
    eq = equilibrium(damped)
    seen = {}
    real = periodic.periodic_states

    def spy(s, X, y_guess, **kw):
        seen.update(kw, s=s, X=X, y_guess=y_guess)
        seen["out"] = real(s, X, y_guess, **kw)
        return seen["out"]

    monkeypatch.setattr(periodic, "periodic_states", spy)
    X2 = np.array([0.1e-3, 0.2e-3])
    sol = solve.solve_frequency(damped, eq, 12.0, X2)
    assert seen["harmonics"] == 5
    assert seen["tol"] == periodic.DEFAULT_TOL
    assert seen["rtol"] == periodic.DEFAULT_RTOL
    assert seen["max_cycles"] == 60
    assert seen["reuse"] is False
    assert seen["matrix"] is None
    assert seen["h0"] is None
    assert seen["backend"] is None
    assert callable(seen["on_failure"])
    assert seen["s"].frequency_hz == 12.0
    assert_allclose(seen["X"], X2, rtol=0)
    assert_allclose(seen["y_guess"], 0.0)
    assert seen["y_guess"].shape == (2, 3)
    assert_allclose(seen["force_scale"], force_scale(seen["s"], X2), rtol=1e-15)
    assert sol.coef.shape == (2, 11)
    assert sol.harmonics == 5
    po = seen["out"]
    for name in ("y0", "extremes", "cycles", "delta_F", "residual", "converged", "steps",
                 "h_next", "matrix", "evaluations"):  # fmt: skip
        assert getattr(sol, name) is getattr(po, name), name
    assert sol.system is seen["s"]
    assert_allclose(sol.X, X2, rtol=0)
    # options given are passed on
    guess = sol.y0.copy()
    solve.solve_frequency(damped, eq, 12.0, X2, y_guess=guess, h0=np.full(2, 0.01), harmonics=2,
                          tol=1e-8, rtol=1e-9, max_cycles=7, backend="python", matrix=sol.matrix,
                          reuse=True)  # fmt: skip
    assert seen["y_guess"] is guess
    assert_allclose(seen["h0"], 0.01)
    assert (seen["harmonics"], seen["tol"], seen["rtol"], seen["max_cycles"]) == (2, 1e-8, 1e-9, 7)
    assert seen["backend"] == "python"
    assert seen["matrix"] is sol.matrix
    assert seen["reuse"] is True


def test_sampled_cycle_is_the_same_on_the_interpreted_backend(solved):
    """sample_cycle on the interpreted kernel (the same source as the compiled one) gives the
    compiled kernel's samples, to rounding (1e-9 of each signal's range: the two backends'
    floating-point operations are ordered alike but not bit-identical everywhere)."""
    sol = solved[1]
    py = sample_cycle(sol, 0, 64, 1e-8, backend="python")
    nb = sample_cycle(sol, 0, 64, 1e-8)
    for a, b in ((py.F_T, nb.F_T), (py.p1, nb.p1), (py.V1, nb.V1), (py.q["q_i2"], nb.q["q_i2"])):
        assert_allclose(a, b, rtol=0, atol=1e-9 * np.ptp(b))


def test_sample_cycle_runs_on_the_backend_asked_for(solved, monkeypatch):
    """The backend argument reaches the kernel (the backends agree, so only the call can tell)."""
    seen = []
    real = kernel.cycle

    def spy(*args, **kw):
        seen.append(kw.get("backend"))
        return real(*args, **kw)

    monkeypatch.setattr(kernel, "cycle", spy)
    sample_cycle(solved[1], 0, 16, 1e-8, backend="python")
    sample_cycle(solved[1], 0, 16, 1e-8)
    assert seen == ["python", None]
