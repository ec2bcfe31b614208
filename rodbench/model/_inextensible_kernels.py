"""Numba kernels of the inextensible static solver, for every clamped-free scene
(docs/physics.md, sections 3, 7 and 10).

Unknowns are the edge orientations ``theta_1..theta_{N-2}`` (``theta_0`` is clamped). In units
of ``dl`` and ``EI / dl`` (``EI`` of the reference rod) the energy at load ``lam`` is

    E = sum_{i=1}^{N-2} 1/2 b_i (kappa_i - kappabar_i)^2
        + lam sum_{j=0}^{N-2} (V_j sin(theta_j) - H_j cos(theta_j)),

``kappa_i = 2 tan((theta_i - theta_{i-1}) / 2)`` (paper eq. 2 and 12), ``b_i`` the stiffness of
node ``i``, ``V_j`` the downward and ``H_j`` the horizontal load beyond edge ``j``
(:meth:`rodbench.model.scene.Scene.loads`). Its gradient and tridiagonal Hessian are

    dE/dtheta_j = tau_j - tau_{j+1} + lam (V_j cos(theta_j) + H_j sin(theta_j)),
    tau_i = b_i (kappa_i - kappabar_i) s_i,  s_i = 1 + kappa_i^2 / 4,  tau_{N-1} = 0,
    H = J^T diag(c) J + diag(lam (H_j cos(theta_j) - V_j sin(theta_j))),
    c_i = b_i s_i (s_i + (kappa_i - kappabar_i) kappa_i / 2).

The default scene is the special case ``b_i = 1``, ``V_j = W_j`` (the weight beyond edge
``j``, :func:`weights_beyond`), ``H_j = 0`` and ``lam = gamma`` times the load fraction: the
kernels take ``b`` and ``h`` as arrays or as None (read through
:func:`~rodbench.model._branch_kernels.stiffness_times` and
:func:`~rodbench.model._branch_kernels.pull`), so Numba compiles the default scene's variant
from the same source, without the stiffness factors and the horizontal terms: its arithmetic is
that of the uniform rod. ``scale`` is the factor that turns a load fraction into ``lam``:
``gamma`` in the default scene (``v = W``), 1 in the others (``v = V``). The kernels are small
and allocation-light; :mod:`rodbench.model.inextensible` and :mod:`rodbench.model.scene_static`
wrap and check them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rodbench.model._branch_kernels import (
    BOX_ROWS,
    branch_certificate,
    pull,
    stiffness_times,
)


@njit(cache=True)
def weights_beyond(n_edges):
    """``W_j``: lumped weight of the nodes beyond edge ``j`` (interior 1, free end 1/2)."""
    w = np.empty(n_edges)
    for j in range(n_edges):
        w[j] = (n_edges - 1 - j) + 0.5
    return w


ROUNDOFF_STEP = 1e-13
"""Newton step, relative to the largest edge angle, that counts as round-off."""
ROUNDOFF_TOL = 1e-4
"""Largest relative residual accepted when the Newton step is at round-off level.

