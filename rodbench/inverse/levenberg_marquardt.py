"""Levenberg-Marquardt on the regularised least-squares fit of a target's nodes.

``Phi(x) = ||r(x)||^2 + alpha ||D2 x||^2`` over the natural turning angles ``x``, with
``r = (X(x) - Xhat) / L`` the node residuals of the forward model and ``D2`` second differences
along the rod; the Jacobian comes from the implicit-function theorem at each equilibrium
(:mod:`rodbench.model.sensitivity`), so an iteration costs one forward solve. ``alpha`` is
chosen by the discrepancy principle where a noise level is known (docs/physics.md, section 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import node_residuals
from rodbench.model.sensitivity import residual_jacobian

MAX_NATURAL_TURNING = math.pi - 1e-3
"""Largest natural turning angle an iterate may take (the forward model needs ``< pi``)."""
MACHINE_RMS = 1e-15
"""RMS node residual over ``L`` at which iterations stop: the fit is exact."""


def clip_natural(natural: np.ndarray) -> np.ndarray:
    """``natural`` clipped to ``[-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING]``."""
    return np.clip(natural, -MAX_NATURAL_TURNING, MAX_NATURAL_TURNING)


@dataclass
class Fit:
    """An iterate of the regularised least-squares problem."""

    natural: np.ndarray
    eq: Equilibrium
    residuals: np.ndarray
    cost: float

    @property
    def rms(self) -> float:
        """RMS node distance to the target over ``L``."""
        return float(np.sqrt(2.0 * np.mean(self.residuals**2)))


def second_differences(m: int) -> np.ndarray:
    """``D2``, shape (m-2, m): ``(D2 x)_i = x_i - 2 x_{i+1} + x_{i+2}``."""
    d = np.zeros((max(m - 2, 0), m))
    for i in range(m - 2):
        d[i, i : i + 3] = (1.0, -2.0, 1.0)
    return d


def estimate_noise(target: np.ndarray) -> float:
    """Noise level ``sigma`` over ``L`` estimated from the roughness of the target.

    Independent normal offsets of size ``sigma`` per node turn the turning angles into second
    differences of the offsets (over ``dl``), and their second differences into fourth
    differences, the filter ``[1, -4, 6, -4, 1]`` of squared norm ``C(8, 4) = 70``; a curve
    that is smooth on the scale of ``dl`` contributes little to them. A median absolute
    deviation keeps isolated kinks of a clean target (joined arcs) from counting as noise.
    The estimate assumes that smoothness: a clean target whose curvature changes from node
    to node reads as noisy.
    """
    d = np.diff(target, axis=0)
    turning = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
    if turning.size < 5:
        return 0.0
    rough = np.diff(turning, 2)
    sigma = 1.4826 * np.median(np.abs(rough - np.median(rough))) / math.sqrt(70.0)
    return float(sigma / (target.shape[0] - 1))


class LevenbergMarquardt:
    """Damped Gauss-Newton on ``Phi = ||r||^2 + alpha ||D2 x||^2`` (Nielsen's damping update)."""

    def __init__(self, problem: Problem, objective: Objective, max_iter: int) -> None:
        self.problem = problem
        self.objective = objective
        self.max_iter = max_iter
        self.reg = second_differences(problem.n_nodes - 2)
        self.reg_normal = self.reg.T @ self.reg

    def evaluate(self, natural: np.ndarray, alpha: float) -> Fit:
        """Forward-solve ``natural`` (one counted evaluation) and form its residuals."""
        eq = self.objective.equilibrium(natural)
        residuals = node_residuals(eq.xy, self.problem.target)
        return self.reweigh(Fit(natural, eq, residuals, math.inf), alpha)

    def reweigh(self, fit: Fit, alpha: float) -> Fit:
        """``fit`` with its cost at another ``alpha`` (no forward solve)."""
        cost = fit.residuals @ fit.residuals + alpha * float(np.sum((self.reg @ fit.natural) ** 2))
        return Fit(fit.natural, fit.eq, fit.residuals, cost if fit.eq.ok else math.inf)

    def jacobian(self, fit: Fit) -> np.ndarray:
        """``dr/dx`` from the equilibrium of ``fit``: no further forward solve."""
        return residual_jacobian(fit.eq, fit.natural, self.problem.dl_over_lgb)

    def run(self, fit: Fit, alpha: float) -> Fit:
        """Iterate from ``fit`` (already evaluated at ``alpha``) until converged."""
        if not math.isfinite(fit.cost):
            return fit
        mu, nu = -1.0, 2.0
        for _ in range(self.max_iter):
            if fit.rms <= MACHINE_RMS and alpha == 0.0:
                break
            jac = self.jacobian(fit)
            normal = jac.T @ jac + alpha * self.reg_normal
            grad = jac.T @ fit.residuals + alpha * (self.reg_normal @ fit.natural)
            if mu < 0.0:
                mu = 1e-6 * float(np.max(np.diag(normal)))
            step = np.linalg.solve(normal + mu * np.eye(normal.shape[0]), -grad)
            trial = self.evaluate(clip_natural(fit.natural + step), alpha)
            predicted = float(step @ (normal @ step) + 2.0 * mu * (step @ step))
            small = np.max(np.abs(step)) <= 1e-14 * (1.0 + np.max(np.abs(fit.natural)))
            if trial.cost < fit.cost:
                ratio = (fit.cost - trial.cost) / predicted if predicted > 0 else 1.0
                mu *= max(1.0 / 3.0, 1.0 - (2.0 * ratio - 1.0) ** 3)
                nu = 2.0
                gain = fit.cost - trial.cost
                fit = trial
                if small or gain <= 1e-15 * fit.cost:
                    break
            else:
                if small:
                    break
                mu *= nu
                nu *= 2.0
        return fit

    def discrepancy(self, fit: Fit, level: float) -> Fit:
        """The fit of the largest ``alpha`` whose RMS residual is at most ``level``.

        Bisection on ``log alpha``, each run warm-started from the last fit within the level
        (the RMS residual grows with ``alpha``), until the residual is within 2% of ``level``.
        """
        within, low, high = fit, -16.0, 4.0
        for _ in range(40):
            mid = 0.5 * (low + high)
            alpha = 10.0**mid
            trial = self.run(self.reweigh(within, alpha), alpha)
            if trial.rms <= level:
                within, low = trial, mid
                if trial.rms >= 0.98 * level:
                    break
            else:
                high = mid
            if high - low < 0.01:
                break
        return within
