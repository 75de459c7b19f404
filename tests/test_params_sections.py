"""Parameter sections read, checked, converted and written back: each test's known truth is
the paper (Eqs. 15-16, Table 1), hand arithmetic of a unit conversion, a round trip through
``to_dict``/``from_dict``, or the documented rule that an error names the dotted key (and the
file) and says what was expected (docs/formats.md)."""

import copy

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hydromount.datasets import load_params, save_params
from hydromount.errors import InputError
from hydromount.params import (
    Chamber,
    EquilibriumOverride,
    Fluid,
    MountParams,
    Operating,
    Rubber,
    TrackPath,
)

LPM = 1e-3 / 60.0  # one litre per minute [m^3/s], by hand
UPPER = {  # Eq. (15) as the N file writes it
    "exponents": [1.0, 7.0 / 6.0],
    "coefficients_kPa": [-6.4, 29.2],
    "volume_range_cc": [0.0, 7.07],
    "trapped_air_cc": 0.025,
}


def _raises(call, key, message, file=None):
    """The InputError of ``call`` names ``key`` (and ``file``) and says ``message``, exactly."""
    with pytest.raises(InputError) as info:
        call()
    e = info.value
    assert e.key == key, str(e)
    assert e.file == file, str(e)
    assert e.message == message, str(e)
    return e


@pytest.fixture(scope="module")
def n_set():
    return load_params("kim-singh-1993-N")


@pytest.fixture
def n_dict(n_set):
    return n_set.to_dict()


# --------------------------------------------------------------------------- Fluid
def test_fluid_default_is_the_papers_glycol_and_density_must_be_positive():
    """Section 2: ρ = 1059 kg/m^3; ρ > 0 (open bound) and unknown keys are errors."""
    assert Fluid().density_kg_m3 == 1059.0
    assert Fluid.from_dict({"density_kg_m3": 0.5}).density_kg_m3 == 0.5  # any ρ > 0 here
    _raises(lambda: Fluid.from_dict({"density_kg_m3": 0.0}), "fluid.density_kg_m3",
            "0.0 is out of range: expected > 0.0")  # fmt: skip
    _raises(lambda: Fluid.from_dict({"density_kg_m3": 1000.0, "rho": 1.0}), "fluid.rho",
            "unknown key; the keys read here are: density_kg_m3")  # fmt: skip
    assert Fluid(998.0).to_dict() == {"density_kg_m3": 998.0}


def test_default_prefixes_name_the_sections_of_a_whole_file(n_dict):
    """An error in fluid, rubber, operating or equilibrium read as part of a file names the
    section's own dotted key and the file."""
    cases = [
        ("fluid", "density_kg_m3", "fluid.density_kg_m3"),
        ("rubber", "piston_area_m2", "rubber.piston_area_m2"),
        ("operating", "p_atm_kPa", "operating.p_atm_kPa"),
    ]
    for section, key, dotted in cases:
        d = copy.deepcopy(n_dict)
        d[section][key] = "x"
        _raises(lambda d=d: MountParams.from_dict(d, file="m.toml"), dotted,
                "expected a number, got 'x'", "m.toml")  # fmt: skip
    d = copy.deepcopy(n_dict)
    d["equilibrium"] = {"V2_cc": 0.0}
    _raises(lambda: MountParams.from_dict(d, file="m.toml"), "equilibrium.V2_cc",
            "0.0 is out of range: expected > 0.0", "m.toml")  # fmt: skip
    # a section read alone gets the same name by default
    _raises(lambda: TrackPath.from_dict({"length_cm": 1.0}), "track.paths.0.name",
            "missing (required)")  # fmt: skip
    _raises(lambda: Chamber.from_dict({}), "chamber.exponents", "missing (required)")


