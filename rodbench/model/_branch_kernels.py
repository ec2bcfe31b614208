"""Numba kernel of the loading-branch certificate of the inextensible static solver.

The certificate proves, for one natural shape and load, that the energy of
:mod:`rodbench.model._inextensible_kernels` (docs/physics.md, sections 3 and 10: stiffness
``b_i``, loads ``V_j`` downward and ``H_j`` horizontal beyond each edge, times ``scale``, the
default scene's ``gamma``) has one equilibrium at every load fraction ``lam`` in ``[0, 1]``
and that it is a strict minimum there. The full-load equilibrium is then the end of the
slowly-loaded branch, whichever way a solver finds it, and the branch has no fold. The
argument, by interval bounds, for the load fractions of an interval ``[a, b]``:

1. Every equilibrium at load ``lam`` satisfies ``tau_i = lam M_i``, ``M_i = -scale
   sum_{l >= i} (V_l cos(theta_l) + H_l sin(theta_l))`` (docs/physics.md, sections 4 and 10),
   and ``kappa_i - kappabar_i = tau_i / (b_i s_i)`` with ``s_i = 1 + kappa_i^2 / 4 >= 1``. So
   ``kappa_i - kappabar_i`` lies between ``lam M_i / s_max`` and ``lam M_i`` (``s_max`` the
   largest ``s_i`` over the curvature interval), with ``lam`` in ``[a, b]``; the turning
   angle ``2 atan(kappa / 2)`` moves by the curvature change times a factor in ``[1 / s_max,
   1]`` (its derivative, ``s_max`` here also over ``kappabar_i``). Starting from ``cos in [-1,
   1]``, this bounds
   every curvature and (summed from the clamp) every edge angle's deviation from the natural
   shape, hence every ``cos(theta_l)`` and ``sin(theta_l)`` (:func:`trig_bounds`); each pass
   (:func:`tighten_box`) intersects the bounds with the new ones. The set ``K`` of edge
   angles within them (a box in the curvatures, i.e. in the turning angles, intersected with
   a box in the edge angles) holds every equilibrium at every ``lam in [a, b]``, and it is
   convex in the edge angles, the turning angles being linear in them. A box for ``[0, 1]``
   holds them for every sub-interval too, so it is a valid start of a sub-interval's passes.
2. The Hessian is ``J^T diag(c) J + diag(lam scale (H_j cos(theta_j) - V_j sin(theta_j)))``
   with ``J`` the difference operator and ``c_i = b_i s_i (s_i + (kappa_i - kappabar_i) kappa_i
   / 2)``. Over ``K``, ``c_i >= b_i c_lo_i`` (bounds of the two factors of ``c_i / b_i``, a
   quadratic and ``s_i``, over the curvature interval) and the diagonal term is at least
   ``scale min(a u_j, b u_j)``, ``u_j`` the least value of ``H_j cos(theta_j) - V_j
   sin(theta_j)`` on ``K``. If the tridiagonal lower bound ``A`` is positive definite (one LDL^T,
   :func:`box_pivot`), every Hessian on ``K`` at every ``lam in [a, b]`` is: the energy is
   strictly convex on ``K``, so it has at most one equilibrium there, hence at most one at
   all, and that one is a strict minimum.
3. Where steps 1-2 hold on intervals covering ``[0, 1]``, the equilibrium is unique and a
   strict minimum at every load. The branch from the natural shape (the equilibrium at
   ``lam = 0``) continues while the Hessian is positive definite (implicit function theorem),
   so it reaches ``lam = 1`` without a fold, and any equilibrium found at full load is its end.

:func:`branch_certificate` takes ``[0, 1]`` whole after :data:`PASSES` passes; where that
fails it splits the load at :data:`SPLIT` and tightens the high-load box further (that box
excludes the natural shape, so a rod that droops away from an upward natural shape is bounded
by its drooped box there, and its destabilising sines are smaller). Every bound holds for
any interval, one-sided or wider than ``pi`` (:func:`trig_bounds`); floating-point rounding is
not bounded (the certificates that hold on stiff rods are relative pivots of 1e-5 and more,
far above it). The certificate is sufficient,
not necessary: it holds for stiff rods (a straight horizontal cantilever up to L/L_gb = 2.9 at
N = 31 to 1001, not at 3.0; every random smooth shape of the benchmark cantilever in ``bench
branch``) and fails for soft ones, whose branch is then followed by continuation. Where the
first check holds it costs less than one Newton iteration.
"""

from __future__ import annotations

import math

from numba import njit, types
from numba.extending import overload


def stiffness_times(b, i, x):
    """``b_i x``; ``x`` where ``b`` is None (the uniform stiffness of the default scene)."""
    return x if b is None else b[i] * x


def over_stiffness(b, i, x):
    """``x / b_i``; ``x`` where ``b`` is None."""
    return x if b is None else x / b[i]


