"""Levenberg-Marquardt in a design space, with exact sensitivities by the chain rule.

In a design space (:mod:`rodbench.model.design_space`, docs/physics.md, section 12) the natural
turning angles are ``dthbar(p)``; the node residuals ``r = (X(dthbar(p)) - Xhat) / L`` have the
Jacobian

    dr/dp = (dr/d dthbar) (d dthbar/dp),

the first factor from the implicit function theorem at the equilibrium
(:func:`rodbench.model.sensitivity.residual_jacobian`, section 3), the second the space's own;
in the thickness space, whose parameters set the scene, the sensitivity to the radii
(:func:`rodbench.model.profile.section_jacobian`).
:class:`SpaceLeastSquares` is that fit as :func:`~rodbench.inverse.levenberg_marquardt.
levenberg_marquardt` iterates it: each evaluation one counted forward solve, Marquardt's
damping (the parameters have different scales), steps projected into the bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.levenberg_marquardt import (
    MACHINE_RMS,
    NATURAL_GAIN_RTOL,
    LMIterate,
    levenberg_marquardt,
)
from rodbench.inverse.protocol import ParameterObjective
from rodbench.inverse.refinement import scene_start
from rodbench.model.design_space import DesignSpace, ThicknessSpace
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import node_residuals
from rodbench.model.parameters import gravity_weight
from rodbench.model.profile import edge_sections
from rodbench.model.scene import Scene

BOUND_RTOL = 1e-6
"""Relative distance outside the radius bounds at which the moment balance's profile counts
as needing clipping (a profile made on a bound meets it only to the forward solve's
tolerance, about 1e-9)."""
DAMPING_FLOOR = 1e-12
"""Smallest entry of Marquardt's damping scale ``diag(J^T J)``, relative to its largest: a
parameter that moves no node (an arc of zero length) is still damped."""


@dataclass(frozen=True)
class SpaceIterate(LMIterate):
    """An iterate of the fit in a space: ``x`` the parameters.

    Attributes
    ----------
    eq : Equilibrium
        The forward solve of the turning angles of ``x`` (one counted evaluation).
    """

    eq: Equilibrium


class SpaceLeastSquares:
    """``Phi(p) = ||r(p)||^2`` over a space's parameters ``p``, each evaluation a counted
    forward solve through ``objective`` (the view of the space,
    :class:`~rodbench.inverse.protocol.ParameterObjective`), against the target's nodes
    ``target`` (units of ``dl``) at ``dl_over_lgb``.

    An evaluation whose forward solve is not converged and stable is not admissible, so
    iterates stay on stable equilibria, where the Jacobian is exact.
    """

    gain_rtol = NATURAL_GAIN_RTOL
    exact_rms = MACHINE_RMS

    def __init__(self, objective: ParameterObjective, target: np.ndarray, dl_over_lgb: float,
                 max_iter: int) -> None:
        self.objective, self.max_iter = objective, max_iter
        self.target, self.dl_over_lgb = target, dl_over_lgb
        self.space: DesignSpace = objective.space
        self.reg = np.zeros((0, self.space.dimension))

    def evaluate(self, p: np.ndarray, alpha: float = 0.0) -> SpaceIterate:
        """Forward-solve the turning angles of ``p`` (counts one) and form the residuals."""
        p = self.space.clip(p)
        eq, _ = self.objective.evaluate_parameters(p)
        residuals = node_residuals(eq.xy, self.target)
        return SpaceIterate(p, residuals, 0.0, alpha, eq.ok, eq)

    def jacobian(self, fit: SpaceIterate) -> np.ndarray:
        """The space's exact ``dr/dp`` (:meth:`DesignSpace.residual_jacobian`: in a space of
        the natural shape ``residual_jacobian(eq) @ space.jacobian(p)``, in the thickness
        space the sensitivity to the radii): no further forward solve."""
        return self.space.residual_jacobian(fit.eq, fit.x, self.dl_over_lgb,
                                            self.objective.scene)

    def project(self, p: np.ndarray) -> np.ndarray:
        """``p`` clipped into the space's bounds."""
        return self.space.clip(p)

    def damping(self, normal: np.ndarray) -> np.ndarray:
        """Marquardt's ``D = diag(J^T J)``, floored at :data:`DAMPING_FLOOR` of its largest."""
        diag = np.diag(normal)
        return np.maximum(diag, DAMPING_FLOOR * max(float(diag.max()), 1.0))

    def run(self, fit: SpaceIterate) -> SpaceIterate:
        """:func:`levenberg_marquardt` from ``fit``, ``max_iter`` iterations."""
        return levenberg_marquardt(self, fit, self.max_iter)