# --------------------------------------------------------------------------- Chamber
def test_chamber_laws_are_eq_15_in_si():
    """Eq. (15) at V1 = 1 cc by hand: p − p_atm = −6.4 + 29.2 = 22.8 kPa; dp/dV = −6.4 +
    29.2·7/6 kPa/cc; C = 1/slope; the inverse returns 1 cc; ranges in m^3 are cc × 1e-6."""
    ch = Chamber.from_dict(UPPER, prefix="upper_chamber")
    assert ch.exponents == (1.0, 7.0 / 6.0)
    assert ch.coefficients_kPa == (-6.4, 29.2)
    assert ch.volume_range_cc == (0.0, 7.07)
    assert_allclose(ch.volume_range_m3, (0.0, 7.07e-6), rtol=1e-15)
    assert_allclose(ch.trapped_air_m3, 0.025e-6, rtol=1e-15)
    assert Chamber((1.0,), (1.0,), (0.0, 1.0)).trapped_air_m3 is None
    assert_allclose(ch.gauge_pa(1e-6), 22.8e3, rtol=1e-13)  # rounding of 1e-6/1e-6 only
    slope = (-6.4 + 29.2 * 7.0 / 6.0) * 1e3 / 1e-6  # Pa/m^3
    assert_allclose(ch.slope(1e-6), slope, rtol=1e-13)
    assert_allclose(ch.compliance(1e-6), 1.0 / slope, rtol=1e-13)
    assert_allclose(ch.volume_m3(22.8e3), 1e-6, rtol=1e-10)  # brentq to xtol 1e-16 m^3
    # a bracket beyond the data range: p(9 cc) lies above what the law takes on 0..7.07 cc
    p9 = (-6.4 * 9 + 29.2 * 9 ** (7 / 6)) * 1e3
    with pytest.raises(ValueError, match="outside the law's range"):
        ch.volume_m3(p9)
    assert_allclose(ch.volume_m3(p9, bracket_m3=(0.0, 10e-6)), 9e-6, rtol=1e-10)


def test_chamber_checks_name_the_key_and_what_was_expected():
    """Lengths must match the exponents; the range must rise; V̄_air > 0; the covariance is
    square of the exponents' size."""
    pre = "upper_chamber"

    def read(**change):
        d = {**UPPER, **change}
        return lambda: Chamber.from_dict(d, "u.toml", pre)

    _raises(read(coefficients_kPa=[1.0]), f"{pre}.coefficients_kPa", "expected 2 numbers, got 1",
            "u.toml")  # fmt: skip
    _raises(read(volume_range_cc=[0.0, 1.0, 2.0]), f"{pre}.volume_range_cc",
            "expected 2 numbers, got 3", "u.toml")  # fmt: skip
    _raises(read(volume_range_cc=[2.0, 2.0]), f"{pre}.volume_range_cc",
            "expected [low, high] with low < high, got [2.0, 2.0]", "u.toml")  # fmt: skip
    _raises(read(trapped_air_cc=0.0), f"{pre}.trapped_air_cc",
            "0.0 is out of range: expected > 0.0", "u.toml")  # fmt: skip
    _raises(read(stderr_kPa=[0.1]), f"{pre}.stderr_kPa", "expected 2 numbers, got 1", "u.toml")
    _raises(read(covariance_kPa2=[[1.0, 0.0, 0.0]] * 3), f"{pre}.covariance_kPa2",
            "expected 2×2, got (3, 3)", "u.toml")  # fmt: skip
    _raises(read(covariance_kPa2=[["a", "b"], ["c", "d"]]), f"{pre}.covariance_kPa2",
            "expected a square table of numbers", "u.toml")  # fmt: skip
    _raises(read(covariance_kPa2=[[1.0], [1.0, 2.0]]), f"{pre}.covariance_kPa2",
            "expected a square table of numbers", "u.toml")  # fmt: skip
    _raises(read(gas={"liquid_volume_cc": 40.0}), f"{pre}.gas.bunsen_coefficient",
            "missing (required)", "u.toml")  # fmt: skip
    _raises(read(colour="red"), f"{pre}.colour",
            "unknown key; the keys read here are: coefficients_kPa, exponents, trapped_air_cc, "
            "volume_range_cc", "u.toml")  # fmt: skip
    # the smallest V̄_air and a range from 0 are fine
    assert Chamber.from_dict({**UPPER, "trapped_air_cc": 1e-9}).trapped_air_cc == 1e-9


