"""A sweep never loses its map to one point; non-convergence is said; the simulator's range.

The stiff-rubber case: k_r = 6e5 N/m (3× the paper's) makes A_p X outrun V̄2 at 5 Hz, X = 2 mm
(V2 leaves its domain, V2 > 0, Eq. 16) while the other points are fine — on the code before
issue 10 the whole sweep raised DomainError.
"""

import json
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from hydromount.cli import main
from hydromount.datasets import load_params, save_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import ConvergenceWarning, DomainError, InputError, RangeWarning
from hydromount.simulate import linear_stiffness, steady_state, sweep
from hydromount.simulate.model import lower_pressure, system, upper_pressure

FREQS, AMPS = [5.0, 10.0, 20.0], [0.5e-3, 2e-3]


@pytest.fixture(scope="module")
def stiff():
    return load_params("kim-singh-1993-N").with_values({"rubber.stiffness_N_m": 6e5})


def _sweep(params, **kw):
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        r = sweep(params, FREQS, AMPS, **kw)
    return r, [w for w in rec if issubclass(w.category, ConvergenceWarning)]


def test_one_failed_point_keeps_the_rest_of_the_map(stiff):
    r, conv = _sweep(stiff)
    failed = r.failed
    assert failed[0, 1]  # 5 Hz, 2 mm
    assert str(r.status[0, 1]).startswith("failed: the lower chamber law (Eq. 16")
    assert np.isnan(r.K[failed]).all()
    ok = r.status == "ok"
    assert ok.sum() >= 4
    # the points that did converge are those of single-point steady states (an independent
    # computation; the continuation start differs, so agreement to the solver's tol ≈ 1e-7 ×
    # a few, 1e-5 relative is far inside)
    for i, j in zip(*np.nonzero(ok), strict=True):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RangeWarning)  # V1 beyond 7.07 cc at 2 mm: known
            ss = steady_state(stiff, FREQS[i], AMPS[j])
        assert r.K[i, j] == pytest.approx(ss.K_N_m, rel=1e-5)
    assert len(conv) == 1
    assert "sweep points failed" in str(conv[0].message)
    assert "f = 5 Hz, X = 2 mm" in str(conv[0].message)


def test_on_failure_raise_is_what_a_fit_gets(stiff):
    with pytest.raises(DomainError, match="V2 > 0 only"):
        sweep(stiff, FREQS, AMPS, on_failure="raise")


