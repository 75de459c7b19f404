"""The time-history comparator against analytic truth (synthetic records, no simulator)."""

import io

import numpy as np
import pytest
from compare_synth import F_HZ, HARMONICS, X_M, force, record
from numpy.testing import assert_allclose

from hydromount.compare import compare_histories
from hydromount.datasets.timehistory import TimeHistory
from hydromount.errors import InputError

K_TRUE = HARMONICS[0][1] / X_M  # Eq. 34: K = F̂_1/X = 600 N/mm
PHI_TRUE = HARMONICS[0][2]  # φ_K = φ_1 = 35°
PURE = ((1, 300.0, np.radians(35.0)),)  # a first harmonic alone, for closed-form scores


def test_record_against_itself_is_perfect():
    m = record(cycles=4.6)
    d = compare_histories(m, m).to_dict()
    # identical samples: every error is zero to rounding (1e-9 is far above float error)
    for key in ("K_error_percent", "phi_error_deg", "loop_area_error_percent"):
        assert_allclose(d[key], 0.0, atol=1e-9)
    assert_allclose(d["loop_shape_distance"], 0.0, atol=1e-12)
    for sig in ("F_T", "p1"):
        assert_allclose(d[sig]["nrmse"], 0.0, atol=1e-12)
        assert_allclose(d[sig]["fit_percent"], 100.0, atol=1e-9)
    assert_allclose([d["harmonic_ratio_2"], d["harmonic_ratio_3"]], 1.0, rtol=1e-9)
    assert_allclose(d["p1_min_error_kPa"], 0.0, atol=1e-12)
    # the truth the records were made with (Eq. 34)
    assert_allclose(d["measured"]["K_N_per_mm"], K_TRUE * 1e-3, rtol=1e-9)
    assert_allclose(d["measured"]["phi_K_deg"], 35.0, rtol=1e-9)
    assert d["measured"]["cycles_used"] == 4


def test_whole_prediction_shifted_in_time_is_lined_up():
    # The prediction starts a quarter period later in its cycle, at another sample rate:
    # lining it up on its own x removes the shift, leaving only the linear-interpolation error
    # of its 256 samples per cycle, h²/8 |F''| ≈ 8e-5 of the amplitude (on_phase's note).
    m = record(cycles=3.4)
    p = record(cycles=5, samples_per_cycle=256, start_phase=np.pi / 2, source="predicted")
    d = compare_histories(m, p).to_dict()
    assert_allclose(d["K_error_percent"], 0.0, atol=1e-9)  # both from their own samples
    assert_allclose(d["phi_error_deg"], 0.0, atol=1e-9)
    assert d["F_T"]["nrmse"] < 1e-4
    assert d["F_T"]["fit_percent"] > 99.98


def test_force_shifted_by_a_quarter_period():
    # meas F = F̂ sin(ψ + φ), pred F = F̂ sin(ψ + φ + π/2) against the same x, φ = 35°:
    #   φ error = +90°, K error = 0;
    #   pred − meas has amplitude |e^{jπ/2} − 1| F̂ = √2 F̂, so rms = F̂; range(meas) = 2F̂:
    #   nrmse = 1/2 (× 2F̂/ptp(samples): the samples miss the exact peaks by ~1e-4);
    #   fit = 100 (1 − F̂ / (F̂/√2)) = 100 (1 − √2) = −41.42 %;
    #   W = π F̂ X sin φ → π F̂ X cos φ: area error = 100 (cot φ − 1) = +42.81 %;
    #   loops: ellipses of the same size rotated in phase (not asserted beyond > 0).
    phi = PURE[0][2]
    m = record(cycles=6, harmonics=PURE)
    p = record(cycles=6, harmonics=((1, 300.0, phi + np.pi / 2),), source="predicted")
    d = compare_histories(m, p).to_dict()
    # 1e-9 relative: sampled whole cycles make these sums exact to rounding
    assert_allclose(d["phi_error_deg"], 90.0, rtol=1e-9)
    assert_allclose(d["K_error_percent"], 0.0, atol=1e-9)
    assert_allclose(d["F_T"]["nrmse"], 0.5 * 600.0 / np.ptp(m.F_T), rtol=1e-9)
    assert_allclose(d["F_T"]["fit_percent"], 100 * (1 - np.sqrt(2)), rtol=1e-9)
    assert_allclose(d["loop_area_error_percent"], 100 * (1 / np.tan(phi) - 1), rtol=1e-9)
    assert d["loop_shape_distance"] > 0.1