def test_chamber_round_trip_with_every_optional_entry():
    """from_dict(to_dict(c)) == c with standard errors, covariance (integers read as floats)
    and gas; absent entries are left out of the table."""
    gas = {"liquid_volume_cc": 40.0, "bunsen_coefficient": 0.02, "release_time_ms": 10.0,
           "absorption_time_s": 0.5, "vapour_pressure_kPa": 7.4}  # fmt: skip
    full = {**UPPER, "stderr_kPa": [0.1, 0.2], "covariance_kPa2": [[1, 2], [2, 5]], "gas": gas}
    ch = Chamber.from_dict(full)
    assert ch.stderr_kPa == (0.1, 0.2)
    assert ch.covariance_kPa2 == ((1.0, 2.0), (2.0, 5.0))
    assert all(type(x) is float for row in ch.covariance_kPa2 for x in row)
    assert ch.gas.liquid_volume_cc == 40.0
    d = ch.to_dict()
    assert d == {**full, "exponents": [1.0, 7.0 / 6.0], "covariance_kPa2": [[1.0, 2.0], [2.0, 5.0]]}
    assert Chamber.from_dict(d) == ch
    bare = Chamber.from_dict({k: UPPER[k] for k in ("exponents", "coefficients_kPa",
                                                    "volume_range_cc")})  # fmt: skip
    assert (bare.trapped_air_cc, bare.stderr_kPa, bare.covariance_kPa2, bare.gas) == (None,) * 4
    assert set(bare.to_dict()) == {"exponents", "coefficients_kPa", "volume_range_cc"}


# --------------------------------------------------------------------------- TrackPath
N1 = {"name": "N1", "length_cm": 16.1, "area_cm2": 0.2726, "k_kPa_per_lpm2": 0.529}


def test_track_law_is_table_1_in_si():
    """Table 1, N1: Δp_f = 0.529 q² (kPa, lpm): 529 Pa at 1 lpm, −4·529 Pa at −2 lpm; l, A in
    SI by hand; I = ρ l / A (Eq. 21); the law defaults to quadratic."""
    p = TrackPath.from_dict(N1)
    assert p.law == "quadratic"
    assert (p.length_m, p.area_m2) == pytest.approx((0.161, 0.2726e-4), rel=1e-15)
    a, k, n = p.law_si()
    assert (a, n) == (0.0, 2.0)
    assert_allclose(k, 0.529e3 / LPM**2, rtol=1e-14)
    assert_allclose(p.pressure_drop([LPM, -2 * LPM]), [529.0, -4 * 529.0], rtol=1e-12)
    assert_allclose(p.inertance(1059.0), 1059.0 * 0.161 / 0.2726e-4, rtol=1e-14)


def test_power_and_linear_quadratic_laws_in_si():
    """Power law k = 0.3 kPa/lpm^1.5: Δp(1 lpm) = 300 Pa, k_SI = 300 / LPM^1.5; linear-quadratic
    a = 0.2 kPa/lpm, k = 0.5 kPa/lpm²: Δp(2 lpm) = 0.4 + 2.0 kPa, a_SI = 200 / LPM."""
    n1 = {k: v for k, v in N1.items() if k != "k_kPa_per_lpm2"}
    pw = TrackPath.from_dict({**n1, "law": "power", "k_kPa_per_lpm_n": 0.3, "exponent": 1.5,
                              })  # fmt: skip
    a, k, n = pw.law_si()
    assert (a, n) == (0.0, 1.5)
    assert_allclose(k, 300.0 / LPM**1.5, rtol=1e-14)
    assert_allclose(pw.pressure_drop(-LPM), -300.0, rtol=1e-12)
    lq = TrackPath.from_dict({**N1, "law": "linear-quadratic", "linear_kPa_per_lpm": 0.2,
                              "k_kPa_per_lpm2": 0.5})  # fmt: skip
    a, k, n = lq.law_si()
    assert_allclose([a, k, n], [200.0 / LPM, 500.0 / LPM**2, 2.0], rtol=1e-14)
    assert_allclose(lq.pressure_drop(2 * LPM), 2400.0, rtol=1e-12)


def _without_none(d):
    return {k: v for k, v in d.items() if v is not None}