A turning angle ``pi - delta`` makes ``d kappa / d phi ~ 4 / delta^2``, Hessian entries
``~ 32 / delta^4`` and a gradient that round-off in the angles leaves at about
``eps |theta| 32 / delta^4``: 1e-8 for delta = 0.04 rad, 1e-4 for delta = 0.004 rad. Newton
cannot move such angles further; shapes whose turning comes closer to +-pi than about
0.004 rad are reported not converged."""

STABLE_PIVOT = 1e-11
"""Smallest LDL^T pivot, relative to the largest Hessian diagonal, counted as positive."""
MAX_ESCAPES = 8
"""Saddle escapes of one non-strict Newton solve."""

N_WORK = 10
"""Rows of the work array: gradient, diagonal, off-diagonal, pivots, step, trial angles,
sin and cos of the current angles, sin and cos of the trial angles (row 8 is also the
reciprocal pivots of :func:`ldlt_solve` before a line search)."""


@njit(cache=True)
def work_views(work, m):
    """Gradient, diagonal, off-diagonal, pivot and step views of the work array."""
    return work[0, :m], work[1, :m], work[2, : max(m - 1, 0)], work[3, :m], work[4, :m]


@njit(cache=True)
def edge_trig(theta, sin_t, cos_t):
    """Fill ``sin_t``, ``cos_t`` with the sines and cosines of the edge angles ``theta``."""
    for j in range(theta.size):
        sin_t[j] = math.sin(theta[j])
        cos_t[j] = math.cos(theta[j])


@njit(cache=True)
def load_scale(v, h):
    """The largest load beyond an edge, ``max_j |V_j| + |H_j|``: the moment scale of the loads
    (``W_0`` in the default scene)."""
    scale = 0.0
    for j in range(v.size):
        scale = max(scale, abs(v[j]) + abs(pull(h, j, 1.0)))
    return scale


@njit(cache=True)
def energy_from_trig(theta, kappabar, b, v, h, lam, sin_t, cos_t):
    """Total energy at ``theta`` from its sines and cosines ``sin_t``, ``cos_t``.

    ``kappa_i = 2 tan(dth_i / 2) = 2 sin(dth_i) / (1 + cos(dth_i))`` is formed from the edge
    sines and cosines. Returns ``inf`` once a turning angle reaches +-pi (infinite
    curvature).
    """
    e = 0.0
    for j in range(theta.size):
        e += lam * v[j] * sin_t[j] + pull(h, j, -lam * cos_t[j])
    for i in range(1, theta.size):
        if abs(theta[i] - theta[i - 1]) >= math.pi:
            return math.inf
        k = curvature(sin_t[i], cos_t[i], sin_t[i - 1], cos_t[i - 1])
        d = k - kappabar[i - 1]
        e += 0.5 * stiffness_times(b, i - 1, d) * d
    return e


@njit(cache=True)
def energy(theta, kappabar, b, v, h, lam, sin_t, cos_t):
    """Total energy at ``theta``; fills ``sin_t``, ``cos_t`` with its sines and cosines.

    One evaluation costs one sine and one cosine per edge (:func:`energy_from_trig`).
    """
    edge_trig(theta, sin_t, cos_t)
    return energy_from_trig(theta, kappabar, b, v, h, lam, sin_t, cos_t)


@njit(cache=True, inline="always")
def curvature(s1, c1, s0, c0):
    """``2 tan((theta1 - theta0) / 2)`` from the sines and cosines of the two angles."""
    return 2.0 * (s1 * c0 - c1 * s0) / (1.0 + c1 * c0 + s1 * s0)


@njit(cache=True)
def gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off):
    """Gradient and tridiagonal Hessian over the unknowns ``theta[1:]`` (module docstring).

    Takes the sines and cosines of the edge angles. ``grad`` and ``diag`` have ``N - 2``
    entries, ``off`` (the super-diagonal) one fewer. Returns the largest ``|tau_i|``, the
    scale of the bending moments.
    """
    m = sin_t.size - 1
    tau_next = 0.0
    c_next = 0.0
    tau_max = 0.0
    for j in range(m, 0, -1):
        k = curvature(sin_t[j], cos_t[j], sin_t[j - 1], cos_t[j - 1])
        s = 1.0 + 0.25 * k * k
        d = k - kappabar[j - 1]
        tau = stiffness_times(b, j - 1, d) * s
        c = stiffness_times(b, j - 1, s) * (s + 0.5 * d * k)
        grad[j - 1] = tau - tau_next + lam * v[j] * cos_t[j] + pull(h, j, lam * sin_t[j])
        diag[j - 1] = c + c_next - lam * v[j] * sin_t[j] + pull(h, j, lam * cos_t[j])
        if j < m:
            off[j - 1] = -c_next
        tau_max = max(tau_max, abs(tau))
        tau_next = tau
        c_next = c
    return tau_max


@njit(cache=True)
def ldlt_factor(diag, off, shift, piv):
    """LDL^T of the tridiagonal matrix ``diag + shift I``; pivots into ``piv``.

    Returns the smallest pivot. The matrix is positive definite exactly when it is > 0.
    """
    smallest = math.inf
    prev = 1.0
    for i in range(diag.size):
        p = diag[i] + shift
        if i > 0:
            p -= off[i - 1] * off[i - 1] / prev
        piv[i] = p
        smallest = min(smallest, p)
        if p == 0.0:
            return 0.0
        prev = p
    return smallest


@njit(cache=True)
def ldlt_solve(off, piv, inv, rhs, out):
    """Solve with the factorisation of :func:`ldlt_factor`: ``out = (L D L^T)^-1 rhs``.

    One division per row: ``inv`` receives ``1 / piv`` first, in one pass of divisions
    independent of each other, and the two substitutions are multiplications: ``out_i = rhs_i
    - off_{i-1} inv_{i-1} out_{i-1}`` forwards, ``out_i = out_i inv_i - off_i inv_i out_{i+1}``
    backwards (about half the time of three divisions a row at N = 1001).
    """
    n = piv.size
    for i in range(n):
        inv[i] = 1.0 / piv[i]
    out[0] = rhs[0]
    for i in range(1, n):
        out[i] = rhs[i] - off[i - 1] * inv[i - 1] * out[i - 1]
    out[n - 1] *= inv[n - 1]
    for i in range(n - 2, -1, -1):
        out[i] = out[i] * inv[i] - off[i] * inv[i] * out[i + 1]


@njit(cache=True)
def escape_saddle(theta, kappabar, b, v, h, lam, e0, work):
    """Step from a saddle along a direction of negative curvature; True if the energy fell.

    With the factorisation ``H = L D L^T`` of :func:`ldlt_factor` in the work array and
    ``D_k < 0`` its most negative pivot, ``d`` solving ``L^T d = e_k`` has
    ``d^T H d = D_k < 0``. The step ``alpha d`` (sign chosen downhill, ``alpha`` halved
    from 0.5 rad of largest angle change) is taken once it lowers the energy.
    """
    m = theta.size - 1
    grad, _, off, piv, step = work_views(work, m)
    trial = work[5]
    k = 0
    for i in range(m):
        if piv[i] < piv[k]:
            k = i
    for i in range(m):
        step[i] = 0.0
    step[k] = 1.0
    for i in range(k - 1, -1, -1):
        step[i] = -off[i] / piv[i] * step[i + 1]
    smax = 0.0
    slope = 0.0
    for i in range(m):
        smax = max(smax, abs(step[i]))
        slope += grad[i] * step[i]
    sign = -1.0 if slope > 0.0 else 1.0
    alpha = 0.5 / smax
    trial[0] = theta[0]
    for _ in range(40):
        for i in range(m):
            trial[i + 1] = theta[i + 1] + sign * alpha * step[i]
        if energy(trial, kappabar, b, v, h, lam, work[8], work[9]) < e0:
            theta[:] = trial
            return True
        alpha *= 0.5
    return False


@njit(cache=True)
def newton(theta, kappabar, b, v, h, lam, tol, max_iter, strict, work):
    """Minimise the energy at load ``lam`` from ``theta`` (updated in place):
    :func:`newton_from_trig` after the sines and cosines of ``theta`` are put in the work
    array."""
    edge_trig(theta, work[6], work[7])
    return newton_from_trig(theta, kappabar, b, v, h, lam, tol, max_iter, strict, work)


@njit(cache=True)
def newton_from_trig(theta, kappabar, b, v, h, lam, tol, max_iter, strict, work):
    """Minimise the energy at load ``lam`` from ``theta`` (updated in place) by damped Newton.

    Rows 6 and 7 of ``work`` must hold the sines and cosines of ``theta`` on entry.

    Each step solves ``(H + shift I) p = -g`` with the smallest shift (doubled from
    1e-6 of the largest diagonal) that makes the matrix positive definite: zero near a
    stable minimum, so the step is pure Newton there. It then backtracks on the energy
    (Armijo, with a round-off allowance). With ``strict``, an iterate whose Hessian is not
    positive definite ends the solve as not converged instead: the path then stays in the
    basin of the stable branch it started on, which is how the continuation keeps to the
    branch that grows out of the natural shape.

    Without ``strict``, an equilibrium that is a saddle (a rod balanced upright, say) is left
    along a direction of negative curvature (:func:`escape_saddle`) and the descent goes on,
    at most ``MAX_ESCAPES`` times.

    Converged when ``max|g| <= tol * (1 + max|tau| + lam max_j(|V_j| + |H_j|))`` (``lam W_0``
    in the default scene), a residual relative to the largest moment in the rod, or, where
    round-off keeps the residual above ``tol`` (turning angles near +-pi make the Hessian
    entries ~ kappa^4 large), when the pure Newton step is below ``ROUNDOFF_STEP`` of the
    angles and the residual below ``ROUNDOFF_TOL``.

    Returns ``(converged, iterations, residual, pivot)``: the relative residual and, on
    convergence, the smallest LDL^T pivot of the unshifted Hessian over its largest diagonal
    entry (positive exactly when the equilibrium is a strict local minimum), else ``-inf``.
    """
    m = theta.size - 1
    grad, diag, off, piv, step = work_views(work, m)
    trial, sin_t, cos_t, sin_n, cos_n = work[5], work[6], work[7], work[8], work[9]
    e0 = energy_from_trig(theta, kappabar, b, v, h, lam, sin_t, cos_t)
    loads = lam * load_scale(v, h)
    slack = 1e-13 * (1.0 + abs(e0) + loads * theta.size)
    residual = math.inf
    escapes = 0
    for it in range(max_iter + 1):
        tau_max = gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off)
        gmax = 0.0
        dmax = 0.0
        for i in range(m):
            gmax = max(gmax, abs(grad[i]))
            dmax = max(dmax, abs(diag[i]))
        residual = gmax / (1.0 + tau_max + loads)
        if residual <= tol:
            pivot = ldlt_factor(diag, off, 0.0, piv) / max(dmax, 1e-300)
            if strict or pivot > STABLE_PIVOT or escapes == MAX_ESCAPES or it == max_iter:
                return True, it, residual, pivot
            escapes += 1
            if not escape_saddle(theta, kappabar, b, v, h, lam, e0, work):
                return True, it, residual, pivot
            e0 = energy(theta, kappabar, b, v, h, lam, sin_t, cos_t)
            continue
        if it == max_iter:
            break
        shift = 0.0
        while ldlt_factor(diag, off, shift, piv) <= 1e-12 * dmax:
            if strict:
                return False, it, residual, -math.inf
            shift = max(2.0 * shift, 1e-6 * dmax + 1e-12)
        for i in range(m):
            trial[i] = -grad[i]
        ldlt_solve(off, piv, sin_n[:m], trial[:m], step)
        slope = 0.0
        smax = 0.0
        tmax = 1.0
        for i in range(m):
            slope += grad[i] * step[i]
            smax = max(smax, abs(step[i]))
            tmax = max(tmax, abs(theta[i + 1]))
        if shift == 0.0 and smax <= ROUNDOFF_STEP * tmax and residual <= ROUNDOFF_TOL:
            return True, it, residual, ldlt_factor(diag, off, 0.0, piv) / max(dmax, 1e-300)
        alpha = 1.0
        accepted = False
        trial[0] = theta[0]
        for _ in range(60):
            for i in range(m):
                trial[i + 1] = theta[i + 1] + alpha * step[i]
            e1 = energy(trial, kappabar, b, v, h, lam, sin_n, cos_n)
            if e1 <= e0 + 1e-4 * alpha * slope + slack:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            break
        theta[:] = trial
        sin_t[:] = sin_n
        cos_t[:] = cos_n
        e0 = e1
    return False, max_iter, residual, -math.inf


ROTATION_LIMIT = 0.0625
"""Largest edge-angle correction, radians, after which :func:`apply_correction` updates the
sines and cosines by the angle-addition formulas instead of calling sin and cos."""


@njit(cache=True, inline="always")
def rotated(s0, c0, d):
    """``(sin(t + d), cos(t + d))`` from ``s0, c0 = sin t, cos t`` for a small ``d`` (at most
    :data:`ROTATION_LIMIT`): the angle-addition formulas with ``sin d`` and ``cos d`` from their
    Taylor series to ``d^9`` and ``d^10`` (remainders below ``d^11 / 11! < 1e-21`` at the
    limit: round-off)."""
    d2 = d * d
    sin_d = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))))
    cos_d = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (
        1.0 - d2 / 90.0))))
    return s0 * cos_d + c0 * sin_d, c0 * cos_d - s0 * sin_d


@njit(cache=True)
def apply_correction(theta, step, smax, sin_t, cos_t):
    """``theta[1:] += step``, with ``sin_t``, ``cos_t`` kept the sines and cosines of ``theta``.

    For a correction of at most :data:`ROTATION_LIMIT` (``smax = max |step|``) by
    :func:`rotated`; a larger one calls :func:`edge_trig`.
    """
    m = step.size
    for i in range(m):
        theta[i + 1] += step[i]
    if smax > ROTATION_LIMIT:
        edge_trig(theta, sin_t, cos_t)
        return
    for i in range(m):
        sin_t[i + 1], cos_t[i + 1] = rotated(sin_t[i + 1], cos_t[i + 1], step[i])


MAX_ADAPTIVE_PREDICTOR = 2.0
"""Largest edge-angle change, radians, of one tangent predictor of the adaptive
:func:`continuation`: a loose cap, since the corrector's checks (:data:`MAX_FIRST_CORRECTION`,
:data:`MAX_BEND`, :data:`MAX_CONTRACTION`) size its steps; :data:`CAREFUL_PREDICTOR` is the
tighter one of :func:`careful_continuation`."""
MAX_FIRST_CORRECTION = 2.0
"""Largest first Newton correction, radians of edge angle, that :func:`continuation` accepts
at a predicted shape; a larger one rejects the step (:data:`CAREFUL_CORRECTION` bounds instead
the whole correction of :func:`careful_continuation`)."""
MAX_BEND = 2.0
"""Largest first Newton correction at a predicted shape, relative to the length of the
prediction (plus :data:`CORRECTOR_STEP`), that :func:`continuation` accepts: the branch may
bend away from its tangent within a step by at most this much (docs/physics.md, section 7)."""
MAX_TANGENT_CHANGE = 0.9
"""Largest change of the branch tangent over one accepted step of :func:`continuation`
(max-norm, relative to the larger of the two tangents): a larger one means the corrector
may have settled on another branch, and the step is taken again, shorter."""
MAX_CONTRACTION = 0.25
"""Largest contraction ``|delta_1| / |delta_0|`` of the first two Newton corrections at a
predicted shape that :func:`continuation` accepts (docs/physics.md, section 7)."""
TARGET_CONTRACTION = 0.1
"""Contraction that :func:`continuation` chooses its next load step for."""
MAX_GROWTH = 4.0
"""Largest factor by which one accepted step of :func:`continuation` lengthens the next."""
STRETCH = 1.5
"""A load step of :func:`continuation` that would leave less than ``STRETCH - 1`` of itself to
full load is stretched to reach it (not right after a rejected step)."""
CORRECTOR_STEP = 1e-2
"""Newton correction, radians, below which the corrector of an intermediate load stops."""
CORRECTOR_ITER = 6
"""Newton corrections of one corrector before the step counts as rejected."""
FOLD_STEP = 1e-6
"""Load step, as a fraction of the full load, below which :func:`continuation` stops (and
:func:`careful_continuation` calls the end of the stable branch a fold)."""
MAX_STEPS = 500
"""Load steps, accepted or not, after which :func:`continuation` stops."""


@njit(cache=True)
def tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, out):
    """The branch tangent ``dtheta / dlam = -H^-1 scale (V cos(theta) + H sin(theta))`` from the
    sines and cosines of the edge angles and the Hessian's factorisation in ``off``, ``piv``
    (``lam`` the load fraction); ``scratch`` has two rows. Returns the largest entry of
    ``|out|``."""
    m = cos_t.size - 1
    rhs, inv = scratch[0], scratch[1]
    for i in range(m):
        rhs[i] = -(scale * v[i + 1] * cos_t[i + 1] + pull(h, i + 1, scale * sin_t[i + 1]))
    ldlt_solve(off, piv, inv, rhs, out)
    smax = 0.0
    for i in range(m):
        smax = max(smax, abs(out[i]))
    return smax


@njit(cache=True)
def branch_views(theta, work):
    """What a continuation works with: the factorisation (``off``, ``piv``) and the sines and
    cosines (``sin_t``, ``cos_t``) in ``work``, and fresh arrays for the tangent (``slope``),
    its scratch (two rows, for :func:`tangent`) and a saved state of the edge angles."""
    m = theta.size - 1
    _, _, off, piv, _ = work_views(work, m)
    return off, piv, work[6], work[7], np.empty(m), np.empty((2, m)), np.empty(theta.size)


@njit(cache=True)
def predict(theta, lam_step, slope, saved):
    """Tangent predictor ``theta + lam_step * slope``; keeps ``theta`` if a turning reaches pi."""
    m = theta.size - 1
    for i in range(m):
        theta[i + 1] = saved[i + 1] + lam_step * slope[i]
    for i in range(m):
        if abs(theta[i + 1] - theta[i]) >= math.pi:
            theta[:] = saved
            return


@njit(cache=True)
def corrector(theta, kappabar, b, v, h, lam, predicted, tol, step_tol, max_iter, stable_tol,
              work):
    """Pure Newton from a predicted shape ``theta`` (updated in place), watched for branch jumps.

    Each iteration evaluates the gradient and Hessian, and computes the Newton correction
    ``delta_k = -H^-1 g``. The corrector gives up (returns ``accepted`` false) as soon as an
    iterate's Hessian has an LDL^T pivot at or below ``stable_tol`` of its largest diagonal (not
    a stable state), a turning angle reaches +-pi, the first correction exceeds
    :data:`MAX_FIRST_CORRECTION` or :data:`MAX_BEND` times ``predicted`` (the length of the
    prediction, radians) plus :data:`CORRECTOR_STEP`, the contraction ``|delta_1| / |delta_0|``
    exceeds :data:`MAX_CONTRACTION`, or :data:`CORRECTOR_ITER` corrections (at most
    ``max_iter``) do not converge. It has converged when the relative residual (as in
    :func:`newton_from_trig`) is at most ``tol`` (or at the round-off level of
    :func:`newton_from_trig`), or, with ``step_tol`` positive, when a correction after
    the first (so that the contraction was checked) is at most ``step_tol`` radians: that last
    correction is then applied without a new evaluation. Converged with ``step_tol`` zero (full
    load), the correction computed at the converged iterate is applied too, so that an
    ill-conditioned rod (small pivots, N in the thousands) is not left with the error of a
    residual just below ``tol``; the residual returned, that of the iterate before it, bounds
    the final one. On return rows 6 and 7 of ``work`` hold the sines and cosines of ``theta``
    (of the last evaluated iterate where an intermediate load's last correction was applied
    without a new evaluation), the factorisation the Hessian of that iterate; row 8 is scratch
    (the reciprocal pivots of :func:`ldlt_solve`).

    Returns ``(accepted, converged, evaluations, first, contraction, residual, pivot)``:
    ``converged`` false with ``accepted`` true means the checks passed but ``tol`` was not
    reached in the corrections allowed; ``first`` is ``|delta_0|`` and
    ``contraction`` ``|delta_1| / |delta_0|`` (0 when it converged at the prediction), both
    max-norms in radians; ``residual`` and ``pivot`` (relative, as
    :func:`newton_from_trig` returns them) are those of the last evaluated iterate.
    """
    m = theta.size - 1
    grad, diag, off, piv, step = work_views(work, m)
    rhs, sin_t, cos_t, inv = work[5], work[6], work[7], work[8, :m]
    first = 0.0
    contraction = 0.0
    residual = math.inf
    pivot = -math.inf
    n_iter = min(CORRECTOR_ITER, max_iter)
    loads = lam * load_scale(v, h)
    edge_trig(theta, sin_t, cos_t)
    for it in range(n_iter + 1):
        for i in range(m):
            if abs(theta[i + 1] - theta[i]) >= math.pi:
                return False, False, it, first, contraction, residual, pivot
        tau_max = gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off)
        gmax = 0.0
        dmax = 1e-300
        tmax = 1.0
        for i in range(m):
            gmax = max(gmax, abs(grad[i]))
            dmax = max(dmax, abs(diag[i]))
            tmax = max(tmax, abs(theta[i + 1]))
        residual = gmax / (1.0 + tau_max + loads)
        pivot = ldlt_factor(diag, off, 0.0, piv) / dmax
        if pivot <= stable_tol:
            return False, False, it + 1, first, contraction, residual, pivot
        for i in range(m):
            rhs[i] = -grad[i]
        ldlt_solve(off, piv, inv, rhs[:m], step)
        smax = 0.0
        for i in range(m):
            smax = max(smax, abs(step[i]))
        if it == 0:
            first = smax
            if first > MAX_FIRST_CORRECTION or first > MAX_BEND * predicted + CORRECTOR_STEP:
                return False, False, 1, first, contraction, residual, pivot
        elif it == 1:
            contraction = smax / max(first, 1e-300)
            if contraction > MAX_CONTRACTION:
                return False, False, 2, first, contraction, residual, pivot
        if residual <= tol or (smax <= ROUNDOFF_STEP * tmax and residual <= ROUNDOFF_TOL):
            if step_tol == 0.0:  # the correction computed at the solution: one more digit
                apply_correction(theta, step, smax, sin_t, cos_t)
            return True, True, it + 1, first, contraction, residual, pivot
        if it >= 1 and smax <= step_tol:
            for i in range(m):
                theta[i + 1] += step[i]
            return True, True, it + 1, first, contraction, residual, pivot
        if it == n_iter:
            break
        apply_correction(theta, step, smax, sin_t, cos_t)
    return True, False, n_iter + 1, first, contraction, residual, pivot


@njit(cache=True)
def next_load_step(lam_step, predicted, first, contraction, accepted):
    """The next load step of :func:`continuation` from the corrector's first correction and
    contraction, and the prediction's length ``predicted``.

    The first correction and the contraction grow like ``lam_step^2`` for a tangent
    predictor (its error is second order), the bend (first correction over ``predicted``)
    like ``lam_step``; the step that would give :data:`TARGET_CONTRACTION`, half of
    :data:`MAX_FIRST_CORRECTION` and half of :data:`MAX_BEND` is ``lam_step`` times the smallest of
    these factors; an accepted step grows at most :data:`MAX_GROWTH` times, a rejected one
    shrinks at least by half.
    """
    factor = MAX_GROWTH * MAX_GROWTH
    if contraction > 0.0:
        factor = min(factor, TARGET_CONTRACTION / contraction)
    if first > 0.0:
        factor = min(factor, 0.5 * MAX_FIRST_CORRECTION / first)
        bend = 0.5 * MAX_BEND * predicted / first
        factor = min(factor, bend * bend)
    factor = math.sqrt(factor)
    if accepted:
        return lam_step * factor
    return lam_step * min(0.5, max(factor, 0.1))


@njit(cache=True)
def continuation(theta, kappabar, b, v, h, scale, tol, max_iter, stable_tol, work):
    """Follow the stable equilibrium from zero load to full load (``theta`` in place).

    ``theta`` is the natural shape, the equilibrium at zero load; rows 6 and 7 of ``work``
    hold its sines and cosines.

    Predictor-corrector continuation in the load fraction ``lam``: each step predicts along
    the tangent ``dtheta/dlam = -H^-1 scale (V cos(theta) + H sin(theta))`` (:func:`tangent`, with
    the LDL^T of the last corrector iterate), at most :data:`MAX_ADAPTIVE_PREDICTOR` radians of
    edge-angle change, and corrects by pure Newton (:func:`corrector`). A step is accepted
    only when every corrector iterate is a stable state, the first correction is at most
    :data:`MAX_FIRST_CORRECTION` radians and the first two contract by :data:`MAX_CONTRACTION` or
    better: Newton then converges from the prediction to the one equilibrium in a
    neighbourhood of it that is several first corrections wide, and the branch, which starts
    within the prediction error of the prediction, is that equilibrium (docs/physics.md,
    section 7). The branch tangent at the accepted equilibrium must also be within
    :data:`MAX_TANGENT_CHANGE` of the step's first one, else the step is taken again, shorter.
    The next step is sized from the contraction (:func:`next_load_step`), so that
    the checks pass with a margin; after a rejected step, the next accepted one does not
    lengthen the step, so that steps shrink towards a fold instead of creeping up to it. At
    full load, a strict damped Newton polishes the corrector's
    result to ``tol``.

    Where the step falls below :data:`FOLD_STEP` (or :data:`MAX_STEPS` steps do not reach
    full load) it stops: the branch may end in a fold there, or turn more sharply than these
    checks follow, which :func:`careful_continuation` decides. Returns ``(reached_full_load,
    iterations, steps, stop_load, residual, pivot)``, ``stop_load`` NaN when full load was
    reached, else the load fraction of the last state (``theta``); ``residual`` and ``pivot``
    (relative, as :func:`newton_from_trig`) those of the full-load equilibrium. Iterations
    count the corrector's evaluations and the Newton iterations.
    """
    m = theta.size - 1
    off, piv, sin_t, cos_t, slope, scratch, saved = branch_views(theta, work)
    previous = np.empty(m)
    lam = 0.0
    ok, iterations, residual, pivot = newton_from_trig(theta, kappabar, b, v, h, 0.0, tol,
                                                       max_iter, True, work)
    ok = ok and pivot > stable_tol
    smax = tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope) if ok else 0.0
    lam_step = 1.0
    retried = False
    steps = 0
    while ok and lam < 1.0 and steps < MAX_STEPS:
        steps += 1
        saved[:] = theta
        lam_step = min(lam_step, MAX_ADAPTIVE_PREDICTOR / max(smax, 1e-300))
        if not retried and lam + STRETCH * lam_step >= 1.0:
            lam_step = 1.0 - lam
        predict(theta, lam_step, slope, saved)
        predicted = lam_step * smax
        last = lam + lam_step >= 1.0 - 1e-12
        target = 1.0 if last else lam + lam_step
        accepted, converged, its, first, contraction, residual, pivot = corrector(
            theta, kappabar, b, v, h, scale * target, predicted, tol,
            0.0 if last else CORRECTOR_STEP, max_iter, stable_tol, work
        )
        iterations += its
        if accepted and last and not converged:  # round-off: polish by strict damped Newton
            converged, its, residual, pivot = newton(theta, kappabar, b, v, h, scale, tol,
                                                     max_iter, True, work)
            iterations += its
            converged = converged and pivot > stable_tol
        accepted = accepted and converged
        if accepted:
            previous[:] = slope
            new_smax = tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope)
            change = 0.0
            for i in range(m):
                change = max(change, abs(slope[i] - previous[i]))
            if change <= MAX_TANGENT_CHANGE * max(smax, new_smax):
                lam = target
                smax = new_smax
                grown = next_load_step(lam_step, predicted, first, contraction, True)
                lam_step = min(grown, lam_step) if retried else grown
                retried = False
                continue
            slope[:] = previous  # the branch turned within the step: too long to follow it
            first = 2.0 * MAX_FIRST_CORRECTION
        theta[:] = saved
        lam_step = next_load_step(lam_step, predicted, first, contraction, False)
        retried = True
        ok = True
        if lam_step < FOLD_STEP:
            break
    reached = ok and lam >= 1.0
    fold_load = math.nan if reached else lam
    return reached, iterations, steps, fold_load, residual, pivot


CAREFUL_LOAD_STEP = 0.25
"""Largest load step of :func:`careful_continuation`, as a fraction of the full load."""
CAREFUL_PREDICTOR = 0.3
"""Largest edge-angle change, radians, of one tangent predictor of :func:`careful_continuation`."""
CAREFUL_CORRECTION = 0.1
"""Largest edge-angle change, radians, that the Newton corrector of :func:`careful_continuation`
may make to the predicted shape; a larger one rejects the step (it may have changed branch)."""


@njit(cache=True)
def careful_continuation(theta, kappabar, b, v, h, scale, tol, max_iter, stable_tol, work):
    """:func:`continuation` in short steps, where that one ends in a fold (``theta`` in place).

    ``theta`` is the natural shape, the equilibrium at zero load.
    A fast continuation whose checks reject every step near a sharp turn of the branch (a
    near-bifurcation) would call it a fold; this one, the solver's continuation before the
    predictor-corrector, decides instead.

    Natural-parameter continuation in the load fraction ``lam``: each step
    predicts along the tangent (:func:`tangent`), at most :data:`CAREFUL_PREDICTOR` radians of
    edge-angle change and :data:`CAREFUL_LOAD_STEP` of load, and corrects by strict Newton
    (:func:`newton`). A step is accepted when the corrector converges to a stable
    equilibrium within :data:`CAREFUL_CORRECTION` radians of the prediction; the step then
    grows by 1.5, else it halves. The branch is followed as a fine continuation follows it.

    Where the step falls below :data:`FOLD_STEP`, the stable branch ends in a fold: the rod
    snaps through, and an energy descent at a load 1e-3 larger finds a shape it may land on
    (which one depends on the dynamics, not the statics); the load fraction of the first
    fold is returned. Returns ``(reached_full_load, iterations, steps, fold_load)``,
    ``fold_load`` NaN when the branch has no fold.
    """
    off, piv, sin_t, cos_t, slope, scratch, saved = branch_views(theta, work)
    predicted = np.empty(theta.size)
    fold_load = math.nan
    lam, dlam = 0.0, CAREFUL_LOAD_STEP
    ok, iterations, _, pivot = newton(theta, kappabar, b, v, h, 0.0, tol, max_iter, True, work)
    stable = ok and pivot > stable_tol
    smax = tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope) if stable else -1.0
    steps = 0
    while ok and lam < 1.0 and steps < 10000:
        steps += 1
        saved[:] = theta
        lam_step = min(dlam, 1.0 - lam)
        if smax >= 0.0:
            lam_step = min(lam_step, CAREFUL_PREDICTOR / max(smax, 1e-300))
            predict(theta, lam_step, slope, saved)
        predicted[:] = theta
        target = 1.0 if lam + lam_step >= 1.0 - 1e-12 else lam + lam_step
        ok, its, _, pivot = newton(theta, kappabar, b, v, h, scale * target, tol, max_iter, True,
                                   work)
        iterations += its
        correction = 0.0
        for i in range(1, theta.size):
            correction = max(correction, abs(theta[i] - predicted[i]))
        if ok and pivot > stable_tol and correction <= CAREFUL_CORRECTION:
            lam = target
            dlam = min(1.5 * lam_step, CAREFUL_LOAD_STEP)
            smax = tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope)
            continue
        theta[:] = saved
        dlam = 0.5 * lam_step
        ok = True
        if dlam < FOLD_STEP:
            if math.isnan(fold_load):
                fold_load = lam
            lam = min(1.0, lam + 1e-3)
            dlam = CAREFUL_LOAD_STEP
            ok, its, _, pivot = newton(
                theta, kappabar, b, v, h, scale * lam, tol, 20 * max_iter, False, work
            )
            iterations += its
            stable = ok and pivot > stable_tol
            smax = tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope) if stable else -1.0
    return ok and lam >= 1.0, iterations, steps, fold_load


MAX_HALVINGS = 30
"""Halvings of one load step of :func:`fixed_step_continuation` before it calls a fold."""


@njit(cache=True)
def fixed_step_continuation(theta, kappabar, b, v, h, scale, n_steps, tol, max_iter, stable_tol,
                            work):
    """Reference continuation in ``n_steps`` equal load steps (``theta`` in place).

    Each step predicts along the tangent and corrects by strict Newton at the next load. A
    step whose corrector does not reach a stable equilibrium is halved, and the two halves
    are taken in turn, each whole where it can be (a binary subdivision: after the short steps
    a sharp turn of the branch needs, the step grows back, half by half, to the equal step);
    after :data:`MAX_HALVINGS` halvings the stable branch has ended in a fold. Returns
    ``(reached_full_load, iterations, last_stable_load, steps_tried)``; ``theta`` holds the
    equilibrium at ``last_stable_load``; ``steps_tried`` counts the load steps corrected,
    halved ones and those refused included.
    """
    off, piv, sin_t, cos_t, slope, scratch, saved = branch_views(theta, work)
    ok, iterations, _, pivot = newton(theta, kappabar, b, v, h, 0.0, tol, max_iter, True, work)
    if not (ok and pivot > stable_tol):
        return False, iterations, 0.0, 0
    tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope)
    tried = 0
    base = 1.0 / n_steps
    lam = 0.0
    k = 0  # equal steps done
    level = 0  # the current step is base / 2^level
    index = 0  # steps of that length done within equal step k
    while k < n_steps:
        if index + 1 == 1 << level:
            target = (k + 1) * base
        else:
            target = (k + (index + 1) / (1 << level)) * base
        saved[:] = theta
        predict(theta, target - lam, slope, saved)
        ok, its, _, pivot = newton(theta, kappabar, b, v, h, scale * target, tol, max_iter, True,
                                   work)
        iterations += its
        tried += 1
        if ok and pivot > stable_tol:
            lam = target
            tangent(sin_t, cos_t, v, h, scale, off, piv, scratch, slope)
            index += 1
            while level > 0 and index % 2 == 0:  # a half done whole: back to its parent
                index //= 2
                level -= 1
            if level == 0:
                k += 1
                index = 0
            continue
        theta[:] = saved
        level += 1
        index *= 2
        if level > MAX_HALVINGS:
            return False, iterations, lam, tried
    return True, iterations, 1.0, tried


@njit(cache=True)
def shape_from_trig(theta, sin_t, cos_t, turning, xy):
    """Deformed turning angles and node coordinates (units of ``dl``) from edge angles.

    ``sin_t``, ``cos_t`` are the sines and cosines of ``theta`` (as :func:`newton` leaves
    them in rows 6 and 7 of its work array).
    """
    xy[0, 0] = 0.0
    xy[0, 1] = 0.0
    for j in range(theta.size):
        if j > 0:
            turning[j - 1] = theta[j] - theta[j - 1]
        xy[j + 1, 0] = xy[j, 0] + cos_t[j]
        xy[j + 1, 1] = xy[j, 1] + sin_t[j]


VERIFY_STEPS = 400
"""Equal load steps of the plain continuation (:func:`fixed_step_continuation`) that decides
where the fast continuation stopped short of full load and the careful one did not: the
careful one's longer steps can jump a fold onto another branch."""
CONVERGED = 0
"""Index in ``stats`` of :func:`solve_one`: 1 when the solve converged, else 0."""
STABLE = 1
"""Index of the stability flag: 1 when converged and every LDL^T pivot is positive."""
ITERATIONS = 2
"""Index of the Newton iteration count, all load levels together."""
RESIDUAL = 3
"""Index of the final relative residual."""
CONTINUATION_STEPS = 4
"""Index of the number of load steps (0 when the certified full-load Newton was used)."""
SMALLEST_PIVOT = 5
"""Index of the smallest relative LDL^T pivot of the final Hessian."""
CERTIFICATE = 6
"""Index of the branch certificate (:func:`branch_certificate`); positive when it holds."""
FOLD_LOAD = 7
"""Index of the load fraction of the first fold of the stable branch; NaN when none."""
N_STATS = 8
"""Entries of ``stats`` per rod."""


