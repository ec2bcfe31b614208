"""Inextensible static solver: the default forward model of rodbench.

Newton on the edge angles with the tridiagonal Hessian, a backtracking line search, load
continuation from zero gravity, and the LDL^T stability certificate (docs/physics.md, section 3).

Which equilibrium: soft rods can have several. The one returned is the stable equilibrium a
quasi-static load path from the natural shape reaches (gravity raised slowly from zero), as a
fine continuation finds it. A full-load Newton from the natural shape is used only where the
branch certificate (:mod:`rodbench.model._branch_kernels`) proves the equilibrium unique at
every load up to the full one, which makes any equilibrium found the end of that path; this
holds for stiff rods, at a few O(N) passes. Elsewhere the load is followed by a
predictor-corrector continuation (tangent predictor, pure Newton corrector whose contraction
and length are checked against a branch jump; docs/physics.md, section 7), from zero or from
the largest load fraction at which the certificate holds; where it stops short of full load,
the earlier careful continuation in short steps decides whether the branch folds.
Where the stable branch ends in a fold before full load, the result says so (``fold``,
``fold_load``): the rod snaps there, and where it lands is a question of dynamics. Where it
ends in a symmetric bifurcation instead, the rod buckles onto a stable branch
(:mod:`rodbench.model.bifurcation`). :func:`solve_static_batch` flags both as folds.
"""

from __future__ import annotations

import itertools
import math
import os
from concurrent.futures import ThreadPoolExecutor
from functools import cache

import numba
import numpy as np

from rodbench.errors import InputError
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.bifurcation import Loads, resolve_fold
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.parameters import gravity_weight
from rodbench.validation import check_scalar, check_turning

TOL = 1e-11
"""Default convergence tolerance: largest gradient over the largest moment in the rod."""
MAX_ITER = 100
"""Default Newton iteration limit per load level."""
STABLE_TOL = kernels.STABLE_PIVOT
"""Smallest LDL^T pivot, relative to the largest Hessian diagonal, counted as positive."""


def _equilibrium(turning: np.ndarray, xy: np.ndarray, theta0: float, stats: np.ndarray):
    values = stats.tolist()  # Python floats in one call
    converged = values[kernels.CONVERGED] != 0.0
    fold_load = values[kernels.FOLD_LOAD]
    fold = not math.isnan(fold_load)
    info = {
        "continuation_steps": int(values[kernels.CONTINUATION_STEPS]),
        "smallest_pivot": values[kernels.SMALLEST_PIVOT],
        "branch_certificate": values[kernels.CERTIFICATE],
    }
    # positional, in the field order of Equilibrium: cheaper than keywords on every solve
    return Equilibrium(turning, xy, converged, converged and values[kernels.STABLE] != 0.0,
                       int(values[kernels.ITERATIONS]), values[kernels.RESIDUAL], theta0, fold,
                       fold_load if fold else None, info)


BLOCKS_PER_THREAD = 8
"""Blocks of rows a batch is cut into per thread, for load balance."""


@cache
def _pool(threads: int, pid: int) -> ThreadPoolExecutor:
    """The batch's thread pool; keyed by process id, so that a forked child (whose copy of
    the parent's pool has no threads) makes its own."""
    return ThreadPoolExecutor(max_workers=threads, thread_name_prefix="rodbench-static")


