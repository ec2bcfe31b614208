"""Numba kernels of the static solver for clamped-free scenes (docs/physics.md, section 10).

Unknowns are the edge angles ``theta_1..theta_{N-2}`` (``theta_0`` is clamped). In units of
``dl`` and ``EI / dl`` (``EI`` of the reference rod) the energy at load fraction ``lam`` is

    E = sum_{i=1}^{N-2} 1/2 b_i (kappa_i - kappabar_i)^2
        + lam sum_{j=0}^{N-2} (V_j sin(theta_j) - H_j cos(theta_j)),

``b_i`` the stiffness of node i, ``V_j`` the downward and ``H_j`` the horizontal load beyond
edge j (:meth:`rodbench.model.scene.Scene.loads`). Its gradient and tridiagonal Hessian:

    dE/dtheta_j = tau_j - tau_{j+1} + lam (V_j cos(theta_j) + H_j sin(theta_j)),
    tau_i = b_i (kappa_i - kappabar_i) s_i,  s_i = 1 + kappa_i^2 / 4,  tau_{N-1} = 0,
    H = J^T diag(c) J + diag(lam (H_j cos(theta_j) - V_j sin(theta_j))),
    c_i = b_i s_i (s_i + (kappa_i - kappabar_i) kappa_i / 2).

With ``b = 1``, ``H = 0`` and ``V_j = gamma W_j`` this is the default scene's energy
(:mod:`rodbench.model._inextensible_kernels`), whose small tridiagonal kernels are reused.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rodbench.model._inextensible_kernels import (
    ROUNDOFF_STEP,
    ROUNDOFF_TOL,
    curvature,
    edge_trig,
    ldlt_factor,
    ldlt_solve,
)
from rodbench.model._scene_branch_kernels import BOX_ROWS, branch_certificate

MAX_ESCAPES = 8
"""Saddle escapes of one non-strict Newton solve."""
MAX_LOAD_STEP = 0.25
"""Largest load step of :func:`continuation`, a fraction of the full load."""
MAX_SCENE_PREDICTOR = 0.3
"""Largest edge-angle change, radians, of one tangent predictor of the scene's
:func:`continuation`; with :data:`MAX_CORRECTION` it keeps a step on its branch (the
default scene's adaptive continuation has the looser
:data:`~rodbench.model._inextensible_kernels.MAX_ADAPTIVE_PREDICTOR`)."""
MAX_CORRECTION = 0.1
"""Largest edge-angle change, radians, the corrector may make to the prediction."""
FOLD_STEP = 1e-6
"""Load step below which the continuation calls the end of the stable branch a fold."""

(CONVERGED, STABLE, ITERATIONS, RESIDUAL, CONTINUATION_STEPS, SMALLEST_PIVOT, FOLD_LOAD,
 CERTIFICATE) = range(8)
"""Indices of ``stats`` of :func:`solve_one_scene`."""
N_STATS = 8
"""Entries of ``stats``."""
N_WORK = 11
"""Rows of the work array: gradient, diagonal, off-diagonal, pivots, step, trial angles, sines
and cosines of the current and of the trial angles, right-hand side."""


@njit(cache=True)
def energy(theta, kappabar, b, v, h, lam, sin_t, cos_t):
    """Total energy at edge angles ``theta`` and load fraction ``lam``; fills ``sin_t``,
    ``cos_t`` with their sines and cosines. ``inf`` once a turning angle reaches +-pi."""
    edge_trig(theta, sin_t, cos_t)
    e = 0.0
    for j in range(theta.size):
        e += lam * (v[j] * sin_t[j] - h[j] * cos_t[j])
    for i in range(1, theta.size):
        if abs(theta[i] - theta[i - 1]) >= math.pi:
            return math.inf
        d = curvature(sin_t[i], cos_t[i], sin_t[i - 1], cos_t[i - 1]) - kappabar[i - 1]
        e += 0.5 * b[i - 1] * d * d
    return e


@njit(cache=True)
def gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off):
    """Gradient and tridiagonal Hessian over ``theta[1:]`` (module docstring) from the edge
    angles' sines and cosines; returns the largest ``|tau_i|``."""
    m = sin_t.size - 1
    tau_next = 0.0
    c_next = 0.0
    tau_max = 0.0
    for j in range(m, 0, -1):
        k = curvature(sin_t[j], cos_t[j], sin_t[j - 1], cos_t[j - 1])
        s = 1.0 + 0.25 * k * k
        d = k - kappabar[j - 1]
        tau = b[j - 1] * d * s
        c = b[j - 1] * s * (s + 0.5 * d * k)
        grad[j - 1] = tau - tau_next + lam * (v[j] * cos_t[j] + h[j] * sin_t[j])
        diag[j - 1] = c + c_next + lam * (h[j] * cos_t[j] - v[j] * sin_t[j])
        if j < m:
            off[j - 1] = -c_next
        tau_max = max(tau_max, abs(tau))
        tau_next = tau
        c_next = c
    return tau_max


