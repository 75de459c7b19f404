"""Output paths that are not regular files (issue 25): devices, FIFOs, links, refusals.

A character device or a FIFO is written into, not replaced by a file (``-o /dev/null`` as root
must not replace the system's /dev/null); a link's target is replaced and the link kept; a
full device, a refused folder or a refused rename is an ``InputError`` naming the path, and
no temporary file is left behind.  The device nodes are private ones made in ``tmp_path``
with the major/minor numbers of /dev/null (1, 3) and /dev/full (1, 7); the real ones are
never written by these tests.

Every FIFO here gets its reader (a thread) before the writer opens it: opening a FIFO for
writing waits for a reader, as it should; :class:`FifoReader` also unblocks both ends if a
test goes wrong, so a failure cannot hang the suite.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import errno
import os
import socket
import stat
import subprocess
import sys
import tempfile
import threading
import types
from pathlib import Path

import numpy as np
import pytest

from hydromount.cli import main
from hydromount.datasets import atomic, builtin_params, save_params
from hydromount.datasets.figures import save_figure
from hydromount.datasets.sweepfile import write_sweep
from hydromount.datasets.synthetic.compliance import write_compliance_csv
from hydromount.datasets.synthetic.rubber import write_rubber_csv
from hydromount.datasets.synthetic.timehistory import as_measured
from hydromount.datasets.timehistory import write_timehistory
from hydromount.errors import InputError

NULL_MINOR, FULL_MINOR = 3, 7  # /dev/null and /dev/full are character devices (1, 3), (1, 7)
MEM_MAJOR = 1
#: A block device's major number with no driver ("local/experimental use"): never opened here.
SPARE_BLOCK_MAJOR = 240
#: How long a writer may stay in its open() of a FIFO before the test gives it a reader end
#: [s]: far more than any writer here needs before it opens the FIFO (the PDF, ~1 s).
WRITER_WAIT_S = 120.0
#: How long the reader may take to see its end of file once the writer has returned [s]: the
#: writer has closed the FIFO by then, so the end of file is immediate; this is only a bound.
READER_WAIT_S = 10.0
ENOSPC_TEXT = os.strerror(errno.ENOSPC)  # "No space left on device"
SIMULATE = ["simulate", "kim-singh-1993-N", "--frequency", "15", "--amplitude", "0.5"]
FROZEN = dt.datetime(2025, 1, 2, 3, 4, 5, tzinfo=dt.timezone.utc)


# ---------------------------------------------------------------------------- shared helpers


def make_node(path: Path, minor: int, kind: int = stat.S_IFCHR, major: int = MEM_MAJOR) -> Path:
    """A private device node (``mknod``); the test is skipped where that is not permitted."""
    if not hasattr(os, "mknod"):
        pytest.skip("os.mknod is not available on this platform")
    try:
        os.mknod(path, kind | 0o666, os.makedev(major, minor))
    except PermissionError:
        pytest.skip("making a device node needs root (CAP_MKNOD); this user may not")
    return path


def make_fifo(path: Path) -> Path:
    if not hasattr(os, "mkfifo"):
        pytest.skip("os.mkfifo is not available on this platform")
    os.mkfifo(path)
    return path


def is_chr(path: Path) -> bool:
    return stat.S_ISCHR(os.lstat(path).st_mode)


def is_fifo(path: Path) -> bool:
    return stat.S_ISFIFO(os.lstat(path).st_mode)


def names(folder: Path) -> list[str]:
    """Everything in a folder, hidden names included (a left-behind temporary file shows)."""
    return sorted(p.name for p in folder.iterdir())


def _unblock(path: Path, flags: int) -> None:
    """Open and close the other end of a FIFO without waiting: a blocked open returns."""
    with contextlib.suppress(OSError):
        os.close(os.open(path, flags | os.O_NONBLOCK))


class FifoReader:
    """Reads a FIFO to its end in a thread, started before the writer (as a real reader is).

    ``data`` is every byte read (``b""`` if the writer never opened the FIFO).  On leaving the
    block the thread is joined; if a test went wrong (the writer never opened the FIFO, or
    opened it twice), the missing end is opened so that nothing waits forever.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.data: bytes | None = None
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.watchdog = threading.Timer(WRITER_WAIT_S, _unblock, (path, os.O_RDONLY))
        self.watchdog.daemon = True

    def _read(self) -> None:
        with open(self.path, "rb") as fh:  # waits for the writer
            self.data = fh.read()

    def __enter__(self) -> FifoReader:
        self.thread.start()
        self.watchdog.start()  # a writer stuck in open() (no reader any more) is let go
        return self

    def __exit__(self, *exc) -> None:
        self.thread.join(timeout=READER_WAIT_S)
        if self.thread.is_alive():  # the writer never came: give the reader an end of file
            _unblock(self.path, os.O_WRONLY)
            self.thread.join(timeout=READER_WAIT_S)
        assert not self.thread.is_alive(), "the FIFO's reader is still waiting"
        self.watchdog.cancel()


