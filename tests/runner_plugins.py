"""Plug-in solvers for the runner and report tests, registered when this module is imported.

Only the tests' fixtures (through :func:`runner_helpers.plugin_solvers`, at run time) and the
worker processes (because it defines the solver classes of their tasks) import it, never
test collection, so that tests parametrised over the whole registry do not see these solvers.
"""

from __future__ import annotations

import os
import time
from typing import ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.inverse.closed_form import natural_from_target


@register_solver
class ExactSolver(Solver):
    """The closed-form natural shape, checked with one evaluation."""

    name = "test-exact"
    family = "test"
    deterministic = True

    def solve(self, problem: Problem, objective: Objective, rng: np.random.Generator):
        natural = natural_from_target(problem.target, problem.dl_over_lgb).natural
        objective(natural)
        return natural


@register_solver
class SearchSolver(Solver):
    """Random search with a shrinking step from a perturbed closed-form start."""

    name = "test-search"
    family = "test"
    parameters: ClassVar[dict] = {"start": 0.05, "iterations": 8, "candidates": 6, "delay": 0.0}

    def solve(self, problem: Problem, objective: Objective, rng: np.random.Generator):
        exact = natural_from_target(problem.target, problem.dl_over_lgb).natural
        best = exact + self.params["start"] * rng.standard_normal(exact.size)
        step = self.params["start"]
        for _ in range(self.params["iterations"]):
            time.sleep(self.params["delay"])
            step *= 0.6
            shape = (self.params["candidates"], best.size)
            objective.batch(best + step * rng.standard_normal(shape))
            best = objective.best_natural
        return best


@register_solver
class RaisingSolver(Solver):
    """Fails on every problem."""

    name = "test-raise"
    family = "test"

    def solve(self, problem: Problem, objective: Objective, rng: np.random.Generator):
        raise RuntimeError("deliberate failure in test-raise")


@register_solver
class HangingSolver(Solver):
    """Never returns and never calls the objective."""

    name = "test-hang"
    family = "test"

    def solve(self, problem: Problem, objective: Objective, rng: np.random.Generator):
        while True:
            time.sleep(0.05)


@register_solver
class CrashingSolver(Solver):
    """Takes its worker process down with it."""

    name = "test-crash"
    family = "test"

    def solve(self, problem: Problem, objective: Objective, rng: np.random.Generator):
        os._exit(7)


SOLVERS = (ExactSolver, SearchSolver, RaisingSolver, HangingSolver, CrashingSolver)
