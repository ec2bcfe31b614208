"""Numba kernels of the equilibrium sensitivity (implicit function theorem).

At a stable equilibrium the gradient ``g(theta, kappabar)`` of the energy vanishes (physics
notes section 3). Differentiating ``g = 0`` gives ``H dtheta = -(dg/dkappabar) dkappabar`` with
the tridiagonal Hessian ``H`` and

    dg_j/dkappabar_j = -(1 + kappa_j^2 / 4),   dg_j/dkappabar_{j+1} = +(1 + kappa_{j+1}^2 / 4).

With ``dkappabar_i / ddthbar_i = 1 + kappabar_i^2 / 4`` a unit change of the natural turning
angle at node ``i`` acts as a pair of opposite couples of size
``q_i = (1 + kappa_i^2 / 4)(1 + kappabar_i^2 / 4)`` on edges ``i`` and ``i - 1``:

    dtheta / ddthbar_i = q_i H^{-1} (e_i - e_{i-1}).

The nodes follow from ``X_k = sum_{j<k} (cos theta_j, sin theta_j)``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rodbench.model._inextensible_kernels import (
    gradient_hessian,
    ldlt_factor,
    ldlt_solve,
    weights_beyond,
)


@njit(cache=True)
def factor_hessian(theta, kappabar, gamma, off, piv, couple):
    """Factor the Hessian at edge angles ``theta`` and fill the couple sizes ``q_i``.

    ``off`` (N-3) receives the super-diagonal, ``piv`` (N-2) the LDL^T pivots. Returns the
    smallest pivot (positive exactly when the equilibrium is stable).
    """
    m = theta.size - 1
    sin_t = np.sin(theta)
    cos_t = np.cos(theta)
    grad = np.empty(m)
    diag = np.empty(m)
    gradient_hessian(sin_t, cos_t, kappabar, None, weights_beyond(theta.size), None, gamma, grad,
                     diag, off)
    for i in range(m):
        kappa = 2.0 * math.tan(0.5 * (theta[i + 1] - theta[i]))
        couple[i] = (1.0 + 0.25 * kappa * kappa) * (1.0 + 0.25 * kappabar[i] * kappabar[i])
    return ldlt_factor(diag, off, 0.0, piv)


@njit(cache=True)
def node_jacobian(theta, kappabar, gamma, out):
    """``out[k, :, i] = dX_k / ddthbar_i``, shape (N, 2, N-2): one tridiagonal solve per column."""
    m = theta.size - 1
    off = np.empty(max(m - 1, 0))
    piv = np.empty(m)
    couple = np.empty(m)
    factor_hessian(theta, kappabar, gamma, off, piv, couple)
    factored_node_jacobian(theta, off, piv, couple, out)


@njit(cache=True)
def factored_node_jacobian(theta, off, piv, couple, out):
    """:func:`node_jacobian` from the Hessian's LDL^T factors ``off``, ``piv`` and the couple
    sizes ``q_i``: ``dtheta / ddthbar_i = q_i H^{-1} (e_i - e_{i-1})``, then the nodes."""
    m = theta.size - 1
    dtheta = np.empty((m, m))
    rhs = np.zeros(m)
    col = np.empty(m)
    inv = np.empty(m)
    for i in range(m):
        rhs[i] = couple[i]
        if i > 0:
            rhs[i - 1] = -couple[i]
        ldlt_solve(off, piv, inv, rhs, col)
        dtheta[:, i] = col
        rhs[i] = 0.0
        if i > 0:
            rhs[i - 1] = 0.0
    nodes_from_angles(theta, dtheta, m, out)


@njit(cache=True)
def nodes_from_angles(theta, dtheta, free, out):
    """``out[k, :, i] = sum_{j<k} (-sin theta_j, cos theta_j) dtheta_j / ddthbar_i`` over the
    ``free`` edge angles ``theta_1..theta_free`` whose derivatives ``dtheta`` holds (rows);
    the edges beyond them (a held far clamp's) do not move."""
    m = dtheta.shape[1]
    out[:2] = 0.0
    for k in range(2, theta.size + 1):
        s = math.sin(theta[k - 1])
        c = math.cos(theta[k - 1])
        moves = k - 2 < free
        for i in range(m):
            step = dtheta[k - 2, i] if moves else 0.0
            out[k, 0, i] = out[k - 1, 0, i] - s * step
            out[k, 1, i] = out[k - 1, 1, i] + c * step


@njit(cache=True)
def held_node_jacobian(theta, off, piv, a, couple, free, out):
    """:func:`node_jacobian` of a rod held at both ends (docs/physics.md, section 10).

    The equilibrium ``grad E - A^T R = 0``, ``X_{N-1} = P`` over the ``free`` edge angles and
    the reaction ``R`` differentiates to the bordered system ``[[H_L, -A^T], [A, 0]]``, whose
    solution is the unconstrained ``y = q_i H_L^{-1} (e_i - e_{i-1})`` projected on ``A d = 0``:
    ``d = y - Z S^{-1} A y`` with ``Z = H_L^{-1} A^T`` and ``S = A Z`` (2x2). ``off``, ``piv``
    are the LDL^T factors of ``H_L`` (the free block), ``a`` the two rows of ``A``; a natural
    angle at a held far clamp's last node moves only the edge before it.
    """
    m = couple.size
    z = np.empty((2, free))
    inv = np.empty(free)
    ldlt_solve(off, piv, inv, a[0], z[0])
    ldlt_solve(off, piv, inv, a[1], z[1])
    s00 = s01 = s10 = s11 = 0.0
    for k in range(free):
        s00 += a[0, k] * z[0, k]
        s01 += a[0, k] * z[1, k]
        s10 += a[1, k] * z[0, k]
        s11 += a[1, k] * z[1, k]
    s01 = 0.5 * (s01 + s10)
    det = s00 * s11 - s01 * s01
    dtheta = np.zeros((m, m))
    rhs = np.zeros(free)
    col = np.empty(free)
    for i in range(m):
        if i < free:
            rhs[i] = couple[i]
        if 0 < i <= free:
            rhs[i - 1] = -couple[i]
        ldlt_solve(off, piv, inv, rhs, col)
        q0 = 0.0
        q1 = 0.0
        for k in range(free):
            q0 += a[0, k] * col[k]
            q1 += a[1, k] * col[k]
        u0 = (s11 * q0 - s01 * q1) / det
        u1 = (s00 * q1 - s01 * q0) / det
        for k in range(free):
            dtheta[k, i] = col[k] - z[0, k] * u0 - z[1, k] * u1
        if i < free:
            rhs[i] = 0.0
        if 0 < i <= free:
            rhs[i - 1] = 0.0
    nodes_from_angles(theta, dtheta, free, out)


@njit(cache=True)
def node_jacobian_t(theta, kappabar, gamma, weights, out):
    """``out = J^T weights`` for node weights of shape (N, 2), by one adjoint solve.

    ``(J^T w)_i = q_i (v_i - v_{i-1})`` with ``H v = p`` and
    ``p_j = (-sin theta_j, cos theta_j) . sum_{k > j} w_k``.
    """
    m = theta.size - 1
    off = np.empty(max(m - 1, 0))
    piv = np.empty(m)
    couple = np.empty(m)
    factor_hessian(theta, kappabar, gamma, off, piv, couple)
    p = np.empty(m)
    sx = 0.0
    sy = 0.0
    for j in range(m, 0, -1):
        sx += weights[j + 1, 0]
        sy += weights[j + 1, 1]
        p[j - 1] = -math.sin(theta[j]) * sx + math.cos(theta[j]) * sy
    v = np.empty(m)
    ldlt_solve(off, piv, np.empty(m), p, v)
    for i in range(m):
        out[i] = couple[i] * (v[i] - (v[i - 1] if i > 0 else 0.0))