def pull(h, i, x):
    """``h_i x``, a horizontal load's term; ``-0.0`` where ``h`` is None (no horizontal
    load): a sum it is added to keeps every bit, and Numba drops the addition."""
    return -0.0 if h is None else h[i] * x


def pull_range(h, i, lo, hi):
    """``(min, max)`` of ``h_i x`` for ``x`` in ``[lo, hi]``; ``(-0.0, -0.0)`` where ``h`` is
    None."""
    return (-0.0, -0.0) if h is None else product_range(h[i], lo, hi)


@overload(stiffness_times)
def _stiffness_times(b, i, x):
    if isinstance(b, types.NoneType):
        return lambda b, i, x: x
    return lambda b, i, x: b[i] * x


@overload(over_stiffness)
def _over_stiffness(b, i, x):
    if isinstance(b, types.NoneType):
        return lambda b, i, x: x
    return lambda b, i, x: x / b[i]


@overload(pull)
def _pull(h, i, x):
    if isinstance(h, types.NoneType):
        return lambda h, i, x: -0.0
    return lambda h, i, x: h[i] * x


@overload(pull_range)
def _pull_range(h, i, lo, hi):
    if isinstance(h, types.NoneType):
        return lambda h, i, lo, hi: (-0.0, -0.0)
    return lambda h, i, lo, hi: (min(h[i] * lo, h[i] * hi), max(h[i] * lo, h[i] * hi))


PASSES = 2
"""Passes of the box tightening of step 1 before the first check on ``[0, 1]``."""
SPLIT = 0.8
"""Load fraction at which a failed ``[0, 1]`` certificate is split in two intervals."""
SPLIT_PASSES = (2, 4, 4)
"""Groups of further passes on ``[SPLIT, 1]``, each followed by a check."""
HOPELESS = 2.0 * math.pi
"""Width, radians, of the free end's edge-angle bound beyond which no check is tried: the
box then leaves every cosine free there."""
BOX_ROWS = 8
"""Rows of a box: curvature change bounds, edge-angle deviation bounds, cosine bounds and sine
bounds, each ``N - 2`` entries."""


@njit(cache=True, inline="always")
def sine_bounds(d_lo, d_hi):
    """Bounds of ``sin(d)`` for ``d in [d_lo, d_hi]``, with no trigonometric call.

    On ``[-pi, pi]`` the sine has the sign of ``d`` and ``|sin d| <= min(|d|, 1)``; on
    ``[0, pi/2]`` it is increasing with ``sin d >= d - d^3 / 6`` (odd: the mirror image
    below 0). Beyond ``[-pi, pi]``: ``[-1, 1]``.
    """
    if d_lo < -math.pi or d_hi > math.pi:
        return -1.0, 1.0
    if d_lo <= 0.0:
        lo = max(d_lo, -1.0)
    elif d_hi <= 0.5 * math.pi:
        lo = d_lo - d_lo * d_lo * d_lo / 6.0
    else:
        lo = 0.0
    if d_hi >= 0.0:
        hi = min(d_hi, 1.0)
    elif d_lo >= -0.5 * math.pi:
        hi = d_hi - d_hi * d_hi * d_hi / 6.0
    else:
        hi = 0.0
    return lo, hi


@njit(cache=True, inline="always")
def versine_bounds(d_lo, d_hi):
    """Bounds of ``1 - cos(d)`` for ``d in [d_lo, d_hi]``, with no trigonometric call.

    ``x^2 / 2 - x^4 / 24 <= 1 - cos x <= min(x^2 / 2, 2)``, increasing in ``|x|`` on
    ``[0, pi]``: the lower bound is 0 where the interval holds 0 or leaves ``[-pi, pi]``.
    """
    hi = min(0.5 * max(d_lo * d_lo, d_hi * d_hi), 2.0)
    if d_lo <= 0.0 <= d_hi or d_lo < -math.pi or d_hi > math.pi:
        return 0.0, hi
    x2 = min(d_lo * d_lo, d_hi * d_hi)
    return max(0.5 * x2 - x2 * x2 / 24.0, 0.0), hi


