"""The benchmark runner: tasks, isolated worker processes, executors, resume.

A task is one (problem, solver with its parameters, repeat). Its seed and its key are sha256
hashes of those coordinates (the key also covers the budgets), so a task is the same task in
every run. :func:`run_tasks` skips tasks whose key is already in the run folder (``force``
drops and reruns them) and appends one row per finished task to the store.

Each task runs in a worker subprocess (``python -m rodbench.runner FD``) started with BLAS, OpenMP
and numba threads pinned to one, that has warmed up the forward model's kernels before its first
task. The parent enforces the time limit from outside: a task still running ``time_limit`` plus
a grace period after it was sent is killed and recorded as ``timeout``, and a fresh worker takes
the next task. An exception in the solver is recorded as ``error`` with its message (the
traceback goes to the worker's log). The local executor keeps one long-lived worker per slot;
the Dask executor gives each Dask worker thread one such subprocess of its own, so the rows are
the same.

Plug-in solvers reach the workers in three ways: the module that defines a task's solver class
is imported by the worker before the task runs (so define plug-ins in an importable module, not
in ``__main__``); modules named in the environment variable ``RODBENCH_PLUGINS`` (comma
separated) are imported by the parent and by every worker; and packages that declare the
entry-point group ``rodbench.solvers`` are loaded by the registry. Workers get the parent's
``sys.path``.
"""

from __future__ import annotations

import datetime
import functools
import hashlib
import importlib
import importlib.metadata
import os
import platform
import secrets
import socket
import subprocess
import sys
import threading
import time
import traceback
from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from contextlib import closing
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from pathlib import Path
from queue import SimpleQueue
from typing import Any

from tqdm import tqdm

import rodbench
from rodbench.errors import InputError
from rodbench.objective import PENALTY
from rodbench.problem import Problem
from rodbench.solver import registry, run_solver
from rodbench.store import COLUMNS, ResultStore, dumps, problem_id

PLUGINS_ENV = "RODBENCH_PLUGINS"
"""Environment variable: comma-separated modules that register solvers, imported everywhere."""
THREAD_ENV = {
    name: "1"
    for name in (
        "OMP_NUM_THREADS",
        "OPENBLAS_NUM_THREADS",
        "MKL_NUM_THREADS",
        "VECLIB_MAXIMUM_THREADS",
        "NUMEXPR_NUM_THREADS",
        "NUMBA_NUM_THREADS",
    )
}
"""Set in every worker's environment before it starts, so that times compare."""
EXECUTORS = ("local", "dask")
DEFAULT_TIME_LIMIT_S = 600.0
"""Time limit of a task when none is given."""
KILL_GRACE_S = 5.0
"""How long past its time limit a task may run before it is killed."""
STARTUP_TIMEOUT_S = 300.0
"""How long a worker may take to import and warm up (a cold numba cache compiles)."""
BASE_PACKAGES = ("numpy", "scipy", "numba", "llvmlite")
"""Packages whose versions every row records, beside Python and the solvers' requirements."""


# -- plug-ins --------------------------------------------------------------------------
def import_plugins() -> None:
    """Import the modules named in ``RODBENCH_PLUGINS``, registering their solvers.

    Raises
    ------
    InputError
        When one cannot be imported.
    """
    for name in filter(None, (n.strip() for n in os.environ.get(PLUGINS_ENV, "").split(","))):
        try:
            importlib.import_module(name)
        except ImportError as exc:
            raise InputError(
                f"cannot import plug-in module {name!r} named in {PLUGINS_ENV}: {exc}"
            ) from None


# -- tasks -----------------------------------------------------------------------------
def _digest(value: Any) -> str:
    return hashlib.sha256(dumps(value).encode()).hexdigest()


