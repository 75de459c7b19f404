"""tune: recovers a known track length from targets computed with it; targets parse; CLI."""

import json

import pytest
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.datasets import builtin_params
from hydromount.errors import InputError
from hydromount.study import evaluate_targets, parse_target, tune

LENGTH = "track.paths.0.length_cm"


@pytest.mark.slow
def test_recovers_known_track_length():
    base = builtin_params("kim-singh-1993-N")  # l_i1 = 16.1 cm
    truth = 13.0
    peak = parse_target("peak_loss_frequency_Hz=1")
    want = evaluate_targets(base.with_values({LENGTH: truth}), [peak], 1e-3, (2.0, 30.0))
    target = parse_target(f"peak_loss_frequency_Hz={float(want[0])!r}")
    result = tune(base, [LENGTH], [target], search_hz=(2.0, 30.0))
    # the criterion: within 1 % of the length that made the target
    assert_allclose(result.values[0], truth, rtol=0.01)
    assert all(result.met)
    # Fig. 10's trend: a longer track lowers the peak loss frequency
    assert result.sensitivity[0, 0] < 0
    # the target is the recomputed peak of the tuned set, not the fit's last residual
    again = evaluate_targets(result.params, [target], 1e-3, (2.0, 30.0))
    assert_allclose(again, result.achieved, rtol=1e-12)


def test_targets_parse_and_refuse():
    t = parse_target("phi_K_at_12.5Hz=40")
    assert (t.name, t.value, t.unit, t.frequency_hz) == ("phi_K_at_12.5Hz", 40.0, "deg", 12.5)
    for bad in ("peak_loss=3", "K_at_Hz=3", "peak_loss_deg", "peak_loss_deg=abc", "K_at_0Hz=1"):
        with pytest.raises(InputError, match="target"):
            parse_target(bad)


def test_K_at_frequency_is_the_steady_state():
    from hydromount.simulate import steady_state

    p = builtin_params("kim-singh-1993-N")
    got = evaluate_targets(p, [parse_target("K_at_15Hz=1"), parse_target("phi_K_at_15Hz=1")],
                           0.5e-3)  # fmt: skip
    ss = steady_state(p, 15.0, 0.5e-3)
    # two routes to the same periodic orbit, each converged to the default tolerance
    assert_allclose(got, [ss.K_N_m / 1e3, float(ss.phi_K_rad) * 180 / 3.141592653589793],
                    rtol=1e-4)  # fmt: skip


def test_cli_tune_bad_input_exit_2(capsys):
    args = ["tune", "kim-singh-1993-N", "--free", "track.paths.7.length_cm",
            "--target", "peak_loss_frequency_Hz=12"]  # fmt: skip
    assert main(args) == 2
    assert "track.paths.7.length_cm" in capsys.readouterr().err
    assert main(["tune", "kim-singh-1993-N", "--free", LENGTH, "--target", "peak=1"]) == 2


@pytest.mark.slow
def test_cli_tune_writes_tuned_file(tmp_path, capsys):
    from hydromount.datasets import load_params

    out = tmp_path / "tuned.toml"
    code = main(["tune", "kim-singh-1993-N", "--free", LENGTH, "--search", "2:30",
                 "--target", "peak_loss_frequency_Hz=11", "-o", str(out), "--json"])  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    assert code == 0
    assert d["targets"]["peak_loss_frequency_Hz"]["met"]
    tuned = load_params(out)
    assert_allclose(tuned.get(LENGTH), d["parameters"][LENGTH]["value"])
    assert tuned.provenance["tune"]["targets"] == {"peak_loss_frequency_Hz": 11.0}
