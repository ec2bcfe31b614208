"""``least-squares``: :func:`scipy.optimize.least_squares` on the node residuals.

The baseline a user tries first: a trust-region reflective least-squares fit of the natural
turning angles to the target's nodes, with a finite-difference Jacobian (``jac="2-point"``,
N - 2 extra forward solves per Jacobian) or the exact one from the implicit function theorem
(``jac="exact"``, :mod:`rodbench.model.sensitivity`, no extra forward solve).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from scipy.optimize import least_squares

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.sensitivity import node_jacobian

BOUND = math.pi - 1e-3
"""Bound of the natural turning angles (the forward model needs ``|dthbar| < pi``)."""


@register
class LeastSquares(Solver):
    """Trust-region reflective least squares on ``(X_i - Xhat_i) / L``.

    Parameters
    ----------
    jac : {"2-point", "exact"}
        Finite differences (counted forward solves) or the implicit-function-theorem Jacobian
        at the equilibrium of the last residual evaluation.
    start : {"target", "straight"}
        Start from the target's own turning angles or from a straight rod.
    max_nfev : int
        Residual evaluations allowed to scipy (finite-difference ones not included).
    tol : float
        ``ftol``, ``xtol`` and ``gtol`` of :func:`scipy.optimize.least_squares`.
    """

    name = "least-squares"
    family = "gradient"
    parameters: ClassVar[dict[str, Any]] = {
        "jac": "2-point",
        "start": "target",
        "max_nfev": 200,
        "tol": 1e-15,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        if p["jac"] not in ("2-point", "exact"):
            raise ValueError(f"jac must be '2-point' or 'exact', got {p['jac']!r}")
        if p["start"] not in ("target", "straight"):
            raise ValueError(f"start must be 'target' or 'straight', got {p['start']!r}")
        m = problem.n_nodes - 2
        x0 = problem.target_turning if p["start"] == "target" else np.zeros(m)
        x0 = np.clip(x0, -0.999 * BOUND, 0.999 * BOUND)
        if p["jac"] == "2-point":
            fun, jac = objective.residuals, "2-point"
        else:
            residuals = ExactResiduals(problem, objective)
            fun, jac = residuals, residuals.jacobian
        result = least_squares(
            fun, x0, jac=jac, bounds=(-BOUND, BOUND), method="trf",
            ftol=p["tol"], xtol=p["tol"], gtol=p["tol"], max_nfev=int(p["max_nfev"]),
        )
        return result.x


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
        target = self.problem.target
        eq = self._equilibrium(natural)
        return ((eq.xy + target[0] - target) / (target.shape[0] - 1)).ravel()

    def jacobian(self, natural: np.ndarray) -> np.ndarray:
        """Exact ``dr/dx`` at ``natural``; a forward solve only if it was not just evaluated."""
        n = self.problem.n_nodes
        eq = self._equilibrium(natural)
        return node_jacobian(eq, natural, self.problem.dl_over_lgb).reshape(2 * n, n - 2) / (n - 1)
