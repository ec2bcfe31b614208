"""``gauss-newton``: Levenberg-Marquardt on the node residuals with the exact Jacobian.

The Jacobian of the equilibrium nodes with respect to the natural turning angles comes from the
implicit function theorem (:mod:`rodbench.model.sensitivity`), so one iteration costs one forward
solve and O(N^2) for the Jacobian. On noisy targets the closed form fits the noise with a
zigzag natural shape (docs/physics.md, section 4, after Tong, Hao, Li, Huang, IJNME 2025); there
the residual is augmented by a smoothness penalty on the natural turning angles whose weight
follows the discrepancy principle. A fit without noise that ends at a stationary point short
of the target (no rod holds it) is followed, while budget is left, by further runs from the best
shape perturbed by ``spread`` radians; a regularised fit is the answer at its stationary point.
In a scene (docs/physics.md, section 10), held far ends included, the Jacobian is the scene's
and the start its closed form (a held rod's: the least-stress member of its family).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.inverse.levenberg_marquardt import LM_ITERATIONS, LevenbergMarquardt
from rodbench.inverse.refinement import RESTART_SPREAD, fit_from_closed_form, restart
from rodbench.inverse.regularisation import estimate_noise


@register_solver
class GaussNewton(Solver):
    """Levenberg-Marquardt with the implicit-function-theorem Jacobian.

    Minimises ``Phi(x) = ||r(x)||^2 + alpha ||D2 x||^2`` over the natural turning angles
    ``x``, with ``r = (X(x) - Xhat) / L`` the node residuals of the forward model (paper eq. 7
    measures the same distances) and ``D2`` second differences along the rod.

    Parameters
    ----------
    start : {"statics", "straight"}
        Start from the closed-form natural shape of the target (docs/physics.md, section 4) or
        from a straight rod. When the closed form does not reproduce the target (no rod holds
        it, or the forward model reaches another equilibrium from it), a second run starts
        from the target's own turning angles and the better fit wins.
    noise : "stated", "auto", float or None
        Standard deviation ``sigma`` of the measurement noise on each node coordinate, over
        ``L``. ``"stated"`` takes the level the problem states in ``tags["noise"]`` (none
        stated: no noise), ``"auto"`` estimates it from the target (:func:`estimate_noise`),
        a number states it, ``None`` or 0 fits without regularisation.
    discrepancy : float
        ``tau`` of the discrepancy principle: ``alpha`` is the largest weight whose RMS node
        distance to the target is at most ``tau * sigma``. Resampling a noisy polyline to
        equal spacing keeps mostly the normal part of the noise, about ``sigma`` per node. On
        the ``noisy`` problems ``tau`` from 0.7 to 1 gave the smallest errors against the
        clean shapes; 0.7 also tolerates an estimated ``sigma`` that reads high.
    max_iter : int
        Iterations, one forward solve each, per Levenberg-Marquardt run.
    starts : int or None
        Further runs of an unregularised fit that misses the target; ``None``: as many as
        the budget allows.
    spread : float
        Standard deviation of the perturbation of a further start, radians.
    tolerance : float or None
        RMS node residual over ``L`` at which an unregularised fit stops, and no further run
        starts: a design's tolerance (``rodbench design`` passes it for a target it takes as
        exact, whose eq. 7 error is at most the RMS). None: round-off (1e-15).

    Notes
    -----
    Assumptions. The Jacobian is exact where the forward solve ends at a stable equilibrium
    that depends smoothly on the natural shape; steps to shapes whose forward solve is not
    converged and stable are rejected. Without noise the target is a stable equilibrium that
    the forward model reaches from the statics start, which then fits to round-off at once;
    otherwise the iteration finds a local least-squares fit, the closest stable design. With
    noise, the measurement errors are independent between nodes (white), much smaller than
    ``L`` and rougher than the true natural shape, whose second differences are small: then
    the largest ``alpha`` whose fit stays within the noise is the smoothest design consistent
    with the data. Iterations stop at ``max_iter``, at an RMS residual of 1e-15 or when
    a step no longer changes the shape.
    """

    name = "gauss-newton"
    family = "gradient"
    deterministic = True
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    parameters: ClassVar[dict[str, Any]] = {
        "start": "statics",
        "noise": "stated",
        "discrepancy": 0.7,
        "max_iter": LM_ITERATIONS,
        "starts": None,
        "spread": RESTART_SPREAD,
        "tolerance": None,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "discrepancy": Range(0.3, 1.5),
        "spread": Range(0.01, 1.0, log=True),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        if p["start"] not in ("statics", "straight"):
            raise ValueError(f"start must be 'statics' or 'straight', got {p['start']!r}")
        lm = LevenbergMarquardt(objective, problem.target, problem.dl_over_lgb,
                                int(p["max_iter"]))
        if p["tolerance"] is not None:
            lm.exact_rms = float(p["tolerance"])
        if p["start"] == "straight":
            fit = lm.run(lm.evaluate(np.zeros(objective.dimension), 0.0), 0.0)
        else:
            fit = fit_from_closed_form(lm)
        level = p["discrepancy"] * self._noise(problem)
        if objective.dimension >= 3 and fit.rms < level:
            self.message = (
                "stopped at a stationary point of the regularised least-squares problem "
                "(discrepancy principle)"
            )
            return lm.discrepancy(fit, level).natural
        fit, runs = restart(lm, fit, rng, p["spread"], p["starts"])
        if not objective.solved:
            self.message = (
                f"stopped at a stationary point of the node residuals after {runs + 1} "
                "Levenberg-Marquardt runs"
            )
        return fit.natural

    def _noise(self, problem: Problem) -> float:
        """The noise level ``sigma`` (over ``L``) that the ``noise`` parameter selects."""
        noise = self.params["noise"]
        if noise == "stated":
            noise = problem.tags.get("noise")
        elif noise == "auto":
            noise = estimate_noise(problem.target)
        return float(noise or 0.0)
