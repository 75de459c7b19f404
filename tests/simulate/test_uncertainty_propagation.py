"""The uncertainty band's propagation against independent computations: the covariance's root
(R Rᵀ = Σ), the band against a finite-difference Jacobian (var K = S Σ Sᵀ), one-sided steps
where one side leaves the valid range, the Monte-Carlo check against its own draws repeated by
hand, and the band's summary numbers, text and CSV on made-up values."""

import warnings
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from hydromount.datasets import load_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import ConvergenceWarning, InputError, RangeWarning
from hydromount.simulate import sweep
from hydromount.simulate import uncertainty as unc
from hydromount.simulate.uncertainty import SweepBand, sweep_uncertainty

FREQS, AMPS = [8.0, 20.0], [1e-3]
#: Two sweeps of the same set agree to the periodic solver's tolerance, not to the bit (its start
#: guesses may differ): 1e-7 of F_T per cycle; 1e-6 of K leaves room (measured 5e-8).
KTOL = 1e-6


@pytest.fixture(scope="module")
def base():
    """Code N with b_r = 150 N s/m (so that b_r − σ stays valid)."""
    p = load_params("kim-singh-1993-N")
    return replace(p, rubber=replace(p.rubber, damping_N_s_m=150.0))


@pytest.fixture(scope="module")
def power(base):
    """Path 1 on the power law with n = 2.9 (valid for 1 ≤ n ≤ 3)."""
    t1, t2 = base.track
    t1 = replace(t1, law="power", k_kPa_per_lpm_n=0.529, exponent=2.9, k_kPa_per_lpm2=None)
    return replace(base, track=(t1, t2))


def _K(params, values=None):
    r = sweep(params.with_values(values or {}), FREQS, AMPS)
    return r.K, r.phi_K


def test_root_reproduces_the_covariance_along_principal_directions():
    """R Rᵀ = Σ for entries of magnitudes 1e-9 to 1e3; R's columns divided by σ are orthogonal
    eigenvectors of the correlation matrix (scaled by √λ); a singular Σ (rank 2 of 3) keeps 2."""
    sd = np.array([1e-9, 3.0, 1e3])
    corr = np.array([[1.0, -0.6, 0.2], [-0.6, 1.0, 0.3], [0.2, 0.3, 1.0]])
    cov = corr * np.outer(sd, sd)
    R = unc._root(cov)
    assert R.shape == (3, 3)
    assert_allclose((R @ R.T) / np.outer(sd, sd), corr, atol=1e-12)
    U = R / sd[:, None]
    gram = U.T @ U
    assert_allclose(gram, np.diag(np.linalg.eigvalsh(corr)), atol=1e-12)
    v = np.array([1.0, 2.0, -1.0]) * sd  # three entries moving together: rank 1
    cov1 = np.outer(v, v) + np.diag([0.0, 0.0, 0.0])
    w = np.array([0.0, 1.0, 1.0]) * sd
    cov2 = cov1 + np.outer(w, w)  # rank 2
    R2 = unc._root(cov2)
    assert R2.shape == (3, 2)
    assert_allclose((R2 @ R2.T) / np.outer(sd, sd), cov2 / np.outer(sd, sd), atol=1e-12)


def test_ratio_range_over_the_positive_denominators():
    """min and max of a/b where b > 0 (b = 0 left out), NaN when no b is positive."""
    assert unc._ratio_range(np.array([2.0, 3.0, 6.0]), np.array([1.0, 0.0, 4.0])) == (1.5, 2.0)
    lo, hi = unc._ratio_range(np.array([1.0]), np.array([0.0]))
    assert np.isnan(lo)
    assert np.isnan(hi)
    assert type(unc._ratio_range(np.array([2.0]), np.array([1.0]))[0]) is float


