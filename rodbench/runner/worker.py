"""The worker subprocess that runs tasks one at a time, and its parent-side handle.

A worker is started as ``python -P -m rodbench.runner.worker FD``, where ``FD`` is its end of a
socket pair, with BLAS, OpenMP and numba threads pinned to one (:data:`THREAD_ENV`). ``-P`` keeps
the folder it starts in off ``sys.path``, so a folder named ``rodbench`` there (the parent of a
clone, say) cannot shadow the installed package. The protocol on
that connection, all messages pickled:

1. the parent sends ``{"sys_path": [...]}``; the worker takes that ``sys.path``, imports the
   modules named in ``RODBENCH_PLUGINS`` and warms up the forward model's kernels;
2. the worker answers with its environment, the row columns ``rodbench_version``, ``versions``,
   ``machine``, ``commit`` and ``commit_dirty`` (:mod:`rodbench.provenance`) and
   ``yardstick_s``, the machine's speed measured once at the worker's start
   (:mod:`rodbench.yardstick`);
3. then, one at a time, the parent sends a task payload (:meth:`rodbench.runner.tasks.Task.payload`)
   and the worker answers with the outcome, row columns from ``status`` on, until the parent
   closes the connection.

The worker imports the module that defines a task's solver class before it runs the task, and
exits when its parent dies. The parent side, :class:`Worker`, enforces the time limit from
outside: a task still running past its limit is killed and recorded as ``timeout``, and the next
task starts a fresh subprocess. An exception in the solver is recorded as ``error`` with its
message (the traceback goes to the worker's log).
"""

from __future__ import annotations

import datetime
import importlib
import os
import socket
import subprocess
import sys
import threading
import time
import traceback
from collections.abc import Mapping
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from rodbench.benchmark.objective import PENALTY
from rodbench.benchmark.solver import run_solver, solver_registry
from rodbench.errors import WorkerError
from rodbench.machine import machine_line, package_versions
from rodbench.provenance import provenance
from rodbench.runner.margins import margin_columns
from rodbench.runner.plugins import import_plugins
from rodbench.runner.store import dumps
from rodbench.version import __version__
from rodbench.yardstick import measure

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
STARTUP_TIMEOUT_S = 300.0
"""How long a worker may take to import and warm up (a cold numba cache compiles)."""
BASE_PACKAGES = ("numpy", "scipy", "numba", "llvmlite")
"""Packages whose versions every row records, beside Python and the solvers' requirements."""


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

    from rodbench.inverse.closed_form import natural_from_turning
    from rodbench.model.inextensible import solve_static, solve_static_batch

    solve_static(np.zeros(3), 0.1)
    solve_static_batch(np.zeros((2, 3)), 0.1)
    natural_from_turning(np.zeros(3), 0.1)


def _versions() -> dict[str, str]:
    """Python, :data:`BASE_PACKAGES` and every registered solver's (and namespace's)
    requirements."""
    return package_versions(
        [*BASE_PACKAGES, *(m for name in solver_registry for m in solver_registry[name].requires),
         *(m for base in solver_registry.namespaces.values() for m in base.requires)]
    )


def _solve(payload: Mapping[str, Any]) -> dict[str, Any]:
    """Run one task in this process; the outcome's keys are row columns.

    A returned design is tested for the stiffness margin here, at task time
    (:func:`~rodbench.runner.margins.margin_columns`), so the report need not solve it again.
    """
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
            budget_work=payload.get("budget_work"),
        )
    except Exception as exc:
        traceback.print_exc()
        message = " ".join(f"{type(exc).__name__}: {exc}".split())
        return {"status": "error", "message": message, "wall_time_s": time.perf_counter() - start}
    score = res.score
    trace = [[p.n_evals, p.seconds, p.best_error, p.work] for p in res.trace]
    final = score.error + (0.0 if score.converged and score.stable else PENALTY)
    if not trace or trace[-1][2] > final:
        trace.append([res.n_evals, res.wall_time_s, final, res.work])
    return {
        "status": res.status,
        "message": res.message,
        "error": score.error,
        "max_deviation": score.max_deviation,
        "natural_error": score.natural_error,
        "clean_error": score.clean_error,
        "design_converged": score.converged,
        "design_stable": score.stable,
        **margin_columns(payload["problem"], res),
        "n_evals": res.n_evals,
        "n_node_evals": res.n_node_evals,
        "work": res.work,
        "wall_time_s": res.wall_time_s,
        "forward_time_s": res.forward_time_s,
        "solver_time_s": res.solver_time_s,
        "trace": dumps(trace),
        "natural": dumps(res.natural),
        "clamp": None if res.clamp is None else dumps([*res.clamp[0].tolist(), res.clamp[1]]),
        "parameters": None if res.parameters is None else dumps(res.parameters),
    }


def _serve(fd: int) -> None:
    """Worker main loop: set up, report ready, then answer one task at a time until EOF."""
    conn = Connection(fd)
    _exit_with_parent()
    sys.path[:] = conn.recv()["sys_path"]
    import_plugins()
    _warm_up()
    commit = provenance()
    conn.send({
        "rodbench_version": __version__,
        "versions": dumps(_versions()),
        "machine": machine_line(),
        "commit": commit.commit,
        "commit_dirty": commit.dirty,
        "yardstick_s": measure(),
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
                    [sys.executable, "-P", "-m", "rodbench.runner.worker", str(theirs.fileno())],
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
            raise WorkerError(
                f"a worker process did not start (exit code {code}; {self._log_tail()}; "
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

        Returns the outcome: row columns from ``status`` to ``yardstick_s``.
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



if __name__ == "__main__":
    _serve(int(sys.argv[1]))
