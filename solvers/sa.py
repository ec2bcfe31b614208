"""``sa``: whole-vector simulated annealing with :func:`scipy.optimize.dual_annealing`.

The heuristic the paper names first (section 5): all N - 2 natural turning angles are searched
at once in a box, with generalized simulated annealing (Tsallis visiting distribution) and
scipy's local L-BFGS-B polish, on the eq. (7) error of the forward model.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from scipy.optimize import dual_annealing

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register


@register
class SimulatedAnnealing(Solver):
    """Dual annealing over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    dth_min, dth_max : float
        Box of the natural turning angles.
    maxiter : int
        Global annealing iterations.
    maxfun : int
        Forward solves scipy may spend (the objective's budget still applies).
    initial_temp, visit, accept : float
        Annealing schedule of :func:`scipy.optimize.dual_annealing`.
    no_local_search : bool
        Plain generalized annealing, without the local polish.
    """

    name = "sa"
    family = "heuristic"
    parameters: ClassVar[dict[str, Any]] = {
        "dth_min": -np.pi / 2,
        "dth_max": np.pi / 2,
        "maxiter": 1000,
        "maxfun": 100_000,
        "initial_temp": 5230.0,
        "visit": 2.62,
        "accept": -5.0,
        "no_local_search": False,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        bounds = [(p["dth_min"], p["dth_max"])] * (problem.n_nodes - 2)
        result = dual_annealing(
            objective,
            bounds,
            maxiter=int(p["maxiter"]),
            maxfun=int(p["maxfun"]),
            initial_temp=p["initial_temp"],
            visit=p["visit"],
            accept=p["accept"],
            no_local_search=bool(p["no_local_search"]),
            rng=rng,
        )
        return result.x
