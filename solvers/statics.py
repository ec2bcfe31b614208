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
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.benchmark.space import SpaceProblem
from rodbench.defaults import MARGIN
from rodbench.inverse.held import design_held
from rodbench.inverse.levenberg_marquardt import LM_ITERATIONS
from rodbench.inverse.refinement import closed_form, refine, unheld_message
from rodbench.inverse.space_fit import moment_balance


@register_solver
class Statics(Solver):
    """Closed-form inverse with certificate; infeasible targets go to a refinement.

    Notes
    -----
    When the certificate holds, the closed form is the answer and no forward solve runs.
    When it fails, no natural shape holds the target as a stable equilibrium: the solver says
    so in :attr:`message` and hands over to the refinement that ``gauss-newton`` also runs
    (:func:`rodbench.inverse.refinement.refine`: unregularised Levenberg-Marquardt from the
    closed form and from the target's own turning angles, restarted while budget is left),
    whose iterations accept only stable forward solves and so end at the closest stable
    design they reach.

    In a clamped-free scene (docs/physics.md, section 10) the closed form takes the moment of
    the scene's loads beyond each node, and an unheld target goes to the same refinement with
    the scene's exact Jacobian (:mod:`rodbench.model.sensitivity`).

    In the ``thickness`` design space (docs/physics.md, section 12) the closed form is the
    bottom-up moment balance of the radii (:func:`rodbench.inverse.space_fit.moment_balance`),
    clipped into the space's bounds, with a message where it needed clipping.
    """

    name = "statics"
    family = "exact"
    deterministic = True
    parameters: ClassVar[dict[str, Any]] = {"max_iter": LM_ITERATIONS,
                                            "criterion": "least-stress", "margin": MARGIN}
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    searches_spaces = True
    spaces: ClassVar[tuple[str, ...]] = ("thickness",)

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        if isinstance(problem, SpaceProblem):  # the thickness space: the moment balance
            base = problem.base
            parameters, self.message = moment_balance(problem.space, base.target_turning,
                                                      base.theta0, base.dl_over_lgb)
            return problem.box.coordinates(parameters)
        if problem.scene is not None and problem.scene.support != "clamped-free":
            return self._held(problem)
        inverse = closed_form(problem.target, problem.dl_over_lgb, problem.scene)
        if inverse.stable:
            return inverse.natural
        self.message = unheld_message(inverse)
        return refine(objective, problem.target, problem.dl_over_lgb, rng,
                      int(self.params["max_iter"]))

    def _held(self, problem: Problem) -> np.ndarray:
        """The member of a held target's family the criterion picks (class notes)."""
        held = design_held(problem.target_turning, problem.theta0,
                           problem.target - problem.target[0], problem.dl_over_lgb,
                           problem.scene, self.params["criterion"], float(self.params["margin"]))
        chosen = held.chosen
        moment = f", moment {chosen.parameters[2]:.4g} EI/dl" if held.dimension == 3 else ""
        self.message = (f"family of dimension {held.dimension}, criterion {held.criterion}: "
                        f"reaction ({chosen.parameters[0]:.4g}, {chosen.parameters[1]:.4g}) "
                        f"EI/dl^2{moment}")
        if not chosen.kept:
            self.message += ("; no member tried is stable, reached and holds the margin: "
                             f"answered the criterion's optimum ({held.tried} tried)")
        return chosen.natural