def test_band_is_the_jacobian_times_the_covariance(base):
    """Two correlated entries (b_r: σ 20 N s/m; V̄_air: σ 0.002 cc; r = −0.4): K_std² and
    φ_std² equal diag(S Σ Sᵀ) with S from central differences entry by entry (steps of 0.1 σ),
    and dK, dφ are S: the band's principal ±1σ steps see the same slopes up to the curvature
    over ±1σ (measured: 0.07 % in the σ's, up to 1.5 % in the slopes of φ_K on V̄_air), so 3 %
    for the slopes and 0.5 % for the σ's (a lost factor 2 or a lost direction moves them 30–100 %).
    """
    names = ["rubber.damping_N_s_m", "upper_chamber.trapped_air_cc"]
    sd = np.array([20.0, 0.002])
    cov = np.array([[1.0, -0.4], [-0.4, 1.0]]) * np.outer(sd, sd)
    band = sweep_uncertainty(base, FREQS, AMPS, names=names, cov=cov)
    theta = np.array([base.get(n) for n in names])
    S_K, S_phi = [], []
    for j, n in enumerate(names):
        h = 0.1 * sd[j]
        kp, pp = _K(base, {n: theta[j] + h})
        km, pm = _K(base, {n: theta[j] - h})
        S_K.append((kp - km) / (2 * h))
        S_phi.append((pp - pm) / (2 * h))
    S_K, S_phi = np.stack(S_K, -1), np.stack(S_phi, -1)  # (nf, na, p)
    var_K = np.einsum("...i,ij,...j->...", S_K, cov, S_K)
    var_phi = np.einsum("...i,ij,...j->...", S_phi, cov, S_phi)
    assert band.K_std.shape == (2, 1)
    assert_allclose(band.K_std, np.sqrt(var_K), rtol=5e-3)
    assert_allclose(band.phi_std, np.sqrt(var_phi), rtol=5e-3)
    assert_allclose(band.dK, S_K, rtol=3e-2)
    assert_allclose(band.dphi, S_phi, rtol=3e-2)
    assert band.names == names
    assert band.sources == {n: "given" for n in names}
    assert_array_equal(band.covariance, cov)
    assert_allclose(band.nominal.K, _K(base)[0], rtol=KTOL)
    assert band.K_std_mc is None
    assert band.samples_used == 0
    assert band.seconds > 0


def test_one_sided_steps_where_the_other_side_is_invalid(base, power):
    """b_r = 150 ± 200 N s/m: b_r − σ < 0 is refused, so the band is the one-sided difference
    K(θ + σ) − K(θ); n = 2.9 ± 0.2: n + σ > 3 is refused, so the difference is taken downward
    and the sensitivity is −(K(θ − σ) − K(θ)) / σ (its sign kept)."""
    up = sweep_uncertainty(base, FREQS, AMPS, names=["rubber.damping_N_s_m"], cov=[[200.0**2]])
    k0, p0 = _K(base)
    k1, p1 = _K(base, {"rubber.damping_N_s_m": 350.0})
    assert_allclose(up.K_std, np.abs(k1 - k0), atol=KTOL * k0.max())
    assert_allclose(up.phi_std, np.abs(p1 - p0), atol=KTOL)
    assert_allclose(up.dK[..., 0], (k1 - k0) / 200.0, atol=KTOL * k0.max() / 200.0)
    name = "track.paths.0.exponent"
    dn = sweep_uncertainty(power, FREQS, AMPS, names=[name], cov=[[0.04]])
    k0, p0 = _K(power)
    k1, p1 = _K(power, {name: 2.7})
    assert_allclose(dn.K_std, np.abs(k1 - k0), atol=KTOL * k0.max())
    assert_allclose(dn.dK[..., 0], -(k1 - k0) / 0.2, atol=KTOL * k0.max() / 0.2)
    assert_allclose(dn.dphi[..., 0], -(p1 - p0) / 0.2, atol=KTOL / 0.2)
    with pytest.raises(InputError) as info:
        sweep_uncertainty(power, FREQS, AMPS, names=[name], cov=[[2.0**2]])
    assert info.value.message == (
        "cannot step the parameters by one standard deviation along principal direction 1: "
        "both steps leave the model's valid range"
    )


def test_a_given_covariance_is_checked(base):
    """A matrix without names, of the wrong shape, or naming an entry the set lacks: each
    refused with its exact message."""
    with pytest.raises(InputError) as info:
        sweep_uncertainty(base, FREQS, AMPS, cov=np.eye(1))
    assert info.value.message == "a covariance matrix needs the names of its entries"
    two = ["rubber.damping_N_s_m", "rubber.stiffness_N_m"]
    with pytest.raises(InputError) as info:
        sweep_uncertainty(base, FREQS, AMPS, names=two, cov=np.eye(3))
    assert info.value.message == "covariance must be 2×2, got (3, 3)"
    with pytest.raises(InputError, match=r"rubber\.nope"):
        sweep_uncertainty(base, FREQS, AMPS, names=["rubber.nope"], cov=np.eye(1))