@pytest.fixture
def spool(tmp_path, monkeypatch) -> Path:
    """The folder of the private temporary files (those for devices and FIFOs), to list it."""
    folder = tmp_path / "spool"
    folder.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    return folder


@pytest.fixture
def frozen_clock(monkeypatch):
    """The report's dates fixed, so that two writes of it are byte for byte the same."""
    from hydromount.reports import junit, pdf, render

    class Frozen(dt.datetime):
        @classmethod
        def now(cls, tz=None):
            return FROZEN if tz is None else FROZEN.astimezone(tz)

    stamp = FROZEN.isoformat()
    monkeypatch.setattr(render, "now_iso", lambda: stamp)
    monkeypatch.setattr(pdf, "now_iso", lambda: stamp)
    monkeypatch.setattr(junit, "_dt", types.SimpleNamespace(datetime=Frozen, timezone=dt.timezone))
    monkeypatch.setenv("SOURCE_DATE_EPOCH", str(int(FROZEN.timestamp())))  # matplotlib's PDF


# ------------------------------------------------------------------- the writers of the package


@pytest.fixture(scope="module")
def history():
    from hydromount.simulate import steady_state

    return steady_state(builtin_params("kim-singh-1993-N"), 12.0, 0.5e-3).to_timehistory()


@pytest.fixture(scope="module")
def report(tmp_path_factory, history):
    """One evaluated report case (the page, PDF, scores and JUnit are written from it)."""
    from hydromount.datasets.manifest import read_manifest
    from hydromount.reports.batch import ReportResult, _versions, evaluate_case

    d = tmp_path_factory.mktemp("report")
    rec = as_measured(history, cycles=2.5, sample_rate_hz=600.0, seed=1, start_phase_rad=0.5)
    write_timehistory(d / "m.csv", rec)
    (d / "manifest.toml").write_text(
        'title = "targets"\n[thresholds]\nmax_abs_K_error_percent = 5.0\n'
        '[[cases]]\nname = "one"\nmeasured = "m.csv"\nparams = "kim-singh-1993-N"\n',
        encoding="utf-8",
    )
    manifest = read_manifest(d / "manifest.toml")
    outcomes = [evaluate_case(c) for c in manifest.cases]
    result = ReportResult(manifest, outcomes, d / "index.html", d / "scores.csv", d / "r.pdf")
    return types.SimpleNamespace(manifest=manifest, outcomes=outcomes, result=result,
                                 versions=_versions())  # fmt: skip


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    from hydromount.study import read_study

    path = tmp_path_factory.mktemp("study") / "STUDY.toml"
    path.write_text(
        'title = "targets"\nbase = "kim-singh-1993-N"\n[grid]\nfrequency = "10:12:2"\n'
        'amplitude = [0.5]\n[[vary]]\nname = "track.paths.0.length_cm"\nvalues = [16.1]\n',
        encoding="utf-8",
    )
    return read_study(path)


def _figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2.0, 1.5))
    fig.add_subplot().plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5])
    return fig


