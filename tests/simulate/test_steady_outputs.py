"""SteadyState's derived outputs against its own arrays and against computations done here:
the Eq. 34–36 quantities, the energy identity with a decoupler and with gas, the time-history
tiling, to_dict / summary in their units, steady_state's messages, frequency_rtol's rule."""

import json
import warnings
from dataclasses import replace

import numpy as np
import pytest

from hydromount.datasets import load_params
from hydromount.errors import ConvergenceWarning, RangeWarning
from hydromount.simulate import equilibrium, steady_state
from hydromount.simulate.steady import RTOL_KNEE_HZ, frequency_rtol
from hydromount.simulate.steady_result import _channel_code, _finite_or_none

F, X = 12.0, 0.8e-3


@pytest.fixture(scope="module")
def ss(params_n):
    return steady_state(params_n, F, X, samples_per_cycle=64)


@pytest.fixture(scope="module")
def dense(params_n):
    return steady_state(params_n, F, X, samples_per_cycle=4096)


@pytest.fixture(scope="module")
def dec():
    return steady_state(
        load_params("kim-singh-1993-N-decoupler"), 20.0, 1e-3, samples_per_cycle=256
    )


@pytest.fixture(scope="module")
def gas():
    # rtol 1e-10: the energy identity below is checked where the integration error is far
    # below its bound (at the default 1e-8 this point closes to 1.5e-6, over 15 points of
    # 5-45 Hz, 0.3-2 mm to a median 3e-7 and at most 7e-6)
    return steady_state(
        load_params("kim-singh-1993-N-gas"), 20.0, 1e-3, samples_per_cycle=256, rtol=1e-10
    )


def test_frequency_rtol_rule():
    """rtol up to the 100 Hz knee, then rtol (100 Hz / f)^2."""
    assert RTOL_KNEE_HZ == 100.0
    assert frequency_rtol(1e-8, 1.0) == 1e-8
    assert frequency_rtol(1e-8, 100.0) == 1e-8
    assert frequency_rtol(1e-8, 200.0) == pytest.approx(2.5e-9, rel=1e-15)
    assert frequency_rtol(2e-8, 1000.0) == pytest.approx(2e-10, rel=1e-15)
    assert isinstance(frequency_rtol(1, 50), float)


def test_eq_34_36_quantities_from_the_harmonics_and_q(ss, dense):
    """K = F̂_T1 / X, φ_K = φ_1, F_T0 = the mean (Eq. 34, 28); Q_j = |Q_j*|, φ_qj its angle
    (Eqs. 35-36); and the harmonics are those of the sampled F_T (numpy's FFT of 4096 samples:
    1e-5 of F̂_T1, the trapped-air kinks limit the sampled filter)."""
    h = ss.harmonics
    assert ss.K_N_m == h.amplitude[0] / X
    assert ss.phi_K_rad == h.phase[0]
    assert ss.F_T0_N == h.mean
    assert ss.Q_i1_m2 == abs(ss.Q[0])
    assert ss.phi_qi1_rad == np.angle(ss.Q[0])
    assert ss.Q_i2_m2 == abs(ss.Q[1])
    assert ss.phi_qi2_rad == np.angle(ss.Q[1])
    assert ss.Q_i1_m2 != ss.Q_i2_m2
    np.testing.assert_array_equal(ss.q_i1, ss.q["q_i1"])
    np.testing.assert_array_equal(ss.q_i2, ss.q["q_i2"])
    c = np.fft.rfft(dense.F_T[:-1]) / 4096
    z1 = 2j * c[1]  # y = A sin(θ + φ): rfft coefficient N A e^{jφ} / (2j)
    assert abs(z1) / X == pytest.approx(dense.K_N_m, rel=1e-5)
    assert np.angle(z1) == pytest.approx(dense.phi_K_rad, abs=1e-5)
    assert c[0].real == pytest.approx(dense.F_T0_N, abs=1e-5 * dense.harmonics.amplitude[0])
    # the Q's: q̂ against ẋ = Xω cos θ (Eq. 35), from the sampled flow
    w = 2 * np.pi * F
    qhat = 2j * np.fft.rfft(dense.q_i1[:-1])[1] / 4096
    np.testing.assert_allclose(qhat / (1j * X * w), dense.Q[0], rtol=1e-4)