def solve_static(
    natural_turning: np.ndarray,
    dl_over_lgb: float,
    theta0: float = 0.0,
    *,
    tol: float = TOL,
    max_iter: int = MAX_ITER,
) -> Equilibrium:
    """Static equilibrium of an inextensible clamped-free rod under gravity.

    Minimises ``sum 1/2 (kappa - kappabar)^2 + gamma sum w_k y_k`` over the edge angles
    (docs/physics.md, sections 2-3; bending energy of paper eq. 2 with ``kappa = 2 tan(dth/2)``,
    gravity on lumped node masses, ``gamma = (dl/L_gb)^3 / 2``).

    Parameters
    ----------
    natural_turning : array_like, shape (N-2,)
        Natural (undeformed) turning angles, each in ``(-pi, pi)``.
    dl_over_lgb : float
        Edge length over the gravito-bending length (paper eq. 5), positive.
    theta0 : float
        Orientation of the clamped first edge.
    tol : float
        Convergence tolerance on the largest gradient entry relative to the largest moment.
    max_iter : int
        Newton iterations per load level.

    Returns
    -------
    Equilibrium
        The stable equilibrium that a quasi-static load path from the natural shape reaches
        (module docstring). ``converged`` and ``stable`` are only true when the gradient
        criterion is met and every LDL^T pivot of the Hessian is positive. ``fold`` and
        ``fold_load`` report a fold of the branch before full load; ``info`` holds
        ``continuation_steps`` (0 when the certified full-load Newton sufficed, else the load
        steps tried, accepted or not), ``smallest_pivot`` and ``branch_certificate``
        (positive when the certificate holds). ``iterations`` counts every Newton iteration
        and continuation corrector evaluation. Where the branch's end is a symmetric
        bifurcation (a straight upright column), not a fold, the rod buckles onto the stable
        branch and ``info["buckling_load"]`` says where
        (:func:`rodbench.model.bifurcation.resolve_fold`, docs/physics.md, section 7.1).

    Notes
    -----
    The branch certificate, in a few O(N) passes before any Newton step: every equilibrium
    at every load fraction ``lam`` of an interval lies in a box ``K`` of curvatures and edge
    angles (the moment of the downstream weight, docs/physics.md, section 4, bounds each
    curvature change); if a tridiagonal lower bound of the Hessian over ``K`` and those
    ``lam`` has positive LDL^T pivots, the energy is strictly convex on the convex ``K`` at
    each of those loads. Where that holds on ``[0, 1]``, or on ``[0, 0.8]`` and ``[0.8, 1]``,
    the equilibrium is unique at every load and the slowly-loaded branch reaches full load
    without a fold.
    Then the full-load Newton's answer is that branch's end. The certificate is sufficient,
    not necessary: where it fails nothing is assumed, and the branch is followed instead, by
    the predictor-corrector continuation of
    :func:`rodbench.model._inextensible_kernels.continuation` (a handful of load steps on
    soft rods; its acceptance checks and why they keep the branch: docs/physics.md,
    section 7). Proof and bounds: :mod:`rodbench.model._branch_kernels`.
    """
    natural = check_turning(natural_turning, 1)
    gamma = gravity_weight(dl_over_lgb)  # checks that dl_over_lgb is positive and finite
    theta0 = check_scalar("theta0", theta0, False)
    turning = np.empty(natural.size)
    xy = np.empty((natural.size + 2, 2))
    stats = np.empty(kernels.N_STATS)
    kernels.solve_one(natural, theta0, gamma, tol, max_iter, STABLE_TOL, turning, xy, stats)
    eq = _equilibrium(turning, xy, theta0, stats)
    if not eq.fold:
        return eq
    rod = Loads(2.0 * np.tan(0.5 * natural), np.ones(natural.size),
                gamma * kernels.weights_beyond(natural.size + 1), np.zeros(natural.size + 1))
    return resolve_fold(eq, natural, rod, tol, max_iter, STABLE_TOL)


