"""A plain-numpy restatement of the static energy, independent of the Numba kernels."""

from __future__ import annotations

import numpy as np


def energy(theta_free: np.ndarray, natural: np.ndarray, dl_over_lgb: float, theta0: float):
    """``sum 1/2 (kappa - kappabar)^2 + gamma sum_k w_k y_k`` (docs/physics.md, section 2)."""
    theta = np.concatenate(([theta0], theta_free))
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    kappabar = 2.0 * np.tan(0.5 * np.asarray(natural))
    y = np.concatenate(([0.0], np.cumsum(np.sin(theta))))
    w = np.ones(y.size)
    w[0] = 0.0
    w[-1] = 0.5
    gamma = 0.5 * dl_over_lgb**3
    return 0.5 * np.sum((kappa - kappabar) ** 2) + gamma * np.sum(w * y)


def fd_gradient(f, x: np.ndarray, h: float = 1e-6) -> np.ndarray:
    g = np.empty_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        g[i] = (f(x + e) - f(x - e)) / (2 * h)
    return g


def fd_hessian(f, x: np.ndarray, h: float = 1e-4) -> np.ndarray:
    n = x.size
    hess = np.empty((n, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        hess[i] = (fd_gradient(f, x + e, h) - fd_gradient(f, x - e, h)) / (2 * h)
    return 0.5 * (hess + hess.T)
