"""Exact Jacobian of the equilibrium nodes with respect to the natural turning angles.

At a stable equilibrium ``g(theta, kappabar) = 0`` (docs/physics.md, section 3) the implicit
function theorem gives

    dtheta / dkappabar = -H^{-1} dg/dkappabar,
    dg_j/dkappabar_j = -(1 + kappa_j^2 / 4),   dg_j/dkappabar_{j+1} = +(1 + kappa_{j+1}^2 / 4),

with the symmetric tridiagonal Hessian ``H``, ``dkappabar / ddthbar = 1 + kappabar^2 / 4`` and
``dX_k / dtheta_j = (-sin theta_j, cos theta_j)`` for ``j < k``. The equilibrium itself is not
solved again: the Jacobian costs one O(N) solve per column, ``J^T w`` one adjoint solve.

In a scene (docs/physics.md, section 10) the same holds with the scene's Hessian and couples
``q_i = b_i (1 + kappa_i^2 / 4)(1 + kappabar_i^2 / 4)`` (stiffness ``b_i``). A rod held at both
ends is in equilibrium with its support's reaction ``R``, the constraint's multiplier:
differentiating ``grad E - A^T R = 0``, ``X_{N-1} = P`` gives the bordered system
``[[H_L, -A^T], [A, 0]] (dtheta, dR) = (q_i (e_i - e_{i-1}), 0)``, solved by its Schur
complement, O(N) a column as well (:func:`~rodbench.model._sensitivity_kernels.
held_node_jacobian`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rodbench.model import _inextensible_kernels
from rodbench.model import _sensitivity_kernels as kernels
from rodbench.model._inextensible_kernels import ldlt_factor
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import edge_angles
from rodbench.model.parameters import gravity_weight
from rodbench.model.scene import Scene
from rodbench.model.scene_static import check_scene, scene_loads


def _arguments(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float
) -> tuple[np.ndarray, np.ndarray, float]:
    natural = np.asarray(natural_turning, dtype=float)
    if natural.shape != eq.turning.shape:
        raise ValueError(
            f"natural turning angles of shape {natural.shape} do not match the "
            f"equilibrium's {eq.turning.shape}"
        )
    theta = np.ascontiguousarray(edge_angles(eq.turning, eq.theta0))
    kappabar = np.ascontiguousarray(2.0 * np.tan(0.5 * natural))
    return theta, kappabar, gravity_weight(dl_over_lgb)


def node_jacobian(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float,
    scene: Scene | None = None,
) -> np.ndarray:
    """``dX_k / ddthbar_i`` at the equilibrium ``eq`` of ``natural_turning``.

    Parameters
    ----------
    eq : Equilibrium
        Converged, stable equilibrium of ``natural_turning`` (the theorem needs ``H`` positive
        definite, or for a held rod the bordered matrix of the module docstring nonsingular;
        elsewhere the result is meaningless). A held rod's carries its ``reaction`` in
        ``info``.
    natural_turning : array_like, shape (N-2,)
        Natural turning angles the equilibrium belongs to.
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    scene : Scene, optional
        The scene ``eq`` was solved in (None: the default).

    Returns
    -------
    ndarray, shape (N, 2, N-2)
        Node coordinates (units of ``dl``) per radian of natural turning angle; rows 0 and 1
        (the clamp) are zero. ``reshape(2 N, N - 2)`` matches the flattened node residuals.
    """
    theta, kappabar, gamma = _arguments(eq, natural_turning, dl_over_lgb)
    out = np.empty((theta.size + 1, 2, theta.size - 1))
    scene = check_scene(scene, held=True)
    if scene.is_default:
        kernels.node_jacobian(theta, kappabar, gamma, out)
        return out
    hessian = scene_hessian(eq, theta, kappabar, dl_over_lgb, scene)
    if scene.support == "clamped-free":
        kernels.factored_node_jacobian(theta, hessian.off, hessian.piv, hessian.couple, out)
    else:
        kernels.held_node_jacobian(theta, hessian.off, hessian.piv, hessian.a, hessian.couple,
                                   hessian.free, out)
    return out


@dataclass(frozen=True)
class SceneHessian:
    """The factored Hessian of a scene's equilibrium and the couples of its natural angles.

    Attributes
    ----------
    off, piv : ndarray
        LDL^T factors of the Hessian (of the Lagrangian ``H_L`` for a held rod) over the
        ``free`` edge angles: super-diagonal and pivots.
    couple : ndarray, shape (N-2,)
        ``q_i = b_i (1 + kappa_i^2 / 4)(1 + kappabar_i^2 / 4)``.
    a : ndarray, shape (2, free)
        A held rod's constraint rows ``A = dX_{N-1} / dtheta``; empty for a free far end.
    free : int
        Edge angles that move: ``N-2``, one fewer where the far end is clamped.
    """

    off: np.ndarray
    piv: np.ndarray
    couple: np.ndarray
    a: np.ndarray
    free: int


def scene_hessian(eq: Equilibrium, theta: np.ndarray, kappabar: np.ndarray,
                  dl_over_lgb: float, scene: Scene) -> SceneHessian:
    """The :class:`SceneHessian` of ``eq`` (edge angles ``theta``, natural curvatures
    ``kappabar``) in ``scene``: the scene's energy Hessian at full load
    (:func:`rodbench.model._inextensible_kernels.gradient_hessian`), plus for a held rod the
    reaction's ``diag(R_x cos theta_j + R_y sin theta_j)`` (docs/physics.md, section 10)."""
    m = theta.size - 1
    loads = scene_loads(scene, m + 2, float(dl_over_lgb))
    sin_t, cos_t = np.sin(theta), np.cos(theta)
    grad, diag, off = np.empty(m), np.empty(m), np.empty(max(m - 1, 0))
    _inextensible_kernels.gradient_hessian(sin_t, cos_t, kappabar, loads.stiffness, loads.vertical,
                                    loads.horizontal, 1.0, grad, diag, off)
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    couple = loads.stiffness * (1.0 + 0.25 * kappa**2) * (1.0 + 0.25 * kappabar**2)
    free, a = m, np.empty((2, 0))
    if scene.support != "clamped-free":
        reaction = np.asarray(eq.info["reaction"], dtype=float)
        diag += reaction[0] * cos_t[1:] + reaction[1] * sin_t[1:]
        free = m - (1 if scene.support == "clamped-clamped" else 0)
        a = np.ascontiguousarray([-sin_t[1:free + 1], cos_t[1:free + 1]])
    diag, off = np.ascontiguousarray(diag[:free]), np.ascontiguousarray(off[:max(free - 1, 0)])
    piv = np.empty(free)
    ldlt_factor(diag, off, 0.0, piv)
    return SceneHessian(off, piv, np.ascontiguousarray(couple), a, free)


