"""``space-lm``: Levenberg-Marquardt in a design space with exact sensitivities.

The gradient solver of the design spaces (docs/physics.md, section 12): the node residuals'
Jacobian is the implicit-function-theorem Jacobian of the forward model times the space's own
``d dthbar / dp`` (:mod:`rodbench.inverse.space_fit`). It starts from the space's fit of the
closed-form design, then of the target's turning angles, then from the best fit perturbed in
the box while budget is left. On a problem without a space it searches every turning angle
(the ``turning`` space): an unregularised ``gauss-newton``. In a scene (docs/physics.md,
section 10, held far ends included) the Jacobian and the closed-form start are the scene's; the
``thickness`` space sets the scene itself and takes a problem without one.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.benchmark.space import SolverBox, SpaceObjective, SpaceProblem, TurningSpace
from rodbench.inverse.levenberg_marquardt import LM_ITERATIONS
from rodbench.inverse.space_fit import SpaceLeastSquares, default_starts, fit_in_space


@register_solver
class SpaceLM(Solver):
    """Levenberg-Marquardt on the node residuals over a design space's parameters.

    Parameters
    ----------
    max_iter : int
        Iterations, one forward solve each, per run.
    starts : int or None
        Further runs from the best fit perturbed; ``None``: as many as the budget allows.
    spread : float
        Standard deviation of a perturbation, as a fraction of each parameter's range.
    """

    name = "space-lm"
    family = "gradient"
    deterministic = True
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    searches_spaces = True
    parameters: ClassVar[dict[str, Any]] = {"max_iter": LM_ITERATIONS, "starts": None,
                                            "spread": 0.02}
    search_space: ClassVar[dict[str, Range]] = {"spread": Range(1e-3, 0.3, log=True)}

    def solve(self, problem: Problem | SpaceProblem, objective: Objective | SpaceObjective,
              rng: np.random.Generator) -> np.ndarray:
        view = objective
        if not isinstance(objective, SpaceObjective):
            view = SpaceObjective(objective, SolverBox(TurningSpace(objective.dimension + 2)))
        base = problem.base if isinstance(problem, SpaceProblem) else problem
        space, p = view.space, self.params
        lsq = SpaceLeastSquares(view, base.target, base.dl_over_lgb, int(p["max_iter"]))
        fit = fit_in_space(lsq, default_starts(space, base.target_turning, base.theta0,
                                               base.dl_over_lgb, view.scene))
        runs = 0
        span = space.upper - space.lower
        while not view.solved and (p["starts"] is None or runs < p["starts"]):
            start = fit.x + rng.normal(0.0, p["spread"], space.dimension) * span
            trial = lsq.run(lsq.evaluate(space.clip(start)))
            fit = trial if trial.cost < fit.cost else fit
            runs += 1
        if not view.solved:
            self.message = (f"stopped at a stationary point of the node residuals in "
                            f"{space.name} after {runs + 1} or more Levenberg-Marquardt runs")
        return view.box.coordinates(fit.x) if view is objective else space.turning(fit.x)
