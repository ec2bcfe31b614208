"""Tikhonov regularisation of a fit to a noisy target: the penalty, the noise, the weight.

A noisy target is fitted by ``min ||r(x)||^2 + alpha ||Dk phi||^2`` (docs/physics.md,
sections 4.2 and 8): the residuals ``r`` of the fit and the ``k``-th differences ``Dk`` of the
turning angles ``phi`` it varies (``k = 2`` for a target's nodes, 4 for measured points),
which are small on a smooth rod and of order ``sigma / dl`` for noise of ``sigma``. This
module holds what every such fit shares: the operators ``D2`` and ``Dk``, an estimate of
``sigma`` from the target alone, and Morozov's discrepancy principle, which chooses ``alpha``
for a known ``sigma``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol, TypeVar

import numpy as np

DISCREPANCY_RESOLUTION = 0.01
"""Width of the bracket on ``log10 alpha`` at which the discrepancy search stops."""
DISCREPANCY_BAND = 0.98
"""Fraction of the level above which an RMS residual within it ends the discrepancy search."""



class _Fitted(Protocol):
    @property
    def rms(self) -> float:
        """RMS residual of the fit, in the units of the discrepancy level."""
        ...


Iterate = TypeVar("Iterate", bound=_Fitted)


def second_differences(m: int) -> np.ndarray:
    """``D2``, shape (m-2, m): ``(D2 x)_i = x_i - 2 x_{i+1} + x_{i+2}``."""
    return differences(m, 2)


def differences(m: int, order: int) -> np.ndarray:
    """``Dk``, shape (m-k, m), ``k = order``: ``(Dk x)_i = sum_j (-1)^(k-j) C(k, j) x_{i+j}``,
    the ``k``-th forward difference (no rows where ``m <= k``); it annihilates polynomials of
    degree below ``k`` in ``i``. Built by its ``k + 1`` diagonals, ``O(m k)`` work past the
    zeros (not the differences of an ``m x m`` identity)."""
    if m <= order:
        return np.zeros((0, m))
    stencil = np.diff(np.eye(order + 1), order, axis=0)[0]  # (-1)^(k-j) C(k, j)
    rows = np.arange(m - order)
    matrix = np.zeros((m - order, m))
    for j, weight in enumerate(stencil):
        matrix[rows, rows + j] = weight
    return matrix


def estimate_noise(target: np.ndarray) -> float:
    """Noise level ``sigma`` over ``L`` estimated from the roughness of the target.

    Independent normal offsets of size ``sigma`` per node turn the turning angles into second
    differences of the offsets (over ``dl``), and their second differences into fourth
    differences, the filter ``[1, -4, 6, -4, 1]`` of squared norm ``C(8, 4) = 70``; a curve
    that is smooth on the scale of ``dl`` contributes little to them. A median absolute
    deviation keeps isolated kinks of a clean target (joined arcs) from counting as noise.
    The estimate assumes that smoothness: a clean target whose curvature changes from node
    to node reads as noisy.
    """
    d = np.diff(target, axis=0)
    turning = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
    if turning.size < 5:
        return 0.0
    rough = np.diff(turning, 2)
    sigma = 1.4826 * np.median(np.abs(rough - np.median(rough))) / math.sqrt(70.0)
    return float(sigma / (target.shape[0] - 1))


def discrepancy_principle(
    fit_at: Callable[[Iterate, float], Iterate],
    start: Iterate,
    level: float,
    log_alpha: tuple[float, float],
) -> tuple[Iterate, float]:
    """The fit of the largest ``alpha`` whose RMS residual is at most ``level`` (Morozov).

    The RMS residual grows monotonically with ``alpha``, so a bisection on ``log10 alpha``
    over the bracket ``log_alpha`` finds the weight with ``rms(alpha) = level``; each fit is
    warm-started from the last one within the level, and the search ends once one lies within
    :data:`DISCREPANCY_BAND` of the level or the bracket is narrower than
    :data:`DISCREPANCY_RESOLUTION`.

    Parameters
    ----------
    fit_at : callable
        ``fit_at(iterate, alpha)``: the fit at weight ``alpha`` warm-started from ``iterate``;
        its ``rms`` is in the units of ``level``.
    start : Iterate
        The unregularised fit (``alpha = 0``), returned when no weight in the bracket stays
        within the level.
    level : float
        Largest RMS residual allowed: the noise's own.
    log_alpha : (float, float)
        Bracket of ``log10 alpha`` searched.

    Returns
    -------
    fit : Iterate
        The last fit within the level.
    alpha : float
        Its weight (0 for ``start``).
    """
    within, alpha_within = start, 0.0
    low, high = log_alpha
    while high - low >= DISCREPANCY_RESOLUTION:
        mid = 0.5 * (low + high)
        alpha = 10.0**mid
        trial = fit_at(within, alpha)
        if trial.rms <= level:
            within, alpha_within, low = trial, alpha, mid
            if trial.rms >= DISCREPANCY_BAND * level:
                break
        else:
            high = mid
    return within, alpha_within
