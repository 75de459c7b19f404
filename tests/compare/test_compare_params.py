"""``compare MEASURED PARAMS``: the comparator runs the simulator itself.

These need ``hydromount.simulate.steady_state`` (the simulator's branch): they fail until it is
merged.
"""

import json

import numpy as np
from compare_synth import record
from numpy.testing import assert_allclose

from hydromount.cli import main
from hydromount.compare import compare, compare_timehistory
from hydromount.datasets.paramfile import builtin_params, save_params
from hydromount.datasets.timehistory import write_timehistory

BUILTIN = "kim-singh-1993-N"


def _simulated_measurement(tmp_path, frequency_hz=10.0, amplitude_m=0.5e-3):
    """A 'measured' file that is the model's own steady state (marked as such)."""
    from hydromount.simulate import steady_state

    th = steady_state(builtin_params(BUILTIN), frequency_hz, amplitude_m).to_timehistory()
    th.source = "measured"
    return write_timehistory(tmp_path / "self.csv", th, {"synthetic": "true"})


def test_model_against_its_own_steady_state_scores_perfect(tmp_path):
    # Same model, same f and X (the fitted f, X of the file differ from 10 Hz, 0.5 mm by the
    # file's 10 digits only), so the errors are the solver's tolerance: K and φ_K to 0.01 %,
    # fit above 99.9 %.
    path = _simulated_measurement(tmp_path)
    d = compare(path, BUILTIN).to_dict()
    assert d["params"] == BUILTIN
    assert abs(d["K_error_percent"]) < 1e-2
    assert abs(d["phi_error_deg"]) < 1e-2
    assert d["F_T"]["fit_percent"] > 99.9
    if d["p1"] is not None:
        assert d["p1"]["fit_percent"] > 99.9
    assert d["loop_shape_distance"] < 1e-3
    # the prediction was made at the measured (fitted) frequency and amplitude
    assert_allclose(d["predicted"]["frequency_hz"], d["measured"]["frequency_hz"], rtol=1e-6)
    assert_allclose(d["predicted"]["amplitude_mm"], d["measured"]["amplitude_mm"], rtol=1e-6)


def test_parameter_file_and_mountparams_give_the_same_scores(tmp_path):
    meas = write_timehistory(tmp_path / "m.csv", record(cycles=4.3))
    toml = save_params(builtin_params(BUILTIN), tmp_path / "mount.toml")
    by_name = compare_timehistory(meas, BUILTIN).to_dict()
    by_file = compare_timehistory(meas, toml).to_dict()
    by_obj = compare_timehistory(meas, builtin_params(BUILTIN)).to_dict()
    for key in ("K_error_percent", "phi_error_deg", "loop_area_error_percent"):
        assert_allclose([by_file[key], by_obj[key]], by_name[key], rtol=1e-9)
    assert np.isfinite(by_name["F_T"]["nrmse"])


def test_cli_with_builtin_name(tmp_path, capsys):
    meas = write_timehistory(tmp_path / "m.csv", record(cycles=4.3))
    png = tmp_path / "c.png"
    assert main(["compare", str(meas), BUILTIN, "--json", "--plot", str(png)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"F_T", "p1", "K_error_percent", "phi_error_deg"} <= set(d)
    assert d["params"] == BUILTIN
    assert png.exists()


def test_simulator_is_called_at_the_measured_frequency_and_amplitude(monkeypatch, tmp_path):
    # wiring only (passes without the simulator): a stand-in steady_state records its call
    import hydromount.simulate

    calls = []

    class _Steady:
        def __init__(self, f, x):
            self.f, self.x = f, x

        def to_timehistory(self):
            return record(frequency_hz=self.f, amplitude_m=self.x, cycles=3, source="predicted")

    def fake(params, frequency_hz, amplitude_m):
        calls.append((params.name, frequency_hz, amplitude_m))
        return _Steady(frequency_hz, amplitude_m)

    monkeypatch.setattr(hydromount.simulate, "steady_state", fake, raising=False)
    meas = write_timehistory(tmp_path / "m.csv", record(cycles=4.3, frequency_hz=10.1))
    d = compare(meas, BUILTIN).to_dict()
    ((name, f, x),) = calls
    assert name == BUILTIN
    assert_allclose([f, x], [10.1, 0.5e-3], rtol=1e-9)  # the fitted, not the metadata, values
    assert_allclose(d["K_error_percent"], 0.0, atol=1e-6)
    assert d["predicted"]["file"] == f"<simulated from {BUILTIN}>"


def test_cli_unknown_params_exit_2(tmp_path, capsys):
    meas = write_timehistory(tmp_path / "m.csv", record(cycles=4.3))
    assert main(["compare", str(meas), str(tmp_path / "missing.toml")]) == 2
    assert "missing.toml" in capsys.readouterr().err


def test_measured_sweep_against_params(tmp_path, capsys):
    """A measured spectrum against a parameter set: simulated on the measured grid.  A
    'measurement' made by the same simulator scores zero error (to the solver's tolerance,
    1e-6 relative in K at rtol 1e-8 — far below the 1e-4 asserted)."""
    from hydromount.datasets.sweepfile import write_sweep
    from hydromount.simulate import sweep

    # up to 15 Hz: at 20 Hz, 1 mm path A1 leaves its 23 lpm flow range (a RangeWarning)
    res = sweep(builtin_params("kim-singh-1993-A"), [4.0, 10.0, 15.0], [0.5e-3, 1e-3])
    meas = write_sweep(
        tmp_path / "m.csv", {k: res.values[k] for k in ("frequency", "amplitude", "K", "phi_K")}
    )
    assert main(["compare", str(meas), "kim-singh-1993-A", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert abs(out["K_error_percent"]) < 1e-2
    assert abs(out["phi_error_deg"]) < 1e-3
