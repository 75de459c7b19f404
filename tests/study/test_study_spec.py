"""The study file and its variants: factorial order, Latin-hypercube strata, clear errors."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from study_files import STUDY, write_study

from hydromount.errors import InputError
from hydromount.study import latin_hypercube, read_study


def test_variants_factorial_times_sample(tmp_path):
    spec = read_study(write_study(tmp_path))
    assert spec.names == ["track.paths.0.length_cm", "track.paths.0.area_cm2"]
    lengths = [v.values["track.paths.0.length_cm"] for v in spec.variants]
    assert lengths == [12.0, 12.0, 16.1, 16.1, 20.0, 20.0]  # the first axis slowest
    areas = [v.values["track.paths.0.area_cm2"] for v in spec.variants]
    assert areas[0:2] == areas[2:4] == areas[4:6]  # the same two samples for each length
    assert_allclose(spec.frequencies_hz, [4, 8, 12, 16, 20, 24])
    assert_allclose(spec.amplitudes_m, [0.5e-3, 1e-3])
    assert len({v.key for v in spec.variants}) == 6


def test_latin_hypercube_one_sample_per_stratum_and_seeded():
    ranges = {"a": (2.0, 4.0), "b": (-1.0, 1.0)}
    s = latin_hypercube(ranges, 10, seed=5)
    for name, (lo, hi) in ranges.items():
        strata = sorted(int((d[name] - lo) / (hi - lo) * 10) for d in s)
        assert strata == list(range(10))  # exactly one sample in each tenth of the range
    assert s == latin_hypercube(ranges, 10, seed=5)  # the seed fixes the design
    assert s != latin_hypercube(ranges, 10, seed=6)


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (("track.paths.0.length_cm", "track.paths.9.length_cm"), "vary.0.name"),
        (('frequency = "4:24:6"', 'frequency = "4-24"'), "grid.frequency"),
        (("n = 2", "n = 0"), "sample.n"),
        (("low = 0.2", "low = 0.5"), "low < high"),
        (('method = "latin-hypercube"', 'method = "sobol"'), "sample.method"),
        (("values = [12.0, 16.1, 20.0]", "values = [12.0, -1.0]"), "variant"),
        (("[grid]", "colour = 1\n[grid]"), "colour"),
    ],
)
def test_bad_study_names_key(tmp_path, edit, words):
    path = write_study(tmp_path, STUDY.replace(*edit))
    with pytest.raises(InputError, match=words) as err:
        read_study(path)
    assert str(path) in str(err.value)


def test_grid_list_and_base_file(tmp_path):
    from hydromount.datasets import builtin_params, save_params

    save_params(builtin_params("kim-singh-1993-A"), tmp_path / "mount.toml")
    text = STUDY.replace('"kim-singh-1993-N"', '"mount.toml"').replace('"4:24:6"', "[5, 10]")
    spec = read_study(write_study(tmp_path, text))
    assert spec.base.name == "kim-singh-1993-A"
    assert np.array_equal(spec.frequencies_hz, [5.0, 10.0])
