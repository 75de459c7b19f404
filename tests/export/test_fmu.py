"""The exported FMU: valid for fmpy, and simulated by fmpy it reproduces `simulate`'s F_T."""

import json
import zipfile

import numpy as np
import pytest
from scipy.optimize import brentq

fmpy = pytest.importorskip("fmpy", reason="fmpy is in the test extra")
from fmpy import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_runs import fmu_run  # noqa: E402

from hydromount.cli import main  # noqa: E402
from hydromount.datasets import load_params, save_params  # noqa: E402
from hydromount.export import write_fmu  # noqa: E402
from hydromount.export.slave import fmi_name  # noqa: E402
from hydromount.simulate import steady_state  # noqa: E402
from hydromount.simulate.model import lower_pressure, upper_pressure  # noqa: E402

NAME = "kim-singh-1993-N"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    return write_fmu(load_params(NAME), tmp_path_factory.mktemp("fmu") / "mount.fmu", source=NAME)


def test_cli_writes_the_fmu(tmp_path, capsys):
    out = tmp_path / "m.fmu"
    assert main(["export", NAME, "--format", "fmu", "-o", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["inputs"] == {"x": "m"}
    assert data["outputs"] == {"F_T": "N", "p1": "Pa"}
    assert validate_fmu(str(out)) == []
    assert not list(tmp_path.glob(".*partial"))  # written to a temporary name, then renamed


def test_fmu_is_valid(fmu):
    # fmpy's own validator: schema, names, start values, causality/variability, units, and the
    # ModelStructure (a bare pythonfmu unit fails the InitialUnknowns check)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None
    by_name = {v.name: v for v in md.modelVariables}
    assert (by_name["x"].causality, by_name["x"].unit) == ("input", "m")
    assert (by_name["F_T"].causality, by_name["F_T"].unit) == ("output", "N")
    assert (by_name["p1"].causality, by_name["p1"].unit) == ("output", "Pa")
    params = load_params(NAME)
    for path in params.numeric_paths():  # every entry of the file, with its value as start
        v = by_name[fmi_name(path)]
        assert v.causality == "parameter"
        assert float(v.start) == params.get(path)
    names = zipfile.ZipFile(fmu).namelist()
    assert "resources/params.toml" in names
    assert any(n.startswith("binaries/linux64/") for n in names)


def _fmu_force(fmu, f, X, n, cycles, start_values=None):
    """F_T and p1 of the FMU over the last cycle (:func:`fmu_runs.fmu_run`)."""
    out = fmu_run(fmu, f, X, n, cycles, start_values)
    return out["F_T"], out["p1"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("f", "cycles"),
    # cycles: the FMU starts at rest at the static equilibrium; its transient has decayed to
    # below 0.05 % of the range after 2 cycles at 7 Hz, 4 at 15 Hz and 7 at 30 Hz (measured)
    [(7.0, 3), (15.0, 5), (30.0, 9)],
)
def test_fmu_reproduces_simulate(fmu, f, cycles):
    X, n = 1.0e-3, 250  # the paper's largest stroke: the trapped-air branch is visited
    ss = steady_state(load_params(NAME), f, X, samples_per_cycle=n)
    F, p1 = _fmu_force(fmu, f, X, n, cycles)
    span = np.ptp(ss.F_T)
    # 0.5 % of the range (the criterion); what is left at 250 steps per cycle is the
    # quadratic extrapolation of x over a communication step near the sharp trapped-air
    # feature, and at 30 Hz the transient (0.18 % at 7 Hz, 0.003 % at 15 Hz, 0.05 % at 30 Hz
    # measured)
    assert np.max(np.abs(F - ss.F_T)) <= 5e-3 * span
    assert np.max(np.abs(p1 - ss.p1)) <= 5e-3 * np.ptp(ss.p1)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "extra", "unit", "cycles"),
    # cycles: from rest, the transient has decayed to below 0.01 % of F_T's range after 4
    # cycles with the decoupler and 5 with the gas model (its free air builds up with the
    # release time of 10 ms), at 15 Hz (measured)
    [("kim-singh-1993-N-decoupler", "x_d", "m", 5), ("kim-singh-1993-N-gas", "n", "m3", 6)],
)
def test_fmu_of_each_model_reproduces_simulate(tmp_path, name, extra, unit, cycles):
    params = load_params(name)
    fmu = write_fmu(params, tmp_path / "mount.fmu", source=name)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    outs = [v for v in md.modelVariables if v.causality == "output"]
    assert [(v.name, v.unit) for v in outs] == [("F_T", "N"), ("p1", "Pa"), (extra, unit)]
    # the model structure lists every output, with its dependence on the input x: F_T and p1
    # directly, the state outputs none
    assert [u.variable.name for u in md.outputs] == ["F_T", "p1", extra]
    assert [u.variable.name for u in md.initialUnknowns] == ["F_T", "p1", extra]
    assert [[d.name for d in u.dependencies] for u in md.outputs] == [["x"], ["x"], []]
    f, X, n = 15.0, 1.0e-3, 250
    ss = steady_state(params, f, X, samples_per_cycle=n)
    got = fmu_run(fmu, f, X, n, cycles, outputs=("F_T", "p1", extra))
    # 0.5 % of the range, the criterion of the base model's test; measured 0.008 % (decoupler)
    # and 0.003 % (gas) of F_T's range, 0.01 % of p1's, 0.005 % of x_d's and 0.006 % of n's
    for key, want in (
        ("F_T", ss.F_T),
        ("p1", ss.p1),
        (extra, ss.outputs["x_d"] if extra == "x_d" else ss.outputs["gas"]),
    ):
        assert np.max(np.abs(got[key] - want)) <= 5e-3 * np.ptp(want), key


