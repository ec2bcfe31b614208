"""Levenberg-Marquardt on a regularised least-squares fit, and the fit of a target's nodes.

One iteration serves every fit in :mod:`rodbench.inverse`: it minimises

    Phi(x) = ||r(x)||^2 + alpha ||R x||^2

over unknowns ``x`` by damped Gauss-Newton steps ``(J^T J + alpha R^T R + mu D) h = -g``,
``g = J^T r + alpha R^T R x``, with Nielsen's update of the damping ``mu``
(:func:`levenberg_marquardt`); the problem (:class:`LeastSquaresProblem`) supplies ``r``, ``J``,
``R``, the damping scale ``D`` and the set of admissible ``x``.

:class:`LevenbergMarquardt` is the problem of a target's nodes: ``x`` the natural turning
angles, ``r = (X(x) - Xhat) / L`` the node residuals of the forward model and ``R = D2`` the
second differences along the rod; the Jacobian comes from the implicit-function theorem at
each equilibrium in the objective's scene (:mod:`rodbench.model.sensitivity`, held far ends
included), so an iteration costs one forward solve.
``alpha`` is chosen by the discrepancy principle where a noise level is known
(:func:`~rodbench.inverse.regularisation.discrepancy_principle`, docs/physics.md, section 4.2).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Protocol, TypeVar

import numpy as np

from rodbench.inverse.protocol import TurningObjective
from rodbench.inverse.regularisation import discrepancy_principle, second_differences
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import node_residuals
from rodbench.model.sensitivity import residual_jacobian

MAX_NATURAL_TURNING = math.pi - 1e-3
"""Largest natural turning angle an iterate may take (the forward model needs ``< pi``)."""
MACHINE_RMS = 1e-15
"""RMS node residual over ``L`` at which iterations stop: the fit is exact."""
LM_ITERATIONS = 100
"""Iterations of one Levenberg-Marquardt run (each one evaluation of the residuals)."""
INITIAL_DAMPING = 1e-6
"""First ``mu`` over the largest diagonal entry of ``J^T J + alpha R^T R`` (scaled by ``D``)."""
SMALL_STEP = 1e-14
"""A step no larger than this fraction of ``1 + max |x|`` no longer changes the fit."""
NATURAL_GAIN_RTOL = 1e-15
"""Relative decrease of ``Phi`` below which a fit of a target's nodes stops: round-off."""
NATURAL_LOG_ALPHA = (-16.0, 4.0)
"""Bracket of ``log10 alpha`` that the discrepancy principle searches for a target's nodes
(residuals over ``L``, turning angles in radians)."""


def clip_natural(natural: np.ndarray) -> np.ndarray:
    """``natural`` clipped to ``[-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING]``."""
    return np.clip(natural, -MAX_NATURAL_TURNING, MAX_NATURAL_TURNING)


@dataclass(frozen=True)
class LMIterate:
    """An iterate ``x`` of ``Phi(x) = ||r(x)||^2 + alpha ||R x||^2``.

    Attributes
    ----------
    x : ndarray
        The unknowns.
    residuals : ndarray
        ``r(x)``.
    penalty : float
        ``||R x||^2``.
    alpha : float
        The weight ``Phi`` is taken at.
    admissible : bool
        ``r(x)`` is defined at ``x`` (for a target's nodes: the forward solve converged to a
        stable equilibrium); ``Phi`` is infinite where it is not.
    """

    x: np.ndarray
    residuals: np.ndarray
    penalty: float
    alpha: float
    admissible: bool

    @property
    def misfit(self) -> float:
        """``||r||^2``."""
        return float(self.residuals @ self.residuals)

    @property
    def cost(self) -> float:
        """``Phi = ||r||^2 + alpha ||R x||^2``, infinite where ``x`` is not admissible."""
        return self.misfit + self.alpha * self.penalty if self.admissible else math.inf

    @property
    def rms(self) -> float:
        """RMS point distance ``sqrt(||r||^2 / M)`` of ``M`` points with residuals in 2D."""
        return float(np.sqrt(2.0 * np.mean(self.residuals**2)))

    def at(self, alpha: float) -> LMIterate:
        """The same iterate with ``Phi`` taken at another ``alpha`` (no new residuals)."""
        return dataclasses.replace(self, alpha=alpha)


