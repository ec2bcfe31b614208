"""``least-squares``: :func:`scipy.optimize.least_squares` on the node residuals.

The baseline a user tries first: a trust-region reflective least-squares fit of the natural
turning angles to the target's nodes, with a finite-difference Jacobian (``jac="2-point"``,
N - 2 extra forward solves per Jacobian) or the exact one from the implicit function theorem
(``jac="exact"``, :mod:`rodbench.model.sensitivity`, no extra forward solve). A fit that ends
at a stationary point short of the target is followed, while budget is left, by further fits
from the best shape so far perturbed by ``spread`` radians (the problem is not convex); the
best of all is the answer.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from scipy.optimize import least_squares

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import node_residuals
from rodbench.model.sensitivity import residual_jacobian


@register_solver
class LeastSquares(Solver):
    """Trust-region reflective least squares on ``(X_i - Xhat_i) / L``.

    Parameters
    ----------
    jac : {"2-point", "exact"}
        Finite differences (counted forward solves) or the implicit-function-theorem Jacobian
        at the equilibrium of the last residual evaluation; that one is the default scene's,
        so in any other scene only ``"2-point"`` runs.
    start : {"target", "straight"}
        Start from the target's own turning angles or from a straight rod.
    max_nfev : int or None
        Residual evaluations of one fit (finite-difference ones not included); ``None``:
        scipy's default, ``100 (N - 2)``.
    tol : float
        ``ftol``, ``xtol`` and ``gtol`` of :func:`scipy.optimize.least_squares`.
    starts : int or None
        Fits in all; ``None``: as many as the budget allows, until one reaches the target.
    spread : float
        Standard deviation of the perturbation of a further start, radians.
    """

    name = "least-squares"
    family = "gradient"
    deterministic = True
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    parameters: ClassVar[dict[str, Any]] = {
        "jac": "2-point",
        "start": "target",
        "max_nfev": None,
        "tol": 1e-15,
        "starts": None,
        "spread": 0.1,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "jac": Choice(("2-point", "exact")),
        "start": Choice(("target", "straight")),
        "spread": Range(0.01, 1.0, log=True),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        if p["jac"] not in ("2-point", "exact"):
            raise ValueError(f"jac must be '2-point' or 'exact', got {p['jac']!r}")
        if p["jac"] == "exact" and problem.scene is not None:
            raise ValueError("jac='exact' is the default scene's Jacobian; in a scene use "
                             "jac='2-point'")
        if p["start"] not in ("target", "straight"):
            raise ValueError(f"start must be 'target' or 'straight', got {p['start']!r}")
        m = objective.dimension
        low, high = objective.bounds
        x0 = problem.target_turning if p["start"] == "target" else np.zeros(m)
        x0 = np.clip(x0, 0.999 * low, 0.999 * high)
        if p["jac"] == "2-point":
            fun, jac = objective.residuals, "2-point"
        else:
            residuals = ExactResiduals(problem, objective)
            fun, jac = residuals, residuals.jacobian
        max_nfev = None if p["max_nfev"] is None else int(p["max_nfev"])
        fits = 0
        while True:
            result = least_squares(
                fun, x0, jac=jac, bounds=(low, high), method="trf",
                ftol=p["tol"], xtol=p["tol"], gtol=p["tol"], max_nfev=max_nfev,
            )
            fits += 1
            if objective.solved:
                return objective.best
            if p["starts"] is not None and fits >= p["starts"]:
                self.message = (
                    f"stopped at a stationary point of the node residuals after {fits} fits "
                    f"(scipy: {result.message})"
                )
                return objective.best
            x0 = np.clip(objective.best + rng.normal(0.0, p["spread"], m),
                         0.999 * low, 0.999 * high)


class ExactResiduals:
    """Residuals that keep their equilibrium, and the exact Jacobian from it."""

    def __init__(self, problem: Problem, objective: Objective) -> None:
        self.problem = problem
        self.objective = objective
        self.last: tuple[np.ndarray, Equilibrium] | None = None

    def _equilibrium(self, natural: np.ndarray) -> Equilibrium:
        if self.last is None or not np.array_equal(self.last[0], natural):
            self.last = (natural.copy(), self.objective.equilibrium(natural))
        return self.last[1]

    def __call__(self, natural: np.ndarray) -> np.ndarray:
        """``(X_i - Xhat_i) / L`` flattened, as :meth:`Objective.residuals` (counts one)."""
        return node_residuals(self._equilibrium(natural).xy, self.problem.target)

    def jacobian(self, natural: np.ndarray) -> np.ndarray:
        """Exact ``dr/dx`` at ``natural``; a forward solve only if it was not just evaluated."""
        eq = self._equilibrium(natural)
        return residual_jacobian(eq, natural, self.problem.dl_over_lgb)