@njit(cache=True)
def natural_angles(natural, theta0):
    """``(kappabar, theta)``: the natural curvatures ``2 tan(dthbar / 2)`` (paper eq. 12) and
    the natural shape's edge angles, the start of every solve."""
    kappabar = np.empty(natural.size)
    theta = np.empty(natural.size + 1)
    theta[0] = theta0
    for i in range(natural.size):
        kappabar[i] = 2.0 * math.tan(0.5 * natural[i])
        theta[i + 1] = theta[i] + natural[i]
    return kappabar, theta


@njit(cache=True)
def natural_state(natural, theta0):
    """``(W, kappabar, theta)`` of the default scene: the weights beyond each edge and
    :func:`natural_angles`."""
    kappabar, theta = natural_angles(natural, theta0)
    return weights_beyond(natural.size + 1), kappabar, theta


@njit(cache=True, nogil=True)
def solve_rod(natural, theta0, b, v, h, scale, tol, max_iter, stable_tol, certify, turning, xy,
              stats):
    """Static equilibrium of one rod in a clamped-free scene, written into ``turning`` (N-2)
    and ``xy`` (N, 2); ``b``, ``v``, ``h``, ``scale`` as in the module docstring.

    The equilibrium wanted is the stable one that grows out of the natural shape as the load
    rises from zero (slow loading). Where :func:`branch_certificate` (tried when ``certify``)
    proves the equilibrium unique at every load up to the full one, a strict full-load Newton
    from the natural shape finds it; otherwise (or if that Newton fails) :func:`continuation`
    follows the branch from the natural shape at zero load to a converged stable equilibrium
    at full load (a start at a smaller load fraction at which the certificate holds saves no
    time: the continuation takes a handful of steps from zero, and the start's own Newton
    solve costs as much). Where it ends in a fold, :func:`careful_continuation` follows the
    branch again from the natural shape and decides; where that one reaches full load without
    a fold, its longer steps may have jumped the fold the fast steps stopped at, and the plain
    continuation in :data:`VERIFY_STEPS` equal steps (:func:`fixed_step_continuation`, the
    reference of ``bench branch``) decides: its fold is flagged, or the careful answer stands.
    Where a fold is flagged, a damped Newton at full load from where the branch ended.
    ``stats`` receives the entries named by :data:`CONVERGED` ... :data:`FOLD_LOAD`.
    """
    n_edges = natural.size + 1
    kappabar, theta = natural_angles(natural, theta0)
    work = np.zeros((N_WORK, n_edges))
    # the natural shape's sines and cosines serve the certificate and the first Newton step
    sin_t, cos_t = work[6], work[7]
    edge_trig(theta, sin_t, cos_t)
    certificate = -math.inf
    if certify:
        scratch = np.empty((2 * BOX_ROWS, natural.size))
        certificate = branch_certificate(kappabar, cos_t[1:], sin_t[1:], b, v, h, scale, scratch)
    start = theta.copy()
    ok, its, residual, pivot = False, 0, math.inf, -math.inf
    if certificate > 0.0:
        ok, its, residual, pivot = newton_from_trig(
            theta, kappabar, b, v, h, scale, tol, max_iter, True, work
        )
    steps = 0
    fold_load = math.nan
    if not (ok and pivot > stable_tol):
        if certificate > 0.0:
            theta[:] = start
            edge_trig(theta, sin_t, cos_t)
        ok, its2, steps, _, residual, pivot = continuation(
            theta, kappabar, b, v, h, scale, tol, max_iter, stable_tol, work
        )
        its += its2
        if not ok:  # a fold, or a turn too sharp for the fast checks
            theta[:] = start
            reached, its4, steps4, fold_load = careful_continuation(
                theta, kappabar, b, v, h, scale, tol, max_iter, stable_tol, work
            )
            its += its4
            steps += steps4
            if reached and math.isnan(fold_load):
                # the careful steps may have jumped the fold the fast ones stopped at: the
                # plain continuation in equal steps decides
                careful = theta.copy()
                theta[:] = start
                plain, its5, last_stable, _ = fixed_step_continuation(
                    theta, kappabar, b, v, h, scale, VERIFY_STEPS, tol, max_iter, stable_tol,
                    work
                )
                its += its5
                steps += VERIFY_STEPS
                if plain:
                    theta[:] = careful
                else:
                    fold_load = last_stable
        if not ok:  # a fold: descend at full load from the last state
            ok, its3, residual, pivot = newton(theta, kappabar, b, v, h, scale, tol, max_iter,
                                               False, work)
            its += its3
    # every path ends in an evaluation at the final angles, which leaves their sines and cosines
    shape_from_trig(theta, sin_t, cos_t, turning, xy)
    stats[CONVERGED] = 1.0 if ok else 0.0
    stats[STABLE] = 1.0 if (ok and pivot > stable_tol) else 0.0
    stats[ITERATIONS] = its
    stats[RESIDUAL] = residual
    stats[CONTINUATION_STEPS] = steps
    stats[SMALLEST_PIVOT] = pivot
    stats[CERTIFICATE] = certificate
    stats[FOLD_LOAD] = fold_load