@njit(cache=True)
def load_scale(v, h):
    """The largest load beyond an edge, ``max_j |V_j| + |H_j|``: the moment scale of the loads."""
    scale = 0.0
    for j in range(v.size):
        scale = max(scale, abs(v[j]) + abs(h[j]))
    return scale


@njit(cache=True)
def escape_saddle(theta, kappabar, b, v, h, lam, e0, work):
    """Step from a saddle along a direction of negative curvature read off ``L D L^T`` in the
    work array (``d`` solving ``L^T d = e_k`` at the most negative pivot has
    ``d^T H d = D_k < 0``); True if the energy fell (``theta`` and its trig then updated)."""
    m = theta.size - 1
    grad, off, piv, step, trial = work[0, :m], work[2, : max(m - 1, 0)], work[3, :m], \
        work[4, :m], work[5]
    k = 0
    for i in range(m):
        if piv[i] < piv[k]:
            k = i
    step[:] = 0.0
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
            work[6][:] = work[8]
            work[7][:] = work[9]
            return True
        alpha *= 0.5
    return False


@njit(cache=True)
def newton_scene(theta, kappabar, b, v, h, lam, tol, max_iter, strict, stable_tol, work):
    """Minimise the scene's energy at load fraction ``lam`` from ``theta`` (in place), damped
    Newton.

    Rows 6 and 7 of ``work`` must hold the sines and cosines of ``theta`` on entry, and hold
    those of the final iterate on return, with the gradient, the Hessian and (on convergence)
    its unshifted LDL^T factors in rows 0 to 3.

    Each step solves ``(H + shift I) p = -g`` with the smallest shift that makes the matrix
    positive definite, then backtracks on the energy (Armijo). With ``strict`` a Hessian that
    is not positive definite ends the solve unconverged (so a continuation keeps to its
    branch); without it a saddle is left along negative curvature. Converged when
    ``max|g| <= tol (1 + max|tau| + lam max_j(|V_j| + |H_j|))``, or at a round-off-level step.

    Returns ``(converged, iterations, residual, pivot)``, ``pivot`` the smallest LDL^T pivot
    of the unshifted Hessian over its largest diagonal entry (``-inf`` unless converged).
    """
    m = theta.size - 1
    grad, diag, off = work[0, :m], work[1, :m], work[2, : max(m - 1, 0)]
    piv, step, trial, rhs = work[3, :m], work[4, :m], work[5], work[10, :m]
    sin_t, cos_t, sin_n, cos_n = work[6], work[7], work[8], work[9]
    e0 = energy(theta, kappabar, b, v, h, lam, sin_n, cos_n)
    loads = lam * load_scale(v, h)
    slack = 1e-13 * (1.0 + abs(e0) + loads * theta.size)
    residual = math.inf
    escapes = 0
    for it in range(max_iter + 1):
        tau_max = gradient_hessian(sin_t, cos_t, kappabar, b, v, h, lam, grad, diag, off)
        gmax = 0.0
        dmax = 1e-300
        for i in range(m):
            gmax = max(gmax, abs(grad[i]))
            dmax = max(dmax, abs(diag[i]))
        residual = gmax / (1.0 + tau_max + loads)
        if residual <= tol:
            pivot = ldlt_factor(diag, off, 0.0, piv) / dmax
            if strict or pivot > stable_tol or escapes == MAX_ESCAPES or it == max_iter:
                return True, it, residual, pivot
            escapes += 1
            if not escape_saddle(theta, kappabar, b, v, h, lam, e0, work):
                return True, it, residual, pivot
            e0 = energy(theta, kappabar, b, v, h, lam, sin_n, cos_n)
            continue
        if it == max_iter:
            break
        shift = 0.0
        while ldlt_factor(diag, off, shift, piv) <= 1e-12 * dmax:
            if strict:
                return False, it, residual, -math.inf
            shift = max(2.0 * shift, 1e-6 * dmax + 1e-12)
        for i in range(m):
            rhs[i] = -grad[i]
        ldlt_solve(off, piv, rhs, step)
        slope = 0.0
        smax = 0.0
        tmax = 1.0
        for i in range(m):
            slope += grad[i] * step[i]
            smax = max(smax, abs(step[i]))
            tmax = max(tmax, abs(theta[i + 1]))
        if shift == 0.0 and smax <= ROUNDOFF_STEP * tmax and residual <= ROUNDOFF_TOL:
            return True, it, residual, ldlt_factor(diag, off, 0.0, piv) / dmax
        alpha = 1.0
        accepted = False
        e1 = e0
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