def test_track_path_checks_name_the_key_and_the_rule():
    """k > 0 (open), a ≥ 0 (closed), 1 ≤ n ≤ 3 (ends included), C_du > 0, σ_k ≥ 0, the law one
    of three, a range of two numbers."""
    pre = "track.paths.1"

    def read(d):
        return lambda: TrackPath.from_dict(_without_none(d), "t.toml", pre)

    power = {**N1, "law": "power", "k_kPa_per_lpm_n": 0.3, "k_kPa_per_lpm2": None}
    lq = {**N1, "law": "linear-quadratic", "linear_kPa_per_lpm": 0.0}
    _raises(read({**N1, "k_kPa_per_lpm2": 0.0}), f"{pre}.k_kPa_per_lpm2",
            "0.0 is out of range: expected > 0.0", "t.toml")  # fmt: skip
    _raises(read({**lq, "linear_kPa_per_lpm": -0.1}), f"{pre}.linear_kPa_per_lpm",
            "-0.1 is out of range: expected ≥ 0.0", "t.toml")  # fmt: skip
    assert TrackPath.from_dict(lq).law_si()[0] == 0.0  # a = 0 is the quadratic law
    for n in (0.99, 3.01):
        _raises(read({**power, "exponent": n}), f"{pre}.exponent",
                f"{n} is out of range: expected 1 ≤ n ≤ 3", "t.toml")  # fmt: skip
    for n in (1.0, 3.0):
        assert TrackPath.from_dict(_without_none({**power, "exponent": n})).exponent == n
    _raises(read({**power, "exponent": 0.0}), f"{pre}.exponent",
            "0.0 is out of range: expected 1 ≤ n ≤ 3", "t.toml")  # fmt: skip
    _raises(read({**power, "exponent": -1.0}), f"{pre}.exponent",
            "-1.0 is out of range: expected ≥ 0.0", "t.toml")  # fmt: skip
    _raises(read({**N1, "law": "cubic"}), f"{pre}.law",
            "'cubic' is not one of 'quadratic', 'power', 'linear-quadratic'", "t.toml")  # fmt: skip
    _raises(read({**N1, "discharge_coefficient": 0.0}), f"{pre}.discharge_coefficient",
            "0.0 is out of range: expected > 0.0", "t.toml")  # fmt: skip
    _raises(read({**N1, "k_stderr_kPa_per_lpm2": -1e-3}), f"{pre}.k_stderr_kPa_per_lpm2",
            "-0.001 is out of range: expected ≥ 0.0", "t.toml")  # fmt: skip
    _raises(read({**N1, "flow_range_lpm": [0.19]}), f"{pre}.flow_range_lpm",
            "expected 2 numbers, got 1", "t.toml")  # fmt: skip
    _raises(read({**N1, "linear_kPa_per_lpm": 0.1}), f"{pre}.linear_kPa_per_lpm",
            "unknown key; the keys read here are: area_cm2, k_kPa_per_lpm2, length_cm, name",
            "t.toml")  # fmt: skip
    exact = TrackPath.from_dict({**N1, "k_stderr_kPa_per_lpm2": 0.0})  # σ_k = 0: a noiseless fit
    assert exact.k_stderr_kPa_per_lpm2 == 0.0


def test_track_path_round_trip_with_every_optional_entry():
    """from_dict(to_dict(p)) == p for each law with C_du, σ_k and the flow range set."""
    extra = {"discharge_coefficient": 0.612, "k_stderr_kPa_per_lpm2": 0.01,
             "flow_range_lpm": [0.19, 23.0]}  # fmt: skip
    for d in (
        {**N1, "law": "quadratic", **extra},
        {**N1, "law": "linear-quadratic", "linear_kPa_per_lpm": 0.2, **extra},
        {**_without_none({**N1, "k_kPa_per_lpm2": None}), "law": "power",
         "k_kPa_per_lpm_n": 0.3, "exponent": 1.5, **extra},
    ):  # fmt: skip
        p = TrackPath.from_dict(d)
        assert p.to_dict() == d
        assert TrackPath.from_dict(p.to_dict()) == p
        assert p.flow_range_lpm == (0.19, 23.0)
        assert (p.discharge_coefficient, p.k_stderr_kPa_per_lpm2) == (0.612, 0.01)
    assert set(TrackPath.from_dict(N1).to_dict()) == {*N1, "law"}