def test_fmu_parameter_reaches_the_model(fmu):
    # b_r enters F_T only, as b_r xdot (Eq. 14), not the states nor the static state, so the
    # change of F_T when the FMU's b_r is set is b_r times the FMU's own velocity estimate
    b_r, f, X, n = 300.0, 10.0, 0.5e-3, 200
    F0, _ = _fmu_force(fmu, f, X, n, 2)
    F1, _ = _fmu_force(fmu, f, X, n, 2, {"rubber.damping_N_s_m": b_r})
    t = np.arange(n + 1) / (f * n)
    w = 2 * np.pi * f
    # fmpy reads the outputs before it sets the next input, so the estimate at t + h is the slope
    # of the quadratic through the inputs at t - 2h, t - h, t, extrapolated one step: its error
    # is (11/6) (w h)^2 X w (third derivative of x = -w^2 xdot) = 1.8e-3 of X w at 200 samples
    # per cycle; the first two steps, with fewer past inputs, are left out
    err = F1 - F0 - b_r * X * w * np.cos(w * t)
    assert np.max(np.abs(err[3:])) <= 2.2e-3 * b_r * X * w


def test_slave_holds_input_and_reports_domain_errors(tmp_path):
    # the slave class itself, as the FMU's binary drives it, without an FMU around it
    from hydromount.export.slave import PARAMS_FILE, MountSlave

    params = load_params(NAME)
    save_params(params, tmp_path / PARAMS_FILE)
    s = MountSlave(instance_name="mount", resources=str(tmp_path))
    s.setup_experiment(0.0)
    s.exit_initialization_mode()
    assert s.get_real([1, 2]) == pytest.approx([0.0, s._stepper.system.p_bar_pa], abs=1e-9)
    s.set_real([0], [0.2e-3])  # a step in x to 0.2 mm, then held (never set again)
    F = []
    for k in range(600):
        assert s.do_step(k * 1e-3, 1e-3)
        F.append(s.get_real([1])[0])
    assert s.get_real([0]) == [0.2e-3]
    # settled, the track has balanced the chambers again: p1(V1-bar + V - A_p x) = p2(V2-bar - V)
    # (Eqs. 15, 16, 23, 25) and F_T = k_r x + A_p (p-bar - p) (Eq. 14), solved here directly
    sy, x = s._stepper.system, 0.2e-3
    V = brentq(lambda v: float(upper_pressure(sy.V1_bar_m3 + v - sy.piston_area_m2 * x, sy)
                               - lower_pressure(sy.V2_bar_m3 - v, sy)), -1e-6, 1e-6)  # fmt: skip
    F_static = sy.k_r_N_m * x + sy.piston_area_m2 * (sy.p_bar_pa - float(lower_pressure(
        sy.V2_bar_m3 - V, sy)))  # fmt: skip
    # the flow that circulates through the two paths has only quadratic damping and decays
    # slowly (+-14 % at 0.3 s, measured), so the mean over 0.2-0.6 s is compared: 2 %
    assert np.mean(F[200:]) == pytest.approx(F_static, rel=2e-2)
    s.set_real([0], [20e-3])  # 20 mm up: A_p x = 100 cc > V2-bar; the track refills chamber 1
    steps = [s.do_step(0.4 + k * 1e-3, 1e-3) for k in range(1000)]  # until V2 <= 0
    assert False in steps
    assert "V2 > 0" in s.log_queue[-1].msg