Iterate = TypeVar("Iterate", bound=LMIterate)


class LeastSquaresProblem(Protocol[Iterate]):
    """A least-squares problem as :func:`levenberg_marquardt` iterates it.

    Attributes
    ----------
    reg : ndarray
        ``R`` of the penalty ``alpha ||R x||^2``.
    gain_rtol : float
        Relative decrease of ``Phi`` by an accepted step below which iterations stop.
    exact_rms : float
        RMS residual (:attr:`LMIterate.rms`) at which an unregularised fit is exact.
    """

    reg: np.ndarray
    gain_rtol: float
    exact_rms: float

    def evaluate(self, x: np.ndarray, alpha: float) -> Iterate:
        """The residuals at ``x``, ``Phi`` taken at ``alpha``."""
        ...

    def jacobian(self, iterate: Iterate) -> np.ndarray:
        """``dr/dx`` at ``iterate``."""
        ...

    def project(self, x: np.ndarray) -> np.ndarray:
        """The admissible ``x`` nearest a step's end (bounds on the unknowns)."""
        ...

    def damping(self, normal: np.ndarray) -> np.ndarray:
        """Diagonal ``D`` of the damping term ``mu D`` for the normal matrix ``normal``."""
        ...


def levenberg_marquardt(problem: LeastSquaresProblem[Iterate], fit: Iterate,
                        max_iter: int) -> Iterate:
    """Levenberg-Marquardt from ``fit`` on ``Phi`` at ``fit.alpha`` until converged.

    A step solves ``(A + mu D) h = -g`` with ``A = J^T J + alpha R^T R`` and
    ``g = J^T r + alpha R^T R x``, from ``mu = INITIAL_DAMPING max(diag(A) / D)``. Its end
    (projected) is accepted where it lowers ``Phi``; then ``mu`` is scaled by
    ``max(1/3, 1 - (2 rho - 1)^3)``, ``rho`` the decrease over the predicted one
    ``h^T A h + 2 mu h^T D h``, else ``mu`` grows by ``nu = 2, 4, 8, ...`` (Nielsen 1999).
    Iterations stop after ``max_iter`` trial steps, at an exact unregularised fit
    (:attr:`LeastSquaresProblem.exact_rms`), when an accepted step lowers ``Phi`` by less than
    :attr:`LeastSquaresProblem.gain_rtol` of it, or when a step no longer changes ``x``
    (:data:`SMALL_STEP`).
    """
    if not math.isfinite(fit.cost):
        return fit
    alpha = fit.alpha
    reg_normal = problem.reg.T @ problem.reg
    mu, nu = -1.0, 2.0
    for _ in range(max_iter):
        if fit.rms <= problem.exact_rms and alpha == 0.0:
            break
        jac = problem.jacobian(fit)
        normal = jac.T @ jac + alpha * reg_normal
        grad = jac.T @ fit.residuals + alpha * (reg_normal @ fit.x)
        scale = problem.damping(normal)
        if mu < 0.0:
            mu = INITIAL_DAMPING * float(np.max(np.diag(normal) / scale))
        step = np.linalg.solve(normal + mu * np.diag(scale), -grad)
        trial = problem.evaluate(problem.project(fit.x + step), alpha)
        predicted = float(step @ (normal @ step) + 2.0 * mu * (step @ (scale * step)))
        small = np.max(np.abs(step)) <= SMALL_STEP * (1.0 + np.max(np.abs(fit.x)))
        if trial.cost < fit.cost:
            ratio = (fit.cost - trial.cost) / predicted if predicted > 0 else 1.0
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * ratio - 1.0) ** 3)
            nu = 2.0
            gain = fit.cost - trial.cost
            fit = trial
            if small or gain <= problem.gain_rtol * fit.cost:
                break
        else:
            if small:
                break
            mu *= nu
            nu *= 2.0
    return fit