def test_monte_carlo_is_the_sample_deviation_of_its_own_draws(base):
    """V̄_air = 0.025 ± 0.02 cc: the seeded draws θ + σ z (z from default_rng(seed)), repeated
    by hand; those ≤ 0 are left out and counted, and K_std_mc, φ_std_mc are the sample standard
    deviations (ddof 1) of the others' sweeps."""
    name = "upper_chamber.trapped_air_cc"
    band = sweep_uncertainty(base, FREQS, AMPS, names=[name], cov=[[0.02**2]], samples=12, seed=5)
    rng = np.random.default_rng(5)
    draws = 0.025 + 0.02 * np.array([rng.standard_normal(1)[0] for _ in range(12)])
    ok = draws[draws > 0]
    assert 0 < (draws <= 0).sum() < 10  # the seed draws some invalid ones
    assert band.samples_left_out == (draws <= 0).sum()
    assert band.samples_used == ok.size
    Ks, phis = zip(*(_K(base, {name: v}) for v in ok), strict=True)
    # (the spread is ~1e-2 of K, so KTOL of K is 1e-4 of it)
    assert_allclose(band.K_std_mc, np.std(Ks, axis=0, ddof=1), rtol=1e-4)
    assert_allclose(band.phi_std_mc, np.std(phis, axis=0, ddof=1), rtol=1e-4)
    d = band.to_dict()
    assert d["samples_used"] == ok.size
    assert d["mc_over_linear_K_std"] == list(unc._ratio_range(band.K_std_mc, band.K_std))


def test_monte_carlo_with_too_few_valid_draws_says_how_many_left(base, power):
    """n = 2.9 with σ = 3: nearly every draw leaves 1 ≤ n ≤ 3; fewer than two valid draws is
    an error that counts them (the count repeated from the same seed)."""
    name = "track.paths.0.exponent"
    nominal = sweep(power, FREQS, AMPS)
    z = np.zeros((1, 2, 1))
    band = SweepBand(nominal, [name], np.array([[9.0]]), {name: "given"}, z[0], z[0], z, z)
    rng = np.random.default_rng(1)
    draws = 2.9 + 3.0 * np.array([rng.standard_normal(1)[0] for _ in range(4)])
    bad = int(((draws < 1) | (draws > 3)).sum())
    assert bad >= 3
    with pytest.raises(InputError) as info:
        unc._monte_carlo(band, power, np.array([2.9]), 4, 1, {})
    assert info.value.message == f"Monte-Carlo: {bad} of 4 draws left the model's valid range"


def test_sweeps_of_the_steps_hide_range_and_convergence_warnings(base):
    """At 30 Hz, 2 mm V1 leaves the upper law's fitted 7.07 cc (a RangeWarning), and one cycle
    (max_cycles = 1) does not converge (a ConvergenceWarning): the band's own sweeps hide both
    (pytest turns any warning into an error), with the sweep's numbers."""
    with pytest.warns(RangeWarning):
        ref = sweep(base, [30.0], [2e-3])
    got = unc._sweep_at(base, {"rubber.damping_N_s_m": 150.0}, [30.0], [2e-3], {})
    assert_allclose(got.K, ref.K, rtol=KTOL)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)
        with pytest.warns(ConvergenceWarning):
            ref = sweep(base, [20.0], [1e-3], max_cycles=1)
    got = unc._sweep_at(base, {}, [20.0], [1e-3], {"max_cycles": 1})
    assert not got.converged.any()
    assert_allclose(got.K, ref.K, rtol=KTOL)


