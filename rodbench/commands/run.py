"""``rodbench run``: run solvers on a problem suite into a results folder.

With no arguments it runs the main job (:data:`~rodbench.defaults.RUN_SUITE` with
:data:`~rodbench.defaults.RUN_SOLVERS` under :data:`~rodbench.defaults.MAIN_JOB_BUDGET_WORK`
and :data:`~rodbench.defaults.MAIN_JOB_TIME_LIMIT_S`, minutes on two cores),
prints its budget and then writes its report. The run itself is :func:`rodbench.run_suite`.
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Sequence
from typing import Any

from rodbench.benchmark.presets import split_label
from rodbench.benchmark.solver import solver_registry
from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument
from rodbench.defaults import (
    BUDGET_WORK,
    MAIN_JOB_BUDGET_WORK,
    MAIN_JOB_TIME_LIMIT_S,
    RUN_OUT,
    RUN_SEEDS,
    RUN_SOLVERS,
    RUN_SUITE,
    RUN_TIME_LIMIT_S,
)
from rodbench.errors import InputError
from rodbench.runner import EXECUTORS, RunSummary
from rodbench.runner.suite_run import check_solver_labels, run_suite
from rodbench.validation import argument_type

WHAT_TO_RUN = ("suite", "solvers", "seeds", "budget_evals", "budget_work", "time_limit",
               "settings")
"""Options that change what runs; with none of them ``run`` is the main job. Where to write
(``-o/--output``, ``--force``), how loud to be and how to run (``--quiet``, ``--workers``,
``--executor``, ``--scheduler``) keep the main job's budgets."""
_TRUE = {"true", "1", "yes", "on"}
_FALSE = {"false", "0", "no", "off"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "run",
        help=SUMMARIES["run"],
        description="Run every (problem, solver, seed) task of a suite, each in a worker process "
        "with its own time limit, and append one row per finished task to DIR/results.jsonl "
        "(also written as results.parquet and results.csv). Rerunning skips the tasks already "
        "there. Plug-in solvers come from installed packages (entry-point group "
        "rodbench.solvers) or from the modules named in RODBENCH_PLUGINS. With no arguments, "
        f"runs the main job (suite {RUN_SUITE}, solvers {','.join(RUN_SOLVERS)}, "
        f"{MAIN_JOB_BUDGET_WORK:g} work and {MAIN_JOB_TIME_LIMIT_S:g} s per task) and writes its "
        "report.",
    )
    p.add_argument("--suite", metavar="NAME", help=f"problem suite (default {RUN_SUITE})")
    p.add_argument("--solvers", metavar="A,B,...",
                   help=f"solvers to run (default {','.join(RUN_SOLVERS)}); SOLVER:NAME "
                   "runs a solver with the preset NAME written by rodbench tune (e.g. ga:tuned)")
    p.add_argument("--seeds", type=argument_type(1), metavar="K",
                   help=f"seeded repeats per problem and solver (default {RUN_SEEDS})")
    p.add_argument("--budget-evals", type=argument_type(1), metavar="N",
                   help="forward solves per task, each counting one (default: none)")
    p.add_argument("--budget-work", type=argument_type("positive"), metavar="W",
                   help="work per task in full-rod solves: a solve of an n-node (sub-)rod "
                   f"counts n/N (default {BUDGET_WORK:g} when no budget is given)")
    p.add_argument("--time-limit", type=argument_type("positive"), metavar="S",
                   help=f"seconds per task (default {RUN_TIME_LIMIT_S:g}); a task still "
                   "running a few seconds past it is killed and recorded as timeout")
    p.add_argument("--set", action="append", dest="settings", metavar="SOLVER.PARAM=VALUE",
                   help="override a solver hyperparameter (repeatable)")
    p.add_argument("--workers", type=argument_type(1), metavar="W",
                   help="tasks in parallel (default: the available CPUs)")
    p.add_argument("--executor", choices=EXECUTORS,
                   help="local worker processes (default) or a Dask distributed cluster")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (default: start a LocalCluster)")
    add_output_argument(p, metavar="DIR", help=f"run folder (default {RUN_OUT}/SUITE)",
                        old_spelling=True)
    p.add_argument("--force", action="store_true",
                   help="rerun tasks already in DIR (their old rows are dropped first)")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    p.set_defaults(func=run)