def test_prediction_scaled_by_1_1():
    # pred F = 1.1 meas F (all harmonics), same x:
    #   K error = +10 %, φ error = 0, area error = +10 %, harmonic ratios 1.1;
    #   ‖meas − pred‖ = 0.1 ‖meas‖ and mean(meas) = 0 → fit = 90 %;
    #   pure first harmonic: nrmse = 0.1 (F̂/√2) / (2F̂) = 0.1 / (2√2) = 0.035355
    #   (× 2F̂/ptp(samples), as above).
    m = record(cycles=5)
    h11 = tuple((k, 1.1 * a, ph) for k, a, ph in HARMONICS)
    d = compare_histories(m, record(cycles=5, harmonics=h11, source="predicted")).to_dict()
    assert_allclose(d["K_error_percent"], 10.0, rtol=1e-9)
    assert_allclose(d["phi_error_deg"], 0.0, atol=1e-9)
    assert_allclose(d["loop_area_error_percent"], 10.0, rtol=1e-9)
    assert_allclose([d["harmonic_ratio_2"], d["harmonic_ratio_3"]], 1.1, rtol=1e-9)
    assert_allclose(d["F_T"]["fit_percent"], 90.0, rtol=1e-9)
    assert_allclose(d["p1"]["fit_percent"], 100.0, rtol=1e-9)  # p1 was not scaled
    pure = record(cycles=5, harmonics=PURE)
    pure11 = record(cycles=5, harmonics=((1, 330.0, PURE[0][2]),), source="predicted")
    assert_allclose(
        compare_histories(pure, pure11).to_dict()["F_T"]["nrmse"],
        0.1 / (2 * np.sqrt(2)) * 600.0 / np.ptp(pure.F_T),
        rtol=1e-9,
    )


def test_spring_loop_shape_distance_scaled_by_1_1():
    # Pure springs: the measured loop is the segment v = u (u = x/X, v = F/half range), the
    # predicted one v = 1.1 u.  A point (u, u) lies |1.1u − u| / √(1 + 1.1²) from that line,
    # and its foot (0.95 u) is inside the segment; the mean of |sin ψ| over whole cycles is
    # 2/π (to O(1/N²) = 3e-5 for 200 samples per cycle), so the distance = 0.1 (2/π)/√2.21.
    m = record(cycles=4, harmonics=((1, 300.0, 0.0),))
    p = record(cycles=4, harmonics=((1, 330.0, 0.0),), source="predicted")
    d = compare_histories(m, p).to_dict()
    assert_allclose(d["loop_shape_distance"], 0.1 * (2 / np.pi) / np.sqrt(2.21), rtol=1e-4)


def test_spring_loop_has_no_area_and_damper_loop_pi_F_X():
    spring = record(cycles=3, harmonics=((1, 300.0, 0.0),))
    damper = record(cycles=3, harmonics=((1, 300.0, np.pi / 2),), samples_per_cycle=150)
    s = compare_histories(spring, spring).to_dict()["measured"]
    d = compare_histories(damper, damper).to_dict()["measured"]
    # spring F = kx: the closed trapezoid sum telescopes to 0 (rounding of 0.24 J terms)
    assert_allclose(s["loop_area_J"], 0.0, atol=1e-12)
    assert_allclose(s["loss_angle_energy_deg"], 0.0, atol=1e-9)
    # damper F = F̂ cos ψ: W = π F̂ X exactly once the polygon factor sin(h)/h is removed
    # (loop_area's note); 1e-9 relative is rounding only
    assert_allclose(d["loop_area_J"], np.pi * 300.0 * X_M, rtol=1e-9)
    assert_allclose(d["phi_K_deg"], 90.0, rtol=1e-9)


def test_nonlinear_x_work_is_flagged():
    # x with a 4 % second harmonic (under the 5 % limit) against an F_T with a strong second
    # harmonic in quadrature with it: ∮F dx picks up the work of the second harmonics,
    # π·2·X2·F̂2 sin(Δ) = π X · 2·0.04·200 = 16 π X, next to π X F̂1 sin φ1 = 88.7 π X, so
    # asin(104.7/300) = 20.4° against φ_K = 17.2°: more than 2° apart.
    m = record(cycles=4, harmonics=((1, 300.0, 0.3), (2, 200.0, 0.2)))
    psi = 2 * np.pi * F_HZ * m.t
    m.x = X_M * (np.sin(psi) + 0.04 * np.sin(2 * psi + 0.2 - np.pi / 2))
    d = compare_histories(m, m).to_dict()
    assert d["loss_angle_flag"] is True
    assert d["measured"]["loss_angle_flag"] is True
    plain = compare_histories(record(cycles=4), record(cycles=4)).to_dict()
    assert plain["loss_angle_flag"] is False


