"""The exit-code contract (docs/cli.md, "Exit codes") and whole-or-nothing outputs.

0 success, 1 a validation failed, 2 bad input, 3 an internal error (one line; ``--traceback``
shows it), 130 interrupted; every output file is written under a temporary name and renamed
when complete, so an interrupted or failed write leaves no partial file.
"""

import errno

import numpy as np
import pytest

import hydromount.datasets
from hydromount.cli import main
from hydromount.datasets import atomic
from hydromount.datasets.sweepfile import read_sweep, write_sweep
from hydromount.errors import InputError

SWEEP = ["sweep", "kim-singh-1993-N", "--frequency", "5:10:2", "--amplitude", "0.5"]


def _boom(*_args, **_kw):
    raise ZeroDivisionError("a bug somewhere inside")


def test_internal_error_is_exit_3_in_one_line(monkeypatch, capsys):
    monkeypatch.setattr(hydromount.datasets, "load_params", _boom)
    assert main(["equilibrium", "kim-singh-1993-N"]) == 3
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert "internal error: ZeroDivisionError: a bug somewhere inside" in lines[0]
    assert "--traceback" in lines[0]


def test_traceback_option_shows_it_anywhere_on_the_line(monkeypatch, capsys):
    monkeypatch.setattr(hydromount.datasets, "load_params", _boom)
    assert main(["equilibrium", "kim-singh-1993-N", "--traceback"]) == 3
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err
    assert "ZeroDivisionError" in err
    assert main(["--traceback", "equilibrium", "kim-singh-1993-N"]) == 3


def test_ctrl_c_is_exit_130(monkeypatch, capsys):
    def interrupted(*_a, **_k):
        raise KeyboardInterrupt

    monkeypatch.setattr(hydromount.datasets, "load_params", interrupted)
    assert main(["equilibrium", "kim-singh-1993-N"]) == 130
    assert capsys.readouterr().err.strip() == "hydromount: interrupted"


def test_output_under_a_file_is_exit_2_naming_it(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    target = tmp_path / "afile" / "sweep.csv"
    assert main([*SWEEP, "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert str(target) in err
    assert "is a file, not a folder" in err


def test_full_device_is_exit_2_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    real_open = open

    class Full:
        """A file on a full device: the write fails with ENOSPC, as on /dev/full."""

        def __init__(self, path, mode, **kw):
            self.fh = real_open(path, mode, **kw)

        def write(self, _text):
            raise OSError(errno.ENOSPC, "No space left on device")

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

    monkeypatch.setattr(atomic, "open", Full, raising=False)
    target = tmp_path / "sweep.csv"
    assert main([*SWEEP, "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert f"{target}: cannot write: No space left on device" in err
    assert list(tmp_path.iterdir()) == []  # no partial file, no temporary left behind


def test_interrupted_write_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "s.csv"
    values = {"frequency": np.array([10.0, 20.0]), "amplitude": np.array([1e-3, 1e-3]),
              "K": np.array([2e5, 3e5]), "phi_K": np.array([0.1, 0.2])}  # fmt: skip
    write_sweep(target, values)
    before = target.read_bytes()

    def interrupted_after_a_line(fh, *_a, **_k):
        fh.write("1,2,3\n")
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic, "open", lambda *a, **k: _Wrap(a, k, interrupted_after_a_line),
                        raising=False)  # fmt: skip
    with pytest.raises(KeyboardInterrupt):
        write_sweep(target, {k: v * 2 for k, v in values.items()})
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]
    np.testing.assert_allclose(read_sweep(target).values["K"], [2e5, 3e5])  # the old values


class _Wrap:
    """A real file whose second write runs ``action`` (a Ctrl-C half way through a file)."""

    def __init__(self, args, kw, action):
        self.fh = open(*args, **kw)  # closed in __exit__
        self.action, self.n = action, 0

    def write(self, text):
        self.n += 1
        if self.n == 2:
            self.action(self.fh)
        return self.fh.write(text)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.fh.close()


def test_atomic_path_refuses_a_folder(tmp_path):
    with pytest.raises(InputError, match="it is a folder"), atomic.atomic_path(tmp_path):
        pass


def test_figure_under_a_file_is_an_input_error(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    assert main([*SWEEP, "--plot", str(tmp_path / "f" / "k.png")]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