@njit(cache=True, nogil=True)
def solve_one(natural, theta0, gamma, tol, max_iter, stable_tol, turning, xy, stats):
    """:func:`solve_rod` in the default scene: uniform stiffness (``b = 1``), the rod's own
    weight (``v = W``, ``scale = gamma``), no point loads (``h`` None), certificate tried."""
    solve_rod(natural, theta0, None, weights_beyond(natural.size + 1), None, gamma, tol,
              max_iter, stable_tol, True, turning, xy, stats)


@njit(cache=True, nogil=True)
def solve_rows(natural, theta0, gamma, tol, max_iter, stable_tol, start, stop, turning, xy, stats):
    """:func:`solve_one` for rows ``start:stop`` of ``natural``, without the GIL.

    The batch runs this (split over threads), the single solve :func:`solve_one` itself:
    the same kernel, compiled without fast-math, so their results are identical bit for bit.
    """
    for p in range(start, stop):
        solve_one(
            natural[p], theta0[p], gamma[p], tol, max_iter, stable_tol, turning[p], xy[p], stats[p]
        )


@njit(cache=True)
def follow_load(natural, theta0, gamma, n_steps, tol, max_iter, stable_tol, turning, xy):
    """:func:`fixed_step_continuation` from the natural shape in the default scene; writes the
    shape it ends on.

    Returns ``(reached_full_load, newton_iterations, last_stable_load, steps_tried)``.
    """
    n_edges = natural.size + 1
    w, kappabar, theta = natural_state(natural, theta0)
    work = np.zeros((N_WORK, n_edges))
    reached, iterations, load, tried = fixed_step_continuation(
        theta, kappabar, None, w, None, gamma, n_steps, tol, max_iter, stable_tol, work
    )
    edge_trig(theta, work[6], work[7])
    shape_from_trig(theta, work[6], work[7], turning, xy)
    return reached, iterations, load, tried