def default_starts(space: DesignSpace, turning: np.ndarray, theta0: float,
                   dl_over_lgb: float, scene: Scene | None = None) -> list[np.ndarray]:
    """The space's fits (:meth:`DesignSpace.fit`) of the closed-form design
    (docs/physics.md, sections 4 and 10, in ``scene``: :func:`~rodbench.inverse.refinement.
    scene_start`) of the target's turning angles ``turning`` and of those angles themselves:
    where a design of the space holds the target exactly, the first is it.
    In a space that sets the scene (the thickness space) its projection of the target
    (:meth:`DesignSpace.fit_target`: the moment balance, clipped into the bounds) and its
    :meth:`DesignSpace.fit` (the reference rod; no magnetisation)."""
    if space.designs_scene:
        return [space.fit_target(turning, theta0, dl_over_lgb), space.fit(turning)]
    if scene is None:
        closed = natural_from_turning(turning, dl_over_lgb, theta0).natural
    else:
        closed = scene_start(turning_to_xy(turning, theta0), dl_over_lgb, scene)
    natural = np.clip(closed, -math.pi + 1e-3, math.pi - 1e-3)
    return [space.fit(natural), space.fit(turning)]


def fit_in_space(lsq: SpaceLeastSquares, starts: list[np.ndarray]) -> SpaceIterate:
    """The best of the Levenberg-Marquardt runs from ``starts`` (stopping once one reaches
    the target to round-off)."""
    best = None
    for start in starts:
        fit = lsq.run(lsq.evaluate(start))
        if best is None or fit.cost < best.cost:
            best = fit
        if lsq.objective.solved:
            break
    return best


def moment_balance(space: ThicknessSpace, turning: np.ndarray, theta0: float,
                   dl_over_lgb: float) -> tuple[np.ndarray, str]:
    """The closed form of the thickness space: the bottom-up moment balance of the target's
    turning angles ``turning`` (docs/physics.md, section 12,
    :func:`~rodbench.model.profile.edge_sections`) clipped into the radius bounds, as the
    space's parameters, with why it is not the balance's own profile (empty where it is). No
    forward solve.

    Where the profile lies inside the bounds it holds the target exactly; where the sweep
    needs radii outside them, or stops at a node that no radius holds (edges from there to
    the clamp take the reference radius), the clipped profile is a design of the space but
    not one that holds the target, and the message says so.
    """
    x, stopped, _ = edge_sections(turning, space.natural, theta0, gravity_weight(dl_over_lgb))
    ratio = np.sqrt(x[1:])
    low, high = space.radius_range
    if stopped is not None:
        why = (f"no radius holds the target at node {stopped} (it bends against the weight "
               "beyond it); edges from there to the clamp took the reference radius")
    elif ratio.min() < low * (1.0 - BOUND_RTOL) or ratio.max() > high * (1.0 + BOUND_RTOL):
        why = (f"the moment balance needs r / r_ref from {ratio.min():.4g} to "
               f"{ratio.max():.4g}, outside [{low:g}, {high:g}]: clipped into the bounds")
    else:
        why = ""
    return space.fit_target(turning, theta0, dl_over_lgb), why