# --------------------------------------------------------------------------- Rubber
def test_rubber_constants_and_table():
    """Constant k_r, b_r at every frequency; a table interpolates linearly and holds its ends;
    k̄_r is the given value, else the constant, else the lowest-frequency entry."""
    c = Rubber.from_dict({"piston_area_m2": 5.027e-3, "stiffness_N_m": 2e5, "damping_N_s_m": 0})
    assert c.damping_N_s_m == 0.0  # the paper's b_r = 0 (section 4.1)
    assert_allclose(c.stiffness([1.0, 50.0]), [2e5, 2e5])
    assert c.stiffness(np.ones((2, 3))).shape == (2, 3)
    assert_allclose(c.damping(np.array([3.0])), [0.0])
    assert c.damping(np.ones((2, 3))).shape == (2, 3)  # one b_r per frequency asked
    assert c.static_stiffness() == 2e5
    t = Rubber.from_dict({"piston_area_m2": 5e-3, "frequency_Hz": [10, 20, 40],
                          "stiffness_N_m": [1e5, 2e5, 4e5], "damping_N_s_m": [0, 100, 300],
                          "static_stiffness_N_m": 9e4})  # fmt: skip
    assert_allclose(t.stiffness([5.0, 15.0, 30.0, 80.0]), [1e5, 1.5e5, 3e5, 4e5])
    assert_allclose(t.damping([5.0, 15.0, 30.0, 80.0]), [0.0, 50.0, 200.0, 300.0])
    assert t.static_stiffness() == 9e4
    t0 = Rubber(5e-3, (1e5, 2e5), (0.0, 1.0), (10.0, 20.0))
    assert t0.static_stiffness() == 1e5
    assert Rubber(5e-3, 3e5, 0.0, static_stiffness_N_m=2.5e5).static_stiffness() == 2.5e5
    for r in (c, t, t0):
        assert Rubber.from_dict(r.to_dict()) == r
    assert t.to_dict() == {"piston_area_m2": 5e-3, "frequency_Hz": [10.0, 20.0, 40.0],
                           "stiffness_N_m": [1e5, 2e5, 4e5], "damping_N_s_m": [0.0, 100.0, 300.0],
                           "static_stiffness_N_m": 9e4}  # fmt: skip


def test_rubber_checks_name_the_key():
    """Frequencies strictly increasing; k_r, b_r ≥ 0 (0 allowed); A_p > 0, k̄_r > 0."""
    base = {"piston_area_m2": 5e-3, "frequency_Hz": [10.0, 20.0],
            "stiffness_N_m": [1e5, 2e5], "damping_N_s_m": [0.0, 0.0]}  # fmt: skip

    def read(**change):
        return lambda: Rubber.from_dict({**base, **change}, "r.toml")

    _raises(read(frequency_Hz=[10.0, 10.0]), "rubber.frequency_Hz",
            "expected strictly increasing frequencies", "r.toml")  # fmt: skip
    _raises(read(frequency_Hz=[20.0, 10.0]), "rubber.frequency_Hz",
            "expected strictly increasing frequencies", "r.toml")  # fmt: skip
    _raises(read(stiffness_N_m=[1e5]), "rubber.stiffness_N_m", "expected 2 numbers, got 1",
            "r.toml")  # fmt: skip
    _raises(read(damping_N_s_m=[1.0]), "rubber.damping_N_s_m", "expected 2 numbers, got 1",
            "r.toml")  # fmt: skip
    for change in ({"stiffness_N_m": [-1.0, 1e5]}, {"damping_N_s_m": [0.0, -1.0]}):
        _raises(read(**change), "rubber.stiffness_N_m",
                "expected non-negative stiffness and damping", "r.toml")  # fmt: skip
    assert Rubber.from_dict({**base, "stiffness_N_m": [0.0, 1e5]}).stiffness_N_m == (0.0, 1e5)
    _raises(read(colour=1), "rubber.colour",
            "unknown key; the keys read here are: damping_N_s_m, frequency_Hz, piston_area_m2, "
            "stiffness_N_m", "r.toml")  # fmt: skip
    const = {"piston_area_m2": 5e-3, "stiffness_N_m": 0.0, "damping_N_s_m": 0.0}
    assert Rubber.from_dict(const).stiffness_N_m == 0.0
    _raises(lambda: Rubber.from_dict({**const, "stiffness_N_m": -1.0}), "rubber.stiffness_N_m",
            "-1.0 is out of range: expected ≥ 0.0")  # fmt: skip
    _raises(lambda: Rubber.from_dict({**const, "damping_N_s_m": -1.0}), "rubber.damping_N_s_m",
            "-1.0 is out of range: expected ≥ 0.0")  # fmt: skip
    _raises(lambda: Rubber.from_dict({**const, "piston_area_m2": 0.0}), "rubber.piston_area_m2",
            "0.0 is out of range: expected > 0.0")  # fmt: skip
    _raises(lambda: Rubber.from_dict({**const, "static_stiffness_N_m": 0.0}),
            "rubber.static_stiffness_N_m", "0.0 is out of range: expected > 0.0")  # fmt: skip
    _raises(
        lambda: Rubber.from_dict({**const, "colour": 1}),
        "rubber.colour",
        "unknown key; the keys read here are: damping_N_s_m, piston_area_m2, stiffness_N_m",
    )


