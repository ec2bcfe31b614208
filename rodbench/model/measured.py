"""A measured shape fitted as it was measured: points as noisy observations of a rod.

The rod is its clamp point ``p0``, clamp angle ``theta0``, edge length ``dl`` and deformed
turning angles ``phi`` (paper eq. 11); its nodes are
``X_k = p0 + dl sum_{j<k} (cos theta_j, sin theta_j)``, ``theta_j = theta0 + sum_{i<=j} phi_i``.
The observations are the measured points ``Y_i``, each matched to a place ``s_i`` on the rod
(in edges from the clamp):

- points about one edge apart, as many as the rod has nodes, are matched node to node,
  ``s_i = i``, without resampling;
- a dense or irregular polyline is matched to the rod's deformed curve: ``s_i`` is the foot of
  the perpendicular from ``Y_i`` to the polyline of the nodes (first and last point pinned to
  the clamp and the free end), so the residual is the distance of each point to the curve.

The fit is Tikhonov-regularised least squares (after Tong, Hao, Li, Huang, IJNME 2025):

    min  sum_i |X(s_i) - Y_i|^2 + alpha sum_i (phi_{i+2} - 2 phi_{i+1} + phi_i)^2,

over whichever of ``p0``, ``theta0`` and ``dl`` are not stated, and ``phi``; the penalty is
on the second differences of the turning angles, which are small on a smooth rod and of order
``sigma / dl`` for noise (on the paper's tendril they gave smaller errors against the clean
shape than first differences or the angles themselves). The weight ``alpha`` follows
Morozov's discrepancy principle: the largest ``alpha`` whose residual is no larger than the
noise itself, ``sum |r|^2 = d M sigma^2`` (``d = 2`` coordinates node to node, ``d = 1``
normal component on a curve). It is used because the noise level is either stated or
estimated from the data (:func:`estimate_noise`), it needs only the residual (no trace of the
influence matrix as generalised cross-validation does, no corner to locate as the L-curve
does), and the residual grows monotonically with ``alpha``, so a bisection finds it. The
deformed shape then fixes the natural shape by the closed form (physics notes section 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.model.geometry import SPACING_RTOL, edge_lengths

SPACING_SPREAD = 0.8
"""Largest interquartile range of the point spacings over their median for points to count as
one edge apart (node to node); beyond it they are a polyline fitted to the curve. Noise of
``sigma`` per coordinate gives about ``1.9 sigma / dl`` (0.34 at the benchmark's largest
noise, 3e-3 L on 60 nodes); points at uniformly random places give ``log(3) / log(2) = 1.58``."""
GN_ITER = 30
"""Gauss-Newton iterations of one fit at a fixed ``alpha``."""


@dataclass(frozen=True)
class MeasuredFit:
    """A rod fitted to measured points.

    Attributes
    ----------
    turning : ndarray, shape (N-2,)
        Fitted deformed turning angles.
    clamp_point : ndarray, shape (2,)
        Clamp (node 0), in the points' units; stated or fitted.
    clamp_angle : float
        Clamp angle, radians; stated or fitted.
    dl : float
        Edge length, in the points' units; stated (``length / (N - 1)``) or fitted.
    noise : float
        Noise level ``sigma`` per coordinate used, in the points' units; stated or estimated.
    noise_estimated, clamp_point_fitted, clamp_angle_fitted : bool
        Where each came from.
    node_to_node : bool
        Points matched node to node (else to the curve).
    alpha : float
        Regularisation weight the discrepancy principle chose (0: none needed).
    rms : float
        RMS residual per point, in the points' units.
    """

    turning: np.ndarray
    clamp_point: np.ndarray
    clamp_angle: float
    dl: float
    noise: float
    noise_estimated: bool
    clamp_point_fitted: bool
    clamp_angle_fitted: bool
    node_to_node: bool
    alpha: float
    rms: float

    @property
    def xy(self) -> np.ndarray:
        """Fitted node coordinates in the points' units, shape (N, 2)."""
        return _nodes(self.clamp_point, self.clamp_angle, self.dl, self.turning)