@njit(cache=True, inline="always")
def trig_bounds(c, s, d_lo, d_hi):
    """Bounds of ``cos(t + d)`` and ``sin(t + d)`` for ``d in [d_lo, d_hi]``.

    ``c, s = cos(t), sin(t)``. From ``cos(t + d) = c - s sin(d) - c (1 - cos d)`` and
    ``sin(t + d) = s + c sin(d) - s (1 - cos d)``, each term bounded over its interval
    (:func:`sine_bounds`, :func:`versine_bounds`): no trigonometric call.
    Returns ``(cos_lo, cos_hi, sin_lo, sin_hi)``, clipped to ``[-1, 1]``.
    """
    if -math.pi <= d_lo <= 0.0 <= d_hi <= math.pi:  # the common case, in fewer operations
        sn_lo = max(d_lo, -1.0)
        sn_hi = min(d_hi, 1.0)
        vs_hi = min(0.5 * max(d_lo * d_lo, d_hi * d_hi), 2.0)
        cos_lo = c - max(s * sn_lo, s * sn_hi) - max(c, 0.0) * vs_hi
        cos_hi = c - min(s * sn_lo, s * sn_hi) - min(c, 0.0) * vs_hi
        sin_lo = s + min(c * sn_lo, c * sn_hi) - max(s, 0.0) * vs_hi
        sin_hi = s + max(c * sn_lo, c * sn_hi) - min(s, 0.0) * vs_hi
    else:
        sn_lo, sn_hi = sine_bounds(d_lo, d_hi)
        vs_lo, vs_hi = versine_bounds(d_lo, d_hi)
        cos_lo = c - max(s * sn_lo, s * sn_hi) - max(c * vs_lo, c * vs_hi)
        cos_hi = c - min(s * sn_lo, s * sn_hi) - min(c * vs_lo, c * vs_hi)
        sin_lo = s + min(c * sn_lo, c * sn_hi) - max(s * vs_lo, s * vs_hi)
        sin_hi = s + max(c * sn_lo, c * sn_hi) - min(s * vs_lo, s * vs_hi)
    return max(cos_lo, -1.0), min(cos_hi, 1.0), max(sin_lo, -1.0), min(sin_hi, 1.0)


@njit(cache=True)
def reset_box(box):
    """The box of no knowledge: every bound infinite, every cosine and sine in ``[-1, 1]``."""
    box[0:4:2] = -math.inf
    box[1:4:2] = math.inf
    box[4:8:2] = -1.0
    box[5:8:2] = 1.0


@njit(cache=True, inline="always")
def slope_floor(kbar, k_lo, k_hi):
    """A lower bound of ``1 / s_max``, ``s_max = 1 + k^2 / 4`` largest over ``kbar``, ``k_lo``
    and ``k_hi``: ``1 / (1 + x) >= 1 - x``, floored at 0 (no division)."""
    k2 = max(kbar * kbar, k_lo * k_lo, k_hi * k_hi)
    return max(0.0, 1.0 - 0.25 * k2)


@njit(cache=True, inline="always")
def product_range(f, lo, hi):
    """``(min, max)`` of ``f x`` for ``x`` in ``[lo, hi]``."""
    return min(f * lo, f * hi), max(f * lo, f * hi)


@njit(cache=True)
def tighten_box(cos_n, sin_n, kappabar, b, v, h, scale, lam_lo, lam_hi, box):
    """One pass of step 1 on ``lam in [lam_lo, lam_hi]``: intersects ``box`` with new bounds.

    ``cos_n``, ``sin_n`` are the cosines and sines of the natural shape's free edge angles;
    ``b``, ``v``, ``h`` and ``scale`` the stiffness and loads of
    :mod:`rodbench.model._inextensible_kernels` (``b`` and ``h`` arrays, or None).
    ``box`` rows (:data:`BOX_ROWS`): bounds of the curvature change ``kappa_i - kappabar_i``
    per turning angle, of ``theta_j - thetabar_j`` per free edge, of ``cos(theta_j)`` and of
    ``sin(theta_j)``; they must hold every equilibrium at these loads
    (:func:`reset_box`, or a box of a wider load interval). The factors ``1 / s_max`` are
    needed only where a bound excludes 0, which ``lam_lo = 0`` never does.
    """
    m = cos_n.size
    dk_lo, dk_hi, d_lo, d_hi = box[0], box[1], box[2], box[3]
    cos_lo, cos_hi, sin_lo, sin_hi = box[4], box[5], box[6], box[7]
    sum_lo = 0.0
    sum_hi = 0.0
    for i in range(m - 1, -1, -1):
        vc_lo, vc_hi = product_range(v[i + 1], cos_lo[i], cos_hi[i])
        hs_lo, hs_hi = pull_range(h, i + 1, sin_lo[i], sin_hi[i])
        sum_lo += vc_lo + hs_lo
        sum_hi += vc_hi + hs_hi
        m_lo = over_stiffness(b, i, -scale * sum_hi)
        m_hi = over_stiffness(b, i, -scale * sum_lo)
        low = 0.0
        high = 0.0
        if lam_lo > 0.0:
            kbar = kappabar[i]
            floor = lam_lo * slope_floor(kbar, kbar + dk_lo[i], kbar + dk_hi[i])
            low = m_lo * floor
            high = m_hi * floor
        dk_lo[i] = max(dk_lo[i], min(lam_hi * m_lo, low))
        dk_hi[i] = min(dk_hi[i], max(lam_hi * m_hi, high))
    lo = 0.0
    hi = 0.0
    for i in range(m):
        if dk_lo[i] > 0.0 or dk_hi[i] < 0.0:
            kbar = kappabar[i]
            floor = slope_floor(kbar, kbar + dk_lo[i], kbar + dk_hi[i])
            lo += min(dk_lo[i], dk_lo[i] * floor)
            hi += max(dk_hi[i], dk_hi[i] * floor)
        else:
            lo += dk_lo[i]
            hi += dk_hi[i]
        d_lo[i] = max(d_lo[i], lo)
        d_hi[i] = min(d_hi[i], hi)
        cos_lo[i], cos_hi[i], sin_lo[i], sin_hi[i] = trig_bounds(cos_n[i], sin_n[i], d_lo[i],
                                                                 d_hi[i])