SWEEP_VALUES = {
    "frequency": np.array([10.0, 20.0]),
    "amplitude": np.array([1e-3, 1e-3]),
    "K": np.array([2e5, 3e5]),
    "phi_K": np.array([0.1, 0.2]),
}


def _write_timehistory(path, req):
    write_timehistory(path, req.getfixturevalue("history"))


def _write_sweep(path, _req):
    write_sweep(path, SWEEP_VALUES)


def _write_params(path, _req):
    save_params(builtin_params("kim-singh-1993-N"), path)


def _write_compliance(path, _req):
    write_compliance_csv(path, seed=3)


def _write_rubber(path, _req):
    write_rubber_csv(path, seed=3)


def _write_png(path, _req):
    save_figure(_figure(), path)


def _write_html(path, req):
    from hydromount.reports.render import write_html

    r = req.getfixturevalue("report")
    write_html(path, r.manifest, r.outcomes, r.versions)


def _write_pdf(path, req):
    from hydromount.reports.render import write_pdf

    r = req.getfixturevalue("report")
    write_pdf(path, r.manifest, r.outcomes)


def _write_scores(path, req):
    from hydromount.reports.batch import _write_scores_csv

    _write_scores_csv(path, req.getfixturevalue("report").outcomes)


def _write_junit(path, req):
    from hydromount.reports.junit import write_junit

    write_junit(path, req.getfixturevalue("report").result)


def _write_study(path, req):
    """The study's results.parquet (and its other files, beside it)."""
    from hydromount.study import run_study

    assert path.name == "results.parquet"
    run_study(req.getfixturevalue("study"), path.parent, figure=False)


_REPORT = pytest.mark.slow  # the report's case is evaluated once (~2 s), a PDF takes ~1 s

#: (file name, writer(path, request)): every writer of the package but the FMU (one case
#: below: its build takes seconds) and the export table (its own rename: see the report).
WRITERS = [
    pytest.param("th.csv", _write_timehistory, id="timehistory-csv"),
    pytest.param("sweep.csv", _write_sweep, id="sweep-csv"),
    pytest.param("mount.toml", _write_params, id="parameter-toml"),
    pytest.param("upper.csv", _write_compliance, id="synthetic-compliance-csv"),
    pytest.param("rubber.csv", _write_rubber, id="synthetic-rubber-csv"),
    pytest.param("fig.png", _write_png, id="figure-png"),
    pytest.param("index.html", _write_html, id="report-html", marks=_REPORT),
    pytest.param("report.pdf", _write_pdf, id="report-pdf", marks=_REPORT),
    pytest.param("scores.csv", _write_scores, id="report-scores-csv", marks=_REPORT),
    pytest.param("junit.xml", _write_junit, id="report-junit", marks=_REPORT),
    pytest.param("results.parquet", _write_study, id="study-parquet"),
]


def assert_same_file(name: str, got: bytes, expected: bytes) -> None:
    """``got`` is the file the writer makes of a regular path: the same bytes; for a PDF,
    whole (header to end-of-file marker) with the same pages and text, since matplotlib 3.9's
    PDF streams are not byte-stable from one write to the next under load."""
    if not name.endswith(".pdf"):
        assert got == expected
        return
    import io

    from pypdf import PdfReader

    assert got.startswith(b"%PDF-")
    assert got.rstrip().endswith(b"%%EOF")
    a, b = PdfReader(io.BytesIO(got)), PdfReader(io.BytesIO(expected))
    assert len(a.pages) == len(b.pages)
    assert [p.extract_text() for p in a.pages] == [p.extract_text() for p in b.pages]


def _regular_bytes(tmp_path: Path, name: str, write, request) -> bytes:
    """What the writer puts into a regular file of that name (in a folder of its own)."""
    folder = tmp_path / "regular"
    folder.mkdir()
    write(folder / name, request)
    return (folder / name).read_bytes()


@pytest.fixture
def target_dir(tmp_path) -> Path:
    folder = tmp_path / "target"
    folder.mkdir()
    return folder


# ------------------------------------------------------------------------------ for each writer


