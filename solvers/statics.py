"""``statics``: the closed-form natural shape of the target and its stability certificate.

Summing the equilibrium equations from the free end gives the natural shape for which the
target is an equilibrium in O(N) (docs/physics.md, section 4); the LDL^T pivots of the Hessian at
the target certify whether that equilibrium is stable (section 3). No forward solve is needed.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.solvers.gauss_newton import GaussNewton


@register
class Statics(Solver):
    """Closed-form inverse with certificate; infeasible targets go to a refinement.

    Notes
    -----
    When the certificate holds, the closed form is the answer and no forward solve runs.
    When it fails, no natural shape holds the target as a stable equilibrium: the solver says
    so in :attr:`message` and hands over to :class:`~solvers.gauss_newton.GaussNewton`
    (unregularised, from the closed form and from the target's own turning angles), whose
    Levenberg-Marquardt iterations accept only stable forward solves and so end at the
    closest stable design they reach.
    """

    name = "statics"
    family = "exact"
    parameters: ClassVar[dict[str, Any]] = {"max_iter": 100}

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        inverse = natural_from_turning(problem.target_turning, problem.dl_over_lgb, problem.theta0)
        if inverse.stable:
            return inverse.natural
        self.message = (
            "no rod holds the target: it is not a stable equilibrium of its closed-form natural "
            f"shape (smallest pivot {inverse.smallest_pivot:.3g}); answered the closest stable "
            "design found by refinement"
        )
        refinement = GaussNewton(start="statics", noise=None, max_iter=self.params["max_iter"])
        return refinement.solve(problem, objective, rng)
