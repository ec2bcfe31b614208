"""A named suite run by named solvers into a run folder: what ``rodbench run`` calls.

:func:`run_suite` checks the solver labels, makes the suite's problems and the tasks, and runs
the missing ones with :func:`~rodbench.runner.run.run_tasks`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from rodbench.benchmark.presets import split_label
from rodbench.benchmark.solver import solver_registry
from rodbench.benchmark.suites import load_suite, suite_label
from rodbench.defaults import (
    BUDGET_WORK,
    RUN_OUT,
    RUN_SEEDS,
    RUN_SOLVERS,
    RUN_SUITE,
    RUN_TIME_LIMIT_S,
)
from rodbench.errors import InputError
from rodbench.runner.plugins import import_plugins
from rodbench.runner.run import RunSummary, run_tasks
from rodbench.runner.tasks import make_tasks


def check_solver_labels(labels: Sequence[str]) -> list[str]:
    """The labels (``NAME`` or ``NAME:PRESET``) as a list, each naming a registered solver.

    The plug-ins of :envvar:`RODBENCH_PLUGINS` and of the entry points are loaded first.

    Raises
    ------
    InputError
        When no label is given, or one names no registered solver (the sentence lists them).
    """
    import_plugins()
    labels = list(labels)
    if not labels:
        raise InputError("no solver to run")
    unknown = [label for label in labels if split_label(label)[0] not in solver_registry]
    if unknown:
        raise InputError(
            f"no solver named {', '.join(unknown)}; known solvers: {', '.join(solver_registry)}"
        )
    return labels


def run_suite(
    suite: str = RUN_SUITE,
    solvers: Sequence[str] = RUN_SOLVERS,
    out: str | os.PathLike[str] | None = None,
    *,
    params: Mapping[str, Mapping[str, Any]] | None = None,
    seeds: int = RUN_SEEDS,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float = RUN_TIME_LIMIT_S,
    workers: int | None = None,
    executor: str = "local",
    scheduler: str | None = None,
    force: bool = False,
    quiet: bool = True,
) -> RunSummary:
    """Run every (problem, solver, seed) task of a named suite into a run folder.

    Each task runs in a worker process under its own budget and time limit, and appends one
    row to ``out/results.jsonl`` (also written as Parquet and CSV); the tasks already there
    are skipped, so a second call resumes the first.

    Parameters
    ----------
    suite : str
        Name of a suite of :data:`rodbench.benchmark.suites.SUITES`.
    solvers : sequence of str
        Solver labels, ``NAME`` or ``NAME:PRESET`` (a preset written by
        :func:`rodbench.tune_preset`).
    out : path-like, optional
        The run folder; default ``results/SUITE``.
    params : mapping, optional
        Solver label -> {parameter: value}, overriding the solver's defaults.
    seeds : int
        Seeded repeats per problem and solver.
    budget_evals, budget_work : optional
        Forward solves per task, and work in full-rod solves per task; with neither given,
        :data:`rodbench.defaults.BUDGET_WORK`.
    time_limit : float
        Seconds per task; a task still running a few seconds past it is recorded as a
        timeout.
    workers : int, optional
        Tasks in parallel (default: the available CPUs).
    executor : {"local", "dask"}
        Local worker processes or a Dask distributed cluster.
    scheduler : str, optional
        Dask scheduler address (default: start a LocalCluster).
    force : bool
        Rerun the tasks already in ``out``, dropping their rows first.
    quiet : bool
        No progress bar.

    Returns
    -------
    RunSummary
        Tasks run, skipped and their statuses, the folder and the wall time.

    Raises
    ------
    InputError
        For an unknown suite, solver or parameter, a bad budget, or a folder that cannot be
        written.
    WorkerError
        When the worker processes cannot start.
    """
    labels = check_solver_labels(solvers)
    if budget_evals is None and budget_work is None:
        budget_work = BUDGET_WORK
    tasks = make_tasks(
        load_suite(suite),
        labels,
        params=params,
        seeds=seeds,
        budget_evals=budget_evals,
        budget_work=budget_work,
        time_limit=time_limit,
        suite=suite_label(suite),
    )
    folder = Path(out) if out is not None else Path(RUN_OUT) / suite
    return run_tasks(tasks, folder, workers=workers, executor=executor, scheduler=scheduler,
                     force=force, quiet=quiet)
