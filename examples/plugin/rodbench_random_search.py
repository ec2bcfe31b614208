"""Example rodbench plug-in: the best of uniformly random natural shapes."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register


@register
class RandomSearch(Solver):
    """Best of ``n_samples`` natural shapes drawn uniformly from ``[-bound, bound]^(N-2)``."""

    name = "random-search"
    family = "heuristic"
    parameters: ClassVar[dict[str, Any]] = {"n_samples": 1000, "batch": 100, "bound": 0.5}

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        best, best_value = np.zeros(problem.n_nodes - 2), np.inf
        for done in range(0, p["n_samples"], p["batch"]):
            size = min(p["batch"], p["n_samples"] - done)
            candidates = rng.uniform(-p["bound"], p["bound"], (size, problem.n_nodes - 2))
            values = objective.batch(candidates)
            if values.min() < best_value:
                best, best_value = candidates[np.argmin(values)], values.min()
        return best
