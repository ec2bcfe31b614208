"""Executors: run tasks on worker subprocesses and yield their outcomes as they finish.

The local executor keeps one long-lived :class:`~rodbench.runner.worker.Worker` per slot; the Dask
executor gives each Dask worker thread one such subprocess of its own, so the rows are the same.
Both yield ``(task, outcome)`` pairs in the order the tasks finish.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from queue import SimpleQueue
from typing import Any

from rodbench.errors import InputError
from rodbench.runner.tasks import Task
from rodbench.runner.worker import Worker


def local_outcomes(
    tasks: Sequence[Task], n_workers: int, grace: float, log_dir: Path
) -> Iterator[tuple[Task, dict[str, Any]]]:
    """Run tasks on ``n_workers`` long-lived worker subprocesses; yield as they finish."""
    log_dir.mkdir(exist_ok=True)
    workers = [Worker(log_dir / f"worker-{i}.log") for i in range(n_workers)]
    idle: SimpleQueue[Worker] = SimpleQueue()
    for w in workers:
        idle.put(w)

    def work(task: Task) -> tuple[Task, dict[str, Any]]:
        worker = idle.get()
        try:
            return task, worker.run(task.payload(), task.time_limit + grace)
        finally:
            idle.put(worker)

    pool = ThreadPoolExecutor(n_workers, thread_name_prefix="rodbench-worker")
    try:
        futures = [pool.submit(work, task) for task in tasks]
        for future in as_completed(futures):
            yield future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
        for w in workers:
            w.close()
        pool.shutdown(wait=True)


_DASK_THREAD = threading.local()


def run_on_dask_worker(payload: Mapping[str, Any], limit: float) -> dict[str, Any]:
    """Run one task on this Dask worker thread's own long-lived worker subprocess.

    The subprocess logs to the Dask worker's local directory and exits with the Dask worker.
    """
    worker = getattr(_DASK_THREAD, "worker", None)
    if worker is None:
        from distributed import get_worker

        log = Path(get_worker().local_directory) / f"rodbench-{threading.get_ident()}.log"
        worker = _DASK_THREAD.worker = Worker(log)
    return worker.run(payload, limit)


def dask_outcomes(
    tasks: Sequence[Task], n_workers: int, grace: float, scheduler: str | None
) -> Iterator[tuple[Task, dict[str, Any]]]:
    """Run tasks on a Dask cluster (at ``scheduler``, or a LocalCluster of ``n_workers``)."""
    from distributed import Client, LocalCluster
    from distributed import as_completed as dask_completed

    cluster = None
    try:
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
            )
        client = Client(cluster if scheduler is None else scheduler, timeout="10s")
    except (OSError, TimeoutError) as exc:
        if cluster is not None:
            cluster.close()
        raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    try:
        futures = {
            client.submit(run_on_dask_worker, t.payload(), t.time_limit + grace, pure=False): t
            for t in tasks
        }
        for future in dask_completed(futures):
            yield futures[future], future.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