# --------------------------------------------------------------------------- Operating, overrides
def test_operating_defaults_are_the_papers_and_p_atm_converts_to_pa():
    """F̄ = −1200 N (section 1.2), p_atm = 101.325 kPa; p_atm_pa = kPa × 1000; p_atm > 0."""
    op = Operating()
    assert (op.preload_N, op.p_atm_kPa) == (-1200.0, 101.325)
    assert Operating(500.0, 99.0).p_atm_pa == pytest.approx(99e3, rel=1e-15)
    assert Operating.from_dict({"preload_N": 300, "p_atm_kPa": 95}).to_dict() == {
        "preload_N": 300.0,
        "p_atm_kPa": 95.0,
    }
    _raises(lambda: Operating.from_dict({"preload_N": 0.0, "p_atm_kPa": 0.0}),
            "operating.p_atm_kPa", "0.0 is out of range: expected > 0.0")  # fmt: skip
    _raises(lambda: Operating.from_dict({"preload_N": 0.0, "p_atm_kPa": 1.0, "g": 9.8}),
            "operating.g", "unknown key; the keys read here are: p_atm_kPa, preload_N")  # fmt: skip


def test_equilibrium_override_entries_and_emptiness():
    """V̄1 may be negative (trapped air), V̄2 > 0, p̄ > 0; any one entry makes it non-empty."""
    assert EquilibriumOverride().is_empty
    for one in ({"V1_cc": -0.01}, {"V2_cc": 2.0}, {"p_kPa": 95.0}):
        o = EquilibriumOverride.from_dict(one)
        assert not o.is_empty
        assert o.to_dict() == one
        assert EquilibriumOverride.from_dict(o.to_dict()) == o
    _raises(lambda: EquilibriumOverride.from_dict({"p_kPa": 0.0}), "equilibrium.p_kPa",
            "0.0 is out of range: expected > 0.0")  # fmt: skip
    _raises(lambda: EquilibriumOverride.from_dict({"V2": 1.0}), "equilibrium.V2",
            "unknown key; the keys read here are: (none)")  # fmt: skip


# --------------------------------------------------------------------------- the whole set
def test_whole_set_checks_name_the_key_and_the_file(n_dict):
    """Schema, trapped air only (and required) upper, gas only upper, at least one track path,
    provenance a table, no unknown top-level key or track key; plausibility gets the file."""
    f = "m.toml"

    def read(change):
        d = copy.deepcopy(n_dict)
        change(d)
        return lambda: MountParams.from_dict(d, file=f)

    _raises(read(lambda d: d.update(schema="hydromount/0")), "schema",
            "'hydromount/0' is not supported: expected 'hydromount/1'", f)  # fmt: skip
    _raises(read(lambda d: d["upper_chamber"].pop("trapped_air_cc")),
            "upper_chamber.trapped_air_cc", "missing (required)", f)  # fmt: skip
    _raises(read(lambda d: d["lower_chamber"].update(trapped_air_cc=0.1)),
            "lower_chamber.trapped_air_cc",
            "trapped air is a property of the upper chamber only (Eq. 26b)", f)  # fmt: skip
    gas = load_params("kim-singh-1993-N-gas").upper_chamber.gas.to_dict()
    _raises(read(lambda d: d["lower_chamber"].update(gas=gas)), "lower_chamber.gas",
            "gas release is modelled in the upper chamber only", f)  # fmt: skip
    for paths in ([], {"name": "N1"}):
        _raises(read(lambda d, p=paths: d["track"].update(paths=p)), "track.paths",
                "expected at least one [[track.paths]] entry", f)  # fmt: skip
    _raises(read(lambda d: d["track"].update(laws=1)), "track.laws",
            "unknown key; the keys read here are: paths", f)  # fmt: skip
    _raises(read(lambda d: d["track"]["paths"][1].update(area_cm2=0.0)),
            "track.paths.1.area_cm2", "0.0 is out of range: expected > 0.0", f)  # fmt: skip
    _raises(read(lambda d: d.update(provenance="paper")), "provenance", "expected a table", f)
    _raises(read(lambda d: d.update(comment="x")), "comment",
            "unknown key; the keys read here are: fluid, lower_chamber, name, operating, "
            "provenance, rubber, schema, track, upper_chamber", f)  # fmt: skip
    for chamber in ("upper_chamber", "lower_chamber"):  # each chamber's own errors
        _raises(
            read(lambda d, c=chamber: d[c].update(volume_range_cc=[1.0, 0.0])),
            f"{chamber}.volume_range_cc",
            "expected [low, high] with low < high, got [1.0, 0.0]",
            f,
        )
    with pytest.raises(InputError) as info:  # plausibility (ρ in 500-2500 kg/m^3) names the file
        read(lambda d: d["fluid"].update(density_kg_m3=5.0))()
    assert (info.value.file, info.value.key) == (f, "fluid.density_kg_m3")
    assert "is not plausible" in info.value.message