@pytest.mark.parametrize(("name", "write"), WRITERS)
def test_each_writer_writes_into_a_null_device(name, write, request, target_dir, spool):
    node = make_node(target_dir / name, NULL_MINOR)
    write(node, request)
    assert is_chr(node)  # still the device, not a file renamed over it
    assert os.stat(node).st_rdev == os.makedev(MEM_MAJOR, NULL_MINOR)
    assert names(spool) == []


@pytest.mark.parametrize(("name", "write"), WRITERS)
def test_each_writer_on_a_full_device_is_an_input_error(name, write, request, target_dir, spool):
    node = make_node(target_dir / name, FULL_MINOR)
    with pytest.raises(InputError, match=ENOSPC_TEXT) as info:
        write(node, request)
    assert info.value.file == str(node)
    assert str(info.value).startswith(f"{node}: ")
    assert is_chr(node)
    assert names(spool) == []  # the private temporary file is gone
    assert name in names(target_dir)
    assert not [n for n in names(target_dir) if n.startswith(f".{name}")]


@pytest.mark.parametrize(("name", "write"), WRITERS)
def test_each_writer_feeds_a_fifo_the_bytes_of_a_file(
    name, write, request, tmp_path, target_dir, spool, frozen_clock
):
    expected = _regular_bytes(tmp_path, name, write, request)
    fifo = make_fifo(target_dir / name)
    with FifoReader(fifo) as reader:
        write(fifo, request)
    assert_same_file(name, reader.data, expected)
    assert is_fifo(fifo)
    assert names(spool) == []


@pytest.mark.parametrize(("name", "write"), WRITERS)
def test_each_writer_replaces_a_links_target(
    name, write, request, tmp_path, target_dir, frozen_clock
):
    expected = _regular_bytes(tmp_path, name, write, request)
    real = tmp_path / "elsewhere" / f"real-{name}"
    real.parent.mkdir()
    real.write_bytes(b"old content")
    link = target_dir / name
    link.symlink_to(real)
    write(link, request)
    assert link.is_symlink()
    assert os.readlink(link) == str(real)
    assert_same_file(name, real.read_bytes(), expected)
    assert f"real-{name}" in names(real.parent)
    assert not [n for n in names(real.parent) if n.startswith(".")]  # no temporary left


def test_fmu_into_a_fifo_and_a_null_device(tmp_path, target_dir, spool, monkeypatch):
    """The one FMU case (two builds, ~0.7 s each): the reader gets the bytes the FMU file
    would have had, and a null device stays one."""
    import zipfile

    from hydromount.export.fmu import write_fmu

    kept = []
    real_copy = atomic._copy_into

    def keeping(src, device):  # the FMU's GUID differs per build: keep this build's file
        kept.append(Path(src).read_bytes())
        real_copy(src, device)

    monkeypatch.setattr(atomic, "_copy_into", keeping)
    fifo = make_fifo(target_dir / "mount.fmu")
    with FifoReader(fifo) as reader:
        write_fmu(builtin_params("kim-singh-1993-N"), fifo, source="kim-singh-1993-N")
    assert is_fifo(fifo)
    assert reader.data == kept[0]
    got = tmp_path / "got.fmu"
    got.write_bytes(reader.data)
    with zipfile.ZipFile(got) as z:
        assert z.testzip() is None
        assert "modelDescription.xml" in z.namelist()
    node = make_node(target_dir / "null.fmu", NULL_MINOR)
    write_fmu(builtin_params("kim-singh-1993-N"), node)
    assert is_chr(node)
    assert names(spool) == []


# ------------------------------------------------------------------------- the command line


def test_cli_simulate_into_a_null_device(target_dir, spool, capsys):
    node = make_node(target_dir / "null", NULL_MINOR)
    assert main([*SIMULATE, "-o", str(node)]) == 0
    assert f"wrote {node}" in capsys.readouterr().err
    assert is_chr(node)
    assert names(spool) == []


