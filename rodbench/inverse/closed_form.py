"""The closed-form inverse: the natural shape that holds a target as an equilibrium.

Summing the equilibrium equations from the free end (docs/physics.md, section 4):

    tau_j = -gamma sum_{l >= j} W_l cos(theta_l),
    kappabar_j = kappa_j - tau_j / (1 + kappa_j^2 / 4),  dthbar_j = 2 atan(kappabar_j / 2),

an O(N) bottom-up solve; in a scene (docs/physics.md, section 10) the moment at each node
follows the same way from the loads beyond it. The target is held by a rod exactly when it
is also a *stable* equilibrium of that natural shape, which the LDL^T certificate decides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rodbench.inverse import _closed_form_kernels as kernels
from rodbench.model.geometry import check_shape, xy_to_turning
from rodbench.model.inextensible import STABLE_TOL
from rodbench.model.parameters import gravity_weight
from rodbench.model.scene import Scene
from rodbench.model.scene_static import check_scene


@dataclass(frozen=True)
class InverseResult:
    """Closed-form natural shape of a target and its stability certificate.

    Attributes
    ----------
    natural : ndarray, shape (N-2,)
        Natural turning angles for which the target is an equilibrium.
    stable : bool
        The target is a stable equilibrium of ``natural`` (all LDL^T pivots positive): some
        rod holds the target. When false, no natural shape does.
    smallest_pivot : float
        Smallest LDL^T pivot over the largest Hessian diagonal entry at the target.
    residual : float
        Relative equilibrium residual of the target under ``natural`` (round-off level).
    """

    natural: np.ndarray
    stable: bool
    smallest_pivot: float
    residual: float


def natural_from_turning(
    turning: np.ndarray, dl_over_lgb: float, theta0: float = 0.0, *, scene: Scene | None = None
) -> InverseResult:
    """Closed-form natural turning angles for deformed turning angles (docs/physics.md, section 4).

    Parameters
    ----------
    turning : array_like, shape (N-2,)
        Deformed (target) turning angles, each in (-pi, pi).
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    theta0 : float
        Clamp angle.
    scene : Scene, optional
        A clamped-free scene (docs/physics.md, section 10): the moment at node j is that of
        the loads beyond it, ``tau_j = -sum_{l >= j} (V_l cos(theta_l) + H_l sin(theta_l))``,
        and ``kappabar_j = kappa_j - tau_j / (b_j s_j)``. The default scene is the formula
        above.
    """
    turning = np.ascontiguousarray(turning, dtype=float)
    natural = np.empty_like(turning)
    scene = check_scene(scene)
    if scene.is_default:
        residual, pivot = kernels.closed_form_inverse(
            turning, float(theta0), gravity_weight(dl_over_lgb), natural
        )
    else:
        loads = scene.loads(turning.size + 2, dl_over_lgb)
        residual, pivot = kernels.scene_closed_form_inverse(
            turning, float(theta0), loads.stiffness, loads.vertical, loads.horizontal, natural
        )
    return InverseResult(natural, bool(pivot > STABLE_TOL), float(pivot), float(residual))


def natural_from_target(
    target: np.ndarray, dl_over_lgb: float, *, scene: Scene | None = None
) -> InverseResult:
    """:func:`natural_from_turning` for a target given as equally spaced node coordinates."""
    theta0, turning, _ = xy_to_turning(check_shape(target))
    return natural_from_turning(turning, dl_over_lgb, theta0, scene=scene)