@njit(cache=True)
def tangent(v, h, work, out):
    """The branch tangent ``dtheta / dlam = -H^-1 (V cos(theta) + H sin(theta))`` with the
    Hessian's factors and the angles' trig that a converged :func:`newton_scene` left in ``work``;
    returns the largest ``|out|``."""
    m = out.size
    off, piv, rhs = work[2, : max(m - 1, 0)], work[3, :m], work[10, :m]
    sin_t, cos_t = work[6], work[7]
    for i in range(m):
        rhs[i] = -(v[i + 1] * cos_t[i + 1] + h[i + 1] * sin_t[i + 1])
    ldlt_solve(off, piv, rhs, out)
    smax = 0.0
    for i in range(m):
        smax = max(smax, abs(out[i]))
    return smax


@njit(cache=True)
def continuation(theta, kappabar, b, v, h, tol, max_iter, stable_tol, work):
    """Follow the stable equilibrium from the natural shape (``lam = 0``) to full load.

    Natural-parameter continuation in ``lam``: a tangent predictor (at most
    :data:`MAX_SCENE_PREDICTOR` radians and :data:`MAX_LOAD_STEP` of load), a strict Newton
    corrector; a step is accepted when the corrector converges to a stable equilibrium
    within :data:`MAX_CORRECTION` of the prediction (the step then grows by 1.5), else it
    halves. Below :data:`FOLD_STEP` the stable branch has ended in a fold: the load fraction
    is recorded and a non-strict descent at a load 1e-3 larger finds a shape the rod may snap
    to. Returns ``(reached_full_load, iterations, steps, fold_load)``, ``fold_load`` NaN when
    there is no fold.
    """
    m = theta.size - 1
    slope = np.empty(m)
    saved = theta.copy()
    predicted = theta.copy()
    fold_load = math.nan
    lam, dlam = 0.0, MAX_LOAD_STEP
    edge_trig(theta, work[6], work[7])
    ok, iterations, _, pivot = newton_scene(theta, kappabar, b, v, h, 0.0, tol, max_iter, True,
                                            stable_tol, work)
    smax = tangent(v, h, work, slope) if ok and pivot > stable_tol else -1.0
    steps = 0
    while ok and lam < 1.0 and steps < 10000:
        steps += 1
        saved[:] = theta
        lam_step = min(dlam, 1.0 - lam)
        if smax >= 0.0:
            lam_step = min(lam_step, MAX_SCENE_PREDICTOR / max(smax, 1e-300))
            for i in range(m):
                theta[i + 1] = saved[i + 1] + lam_step * slope[i]
        predicted[:] = theta
        target = 1.0 if lam + lam_step >= 1.0 - 1e-12 else lam + lam_step
        edge_trig(theta, work[6], work[7])
        ok, its, _, pivot = newton_scene(theta, kappabar, b, v, h, target, tol, max_iter,
                                         True, stable_tol, work)
        iterations += its
        correction = 0.0
        for i in range(1, theta.size):
            correction = max(correction, abs(theta[i] - predicted[i]))
        if ok and pivot > stable_tol and correction <= MAX_CORRECTION:
            lam = target
            dlam = min(1.5 * lam_step, MAX_LOAD_STEP)
            smax = tangent(v, h, work, slope)
            continue
        theta[:] = saved
        dlam = 0.5 * lam_step
        ok = True
        if dlam < FOLD_STEP:
            if math.isnan(fold_load):
                fold_load = lam
            lam = min(1.0, lam + 1e-3)
            dlam = MAX_LOAD_STEP
            edge_trig(theta, work[6], work[7])
            ok, its, _, pivot = newton_scene(theta, kappabar, b, v, h, lam, tol,
                                             20 * max_iter, False, stable_tol, work)
            iterations += its
            smax = tangent(v, h, work, slope) if ok and pivot > stable_tol else -1.0
    return ok and lam >= 1.0, iterations, steps, fold_load