def solve_static_batch(
    natural_turning: np.ndarray,
    dl_over_lgb: float | np.ndarray,
    theta0: float | np.ndarray = 0.0,
    *,
    tol: float = TOL,
    max_iter: int = MAX_ITER,
) -> list[Equilibrium]:
    """:func:`solve_static` for many natural shapes of one length, over all cores.

    Parameters
    ----------
    natural_turning : array_like, shape (P, N-2)
        One natural shape per row.
    dl_over_lgb, theta0 : float or array_like of shape (P,)
        Shared or per-row values.

    Returns
    -------
    list of Equilibrium
        Identical to ``[solve_static(row, ...) for row in natural_turning]``, bit for bit:
        both run the one row kernel ``solve_one`` (no fast-math, so its compiled arithmetic
        is the same wherever it is called), here through ``solve_rows`` on small blocks of
        rows that ``numba.get_num_threads()`` threads (the caller and a pool; the kernel
        releases the GIL) take in turn, so that rows that need a continuation do not leave a
        thread idle. A row's result does not depend on its block.
    """
    natural = check_turning(natural_turning, 2)
    n_rows = natural.shape[0]
    ratio = np.broadcast_to(np.asarray(dl_over_lgb, dtype=float), (n_rows,))
    clamp = np.ascontiguousarray(np.broadcast_to(np.asarray(theta0, dtype=float), (n_rows,)))
    if not np.all(np.isfinite(ratio) & (ratio > 0)):
        raise InputError("dl_over_lgb must be positive and finite")
    if not np.all(np.isfinite(clamp)):
        raise InputError("theta0 must be finite")
    # gravity_weight per value, as in solve_static: NumPy's vectorised power may round
    # differently; a shared dl_over_lgb (the usual case) is one call
    if np.ndim(dl_over_lgb) == 0:
        gamma = np.full(n_rows, gravity_weight(float(dl_over_lgb)))
    else:
        gamma = np.array([gravity_weight(float(r)) for r in ratio])
    turning = np.empty_like(natural)
    xy = np.empty((n_rows, natural.shape[1] + 2, 2))
    stats = np.empty((n_rows, kernels.N_STATS))
    threads = min(numba.get_num_threads(), n_rows)
    args = (natural, clamp, gamma, tol, max_iter, STABLE_TOL)
    chunk = max(1, n_rows // (BLOCKS_PER_THREAD * threads))
    starts = itertools.count(0, chunk)  # shared by the threads; next() is atomic under the GIL

    def work() -> None:
        for start in starts:
            if start >= n_rows:
                return
            kernels.solve_rows(*args, start, min(start + chunk, n_rows), turning, xy, stats)

    jobs = [_pool(threads - 1, os.getpid()).submit(work) for _ in range(threads - 1)]
    work()
    for job in jobs:
        job.result()
    return [_equilibrium(turning[p], xy[p], float(clamp[p]), stats[p]) for p in range(n_rows)]


def follow_load(
    natural_turning: np.ndarray,
    dl_over_lgb: float,
    theta0: float = 0.0,
    *,
    steps: int = 4000,
    tol: float = TOL,
    max_iter: int = MAX_ITER,
) -> Equilibrium:
    """The slowly-loaded branch by a plain continuation in ``steps`` equal load steps.

    The reference for :func:`solve_static`'s choice of equilibrium: from the natural shape
    (the unique equilibrium at zero load), each step predicts along the branch tangent
    ``H dtheta/dlam = -gamma W cos(theta)`` and corrects by Newton at the next load fraction,
    accepting only iterates with a positive-definite Hessian; a step whose corrector fails is
    halved, up to 30 times. Where even that finds no stable equilibrium the branch has ended
    in a fold: the result is then the last stable
    equilibrium, with ``fold`` set, ``fold_load`` the last load fraction reached, and
    ``converged`` false (it is not an equilibrium under the full load).

    Parameters
    ----------
    natural_turning, dl_over_lgb, theta0, tol, max_iter
        As for :func:`solve_static`.
    steps : int
        Number of equal load steps, at least 1.

    Returns
    -------
    Equilibrium
        Its ``iterations`` are the Newton iterations of every step, halved ones included;
        ``info["load_steps"]`` the load steps corrected, halved and refused ones included.
    """
    natural = check_turning(natural_turning, 1)
    gamma = gravity_weight(check_scalar("dl_over_lgb", dl_over_lgb, True))
    theta0 = check_scalar("theta0", theta0, False)
    if int(steps) != steps or steps < 1:
        raise InputError(f"steps must be a positive integer, got {steps}")
    turning = np.empty(natural.size)
    xy = np.empty((natural.size + 2, 2))
    reached, iterations, load, tried = kernels.follow_load(
        natural, theta0, gamma, int(steps), tol, max_iter, STABLE_TOL, turning, xy)
    return Equilibrium(turning=turning, xy=xy, converged=bool(reached), stable=bool(reached),
                       iterations=int(iterations), residual=math.nan, theta0=theta0,
                       fold=not reached, fold_load=None if reached else float(load),
                       info={"load_steps": int(tried)})
