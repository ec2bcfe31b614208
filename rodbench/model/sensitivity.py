"""Exact Jacobian of the equilibrium nodes with respect to the natural turning angles.

At a stable equilibrium ``g(theta, kappabar) = 0`` (docs/physics.md, section 3) the implicit
function theorem gives

    dtheta / dkappabar = -H^{-1} dg/dkappabar,
    dg_j/dkappabar_j = -(1 + kappa_j^2 / 4),   dg_j/dkappabar_{j+1} = +(1 + kappa_{j+1}^2 / 4),

with the symmetric tridiagonal Hessian ``H``, ``dkappabar / ddthbar = 1 + kappabar^2 / 4`` and
``dX_k / dtheta_j = (-sin theta_j, cos theta_j)`` for ``j < k``. The equilibrium itself is not
solved again: the Jacobian costs one O(N) solve per column, ``J^T w`` one adjoint solve.
"""

from __future__ import annotations

import numpy as np

from rodbench.model import _sensitivity_kernels as kernels
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import edge_angles
from rodbench.model.parameters import gravity_weight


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
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float
) -> np.ndarray:
    """``dX_k / ddthbar_i`` at the equilibrium ``eq`` of ``natural_turning``.

    Parameters
    ----------
    eq : Equilibrium
        Converged, stable equilibrium of ``natural_turning`` (the theorem needs ``H`` positive
        definite; elsewhere the result is meaningless).
    natural_turning : array_like, shape (N-2,)
        Natural turning angles the equilibrium belongs to.
    dl_over_lgb : float
        Edge length over the gravito-bending length.

    Returns
    -------
    ndarray, shape (N, 2, N-2)
        Node coordinates (units of ``dl``) per radian of natural turning angle; rows 0 and 1
        (the clamp) are zero. ``reshape(2 N, N - 2)`` matches the flattened node residuals.
    """
    theta, kappabar, gamma = _arguments(eq, natural_turning, dl_over_lgb)
    out = np.empty((theta.size + 1, 2, theta.size - 1))
    kernels.node_jacobian(theta, kappabar, gamma, out)
    return out


def residual_jacobian(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float
) -> np.ndarray:
    """Jacobian of the node residuals ``(X_i - Xhat_i) / L``, shape (2N, N-2).

    The derivative of :func:`rodbench.model.metrics.node_residuals` with respect to the
    natural turning angles: :func:`node_jacobian` flattened and divided by ``L = N - 1``.
    """
    jac = node_jacobian(eq, natural_turning, dl_over_lgb)
    n = jac.shape[0]
    return jac.reshape(2 * n, n - 2) / (n - 1)


def node_jacobian_t(
    eq: Equilibrium, natural_turning: np.ndarray, dl_over_lgb: float, weights: np.ndarray
) -> np.ndarray:
    """``J^T w`` by one adjoint solve, with ``J`` as in :func:`node_jacobian`.

    Parameters
    ----------
    eq, natural_turning, dl_over_lgb
        As in :func:`node_jacobian`.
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
    out = np.empty(theta.size - 1)
    kernels.node_jacobian_t(theta, kappabar, gamma, weights, out)
    return out