def test_one_path_track_has_no_second_q(params_n):
    """A one-path track: Q_i2 and φ_qi2 are 0 (no path), and the dict has path 1 only."""
    p = replace(params_n, track=params_n.track[:1])
    one = steady_state(p, F, X, samples_per_cycle=16)
    assert len(one.Q) == 1
    assert one.Q_i2_m2 == 0.0
    assert one.phi_qi2_rad == 0.0
    d = one.to_dict()
    assert "Q_i1_cm2" in d
    assert "Q_i2_cm2" not in d
    assert d["path1_name"] == "N1"


def test_p1_extremes_cover_the_samples(dense, ss):
    """p1_min / p1_max are at least as extreme as every sample of the stored cycle (they take
    the integrator's steps and the samples); with 64 samples they still reach the extremes of
    4096 (the steps' extremes: within 1 %)."""
    for s in (dense, ss):
        assert s.p1_min_pa <= s.p1.min()
        assert s.p1_max_pa >= s.p1.max()
    assert dense.p1_min_pa == dense.p1.min() or dense.p1_min_pa < dense.p1.min()
    assert ss.p1_min_pa == pytest.approx(dense.p1.min(), rel=1e-2)
    assert ss.p1_max_pa == pytest.approx(dense.p1.max(), rel=1e-2)


def test_energy_identity_with_a_decoupler_and_with_gas(ss, dec, gas):
    """∮F_T dx equals the dissipation, now including the plate's damping and the gas model's
    loss (each a few % of it here, so leaving one out breaks the balance by far more than the
    1e-6 allowed; the integrator closes it to ~1e-8 here, the gas model's at rtol 1e-10 to
    ~4e-10)."""
    for s in (ss, dec, gas):
        parts = sum(s.losses_J.values())
        assert s.dissipated_J == pytest.approx(parts, rel=1e-15)
        assert abs(s.energy_balance) < 1e-6
        assert s.energy_balance == (s.loop_area_J - s.dissipated_J) / s.loop_area_J
    assert dec.losses_J["decoupler"] > 1e-3 * dec.loop_area_J
    assert gas.losses_J["gas"] > 1e-3 * gas.loop_area_J
    assert list(ss.losses_J) == ["track", "rubber"]  # no component beyond the base model's
    assert replace(ss, loop_area_J=0.0).energy_balance == 0.0  # no work: no ratio


def test_decoupler_and_gas_outputs_against_their_samples(dec, gas):
    """X_d is the first harmonic of the plate's sampled travel (FFT of 256 samples: 1e-3);
    the gas model's mean free air is the cycle mean of its samples (1e-3); the dict and the
    summary give them in mm and cc."""
    c = np.fft.rfft(dec.outputs["x_d"][:-1]) / 256
    assert dec.values["X_d"] == pytest.approx(2 * abs(c[1]), rel=1e-3)
    assert gas.values["gas_mean"] == pytest.approx(gas.outputs["gas"][:-1].mean(), rel=1e-3)
    d = dec.to_dict()
    assert d["X_d_mm"] == pytest.approx(dec.values["X_d"] * 1e3, rel=1e-15)
    assert "gas_mean_cc" not in d
    x_d_mm = dec.values["X_d"] * 1e3
    line = f"  X_d = {x_d_mm:.5g} mm (the decoupler plate's first-harmonic amplitude)"
    assert line in dec.summary()
    g = gas.to_dict()
    assert "X_d_mm" not in g
    assert g["gas_mean_cc"] == pytest.approx(gas.values["gas_mean"] * 1e6, rel=1e-15)
    assert g["gas_min_cc"] == pytest.approx(gas.outputs["gas"].min() * 1e6, rel=1e-15)
    assert g["gas_max_cc"] == pytest.approx(gas.outputs["gas"].max() * 1e6, rel=1e-15)
    assert g["gas_min_cc"] < g["gas_mean_cc"] < g["gas_max_cc"]
    assert g["gas_loss_J"] == gas.losses_J["gas"]
    n_cc, mean_cc = gas.outputs["gas"] * 1e6, gas.values["gas_mean"] * 1e6
    loss = gas.losses_J["gas"]
    summary = gas.summary()
    assert f"  gas over the cycle: {n_cc.min():.4g} .. {n_cc.max():.4g} cc (free air" in summary
    assert f"  gas_mean = {mean_cc:.5g} cc (the cycle's mean free air n" in summary
    assert f"  dissipated by gas {loss:.4g} J" in summary
    for s, extra in ((dec, "x_d"), (gas, "gas")):
        th = s.to_timehistory(cycles=2)
        a = s.outputs[extra]
        np.testing.assert_array_equal(th.signals[extra][:256], a[:-1])
        np.testing.assert_array_equal(th.signals[extra][256:], a)
    assert (
        dec.to_timehistory().metadata["model"]
        == "Kim & Singh (1993) Eqs. 14, 19-26 with a decoupler"
    )
    assert gas.to_timehistory().metadata["model"] == (
        "Kim & Singh (1993) Eqs. 14, 19-26 with gas release (docs/gas-release.md)"
    )


