"""Numba kernel of the closed-form inverse (docs/physics.md, section 4)."""

import math

import numpy as np
from numba import njit

from rodbench.model._inextensible_kernels import equilibrium_check, weights_beyond


@njit(cache=True)
def closed_form_inverse(turning, theta0, gamma, natural):
    """Natural turning angles that hold the deformed ``turning`` in equilibrium.

    docs/physics.md, section 4, summed from the free end:
    ``tau_j = -gamma sum_{l >= j} W_l cos(theta_l)``,
    ``kappabar_j = kappa_j - tau_j / (1 + kappa_j^2 / 4)``, ``natural_j = 2 atan(kappabar_j / 2)``.
    Returns ``(relative residual, smallest relative pivot)`` of :func:`equilibrium_check` at
    the target.
    """
    m = turning.size
    theta = np.empty(m + 1)
    theta[0] = theta0
    for i in range(m):
        theta[i + 1] = theta[i] + turning[i]
    kappabar = np.empty(m)
    moment = 0.0
    for j in range(m, 0, -1):
        moment -= gamma * ((m - j) + 0.5) * math.cos(theta[j])
        kappa = 2.0 * math.tan(0.5 * turning[j - 1])
        kappabar[j - 1] = kappa - moment / (1.0 + 0.25 * kappa * kappa)
        natural[j - 1] = 2.0 * math.atan(0.5 * kappabar[j - 1])
    return equilibrium_check(theta, kappabar, None, weights_beyond(theta.size), None, gamma)


@njit(cache=True)
def scene_closed_form_inverse(turning, theta0, b, v, h, natural):
    """Natural turning angles that hold the deformed ``turning`` in equilibrium under the
    scene's loads (docs/physics.md, section 10): from the free end,
    ``tau_j = -sum_{l >= j} (V_l cos(theta_l) + H_l sin(theta_l))``,
    ``kappabar_j = kappa_j - tau_j / (b_j (1 + kappa_j^2 / 4))``,
    ``natural_j = 2 atan(kappabar_j / 2)``. Returns :func:`equilibrium_check` at the target.
    """
    m = turning.size
    theta = np.empty(m + 1)
    theta[0] = theta0
    for i in range(m):
        theta[i + 1] = theta[i] + turning[i]
    kappabar = np.empty(m)
    moment = 0.0
    for j in range(m, 0, -1):
        moment -= v[j] * math.cos(theta[j]) + h[j] * math.sin(theta[j])
        kappa = 2.0 * math.tan(0.5 * turning[j - 1])
        kappabar[j - 1] = kappa - moment / (b[j - 1] * (1.0 + 0.25 * kappa * kappa))
        natural[j - 1] = 2.0 * math.atan(0.5 * kappabar[j - 1])
    return equilibrium_check(theta, kappabar, b, v, h, 1.0)
