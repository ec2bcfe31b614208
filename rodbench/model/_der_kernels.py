"""Numba kernels of the extensible dynamic discrete-elastic-rod (DER) model (paper sec. 2.1).

Planar rod, no twist. Units: lengths ``dl``, energies ``EI / dl``, masses ``rho A dl``, time
``T = sqrt(rho A dl^4 / EI)``. The unknowns are the coordinates of nodes ``2..F-1`` (nodes 0 and
1 are clamped, paper assumptions 1-2), ``n = 2 (F - 2)`` degrees of freedom ordered
``x_2, y_2, x_3, y_3, ...``. ``F = N`` for a free far end; a held far end fixes node ``N-1``
(pinned, ``F = N - 1``) or, clamped, its whole last edge, nodes ``N-2`` and ``N-1``
(``F = N - 2``). The kernels read ``F`` off the length of the gradient, ``n / 2 + 2``.
The potential is

    E = sum_{i=0}^{N-2} 1/2 k_s a_i (|e^i| - 1)^2                  (paper eq. 1)
      + sum_{i=1}^{N-2} 1/2 b_i (kappa_i - kappabar_i)^2            (paper eq. 2)
      + sum_k (g_k y_k - F_k . X_k),

``k_s = EA dl^2 / EI``, ``kappa_i = 2 tan(phi_i / 2) = 2 (e^{i-1} x e^i) / (|e^{i-1}| |e^i| +
e^{i-1} . e^i)`` with ``phi_i`` the signed angle from ``e^{i-1}`` to ``e^i``. In the default
scene the stiffness factors are ``a_i = b_i = 1``, the weights ``g_k = gamma m_k`` with lumped
masses ``m_k = 1`` (interior) and ``1/2`` (free end), ``gamma = (dl / L_gb)^3 / 2``, and there
are no point forces ``F_k``; a scene (docs/physics.md, section 10) sets them per edge and
node (``stretch`` ``a``, ``bend`` ``b``, ``weight`` ``g``, ``force`` ``F``).

A stretching term couples two nodes and a bending term three, so the Hessian over the
``n`` coordinates is a symmetric band matrix of half-bandwidth 5. It is stored in upper band
form: ``band[i, d] = H[i, i + d]`` for ``d = 0..5``. The kernels are small and allocation-light;
:mod:`rodbench.model.der` wraps and checks them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

BW = 5
"""Half-bandwidth of the Hessian over the free coordinates."""


@njit(cache=True)
def node_masses(n_nodes):
    """Lumped masses ``m_k`` of nodes ``0..N-1``: 1 inside, 1/2 at the free end.

    The masses of the clamped nodes 0 and 1 never enter the equations.
    """
    m = np.ones(n_nodes)
    m[n_nodes - 1] = 0.5
    return m


@njit(cache=True)
def natural_positions(natural, theta0, xy):
    """Node coordinates of the natural shape (unit edges, node 0 at the origin) into ``xy``.

    ``natural`` holds the ``N - 2`` natural turning angles, ``xy`` has shape ``(N, 2)``.
    """
    th = theta0
    xy[0, 0] = 0.0
    xy[0, 1] = 0.0
    for j in range(natural.size + 1):
        if j > 0:
            th += natural[j - 1]
        xy[j + 1, 0] = xy[j, 0] + math.cos(th)
        xy[j + 1, 1] = xy[j, 1] + math.sin(th)


@njit(cache=True)
def turning_from_positions(xy, turning):
    """Signed turning angles ``phi_i = atan2(e^{i-1} x e^i, e^{i-1} . e^i)``, ``i = 1..N-2``."""
    for i in range(1, xy.shape[0] - 1):
        ax = xy[i, 0] - xy[i - 1, 0]
        ay = xy[i, 1] - xy[i - 1, 1]
        bx = xy[i + 1, 0] - xy[i, 0]
        by = xy[i + 1, 1] - xy[i, 1]
        turning[i - 1] = math.atan2(ax * by - ay * bx, ax * bx + ay * by)


@njit(cache=True)
def potential(xy, kappabar, ks, weight, bend, stretch, force):
    """Total potential ``E_s + E_b + E_g`` (paper eq. 1-2 plus the loads) at ``xy``.

    Returns ``inf`` when a turning angle reaches +-pi (``kappa`` infinite) or an edge
    collapses to zero length.
    """
    n_nodes = xy.shape[0]
    e = 0.0
    for j in range(n_nodes - 1):
        ex = xy[j + 1, 0] - xy[j, 0]
        ey = xy[j + 1, 1] - xy[j, 1]
        strain = math.sqrt(ex * ex + ey * ey) - 1.0
        e += 0.5 * ks * stretch[j] * strain * strain
    for i in range(1, n_nodes - 1):
        ax = xy[i, 0] - xy[i - 1, 0]
        ay = xy[i, 1] - xy[i - 1, 1]
        bx = xy[i + 1, 0] - xy[i, 0]
        by = xy[i + 1, 1] - xy[i, 1]
        den = math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by)) + ax * bx + ay * by
        if not den > 0.0:
            return math.inf
        d = 2.0 * (ax * by - ay * bx) / den - kappabar[i - 1]
        e += 0.5 * bend[i - 1] * d * d
    for k in range(2, n_nodes):
        e += weight[k] * xy[k, 1]
    for k in range(2, n_nodes):
        e -= force[k, 0] * xy[k, 0] + force[k, 1] * xy[k, 1]
    return e


@njit(cache=True, inline="always")
def _add_block(band, a, b, hxx, hxy, hyx, hyy):
    """Add the 2x2 block ``d^2E / dX_a dX_b`` (``a <= b``, node indices) to the band.

    Rows and columns of the clamped nodes 0 and 1 and of held nodes (``b >= F``) are dropped;
    for ``a == b`` only the upper triangle is stored (``hxy == hyx``).
    """
    if a < 2 or 2 * (b - 2) >= band.shape[0]:
        return
    ia = 2 * (a - 2)
    ib = 2 * (b - 2)
    if a == b:
        band[ia, 0] += hxx
        band[ia, 1] += hxy
        band[ia + 1, 0] += hyy
    else:
        band[ia, ib - ia] += hxx
        band[ia, ib + 1 - ia] += hxy
        band[ia + 1, ib - ia - 1] += hyx
        band[ia + 1, ib - ia] += hyy


@njit(cache=True, inline="always")
def _add_grad(grad, k, gx, gy):
    """Add ``dE/dX_k`` to the gradient over the free coordinates (skips clamped and held
    nodes)."""
    if k >= 2 and 2 * (k - 2) < grad.size:
        grad[2 * (k - 2)] += gx
        grad[2 * (k - 2) + 1] += gy


@njit(cache=True)
def gradient_hessian(xy, kappabar, ks, weight, bend, stretch, force, grad, band, want_hessian):
    """Gradient and banded Hessian of the potential over the free coordinates.

    Stretching of edge ``e = X_{j+1} - X_j`` (paper eq. 1), with ``l = |e|``, ``t = e / l``:
    ``dE/dX_{j+1} = k_s (l - 1) t`` and the block ``k_s [(1 - 1/l) I + t t^T / l]`` enters the
    Hessian as ``[[H, -H], [-H, H]]``.

    Bending at node ``i`` (paper eq. 2) through ``phi = theta(b) - theta(a)``, ``a = e^{i-1}``,
    ``b = e^i``: with ``s = dkappa/dphi = 1 + kappa^2 / 4`` and ``d = kappa - kappabar``,
    ``grad E = d s grad(phi)`` and ``hess E = s (s + d kappa / 2) grad(phi) grad(phi)^T +
    d s hess(phi)``, where ``grad theta(a) = (-a_y, a_x) / |a|^2`` and ``hess theta(a) =
    [[2 a_x a_y, a_y^2 - a_x^2], [a_y^2 - a_x^2, -2 a_x a_y]] / |a|^4``.

    The stiffness factors ``stretch`` and ``bend`` multiply each term; the weights add ``g_k``
    to each ``dE/dy_k``, the point forces ``-F_k`` to ``dE/dX_k``, and neither anything to the
    Hessian. ``band`` is only filled when ``want_hessian``. ``grad`` (and ``band``) cover the
    free nodes ``2..F-1``, ``F = grad.size / 2 + 2``. Returns the largest stretching strain
    ``max ||e| - 1|``.
    """
    n_nodes = xy.shape[0]
    free = grad.size // 2 + 2
    grad[:] = 0.0
    if want_hessian:
        band[:, :] = 0.0
    max_strain = 0.0
    for j in range(n_nodes - 1):
        ex = xy[j + 1, 0] - xy[j, 0]
        ey = xy[j + 1, 1] - xy[j, 1]
        ln = math.sqrt(ex * ex + ey * ey)
        tx = ex / ln
        ty = ey / ln
        kj = ks * stretch[j]
        f = kj * (ln - 1.0)
        max_strain = max(max_strain, abs(ln - 1.0))
        _add_grad(grad, j + 1, f * tx, f * ty)
        _add_grad(grad, j, -f * tx, -f * ty)
        if want_hessian:
            g = kj * (1.0 - 1.0 / ln)
            q = kj / ln
            hxx = g + q * tx * tx
            hxy = q * tx * ty
            hyy = g + q * ty * ty
            _add_block(band, j, j, hxx, hxy, hxy, hyy)
            _add_block(band, j + 1, j + 1, hxx, hxy, hxy, hyy)
            _add_block(band, j, j + 1, -hxx, -hxy, -hxy, -hyy)
    for i in range(1, n_nodes - 1):
        ax = xy[i, 0] - xy[i - 1, 0]
        ay = xy[i, 1] - xy[i - 1, 1]
        bx = xy[i + 1, 0] - xy[i, 0]
        by = xy[i + 1, 1] - xy[i, 1]
        a2 = ax * ax + ay * ay
        b2 = bx * bx + by * by
        kappa = 2.0 * (ax * by - ay * bx) / (math.sqrt(a2 * b2) + ax * bx + ay * by)
        s = 1.0 + 0.25 * kappa * kappa
        d = kappa - kappabar[i - 1]
        ds = bend[i - 1] * d * s
        # grad phi with respect to X_{i-1}, X_i, X_{i+1}
        gax = -ay / a2
        gay = ax / a2
        gbx = -by / b2
        gby = bx / b2
        g0x, g0y = gax, gay
        g1x, g1y = -gax - gbx, -gay - gby
        g2x, g2y = gbx, gby
        _add_grad(grad, i - 1, ds * g0x, ds * g0y)
        _add_grad(grad, i, ds * g1x, ds * g1y)
        _add_grad(grad, i + 1, ds * g2x, ds * g2y)
        if not want_hessian:
            continue
        c = bend[i - 1] * s * (s + 0.5 * d * kappa)
        a4 = a2 * a2
        b4 = b2 * b2
        axx = 2.0 * ax * ay / a4
        axy = (ay * ay - ax * ax) / a4
        bxx = 2.0 * bx * by / b4
        bxy = (by * by - bx * bx) / b4
        # hess theta(a) = [[axx, axy], [axy, -axx]]; hess phi blocks:
        # (i-1,i-1): -A, (i-1,i): A, (i,i): B - A, (i,i+1): -B, (i+1,i+1): B
        _add_block(
            band, i - 1, i - 1,
            c * g0x * g0x - ds * axx, c * g0x * g0y - ds * axy,
            c * g0y * g0x - ds * axy, c * g0y * g0y + ds * axx,
        )  # fmt: skip
        _add_block(
            band, i - 1, i,
            c * g0x * g1x + ds * axx, c * g0x * g1y + ds * axy,
            c * g0y * g1x + ds * axy, c * g0y * g1y - ds * axx,
        )  # fmt: skip
        _add_block(
            band, i - 1, i + 1,
            c * g0x * g2x, c * g0x * g2y, c * g0y * g2x, c * g0y * g2y,
        )  # fmt: skip
        _add_block(
            band, i, i,
            c * g1x * g1x + ds * (bxx - axx), c * g1x * g1y + ds * (bxy - axy),
            c * g1y * g1x + ds * (bxy - axy), c * g1y * g1y - ds * (bxx - axx),
        )  # fmt: skip
        _add_block(
            band, i, i + 1,
            c * g1x * g2x - ds * bxx, c * g1x * g2y - ds * bxy,
            c * g1y * g2x - ds * bxy, c * g1y * g2y + ds * bxx,
        )  # fmt: skip
        _add_block(
            band, i + 1, i + 1,
            c * g2x * g2x + ds * bxx, c * g2x * g2y + ds * bxy,
            c * g2y * g2x + ds * bxy, c * g2y * g2y - ds * bxx,
        )  # fmt: skip
    for k in range(2, free):
        grad[2 * (k - 2) + 1] += weight[k]
    for k in range(2, free):
        grad[2 * (k - 2)] -= force[k, 0]
        grad[2 * (k - 2) + 1] -= force[k, 1]
    return max_strain


@njit(cache=True)
def band_cholesky(band, diag_add, upper):
    """Cholesky ``A = U^T U`` of the symmetric band matrix ``A = band + diag(diag_add)``.

    ``band`` and ``upper`` are in upper band form (``upper[i, d] = U[i, i + d]``); the cost is
    ``O(n BW^2)``. Returns the smallest pivot ``U[i, i]^2`` over the largest diagonal entry of
    ``A``; the matrix is positive definite exactly when every pivot is positive, and the
    factorisation stops (returning that non-positive ratio) at the first pivot that is not.
    """
    n = band.shape[0]
    dmax = 0.0
    for i in range(n):
        dmax = max(dmax, abs(band[i, 0] + diag_add[i]))
    if dmax == 0.0:
        dmax = 1.0
    smallest = math.inf
    for i in range(n):
        s = band[i, 0] + diag_add[i]
        for k in range(max(0, i - BW), i):
            s -= upper[k, i - k] * upper[k, i - k]
        smallest = min(smallest, s / dmax)
        if not s > 0.0:
            return s / dmax
        r = math.sqrt(s)
        upper[i, 0] = r
        for d in range(1, BW + 1):
            j = i + d
            if j >= n:
                upper[i, d] = 0.0
                continue
            s = band[i, d]
            for k in range(max(0, j - BW), i):
                s -= upper[k, i - k] * upper[k, j - k]
            upper[i, d] = s / r
    return smallest


@njit(cache=True)
def band_solve(upper, rhs, out):
    """Solve ``U^T U out = rhs`` with the factor of :func:`band_cholesky` (``O(n BW)``)."""
    n = upper.shape[0]
    for i in range(n):
        s = rhs[i]
        for k in range(max(0, i - BW), i):
            s -= upper[k, i - k] * out[k]
        out[i] = s / upper[i, 0]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for d in range(1, min(BW, n - 1 - i) + 1):
            s -= upper[i, d] * out[i + d]
        out[i] = s / upper[i, 0]


@njit(cache=True)
def _incremental_potential(xy, x_hat, x_old, mass, a_inertia, a_damp, kappabar, ks, loads):
    """``Phi(q) = |q - q_hat|_M^2 / (2 h^2) + c |q - q_old|_M^2 / (2 h) + E(q)``.

    Its stationary points are the solutions of the implicit Euler step (paper eq. 3a with
    ``F_damp = -c M qdot_{k+1}``): ``grad Phi = 0`` is eq. 3a divided by ``h^2``.
    ``a_inertia = 1 / h^2``, ``a_damp = c / h``; ``loads`` is ``(weight, bend, stretch, force)``
    of :func:`potential`.
    """
    e = potential(xy, kappabar, ks, *loads)
    for k in range(2, xy.shape[0]):
        for c in range(2):
            u = xy[k, c] - x_hat[k, c]
            w = xy[k, c] - x_old[k, c]
            e += 0.5 * mass[k] * (a_inertia * u * u + a_damp * w * w)
    return e


@njit(cache=True)
def implicit_step(
    xy, vel, h, damping, kappabar, ks, loads, mass, max_newton, pwork, vwork, band, upper
):
    """One implicit Euler step of paper eq. 3a-3c, in place on ``xy`` and ``vel``.

    Solves ``M dq - h M qdot_k - h^2 (F_int(q_{k+1}) - c M dq / h + F_grav) = 0`` by Newton
    from the predictor ``q_k + h qdot_k``, with the exact banded Jacobian ``M (1/h^2 + c/h) +
    hess E`` factored by :func:`band_cholesky` and a backtracking (Armijo) line search on the
    incremental potential. Converged when a Newton correction is below 1e-10 dl, or (noise
    floor) when it has stopped shrinking while below 1e-7 dl.

    Only the free nodes ``2..F-1`` move (``F = n / 2 + 2`` for the ``n`` entries of a row of
    ``vwork``); held nodes stay where the caller put them for the end of the step, with zero
    velocity.

    Returns ``(ok, newton_iterations)``. On failure (Jacobian not positive definite, line search
    or iteration limit) ``xy`` and ``vel`` are left unchanged, so the caller can retry with a
    smaller ``h``.
    """
    n_nodes = xy.shape[0]
    n = vwork.shape[1]
    free = n // 2 + 2
    x_old = pwork[0]
    x_hat = pwork[1]
    trial = pwork[2]
    grad = vwork[0]
    step = vwork[1]
    diag_add = vwork[2]
    a_inertia = 1.0 / (h * h)
    a_damp = damping / h
    for k in range(n_nodes):
        for c in range(2):
            x_old[k, c] = xy[k, c]
            x_hat[k, c] = xy[k, c] + h * vel[k, c]
            trial[k, c] = x_hat[k, c]
    for k in range(2, free):
        diag_add[2 * (k - 2)] = mass[k] * (a_inertia + a_damp)
        diag_add[2 * (k - 2) + 1] = mass[k] * (a_inertia + a_damp)
    phi0 = _incremental_potential(trial, x_hat, x_old, mass, a_inertia, a_damp, kappabar, ks, loads)
    slack = 1e-14 * (1.0 + abs(phi0))
    prev = math.inf
    ok = False
    it = 0
    while it < max_newton:
        it += 1
        gradient_hessian(trial, kappabar, ks, *loads, grad, band, True)
        for k in range(2, free):
            for c in range(2):
                i = 2 * (k - 2) + c
                grad[i] += mass[k] * (
                    a_inertia * (trial[k, c] - x_hat[k, c]) + a_damp * (trial[k, c] - x_old[k, c])
                )
        if not band_cholesky(band, diag_add, upper) > 0.0:
            break
        for i in range(n):
            grad[i] = -grad[i]
        band_solve(upper, grad, step)
        slope = 0.0
        pmax = 0.0
        for i in range(n):
            slope -= grad[i] * step[i]
            pmax = max(pmax, abs(step[i]))
        alpha = 1.0
        accepted = False
        for _ in range(30):
            for k in range(2, free):
                xy[k, 0] = trial[k, 0] + alpha * step[2 * (k - 2)]
                xy[k, 1] = trial[k, 1] + alpha * step[2 * (k - 2) + 1]
            phi1 = _incremental_potential(
                xy, x_hat, x_old, mass, a_inertia, a_damp, kappabar, ks, loads
            )
            if phi1 <= phi0 + 1e-4 * alpha * slope + slack:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            break
        for k in range(2, free):
            trial[k, 0] = xy[k, 0]
            trial[k, 1] = xy[k, 1]
        phi0 = phi1
        pmax *= alpha
        if pmax <= 1e-10 or (pmax <= 1e-7 and pmax > 0.25 * prev):
            ok = True
            break
        prev = pmax
    if ok:
        for k in range(2, free):
            for c in range(2):
                vel[k, c] = (trial[k, c] - x_old[k, c]) / h
                xy[k, c] = trial[k, c]
    else:
        for k in range(n_nodes):
            for c in range(2):
                xy[k, c] = x_old[k, c]
    return ok, it


TIP_CRITERION_MET = 0
"""Index in the ``stats`` of :func:`relax`: 1 when the free end came to rest, else 0."""
STEPS = 1
"""Index of the number of implicit time steps."""
TIME = 2
"""Index of the simulated time."""
TIP_SPEED = 3
"""Index of the final tip speed."""
NEWTON_ITERATIONS = 4
"""Index of the Newton iterations, all time steps together."""
STEP_HALVINGS = 5
"""Index of the number of time-step halvings."""
STEP_FAILED = 6
"""Index of the failure flag: 1 when a time step failed at the smallest step size."""
STATIC_GRADIENT_MAX = 7
"""Index of the largest static gradient entry at the final state."""
MAX_STRAIN = 8
"""Index of the largest edge strain."""
SMALLEST_PIVOT = 9
"""Index of the smallest Cholesky pivot of the static Hessian over its largest diagonal."""
N_STATS = 10
"""Entries of the ``stats`` array written by :func:`relax`."""


@njit(cache=True)
def relax(
    natural, theta0, gamma, ks, h0, damping, tip_tol, max_steps, min_steps, max_newton, xy, stats
):
    """Dynamic relaxation of the rod from rest in its natural shape (paper sec. 2.1): the
    default scene of :func:`relax_scene`, unit stiffness factors, weights ``gamma m_k``, no
    point forces and a free far end."""
    n_nodes = natural.size + 2
    mass = node_masses(n_nodes)
    weight = np.empty(n_nodes)
    for k in range(n_nodes):
        weight[k] = gamma * mass[k]
    relax_scene(natural, theta0, ks, weight, np.ones(n_nodes - 2), np.ones(n_nodes - 1),
                np.zeros((n_nodes, 2)), mass, n_nodes, np.zeros(6), 0.0, h0, damping, tip_tol,
                max_steps, min_steps, max_newton, xy, stats)


@njit(cache=True)
def hold_far_end(xy, path, free, p):
    """Put the held far end at fraction ``p`` (0 to 1) of its way to the support.

    ``path`` is ``(x_0, y_0, x_1, y_1, alpha_0, alpha_1)``: node ``N-1`` goes along the line
    from ``(x_0, y_0)`` to ``(x_1, y_1)``; clamped (``free == N - 2``) its last edge turns
    from ``alpha_0`` to ``alpha_1`` meanwhile, node ``N-2`` one unit behind it along the edge.
    A free far end (``free == N``) is left alone.
    """
    n_nodes = xy.shape[0]
    if free == n_nodes:
        return
    tip = n_nodes - 1
    xy[tip, 0] = path[0] + p * (path[2] - path[0])
    xy[tip, 1] = path[1] + p * (path[3] - path[1])
    if free == n_nodes - 2:
        alpha = path[4] + p * (path[5] - path[4])
        xy[tip - 1, 0] = xy[tip, 0] - math.cos(alpha)
        xy[tip - 1, 1] = xy[tip, 1] - math.sin(alpha)


@njit(cache=True)
def rest_speed(vel, free):
    """The speed the stopping rule watches: the free end's (paper assumption 4) where the far
    end is free (``free == N``), else the fastest free node's."""
    n_nodes = vel.shape[0]
    if free == n_nodes:
        return math.sqrt(vel[n_nodes - 1, 0] ** 2 + vel[n_nodes - 1, 1] ** 2)
    fastest = 0.0
    for k in range(2, free):
        fastest = max(fastest, math.sqrt(vel[k, 0] ** 2 + vel[k, 1] ** 2))
    return fastest