@njit(cache=True, inline="always")
def stiffness_floor(kbar, k_lo, k_hi):
    """Lower bound of ``c / b = (1 + k^2/4)(1 + 3 k^2/4 - kbar k / 2)`` over ``k in [k_lo,
    k_hi]``.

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
def box_pivot(kappabar, b, v, h, scale, lam_lo, lam_hi, box):
    """Step 2: smallest LDL^T pivot of the bound matrix ``A`` over its largest diagonal.

    ``box`` as left by :func:`tighten_box` on ``[lam_lo, lam_hi]``. Positive: the energy is
    strictly convex on the box at every load fraction of the interval.
    """
    m = kappabar.size
    dk_lo, dk_hi = box[0], box[1]
    cos_lo, cos_hi, sin_lo, sin_hi = box[4], box[5], box[6], box[7]
    smallest = math.inf
    dmax = 1e-300
    prev = 1.0
    kbar = kappabar[0]
    c_next = stiffness_times(b, 0, stiffness_floor(kbar, kbar + dk_lo[0], kbar + dk_hi[0]))
    for j in range(m):
        c_j = c_next
        c_next = 0.0
        if j + 1 < m:
            kbar = kappabar[j + 1]
            c_next = stiffness_times(b, j + 1, stiffness_floor(kbar, kbar + dk_lo[j + 1],
                                                               kbar + dk_hi[j + 1]))
        hc_lo, _ = pull_range(h, j + 1, cos_lo[j], cos_hi[j])
        _, vs_hi = product_range(v[j + 1], sin_lo[j], sin_hi[j])
        u = hc_lo - vs_hi  # the least H_j cos - V_j sin on the box
        p = c_j + c_next + scale * min(lam_lo * u, lam_hi * u)
        dmax = max(dmax, abs(p))
        if j > 0:
            p -= c_j * c_j / prev
        smallest = min(smallest, p)
        if p <= 0.0:
            break
        prev = p
    return smallest / dmax


@njit(cache=True)
def interval_certificate(cos_n, sin_n, kappabar, b, v, h, scale, lam_lo, lam_hi, passes, box):
    """:func:`box_pivot` after ``passes`` passes of :func:`tighten_box` on ``[lam_lo, lam_hi]``.

    ``box`` holds every equilibrium at these loads on entry. Returns ``-inf`` without the
    check where the free end's bound is wider than :data:`HOPELESS`.
    """
    for _ in range(passes):
        tighten_box(cos_n, sin_n, kappabar, b, v, h, scale, lam_lo, lam_hi, box)
    m = kappabar.size
    if not (box[3, m - 1] - box[2, m - 1] <= HOPELESS):  # also for NaN bounds
        return -math.inf
    return box_pivot(kappabar, b, v, h, scale, lam_lo, lam_hi, box)


@njit(cache=True)
def branch_certificate(kappabar, cos_n, sin_n, b, v, h, scale, scratch):
    """The certificate of steps 1-3 on ``[0, 1]``: positive where it holds.

    ``cos_n``, ``sin_n``: cosines and sines of the natural shape's free edge angles;
    ``scratch``: a work array of at least ``2 BOX_ROWS`` rows of ``N - 2`` entries. First
    steps 1-2 on ``[0, 1]`` after :data:`PASSES` passes; where that is not positive (and the
    box is not hopeless), the smaller of the certificates on ``[SPLIT, 1]``, checked after
    each group of :data:`SPLIT_PASSES` further passes from the ``[0, 1]`` box until one holds,
    and on ``[0, SPLIT]``, checked on the ``[0, 1]`` box itself, then after :data:`PASSES`
    passes. Positive: the equilibrium is unique at every load fraction in ``[0, 1]`` and the
    slowly-loaded branch has no fold (module docstring). Not positive: nothing is proved.
    """
    m = kappabar.size
    box, high = scratch[:BOX_ROWS, :m], scratch[BOX_ROWS : 2 * BOX_ROWS, :m]
    rod = (cos_n, sin_n, kappabar, b, v, h, scale)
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
