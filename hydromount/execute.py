"""Run independent tasks here, in a local process pool or on a Dask cluster; write atomically.

One function, :func:`run_tasks`, maps a module-level function over a list of items and returns
the results in the items' order, whichever runs them:

- ``jobs=1`` (no scheduler): one after the other in this process;
- ``jobs=N``: a local pool of N processes (:class:`concurrent.futures.ProcessPoolExecutor`);
- ``scheduler="local"``: a :class:`distributed.LocalCluster` of ``workers`` processes with one
  thread each (the simulator's kernel holds the GIL, so threads would not help);
- ``scheduler="tcp://HOST:PORT"``: an existing Dask scheduler (a SLURM or Kubernetes cluster
  started by ``dask-jobqueue``, ``dask-kubernetes`` or ``dask scheduler`` / ``dask worker``);
  the workers need the same hydromount (and its dependencies) installed;
- ``scheduler=<distributed.Client>``: a client the caller owns (tests share one cluster).

A pool or a local cluster has at most as many workers as the process has cores
(:func:`capped_workers`; the command line says when it capped a request).  Ctrl-C
(``KeyboardInterrupt``, and SIGTERM, which the command line turns into one) cancels what has
not run, terminates the local pool's or the
local cluster's worker processes at once and re-raises, so the command line exits 130 within a
second or two with no worker left behind.  On an external cluster the futures are cancelled
(Dask cannot stop a task that a worker is already running; it finishes and is discarded).

:func:`atomic_path` is the other half of "no partial output": a file is written under a
temporary name in its folder and renamed onto its name only when complete.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from .datasets.atomic import atomic_path  # the one temp-name-then-rename writer (re-exported)
from .errors import InputError

__all__ = ["atomic_path", "capped_workers", "check_scheduler", "machine_cores", "run_tasks"]


def check_scheduler(scheduler: Any, workers: int | None = None) -> None:
    """Validate ``--scheduler`` and ``--workers`` before anything runs (an InputError if bad)."""
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    if scheduler is None or not isinstance(scheduler, str):
        return
    if scheduler != "local" and "://" not in scheduler and ":" not in scheduler:
        raise InputError(
            f"--scheduler: expected 'local' or a scheduler address such as "
            f"tcp://10.0.0.5:8786, got {scheduler!r}"
        )
    try:
        import distributed  # noqa: F401
    except ImportError:  # pragma: no cover - a dependency; only a broken install lacks it
        raise InputError(
            "--scheduler needs dask.distributed: pip install 'dask[distributed]'"
        ) from None


def machine_cores() -> int:
    """The cores this process may run on (its CPU affinity: a container's or a batch job's
    share, not the whole machine's)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def capped_workers(n: int, option: str) -> tuple[int, str | None]:
    """``n`` worker processes, at most :func:`machine_cores`; and the note saying so (or None).

    More processes than cores only share the cores (the kernel holds the GIL and the CPU), and
    each takes its own memory: ``--workers 12`` on 2 cores starts 2.
    """
    cores = machine_cores()
    if n <= cores:
        return n, None
    return cores, (
        f"note: {option} {n}: this machine gives hydromount {cores} "
        f"core{'s' if cores > 1 else ''}; running {cores} worker{'s' if cores > 1 else ''}"
    )


def run_tasks(
    fn: Callable[[Any], Any],
    items: Sequence[Any],
    *,
    jobs: int = 1,
    scheduler: Any = None,
    workers: int | None = None,
    on_result: Callable[[int, Any], Any] | None = None,
) -> list[Any]:
    """``[fn(item) for item in items]``, run serially, in a process pool or on Dask.

    Parameters
    ----------
    fn : callable
        A module-level function (it is pickled by reference to the workers).  It should not
        raise for an item's own failure: return the failure as a result instead.
    items : sequence
        Picklable arguments, one task each.
    jobs : int, optional
        Local pool size when ``scheduler`` is None; 1 (default) runs in this process.
    scheduler : None, "local", str or distributed.Client, optional
        Where to run (module notes).
    workers : int, optional
        Worker processes of a ``"local"`` cluster (default: ``jobs`` if above 1, else the
        number of cores).
    on_result : callable, optional
        Called in this process as ``on_result(index, result)`` as each task finishes, in the
        order they finish (to write a result file or move a progress bar).

    Returns
    -------
    list
        The results in the order of ``items``.
    """
    items = list(items)
    results: list[Any] = [None] * len(items)
    jobs = capped_workers(jobs, "--jobs")[0]  # (the command line says so: capped_workers)
    if workers is not None:
        workers = capped_workers(workers, "--workers")[0]

    def done(i: int, r: Any) -> None:
        results[i] = r
        if on_result is not None:
            on_result(i, r)

    if not items:
        return results
    if scheduler is not None:
        _run_dask(fn, items, scheduler, workers or (jobs if jobs > 1 else None), done)
    elif jobs <= 1 or len(items) == 1:
        for i, item in enumerate(items):
            done(i, fn(item))
    else:
        _run_pool(fn, items, jobs, done)
    return results


@contextlib.contextmanager
def _sigint_blocked() -> Iterator[None]:
    """Block SIGINT in this thread while a local pool forks its workers: they inherit the mask,
    so a Ctrl-C at the terminal, which reaches the whole process group, interrupts only this
    process, which then stops the workers itself.  The block lasts milliseconds.  (Dask's
    workers are spawned, which resets the mask: they are stopped the same way, but one that is
    still importing when Ctrl-C comes prints its KeyboardInterrupt.)"""
    import signal
    import threading

    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not (
        threading.main_thread()
    ):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _run_pool(fn, items, jobs, done) -> None:
    n = min(jobs, len(items))
    pool = ProcessPoolExecutor(max_workers=n, initializer=_worker_signals)
    try:
        with _sigint_blocked():  # the pool forks its workers on the first submits
            futures = {pool.submit(fn, item): i for i, item in enumerate(items[:n])}
        futures.update({pool.submit(fn, item): i for i, item in enumerate(items) if i >= n})
        for fut in as_completed(futures):
            done(futures[fut], fut.result())
    except BaseException:  # Ctrl-C or a failed task: stop the workers now, not at their end
        _terminate_pool(pool)
        raise
    pool.shutdown(wait=True)


def _worker_signals() -> None:
    """A pool worker dies of SIGTERM (the default), whatever handler it inherited: the command
    line's SIGTERM handler is for its own process (the one that stops the workers)."""
    import signal

    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _terminate_pool(pool: ProcessPoolExecutor) -> None:
    # Python 3.14 has ProcessPoolExecutor.terminate_workers(); before, the processes are
    # reachable only through the private _processes map.
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(timeout=1.0)
            if p.is_alive():
                p.kill()


def _run_dask(fn, items, scheduler, workers, done) -> None:
    from distributed import Client
    from distributed import as_completed as dask_completed

    cluster = client = None
    own = not isinstance(scheduler, Client)
    futures: list = []
    interrupted = False
    try:
        if not own:
            client = scheduler
        elif scheduler == "local":
            cluster = _local_cluster(workers)
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout="10s")
            except OSError as exc:
                raise InputError(f"--scheduler: cannot reach {scheduler}: {exc}") from None
        # pure=False: a task per item even when two items are equal (each has its own index)
        futures = client.map(fn, items, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for fut in dask_completed(futures):
            done(index[fut.key], fut.result())
    except BaseException:
        interrupted = True
        if client is not None:
            with contextlib.suppress(Exception):
                client.cancel(futures, force=True)
        if cluster is not None:
            _kill_cluster(cluster)
        raise
    finally:
        # after Ctrl-C the workers are gone already: do not wait on a clean hand-shake
        wait = 0.5 if interrupted else 5
        if own and client is not None:
            with contextlib.suppress(BaseException):
                client.close(timeout=wait)
        if cluster is not None:
            with contextlib.suppress(BaseException):
                cluster.close(timeout=wait)
            if interrupted:  # else distributed's atexit hook waits 10 s for a clean close
                from distributed.deploy.spec import SpecCluster

                SpecCluster._instances.discard(cluster)


def _local_cluster(workers: int | None):
    """A LocalCluster of ``workers`` processes with one thread each."""
    from distributed import LocalCluster

    # no worker at first, then scale: the cluster object exists at once, so a Ctrl-C while
    # the workers start (seconds on a loaded machine) can still stop them
    cluster = LocalCluster(
        n_workers=0,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":0",  # a free port: None still takes 8787 (its HTTP routes) and
        # warns when another cluster holds it
        silence_logs=logging.ERROR,  # a worker restart notice is not the user's business
    )
    cluster.scale(workers or machine_cores())
    return cluster


def _kill_cluster(cluster) -> None:
    """Terminate a LocalCluster's worker processes at once (a clean close waits for tasks)."""
    import signal

    from distributed.core import Status

    with contextlib.suppress(Exception):
        cluster.scale(0)  # no more workers to start
    for nanny in list(getattr(cluster, "workers", {}).values()):
        with contextlib.suppress(Exception):
            pid = nanny.pid
            nanny.status = Status.closing  # else the nanny starts a fresh worker at once
            if pid:
                os.kill(pid, signal.SIGKILL)