def test_whole_set_round_trip_keeps_every_section(n_set, tmp_path):
    """Every optional section (name, equilibrium, provenance, decoupler) survives to_dict →
    from_dict and a file; an empty override and no name are left out; the file is remembered
    (not part of the identity); the returned provenance is a copy."""
    d = n_set.to_dict()
    assert d["name"] == "kim-singh-1993-N"
    assert "equilibrium" not in d
    assert "decoupler" not in d
    d["equilibrium"] = {"V1_cc": 0.3, "p_kPa": 120.0}
    d["provenance"] = {"source": "test", "fit": {"r2": [0.99, 0.98]}}
    p = MountParams.from_dict(d, file="x.toml")
    assert p.file == "x.toml"
    assert p.name == "kim-singh-1993-N"
    assert p.equilibrium == EquilibriumOverride(V1_cc=0.3, p_kPa=120.0)
    assert p.track[1].k_kPa_per_lpm2 == 0.958  # Table 1, N2
    assert len(p.track) == 2
    assert p.rubber.piston_area_m2 == 5.027e-3
    assert p.operating == Operating()
    assert p.to_dict() == d
    out = p.to_dict()
    out["provenance"]["fit"]["r2"].append(0.0)
    assert p.provenance["fit"]["r2"] == [0.99, 0.98]
    assert load_params(save_params(p, tmp_path / "p.toml")) == p
    del d["name"], d["provenance"]
    q = MountParams.from_dict(d)
    assert q.name is None
    assert q.file is None
    assert dict(q.provenance) == {}
    assert q.to_dict() == d
    dec = load_params("kim-singh-1993-N-decoupler")
    assert dec.section("decoupler") is not None
    assert MountParams.from_dict(dec.to_dict()) == dec
    assert dec.to_dict()["decoupler"] == dec.section("decoupler").to_dict()


def test_numeric_paths_of_code_n(n_set):
    """Code N has 33 numeric entries by hand: fluid 1, upper 2+2+2+1, lower 3+3+2, two paths
    × (l, A, k, C_du, 2 range ends), rubber 3, operating 2; none of name, law, provenance."""
    paths = n_set.numeric_paths()
    assert len(paths) == 33
    assert len(set(paths)) == 33
    assert paths[0] == "fluid.density_kg_m3"
    for name in ("upper_chamber.exponents.1", "lower_chamber.volume_range_cc.1",
                 "track.paths.1.k_kPa_per_lpm2", "track.paths.0.flow_range_lpm.0",
                 "rubber.damping_N_s_m", "operating.p_atm_kPa",
                 "upper_chamber.trapped_air_cc"):  # fmt: skip
        assert name in paths
    assert not [p for p in paths if p.startswith(("schema", "name", "provenance"))]
    assert "track.paths.0.name" not in paths
    assert "track.paths.0.law" not in paths
    for name in ("track.paths.1.k_kPa_per_lpm2", "lower_chamber.coefficients_kPa.2"):
        assert isinstance(n_set.get(name), float)
    assert n_set.get("lower_chamber.coefficients_kPa.2") == 1.41e-8  # Eq. (16)
    assert n_set.get("track.paths.1.discharge_coefficient") == 0.455  # Table 1, N2


def test_unknown_dotted_paths_list_the_valid_names(n_set):
    """A path to a text, a list, a table, provenance, a missing index or key is unknown; the
    error names the path and lists every valid name."""
    valid = ", ".join(n_set.numeric_paths())
    for path in ("track.paths.0.name", "upper_chamber.exponents", "fluid", "provenance.source",
                 "track.paths.2.length_cm", "track.paths.x.length_cm", "fluid.density",
                 "upper_chamber.exponents.5", "schema", "fluid.density_kg_m3.0"):  # fmt: skip
        with pytest.raises(InputError) as info:
            n_set.get(path)
        assert info.value.key == path
        assert info.value.message == "unknown parameter; valid names are: " + valid
        with pytest.raises(InputError):
            n_set.with_values({path: 1.0})


