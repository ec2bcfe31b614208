"""The loading-branch certificate of docs/physics.md, section 7, for clamped-free scenes.

The argument of section 7 carries over to a scene (section 10) with its stiffness ``b_i`` and
its loads beyond each edge, ``V_j`` downward and ``H_j`` horizontal. For load fractions ``lam``
in ``[a, c]``:

1. Every equilibrium has ``tau_i = lam M_i``, ``M_i = -sum_{l >= i} (V_l cos(theta_l) + H_l
   sin(theta_l))``, and ``kappa_i - kappabar_i = tau_i / (b_i s_i)`` with ``s_i = 1 +
   kappa_i^2 / 4 >= 1``; bounds of every ``cos`` and ``sin`` bound each ``M_i``, hence each
   curvature change, each turning angle's change (the slope of ``2 atan(k / 2)`` lies in
   ``[1 / s_max, 1]``), each edge angle's deviation from the natural shape and again each
   ``cos`` and ``sin``. Passes of this tighten a box ``K``, convex in the edge angles, that holds
   every equilibrium at every ``lam`` in ``[a, c]``.
2. The Hessian is ``J^T diag(c) J + diag(lam (H_j cos(theta_j) - V_j sin(theta_j)))``; over ``K``
   ``c_i >= b_i c_lo_i`` and the diagonal term is at least ``min(a u_j, c u_j)`` with ``u_j`` the
   lower bound of ``H_j cos - V_j sin``. Positive LDL^T pivots of that tridiagonal lower bound
   make the energy strictly convex on ``K`` at every such load: at most one equilibrium, a
   strict minimum.
3. Intervals covering ``[0, 1]`` on which 1-2 hold prove that the branch from the natural shape
   reaches full load without a fold, so a full-load Newton's equilibrium is its end.

Cosine and sine ranges come from the natural shape's without a trigonometric call where the
deviation's interval holds 0 (:func:`trig_ranges`), else are exact over the interval;
rounding is not bounded, as in section 7.
"""

from __future__ import annotations

import math

from numba import njit

PASSES = 2
"""Passes of step 1 before the check on ``[0, 1]``."""
SPLIT = 0.8
"""Load fraction at which a failed ``[0, 1]`` check is split in two intervals."""
SPLIT_PASSES = (2, 4, 4)
"""Groups of further passes on ``[SPLIT, 1]``, each followed by a check."""
HOPELESS = 2.0 * math.pi
"""Width, radians, of the free end's edge-angle bound beyond which no check is tried."""
BOX_ROWS = 8
"""Rows of a box: curvature change bounds, edge-angle deviation bounds, cosine bounds and sine
bounds, each ``N - 2`` entries."""


@njit(cache=True, inline="always")
def cos_range(lo, hi):
    """``(min, max)`` of ``cos`` over ``[lo, hi]``: the endpoints' values, and -1 or 1 where
    the interval holds an odd or even multiple of pi."""
    if not (hi - lo < 2.0 * math.pi):  # also for infinite bounds
        return -1.0, 1.0
    c_lo, c_hi = math.cos(lo), math.cos(hi)
    low, high = min(c_lo, c_hi), max(c_lo, c_hi)
    if math.ceil(lo / (2.0 * math.pi)) <= math.floor(hi / (2.0 * math.pi)):
        high = 1.0
    if math.ceil((lo - math.pi) / (2.0 * math.pi)) <= math.floor((hi - math.pi) / (2.0 * math.pi)):
        low = -1.0
    return low, high


@njit(cache=True, inline="always")
def product_range(f, lo, hi):
    """``(min, max)`` of ``f x`` for ``x`` in ``[lo, hi]``."""
    return min(f * lo, f * hi), max(f * lo, f * hi)


