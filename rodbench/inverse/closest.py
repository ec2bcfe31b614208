"""The deformed shape closest to a target among those a rod holds with a stability floor.

A deformed shape fixes its natural shape by the closed form (docs/physics.md, section 4), and a
rod holds it exactly when the Hessian there is positive definite
(:mod:`rodbench.inverse.stable_set`). So the closest stable design is a problem in the deformed
turning angles ``phi`` alone, with no forward solve:

    min_phi  e(phi) = 1 / (N L) sum_k |X_k(phi) - Xhat_k|          (paper eq. 7)
    s.t.     lambda_min(H(phi)) >= floor,

``X_k(phi) = sum_{j<k} (cos theta_j, sin theta_j)``, ``theta_j = theta0 + sum_{i<=j} phi_i``.
The node distances are smoothed as ``sqrt(d^2 + eps^2)`` so the objective is differentiable;
both gradients are exact (:func:`~rodbench.inverse.stable_set.smallest_eigenvalue`), and SLSQP
solves it, stopping at a wall-clock deadline or after a number of evaluations of the error,
when given (the search runs no forward solve, so the caller sets both from its budget). SLSQP
runs with one BLAS thread: its steps solve systems of ``N`` unknowns, which a multi-threaded BLAS
makes ten times slower on a loaded two-core machine.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from rodbench.defaults import BLAS_THREADS
from rodbench.inverse.stable_set import smallest_eigenvalue
from rodbench.model.geometry import edge_angles, turning_to_xy

SMOOTHING = 1e-9
"""``eps`` of the smoothed node distance, units of ``dl``."""
MAX_DEFORMED_TURNING = 1.0
"""Largest deformed turning angle searched, radians: a sharper kink makes the natural shape
fold back on itself (curvature 2 tan(phi / 2) grows without bound)."""


def eq7_and_gradient(
    turning: np.ndarray, target: np.ndarray, theta0: float
) -> tuple[float, np.ndarray]:
    """Smoothed eq. (7) error of the shape ``turning`` against ``target`` and its gradient.

    ``target`` is in units of ``dl`` with node 0 at the origin. With ``u_k`` the unit vector
    from the target node to the shape's node, ``de/dtheta_j = t_j^perp . sum_{k>j} u_k`` and
    ``de/dphi_i = sum_{j>=i} de/dtheta_j``.
    """
    n = target.shape[0]
    xy = turning_to_xy(turning, theta0)
    d = xy - target
    dist = np.sqrt(np.sum(d**2, axis=1) + SMOOTHING**2)
    scale = 1.0 / (n * (n - 1))
    u = d / dist[:, None]
    tail = np.cumsum(u[::-1], axis=0)[::-1]
    theta = edge_angles(turning, theta0)
    d_theta = -np.sin(theta) * tail[1:, 0] + np.cos(theta) * tail[1:, 1]
    d_phi = np.cumsum(d_theta[::-1])[::-1][1:]
    return float(scale * dist.sum()), scale * d_phi


SLSQP_ITERATIONS = 200
"""Iterations of one SLSQP run at most."""


@dataclass(frozen=True)
class HoldingShape:
    """What one SLSQP run answers: deformed turning angles and the evaluations of the error
    (with its gradient) it spent."""

    turning: np.ndarray
    evaluations: int


class _Stop(Exception):
    """Raised inside SLSQP's objective at the deadline or once its evaluations are spent."""


def closest_holding_shape(
    target: np.ndarray,
    dl_over_lgb: float,
    theta0: float,
    start: np.ndarray,
    floor: float,
    deadline: float = math.inf,
    max_evaluations: int | None = None,
) -> HoldingShape:
    """Deformed turning angles near ``start`` closest to ``target`` with the stability floor.

    Parameters
    ----------
    target : ndarray, shape (N, 2)
        Target in units of ``dl``, node 0 at the origin.
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    theta0 : float
        Clamp angle.
    start : ndarray, shape (N-2,)
        Deformed turning angles to start from (best a shape a rod holds).
    floor : float
        Smallest Hessian eigenvalue allowed, units of ``EI / dl`` (the Hessian's entries are
        about 2 on a gently bent rod).
    deadline : float
        ``time.perf_counter()`` value at which SLSQP stops (default: none).
    max_evaluations : int, optional
        Evaluations of the error after which SLSQP stops (default: none but
        :data:`SLSQP_ITERATIONS`); each costs about one forward solve of the rod.

    Returns
    -------
    HoldingShape
        ``turning``, shape (N-2,): the local optimum SLSQP reaches, or its last iterate at the
        deadline or the last evaluation allowed; it satisfies the floor only to SLSQP's
        tolerance, so the caller confirms it by a forward solve. ``evaluations``: how many it
        spent.
    """
    if max_evaluations is not None and max_evaluations < 1:
        raise ValueError(f"max_evaluations must be at least 1, got {max_evaluations}")
    start = np.clip(np.asarray(start, dtype=float), -MAX_DEFORMED_TURNING, MAX_DEFORMED_TURNING)
    memo: dict[bytes, tuple[float, np.ndarray]] = {}

    def eigenvalue(phi: np.ndarray) -> tuple[float, np.ndarray]:
        key = phi.tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = smallest_eigenvalue(phi, dl_over_lgb, theta0)
        return memo[key]

    last = [start]
    evaluations = [0]

    def error(phi: np.ndarray) -> tuple[float, np.ndarray]:
        if time.perf_counter() > deadline or evaluations[0] == max_evaluations:
            raise _Stop
        evaluations[0] += 1
        last[0] = np.array(phi, dtype=float)
        return eq7_and_gradient(phi, target, theta0)

    try:
        with threadpool_limits(BLAS_THREADS, user_api="blas"):
            result = minimize(
                error,
                start,
                jac=True,
                method="SLSQP",
                bounds=[(-MAX_DEFORMED_TURNING, MAX_DEFORMED_TURNING)] * start.size,
                constraints=[{
                    "type": "ineq",
                    "fun": lambda phi: eigenvalue(phi)[0] - floor,
                    "jac": lambda phi: eigenvalue(phi)[1],
                }],
                options={"maxiter": SLSQP_ITERATIONS, "ftol": 1e-12},
            )
    except _Stop:
        return HoldingShape(last[0], evaluations[0])
    return HoldingShape(np.asarray(result.x, dtype=float), evaluations[0])
