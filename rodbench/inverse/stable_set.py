"""The stable set in deformed coordinates: the Hessian a target would have as an equilibrium.

For deformed edge angles ``theta`` the closed form (docs/physics.md, section 4) fixes the natural
shape, and with it the bending moments ``tau_j = -gamma sum_{l >= j} W_l cos(theta_l)``. The
energy's tridiagonal Hessian at that equilibrium (section 3) is then a function of the deformed
shape alone:

    c_j = s_j^2 + tau_j kappa_j / 2,   s_j = 1 + kappa_j^2 / 4,
    H_jj = c_j + c_{j+1} - gamma W_j sin(theta_j),   H_{j,j+1} = -c_{j+1},   c_{N-1} = 0,

so whether some rod holds a deformed shape, and by how much, is the smallest eigenvalue of
``H`` over its largest diagonal entry. No forward solve is needed.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh_tridiagonal, eigvalsh_tridiagonal

from rodbench.model.geometry import edge_angles
from rodbench.model.parameters import gravity_weight


def _moments(turning: np.ndarray, theta0: float, gamma: float) -> tuple[np.ndarray, ...]:
    """Edge angles ``theta_1..theta_m``, weights ``W``, curvatures and moments ``tau``."""
    m = turning.size
    theta = edge_angles(turning, theta0)[1:]
    weights = (m - 1 - np.arange(m)) + 0.5
    tau = -gamma * np.cumsum((weights * np.cos(theta))[::-1])[::-1]
    kappa = 2.0 * np.tan(0.5 * turning)
    return theta, weights, kappa, tau


def hessian_at(
    turning: np.ndarray, dl_over_lgb: float, theta0: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Diagonal and super-diagonal of the Hessian at a deformed shape held in equilibrium.

    Parameters
    ----------
    turning : array_like, shape (N-2,)
        Deformed turning angles, each in (-pi, pi).
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    theta0 : float
        Clamp angle.

    Returns
    -------
    diag : ndarray, shape (N-2,)
    off : ndarray, shape (N-3,)
    """
    turning = np.asarray(turning, dtype=float)
    gamma = gravity_weight(dl_over_lgb)
    theta, weights, kappa, tau = _moments(turning, theta0, gamma)
    s = 1.0 + 0.25 * kappa**2
    c = s**2 + 0.5 * tau * kappa
    c_next = np.append(c[1:], 0.0)
    return c + c_next - gamma * weights * np.sin(theta), -c[1:]


def stability_margin(turning: np.ndarray, dl_over_lgb: float, theta0: float = 0.0) -> float:
    """Smallest Hessian eigenvalue over the largest diagonal entry at the deformed shape.

    Positive exactly when some natural shape (the closed-form one) holds ``turning`` as a
    stable equilibrium; the same sign as the certificate of
    :func:`rodbench.inverse.closed_form.natural_from_turning`, but smooth in ``turning``.
    """
    diag, off = hessian_at(turning, dl_over_lgb, theta0)
    if diag.size == 1:
        return 1.0 if diag[0] > 0 else float(np.sign(diag[0]))
    smallest = eigvalsh_tridiagonal(diag, off, select="i", select_range=(0, 0))[0]
    return float(smallest / np.max(np.abs(diag)))


def smallest_eigenvalue(
    turning: np.ndarray, dl_over_lgb: float, theta0: float = 0.0
) -> tuple[float, np.ndarray]:
    """Smallest eigenvalue ``lambda`` of the Hessian at a held deformed shape, and its gradient.

    With ``v`` the unit eigenvector, ``lambda = v^T H v = sum_j c_j (v_j - v_{j-1})^2 -
    gamma sum_j W_j v_j^2 sin(theta_j)`` (``v_0 = 0``), so by Hellmann-Feynman

        dlambda/dtheta_b = gamma W_b (sin(theta_b) Q_b - v_b^2 cos(theta_b)),
        Q_b = sum_{j<=b} (v_j - v_{j-1})^2 kappa_j / 2,
        dlambda/dphi_i = (v_i - v_{i-1})^2 s_i (kappa_i s_i + tau_i / 2)
                         + sum_{b>=i} dlambda/dtheta_b,

    the first term from ``c_i``'s own dependence on ``kappa_i = 2 tan(phi_i / 2)``. Units of
    ``EI / dl`` per radian squared; exact where ``lambda`` is a simple eigenvalue.
    """
    turning = np.asarray(turning, dtype=float)
    gamma = gravity_weight(dl_over_lgb)
    theta, weights, kappa, tau = _moments(turning, theta0, gamma)
    diag, off = hessian_at(turning, dl_over_lgb, theta0)
    if diag.size == 1:
        values, vectors = diag, np.ones((1, 1))
    else:
        values, vectors = eigh_tridiagonal(
            diag, off, select="i", select_range=(0, 0)
        )
    v = vectors[:, 0]
    q = np.diff(np.concatenate(([0.0], v))) ** 2
    s = 1.0 + 0.25 * kappa**2
    d_theta = gamma * weights * (np.sin(theta) * np.cumsum(0.5 * q * kappa) - v**2 * np.cos(theta))
    d_phi = q * s * (kappa * s + 0.5 * tau) + np.cumsum(d_theta[::-1])[::-1]
    return float(values[0]), d_phi
