"""Error measures between shapes (paper eq. 7 and docs/physics.md, section 6)."""

from __future__ import annotations

import numpy as np


def _pair(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"shapes must both be (N, 2) arrays, got {a.shape} and {b.shape}")
    return a, b


def rod_length(xy: np.ndarray) -> float:
    """``L = (N - 1) dl`` with ``dl`` the mean edge length."""
    xy = np.asarray(xy, dtype=float)
    return float(np.hypot(*np.diff(xy, axis=0).T).sum())


def error_eq7(deformed: np.ndarray, target: np.ndarray) -> float:
    """Paper eq. (7): ``e = (1 / (N L)) sum_i |X_i - Xhat_i|``, with ``L`` the target's length.

    Parameters
    ----------
    deformed, target : array_like, shape (N, 2)
        Node coordinates of the designed deformed shape and of the target, in one frame.
    """
    deformed, target = _pair(deformed, target)
    n = target.shape[0]
    return float(np.hypot(*(deformed - target).T).sum() / (n * rod_length(target)))


def node_residuals(deformed: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Node residuals ``(X_i - Xhat_i) / L`` flattened, shape (2N,): the distances of eq. (7).

    Parameters
    ----------
    deformed : ndarray, shape (N, 2)
        Deformed nodes with node 0 at the origin (units of ``dl``, as a forward solve gives).
    target : ndarray, shape (N, 2)
        Target nodes in units of ``dl``; node 0 is the clamp, ``L = N - 1``.
    """
    return ((deformed + target[0] - target) / (target.shape[0] - 1)).ravel()


def max_deviation(deformed: np.ndarray, target: np.ndarray) -> float:
    """Largest node distance between the two shapes over the target's length ``L``."""
    deformed, target = _pair(deformed, target)
    return float(np.hypot(*(deformed - target).T).max() / rod_length(target))


def turning_rms_error(turning: np.ndarray, true_turning: np.ndarray) -> float:
    """RMS difference of two sets of turning angles, radians."""
    turning = np.asarray(turning, dtype=float)
    true_turning = np.asarray(true_turning, dtype=float)
    if turning.shape != true_turning.shape:
        raise ValueError(f"turning angles differ in shape: {turning.shape}, {true_turning.shape}")
    return float(np.sqrt(np.mean((turning - true_turning) ** 2)))