@njit(cache=True, inline="always")
def trig_ranges(c, s, theta, d_lo, d_hi):
    """Bounds of ``cos(theta + d)`` and ``sin(theta + d)`` for ``d`` in ``[d_lo, d_hi]``, with
    ``c, s = cos(theta), sin(theta)``: ``(cos_lo, cos_hi, sin_lo, sin_hi)``.

    Where the interval holds 0 and lies in ``[-pi, pi]`` (the common case), without a
    trigonometric call: ``cos(theta + d) = c - s sin(d) - c (1 - cos(d))`` and ``sin(theta + d)
    = s + c sin(d) - s (1 - cos(d))``, with ``sin(d)`` between ``max(d_lo, -1)`` and
    ``min(d_hi, 1)`` and ``1 - cos(d)`` between 0 and ``min(max(d_lo^2, d_hi^2) / 2, 2)``.
    Elsewhere the exact ranges of :func:`cos_range`.
    """
    if -math.pi <= d_lo <= 0.0 <= d_hi <= math.pi:
        sn_lo, sn_hi = max(d_lo, -1.0), min(d_hi, 1.0)
        vs = min(0.5 * max(d_lo * d_lo, d_hi * d_hi), 2.0)
        ss_lo, ss_hi = product_range(s, sn_lo, sn_hi)
        cs_lo, cs_hi = product_range(c, sn_lo, sn_hi)
        return (max(c - ss_hi - max(c, 0.0) * vs, -1.0), min(c - ss_lo - min(c, 0.0) * vs, 1.0),
                max(s + cs_lo - max(s, 0.0) * vs, -1.0), min(s + cs_hi - min(s, 0.0) * vs, 1.0))
    c_lo, c_hi = cos_range(theta + d_lo, theta + d_hi)
    s_lo, s_hi = cos_range(theta + d_lo - 0.5 * math.pi, theta + d_hi - 0.5 * math.pi)
    return c_lo, c_hi, s_lo, s_hi


@njit(cache=True)
def reset_box(box):
    """The box of no knowledge: every bound infinite, every cosine and sine in ``[-1, 1]``."""
    box[0:4:2] = -math.inf
    box[1:4:2] = math.inf
    box[4:8:2] = -1.0
    box[5:8:2] = 1.0


@njit(cache=True, inline="always")
def slope_floor(kbar, k_lo, k_hi):
    """A lower bound of ``1 / s_max`` over the curvatures ``kbar``, ``k_lo`` .. ``k_hi``:
    ``1 / (1 + x) >= 1 - x``, floored at 0 (0 for infinite bounds)."""
    k2 = max(kbar * kbar, k_lo * k_lo, k_hi * k_hi)
    return max(0.0, 1.0 - 0.25 * k2)


@njit(cache=True)
def tighten_box(theta_n, cos_n, sin_n, kappabar, b, v, h, lam_lo, lam_hi, box):
    """One pass of step 1 on ``lam in [lam_lo, lam_hi]`` (module docstring), intersecting
    ``box`` with the new bounds; ``theta_n`` are the natural shape's free edge angles,
    ``cos_n``, ``sin_n`` their cosines and sines."""
    m = kappabar.size
    dk_lo, dk_hi, d_lo, d_hi = box[0], box[1], box[2], box[3]
    cos_lo, cos_hi, sin_lo, sin_hi = box[4], box[5], box[6], box[7]
    sum_lo = 0.0
    sum_hi = 0.0
    for i in range(m - 1, -1, -1):
        vc_lo, vc_hi = product_range(v[i + 1], cos_lo[i], cos_hi[i])
        hs_lo, hs_hi = product_range(h[i + 1], sin_lo[i], sin_hi[i])
        sum_lo += vc_lo + hs_lo
        sum_hi += vc_hi + hs_hi
        m_lo = -sum_hi / b[i]
        m_hi = -sum_lo / b[i]
        kbar = kappabar[i]
        floor = lam_lo * slope_floor(kbar, kbar + dk_lo[i], kbar + dk_hi[i])
        dk_lo[i] = max(dk_lo[i], min(lam_hi * m_lo, floor * m_lo))
        dk_hi[i] = min(dk_hi[i], max(lam_hi * m_hi, floor * m_hi))
    lo = 0.0
    hi = 0.0
    for i in range(m):
        kbar = kappabar[i]
        floor = slope_floor(kbar, kbar + dk_lo[i], kbar + dk_hi[i])
        lo += min(dk_lo[i], dk_lo[i] * floor)
        hi += max(dk_hi[i], dk_hi[i] * floor)
        d_lo[i] = max(d_lo[i], lo)
        d_hi[i] = min(d_hi[i], hi)
        c_lo, c_hi, s_lo, s_hi = trig_ranges(cos_n[i], sin_n[i], theta_n[i], d_lo[i], d_hi[i])
        cos_lo[i], cos_hi[i] = max(cos_lo[i], c_lo), min(cos_hi[i], c_hi)
        sin_lo[i], sin_hi[i] = max(sin_lo[i], s_lo), min(sin_hi[i], s_hi)