def test_timehistory_tiles_whole_cycles(ss, params_n):
    """to_timehistory(n): n copies of the stored cycle end to end (sample k·N + m is sample m
    of the cycle), t from 0 to n T in steps of T / N, x = X sin ωt, one more sample at n T;
    n < 1 gives one cycle; the stored sampling unless asked otherwise."""
    n_s = len(ss.t) - 1
    period = 1 / F
    th = ss.to_timehistory(cycles=3)
    assert len(th.t) == 3 * n_s + 1
    np.testing.assert_allclose(th.t, np.arange(3 * n_s + 1) * period / n_s, rtol=0, atol=1e-15)
    assert th.t[-1] == 3 * period
    np.testing.assert_allclose(th.x, X * np.sin(2 * np.pi * F * th.t), rtol=0, atol=1e-18)
    for k in range(3):
        np.testing.assert_array_equal(th.F_T[k * n_s : (k + 1) * n_s], ss.F_T[:-1])
        for name, a in (("p1", ss.p1), ("p2", ss.p2), ("V1", ss.V1), ("V2", ss.V2),
                        ("q_i1", ss.q_i1), ("q_i2", ss.q_i2)):  # fmt: skip
            np.testing.assert_array_equal(th.signals[name][k * n_s : (k + 1) * n_s], a[:-1])
    assert th.F_T[-1] == ss.F_T[-1]
    assert th.signals["p1"][-1] == ss.p1[-1]
    assert set(th.signals) == {"p1", "p2", "V1", "V2", "q_i1", "q_i2"}
    assert (th.frequency_hz, th.amplitude_m) == (F, X)
    assert th.source == "predicted"
    assert th.channel == "N"
    assert th.preload_n == params_n.operating.preload_N
    assert th.metadata == {"params": "kim-singh-1993-N",
                           "model": "Kim & Singh (1993) Eqs. 14, 19-26",
                           "generator": "hydromount simulate"}  # fmt: skip
    assert len(ss.to_timehistory(cycles=0).t) == n_s + 1
    assert len(ss.to_timehistory().t) == n_s + 1  # one cycle by default
    # paths of no common channel code: the channel is the set's name
    assert replace(ss, path_names=("N1", "A1")).to_timehistory().channel == "kim-singh-1993-N"
    one = ss.to_timehistory(samples_per_cycle=n_s)
    np.testing.assert_array_equal(one.F_T, ss.F_T)
    re = ss.to_timehistory(samples_per_cycle=32)
    assert len(re.t) == 33
    # resampled: the same orbit at every other 2nd sample of the 64 (re-integrated: 1e-6)
    np.testing.assert_allclose(re.F_T, ss.F_T[::2], rtol=0, atol=1e-6 * np.ptp(ss.F_T))
    df = ss.to_pandas()
    assert len(df) == n_s + 1
    np.testing.assert_allclose(df["t [s]"], ss.t, rtol=1e-12)


