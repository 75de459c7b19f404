"""How the report runs: the same scores.csv for --jobs 1, 2 and 4; Ctrl-C stops it (workers
included) within 2 s with exit code 130 and no output file, partial or whole."""

import os
import signal
import subprocess
import sys
import time

import pytest
from report_cases import write_cases

from hydromount.cli import main


@pytest.fixture(scope="module")
def manifest(tmp_path_factory):
    return write_cases(tmp_path_factory.mktemp("jobs"), frequencies=(8.0, 12.0, 16.0, 20.0))


@pytest.mark.slow
def test_scores_identical_for_any_jobs(manifest, capsys):
    outputs = {}
    for jobs in (1, 2, 4):
        out = manifest.parent / f"out{jobs}"
        assert main(["report", str(manifest), "-o", str(out), "--jobs", str(jobs)]) == 0
        outputs[jobs] = (out / "scores.csv").read_bytes()
    capsys.readouterr()
    # the same cases computed in other processes, in the manifest's order: identical bytes
    assert outputs[1] == outputs[2] == outputs[4]


def _workers(pid: int) -> int:
    """Worker processes of ``pid`` that are up: a pool's, or Dask's once they have imported
    everything and named themselves (a Dask worker still importing when Ctrl-C comes prints
    its KeyboardInterrupt: see hydromount.execute)."""
    ps = subprocess.run(["ps", "--ppid", str(pid), "-o", "args="], capture_output=True, text=True)
    lines = [ln for ln in ps.stdout.splitlines() if "resource_tracker" not in ln]
    return sum("dask worker" in ln or "hydromount" in ln for ln in lines)


def _alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.slow
@pytest.mark.parametrize("how", [["--jobs", "2"], ["--scheduler", "local", "--jobs", "2"]])
def test_ctrl_c_stops_within_2_s(tmp_path, how):
    manifest = write_cases(tmp_path, frequencies=(8.0, 12.0), copies=20)  # 40 cases: minutes
    out = tmp_path / "out"
    log = tmp_path / "stderr.txt"
    with log.open("wb") as fh:
        proc = subprocess.Popen(
            [sys.executable, "-m", "hydromount", "report", str(manifest), "-o", str(out), *how],
            stdout=subprocess.DEVNULL, stderr=fh, start_new_session=True,
        )  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while _workers(proc.pid) < 2 and time.monotonic() < deadline:  # both started
            time.sleep(0.1)
        # (Dask's workers name themselves through setproctitle, a test dependency)
        assert _workers(proc.pid) >= 2, "the workers never came up: " + log.read_text()
        time.sleep(1.5)  # the workers are busy on cases
        assert proc.poll() is None, log.read_text()
        t0 = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C at a terminal: the whole process group
        code = proc.wait(timeout=30)
        seconds = time.monotonic() - t0
        gone = time.monotonic() + 2.0
        while _alive(proc.pid) and time.monotonic() < gone:
            time.sleep(0.05)
        workers_left = _alive(proc.pid)
    finally:
        if proc.poll() is None or _alive(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)
    err = log.read_text()
    assert code == 130, err
    assert seconds < 2.0, err  # the contract: within 2 s
    assert not workers_left
    assert sorted(p.name for p in out.iterdir()) == []  # no output file, partial or whole
    assert "Traceback" not in err, err