@dataclass(frozen=True, eq=False)
class Task:
    """One (problem, solver with its parameters, repeat) under one budget.

    Attributes
    ----------
    problem : Problem
    solver : str
        Registered solver name.
    params : dict
        The solver's hyperparameters, defaults included.
    repeat : int
        Repeat index; the task seed is derived from it.
    budget_evals : int or None
        Evaluation budget.
    time_limit : float
        Time limit in seconds, enforced by the objective and, past a grace period, by a kill.
    suite : str
        Suite the task was run under (recorded, not part of the key).
    """

    problem: Problem
    solver: str
    params: Mapping[str, Any]
    repeat: int
    budget_evals: int | None
    time_limit: float
    suite: str = "custom"

    @property
    def coordinates(self) -> dict[str, Any]:
        """What the task seed is hashed from: problem id, solver, parameters, repeat."""
        return {
            "problem": problem_id(self.problem),
            "solver": self.solver,
            "params": dict(self.params),
            "repeat": self.repeat,
        }

    @functools.cached_property
    def seed(self) -> int:
        """32-bit seed from the sha256 of the coordinates."""
        return int(_digest(self.coordinates)[:8], 16)

    @functools.cached_property
    def key(self) -> str:
        """Hash of the coordinates and the budgets: the task's identity in a run folder."""
        budgets = {"budget_evals": self.budget_evals, "time_limit_s": self.time_limit}
        return _digest({**self.coordinates, **budgets})[:20]

    def fields(self) -> dict[str, Any]:
        """The row columns that the task alone decides."""
        p = self.problem
        return {
            "task_key": self.key,
            "suite": self.suite,
            "problem": problem_id(p),
            "family": p.family,
            "instance": p.instance,
            "problem_seed": p.seed,
            "solver": self.solver,
            "solver_params": dumps(self.params),
            "repeat": self.repeat,
            "seed": self.seed,
            "budget_evals": self.budget_evals,
            "time_limit_s": self.time_limit,
            "n_nodes": p.n_nodes,
            "dl_over_lgb": p.dl_over_lgb,
            "stable_target": p.feasible,
        }

    def payload(self) -> dict[str, Any]:
        """What a worker needs to run the task."""
        return {
            "problem": self.problem,
            "solver": self.solver,
            "solver_module": registry[self.solver].__module__,
            "params": dict(self.params),
            "seed": self.seed,
            "budget_evals": self.budget_evals,
            "time_limit": self.time_limit,
        }


