"""``sa``: whole-vector simulated annealing with :func:`scipy.optimize.dual_annealing`.

The heuristic the paper names first (section 5): all N - 2 natural turning angles are searched
at once in a box, with generalized simulated annealing (Tsallis visiting distribution) and
scipy's local L-BFGS-B polish, on the eq. (7) error of the forward model. The run lasts until
the budget is spent: annealing reheats when it stalls (``restart_temp_ratio``), and a run that
scipy ends anyway is restarted from a random point.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from scipy.optimize import dual_annealing

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.solvers._box import BOX, box_bounds

UNBOUNDED = 10**9
"""Iteration and evaluation limits handed to scipy: the objective's budget ends the run."""


@register_solver
class SimulatedAnnealing(Solver):
    """Dual annealing over ``[dth_min, dth_max]^(N-2)``, restarted until the budget is spent.

    Parameters
    ----------
    dth_min, dth_max : float
        Box of the natural turning angles.
    initial_temp, visit, accept, restart_temp_ratio : float
        Annealing schedule of :func:`scipy.optimize.dual_annealing`.
    no_local_search : bool
        Plain generalized annealing, without the local polish.
    """

    name = "sa"
    family = "heuristic"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "initial_temp": 5230.0,
        "visit": 2.62,
        "accept": -5.0,
        "restart_temp_ratio": 2e-5,
        "no_local_search": False,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "initial_temp": Range(10.0, 5e4, log=True),
        "visit": Range(1.5, 2.95),
        "accept": Range(-50.0, -1.5),
        "restart_temp_ratio": Range(1e-6, 1e-2, log=True),
        "no_local_search": Choice((False, True)),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        low, high = box_bounds(p)
        m = objective.dimension
        x0 = None
        while not objective.solved:
            left = objective.budget.evals_left()
            dual_annealing(
                objective,
                [(low, high)] * m,
                maxiter=UNBOUNDED,
                maxfun=UNBOUNDED if left is None else left,
                initial_temp=p["initial_temp"],
                visit=p["visit"],
                accept=p["accept"],
                restart_temp_ratio=p["restart_temp_ratio"],
                no_local_search=bool(p["no_local_search"]),
                x0=x0,
                rng=rng,
            )
            x0 = rng.uniform(low, high, m)
        return objective.best