@njit(cache=True)
def equilibrium_check(theta, kappabar, b, v, h, lam):
    """``(relative residual, smallest relative pivot)`` of the energy at edge angles ``theta``
    and load ``lam`` (``gamma`` with ``v = W`` in the default scene, 1 with the scene's loads).

    The residual is as in :func:`newton`; the pivot is that of the unshifted Hessian over its
    largest diagonal entry, positive exactly when ``theta`` is a strict local minimum.
    """
    m = theta.size - 1
    work = np.zeros((N_WORK, theta.size))
    grad, diag, off, piv, _ = work_views(work, m)
    edge_trig(theta, work[6], work[7])
    tau_max = gradient_hessian(work[6], work[7], kappabar, b, v, h, lam, grad, diag, off)
    gmax = 0.0
    dmax = 1e-300
    for i in range(m):
        gmax = max(gmax, abs(grad[i]))
        dmax = max(dmax, abs(diag[i]))
    residual = gmax / (1.0 + tau_max + lam * load_scale(v, h))
    return residual, ldlt_factor(diag, off, 0.0, piv) / dmax


@njit(cache=True, nogil=True)
def full_load_newton(natural, theta0, gamma, tol, max_iter, turning, xy):
    """Yardstick for timing studies, not for users: a damped Newton at full load from the
    natural shape, with the energy of :func:`solve_one` and no branch control.

    It may land on any stable equilibrium (or a saddle it could not leave): the cost of one
    solve without the loading-branch promise. Returns ``(converged, iterations, residual,
    pivot)`` as :func:`newton_from_trig` does.
    """
    w, kappabar, theta = natural_state(natural, theta0)
    work = np.zeros((N_WORK, natural.size + 1))
    ok, its, residual, pivot = newton(theta, kappabar, None, w, None, gamma, tol, max_iter,
                                      False, work)
    shape_from_trig(theta, work[6], work[7], turning, xy)
    return ok, its, residual, pivot
