"""The pytest plugin ``hydromount.testing``: registered, and its fixtures give known truth."""

import os
from pathlib import Path

import hydromount
from hydromount.datasets.paramfile import tomllib


def test_plugin_is_registered_under_pytest11():
    with open("pyproject.toml", "rb") as fh:
        project = tomllib.load(fh)["project"]
    assert project["entry-points"]["pytest11"] == {"hydromount": "hydromount.testing"}


def test_fixtures_in_a_users_suite(pytester, monkeypatch):
    pytester.makepyfile(
        """
        import numpy as np
        from hydromount.datasets.compliance import read_compliance
        from hydromount.datasets.track import read_track
        from hydromount.identify.compliance import fit_compliance
        from hydromount.identify.track import fit_track

        def test_upper(hydromount_bench):
            path, truth = hydromount_bench.compliance("upper", seed=5)
            fit = fit_compliance(read_compliance(path))
            z = (np.array(fit.coefficients_kPa) - truth.coefficients_kPa) / fit.stderr_kPa
            assert np.all(np.abs(z) < 4)   # 4 standard errors: a 6e-5 chance per coefficient

        def test_paper_mount(paper_bench_files):
            assert set(paper_bench_files) == {"upper", "lower", "track1", "track2", "rubber"}
            (fit,) = fit_track([read_track(paper_bench_files["track1"])])
            # Table 1's N1, with the generator's 0.66 % (1 sigma) scatter of k: 4 sigma
            assert abs(fit.to_dict()["k_kPa_per_lpm2"] - 0.529) < 4 * 0.0066 * 0.529
        """
    )
    # the package as the user's suite sees it (installed, or this checkout)
    root = str(Path(hydromount.__file__).resolve().parents[1])
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]))
    # -p no:hydromount: do not also load the installed entry point (one registration only)
    result = pytester.runpytest_subprocess("-p", "no:hydromount", "-p", "hydromount.testing")
    result.assert_outcomes(passed=2)
