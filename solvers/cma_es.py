"""``cma-es``: the covariance matrix adaptation evolution strategy of the ``cmaes`` package.

Hansen's CMA-ES over the N - 2 natural turning angles, through the package's ask/tell
interface: each generation is sampled whole and evaluated as one batch of forward solves. The
step size is a fraction of the box width, and the run lasts until the budget is spent or the
target is solved: when a run converges or stalls (the package's stopping tests) it restarts
from a random point in the box with a larger population (IPOP-CMA-ES, Auger and Hansen 2005;
the driver and its restart rule are :mod:`rodbench.inverse.ipop_cmaes`), and the best shape
ever evaluated is the answer.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.inverse.ipop_cmaes import ipop_cmaes
from rodbench.solvers._box import BOX, box_bounds


@register_solver
class CMAES(Solver):
    """IPOP-CMA-ES over ``[dth_min, dth_max]^(N-2)``, one batch per generation.

    Parameters
    ----------
    sigma : float
        Initial step size as a fraction of the box width ``dth_max - dth_min``.
    population : int or None
        Population of the first run; ``None``: the default ``4 + 3 ln(N - 2)``.
    inc_popsize : float
        Factor of the population at each restart (IPOP: 2).
    start : {"straight", "random"}
        Mean of the first run: the straight rod (the centre of a symmetric box) or a random
        point of the box; restarts always start at a random point.
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    name = "cma-es"
    family = "heuristic"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    requires = ("cmaes",)
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "sigma": 0.05,
        "population": None,
        "inc_popsize": 2.0,
        "start": "straight",
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "sigma": Range(0.005, 0.3, log=True),
        "population": Range(4, 200, log=True, integer=True),
        "inc_popsize": Range(1.0, 3.0),
        "start": Choice(("straight", "random")),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        if p["start"] not in ("straight", "random"):
            raise ValueError(f"start must be 'straight' or 'random', got {p['start']!r}")
        low, high = box_bounds(p)
        m = objective.dimension
        if p["start"] == "straight":
            mean = np.clip(np.zeros(m), low, high)
        else:
            mean = rng.uniform(low, high, m)
        population = None if p["population"] is None else int(p["population"])
        generations = ipop_cmaes(objective.batch, mean, float(p["sigma"]) * (high - low), rng,
                                 (low, high), population=population,
                                 inc_popsize=float(p["inc_popsize"]))
        for _ in generations:
            if objective.solved:
                break
        return objective.best
