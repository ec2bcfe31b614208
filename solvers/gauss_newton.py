"""``gauss-newton``: Levenberg-Marquardt on the node residuals with the exact Jacobian.

The Jacobian of the equilibrium nodes with respect to the natural turning angles comes from the
implicit function theorem (:mod:`rodbench.model.sensitivity`), so one iteration costs one forward
solve and O(N^2) for the Jacobian. On noisy targets the closed form fits the noise with a
zigzag natural shape (physics notes section 4, after Tong, Hao, Li, Huang, IJNME 2025); there
the residual is augmented by a smoothness penalty on the natural turning angles whose weight
follows the discrepancy principle. A fit without noise that ends at a stationary point short
of the target (no rod holds it) is followed, while budget is left, by further runs from the best
shape perturbed by ``spread`` radians; a regularised fit is the answer at its stationary point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inverse import natural_from_turning
from rodbench.model.metrics import node_residuals
from rodbench.model.sensitivity import residual_jacobian

BOUND = math.pi - 1e-3
"""Largest natural turning angle an iterate may take (the forward model needs ``< pi``)."""
MACHINE_RMS = 1e-15
"""RMS node residual over ``L`` at which iterations stop: the fit is exact."""
EXACT_RMS = 1e-9
"""RMS node residual over ``L`` above which the closed-form start did not reproduce the target."""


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


@register
class GaussNewton(Solver):
    """Levenberg-Marquardt with the implicit-function-theorem Jacobian.

    Minimises ``Phi(x) = ||r(x)||^2 + alpha ||D2 x||^2`` over the natural turning angles
    ``x``, with ``r = (X(x) - Xhat) / L`` the node residuals of the forward model (paper eq. 7
    measures the same distances) and ``D2`` second differences along the rod.

    Parameters
    ----------
    start : {"statics", "straight"}
        Start from the closed-form natural shape of the target (physics notes section 4) or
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
    parameters: ClassVar[dict[str, Any]] = {
        "start": "statics",
        "noise": "stated",
        "discrepancy": 0.7,
        "max_iter": 100,
        "starts": None,
        "spread": 0.1,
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
        lm = LevenbergMarquardt(problem, objective, int(p["max_iter"]))
        if p["start"] == "straight":
            fit = lm.run(lm.evaluate(np.zeros(problem.n_nodes - 2), 0.0), 0.0)
        else:
            turning = problem.target_turning
            closed_form = natural_from_turning(turning, problem.dl_over_lgb, problem.theta0).natural
            fit = lm.run(lm.evaluate(np.clip(closed_form, -BOUND, BOUND), 0.0), 0.0)
            if fit.rms > EXACT_RMS:
                other = lm.run(lm.evaluate(np.clip(turning, -BOUND, BOUND), 0.0), 0.0)
                fit = min(fit, other, key=lambda f: f.cost)
        level = p["discrepancy"] * self._noise(problem)
        if problem.n_nodes >= 5 and fit.rms < level:
            self.message = (
                "stopped at a stationary point of the regularised least-squares problem "
                "(discrepancy principle)"
            )
            return lm.discrepancy(fit, level).natural
        return self._restart(lm, fit, rng)

    def _restart(
        self, lm: LevenbergMarquardt, fit: Fit, rng: np.random.Generator
    ) -> np.ndarray:
        """Further runs from the best fit, perturbed, until the target is met or ``starts``."""
        p = self.params
        runs = 0
        while not lm.objective.solved:
            if p["starts"] is not None and runs >= p["starts"]:
                self.message = (
                    f"stopped at a stationary point of the node residuals after {runs + 1} "
                    "Levenberg-Marquardt runs"
                )
                break
            start = np.clip(fit.natural + rng.normal(0.0, p["spread"], fit.natural.size),
                            -BOUND, BOUND)
            fit = min(fit, lm.run(lm.evaluate(start, 0.0), 0.0), key=lambda f: f.cost)
            runs += 1
        return fit.natural

    def _noise(self, problem: Problem) -> float:
        """The noise level ``sigma`` (over ``L``) that the ``noise`` parameter selects."""
        noise = self.params["noise"]
        if noise == "stated":
            noise = problem.tags.get("noise")
        elif noise == "auto":
            noise = estimate_noise(problem.target)
        return float(noise or 0.0)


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
            trial = self.evaluate(np.clip(fit.natural + step, -BOUND, BOUND), alpha)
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
