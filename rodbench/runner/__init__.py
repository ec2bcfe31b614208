"""The benchmark runner: tasks, worker subprocesses, executors (local and Dask), the
resumable result store and plug-in loading. :func:`run_tasks` is the entry point;
:func:`run_suite` runs a named suite with it."""

from rodbench.runner.plugins import PLUGINS_ENV, import_plugins
from rodbench.runner.run import EXECUTORS, KILL_GRACE_S, RunSummary, new_run_id, run_tasks
from rodbench.runner.suite_run import check_solver_labels, run_suite
from rodbench.runner.tasks import Task, make_tasks

__all__ = [
    "EXECUTORS",
    "KILL_GRACE_S",
    "PLUGINS_ENV",
    "RunSummary",
    "Task",
    "check_solver_labels",
    "import_plugins",
    "make_tasks",
    "new_run_id",
    "run_suite",
    "run_tasks",
]
