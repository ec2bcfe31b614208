"""Example rodbench plug-in: the best of uniformly random natural shapes."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register_solver


@register_solver
class RandomSearch(Solver):
    """Best of natural shapes drawn uniformly from ``[-bound, bound]^(N-2)``, ``batch`` at a
    time, until the budget is spent (or ``n_samples`` are drawn, when it is set)."""

    name = "random-search"
    family = "heuristic"
    parameters: ClassVar[dict[str, Any]] = {"n_samples": None, "batch": 100, "bound": 0.5}

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        best, best_value, done = np.zeros(objective.dimension), np.inf, 0
        while p["n_samples"] is None or done < p["n_samples"]:
            size = p["batch"] if p["n_samples"] is None else min(p["batch"], p["n_samples"] - done)
            candidates = rng.uniform(-p["bound"], p["bound"], (size, objective.dimension))
            values = objective.batch(candidates)
            if values.min() < best_value:
                best, best_value = candidates[np.argmin(values)], values.min()
            done += size
        return best