def test_cli_simulate_into_a_full_device_is_exit_2(target_dir, spool, capsys):
    node = make_node(target_dir / "full", FULL_MINOR)
    assert main([*SIMULATE, "-o", str(node)]) == 2
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if "error" in line]
    assert errors == [f"hydromount: error: {node}: cannot write: {ENOSPC_TEXT}"]
    assert "wrote" not in err
    assert "Traceback" not in err
    assert is_chr(node)
    assert names(spool) == []
    assert names(target_dir) == ["full"]


def test_cli_full_device_in_a_fresh_process_is_exit_2(target_dir, tmp_path):
    """The whole process: the error is one line and nothing fails later at exit."""
    node = make_node(target_dir / "full", FULL_MINOR)
    env = {**os.environ, "TMPDIR": str(tmp_path), "MPLBACKEND": "Agg"}
    run = subprocess.run([sys.executable, "-m", "hydromount", *SIMULATE, "-o", str(node)],
                         capture_output=True, text=True, env=env, timeout=120)  # fmt: skip
    assert run.returncode == 2, run.stderr
    assert f"hydromount: error: {node}: cannot write: {ENOSPC_TEXT}" in run.stderr.splitlines()
    assert "Traceback" not in run.stderr
    assert is_chr(node)


def test_cli_simulate_into_a_fifo(tmp_path, target_dir, spool, capsys):
    regular = tmp_path / "regular.csv"
    assert main([*SIMULATE, "-o", str(regular)]) == 0
    fifo = make_fifo(target_dir / "pipe")
    with FifoReader(fifo) as reader:
        assert main([*SIMULATE, "-o", str(fifo)]) == 0
    assert reader.data == regular.read_bytes()
    assert is_fifo(fifo)
    assert f"wrote {fifo}" in capsys.readouterr().err
    assert names(spool) == []


def test_cli_simulate_through_a_link(tmp_path, target_dir):
    regular = tmp_path / "regular.csv"
    assert main([*SIMULATE, "-o", str(regular)]) == 0
    (target_dir / "real.csv").write_text("old\n")
    link = target_dir / "link.csv"
    link.symlink_to("real.csv")
    assert main([*SIMULATE, "-o", str(link)]) == 0
    assert link.is_symlink()
    assert (target_dir / "real.csv").read_bytes() == regular.read_bytes()
    assert names(target_dir) == ["link.csv", "real.csv"]


# ------------------------------------------------------------------------------ links


def _link_shapes(folder: Path, real: Path) -> dict[str, Path]:
    """The links to ``real`` that a user may give: absolute, relative, a chain of two."""
    (folder / "abs.csv").symlink_to(real)
    (folder / "rel.csv").symlink_to(os.path.relpath(real, folder))
    (folder / "hop.csv").symlink_to("rel.csv")
    return {"absolute": folder / "abs.csv", "relative": folder / "rel.csv",
            "chain": folder / "hop.csv"}  # fmt: skip


@pytest.mark.parametrize("shape", ["absolute", "relative", "chain"])
@pytest.mark.parametrize("via", ["atomic_write", "atomic_path"])
def test_a_link_stays_and_its_target_is_replaced(shape, via, tmp_path, target_dir):
    real = tmp_path / "data" / "real.csv"
    real.parent.mkdir()
    real.write_text("old\n")
    link = _link_shapes(target_dir, real)[shape]
    before = {n: os.readlink(target_dir / n) for n in names(target_dir)}
    if via == "atomic_write":
        with atomic.atomic_write(link) as fh:
            fh.write("new\n")
    else:
        with atomic.atomic_path(link) as tmp:
            assert tmp.parent == real.parent  # the temporary name is beside the target
            tmp.write_text("new\n")
    assert real.read_text() == "new\n"
    assert {n: os.readlink(target_dir / n) for n in names(target_dir)} == before
    assert names(real.parent) == ["real.csv"]
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(os.stat(real).st_mode) == 0o666 & ~umask


def test_a_dangling_link_has_its_target_written(tmp_path, target_dir):
    real = tmp_path / "not" / "yet" / "made.csv"
    link = target_dir / "out.csv"
    link.symlink_to(real)
    write_sweep(link, SWEEP_VALUES)
    assert link.is_symlink()
    assert real.is_file()
    assert real.read_text().startswith("# hydromount: sweep")
    assert names(real.parent) == ["made.csv"]


