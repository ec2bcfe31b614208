"""Inextensible static solver: the default forward model of rodbench.

Newton on the edge angles with the tridiagonal Hessian, a backtracking line search, load
continuation from zero gravity when the full-load Newton does not reach a stable equilibrium,
and the LDL^T stability certificate (physics notes section 3). One solve costs a handful of
O(N) Newton steps.

Which equilibrium: soft rods can have several. The one returned is meant to be the stable
equilibrium that grows out of the natural shape as gravity rises from zero (slow loading;
heavily damped dynamics such as :func:`rodbench.simulate_der` land there too). A full-load
Newton from the natural shape is accepted only if every iterate had a positive-definite
Hessian; otherwise the load is followed from zero by continuation, with snap-through where
the branch ends in a fold.
"""

from __future__ import annotations

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _inextensible_kernels as kernels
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
    converged = bool(stats[0])
    return Equilibrium(
        turning=turning,
        xy=xy,
        converged=converged,
        stable=converged and bool(stats[1]),
        iterations=int(stats[2]),
        residual=float(stats[3]),
        theta0=theta0,
        info={"continuation_steps": int(stats[4]), "smallest_pivot": float(stats[5])},
    )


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
    (physics notes sections 2-3; bending energy of paper eq. 2 with ``kappa = 2 tan(dth/2)``,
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
        ``converged`` and ``stable`` are only true when the gradient criterion is met and every
        LDL^T pivot of the Hessian is positive.
    """
    natural = check_turning(natural_turning, 1)
    gamma = gravity_weight(check_scalar("dl_over_lgb", dl_over_lgb, True))
    theta0 = check_scalar("theta0", theta0, False)
    turning = np.empty(natural.size)
    xy = np.empty((natural.size + 2, 2))
    stats = np.empty(6)
    kernels.solve_one(natural, theta0, gamma, tol, max_iter, STABLE_TOL, turning, xy, stats)
    return _equilibrium(turning, xy, theta0, stats)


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
        Identical to ``[solve_static(row, ...) for row in natural_turning]``: the same kernel
        runs for each row, with the rows spread over threads by ``numba.prange``.
    """
    natural = check_turning(natural_turning, 2)
    n_rows = natural.shape[0]
    ratio = np.broadcast_to(np.asarray(dl_over_lgb, dtype=float), (n_rows,))
    clamp = np.ascontiguousarray(np.broadcast_to(np.asarray(theta0, dtype=float), (n_rows,)))
    if not np.all(np.isfinite(ratio) & (ratio > 0)):
        raise InputError("dl_over_lgb must be positive and finite")
    if not np.all(np.isfinite(clamp)):
        raise InputError("theta0 must be finite")
    gamma = np.ascontiguousarray(0.5 * ratio**3)
    turning = np.empty_like(natural)
    xy = np.empty((n_rows, natural.shape[1] + 2, 2))
    stats = np.empty((n_rows, 6))
    kernels.solve_batch(natural, clamp, gamma, tol, max_iter, STABLE_TOL, turning, xy, stats)
    return [_equilibrium(turning[p], xy[p], float(clamp[p]), stats[p]) for p in range(n_rows)]