def test_to_dict_summary_and_repr_in_their_units(ss):
    """to_dict: mm, N/mm, degrees, kPa, per-harmonic m from 1, the convergence block; it is
    JSON (no NaN); summary and repr print the same numbers."""
    d = json.loads(json.dumps(ss.to_dict(), allow_nan=False))
    h = ss.harmonics
    assert d["params"] == "kim-singh-1993-N"
    assert d["frequency_Hz"] == F
    assert d["amplitude_mm"] == pytest.approx(0.8, rel=1e-15)
    assert d["equilibrium"] == ss.equilibrium.to_dict()
    assert d["F_T0_N"] == ss.F_T0_N
    assert [e["m"] for e in d["harmonics"]] == [1, 2, 3, 4, 5]
    for m, e in enumerate(d["harmonics"]):
        assert e["amplitude_N"] == h.amplitude[m]
        assert e["phase_deg"] == pytest.approx(np.degrees(h.phase[m]), rel=1e-15)
    assert d["K_N_per_mm"] == pytest.approx(ss.K_N_m / 1e3, rel=1e-15)
    assert d["phi_K_deg"] == pytest.approx(np.degrees(ss.phi_K_rad), rel=1e-15)
    assert d["p1_min_kPa"] == pytest.approx(ss.p1_min_pa / 1e3, rel=1e-15)
    assert d["p1_max_kPa"] == pytest.approx(ss.p1_max_pa / 1e3, rel=1e-15)
    assert d["loop_area_J"] == ss.loop_area_J
    assert d["dissipated_J"] == ss.dissipated_J
    assert d["convergence"] == {"converged": True, "cycles": ss.cycles, "delta_F": ss.delta_F,
                                "residual": ss.residual, "tol": 1e-7,
                                "steps_per_cycle": ss.steps_per_cycle}  # fmt: skip
    for j, name in enumerate(("N1", "N2")):
        assert d[f"path{j + 1}_name"] == name
        assert d[f"Q_i{j + 1}_cm2"] == pytest.approx(abs(ss.Q[j]) * 1e4, rel=1e-15)
        assert d[f"phi_qi{j + 1}_deg"] == pytest.approx(np.degrees(np.angle(ss.Q[j])), rel=1e-15)
    assert "X_d_mm" not in d
    assert "gas_mean_cc" not in d
    lines = ss.summary().splitlines()
    assert lines[0] == "steady state of kim-singh-1993-N at f = 12 Hz, X = 0.8 mm"
    assert lines[1] == f"  F_T0 = {ss.F_T0_N:.4g} N (mean, Eq. 28)"
    assert lines[2] == "   m   F_Tm [N]   phi_m [deg]"
    for m in range(5):
        assert lines[3 + m] == (
            f"  {m + 1:2d} {h.amplitude[m]:10.4g} {np.degrees(h.phase[m]):12.3f}"
        )
    assert lines[8] == (
        f"  K     = {ss.K_N_m / 1e3:.5g} N/mm,  phi_K = {np.degrees(ss.phi_K_rad):.4f} deg"
    )
    assert lines[9] == (
        f"  Q_i1 (N1) = {abs(ss.Q[0]) * 1e4:.5g} cm^2,  "
        f"phi_qi1 = {np.degrees(np.angle(ss.Q[0])):.3f} deg"
    )
    assert lines[10].startswith("  Q_i2 (N2) = ")
    assert lines[11] == (
        f"  p1 min/max = {ss.p1_min_pa / 1e3:.4g} / {ss.p1_max_pa / 1e3:.4g} kPa (abs)"
    )
    assert lines[12] == f"  loop area {ss.loop_area_J:.5g} J, dissipated {ss.dissipated_J:.5g} J"
    assert lines[13] == (
        f"  convergence: converged after {ss.cycles} cycles; cycle-to-cycle change of F_T "
        f"{ss.delta_F:.1e}, periodicity residual {ss.residual:.1e} (tol 1e-07); "
        f"{ss.steps_per_cycle} steps/cycle"
    )
    assert len(lines) == 14
    assert repr(ss) == (
        f"SteadyState(params='kim-singh-1993-N', frequency_Hz=12, amplitude_mm=0.8, "
        f"K_N_mm={ss.K_N_m / 1e3:.6g}, phi_K_deg={np.degrees(ss.phi_K_rad):.6g}, converged=True)"
    )
    assert replace(ss, params_name=None).summary().startswith("steady state of mount at")


def test_small_helpers():
    """JSON-safe numbers (inf and NaN: None); the channel code shared by the path names."""
    assert _finite_or_none(np.inf) is None
    assert _finite_or_none(np.nan) is None
    assert _finite_or_none(2.5) == 2.5
    assert _channel_code(("N1", "N2")) == "N"
    assert _channel_code(("A1",)) == "A"
    assert _channel_code(("N1", "A1")) is None
    assert _channel_code(("1", "2")) is None  # no letters: no code
    assert _channel_code(()) is None