def _made_up(base, mc):
    nominal = sweep(base, FREQS, [0.5e-3, 1e-3])
    K = nominal.K
    # widest relative band at 8 Hz, 1 mm (the stiffer 20 Hz points have the widest absolute
    # ones, so ranking by K_std or K_std · K would point elsewhere)
    K_std = K * np.array([[0.01, 0.05], [0.04, 0.03]])
    phi_std = np.radians([[0.5, 1.5], [0.2, 0.1]])
    z = np.zeros((2, 2, 2))
    cov = np.array([[4.0, 0.0], [0.0, 1e-6]])
    names = ["rubber.damping_N_s_m", "upper_chamber.trapped_air_cc"]
    sources = {names[0]: "given", names[1]: "provenance.dynamic_fit"}
    band = SweepBand(nominal, names, cov, sources, K_std, phi_std, z, z, seconds=2.5)
    if mc:
        band.K_std_mc = K_std * np.array([[1.1, 0.9], [1.0, 1.05]])
        band.phi_std_mc = phi_std * np.array([[0.8, 1.2], [1.0, 1.0]])
        band.samples_used, band.samples_left_out = 48, 2
    return band


def test_summary_numbers_and_text_of_a_made_up_band(base):
    """to_dict: each entry's σ = √Σ_jj and source, the widest relative K band (5 % at 8 Hz,
    1 mm), the widest φ band in degrees (1.5°), the MC/linear ratio range (0.9..1.1 and
    0.8..1.2); summary: the same numbers as text."""
    band = _made_up(base, mc=True)
    d = band.to_dict()
    assert d["uncertain"] == {
        "rubber.damping_N_s_m": {"stderr": 2.0, "source": "given"},
        "upper_chamber.trapped_air_cc": {"stderr": 1e-3, "source": "provenance.dynamic_fit"},
    }
    assert d["max_K_std_percent"] == pytest.approx(5.0, rel=1e-12)
    assert d["max_K_std_at"] == {"frequency_Hz": 8.0, "amplitude_mm": 1.0}
    K = band.nominal.K
    assert np.unravel_index(np.argmax(band.K_std * K), K.shape) != (0, 1)
    assert np.unravel_index(np.argmax(band.K_std), K.shape) != (0, 1)
    assert d["max_phi_K_std_deg"] == pytest.approx(1.5, rel=1e-12)
    assert (d["samples_used"], d["samples_left_out"], d["seconds"]) == (48, 2, 2.5)
    assert_allclose(d["mc_over_linear_K_std"], [0.9, 1.1], rtol=1e-12)
    assert_allclose(d["mc_over_linear_phi_K_std"], [0.8, 1.2], rtol=1e-12)
    text = band.summary().splitlines()
    assert text == [
        "uncertainty band of kim-singh-1993-N from 2 uncertain entries (2.5 s):",
        "  rubber.damping_N_s_m: ±2 (given)",
        "  upper_chamber.trapped_air_cc: ±0.001 (provenance.dynamic_fit)",
        "  widest K band: ±5 % (1σ) at 8 Hz, 1 mm; widest phi_K band ±1.5 deg",
        "  Monte-Carlo check (48 draws, 2 left out): MC/linearized sigma of K 0.900..1.100, of "
        "phi_K 0.800..1.200",
    ]
    plain = _made_up(base, mc=False)
    assert "mc_over_linear_K_std" not in plain.to_dict()
    assert len(plain.summary().splitlines()) == 4
    assert set(plain.columns()) == {"K_std", "phi_K_std"}
    cols = band.columns()
    assert list(cols) == ["K_std", "phi_K_std", "K_std_mc", "phi_K_std_mc"]
    assert_array_equal(cols["K_std"], band.K_std.ravel())  # frequency-major, as the sweep's rows
    assert_array_equal(cols["phi_K_std_mc"], band.phi_std_mc.ravel())


