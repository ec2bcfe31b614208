"""Numba kernel of the loading-branch certificate of the inextensible static solver.

The certificate proves, for one natural shape and load, that the energy of physics notes
section 3 has one equilibrium at every load fraction ``lam`` in ``[0, 1]`` and that it is a
strict minimum there. The full-load equilibrium is then the end of the slowly-loaded branch,
whichever way a solver finds it, and the branch has no fold. The argument, by interval bounds:

1. Every equilibrium at load ``lam`` satisfies ``tau_i = -lam gamma sum_{l >= i} W_l
   cos(theta_l)`` (physics notes section 4) and ``kappa_i - kappabar_i = tau_i / s_i`` with
   ``s_i = 1 + kappa_i^2 / 4 >= 1``, so ``kappa_i - kappabar_i`` lies between 0 and ``tau_i``,
   and the turning angle moves from its natural value by at most as much, with the same
   sign. Starting from ``cos in [-1, 1]``, this bounds every curvature and (summed from the
   clamp) every edge angle's deviation from the natural shape, hence every ``cos(theta_l)``
   (:func:`trig_bounds`); :data:`PASSES` passes tighten the bounds. The set ``K`` of edge
   angles within them (a box in the curvatures, i.e. in the turning angles, intersected with
   a box in the edge angles) holds every equilibrium at every ``lam <= 1``, and it is convex
   in the edge angles, the turning angles being linear in them.
2. The Hessian is ``J^T diag(c) J + diag(-lam gamma W_j sin(theta_j))`` with ``J`` the
   difference operator and ``c_i = s_i (s_i + (kappa_i - kappabar_i) kappa_i / 2)``. Over ``K``,
   ``c_i >= c_lo_i`` (bounds of the two factors of ``c_i``, a quadratic and ``s_i``, over the
   curvature interval) and ``-lam gamma W_j sin(theta_j) >= -gamma W_j max(0, max_K sin)``.
   If the tridiagonal ``A = J^T diag(c_lo) J - diag(gamma W max(0, max_K sin))`` is positive
   definite (one LDL^T), every Hessian on ``K`` at every ``lam`` is: the energy is strictly
   convex on ``K``, so it has at most one equilibrium there, hence at most one at all. The
   branch from the natural shape (the equilibrium at ``lam = 0``) continues while the Hessian
   is positive definite (implicit function theorem), cannot leave ``K``, and so reaches
   ``lam = 1`` without a fold; any equilibrium found at full load is its end.

The certificate is sufficient, not necessary: it holds for stiff rods (a straight horizontal
cantilever up to L/L_gb = 2.8 at N = 31 to 1001, not at 3.0) and fails for soft ones, whose
branch is then followed by continuation. It costs less than one Newton iteration.
"""

from __future__ import annotations

import math

from numba import njit

PASSES = 2
"""Passes of the box tightening of step 1."""


@njit(cache=True, inline="always")
def trig_bounds(c, s, d_lo, d_hi):
    """Bounds of ``cos(t + d)`` and the upper bound of ``sin(t + d)`` for ``d in [d_lo, d_hi]``.

    ``c, s = cos(t), sin(t)``. From ``cos(t + d) = c - s sin(d) - c (1 - cos d)``,
    ``sin(t + d) = s + c sin(d) - s (1 - cos d)``, ``sin(d)`` between ``d_lo`` and ``d_hi``
    (``|sin d| <= |d|``, same sign) and ``0 <= 1 - cos d <= d^2 / 2``: no trigonometric call.
    Returns ``(cos_lo, cos_hi, sin_hi)``, clipped to ``[-1, 1]``.
    """
    half_sq = 0.5 * max(d_lo * d_lo, d_hi * d_hi)
    cos_lo = c - max(s * d_lo, s * d_hi) - max(c, 0.0) * half_sq
    cos_hi = c - min(s * d_lo, s * d_hi) - min(c, 0.0) * half_sq
    sin_hi = s + max(c * d_lo, c * d_hi) - min(s, 0.0) * half_sq
    return max(cos_lo, -1.0), min(cos_hi, 1.0), min(sin_hi, 1.0)