def test_arguments_messages_and_given_equilibrium(params_n, params_a):
    """f and X must be positive (NaN too is refused); a given static state is used as is; the
    ConvergenceWarning gives the point, the tol and the last changes; a RangeWarning names its
    key, once."""
    for f, x in ((0.0, 1e-3), (-1.0, 1e-3), (np.nan, 1e-3), (10.0, 0.0), (10.0, -1e-3),
                 (10.0, np.nan)):  # fmt: skip
        with pytest.raises(ValueError, match=r"^frequency and amplitude must be positive$"):
            steady_state(params_n, f, x)
    eq = equilibrium(params_n, "exact")
    s = steady_state(params_n, 8.0, 0.3e-3, eq=eq, equilibrium_method="paper",
                     samples_per_cycle=8)  # fmt: skip
    assert s.equilibrium is eq
    with pytest.warns(ConvergenceWarning) as rec:
        nc = steady_state(params_n, 15.0, 0.5e-3, max_cycles=2, samples_per_cycle=8)
    assert str(rec[0].message) == (
        f"the steady state at f = 15 Hz, X = 0.5 mm did not converge to tol 1e-07 in 2 cycles "
        f"(cycle-to-cycle change of F_T {nc.delta_F:.1e}, periodicity residual "
        f"{nc.residual:.1e}); its K and phi_K are those of the last cycle"
    )
    assert "\n  convergence: NOT converged after 2 cycles; " in nc.summary()
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        steady_state(params_a, 30.0, 1e-3, samples_per_cycle=8)
    msgs = [str(w.message) for w in rec if issubclass(w.category, RangeWarning)]
    assert len(msgs) == len(set(msgs))
    a1 = [m for m in msgs if "path A1" in m]
    assert len(a1) == 1
    assert a1[0].endswith("(track.paths.0.flow_range_lpm)")


def test_fields_from_the_parameter_set(ss, params_n):
    """The state carries its set's name, p_atm, preload and path names, and x = X sin ωt on the
    stored times; the convergence fields are the solver's (converged below tol)."""
    assert ss.params_name == "kim-singh-1993-N"
    assert ss.p_atm_pa == params_n.operating.p_atm_pa
    assert ss.preload_n == params_n.operating.preload_N
    assert ss.path_names == ("N1", "N2")
    assert type(ss.frequency_hz) is float
    assert type(ss.amplitude_m) is float
    np.testing.assert_allclose(ss.x, X * np.sin(2 * np.pi * F * ss.t), rtol=0, atol=1e-18)
    assert ss.t[0] == 0.0
    assert ss.t[-1] == pytest.approx(1 / F, rel=1e-12)
    assert ss.converged is True
    assert ss.tol == 1e-7
    assert ss.delta_F < ss.tol
    assert ss.residual < ss.tol
    assert type(ss.cycles) is int
    assert type(ss.steps_per_cycle) is int
    assert ss.steps_per_cycle > 20


def test_defaults_low_frequency_and_60_cycles(params_n):
    """Any f > 0 is a test point (0.5 Hz: below 1 Hz too); without max_cycles at most 60
    cycles are integrated (tol 0 is never met), said by a ConvergenceWarning."""
    low = steady_state(params_n, 0.5, 1e-3, samples_per_cycle=8)
    assert low.converged
    with pytest.warns(ConvergenceWarning, match="in 60 cycles"):
        nc = steady_state(params_n, 12.0, 0.8e-3, tol=0.0, samples_per_cycle=8)
    assert nc.cycles == 60
    assert not nc.converged


def test_plot_draws_this_state_to_the_path(ss, monkeypatch, tmp_path):
    """plot(path): plots.plot_steady_state of this state and that path (recorded, not drawn)."""
    import hydromount.simulate.plots as plots

    drawn = []
    monkeypatch.setattr(plots, "plot_steady_state", lambda *a: drawn.append(a) or "fig")
    assert ss.plot(tmp_path / "f.png") == "fig"
    assert ss.plot() == "fig"
    assert drawn[0][0] is ss
    assert drawn[0][1] == tmp_path / "f.png"
    assert drawn[1] == (ss, None)