@njit(cache=True, inline="always")
def stiffness_floor(kbar, k_lo, k_hi):
    """Lower bound of ``c / b = (1 + k^2/4)(1 + 3 k^2/4 - kbar k / 2)`` over ``[k_lo, k_hi]``:
    the quadratic factor's least value (at ``kbar / 3`` or an end) times the factor
    ``1 + k^2 / 4`` nearest or furthest from 0, as the sign of that value asks."""
    q_lo = min(1.0 + k_lo * (0.75 * k_lo - 0.5 * kbar), 1.0 + k_hi * (0.75 * k_hi - 0.5 * kbar))
    if k_lo <= kbar / 3.0 <= k_hi:
        q_lo = 1.0 - kbar * kbar / 12.0
    near = 0.0 if k_lo <= 0.0 <= k_hi else min(abs(k_lo), abs(k_hi))
    far = max(abs(k_lo), abs(k_hi))
    return (1.0 + 0.25 * (near * near if q_lo >= 0.0 else far * far)) * q_lo


@njit(cache=True)
def box_pivot(kappabar, b, v, h, lam_lo, lam_hi, box):
    """Step 2: the smallest LDL^T pivot of the Hessian's lower bound over ``box``, relative
    to its largest diagonal entry; positive where the energy is strictly convex there."""
    m = kappabar.size
    dk_lo, dk_hi = box[0], box[1]
    cos_lo, cos_hi, sin_lo, sin_hi = box[4], box[5], box[6], box[7]
    smallest = math.inf
    dmax = 1e-300
    prev = 1.0
    c_next = b[0] * stiffness_floor(kappabar[0], kappabar[0] + dk_lo[0], kappabar[0] + dk_hi[0])
    for j in range(m):
        c_j = c_next
        c_next = 0.0
        if j + 1 < m:
            kbar = kappabar[j + 1]
            c_next = b[j + 1] * stiffness_floor(kbar, kbar + dk_lo[j + 1], kbar + dk_hi[j + 1])
        hc_lo, _ = product_range(h[j + 1], cos_lo[j], cos_hi[j])
        vs_lo, _ = product_range(-v[j + 1], sin_lo[j], sin_hi[j])
        u = hc_lo + vs_lo
        p = c_j + c_next + min(lam_lo * u, lam_hi * u)
        dmax = max(dmax, abs(p))
        if j > 0:
            p -= c_j * c_j / prev
        smallest = min(smallest, p)
        if p <= 0.0:
            break
        prev = p
    return smallest / dmax


@njit(cache=True)
def interval_certificate(theta_n, cos_n, sin_n, kappabar, b, v, h, lam_lo, lam_hi, passes,
                         box):
    """:func:`box_pivot` after ``passes`` passes of :func:`tighten_box` on ``[lam_lo,
    lam_hi]``; ``-inf`` without the check where the free end's bound is hopeless."""
    for _ in range(passes):
        tighten_box(theta_n, cos_n, sin_n, kappabar, b, v, h, lam_lo, lam_hi, box)
    m = kappabar.size
    if not (box[3, m - 1] - box[2, m - 1] <= HOPELESS):
        return -math.inf
    return box_pivot(kappabar, b, v, h, lam_lo, lam_hi, box)


@njit(cache=True)
def branch_certificate(theta_n, cos_n, sin_n, kappabar, b, v, h, box, high):
    """Steps 1-3 on ``[0, 1]`` (module docstring): positive where they hold.

    ``box``, ``high``: work arrays of :data:`BOX_ROWS` rows of ``N - 2`` entries. First
    ``[0, 1]`` after :data:`PASSES` passes; where that fails (and is not hopeless), the smaller
    of the checks on ``[SPLIT, 1]`` (after each group of :data:`SPLIT_PASSES` further passes
    from the ``[0, 1]`` box, until one holds) and on ``[0, SPLIT]``.
    """
    rod = (theta_n, cos_n, sin_n, kappabar, b, v, h)
    reset_box(box)
    value = interval_certificate(*rod, 0.0, 1.0, PASSES, box)
    if value > 0.0 or value == -math.inf:
        return value
    high[:] = box
    for passes in SPLIT_PASSES:
        value = interval_certificate(*rod, SPLIT, 1.0, passes, high)
        if value > 0.0 or value == -math.inf:
            break
    if value <= 0.0:
        return value
    lower = interval_certificate(*rod, 0.0, SPLIT, 0, box)
    if lower <= 0.0:
        lower = interval_certificate(*rod, 0.0, SPLIT, PASSES, box)
    return min(lower, value)
