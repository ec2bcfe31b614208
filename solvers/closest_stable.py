"""``closest-stable``: the stable design closest to a target no rod holds, with a margin.

When the closed-form natural shape holds the target (docs/physics.md, section 4) and the loaded rod
reaches it (eq. 7 error at most :data:`EXACT_ERROR`), it is the answer. Otherwise (no rod holds the
target, or the rod loaded from zero gravity reaches another branch) the search runs in three
stages, each ending at a share of the time and of the forward solves still left (the first two
spend a share of the objective, :meth:`~rodbench.benchmark.objective.Objective.share`; the stages
are the functions of :mod:`rodbench.solvers._closest_stages`); the global stage takes less of the
solves than of the time, so that the later ones keep enough:

1. Global: IPOP-CMA-ES (:mod:`rodbench.inverse.ipop_cmaes`) over the natural turning angles, from
   the straight rod with a wide step, restarting at random points of the box with twice the
   population. It
   searches what the forward model reaches, so it finds designs far from the target that a search
   from starts near the target misses (on the soft tendrils of ``tendril-sweep``).
2. Local, in deformed coordinates, where stability is explicit (:mod:`rodbench.inverse.closest`):
   first the straight path from the best design's deformed shape toward the target, as far as the
   forward model still reaches and holds it; then, from several shapes a rod holds, SLSQP finds
   the deformed shape closest to the target (eq. 7) whose smallest Hessian eigenvalue stays above
   a floor, and the closed form turns it into a design. The floor is raised until the design
   holds with the margin; where the forward model does not reach the designed shape, the design
   follows the straight path from the start toward it, as far as the forward model still
   reaches. SLSQP runs no forward solve, so it stops at the stage's deadline and after as
   many evaluations of its error as the stage has forward solves
   (:data:`~rodbench.solvers._closest_stages.SLSQP_EVALUATIONS_PER_SOLVE`, about the same
   cost each), so that an evaluation or work budget bounds its time too. On short rods,
   where the solves rather than the time bind, this stage finds the closest designs.
3. Polish: Levenberg-Marquardt on the node residuals, then CMA-ES with a small step on the
   natural turning angles around the best design, restarted from the best design with the same
   population until the budget is spent.

With ``smooth`` (the default of ``rodbench design``, whose answers are made), every stage keeps
to smooth natural shapes (:mod:`rodbench.inverse.smoothness`): a design is kept only where its
natural turning angles change sign no more often than the target's allow and it has no kink, the
global stage searches a cubic B-spline basis of ``smooth_modes`` coefficients, and the searches
minimise the eq. (7) error plus ``smooth_weight`` times the roughness; the message states the
rule. Off (the benchmark's default), the closest design of the discrete model can be a zigzag
that crumples the loaded rod.

Every stage stops at the first design within :data:`EXACT_ERROR` of the target, and the later
stages do not run: that design is the answer.

In a scene (docs/physics.md, section 10: tip masses, point forces, profiles, buoyancy, far ends
held pinned or clamped) the first candidate is the scene's closed form (for a held rod the
least-stress member of its family of exact designs), the global and polish stages run on the
scene's counted objective with its exact Jacobian, and the local stage, whose deformed
coordinates and stability floor are the default scene's, is left out.

Every design kept holds with the stiffness margin (:mod:`rodbench.inverse.margin`): converged,
stable and close to the same shape with Young's modulus 1% lower and 1% higher (``dl/L_gb``
0.34% higher and 0.33% lower); a candidate of a CMA-ES generation is tested when it is the
closest so far.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import BudgetExhausted, Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.defaults import MARGIN
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.refinement import scene_start
from rodbench.inverse.smoothness import SmoothRule
from rodbench.solvers._closest_stages import (
    DesignCheck,
    MarginDesign,
    Settings,
    global_search,
    local_search,
    polish,
)

EXACT_ERROR = 1e-9
"""Eq. (7) error at which the closed form's design counts as holding the target itself: a
target that is a stable equilibrium but not the one the loaded rod reaches (another branch)
is searched like one no rod holds, with the closed form as a candidate."""


@register_solver
class ClosestStable(Solver):
    """Closest stable design with a stiffness margin: a global search over the natural shape,
    a local one in deformed coordinates.

    Parameters
    ----------
    margin : float
        Relative error of Young's modulus the design must tolerate (default 0.01): the answer
        is converged, stable and within ``margin.SHAPE_TOL`` L of the same shape at
        ``(1 - margin) E`` and ``(1 + margin) E``. 0 asks only for a stable design.
    global_share : tuple of float
        Shares of the time and of the forward solves left that the global stage spends (less
        of the solves: where they bind, on short rods, the later stages need them more). It
        draws from a child of the solver's generator, so the later stages draw their random
        starts and seeds as they would without it. Under a time limit the polish has half
        the time (the global and the deformed-coordinate stages a quarter each): on the
        ``infeasible`` suite the global stage's first run finds its basin within a few
        thousand solves and the polish gains most after it, while the shares of the solves
        are those an evaluation budget was tuned with.
    global_sigma : float
        Initial step of the global CMA-ES, radians (0.17 of the box ``[-pi/2, pi/2]``, the
        step of the ``cma-es`` preset tuned for ``reports/reference``).
    global_population : int
        Population of the global CMA-ES's first run.
    local_share : float or tuple of float
        Shares of the time and of the solves left after the global stage that the
        deformed-coordinate search spends (one number: both); the polish has the rest.
    floors : tuple of float
        Stability floors (smallest Hessian eigenvalue, units of EI/dl) tried in turn, lowest
        first, until a design holds with the margin.
    n_random : int
        Random smooth natural shapes whose equilibria are starts, beside the closed form, the
        target's turning angles, the straight rod and constant curvatures of either sign.
    refine_iter : int
        Levenberg-Marquardt iterations of the polish.
    cma_evals : int
        Forward solves of each CMA-ES polish run (0: none), restarted from the answer until the
        budget is spent; on a 3-node rod, of one scan of its one natural angle instead.
    cma_sigma : float
        Initial step of the CMA-ES polish, radians.
    smooth : bool
        Keep to smooth natural shapes (module docstring); off by default, on in
        ``rodbench design``.
    smooth_weight : float
        Weight of the roughness ``rho`` (radians) added to the eq. (7) error when ``smooth``.
    smooth_modes : int
        B-spline coefficients of the global stage's natural shapes when ``smooth``.
    miss_weight : float
        Weight of the largest node distance over ``L`` (the miss a design's verdict states)
        added to the eq. (7) error when ``smooth``.
    contact_radius : float or None
        Rod radius, units of ``dl``: a design whose natural or deformed shape passes through
        itself at it (:func:`rodbench.model.contact.self_contact`) is not kept. None (the
        default): no check; ``rodbench design`` sets it where the rod's radius is known.

    Notes
    -----
    The solver spends its whole budget (evaluations, work or time), stage by stage. Each
    start costs about one forward solve, each floor tried three (the margin test), a path
    bisection up to ``PATH_STEPS`` (12) times four; the deformed-coordinate search itself runs
    no forward solve and stops at its share's deadline and after one evaluation of its error
    per forward solve its share has, so the time limit holds and an evaluation or work
    budget ends it in proportion. When the
    budget runs out the best design that held so far is the answer (the best evaluated
    candidate need not hold with the margin).
    """

    name = "closest-stable"
    family = "gradient"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    requires: ClassVar[tuple[str, ...]] = ("cmaes",)
    parameters: ClassVar[dict[str, Any]] = {
        "margin": MARGIN,
        "floors": (1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2),
        "global_share": (0.25, 0.4),
        "global_sigma": 0.54,
        "global_population": 20,
        "local_share": (0.3, 0.7),
        "n_random": 4,
        "refine_iter": 20,
        "cma_evals": 10000,
        "cma_sigma": 0.05,
        "smooth": False,
        "smooth_weight": 0.03,
        "smooth_modes": 8,
        "miss_weight": 1.0,
        "contact_radius": None,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        settings = Settings.of(self.params, problem.target_turning)
        if problem.scene is None:
            inverse = natural_from_turning(problem.target_turning, problem.dl_over_lgb,
                                           problem.theta0)
            holds, start = inverse.stable, inverse.natural
        else:
            holds, start = True, scene_start(problem.target, problem.dl_over_lgb, problem.scene)
        best: MarginDesign | None = None
        try:
            if holds:
                best = DesignCheck(problem, objective, settings.margin).if_holds(start)
                if _exact(best):
                    return best.natural
                best = settings.kept(best)
            time_share, evals_share = (float(x) for x in self.params["global_share"])
            global_rng = rng.spawn(1)[0]
            with objective.share(evals_share, time_share) as part:
                for design in global_search(problem, part, global_rng, best, settings):
                    best = design
                    if _exact(best):
                        break
            if problem.scene is None and not _exact(best):
                local_time, local_evals = _time_and_evals(self.params["local_share"])
                with objective.share(local_evals, local_time) as part:
                    for design in local_search(problem, part, rng, best, settings, start):
                        best = design
                        if _exact(best):
                            break
            if best is not None and not _exact(best):
                for design in polish(problem, objective, rng, best, settings):
                    best = design
                    if _exact(best):
                        break
        except BudgetExhausted:
            if best is None:
                raise
        if best is None:
            self.message = "no start reached a design that holds with the margin"
            return np.zeros(objective.dimension)
        if settings.smooth is not None:
            self.message = smooth_message(settings.smooth, best.natural)
        return best.natural


def _exact(design: MarginDesign | None) -> bool:
    """``design`` meets the target within :data:`EXACT_ERROR`: the search stops there."""
    return design is not None and design.error <= EXACT_ERROR


def smooth_message(rule: SmoothRule, natural: np.ndarray) -> str:
    """What a smooth answer says: the rule it kept to and its own sign changes and kink."""
    changes = rule.sign_changes(natural)
    return (f"design kept smooth: {rule.describe()}; this one changes sign "
            f"{changes} time{'' if changes == 1 else 's'}, largest second difference "
            f"{rule.largest_kink(natural):.2g} of its largest angle beyond the target's")


def _time_and_evals(share: float | tuple[float, float]) -> tuple[float, float]:
    """A stage's shares of the time and of the solves: a pair, or one number for both."""
    if np.isscalar(share):
        return float(share), float(share)
    time_share, evals_share = share
    return float(time_share), float(evals_share)