def test_cli_status_column_counts_and_strict(stiff, tmp_path, capsys):
    pfile = save_params(stiff, tmp_path / "stiff.toml")
    out = tmp_path / "s.csv"
    args = ["sweep", str(pfile), "--frequency", "5,10,20", "--amplitude", "0.5,2", "-o", str(out)]
    assert main(args) == 0
    err = capsys.readouterr().err
    r, _ = _sweep(stiff)
    counts = r.status_counts()
    assert (
        f"{counts['ok']} ok, {counts['not-converged']} not-converged, {counts['failed']} failed"
        in err
    )
    assert "hydromount: warning:" in err
    assert "sweep points failed" in err
    text = out.read_text().splitlines()
    header = next(line for line in text if line.startswith("frequency"))
    assert header.endswith(",status")
    rows = [line for line in text if line[:1].isdigit()]
    assert len(rows) == 6  # every point has its row
    bad = next(line for line in rows if line.startswith("5,2,"))
    cells = bad.split(",", 3)
    assert cells[2] == ""
    assert cells[3].startswith(",")
    assert '"failed: the lower chamber law' in bad
    back = read_sweep(out)
    assert len(back) == 6 - counts["failed"]
    assert back.rows_left_out[0].reason.startswith("status failed: the lower chamber law")
    assert main([*args, "--strict"]) == 1
    capsys.readouterr()
    assert main([*args, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["sweeps"][0]["status"] == counts
    assert d["sweeps"][0]["failed"][0]["frequency_Hz"] == 5.0


def test_not_converged_is_a_warning_in_the_api_and_on_stderr(capsys):
    n = load_params("kim-singh-1993-N")
    with pytest.warns(ConvergenceWarning, match=r"2 of 2 sweep points did not converge"):
        r = sweep(n, [15.0], [0.5e-3, 1e-3], max_cycles=2)
    assert list(r.status.ravel()) == ["not-converged", "not-converged"]
    args = ["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "0.5"]
    assert main(args) == 0  # (converges at the default max_cycles: no convergence warning;
    # the cavitation warning of 15 Hz, 0.5 mm -- p1 falls to 3 kPa -- is issue 9's and stays)
    err = capsys.readouterr().err
    assert "converge" not in err
    assert "cavitation" in err


def test_randomized_parameters_never_raise():
    """Perturb the physical entries of code N by ×0.2–×5 (log-uniform, seeded; the issue's
    test): each set is refused (an InputError naming the key: an implausible value, a chamber
    law falling at the top of its range, a static state far outside the fitted ranges) or
    sweeps with every point 'ok' or flagged — never an exception out of the sweep.  The density
    and C_du, whose ×5 leaves physics (tested in the corpus), stay at code N's values so that
    most sets reach the sweep."""
    base = load_params("kim-singh-1993-N")
    keys = [k for k in base.numeric_paths()
            if not k.startswith(("operating.p_atm", "upper_chamber.exponents",
                                 "lower_chamber.exponents"))
            and "range" not in k and "density" not in k
            and "discharge" not in k]  # fmt: skip
    rng = np.random.default_rng(1993)
    refused: list[str | None] = []
    outcomes = {"refused": 0, "ok": 0, "not-converged": 0, "failed": 0}
    for _ in range(16):
        values = {k: base.get(k) * float(np.exp(rng.uniform(np.log(0.2), np.log(5.0))))
                  for k in keys}  # fmt: skip
        try:
            params = base.with_values(values)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # range and convergence warnings: counted below
                r = sweep(params, [2.0, 10.0, 40.0], [0.1e-3, 1e-3])
        except InputError as exc:
            refused.append(exc.key)  # which entry
            outcomes["refused"] += 1
            continue
        for k, v in r.status_counts().items():
            outcomes[k] += v
        assert r.status_counts()["ok"] + r.status_counts()["not-converged"] + r.failed.sum() == 6
        assert np.isfinite(r.K[~r.failed]).all()
    assert outcomes["ok"] >= 12  # at least two sets reach the map
    assert outcomes["refused"] < 16
    assert all(refused), refused  # every refusal names its key


@pytest.mark.parametrize("frequency", [150.0, 300.0, 500.0])
@pytest.mark.parametrize("name", ["kim-singh-1993-N", "kim-singh-1993-A"])
def test_energy_balance_closes_within_1_percent_up_to_500_hz(name, frequency):
    """∮F_T dx over a cycle equals the energy dissipated in the track and the rubber (the
    steady cycle stores none): an identity of the model, so its residual measures the
    integration.  At the old fixed rtol it was off by 4 % at 500 Hz (code N, X = 1 mm)."""
    ss = steady_state(load_params(name), frequency, 1e-3)
    loss = ss.track_loss_J + ss.rubber_loss_J
    assert abs(ss.loop_area_J - loss) <= 0.01 * abs(ss.loop_area_J)


SETS = ["kim-singh-1993-N", "kim-singh-1993-A", "kim-singh-1993-N-decoupler",
        "kim-singh-1993-N-gas"]  # fmt: skip


def _quasi_static_K(params, frequency_hz, X, n=256):
    """K of the static force–stroke curve: the fluid at rest (p1 = p2, no flow, the plate of a
    decoupler centred), F(x) = k_r x + A_p (p̄ − p1) (Eq. 14) with V solving
    p1(V̄1 + V − A_p x) = p2(V̄2 − V) at each x = X sin θ, filtered like Eq. 34 (an independent
    computation: root finding on the chamber laws, no integration)."""
    s = system(params, frequency_hz)
    a = s.piston_area_m2
    theta = 2 * np.pi * np.arange(n) / n
    F = np.empty(n)
    for i, x in enumerate(X * np.sin(theta)):

        def gap(v, x=x):
            p1 = upper_pressure(s.V1_bar_m3 + v - a * x, s, backend="python")
            return float(p1 - lower_pressure(s.V2_bar_m3 - v, s, backend="python"))

        v = brentq(gap, -2 * a * X, 2 * a * X, xtol=1e-18)
        p1 = float(upper_pressure(s.V1_bar_m3 + v - a * x, s, backend="python"))
        F[i] = s.k_r_N_m * x + a * (s.p_bar_pa - p1)
    # the rubber's b_r ẋ is in quadrature: |F̂_1| = hypot(elastic part, b_r ω X)
    f1 = 2 * np.abs(np.mean(F * np.exp(-1j * theta)))  # (uniform samples of a periodic curve)
    return float(np.hypot(f1, s.b_r_N_s_m * s.omega * X) / X)


@pytest.mark.slow
@pytest.mark.parametrize("name", SETS)
def test_quasi_static_limit_at_0_01_hz(name):
    """At 0.01 Hz (a 100 s period against the track resonance's 21–28 Hz, the plate's 320 Hz)
    the steady state converges, closes its energy balance and gives the static stiffness.

    Before, the cycle's steps were capped at 20 000 (the step grid), and below 0.05 Hz the
    explicit integrator needs more: the steps follow the fastest mode, ~1–8 ρ T per cycle
    (kernel.step_budget).  Truth: the linearized K*(j 2π 0.01 Hz) at X = 0.01 mm (simulate.linear;
    at f → 0 it is k_r + A_p² / (C1 + C2), checked below), and at 1 mm the first harmonic of the
    static force–stroke curve (the chamber laws' curvature puts K 0.95 % above the linear value
    there)."""
    params = load_params(name)
    k_lin = abs(linear_stiffness(params, 0.01))
    s = system(params, 0.01)
    _p, s1 = upper_pressure(s.V1_bar_m3, s, slope=True, backend="python")
    _p, s2 = lower_pressure(s.V2_bar_m3, s, slope=True, backend="python")
    k_static = s.k_r_N_m + s.piston_area_m2**2 / (1 / float(s1) + 1 / float(s2))
    if "gas" not in name:  # (the free air's slow release and absorption soften it: −0.09 %)
        # K* at 0.01 Hz against its f → 0 limit: the dynamic terms are O((f / f_t)^2),
        # f / f_t ≈ 5e-4 (measured: 6e-7 below)
        assert k_lin == pytest.approx(k_static, rel=1e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        r = sweep(params, [0.01], [0.01e-3, 1e-3])
    assert list(r.status.ravel()) == ["ok", "ok"]
    for j, X in enumerate((0.01e-3, 1e-3)):
        ss = steady_state(params, 0.01, X)
        assert ss.converged
        # the criterion (measured: |balance| ≤ 3e-6, the gas set at 1 mm)
        assert abs(ss.loop_area_J - ss.dissipated_J) <= 0.01 * abs(ss.loop_area_J)
        # the sweep (its own solver path: Broyden's matrix) and the single point: both meet
        # their tol 1e-7 (measured ≤ 3e-14 apart)
        assert r.K[0, j] == pytest.approx(ss.K_N_m, rel=1e-6)
        if X < 1e-4:
            # the curvature's 0.95 % at 1 mm scales as X²: 1e-6 at 0.01 mm (measured 9e-7)
            assert ss.K_N_m == pytest.approx(k_lin, rel=1e-5)
        elif "gas" not in name:
            assert ss.K_N_m == pytest.approx(_quasi_static_K(params, 0.01, X), rel=1e-5)
            assert ss.K_N_m > 1.005 * k_lin  # (and the curve is not the linear one)
