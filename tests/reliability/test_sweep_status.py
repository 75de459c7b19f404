"""A sweep never loses its map to one point; non-convergence is said; the simulator's range.

The stiff-rubber case: k_r = 6e5 N/m (3× the paper's) makes A_p X outrun V̄2 at 5 Hz, X = 2 mm
(V2 leaves its domain, V2 > 0, Eq. 16) while the other points are fine — on the code before
issue 10 the whole sweep raised DomainError.
"""

import json
import warnings

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.datasets import load_params, save_params
from hydromount.datasets.sweepfile import read_sweep
from hydromount.errors import ConvergenceWarning, DomainError, InputError, RangeWarning
from hydromount.simulate import steady_state, sweep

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


@pytest.mark.xfail(
    reason="quasi-static limit: at 0.01 Hz the explicit integrator needs more steps than its "
    "limit (the track's inertia is stiff against a 100 s period); the fix belongs in the "
    "kernel's step choice (issue 8's rewrite), not in steady.py's options",
    raises=DomainError,
    strict=True,
)
def test_quasi_static_limit_at_0_01_hz():
    ss = steady_state(load_params("kim-singh-1993-N"), 0.01, 0.01e-3)
    loss = ss.track_loss_J + ss.rubber_loss_J
    assert abs(ss.loop_area_J - loss) <= 0.01 * abs(ss.loop_area_J)
