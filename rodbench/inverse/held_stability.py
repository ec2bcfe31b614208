"""The family's stability test: does any exact design of a held target hold it stably?

Every member ``p = (R_x, R_y[, M])`` of the family of :mod:`rodbench.inverse.held` holds the
target in equilibrium; it holds it stably where the Hessian of the Lagrangian restricted to
the rods that meet the support, ``Z^T H_L(p) Z`` (``Z`` a basis of the null space of the
constraint's ``A = dX_{N-1}/dtheta``), is positive definite (docs/physics.md, section 10). At
the fixed target that matrix is *affine* in ``p``: with ``tau = base + G p`` the moments of the
family,

    c_i = b_i s_i (s_i + (kappa_i - kappabar_i) kappa_i / 2) = b_i s_i^2 + tau_i kappa_i / 2,
    H_L = J^T diag(c) J + diag(H_j cos(theta_j) - V_j sin(theta_j)
                               + R_x cos(theta_j) + R_y sin(theta_j)),

so its least eigenvalue ``mu(p)`` is a concave function of ``p`` and the stable members form a
convex set. :func:`most_stable_member` maximises ``mu`` over the family (a concave search in
two or three unknowns): where the maximum is not positive, no member, and so no rod held so,
holds the target stably; elsewhere the member found is stable.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from scipy.optimize import minimize

from rodbench.model.scene import Scene


class FamilyMoments(Protocol):
    """What the test reads of :class:`rodbench.inverse.held.ReactionFamily` (``tau = base +
    gain p``), named here so that the two modules do not import each other."""

    theta: np.ndarray
    kappa: np.ndarray
    s: np.ndarray
    b: np.ndarray
    base: np.ndarray
    gain: np.ndarray

    @property
    def dimension(self) -> int: ...

STARTS = (0.0, 1.0, 10.0)
"""Starts of the search: the zero reaction and the criterion's optimum scaled by these."""
CAP = 1e-6
"""``mu`` over the largest diagonal entry of ``K_0`` at which the search calls a member stable
and stops."""
REACH = 1e8
"""Largest reaction searched, over the larger of that diagonal entry and the optimum's."""
INSIDE = (0.02, 0.1, 0.5, 1.0, 2.0, 4.0)
"""Candidates of :func:`stable_candidates`: from where the segment from the optimum to the most
stable member found enters the stable set, these fractions of the rest of the way (beyond 1:
further along, more tension)."""


def reduced_hessian_parts(family: FamilyMoments, dl_over_lgb: float,
                          scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """``(K_0, K)``: ``Z^T H_L(p) Z = K_0 + sum_k p_k K[k]`` at the target (module docstring),
    over the free edge angles (``theta_1 .. theta_{N-2}``, less the held last edge where the far
    end is clamped)."""
    theta = family.theta
    m = family.kappa.size
    free = family.gain.shape[0] - (1 if family.dimension == 3 else 0)
    loads = scene.loads(m + 2, dl_over_lgb)
    cos_t, sin_t = np.cos(theta[1:]), np.sin(theta[1:])
    k = family.dimension

    def assembled(c: np.ndarray, diagonal: np.ndarray) -> np.ndarray:
        c_next = np.append(c[1:], 0.0)
        h = np.diag(c + c_next + diagonal) - np.diag(c[1:m], 1) - np.diag(c[1:m], -1)
        return h[:free, :free]

    constant = assembled(family.b * family.s**2 + 0.5 * family.base * family.kappa,
                         loads.horizontal[1:] * cos_t - loads.vertical[1:] * sin_t)
    reaction = (cos_t, sin_t) + ((np.zeros(m),) if k == 3 else ())
    parts = [assembled(0.5 * family.gain[:, j] * family.kappa, reaction[j]) for j in range(k)]
    a = np.vstack([-sin_t[:free], cos_t[:free]])
    z = np.linalg.svd(a)[2][2:].T  # an orthonormal basis of A's null space
    return z.T @ constant @ z, np.array([z.T @ part @ z for part in parts])


def least_eigenvalue(p: np.ndarray, parts: tuple[np.ndarray, np.ndarray]) -> float:
    """``mu(p)``, the least eigenvalue of ``Z^T H_L(p) Z``."""
    constant, gains = parts
    return float(np.linalg.eigvalsh(constant + np.tensordot(p, gains, 1))[0])


def most_stable_member(family: FamilyMoments, optimum: np.ndarray, dl_over_lgb: float,
                       scene: Scene) -> tuple[np.ndarray, float]:
    """A member of largest ``mu`` found, and ``mu`` over the largest diagonal entry of ``K_0``
    (positive: a stable member; not positive: none is, ``mu`` being concave).

    Nelder-Mead on ``min(mu, CAP scale)`` (flat once a member is stable by :data:`CAP`, so the
    search stops there rather than run to the unbounded tension that stiffens any rod) from
    the zero reaction and from ``optimum`` scaled by :data:`STARTS`.
    """
    parts = reduced_hessian_parts(family, dl_over_lgb, scene)
    scale = max(float(np.abs(np.diag(parts[0])).max()), 1e-300)
    cap = CAP * scale
    reach = REACH * max(scale, float(np.abs(optimum).max()))

    def capped(p: np.ndarray) -> float:
        if not np.all(np.isfinite(p)) or np.abs(p).max() > reach:
            return np.inf
        return -min(least_eigenvalue(p, parts), cap)

    best = np.zeros(family.dimension)
    value = -capped(best)
    for start in STARTS:
        if value >= cap:
            break
        x0 = start * np.asarray(optimum, dtype=float)
        width = max(1.0, float(np.abs(x0).max()))
        simplex = x0 + np.vstack([np.zeros(x0.size), width * np.eye(x0.size)])
        found = minimize(capped, x0, method="Nelder-Mead",
                         options={"xatol": 1e-9 * width, "fatol": 1e-12 * scale,
                                  "maxiter": 400 * x0.size, "initial_simplex": simplex})
        if np.isfinite(found.fun) and -found.fun > value:
            best, value = found.x, -float(found.fun)
    return best, value / scale


def stable_candidates(family: FamilyMoments, optimum: np.ndarray, dl_over_lgb: float,
                      scene: Scene) -> tuple[bool, list[np.ndarray]]:
    """Whether the family has a stable member (:func:`most_stable_member`), and members to try
    towards it: on the segment from ``optimum`` to that member, from where the segment enters
    the (convex) stable set (bisection on ``mu``), the fractions :data:`INSIDE` of the rest,
    those beyond the member kept only where stable too."""
    best, value = most_stable_member(family, optimum, dl_over_lgb, scene)
    if value <= 0.0:
        return False, []
    parts = reduced_hessian_parts(family, dl_over_lgb, scene)
    step = best - optimum
    low, high = 0.0, 1.0
    if least_eigenvalue(optimum, parts) > 0.0:
        high = 0.0
    for _ in range(40):
        if high - low <= 1e-6:
            break
        mid = 0.5 * (low + high)
        low, high = (low, mid) if least_eigenvalue(optimum + mid * step, parts) > 0.0 else (mid,
                                                                                            high)
    towards = (optimum + (high + f * (1.0 - high)) * step for f in INSIDE)
    return True, [p for p in towards if least_eigenvalue(p, parts) > 0.0]
