"""Numba kernels of the static solver for rods held at both ends, "held" rods (a
``clamped-clamped`` or ``clamped-pinned`` :attr:`~rodbench.model.scene.Scene.support`;
docs/physics.md, section 10; :mod:`rodbench.model.held`, whose module docstring states the
equations and the path).

The unknowns are the free edge angles ``theta_1..theta_n`` (``n = N-2`` pinned, ``N-3``
clamped: the last edge is the far clamp's) and the reaction ``R``. A Newton step solves the
bordered system ``[[H_L, A^T], [A, 0]] [d; u] = [-g; -miss]`` by its Schur complement: with
the LDL^T factors of the tridiagonal ``H_L``, ``S = A H_L^-1 A^T`` (2x2),
``u = S^-1 (miss - A H_L^-1 g)``, ``d = -H_L^-1 (g + A^T u)``, ``R <- R - u``.

The path's geometry is the array ``path = (p0x, p0y, p1x, p1y, alpha0, alpha1)``: the far end
goes from ``p0`` to ``p1`` (and its angle from ``alpha0`` to ``alpha1``) for the parameter
``t`` in ``[0, 1]``, and the loads rise for ``t`` in ``[1, 2]``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rodbench.model._inextensible_kernels import (
    ROTATION_LIMIT,
    gradient_hessian,
    ldlt_factor,
    ldlt_solve,
    rotated,
)

(GRAD, DIAG, OFF, A0, A1, PIV, HG, HA0, HA1, SIN, COS, THETA, INV) = range(13)
"""Rows of the work array (each ``N`` long)."""
N_WORK = 13
"""Rows of the work array."""
(OK, ITERATIONS, STEPS, FOLD, SMALLEST_PIVOT, NEGATIVE) = range(6)
"""Indices of ``stats`` of :func:`follow`."""
N_STATS = 6


@njit(cache=True)
def turned_back(theta, sin_t, cos_t):
    """Whether a turning angle ``theta_j - theta_{j-1}`` reaches +-pi, or its curvature
    ``2 tan(phi / 2)`` has a denominator ``1 + cos(phi)`` that rounds to zero or below."""
    for j in range(1, theta.size):
        if (abs(theta[j] - theta[j - 1]) >= math.pi
                or 1.0 + cos_t[j] * cos_t[j - 1] + sin_t[j] * sin_t[j - 1] <= 0.0):
            return True
    return False


@njit(cache=True)
def assemble(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale, reuse, work,
             miss):
    """Gradient of the Lagrangian, the free block of ``H_L`` and ``A`` at ``(theta, R, t)``
    into ``work``, the far end's miss into ``miss``; returns the moment scale of the
    convergence test (module docstring of :mod:`rodbench.model.held`), or -1 where an
    edge turns back on the one before (:func:`turned_back`: the bending energy is infinite
    there, and nothing is assembled). With ``reuse`` (``work`` holds the assembly of a nearby
    state, as in a Newton solve after its first step), an edge angle that moved by at most
    :data:`~rodbench.model._inextensible_kernels.ROTATION_LIMIT` has its sine and cosine
    updated by :func:`~rodbench.model._inextensible_kernels.rotated` instead of calling sin
    and cos."""
    move = min(t, 1.0)
    lam = max(t - 1.0, 0.0)
    th = work[THETA, :theta.size]
    m = theta.size - 1
    sin_t, cos_t = work[SIN, :m + 1], work[COS, :m + 1]
    sx = 0.0
    sy = 0.0
    for j in range(m + 1):
        angle = theta[j]
        if clamped and j == m:
            angle = path[4] + move * (path[5] - path[4])
        d = angle - th[j]
        th[j] = angle
        if reuse and abs(d) <= ROTATION_LIMIT:
            sin_t[j], cos_t[j] = rotated(sin_t[j], cos_t[j], d)
        else:
            sin_t[j] = math.sin(angle)
            cos_t[j] = math.cos(angle)
        sx += cos_t[j]
        sy += sin_t[j]
    if turned_back(th, sin_t, cos_t):
        return -1.0
    grad, diag, off = work[GRAD, :m], work[DIAG, :m], work[OFF, :max(m - 1, 0)]
    tau_max = gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off)
    for k in range(m):
        grad[k] += r[0] * sin_t[k + 1] - r[1] * cos_t[k + 1]
        diag[k] += r[0] * cos_t[k + 1] + r[1] * sin_t[k + 1]
    for k in range(free):
        work[A0, k] = -sin_t[k + 1]
        work[A1, k] = cos_t[k + 1]
    miss[0] = sx - (path[0] + move * (path[2] - path[0]))
    miss[1] = sy - (path[1] + move * (path[3] - path[1]))
    return load_scale + tau_max + abs(r[0]) + abs(r[1])


@njit(cache=True)
def schur(free, work):
    """Factor ``H_L`` (pivots into ``work[PIV]``), ``H_L^-1 A^T`` into ``work[HA0]``,
    ``work[HA1]``; returns ``(S00, S01, S11, smallest pivot)`` with ``S = A H_L^-1 A^T``."""
    diag, off, piv = work[DIAG, :free], work[OFF, :max(free - 1, 0)], work[PIV, :free]
    smallest = ldlt_factor(diag, off, 0.0, piv)
    if smallest == 0.0 or not math.isfinite(smallest):
        return 0.0, 0.0, 0.0, 0.0
    inv = work[INV, :free]
    ldlt_solve(off, piv, inv, work[A0, :free], work[HA0, :free])
    ldlt_solve(off, piv, inv, work[A1, :free], work[HA1, :free])
    s00 = s01 = s10 = s11 = 0.0
    for k in range(free):
        s00 += work[A0, k] * work[HA0, k]
        s01 += work[A0, k] * work[HA1, k]
        s10 += work[A1, k] * work[HA0, k]
        s11 += work[A1, k] * work[HA1, k]
    return s00, 0.5 * (s01 + s10), s11, smallest


@njit(cache=True)
def inertia(free, work):
    """Negative eigenvalues of the bordered matrix, ``neg(H_L) + pos(S)`` (Haynsworth), or -1
    where ``H_L`` is singular; and the smallest |pivot| over the largest |diagonal entry|.
    Call after :func:`assemble`."""
    s00, s01, s11, smallest = schur(free, work)
    if smallest == 0.0:
        return -1, 0.0
    negative = 0
    low = math.inf
    top = 1e-300
    for k in range(free):
        if work[PIV, k] < 0.0:
            negative += 1
        low = min(low, abs(work[PIV, k]))
        top = max(top, abs(work[DIAG, k]))
    mean = 0.5 * (s00 + s11)
    radius = math.sqrt((0.5 * (s00 - s11)) ** 2 + s01 * s01)
    negative += int(mean + radius > 0.0) + int(mean - radius > 0.0)
    return negative, low / top


@njit(cache=True)
def newton_held(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale, tol, max_iter,
                max_step, warm, work):
    """Equilibrium of a held rod at path parameter ``t``: the bordered Newton of the module
    docstring, in place on ``theta[1:free+1]`` and the reaction ``r``; returns ``(converged,
    iterations)``. A step longer than ``max_step`` radians is scaled down. ``warm``: ``work``
    holds an assembly already (of any state), whose sines and cosines the first one updates.
    Converged, ``work`` holds the assembly (:func:`assemble`) at the final state, ready for
    :func:`inertia`."""
    miss = np.empty(2)
    n_edges = theta.size
    for it in range(max_iter + 1):
        scale = assemble(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale,
                         warm or it > 0, work, miss)
        if scale < 0.0:
            return False, it
        residual = max(abs(miss[0]), abs(miss[1])) / n_edges
        for k in range(free):
            residual = max(residual, abs(work[GRAD, k]) / scale)
        if residual <= tol:
            return True, it
        if it == max_iter:
            break
        s00, s01, s11, smallest = schur(free, work)
        if smallest == 0.0:
            return False, it
        det = s00 * s11 - s01 * s01
        if det == 0.0 or not math.isfinite(det):
            return False, it
        ldlt_solve(work[OFF, :max(free - 1, 0)], work[PIV, :free], work[INV, :free],
                   work[GRAD, :free], work[HG, :free])
        q0 = miss[0]
        q1 = miss[1]
        for k in range(free):
            q0 -= work[A0, k] * work[HG, k]
            q1 -= work[A1, k] * work[HG, k]
        u0 = (s11 * q0 - s01 * q1) / det
        u1 = (s00 * q1 - s01 * q0) / det
        longest = 1e-300
        for k in range(free):
            work[HG, k] = -work[HG, k] - work[HA0, k] * u0 - work[HA1, k] * u1
            longest = max(longest, abs(work[HG, k]))
        shrink = min(1.0, max_step / longest)
        for k in range(free):
            theta[k + 1] += shrink * work[HG, k]
        r[0] -= shrink * u0
        r[1] -= shrink * u1
    return False, max_iter


@njit(cache=True)
def stable(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale, work):
    """``(negative eigenvalues of the bordered matrix, smallest relative pivot)`` at
    ``(theta, R, t)``: stable exactly where the count is 2 (-1 where an edge turns back)."""
    miss = np.empty(2)
    if assemble(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale, False, work,
                miss) < 0.0:
        return -1, 0.0
    return inertia(free, work)


@njit(cache=True)
def follow(theta, r, kappabar, b, v, h, path, clamped, free, load_scale, tol, max_iter,
           max_step, max_path_step, max_correction, fold_step, stats):
    """The continuation of :mod:`rodbench.model.held` from ``t = 0`` to ``t = 2``, in
    place on ``theta`` and ``r`` (the last stable state accepted): a secant predictor, the
    bordered Newton as corrector, a step accepted only where the correction stays within
    ``max_correction`` radians and the equilibrium is stable; the step grows by 1.5 up to
    ``max_path_step`` after a success and halves after a failure, and below ``fold_step`` the
    path ends in a fold. Fills ``stats`` (:data:`OK`, :data:`ITERATIONS`, :data:`STEPS`,
    :data:`FOLD` (the parameter, NaN where it reached ``t = 2``), :data:`SMALLEST_PIVOT`,
    :data:`NEGATIVE` at the last state)."""
    work = np.zeros((N_WORK, theta.size + 1))
    prev_theta = theta.copy()
    prev_r = r.copy()
    trial = theta.copy()
    trial_r = r.copy()
    predicted = theta.copy()
    have_previous = False
    t = 0.0
    t_prev = 0.0
    dt = max_path_step
    iterations = 0
    steps = 0
    fold = math.nan
    while t < 2.0 and steps < 100000:
        steps += 1
        target = min(2.0, t + dt)
        ratio = (target - t) / (t - t_prev) if have_previous else 0.0
        for k in range(theta.size):
            trial[k] = theta[k] + ratio * (theta[k] - prev_theta[k])
        trial_r[0] = r[0] + ratio * (r[0] - prev_r[0])
        trial_r[1] = r[1] + ratio * (r[1] - prev_r[1])
        predicted[:] = trial
        ok, its = newton_held(trial, trial_r, target, kappabar, b, v, h, path, clamped, free,
                              load_scale, tol, max_iter, max_step, steps > 1, work)
        iterations += its
        correction = 0.0
        for k in range(theta.size):
            correction = max(correction, abs(trial[k] - predicted[k]))
        if ok and correction <= max_correction:
            # the converged Newton's last assembly is that of the trial state
            negative, _ = inertia(free, work)
            if negative == 2:
                prev_theta[:] = theta
                prev_r[:] = r
                t_prev = t
                theta[:] = trial
                r[:] = trial_r
                t = target
                have_previous = True
                dt = min(1.5 * dt, max_path_step)
                continue
        dt *= 0.5
        if dt < fold_step:
            fold = t
            break
    negative, pivot = stable(theta, r, t, kappabar, b, v, h, path, clamped, free, load_scale,
                             work)
    stats[OK] = 1.0 if math.isnan(fold) else 0.0
    stats[ITERATIONS] = iterations
    stats[STEPS] = steps
    stats[FOLD] = fold
    stats[SMALLEST_PIVOT] = pivot
    stats[NEGATIVE] = negative
    return t
