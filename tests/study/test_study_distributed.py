"""On a real distributed.LocalCluster (2 worker processes, one thread each): a study and a
report give the same results as the serial run.  One cluster for the module (start-up is
seconds)."""

import sys
from pathlib import Path

import pandas as pd
import pytest
from study_files import write_study

from hydromount.reports.batch import run_report
from hydromount.study import read_study, run_study

sys.path.insert(0, str(Path(__file__).parents[1] / "reports"))
from report_cases import write_cases

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
        silence_logs=40,
    )  # fmt: skip
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_study_on_cluster_equals_serial(client, tmp_path):
    spec = read_study(write_study(tmp_path))
    serial = run_study(spec, tmp_path / "serial", figure=False)
    dask = run_study(spec, tmp_path / "dask", scheduler=client, figure=False)
    assert len(client.scheduler_info()["workers"]) == 2
    # the same code on the same inputs in other processes: identical to the last bit
    assert dask.table.equals(serial.table)
    assert pd.read_parquet(tmp_path / "dask" / "results.parquet").equals(serial.table)
    assert (tmp_path / "dask" / "results.csv").read_text() == (
        tmp_path / "serial" / "results.csv"
    ).read_text()


def test_report_on_cluster_equals_serial(client, tmp_path):
    manifest = write_cases(tmp_path, frequencies=(8.0, 16.0))
    serial = run_report(manifest, tmp_path / "serial")
    dask = run_report(manifest, tmp_path / "dask", scheduler=client)
    assert [o.name for o in dask.outcomes] == [o.name for o in serial.outcomes]
    assert (tmp_path / "dask" / "scores.csv").read_bytes() == (
        tmp_path / "serial" / "scores.csv"
    ).read_bytes()


def test_a_local_cluster_starts_beside_another_on_port_8787():
    """Another Dask scheduler (a second suite, a notebook's cluster) holds 8787, distributed's
    default HTTP port: hydromount's LocalCluster takes a free port instead of warning (the
    suite's filterwarnings = error turned that warning into a failure)."""
    import socket

    from hydromount.execute import _local_cluster

    holder = socket.socket()
    try:
        holder.bind(("", 8787))
        holder.listen()
    except OSError:  # already held by someone else: the condition under test all the same
        pass
    try:
        cluster = _local_cluster(1)
        try:
            assert cluster.scheduler.http_server.port != 8787
        finally:
            cluster.close()
    finally:
        holder.close()