def test_csv_of_a_made_up_band(base, tmp_path):
    """The band columns in N/mm and degrees after DESIGN's, the metadata naming the entries and
    the band's kind; without Monte-Carlo only the linearized columns."""
    band = _made_up(base, mc=True)
    path = band.to_csv(tmp_path / "b.csv")
    lines = path.read_text().splitlines()
    assert "# params: kim-singh-1993-N" in lines
    assert "# source: predicted" in lines
    assert "# generator: hydromount sweep --uncertainty" in lines
    assert "# uncertain: rubber.damping_N_s_m, upper_chamber.trapped_air_cc" in lines
    assert ("# band: 1 sigma, linearized (K_std, phi_K_std); Monte-Carlo of 48 draws "
            "(K_std_mc, phi_K_std_mc)") in lines  # fmt: skip
    rows = [ln for ln in lines if not ln.startswith("#")]
    header = rows[0].split(",")
    assert header[-4:] == ["K_std [N/mm]", "phi_K_std [deg]", "K_std_mc [N/mm]",
                           "phi_K_std_mc [deg]"]  # fmt: skip
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    assert_allclose(data[:, -4], band.K_std.ravel() / 1e3, rtol=1e-9)
    assert_allclose(data[:, -3], np.degrees(band.phi_std.ravel()), rtol=1e-9)
    assert_allclose(data[:, -2], band.K_std_mc.ravel() / 1e3, rtol=1e-9)
    assert_allclose(data[:, -1], np.degrees(band.phi_std_mc.ravel()), rtol=1e-9)
    assert_allclose(read_sweep(path).values["K"], band.nominal.K.ravel(), rtol=1e-9)
    plain = _made_up(base, mc=False).to_csv(tmp_path / "p.csv").read_text().splitlines()
    assert "# band: 1 sigma, linearized (K_std, phi_K_std)" in plain
    assert next(ln for ln in plain if not ln.startswith("#")).split(",")[-2:] == [
        "K_std [N/mm]", "phi_K_std [deg]"]  # fmt: skip
    anon = _made_up(base, mc=False)
    anon.nominal.params_name = None
    text = anon.to_csv(tmp_path / "a.csv").read_text()
    assert "# params:" not in text
    assert anon.summary().startswith("uncertainty band of mount from 2")


def test_a_step_whose_sweep_fails_is_left_out_like_an_invalid_one(base):
    """F̄ = −1200 ± 1150 N: at −50 N the static V̄2 is 1.3 cc and a 1 mm stroke empties the lower
    chamber (the sweep fails with a DomainError), so the band is the one-sided difference
    K(θ + σ) − K(θ), finite."""
    name = "operating.preload_N"
    band = sweep_uncertainty(base, FREQS, AMPS, names=[name], cov=[[1150.0**2]])
    k0 = _K(base)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RangeWarning)  # V1 beyond 7.07 cc at 20 Hz: known
        k1 = sweep(base.with_values({name: -2350.0}), FREQS, AMPS).K
    assert np.isfinite(band.K_std).all()
    assert_allclose(band.K_std, np.abs(k1 - k0), atol=KTOL * k0.max())


def test_monte_carlo_defaults_and_its_smallest_sample(base):
    """The seed defaults to 0 (the same draws as seed=0 given); one draw cannot give a standard
    deviation (refused); the band's seconds are the call's own wall time."""
    import time

    name = "rubber.damping_N_s_m"
    kw = dict(names=[name], cov=[[20.0**2]])
    t0 = time.perf_counter()
    a = sweep_uncertainty(base, FREQS, AMPS, samples=3, **kw)
    wall = time.perf_counter() - t0
    b = sweep_uncertainty(base, FREQS, AMPS, samples=3, seed=0, **kw)
    assert_array_equal(a.K_std_mc, b.K_std_mc)
    assert 0 < a.seconds <= wall
    with pytest.raises(InputError):
        sweep_uncertainty(base, FREQS, AMPS, samples=1, **kw)
    # two draws are enough: their sample deviation is |K1 − K2| / √2
    two = sweep_uncertainty(base, FREQS, AMPS, samples=2, seed=4, **kw)
    rng = np.random.default_rng(4)
    d = 150.0 + 20.0 * np.array([rng.standard_normal(1)[0] for _ in range(2)])
    k1, k2 = (_K(base, {name: v})[0] for v in d)
    assert two.samples_used == 2
    assert_allclose(two.K_std_mc, np.abs(k1 - k2) / np.sqrt(2), rtol=1e-3)


def test_a_numerically_singular_correlation_is_cut_at_1e_12():
    """Two entries with r = 1 − 1e-12 (eigenvalue 1e-12 of 2: below 1e-12 × the largest) keep
    one direction; r = 1 − 1e-10 keeps both."""
    sd = np.array([2.0, 5.0])
    for r, cols in ((1 - 1e-12, 1), (1 - 1e-10, 2)):
        cov = np.array([[1.0, r], [r, 1.0]]) * np.outer(sd, sd)
        assert unc._root(cov).shape == (2, cols)
