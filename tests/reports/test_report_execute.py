"""How the report runs: the same scores.csv for --jobs 1, 2 and 4; Ctrl-C stops it, workers
included, with exit code 130 and no output file, partial or whole.  How fast it stops (the
contract's 2 s) is measured by ``benchmarks/ctrl_c.py``, not here: a timed test fails on a
loaded machine."""

import os
import signal
import subprocess
import sys
import time

import pytest
from report_cases import group_alive, workers_up, write_cases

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


@pytest.mark.slow
@pytest.mark.parametrize("how", [["--jobs", "2"], ["--scheduler", "local", "--jobs", "2"]])
def test_ctrl_c_stops_the_run_and_its_workers(tmp_path, how):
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
        while workers_up(proc.pid) < 2 and time.monotonic() < deadline:  # both started
            time.sleep(0.1)
        # (Dask's workers name themselves through setproctitle, a test dependency)
        assert workers_up(proc.pid) >= 2, "the workers never came up: " + log.read_text()
        time.sleep(1.5)  # the workers are busy on cases
        assert proc.poll() is None, log.read_text()
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C at a terminal: the whole process group
        # the 40 cases take minutes: a run that ends within the 60 s hang guard was stopped
        code = proc.wait(timeout=60)
        gone = time.monotonic() + 60.0  # a hang guard, not a timing: the workers must end
        while group_alive(proc.pid) and time.monotonic() < gone:
            time.sleep(0.05)
        workers_left = group_alive(proc.pid)
    finally:
        if proc.poll() is None or group_alive(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)
    err = log.read_text()
    assert code == 130, err
    assert not workers_left
    assert sorted(p.name for p in out.iterdir()) == []  # no output file, partial or whole
    assert "Traceback" not in err, err
