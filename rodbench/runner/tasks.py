"""Benchmark tasks: one (problem, solver with its parameters, repeat) under one budget.

A task's seed and its key are sha256 hashes of those coordinates (the key also covers the
budgets), so a task is the same task in every run; the runner uses the key to skip the tasks
already in a run folder.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from rodbench.benchmark.presets import resolve_preset, split_label
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import available_solver, solver_registry, supports
from rodbench.defaults import TASK_TIME_LIMIT_S
from rodbench.errors import InputError
from rodbench.runner.store import dumps, problem_id
from rodbench.validation import check_budgets, check_count


def _digest(value: Any) -> str:
    return hashlib.sha256(dumps(value).encode()).hexdigest()


@dataclass(frozen=True, eq=False)
class Task:
    """One (problem, solver with its parameters, repeat) under one budget.

    Attributes
    ----------
    problem : Problem
    solver : str
        Registered solver name, or ``SOLVER:PRESET`` for a solver with a named preset
        (:mod:`rodbench.benchmark.presets`); the rows carry it as their ``solver``.
    params : dict
        The solver's hyperparameters, defaults included.
    repeat : int
        Repeat index; the task seed is derived from it.
    budget_evals : int or None
        Evaluation budget: forward solves, each counting one.
    time_limit : float
        Time limit in seconds, enforced by the objective and, past a grace period, by a kill.
    suite : str
        Suite the task was run under (recorded, not part of the key).
    budget_work : float or None
        Work budget in full-rod solves: a solve of an n-node rod counts n / N.
    preset : dict or None
        The preset record the parameters came from.
    """

    problem: Problem
    solver: str
    params: Mapping[str, Any]
    repeat: int
    budget_evals: int | None
    time_limit: float
    suite: str = "custom"
    budget_work: float | None = None
    preset: Mapping[str, Any] | None = None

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
        if self.budget_work is not None:
            budgets["budget_work"] = self.budget_work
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
            "budget_work": self.budget_work,
            "time_limit_s": self.time_limit,
            "n_nodes": p.n_nodes,
            "dl_over_lgb": p.dl_over_lgb,
            "stable_target": p.feasible,
            "preset": None if self.preset is None else dumps(self.preset),
        }

    def payload(self) -> dict[str, Any]:
        """What a worker needs to run the task."""
        return {
            "problem": self.problem,
            "solver": split_label(self.solver)[0],
            "solver_module": solver_registry[split_label(self.solver)[0]].__module__,
            "params": dict(self.params),
            "seed": self.seed,
            "budget_evals": self.budget_evals,
            "budget_work": self.budget_work,
            "time_limit": self.time_limit,
        }


def resolve_params(solver: str, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """A solver's hyperparameters with ``overrides`` applied, checked against the registry.

    ``solver`` may be ``SOLVER:PRESET``: the preset's parameters come between the defaults
    and ``overrides``.

    Raises
    ------
    InputError
        For an unknown solver or preset, one defined in ``__main__``, one whose requirements
        are missing, or an unknown parameter.
    """
    solver, preset = resolve_preset(solver)
    overrides = {**(preset["params"] if preset else {}), **(overrides or {})}
    cls = available_solver(solver)
    if cls.__module__ == "__main__":
        raise InputError(
            f"solver {solver!r} is defined in __main__, which worker processes cannot import; "
            "define it in a module"
        )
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
    budget_work: float | None = None,
) -> list[Task]:
    """Every (problem, solver, repeat) task, problem by problem, where the solver claims the
    problem's scene (:attr:`~rodbench.benchmark.solver.Solver.scenes`); a problem posed in a
    design space (``tags["space"]``) only with the solvers that search spaces.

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
        Time limit of each task in seconds (default :data:`TASK_TIME_LIMIT_S`).
    suite : str
        Suite name recorded with the rows.
    budget_work : float, optional
        Work budget of each task, in full-rod solves.
    """
    seeds = check_count("seeds", seeds)
    budget_evals, budget_work, limit = check_budgets(budget_evals, budget_work, time_limit)
    limit = TASK_TIME_LIMIT_S if limit is None else limit
    params = params or {}
    stray = sorted(set(params) - set(solvers))
    if stray:
        raise InputError(f"parameters are set for {', '.join(stray)}, which is not run")
    resolved = {name: resolve_params(name, params.get(name)) for name in solvers}
    presets = {name: resolve_preset(name)[1] for name in solvers}
    classes = {name: available_solver(resolve_preset(name)[0]) for name in solvers}
    return [
        Task(problem, name, resolved[name], repeat, budget_evals, limit, suite, budget_work,
             presets[name])
        for problem in problems
        for name in dict.fromkeys(solvers)
        if supports(classes[name], problem)
        and ("space" not in problem.tags
             or solver_registry[resolve_preset(name)[0]].in_spaces(problem.tags["space"]))
        for repeat in range(seeds)
    ]