def resolve_params(solver: str, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """A solver's hyperparameters with ``overrides`` applied, checked against the registry.

    Raises
    ------
    InputError
        For an unknown solver, one defined in ``__main__``, one whose requirements are
        missing, or an unknown parameter.
    """
    try:
        cls = registry[solver]
    except KeyError as exc:
        raise InputError(exc.args[0]) from None
    if cls.__module__ == "__main__":
        raise InputError(
            f"solver {solver!r} is defined in __main__, which worker processes cannot import; "
            "define it in a module"
        )
    if not cls.available():
        raise InputError(f"solver {solver!r} needs {', '.join(cls.requires)}, not all installed")
    unknown = sorted(set(overrides or {}) - set(cls.parameters))
    if unknown:
        known = ", ".join(sorted(cls.parameters)) or "none"
        raise InputError(
            f"solver {solver!r} has no parameter {', '.join(unknown)} (it has: {known})"
        )
    return {**cls.parameters, **(overrides or {})}


def make_tasks(
    problems: Sequence[Problem],
    solvers: Sequence[str],
    *,
    params: Mapping[str, Mapping[str, Any]] | None = None,
    seeds: int = 1,
    budget_evals: int | None = None,
    time_limit: float | None = None,
    suite: str = "custom",
) -> list[Task]:
    """Every (problem, solver, repeat) task, problem by problem.

    Parameters
    ----------
    problems : sequence of Problem
    solvers : sequence of str
        Registered solver names.
    params : mapping, optional
        Solver name -> hyperparameter overrides.
    seeds : int
        Repeats per (problem, solver); each repeat has its own derived seed.
    budget_evals : int, optional
        Evaluation budget of each task.
    time_limit : float, optional
        Time limit of each task in seconds (default :data:`DEFAULT_TIME_LIMIT_S`).
    suite : str
        Suite name recorded with the rows.
    """
    if seeds < 1:
        raise InputError(f"--seeds must be at least 1, got {seeds}")
    if budget_evals is not None and budget_evals < 1:
        raise InputError(f"--budget-evals must be at least 1, got {budget_evals}")
    limit = DEFAULT_TIME_LIMIT_S if time_limit is None else float(time_limit)
    if not 0 < limit < float("inf"):
        raise InputError(f"--time-limit must be positive and finite, got {time_limit}")
    params = params or {}
    stray = sorted(set(params) - set(solvers))
    if stray:
        raise InputError(f"parameters are set for {', '.join(stray)}, which is not run")
    resolved = {name: resolve_params(name, params.get(name)) for name in solvers}
    return [
        Task(problem, name, resolved[name], repeat, budget_evals, limit, suite)
        for problem in problems
        for name in dict.fromkeys(solvers)
        for repeat in range(seeds)
    ]


# -- the worker subprocess (child side) ------------------------------------------------
def _exit_with_parent() -> None:
    """Exit when the parent dies (a killed run must not leave a hanging solver behind)."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _warm_up() -> None:
    """Load (or compile) the forward model's kernels before the first timed task."""
    import numpy as np

    from rodbench.inverse import natural_from_turning
    from rodbench.statics import solve_static, solve_static_batch

    solve_static(np.zeros(3), 0.1)
    solve_static_batch(np.zeros((2, 3)), 0.1)
    natural_from_turning(np.zeros(3), 0.1)


def _machine() -> str:
    """Host, architecture, OS, CPU model and CPU count, in one line."""
    cpu = platform.processor()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        models = [ln.split(":", 1)[1].strip() for ln in cpuinfo.read_text().splitlines()
                  if ln.startswith("model name")]
        cpu = models[0] if models else cpu
    return (f"{platform.node()}: {platform.machine()}, {platform.system()} {platform.release()}, "
            f"{cpu or 'unknown CPU'}, {os.cpu_count()} CPUs")


def _version(module: str) -> str | None:
    """Installed version of the distribution that provides ``module``, if any."""
    try:
        return importlib.metadata.version(module)
    except importlib.metadata.PackageNotFoundError:
        pass
    for dist in importlib.metadata.packages_distributions().get(module, []):
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            continue
    return None


def _versions() -> dict[str, str]:
    """Python, :data:`BASE_PACKAGES` and every registered solver's requirements."""
    modules = [*BASE_PACKAGES, *(m for name in registry for m in registry[name].requires)]
    versions = {m: _version(m) for m in dict.fromkeys(modules)}
    return {"python": platform.python_version(), **{m: v for m, v in versions.items() if v}}


def _solve(payload: Mapping[str, Any]) -> dict[str, Any]:
    """Run one task in this process; the outcome's keys are row columns."""
    start = time.perf_counter()
    try:
        importlib.import_module(payload["solver_module"])
        res = run_solver(
            payload["solver"],
            payload["problem"],
            params=payload["params"],
            seed=payload["seed"],
            budget_evals=payload["budget_evals"],
            time_limit=payload["time_limit"],
        )
    except Exception as exc:
        traceback.print_exc()
        message = " ".join(f"{type(exc).__name__}: {exc}".split())
        return {"status": "error", "message": message, "wall_time_s": time.perf_counter() - start}
    score = res.score
    trace = [[p.n_evals, p.seconds, p.best_error] for p in res.trace]
    final = score.error + (0.0 if score.converged and score.stable else PENALTY)
    if not trace or trace[-1][2] > final:
        trace.append([res.n_evals, res.wall_time_s, final])
    return {
        "status": res.status,
        "message": res.message,
        "error": score.error,
        "max_deviation": score.max_deviation,
        "natural_error": score.natural_error,
        "clean_error": score.clean_error,
        "design_converged": score.converged,
        "design_stable": score.stable,
        "n_evals": res.n_evals,
        "n_node_evals": res.n_node_evals,
        "wall_time_s": res.wall_time_s,
        "trace": dumps(trace),
        "natural": dumps(res.natural),
    }


def _serve(fd: int) -> None:
    """Worker main loop: set up, report ready, then answer one task at a time until EOF."""
    conn = Connection(fd)
    _exit_with_parent()
    sys.path[:] = conn.recv()["sys_path"]
    import_plugins()
    _warm_up()
    conn.send({
        "rodbench_version": rodbench.__version__,
        "versions": dumps(_versions()),
        "machine": _machine(),
    })
    while True:
        try:
            payload = conn.recv()
        except EOFError:
            return
        conn.send(_solve(payload))


# -- the worker subprocess (parent side) -----------------------------------------------
def _utc_now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="milliseconds")