@njit(cache=True)
def equilibrium_box(cos_n, sin_n, gamma, w, dk_lo, dk_hi, d_lo, d_hi, cos_lo, cos_hi):
    """Step 1: the box holding every equilibrium at every load fraction ``lam <= 1``.

    ``cos_n``, ``sin_n`` are the cosines and sines of the natural shape's free edge angles,
    ``w`` is ``W_j`` per edge (:func:`rodbench.model._inextensible_kernels.weights_beyond`).
    Writes the bounds of the curvature change ``kappa_i - kappabar_i`` per turning angle
    (``dk_lo``, ``dk_hi``) and of ``theta_j - thetabar_j`` per free edge (``d_lo``, ``d_hi``);
    ``cos_lo``, ``cos_hi`` are work arrays.
    A turning angle changes by at most its curvature change, with the same sign
    (``2 atan(k / 2)`` is increasing and 1-Lipschitz).
    """
    m = cos_n.size
    cos_lo[:] = -1.0
    cos_hi[:] = 1.0
    d_lo[:] = -math.inf
    d_hi[:] = math.inf
    for _ in range(PASSES):
        sum_lo = 0.0
        sum_hi = 0.0
        for i in range(m - 1, -1, -1):
            sum_lo += w[i + 1] * cos_lo[i]
            sum_hi += w[i + 1] * cos_hi[i]
            dk_lo[i] = min(0.0, -gamma * sum_hi)
            dk_hi[i] = max(0.0, -gamma * sum_lo)
        lo = 0.0
        hi = 0.0
        for i in range(m):
            lo += dk_lo[i]
            hi += dk_hi[i]
            d_lo[i] = max(d_lo[i], lo)
            d_hi[i] = min(d_hi[i], hi)
            cos_lo[i], cos_hi[i], _ = trig_bounds(cos_n[i], sin_n[i], d_lo[i], d_hi[i])


@njit(cache=True, inline="always")
def bending_stiffness_bound(kbar, k_lo, k_hi):
    """Lower bound of ``c = (1 + k^2/4)(1 + 3 k^2/4 - kbar k / 2)`` over ``k in [k_lo, k_hi]``.

    The quadratic factor has its minimum ``1 - kbar^2 / 12`` at ``k = kbar / 3``; ``s = 1 +
    k^2/4`` lies between its values at the point of the interval nearest to and furthest
    from 0. The product of the bounds bounds the product.
    """
    q_lo = min(1.0 + k_lo * (0.75 * k_lo - 0.5 * kbar), 1.0 + k_hi * (0.75 * k_hi - 0.5 * kbar))
    if k_lo <= kbar / 3.0 <= k_hi:
        q_lo = 1.0 - kbar * kbar / 12.0
    near = 0.0 if k_lo <= 0.0 <= k_hi else min(abs(k_lo), abs(k_hi))
    far = max(abs(k_lo), abs(k_hi))
    s = 1.0 + 0.25 * (near * near if q_lo >= 0.0 else far * far)
    return s * q_lo


@njit(cache=True)
def branch_certificate(kappabar, cos_n, sin_n, gamma, w, scratch):
    """Smallest LDL^T pivot of the bound matrix ``A`` of step 2, over its largest diagonal.

    ``cos_n``, ``sin_n``: cosines and sines of the natural shape's free edge angles;
    ``scratch``: a work array of at least 7 rows of ``N - 1`` entries. Positive:
    the equilibrium is unique at every load fraction in ``[0, 1]`` and the slowly-loaded
    branch has no fold (module docstring). Not positive: nothing is proved.
    """
    m = kappabar.size
    dk_lo, dk_hi, d_lo, d_hi = scratch[0, :m], scratch[1, :m], scratch[2, :m], scratch[3, :m]
    equilibrium_box(cos_n, sin_n, gamma, w, dk_lo, dk_hi, d_lo, d_hi, scratch[4, :m],
                    scratch[5, :m])
    c_lo = scratch[6, : m + 1]
    c_lo[m] = 0.0
    for i in range(m):
        c_lo[i] = bending_stiffness_bound(
            kappabar[i], kappabar[i] + dk_lo[i], kappabar[i] + dk_hi[i]
        )
    smallest = math.inf
    dmax = 1e-300
    prev = 1.0
    for j in range(m):
        _, _, sin_hi = trig_bounds(cos_n[j], sin_n[j], d_lo[j], d_hi[j])
        p = c_lo[j] + c_lo[j + 1] - gamma * w[j + 1] * max(0.0, sin_hi)
        dmax = max(dmax, abs(p))
        if j > 0:
            p -= c_lo[j] * c_lo[j] / prev
        smallest = min(smallest, p)
        if p <= 0.0:
            break
        prev = p
    return smallest / dmax