def _coerce(text: str, default: Any, item: str) -> Any:
    """``text`` as a value of the type of the parameter's default (JSON when untyped)."""
    if isinstance(default, bool):
        if text.lower() in _TRUE | _FALSE:
            return text.lower() in _TRUE
    elif isinstance(default, int | float):
        try:
            return type(default)(text)
        except ValueError:
            pass
    elif isinstance(default, str):
        return text
    else:
        try:
            return json.loads(text)
        except ValueError:
            return text
    raise InputError(f"--set {item}: the value must be of type {type(default).__name__}")


def parse_settings(items: Sequence[str], solvers: Sequence[str]) -> dict[str, dict[str, Any]]:
    """``SOLVER.PARAM=VALUE`` items as solver -> {param: value}, typed like the defaults."""
    settings: dict[str, dict[str, Any]] = {}
    for item in items:
        key, eq, text = item.partition("=")
        solver, dot, param = key.rpartition(".")
        if not (eq and dot and solver and param):
            raise InputError(f"--set {item!r} is not of the form SOLVER.PARAM=VALUE")
        if solver not in solvers:
            raise InputError(f"--set {item}: solver {solver!r} is not among the solvers run")
        parameters = solver_registry[split_label(solver)[0]].parameters
        if param not in parameters:
            known = ", ".join(sorted(parameters)) or "none"
            raise InputError(f"--set {item}: {solver} has no parameter {param!r} (it has {known})")
        settings.setdefault(solver, {})[param] = _coerce(text, parameters[param], item)
    return settings


def _solver_names(text: str | None) -> list[str]:
    """``--solvers A,B,...`` as checked labels (the main job's solvers when not given)."""
    if text is None:
        return check_solver_labels(RUN_SOLVERS)
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise InputError("--solvers names no solver")
    return check_solver_labels(names)


def _budget_line(main_job: bool, suite: str, solvers: Sequence[str], seeds: int,
                 budget_evals: int | None, budget_work: float | None, time_limit: float) -> str:
    """What the run spends per task, said before it starts."""
    spend = [f"{budget_evals} forward solves"] if budget_evals is not None else []
    if budget_work is not None:
        spend.append(f"{budget_work:g} full-rod solves of work")
    return (f"{'main job' if main_job else 'run'}: suite {suite}, solvers {','.join(solvers)}, "
            f"{seeds} seeds, budget {' and '.join(spend)} and {time_limit:g} s per task")


def _summary(summary: RunSummary) -> str:
    counts = ", ".join(f"{n} {status}" for status, n in sorted(summary.counts.items()))
    where = summary.directory / "results.parquet"
    return (
        f"ran {summary.n_run} of {summary.n_tasks} tasks in {summary.wall_time_s:.0f} s"
        f" ({counts or 'nothing to do'}; {summary.n_skipped} already in {summary.directory})."
        f"\nresults: {where} (also results.csv, results.jsonl)"
    )


def run(args: argparse.Namespace) -> int:
    """Say the budget, run the missing tasks, say where the results went (and the report)."""
    main_job = not any(getattr(args, name) for name in WHAT_TO_RUN)
    if args.scheduler is not None and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    solvers = _solver_names(args.solvers)
    settings = parse_settings(args.settings or [], solvers)
    suite = args.suite or RUN_SUITE
    budget_work = args.budget_work
    if budget_work is None and args.budget_evals is None:
        budget_work = MAIN_JOB_BUDGET_WORK if main_job else BUDGET_WORK
    time_limit = RUN_TIME_LIMIT_S if args.time_limit is None else args.time_limit
    if main_job:
        time_limit = MAIN_JOB_TIME_LIMIT_S
    seeds = RUN_SEEDS if args.seeds is None else args.seeds
    print(_budget_line(main_job, suite, solvers, seeds, args.budget_evals, budget_work,
                       time_limit))
    summary = run_suite(
        suite,
        solvers,
        args.output or None,
        params=settings,
        seeds=seeds,
        budget_evals=args.budget_evals,
        budget_work=budget_work,
        time_limit=time_limit,
        workers=args.workers,
        executor=args.executor or "local",
        scheduler=args.scheduler,
        force=args.force,
        quiet=args.quiet,
    )
    if not args.quiet:
        print(_summary(summary))
    if main_job:
        from rodbench.report import build_report

        print(f"report: {build_report(summary.directory)}")
    elif not args.quiet:
        print(f"report: rodbench report {os.fspath(summary.directory)}")
    return 0