def residual_jacobian(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float,
    scene: Scene | None = None,
) -> np.ndarray:
    """Jacobian of the node residuals ``(X_i - Xhat_i) / L``, shape (2N, N-2).

    The derivative of :func:`rodbench.model.metrics.node_residuals` with respect to the
    natural turning angles: :func:`node_jacobian` (in ``scene``) flattened and divided by
    ``L = N - 1``.
    """
    jac = node_jacobian(eq, natural_turning, dl_over_lgb, scene)
    n = jac.shape[0]
    return jac.reshape(2 * n, n - 2) / (n - 1)


def node_jacobian_t(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float, weights: np.ndarray,
    scene: Scene | None = None,
) -> np.ndarray:
    """``J^T w`` by one adjoint solve, with ``J`` as in :func:`node_jacobian`.

    Parameters
    ----------
    eq, natural_turning, dl_over_lgb, scene
        As in :func:`node_jacobian`; in a scene ``J^T w`` is formed from :func:`node_jacobian`.
    weights : array_like, shape (N, 2)
        One weight per node coordinate (e.g. the node residuals).

    Returns
    -------
    ndarray, shape (N-2,)
        ``sum_k (dX_k / ddthbar_i) . w_k``, e.g. half the gradient of the sum of squared
        node distances when ``weights`` are the residuals.
    """
    theta, kappabar, gamma = _arguments(eq, natural_turning, dl_over_lgb)
    weights = np.ascontiguousarray(weights, dtype=float)
    if weights.shape != (theta.size + 1, 2):
        raise ValueError(f"weights must have shape ({theta.size + 1}, 2), got {weights.shape}")
    if not check_scene(scene, held=True).is_default:
        return np.einsum("kdi,kd->i", node_jacobian(eq, natural_turning, dl_over_lgb, scene),
                         weights)
    out = np.empty(theta.size - 1)
    kernels.node_jacobian_t(theta, kappabar, gamma, weights, out)
    return out