@njit(cache=True, nogil=True)
def solve_one_scene(natural, theta0, b, v, h, tol, max_iter, stable_tol, certify, turning,
                    xy, stats):
    """Static equilibrium of one clamped-free scene into ``turning`` (N-2) and ``xy`` (N, 2).

    The equilibrium is the stable one the loads reach when raised together from zero. Where
    the branch certificate (:mod:`rodbench.model._scene_branch_kernels`; tried when
    ``certify``) proves it unique at every load, a strict full-load Newton from the natural
    shape finds it; elsewhere (or where that Newton fails) :func:`continuation` follows the
    branch from the natural shape. A final Newton solve at full load checks the answer.
    ``stats`` receives the entries named by :data:`CONVERGED` ... :data:`CERTIFICATE`.
    """
    m = natural.size
    theta = np.empty(m + 1)
    kappabar = np.empty(m)
    theta[0] = theta0
    for i in range(m):
        kappabar[i] = 2.0 * math.tan(0.5 * natural[i])
        theta[i + 1] = theta[i] + natural[i]
    work = np.zeros((N_WORK, m + 1))
    certificate = -math.inf
    if certify:
        scratch = np.empty((2 * BOX_ROWS, m))
        edge_trig(theta, work[6], work[7])
        certificate = branch_certificate(theta[1:], work[7, 1:], work[6, 1:], kappabar, b, v, h,
                                         scratch[:BOX_ROWS], scratch[BOX_ROWS:])
    ok, its, steps, fold_load = False, 0, 0, math.nan
    if certificate > 0.0:
        start = theta.copy()
        edge_trig(theta, work[6], work[7])
        ok, its, _, pivot = newton_scene(theta, kappabar, b, v, h, 1.0, tol, max_iter, True,
                                         stable_tol, work)
        ok = ok and pivot > stable_tol
        if not ok:
            theta[:] = start
    if not ok:
        _, its2, steps, fold_load = continuation(theta, kappabar, b, v, h, tol, max_iter,
                                                 stable_tol, work)
        its += its2
    edge_trig(theta, work[6], work[7])
    ok, its2, residual, pivot = newton_scene(theta, kappabar, b, v, h, 1.0, tol, max_iter,
                                             False, stable_tol, work)
    sin_t, cos_t = work[6], work[7]
    xy[0, 0] = 0.0
    xy[0, 1] = 0.0
    for j in range(m + 1):
        if j > 0:
            turning[j - 1] = theta[j] - theta[j - 1]
        xy[j + 1, 0] = xy[j, 0] + cos_t[j]
        xy[j + 1, 1] = xy[j, 1] + sin_t[j]
    stats[CONVERGED] = 1.0 if ok else 0.0
    stats[STABLE] = 1.0 if (ok and pivot > stable_tol) else 0.0
    stats[ITERATIONS] = its + its2
    stats[RESIDUAL] = residual
    stats[CONTINUATION_STEPS] = steps
    stats[SMALLEST_PIVOT] = pivot
    stats[FOLD_LOAD] = fold_load
    stats[CERTIFICATE] = certificate


@njit(cache=True)
def equilibrium_check(theta, kappabar, b, v, h):
    """``(relative residual, smallest relative pivot)`` of the full-load energy at ``theta``,
    as in :func:`newton_scene`: the pivot is positive exactly when ``theta`` is a strict minimum."""
    m = theta.size - 1
    work = np.zeros((N_WORK, theta.size))
    grad, diag, off, piv = work[0, :m], work[1, :m], work[2, : max(m - 1, 0)], work[3, :m]
    edge_trig(theta, work[6], work[7])
    tau_max = gradient_hessian(work[6], work[7], kappabar, b, v, h, 1.0, grad, diag, off)
    gmax = 0.0
    dmax = 1e-300
    for i in range(m):
        gmax = max(gmax, abs(grad[i]))
        dmax = max(dmax, abs(diag[i]))
    return gmax / (1.0 + tau_max + load_scale(v, h)), ldlt_factor(diag, off, 0.0, piv) / dmax