def estimate_noise(points: np.ndarray, *, equally_spaced: bool = False) -> float:
    """Noise level ``sigma`` per coordinate of measured points, in their units.

    Each interior point is predicted by the cubic through its two neighbours on either side,
    in the point index when the points are ``equally_spaced`` along the rod (node to node:
    weights ``(-1, 4, 4, -1) / 6``), else in cumulative chord length; on a smooth curve the
    prediction is off by ``O(h^4)``, for
    independent noise its error has variance ``sigma^2 (1 + sum w^2)`` with ``w`` the cubic's
    Lagrange weights. A median absolute deviation over both coordinates keeps a few kinks from
    counting as noise.
    """
    points = np.asarray(points, dtype=float)
    if points.shape[0] < 5:
        return 0.0
    if equally_spaced:
        s = np.arange(points.shape[0], dtype=float)
    else:
        s = np.concatenate(([0.0], np.cumsum(edge_lengths(points))))
    scaled = []
    for i in range(2, points.shape[0] - 2):
        others = [i - 2, i - 1, i + 1, i + 2]
        w = np.array([
            np.prod([(s[i] - s[b]) / (s[a] - s[b]) for b in others if b != a]) for a in others
        ])
        scaled.append((points[i] - w @ points[others]) / math.sqrt(1.0 + w @ w))
    scaled = np.ravel(scaled)
    return float(1.4826 * np.median(np.abs(scaled - np.median(scaled))))


def _nodes(p0: np.ndarray, theta0: float, dl: float, turning: np.ndarray) -> np.ndarray:
    theta = theta0 + np.concatenate(([0.0], np.cumsum(turning)))
    xy = np.empty((theta.size + 1, 2))
    xy[0] = p0
    xy[1:] = p0 + dl * np.cumsum(np.column_stack((np.cos(theta), np.sin(theta))), axis=0)
    return xy


def _node_jacobian(theta0: float, dl: float, turning: np.ndarray) -> np.ndarray:
    """``dX_k / d(p0x, p0y, theta0, dl, phi_1..phi_{N-2})``, shape (N, 2, N + 2)."""
    theta = theta0 + np.concatenate(([0.0], np.cumsum(turning)))
    n = theta.size + 1
    jac = np.zeros((n, 2, n + 2))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0
    tangent = np.column_stack((np.cos(theta), np.sin(theta)))
    normal = dl * np.column_stack((-np.sin(theta), np.cos(theta)))
    jac[1:, :, 3] = np.cumsum(tangent, axis=0)
    # dX_k / dtheta_j = normal_j for j < k; theta0 moves every edge, phi_i the edges j >= i.
    lower = np.tril(np.ones((n - 1, n - 1)))  # [k-1, j]: edge j lies before node k
    for c in range(2):
        per_edge = lower * normal[:, c][None, :]
        jac[1:, c, 2] = per_edge.sum(axis=1)
        jac[1:, c, 4:] = np.cumsum(per_edge[:, ::-1], axis=1)[:, ::-1][:, 1:]
    return jac