@pytest.mark.parametrize(
    "case",
    [
        pytest.param({"cycles": 3.4}, id="3.4 cycles"),
        pytest.param({"cycles": 7.3, "samples_per_cycle": 137.3, "t_start": 1.234}, id="resampled"),
        pytest.param({"cycles": 2.05, "samples_per_cycle": 1000.0, "start_phase": 2.0}, id="fast"),
        pytest.param({"noise": (0.005, 0.002), "cycles": 20.5}, id="noisy"),
    ],
)
def test_K_and_phi_do_not_depend_on_length_rate_or_noise(case):
    # Truth K = 600 N/mm, φ_K = 35° to 0.1 %.  Noise: 0.5 % of F̂_1 on F_T and 0.2 % of X on x
    # (a 16-bit analyser's floor), ~4000 samples: std of F̂_1/F̂_1 and of φ (rad) is
    # √(0.005² + 0.002²) √(2/N) ≈ 1.2e-4, so 0.1 % of K and of φ (6.1e-4 rad) is ≥ 5 σ.
    case = dict(case)
    noise = case.pop("noise", None)
    th = record(**case)
    if noise:
        rng = np.random.default_rng(20261213)
        th.F_T = th.F_T + noise[0] * 300.0 * rng.standard_normal(th.t.size)
        th.x = th.x + noise[1] * X_M * rng.standard_normal(th.t.size)
    d = compare_histories(th, record(cycles=5, source="predicted")).to_dict()
    assert_allclose(d["measured"]["K_N_per_mm"], K_TRUE * 1e-3, rtol=1e-3)
    assert_allclose(d["measured"]["phi_K_deg"], 35.0, rtol=1e-3)
    assert_allclose(d["measured"]["frequency_hz"], F_HZ, rtol=1e-4)
    if noise:  # noise is not taken for a transient: all whole cycles are used
        assert d["measured"]["cycles_used"] == 20


def _transient_record() -> TimeHistory:
    """12 cycles; F_T carries a decaying free oscillation (τ = 2 cycles, 50 % of F̂_1, at 1.3 f)
    and x ramps up with τ = 0.7 cycle, as a rig that starts and logs at once."""
    th = record(cycles=12)
    t = th.t
    w = 2 * np.pi * F_HZ
    ramp = 1 - np.exp(-t * F_HZ / 0.7)
    th.x = th.x * ramp
    th.F_T = force(w * t) * ramp + 150.0 * np.exp(-t * F_HZ / 2.0) * np.sin(1.3 * w * t)
    return th


def test_record_starting_in_a_transient_uses_the_settled_cycles():
    th = _transient_record()
    d = compare_histories(th, record(cycles=5, source="predicted")).to_dict()
    used = d["measured"]["cycles_used"]
    # the free oscillation falls to 1 % of the harmonics (0.5 e^{-k/2} · O(1) ≤ 0.01) after
    # about 7 cycles; later cycles carry < 0.3 % of it, so K and φ are true to 0.5 %
    assert 3 <= used <= 6
    assert_allclose(d["measured"]["K_N_per_mm"], K_TRUE * 1e-3, rtol=5e-3)
    assert_allclose(d["measured"]["phi_K_deg"], 35.0, rtol=5e-3)
    # the whole record would be off by far more: what the settledness test is for
    from hydromount.simulate.fourier import fourier_filter

    whole = fourier_filter(th.t, th.F_T, F_HZ, 5).amplitude[0] / X_M
    assert abs(whole / K_TRUE - 1) > 0.03


def test_mean_of_F_T_is_removed_unless_kept():
    # a piezo transducer (measured, no DC) against a prediction with F_T0 = −40 N
    m = record(cycles=4)
    p = record(cycles=4, mean_n=-40.0, source="predicted")
    d = compare_histories(m, p).to_dict()
    assert_allclose(d["F_T"]["fit_percent"], 100.0, rtol=1e-9)
    assert_allclose(d["predicted"]["F_T_mean_N"], -40.0, rtol=1e-9)
    kept = compare_histories(m, p, keep_mean=True).to_dict()
    # kept: pred − meas = −40 N everywhere; ‖meas‖ = √(Σ F̂_m²/2) per sample
    rms = np.sqrt(sum(a**2 for _m, a, _p in HARMONICS) / 2)
    assert_allclose(kept["F_T"]["fit_percent"], 100 * (1 - 40.0 / rms), rtol=1e-6)
    assert kept["keep_mean"] is True


def test_p1_is_null_when_one_side_lacks_it():
    res = compare_histories(record(cycles=3), record(cycles=3, with_p1=False))
    d = res.to_dict()
    assert d["p1"] is None
    assert d["p1_min_error_kPa"] is None
    assert d["predicted"]["p1_min_kPa"] is None
    assert "p1 min [kPa]" in res.summary()
    # the figure has the F_T row only (time history + loop), and saves to a file-like object
    buf = io.BytesIO()
    fig = res.plot(buf)
    assert buf.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len([ax for ax in fig.axes if ax.get_ylabel() == "F_T [N]"]) == 2
    assert not [ax for ax in fig.axes if ax.get_ylabel() == "p1 [kPa]"]