def test_a_link_to_a_device_writes_into_the_device(target_dir, spool):
    node = make_node(target_dir / "null", NULL_MINOR)
    link = target_dir / "out.csv"
    link.symlink_to("null")
    write_sweep(link, SWEEP_VALUES)
    assert link.is_symlink()
    assert is_chr(node)
    assert names(target_dir) == ["null", "out.csv"]


def test_a_link_to_a_folder_is_an_input_error(tmp_path, target_dir):
    link = target_dir / "out.csv"
    link.symlink_to(tmp_path)
    with pytest.raises(InputError, match="it is a folder") as info:
        write_sweep(link, SWEEP_VALUES)
    assert info.value.file == str(link)
    assert link.is_symlink()


def test_a_loop_of_links_is_an_input_error(target_dir):
    (target_dir / "a.csv").symlink_to("b.csv")
    (target_dir / "b.csv").symlink_to("a.csv")
    with pytest.raises(InputError, match="loop of symbolic links") as info:
        write_sweep(target_dir / "a.csv", SWEEP_VALUES)
    assert info.value.file == str(target_dir / "a.csv")
    assert names(target_dir) == ["a.csv", "b.csv"]


def test_a_dangling_link_under_a_file_is_an_input_error(tmp_path, target_dir):
    (tmp_path / "afile").write_text("x")
    link = target_dir / "out.csv"
    link.symlink_to(tmp_path / "afile" / "out.csv")
    with pytest.raises(InputError, match="is a file, not a folder") as info:
        write_sweep(link, SWEEP_VALUES)
    assert info.value.file == str(link)
    assert "the target of the link" in str(info.value)
    assert names(target_dir) == ["out.csv"]
    assert (tmp_path / "afile").read_text() == "x"


# ------------------------------------------------------------------ refusals and failures


def test_a_block_device_is_refused(target_dir, spool):
    node = make_node(target_dir / "disk", 0, stat.S_IFBLK, SPARE_BLOCK_MAJOR)
    with pytest.raises(InputError, match="it is a block device") as info:
        write_sweep(node, SWEEP_VALUES)
    assert info.value.file == str(node)
    assert stat.S_ISBLK(os.lstat(node).st_mode)
    assert names(spool) == []


def _unix_socket_path(target_dir: Path) -> Path:
    if not hasattr(socket, "AF_UNIX"):
        pytest.skip("no Unix sockets on this platform")
    return target_dir / "sock"


def test_a_listening_socket_receives_the_bytes_of_a_file(tmp_path, target_dir, spool):
    regular = tmp_path / "sweep.csv"
    write_sweep(regular, SWEEP_VALUES)
    path = _unix_socket_path(target_dir)
    received = bytearray()
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as server:
        server.bind(str(path))
        server.listen(1)
        server.settimeout(WRITER_WAIT_S)  # a writer that never connects fails, not hangs

        def serve() -> None:
            conn, _ = server.accept()
            with conn:
                while chunk := conn.recv(65536):  # to the writer's end of file
                    received.extend(chunk)

        listener = threading.Thread(target=serve, daemon=True)
        listener.start()
        write_sweep(path, SWEEP_VALUES)
        listener.join(READER_WAIT_S)
    assert bytes(received) == regular.read_bytes()
    assert stat.S_ISSOCK(os.lstat(path).st_mode)  # still the socket, not a file over it
    assert names(spool) == []


def test_a_socket_nobody_listens_on_is_an_input_error(target_dir, spool):
    path = _unix_socket_path(target_dir)
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as server:
        server.bind(str(path))  # bound, never listening: a connection is refused
        with pytest.raises(InputError, match=os.strerror(errno.ECONNREFUSED)) as info:
            write_sweep(path, SWEEP_VALUES)
    assert info.value.file == str(path)
    assert stat.S_ISSOCK(os.lstat(path).st_mode)
    assert names(spool) == []


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root writes into a read-only folder anyway (the refused rename "
                           "below is the root-proof case)")  # fmt: skip