def _project(points: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Arc place ``s_i`` (edges from node 0) of the foot of each point on the node polyline;
    the first point is pinned to node 0 and the last to the free end."""
    a, d = nodes[:-1], np.diff(nodes, axis=0)
    t = np.einsum("pej,ej->pe", points[:, None, :] - a[None], d) / np.sum(d**2, axis=1)
    t = np.clip(t, 0.0, 1.0)
    foot = a[None] + t[..., None] * d[None]
    edge = np.argmin(np.sum((foot - points[:, None, :]) ** 2, axis=2), axis=1)
    s = edge + t[np.arange(points.shape[0]), edge]
    s[0], s[-1] = 0.0, nodes.shape[0] - 1.0
    return s


class _Fit:
    """Gauss-Newton on the regularised residuals with the free parameters in ``free``."""

    def __init__(self, points: np.ndarray, n_nodes: int, free: np.ndarray, node_to_node: bool):
        self.points, self.n_nodes, self.free = points, n_nodes, free
        self.node_to_node = node_to_node
        m = n_nodes - 2
        self.reg = np.zeros((max(m - 2, 0), n_nodes + 2))
        for i in range(m - 2):
            self.reg[i, 4 + i : 7 + i] = (1.0, -2.0, 1.0)
        self.reg = self.reg[:, free]

    def residuals(self, u: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p0, theta0, dl, turning = u[:2], u[2], u[3], u[4:]
        nodes = _nodes(p0, theta0, dl, turning)
        jac = _node_jacobian(theta0, dl, turning)
        a = np.minimum(np.floor(s).astype(int), self.n_nodes - 2)
        f = (s - a)[:, None]
        r = (1.0 - f) * nodes[a] + f * nodes[a + 1] - self.points
        j = (1.0 - f[..., None]) * jac[a] + f[..., None] * jac[a + 1]
        return r.ravel(), j.reshape(-1, jac.shape[2])[:, self.free]

    def places(self, u: np.ndarray) -> np.ndarray:
        if self.node_to_node:
            return np.arange(self.points.shape[0], dtype=float)
        return _project(self.points, _nodes(u[:2], u[2], u[3], u[4:]))

    def run(self, u: np.ndarray, alpha: float) -> tuple[np.ndarray, float]:
        """Fit at weight ``alpha`` from ``u``; returns the parameters and ``sum |r|^2``."""
        u = u.copy()
        for _ in range(GN_ITER):
            s = self.places(u)
            r, j = self.residuals(u, s)
            x = u[self.free]
            g = j.T @ r + alpha * self.reg.T @ (self.reg @ x)
            h = j.T @ j + alpha * self.reg.T @ self.reg
            step = np.linalg.lstsq(h, -g, rcond=None)[0]
            cost = r @ r + alpha * np.sum((self.reg @ x) ** 2)
            for _ in range(30):
                trial = u.copy()
                trial[self.free] = x + step
                rt, _ = self.residuals(trial, s if self.node_to_node else self.places(trial))
                if rt @ rt + alpha * np.sum((self.reg @ trial[self.free]) ** 2) <= cost:
                    break
                step *= 0.5
            else:
                break
            u = trial
            if np.max(np.abs(step)) < 1e-12 * (1.0 + np.max(np.abs(x))):
                break
        r, _ = self.residuals(u, self.places(u))
        return u, float(r @ r)


def fit_measured(
    points: np.ndarray,
    *,
    n_nodes: int | None = None,
    length: float | None = None,
    clamp_point: tuple[float, float] | None = None,
    clamp_angle: float | None = None,
    noise: float | None = None,
) -> MeasuredFit:
    """Fit a rod to measured points, in the points' units.

    Parameters
    ----------
    points : array_like, shape (M, 2)
        Measured points from the clamp to the free end.
    n_nodes : int, optional
        Nodes of the rod; default ``M``.
    length : float, optional
        Rod length ``(N - 1) dl``; fitted when not given.
    clamp_point : (float, float), optional
        Clamp (node 0); fitted when not given (never read off the first point).
    clamp_angle : float, optional
        Clamp angle, radians; fitted when not given (never read off the first edge).
    noise : float, optional
        Noise level ``sigma`` per coordinate; 0 fits the points without regularisation. When
        not given it is 0 for points equally spaced to ``SPACING_RTOL`` (1e-6; noise of
        ``sigma`` spreads the spacings by about ``sigma / dl``, so such points are an exact
        rod) and else estimated (:func:`estimate_noise`).

    Raises
    ------
    InputError
        For fewer than 3 points or nodes, or a non-positive length or noise.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 3:
        raise InputError("a measured shape needs at least 3 points (x, y)")
    n = points.shape[0] if n_nodes is None else int(n_nodes)
    if n < 3:
        raise InputError(f"--n-nodes must be at least 3, got {n}")
    for name, value in (("--length", length), ("--noise", noise)):
        if value is not None and not (math.isfinite(value) and value >= 0.0):
            raise InputError(f"{name} must be non-negative and finite, got {value:g}")
    if length is not None and length == 0.0:
        raise InputError("--length must be positive")
    gaps = edge_lengths(points)
    quartiles = np.percentile(gaps, [25.0, 75.0])
    node_to_node = n == points.shape[0] and bool(
        (quartiles[1] - quartiles[0]) / np.median(gaps) <= SPACING_SPREAD
    )
    sigma_estimated = noise is None
    if noise is not None:
        sigma = float(noise)
    elif n == points.shape[0] and np.ptp(gaps) <= SPACING_RTOL * np.mean(gaps):
        sigma = 0.0
    else:
        sigma = estimate_noise(points, equally_spaced=node_to_node)
    u = _start(points, n, length, clamp_point, clamp_angle)
    free = np.ones(n + 2, dtype=bool)
    free[:2] = clamp_point is None
    free[2] = clamp_angle is None
    free[3] = length is None
    fit = _Fit(points, n, free, node_to_node)
    u, cost = fit.run(u, 0.0)
    alpha = 0.0
    level = (2.0 if node_to_node else 1.0) * points.shape[0] * sigma**2
    if sigma > 0.0 and cost < level and n > 4:
        u, cost, alpha = _discrepancy(fit, u, level)
    return MeasuredFit(
        turning=u[4:], clamp_point=u[:2].copy(), clamp_angle=float(u[2]), dl=float(u[3]),
        noise=sigma, noise_estimated=sigma_estimated, clamp_point_fitted=clamp_point is None,
        clamp_angle_fitted=clamp_angle is None, node_to_node=node_to_node, alpha=alpha,
        rms=math.sqrt(cost / points.shape[0]),
    )


def _start(
    points: np.ndarray,
    n: int,
    length: float | None,
    clamp_point: tuple[float, float] | None,
    clamp_angle: float | None,
) -> np.ndarray:
    """Start: the polyline's length, the clamp stated or at the first point, and the turning
    angles of the polyline resampled at ``n`` places by arc length."""
    from scipy.interpolate import make_smoothing_spline

    s = np.concatenate(([0.0], np.cumsum(edge_lengths(points))))
    total = s[-1] if length is None else float(length)
    if points.shape[0] >= 5:
        curve = [make_smoothing_spline(s, points[:, c]) for c in range(2)]
        nodes = np.column_stack([c(np.linspace(0.0, s[-1], n)) for c in curve])
    else:
        nodes = np.column_stack([np.interp(np.linspace(0.0, s[-1], n), s, points[:, c])
                                 for c in range(2)])
    theta = np.unwrap(np.arctan2(*np.diff(nodes, axis=0).T[::-1]))
    u = np.empty(n + 2)
    u[:2] = nodes[0] if clamp_point is None else clamp_point
    u[2] = theta[0] if clamp_angle is None else clamp_angle
    u[3] = total / (n - 1)
    turning = np.diff(theta)
    if clamp_angle is not None:
        turning[0] += theta[0] - clamp_angle
    u[4:] = turning
    return u


def _discrepancy(fit: _Fit, u: np.ndarray, level: float) -> tuple[np.ndarray, float, float]:
    """Largest ``alpha`` whose residual ``sum |r|^2`` is at most ``level`` (bisection on
    ``log alpha``, warm-started from the last fit within it, to 2%)."""
    within, within_cost, best_alpha = u, 0.0, 0.0
    low, high = -12.0, 8.0
    while high - low > 0.02:
        mid = 0.5 * (low + high)
        trial, cost = fit.run(within, 10.0**mid)
        if cost <= level:
            within, within_cost, best_alpha, low = trial, cost, 10.0**mid, mid
            if cost >= 0.98 * level:
                break
        else:
            high = mid
    return within, within_cost, best_alpha