def test_under_one_cycle_is_an_error():
    with pytest.raises(InputError, match=r"<measured record>: the record covers 0\.80 cycles"):
        compare_histories(record(cycles=0.8), record(cycles=3))


def test_x_not_sinusoidal_is_an_error():
    # a triangle wave leaves 12 % rms residual after its best sine (its harmonics 1/9, 1/25,
    # ... of the fundamental: √(Σ 1/n⁴) over odd n ≥ 3 = √(π⁴/96 − 1) = 0.121; 0.120 as
    # sampled), over the 5 % limit
    th = record(cycles=4)
    psi = 2 * np.pi * F_HZ * th.t
    th.x = X_M * 2 / np.pi * np.arcsin(np.sin(psi))
    with pytest.raises(InputError, match=r"x is not sinusoidal: the sine fit leaves 12\.[01] %"):
        compare_histories(th, record(cycles=3))


def test_frequency_off_its_metadata_is_an_error():
    th = record(cycles=6, frequency_hz=10.5, metadata_hz=10.0)
    with pytest.raises(InputError, match=r"x oscillates at 10\.5 Hz but the metadata says 10 Hz"):
        compare_histories(th, record(cycles=3))
    # 1.5 % off is within the 2 % tolerance and is simply measured
    ok = record(cycles=6, frequency_hz=10.15, metadata_hz=10.0)
    d = compare_histories(ok, record(cycles=3)).to_dict()
    assert_allclose(d["measured"]["frequency_hz"], 10.15, rtol=1e-9)


def test_long_record_off_its_metadata_by_1_5_percent_is_still_fitted():
    # 120 cycles: the metadata seed sits 1.8 side lobes from the true ω; the spectral seed finds it
    th = record(cycles=120, samples_per_cycle=40, frequency_hz=10.15, metadata_hz=10.0)
    d = compare_histories(th, record(cycles=3)).to_dict()
    assert_allclose(d["measured"]["frequency_hz"], 10.15, rtol=1e-9)
    assert_allclose(d["measured"]["K_N_per_mm"], K_TRUE * 1e-3, rtol=1e-9)


def test_too_few_samples_per_cycle_is_an_error():
    with pytest.raises(InputError, match="samples per cycle cannot resolve 5 harmonics"):
        compare_histories(record(cycles=4, samples_per_cycle=10), record(cycles=3))


def test_flat_x_and_non_finite_values_are_errors():
    flat = record(cycles=3)
    flat.x = np.zeros_like(flat.t)
    with pytest.raises(InputError, match=r"column 'x': x is not sinusoidal: .* inf %"):
        compare_histories(flat, record(cycles=3))
    bad = record(cycles=3)
    bad.F_T[10] = np.nan
    with pytest.raises(InputError, match="column 'F_T': has non-finite values"):
        compare_histories(bad, record(cycles=3))


def test_a_record_with_everything_a_rig_does():
    # 15 Hz at 2048 samples/s with ±0.1-sample jitter, 7.7 cycles starting at t = 0.3 s in a
    # transient (60 N free oscillation at 1.2 f, τ = 1.5 cycles), an LVDT offset of 2 mm with
    # 0.3 % noise, F_T with a −1200 N preload and 2 N noise, metadata 15.1 Hz (0.7 % off),
    # against a prediction at 256 samples/cycle starting at another phase.  What is left: the
    # transient's tail in the cycles the 1 % settledness test accepts (≤ 1 % of the harmonics,
    # averaged over the cycles used) plus noise: K to 0.5 %, φ_K to 0.3°, fit above 98 %.
    rng = np.random.default_rng(7)
    f = 15.0
    n = round(7.7 * 2048 / f)
    t = 0.3 + (np.arange(n) + rng.uniform(-0.1, 0.1, n)) / 2048
    psi = 2 * np.pi * f * t + 0.4
    th = record(cycles=3, frequency_hz=f, metadata_hz=15.1)
    th.t = t
    th.x = 2e-3 + X_M * np.sin(psi) + 0.003 * X_M * rng.standard_normal(n)
    free = 60 * np.exp(-(t - 0.3) * f / 1.5) * np.sin(1.2 * 2 * np.pi * f * t)
    th.F_T = -1200 + force(psi) + free + 2 * rng.standard_normal(n)
    th.signals = {}
    pred = record(cycles=5, frequency_hz=f, samples_per_cycle=256, start_phase=2.0)
    d = compare_histories(th, pred).to_dict()
    assert abs(d["K_error_percent"]) < 0.5
    assert abs(d["phi_error_deg"]) < 0.3
    assert d["F_T"]["fit_percent"] > 98.0
    assert d["measured"]["cycles_used"] < 7  # the start was left out
    assert_allclose(d["measured"]["F_T_mean_N"], -1200.0, atol=1.0)
    assert_allclose(d["measured"]["frequency_hz"], f, rtol=1e-4)