@njit(cache=True)
def scale_loads(weight, force, lam, weight_now, force_now):
    """``weight_now = lam weight`` and ``force_now = lam force``: the loads at fraction
    ``lam``."""
    for k in range(weight.size):
        weight_now[k] = lam * weight[k]
        force_now[k, 0] = lam * force[k, 0]
        force_now[k, 1] = lam * force[k, 1]


@njit(cache=True)
def relax_scene(natural, theta0, ks, weight, bend, stretch, force, mass, free, path, ramp, h0,
                damping, tip_tol, max_steps, min_steps, max_newton, xy, stats):
    """Dynamic relaxation of the rod from rest in its natural shape (paper sec. 2.1), in a
    scene: ``weight``, ``bend``, ``stretch`` and ``force`` as in :func:`potential`, ``mass``
    the inertial node masses (units ``rho A dl``), ``free`` the first held node ``F`` (``N``:
    the far end is free).

    A held far end follows the path of the static solver (docs/physics.md, section 10) in
    time: over ``0 <= t < ramp`` it is brought from where the natural shape puts it to its
    support (:func:`hold_far_end`, at ``p = t / ramp``) with no load, then over
    ``ramp <= t < 2 ramp`` every load rises linearly from zero (:func:`scale_loads`); with
    ``ramp = 0`` (a free far end) the loads act at once, as the paper's gravity does.

    Implicit Euler steps (:func:`implicit_step`) of nominal size ``h0``; a failed step is
    retried with half the step (down to ``1e-8 h0``), and the step doubles back towards ``h0``
    after each success. Stops once, after ``2 ramp`` and at least ``min_steps`` steps, the
    speed of :func:`rest_speed` falls below ``tip_tol`` (paper assumption 4), or after
    ``max_steps`` steps.

    ``xy`` (N, 2) receives the final node coordinates. ``stats`` receives the entries named
    by :data:`TIP_CRITERION_MET` ... :data:`SMALLEST_PIVOT`: ``static_gradient_max`` is the
    largest entry of
    the gradient of the potential (the static force residual) at the final state and
    ``smallest_pivot`` the smallest Cholesky pivot of its Hessian (no mass term) over its
    largest diagonal entry, or the first non-positive one.
    """
    n_nodes = natural.size + 2
    n = 2 * (free - 2)
    weight_now = np.empty(n_nodes)
    force_now = np.empty((n_nodes, 2))
    loads = (weight_now, bend, stretch, force_now)
    kappabar = np.empty(natural.size)
    for i in range(natural.size):
        kappabar[i] = 2.0 * math.tan(0.5 * natural[i])
    natural_positions(natural, theta0, xy)
    vel = np.zeros((n_nodes, 2))
    pwork = np.zeros((3, n_nodes, 2))
    vwork = np.zeros((3, n))
    band = np.zeros((n, BW + 1))
    upper = np.zeros((n, BW + 1))
    h = h0
    t = 0.0
    steps = 0
    newton_total = 0
    halvings = 0
    failed = False
    tip_speed = math.inf
    met = False
    while steps < max_steps:
        stage = (t + h) / ramp if ramp > 0.0 else 2.0
        hold_far_end(xy, path, free, min(stage, 1.0))
        scale_loads(weight, force, min(max(stage - 1.0, 0.0), 1.0), weight_now, force_now)
        ok, its = implicit_step(
            xy, vel, h, damping, kappabar, ks, loads, mass, max_newton, pwork, vwork, band, upper
        )
        newton_total += its
        if not ok:
            h *= 0.5
            halvings += 1
            if h < 1e-8 * h0:
                failed = True
                break
            continue
        steps += 1
        t += h
        h = min(h0, 2.0 * h)
        tip_speed = rest_speed(vel, free)
        if steps >= min_steps and t >= 2.0 * ramp and tip_speed < tip_tol:
            met = True
            break
    grad = np.empty(n)
    max_strain = gradient_hessian(xy, kappabar, ks, weight, bend, stretch, force, grad, band,
                                  True)
    gmax = 0.0
    for i in range(n):
        gmax = max(gmax, abs(grad[i]))
    pivot = band_cholesky(band, np.zeros(n), upper)
    stats[TIP_CRITERION_MET] = 1.0 if met else 0.0
    stats[STEPS] = steps
    stats[TIME] = t
    stats[TIP_SPEED] = tip_speed
    stats[NEWTON_ITERATIONS] = newton_total
    stats[STEP_HALVINGS] = halvings
    stats[STEP_FAILED] = 1.0 if failed else 0.0
    stats[STATIC_GRADIENT_MAX] = gmax
    stats[MAX_STRAIN] = max_strain
    stats[SMALLEST_PIVOT] = pivot
