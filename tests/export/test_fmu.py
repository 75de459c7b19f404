"""The exported FMU: valid for fmpy, and simulated by fmpy it reproduces `simulate`'s F_T."""

import zipfile

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy", reason="fmpy is in the test extra")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from hydromount.datasets import load_params  # noqa: E402
from hydromount.export import write_fmu  # noqa: E402
from hydromount.export.slave import fmi_name  # noqa: E402
from hydromount.simulate import steady_state  # noqa: E402

NAME = "kim-singh-1993-N"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    return write_fmu(load_params(NAME), tmp_path_factory.mktemp("fmu") / "mount.fmu", source=NAME)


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
    """F_T of the FMU over the last cycle, x = X sin(2 pi f t) sampled n times per cycle."""
    h = 1.0 / (f * n)
    t = np.arange(cycles * n + 1) * h
    signal = np.array(
        list(zip(t, X * np.sin(2 * np.pi * f * t), strict=True)),
        dtype=[("time", float), ("x", float)],
    )
    res = simulate_fmu(
        str(fmu), stop_time=t[-1], output_interval=h, input=signal, output=["F_T", "p1"],
        start_values=start_values or {},
    )  # fmt: skip
    assert np.allclose(res["time"], t)
    return res["F_T"][-n - 1 :], res["p1"][-n - 1 :]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("f", "cycles"),
    # cycles: the FMU starts at rest at the static equilibrium; its transient has decayed to
    # below 0.05 % of the range after 2 cycles at 7 Hz, 4 at 15 Hz and 7 at 30 Hz (measured)
    [(7.0, 3), (15.0, 5), (30.0, 9)],
)
def test_fmu_reproduces_simulate(fmu, f, cycles):
    X, n = 1.0e-3, 500  # the paper's largest stroke: the trapped-air branch is visited
    ss = steady_state(load_params(NAME), f, X, samples_per_cycle=n)
    F, p1 = _fmu_force(fmu, f, X, n, cycles)
    span = np.ptp(ss.F_T)
    # 0.5 % of the range (the criterion); what is left at n = 500 is the quadratic
    # extrapolation of x over a communication step near the sharp trapped-air feature
    # (0.25 % at 7 Hz, 0.01 % at 15 Hz, 0.02 % at 30 Hz measured)
    assert np.max(np.abs(F - ss.F_T)) <= 5e-3 * span
    assert np.max(np.abs(p1 - ss.p1)) <= 5e-3 * np.ptp(ss.p1)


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
