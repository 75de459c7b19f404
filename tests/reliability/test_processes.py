"""Processes (issue 31): SIGTERM to ``report --jobs 2`` (a batch system's stop, sent to the main
process only) ends its workers too; a pool or a local cluster is capped at the cores the
process may use, and the command says so."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile import run, tally

from hydromount import execute

sys.path.insert(0, str(Path(__file__).parents[1] / "reports"))
from report_cases import group_alive, workers_up, write_cases


def test_workers_are_capped_at_the_cores(monkeypatch):
    monkeypatch.setattr(execute, "machine_cores", lambda: 2)
    assert execute.capped_workers(2, "--jobs") == (2, None)
    n, note = execute.capped_workers(12, "--workers")
    assert n == 2
    assert note == "note: --workers 12: this machine gives hydromount 2 cores; running 2 workers"


def test_the_pool_runs_no_more_processes_than_cores(monkeypatch):
    """Known truth: 12 tasks that report their process id run in at most 2 processes."""
    monkeypatch.setattr(execute, "machine_cores", lambda: 2)
    pids = execute.run_tasks(_pid, list(range(12)), jobs=12)
    assert len(set(pids)) <= 2
    assert os.getpid() not in pids


def _pid(_item) -> int:
    time.sleep(0.05)
    return os.getpid()


def test_the_command_says_it_capped_the_workers(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(execute, "machine_cores", lambda: 1)
    manifest = write_cases(tmp_path, frequencies=(8.0,))
    code, _out, err = run(["report", manifest, "-o", tmp_path / "out", "--jobs", "12"], capsys)
    tally("processes", code, err)
    assert code == 0, err
    assert "note: --jobs 12: this machine gives hydromount 1 core; running 1 worker" in err


@pytest.mark.slow
def test_sigterm_ends_the_run_and_its_workers(tmp_path):
    manifest = write_cases(tmp_path, frequencies=(8.0, 12.0), copies=20)  # 40 cases: minutes
    out = tmp_path / "out"
    log = tmp_path / "stderr.txt"
    with log.open("wb") as fh:
        proc = subprocess.Popen(
            [sys.executable, "-m", "hydromount", "report", str(manifest), "-o", str(out),
             "--jobs", "2"],
            stdout=subprocess.DEVNULL, stderr=fh, start_new_session=True,
        )  # fmt: skip
    try:
        deadline = time.monotonic() + 120  # a hang guard, not a timing
        while workers_up(proc.pid) < 2 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert workers_up(proc.pid) >= 2, "the workers never came up: " + log.read_text()
        time.sleep(1.0)  # busy on cases
        os.kill(proc.pid, signal.SIGTERM)  # to the main process only, as `kill PID` does
        code = proc.wait(timeout=60)
        gone = time.monotonic() + 60.0
        while group_alive(proc.pid) and time.monotonic() < gone:
            time.sleep(0.05)
        workers_left = group_alive(proc.pid)
    finally:
        if group_alive(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)
    err = log.read_text()
    tally("processes", code, err)
    assert code == 130, err
    assert not workers_left  # before: two workers ran on, orphaned
    assert err.strip().splitlines()[-1] == "hydromount: interrupted (SIGTERM)"
    assert sorted(p.name for p in out.iterdir()) == []  # no output file, partial or whole
