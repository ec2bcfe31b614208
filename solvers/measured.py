"""``measured``: the target's points fitted as the measurement they are, then the closed form.

Where the family keeps the measured points (``problem.tags["polyline"]``, in the target's
frame), they are fitted as observations of the rod (:func:`rodbench.inverse.measured.
fit_measured`): with the rod's own length (``N - 1`` edges of ``dl``), matched node to node
when they are about one edge apart and to the rod's curve otherwise, smoothed by fourth-difference
Tikhonov with the weight from generalised cross-validation (or, with ``noise="stated"``, from
the discrepancy principle at the family's stated noise). Where the problem's clamp is known it
is used as given; where it was measured with the rest (``problem.clamp_known`` false) it is
fitted too, and the answer is a :class:`~rodbench.benchmark.problem.ClampedDesign` with that
clamp. The fitted shape's closed-form natural shape (docs/physics.md, section 4) is the design
when the rod holds it; a problem without measured points, or a fitted shape no rod holds, goes
to ``statics``. The target's own closed form is evaluated first, so a fit cut short by the
time limit still answers a design. In a clamped-free scene (docs/physics.md, section 10) the
closed form and the refinement are the scene's. A rod held at both ends is not claimed: the
fitted shape's far end moves with the fit, off the support, where no held rod takes it.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import ClampedDesign, Problem
from rodbench.benchmark.search_space import Choice
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.inverse.closed_form import InverseResult, natural_from_turning
from rodbench.inverse.measured import fit_measured
from rodbench.inverse.refinement import closed_form, refine


@register_solver
class Measured(Solver):
    """Fit of the measured points, then the closed form of the fitted shape.

    Parameters
    ----------
    noise : {"estimated", "stated"}
        Regularisation weight by generalised cross-validation, which estimates the noise
        (default, as ``rodbench design`` does without ``--noise``), or by the discrepancy
        principle at the noise the family states (``problem.tags["noise"]``, a fraction of L).
    """

    name = "measured"
    family = "exact"
    deterministic = True
    scenes = ("default", "clamped-free")
    parameters: ClassVar[dict[str, Any]] = {"noise": "estimated"}
    search_space: ClassVar[dict[str, Any]] = {"noise": Choice(("estimated", "stated"))}

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray | ClampedDesign:
        points = problem.tags.get("polyline")
        target = closed_form(problem.target, problem.dl_over_lgb, problem.scene)
        if points is None:
            return _statics_design(problem, objective, rng, target)
        objective(target.natural)  # the answer if time runs out
        n = problem.n_nodes
        noise = None
        if self.params["noise"] == "stated":
            noise = float(problem.tags["noise"]) * (n - 1)
        known = problem.clamp_known
        fit = fit_measured(
            np.asarray(points, dtype=float), n_nodes=n, length=float(n - 1), noise=noise,
            clamp_point=tuple(problem.target[0]) if known else None,
            clamp_angle=problem.theta0 if known else None,
        )
        inverse = natural_from_turning(fit.turning, problem.dl_over_lgb, fit.clamp_angle,
                                       scene=problem.scene)
        if inverse.stable:
            if known:
                eq = objective.equilibrium(inverse.natural)
            else:
                eq = objective.equilibrium_at(inverse.natural, problem.dl_over_lgb,
                                              theta0=fit.clamp_angle)
            if eq.converged and eq.stable:
                self.message = (f"fitted noise {fit.noise / (n - 1):.2g} L"
                                + ("" if known else ", clamp fitted"))
                if known:
                    return inverse.natural
                return ClampedDesign(inverse.natural, fit.clamp_point, fit.clamp_angle)
        self.message = "no rod holds the fitted shape; answered statics' design"
        return _statics_design(problem, objective, rng, target)


def _statics_design(
    problem: Problem, objective: Objective, rng: np.random.Generator, target: InverseResult
) -> np.ndarray:
    """What ``statics`` answers: the target's closed form ``target`` where a rod holds it,
    else its refinement (:func:`rodbench.inverse.refinement.refine`)."""
    if target.stable:
        return target.natural
    return refine(objective, problem.target, problem.dl_over_lgb, rng)