@dataclass(frozen=True)
class NaturalFit(LMIterate):
    """An iterate of the fit of a target's nodes: ``x`` the natural turning angles.

    Attributes
    ----------
    eq : Equilibrium
        The forward solve of ``x`` (one counted evaluation).
    """

    eq: Equilibrium

    @property
    def natural(self) -> np.ndarray:
        """The natural turning angles, shape (N-2,)."""
        return self.x


class LevenbergMarquardt:
    """The fit of a target's nodes, ``Phi = ||r||^2 + alpha ||D2 x||^2`` over the natural
    turning angles ``x`` (:class:`LeastSquaresProblem`), each evaluation a counted forward
    solve.

    The damping is ``mu I``: all unknowns are angles. An evaluation whose forward solve is not
    converged and stable is not admissible, so iterates stay on stable equilibria.

    Parameters
    ----------
    objective : TurningObjective
        The counted objective; its ``dimension`` is the number of unknowns, its ``scene``
        the Jacobian's.
    target : ndarray, shape (N, 2)
        The target's nodes, units of ``dl``, node 0 at the origin.
    dl_over_lgb : float
        Edge length over the gravito-bending length (for the Jacobian).
    max_iter : int
        Iterations of one run.
    """

    gain_rtol = NATURAL_GAIN_RTOL
    exact_rms = MACHINE_RMS

    def __init__(self, objective: TurningObjective, target: np.ndarray, dl_over_lgb: float,
                 max_iter: int) -> None:
        self.objective = objective
        self.target = target
        self.dl_over_lgb = dl_over_lgb
        self.max_iter = max_iter
        self.reg = second_differences(objective.dimension)

    def evaluate(self, natural: np.ndarray, alpha: float) -> NaturalFit:
        """Forward-solve ``natural`` (one counted evaluation) and form its residuals."""
        eq = self.objective.equilibrium(natural)
        residuals = node_residuals(eq.xy, self.target)
        penalty = float(np.sum((self.reg @ natural) ** 2))
        return NaturalFit(natural, residuals, penalty, alpha, eq.ok, eq)

    def reweigh(self, fit: NaturalFit, alpha: float) -> NaturalFit:
        """``fit`` with its cost at another ``alpha`` (no forward solve)."""
        return fit.at(alpha)

    def jacobian(self, fit: NaturalFit) -> np.ndarray:
        """``dr/dx`` from the equilibrium of ``fit``: no further forward solve."""
        return residual_jacobian(fit.eq, fit.natural, self.dl_over_lgb, self.objective.scene)

    def project(self, natural: np.ndarray) -> np.ndarray:
        """:func:`clip_natural`: the forward model needs turning angles below ``pi``."""
        return clip_natural(natural)

    def damping(self, normal: np.ndarray) -> np.ndarray:
        """``D = I``."""
        return np.ones(normal.shape[0])

    def run(self, fit: NaturalFit, alpha: float) -> NaturalFit:
        """:func:`levenberg_marquardt` from ``fit`` at ``alpha``, ``max_iter`` iterations."""
        return levenberg_marquardt(self, self.reweigh(fit, alpha), self.max_iter)

    def discrepancy(self, fit: NaturalFit, level: float) -> NaturalFit:
        """The fit of the largest ``alpha`` whose RMS residual over ``L`` is at most ``level``
        (:func:`~rodbench.inverse.regularisation.discrepancy_principle` from ``fit``)."""
        return discrepancy_principle(self.run, fit, level, NATURAL_LOG_ALPHA)[0]