def test_a_read_only_folder_is_an_input_error(target_dir):
    old = target_dir / "sweep.csv"
    old.write_text("old\n")
    target_dir.chmod(0o555)
    try:
        with pytest.raises(InputError, match="cannot write: Permission denied") as info:
            write_sweep(old, SWEEP_VALUES)
    finally:
        target_dir.chmod(0o755)
    assert info.value.file == str(old)
    assert names(target_dir) == ["sweep.csv"]
    assert old.read_text() == "old\n"


@pytest.mark.parametrize("through_link", [False, True])
def test_a_refused_rename_keeps_the_old_file(through_link, target_dir, monkeypatch):
    """EACCES when the complete file is renamed onto the target (a folder that refuses it)."""
    old = target_dir / "sweep.csv"
    old.write_text("old\n")
    path = old
    if through_link:
        path = target_dir / "link.csv"
        path.symlink_to("sweep.csv")

    def refused(*_args):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(os, "replace", refused)
    with pytest.raises(InputError, match=f"cannot write: {os.strerror(errno.EACCES)}") as info:
        write_sweep(path, SWEEP_VALUES)
    assert info.value.file == str(path)
    assert old.read_text() == "old\n"
    assert names(target_dir) == sorted({"sweep.csv", path.name})


def test_a_parent_that_is_a_file_leaves_nothing(target_dir):
    (target_dir / "afile").write_text("x")
    with pytest.raises(InputError, match="is a file, not a folder"):
        write_sweep(target_dir / "afile" / "s.csv", SWEEP_VALUES)
    assert names(target_dir) == ["afile"]


def test_a_failing_writer_sends_nothing_and_lets_the_reader_go(target_dir, spool):
    """Nothing of a half-written output reaches a FIFO; its waiting reader gets an end of file."""
    fifo = make_fifo(target_dir / "pipe")

    def half_way():
        with atomic.atomic_write(fifo) as fh:
            fh.write("the first half\n")
            raise RuntimeError("half way")

    with FifoReader(fifo) as reader:
        with pytest.raises(RuntimeError, match="half way"):
            half_way()
        reader.thread.join(timeout=READER_WAIT_S)
        assert not reader.thread.is_alive()  # let go by the writer, not by FifoReader's exit
    assert reader.data == b""
    assert is_fifo(fifo)
    assert names(spool) == []


def test_ctrl_c_while_writing_a_device_leaves_no_temporary(target_dir, spool):
    node = make_node(target_dir / "null", NULL_MINOR)

    def interrupted():
        with atomic.atomic_path(node) as tmp:
            tmp.write_text("partial")
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        interrupted()
    assert is_chr(node)
    assert names(spool) == []
    assert names(target_dir) == ["null"]


def test_one_byte_to_a_full_device_is_an_input_error(target_dir, spool):
    """A byte that a buffered file would keep until its close still meets the ENOSPC."""
    node = make_node(target_dir / "full", FULL_MINOR)
    with pytest.raises(InputError, match=ENOSPC_TEXT), atomic.atomic_write(node) as fh:
        fh.write("x")
    assert is_chr(node)
    assert names(spool) == []


class _FullAtClose:
    """A file on a full disk whose last bytes are flushed by its close: the close fails."""

    def __init__(self, *args, **kwargs):
        self.fh = open(*args, **kwargs)  # closed in __exit__

    def write(self, text):
        return self.fh.write(text)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.fh.close()
        raise OSError(errno.ENOSPC, ENOSPC_TEXT)


def test_a_close_that_fails_keeps_the_old_file(target_dir, monkeypatch, capsys):
    old = target_dir / "sweep.csv"
    old.write_text("old\n")
    monkeypatch.setattr(atomic, "open", _FullAtClose, raising=False)
    with pytest.raises(InputError, match=f"cannot write: {ENOSPC_TEXT}") as info:
        write_sweep(old, SWEEP_VALUES)
    assert info.value.file == str(old)
    assert old.read_text() == "old\n"
    assert names(target_dir) == ["sweep.csv"]
