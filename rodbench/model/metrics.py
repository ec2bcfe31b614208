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


def bending_strain(natural_turning: np.ndarray, turning: np.ndarray,
                   radius_over_dl: float | np.ndarray) -> np.ndarray:
    """The bending strain at each interior node: the largest axial strain of the rod's
    cross-section there, at its surface.

    ``eps_i = r_i |kappa_i - kappabar_i|``, with the discrete curvatures per unit length
    ``kappa_i = 2 tan(phi_i / 2) / dl`` and ``kappabar_i = 2 tan(phibar_i / 2) / dl`` of the
    turning angles ``phi_i`` (loaded) and ``phibar_i`` (natural) of paper eqs. (2) and (12);
    so ``eps_i = (r_i / dl) |2 tan(phi_i / 2) - 2 tan(phibar_i / 2)|`` (Euler-Bernoulli: the
    fibre at distance ``r`` from the centreline stretches by ``r`` times the change of
    curvature).

    Parameters
    ----------
    natural_turning, turning : array_like, shape (N-2,)
        Natural and loaded turning angles, radians.
    radius_over_dl : float or array_like, shape (N-2,)
        The radius ``r`` (at each interior node, for a profile) over the edge length.

    Returns
    -------
    ndarray, shape (N-2,)
        The strain at each interior node (dimensionless).

    Examples
    --------
    A node that turns by 0.1 rad more than its natural 0.2, on a rod of radius 0.1 dl:

    >>> eps = bending_strain([0.2], [0.3], 0.1)
    >>> bool(abs(eps[0] - 0.1 * 2 * (np.tan(0.15) - np.tan(0.1))) < 1e-15)
    True
    """
    natural = np.asarray(natural_turning, dtype=float)
    loaded = np.asarray(turning, dtype=float)
    if natural.shape != loaded.shape:
        raise ValueError(f"turning angles differ in shape: {natural.shape}, {loaded.shape}")
    return np.asarray(radius_over_dl, dtype=float) * np.abs(
        2.0 * np.tan(0.5 * loaded) - 2.0 * np.tan(0.5 * natural))


def max_bending_strain(natural_turning: np.ndarray, turning: np.ndarray,
                       radius_over_dl: float | np.ndarray) -> float:
    """The largest :func:`bending_strain` along the rod (0 for a rod of two nodes)."""
    return float(np.max(bending_strain(natural_turning, turning, radius_over_dl), initial=0.0))
