"""The report manifest: thresholds, cases, errors that name the key."""

import pytest

from hydromount.datasets.manifest import parse_thresholds, read_manifest
from hydromount.errors import InputError


def _manifest(tmp_path, text):
    f = tmp_path / "m.toml"
    f.write_text(text)
    return f


def test_cases_merge_default_thresholds(tmp_path):
    m = read_manifest(
        _manifest(
            tmp_path,
            """
title = "T"
[thresholds]
max_abs_K_error_percent = 10.0
min_F_T_fit_percent = 70.0
[[cases]]
name = "a"
measured = "a.csv"
params = "kim-singh-1993-N"
[cases.thresholds]
max_abs_K_error_percent = 5.0
[[cases]]
measured = "sub/b.csv"
params = "mount.toml"
""",
        )
    )
    a, b = m.cases
    assert a.thresholds["max_abs_K_error_percent"].limit == 5.0
    assert a.thresholds["min_F_T_fit_percent"].limit == 70.0
    assert b.thresholds["max_abs_K_error_percent"].limit == 10.0
    assert b.name == "b"
    assert b.measured == (tmp_path / "sub" / "b.csv").resolve()
    assert a.params == "kim-singh-1993-N"
    assert b.params == str((tmp_path / "mount.toml").resolve())


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ('[[cases]]\nmeasured = "a"\nparams = "b"\n', "title"),
        ('title = "T"\n', "cases"),
        ('title = "T"\n[[cases]]\nparams = "b"\n', "cases.0.measured"),
        ('title = "T"\n[[cases]]\nmeasured = "a"\nparams = "b"\nfoo = 1\n', "cases.0.foo"),
        (
            'title = "T"\n[thresholds]\nK_error = 1.0\n[[cases]]\nmeasured = "a"\nparams = "b"\n',
            "thresholds.K_error",
        ),
    ],
)
def test_bad_manifest_names_key(tmp_path, text, key):
    with pytest.raises(InputError, match=f"key '{key}'"):
        read_manifest(_manifest(tmp_path, text))


def test_threshold_checks():
    t = parse_thresholds(
        {"max_abs_K_error_percent": 5.0, "min_F_T_fit_percent": 80.0, "max_F_T_nrmse": 0.1},
        "m.toml",
        "thresholds",
    )
    assert t["max_abs_K_error_percent"].check(-4.9) is None
    assert t["max_abs_K_error_percent"].check(-5.1) == "|K_error_percent| = 5.1 > 5"
    assert t["min_F_T_fit_percent"].check(79.0) == "F_T_fit_percent = 79 < 80"
    assert t["max_F_T_nrmse"].check(0.05) is None
    assert t["max_F_T_nrmse"].check(None) == "F_T_nrmse is not available"
