"""Inextensible static solver: the default forward model of rodbench.

Newton on the edge angles with the tridiagonal Hessian, a backtracking line search, load
continuation from zero gravity when the full-load Newton does not reach a stable equilibrium,
and the LDL^T stability certificate (physics notes section 3). One solve costs a handful of
O(N) Newton steps.
"""

from __future__ import annotations

import math

import numpy as np

from rodbench import _static_kernels as kernels
from rodbench.equilibrium import Equilibrium
from rodbench.errors import InputError
from rodbench.parameters import gravity_weight

TOL = 1e-11
"""Default convergence tolerance: largest gradient over the largest moment in the rod."""
MAX_ITER = 100
"""Default Newton iteration limit per load level."""
STABLE_TOL = 1e-11
"""Smallest LDL^T pivot, relative to the largest Hessian diagonal, counted as positive."""


def _check_turning(natural_turning: np.ndarray, ndim: int) -> np.ndarray:
    natural = np.ascontiguousarray(natural_turning, dtype=float)
    if natural.ndim != ndim:
        shape = "(N-2,)" if ndim == 1 else "(P, N-2)"
        raise InputError(f"natural turning angles must have shape {shape}, got {natural.shape}")
    if natural.shape[-1] < 1:
        raise InputError("a rod needs at least 3 nodes (one turning angle)")
    bad = kernels.first_bad_turning(natural)
    if bad >= 0:
        raise InputError(
            f"natural turning angle {bad} is {natural.flat[bad]!r}; "
            "turning angles must be finite and strictly between -pi and pi"
        )
    return natural


def _check_scalar(name: str, value: float, positive: bool) -> float:
    value = float(value)
    if not math.isfinite(value) or (positive and value <= 0.0):
        kind = "positive and finite" if positive else "finite"
        raise InputError(f"{name} must be {kind}, got {value!r}")
    return value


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
    natural = _check_turning(natural_turning, 1)
    gamma = gravity_weight(_check_scalar("dl_over_lgb", dl_over_lgb, True))
    theta0 = _check_scalar("theta0", theta0, False)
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
    natural = _check_turning(natural_turning, 2)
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
