"""Numba kernel of the paper's eq. (7) distance sum, for the counted objective's hot path."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def distance_sum(deformed: np.ndarray, target: np.ndarray) -> float:
    """``sum_i |X_i - Xhat_i|`` over the nodes of two (N, 2) arrays (the sum of eq. 7)."""
    total = 0.0
    for i in range(deformed.shape[0]):
        total += math.hypot(deformed[i, 0] - target[i, 0], deformed[i, 1] - target[i, 1])
    return total