def worker_env() -> dict[str, str]:
    """The environment of a worker: this one with :data:`THREAD_ENV` set."""
    return {**os.environ, **THREAD_ENV}


class Worker:
    """A worker subprocess that runs one task at a time and is killed past a task's limit.

    Parameters
    ----------
    log_path : Path
        File that collects the worker's stdout and stderr (solver output, tracebacks).
    """

    def __init__(self, log_path: Path) -> None:
        self.log_path = log_path
        self._proc: subprocess.Popen | None = None
        self._conn: Connection | None = None
        self._environment: dict[str, Any] = {}
        self._closed = False
        self._lock = threading.Lock()

    def _log_tail(self) -> str:
        lines = self.log_path.read_text(errors="replace").strip().splitlines()
        return lines[-1] if lines else "no output"

    def _start(self) -> None:
        with self._lock:
            if self._closed:
                raise RuntimeError("worker closed")
            ours, theirs = socket.socketpair()
            with self.log_path.open("ab") as log:
                self._proc = subprocess.Popen(
                    [sys.executable, "-m", "rodbench.runner", str(theirs.fileno())],
                    pass_fds=(theirs.fileno(),),
                    env=worker_env(),
                    stdin=subprocess.DEVNULL,
                    stdout=log,
                    stderr=subprocess.STDOUT,
                    start_new_session=True,
                )
            theirs.close()
            self._conn = Connection(ours.detach())
        self._conn.send({"sys_path": sys.path})
        try:
            if not self._conn.poll(STARTUP_TIMEOUT_S):
                raise EOFError
            self._environment = self._conn.recv()
        except (EOFError, OSError):
            code = self.stop()
            raise RuntimeError(
                f"a worker did not start (exit code {code}; {self._log_tail()}; "
                f"log in {self.log_path})"
            ) from None

    def stop(self) -> int | None:
        """Kill the subprocess if it runs; returns its exit code."""
        with self._lock:
            proc, conn, self._proc, self._conn = self._proc, self._conn, None, None
        if proc is None:
            return None
        proc.kill()
        code = proc.wait()
        if conn is not None:
            conn.close()
        return code

    def close(self) -> None:
        """Stop for good: a closed worker refuses to start again."""
        with self._lock:
            self._closed = True
        self.stop()

    def run(self, payload: Mapping[str, Any], limit: float) -> dict[str, Any]:
        """Run one task, killing the subprocess after ``limit`` seconds.

        Returns the outcome: row columns from ``status`` to ``machine``.
        """
        if self._proc is None:
            self._start()
        started_at = _utc_now()
        start = time.perf_counter()
        conn = self._conn
        try:
            conn.send(payload)
            if conn.poll(limit):
                outcome = conn.recv()
            else:
                self.stop()
                outcome = {
                    "status": "timeout",
                    "message": f"killed after {limit:.3g} s, past its time limit",
                    "wall_time_s": time.perf_counter() - start,
                }
        except (EOFError, OSError):
            code = self.stop()
            outcome = {
                "status": "error",
                "message": f"the worker process died (exit code {code}; {self._log_tail()})",
                "wall_time_s": time.perf_counter() - start,
            }
        return {**outcome, "started_at": started_at, **self._environment}


# -- executors -------------------------------------------------------------------------
def _local_outcomes(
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


def _dask_outcomes(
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


# -- the run ---------------------------------------------------------------------------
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


def _available_cpus() -> int:
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def new_run_id() -> str:
    """UTC time and a random suffix, e.g. ``20261213T101500Z-3fa2c1``."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y%m%dT%H%M%SZ")
    return f"{now}-{secrets.token_hex(3)}"


def _row(task: Task, outcome: Mapping[str, Any], run_id: str) -> dict[str, Any]:
    """The results row of a finished task, columns in :data:`~rodbench.store.COLUMNS` order."""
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
        raise InputError(f"--executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    if scheduler is not None and executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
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
        n_workers = max(1, min(workers or _available_cpus(), len(todo)))
        try:
            if todo:
                if executor == "local":
                    logs = store.directory / "logs"
                    outcomes = _local_outcomes(todo, n_workers, kill_grace, logs)
                else:
                    outcomes = _dask_outcomes(todo, n_workers, kill_grace, scheduler)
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


if __name__ == "__main__":
    _serve(int(sys.argv[1]))