def test_with_values_replaces_list_items_and_numpy_numbers(n_set):
    """Items of a list (a coefficient, a path's length) are replaced in place; numpy scalars
    (what an optimizer hands back) become floats; the result is re-validated."""
    q = n_set.with_values({
        "upper_chamber.coefficients_kPa.1": np.float32(30.0),
        "track.paths.1.length_cm": np.int64(6),
        "rubber.stiffness_N_m": np.float64(2.5e5),
        "lower_chamber.volume_range_cc.1": np.int64(70),
    })  # fmt: skip
    assert q.upper_chamber.coefficients_kPa == (-6.4, 30.0)
    assert q.track[1].length_cm == 6.0
    assert q.track[0].length_cm == 16.1
    assert q.rubber.stiffness_N_m == 2.5e5
    assert q.lower_chamber.volume_range_cc == (0.0, 70.0)
    assert n_set.upper_chamber.coefficients_kPa == (-6.4, 29.2)  # the original is unchanged
    with pytest.raises(InputError, match="not plausible"):
        n_set.with_values({"fluid.density_kg_m3": 5.0})


def test_small_positive_values_pass_the_sections_own_bounds():
    """The sections' bounds are > 0 (docs/formats.md), not ≥ 1: a value of 0.5 in the unit of
    the key is read (plausible ranges are a separate check, of a whole set)."""
    assert EquilibriumOverride.from_dict({"V2_cc": 0.5, "p_kPa": 0.5}).to_dict() == {
        "V2_cc": 0.5,
        "p_kPa": 0.5,
    }
    assert Operating.from_dict({"preload_N": 0.5, "p_atm_kPa": 0.5}).p_atm_kPa == 0.5
    assert TrackPath.from_dict({**N1, "length_cm": 0.5}).length_cm == 0.5
    r = {"piston_area_m2": 0.5, "stiffness_N_m": 0.5, "damping_N_s_m": 0.5,
         "static_stiffness_N_m": 0.5}  # fmt: skip
    assert Rubber.from_dict(r).to_dict() == r
    assert Chamber.from_dict({**UPPER, "trapped_air_cc": 0.5}).trapped_air_cc == 0.5


def test_numeric_paths_leave_out_provenance_numbers_and_need_none(n_dict):
    """A fitted set's provenance holds numbers (r², standard errors): they are not parameters;
    a set without provenance has the same 33 names as code N."""
    d = copy.deepcopy(n_dict)
    d["provenance"] = {"fit": {"r2": 0.99, "rows": 12}, "stderr": [0.1, 0.2]}
    with_prov = MountParams.from_dict(d).numeric_paths()
    del d["provenance"]
    without = MountParams.from_dict(d).numeric_paths()
    assert with_prov == without
    assert len(without) == 33
    fitted = MountParams.from_dict({**d, "provenance": {"fit": {"r2": 0.99}}})
    with pytest.raises(InputError) as info:  # a number in provenance is no parameter
        fitted.get("provenance.fit.r2")
    assert info.value.key == "provenance.fit.r2"


def test_a_decoupler_error_names_the_file():
    """[decoupler] read as part of a file: its errors name the file and the dotted key."""
    d = load_params("kim-singh-1993-N-decoupler").to_dict()
    d["decoupler"]["mass_g"] = 0.0
    _raises(
        lambda: MountParams.from_dict(d, file="dec.toml"),
        "decoupler.mass_g",
        "0.0 is out of range: expected > 0.0",
        "dec.toml",
    )


def test_a_path_of_zero_length_and_a_lower_chambers_gas_are_named():
    """l > 0 (open bound) read alone; a gas table under the lower chamber is reported under
    lower_chamber.gas (not under the upper chamber's name)."""
    _raises(
        lambda: TrackPath.from_dict({**N1, "length_cm": 0.0}, "t.toml", "track.paths.0"),
        "track.paths.0.length_cm",
        "0.0 is out of range: expected > 0.0",
        "t.toml",
    )
    _raises(
        lambda: Chamber.from_dict(
            {**UPPER, "gas": {"liquid_volume_cc": 40.0}}, "l.toml", "lower_chamber"
        ),
        "lower_chamber.gas.bunsen_coefficient",
        "missing (required)",
        "l.toml",
    )
