"""The benchmark runner: run tasks into a run folder, skipping those already there (resume).

A task is one (problem, solver with its parameters, repeat); :func:`make_tasks` builds them
(see :mod:`rodbench.runner.tasks`). Its seed and its key are sha256 hashes of those coordinates (the
key also covers the budgets), so a task is the same task in every run. :func:`run_tasks` skips
tasks whose key is already in the run folder (``force`` drops and reruns them) and appends one
row per finished task to the store.

Each task runs in a worker subprocess (``python -m rodbench.runner.worker FD``, see
:mod:`rodbench.runner.worker`) started with BLAS, OpenMP and numba threads pinned to one, that has
warmed up the forward model's kernels before its first task. The parent enforces the time limit
from outside: a task still running ``time_limit`` plus a grace period after it was sent is
killed and recorded as ``timeout``, and a fresh worker takes the next task. An exception in the
solver is recorded as ``error`` with its message (the traceback goes to the worker's log). The
local executor keeps one long-lived worker per slot; the Dask executor gives each Dask worker
thread one such subprocess of its own, so the rows are the same (see
:mod:`rodbench.runner.executors`).

Plug-in solvers reach the workers in three ways: the module that defines a task's solver class
is imported by the worker before the task runs (so define plug-ins in an importable module, not
in ``__main__``); modules named in the environment variable ``RODBENCH_PLUGINS`` (comma
separated) are imported by the parent and by every worker (:func:`import_plugins`); and packages
that declare the entry-point group ``rodbench.solvers`` are loaded by the registry. Workers get
the parent's ``sys.path``.
"""

from __future__ import annotations

import datetime
import os
import secrets
import sys
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from rodbench.errors import InputError
from rodbench.machine import usable_cores
from rodbench.runner.executors import dask_outcomes, local_outcomes
from rodbench.runner.store import COLUMNS, ResultStore, problem_id
from rodbench.runner.tasks import Task
from rodbench.validation import check_count

EXECUTORS = ("local", "dask")
KILL_GRACE_S = 5.0
"""How long past its time limit a task may run before it is killed."""


@dataclass(frozen=True)
class RunSummary:
    """What :func:`run_tasks` did."""

    directory: Path
    run_id: str
    n_tasks: int
    n_skipped: int
    counts: dict[str, int] = field(default_factory=dict)
    wall_time_s: float = 0.0

    @property
    def n_run(self) -> int:
        return sum(self.counts.values())


def new_run_id() -> str:
    """UTC time and a random suffix, e.g. ``20261213T101500Z-3fa2c1``."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y%m%dT%H%M%SZ")
    return f"{now}-{secrets.token_hex(3)}"


def _row(task: Task, outcome: Mapping[str, Any], run_id: str) -> dict[str, Any]:
    """The results row of a finished task, in :data:`~rodbench.runner.store.COLUMNS` order."""
    values = {"run_id": run_id, **task.fields(), **outcome}
    return {name: values.get(name) for name in COLUMNS}


def _progress_postfix(counts: Counter) -> dict[str, int]:
    return {
        "done": counts["done"] + counts["budget"],
        "failed": counts["error"] + counts["timeout"],
    }


def run_tasks(
    tasks: Sequence[Task],
    directory: str | os.PathLike,
    *,
    workers: int | None = None,
    executor: str = "local",
    scheduler: str | None = None,
    force: bool = False,
    quiet: bool = True,
    kill_grace: float = KILL_GRACE_S,
) -> RunSummary:
    """Run the tasks not yet in ``directory`` and append a row for each as it finishes.

    Parameters
    ----------
    tasks : sequence of Task
        From :func:`make_tasks`; repeated keys run once.
    directory : path
        The run folder (``results.jsonl``, ``results.parquet``, ``results.csv``,
        ``problems.jsonl``, ``logs/``).
    workers : int, optional
        Parallel tasks (default: the CPUs this process may use).
    executor : {"local", "dask"}
        Local worker subprocesses, or a Dask distributed cluster.
    scheduler : str, optional
        Dask scheduler address; without one, the Dask executor starts a LocalCluster.
    force : bool
        Drop the rows of these tasks first and run them all again.
    quiet : bool
        No progress bar.
    kill_grace : float
        Seconds past its time limit after which a task is killed and recorded as timeout.

    Returns
    -------
    RunSummary
        ``results.parquet`` and ``results.csv`` are written from ``results.jsonl`` when the
        run ends, also when it is interrupted.
    """
    if executor not in EXECUTORS:
        raise InputError(f"executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    if scheduler is not None and executor != "dask":
        raise InputError("a scheduler address needs the dask executor")
    if workers is not None:
        workers = check_count("workers", workers)
    unique = list({t.key: t for t in tasks}.values())
    run_id = new_run_id()
    counts: Counter = Counter()
    start = time.perf_counter()
    with ResultStore(directory) as store:
        if force:
            store.remove({t.key for t in unique})
        done = store.keys()
        todo = [t for t in unique if t.key not in done]
        store.add_problems({problem_id(t.problem): t.problem for t in unique}.values())
        n_workers = max(1, min(workers or usable_cores(), len(todo)))
        try:
            if todo:
                if executor == "local":
                    logs = store.directory / "logs"
                    outcomes = local_outcomes(todo, n_workers, kill_grace, logs)
                else:
                    outcomes = dask_outcomes(todo, n_workers, kill_grace, scheduler)
                bar = tqdm(total=len(todo), unit="task", desc="rodbench run", disable=quiet,
                           file=sys.stderr, dynamic_ncols=True)
                with closing(outcomes), bar:
                    for task, outcome in outcomes:
                        row = _row(task, outcome, run_id)
                        store.append(row)
                        counts[row["status"]] += 1
                        bar.set_postfix(_progress_postfix(counts), refresh=False)
                        bar.update()
        finally:
            store.export()
    return RunSummary(
        Path(directory), run_id, len(unique), len(unique) - len(todo), dict(counts),
        time.perf_counter() - start,
    )
