"""The continuous rod a discrete rod stands for, read at second order in the edge length.

The paper's discrete rod clamps its whole first edge. Read as a continuous rod clamped at
node 0 it converges at first order in ``dl``; read as a continuous rod clamped at the middle of
its first edge it converges at second order (docs/physics.md, section 13). This module holds
that reading for a rod of length ``L`` described by a smooth curve:

- :class:`SmoothCurve`: the smooth curve through a shape's points (a cubic spline, arc length
  measured along it), leaving its first point in the clamp's direction;
- :class:`Grid`: a discrete rod of ``N`` nodes whose first edge straddles the clamp. For a free
  or pinned far end ``dl = L / (N - 3/2)``, node ``i`` lies at arc length ``(i - 1/2) dl`` and
  edge ``e`` is centred at ``e dl``; a far end clamped as well straddles its clamp too,
  ``dl = L / (N - 2)``;
- the curve sampled on a grid (edge angles at the edges' midpoints) and the grid's nodes
  read back as a curve at any arc length;
- Richardson extrapolation of answers at two grids, whose error is of order ``dl^2``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from rodbench.errors import InputError

ORDER = 2
"""The order in ``dl`` of the mid-clamp reading (docs/physics.md, section 13)."""
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)
_DENSE = 8
"""Sub-intervals per interval of the points on which the tangent angle is unwrapped."""


@dataclass(frozen=True)
class SmoothCurve:
    """The smooth curve through a shape's points, by arc length from its first point.

    A cubic spline of the points against their cumulative chord length, with not-a-knot ends,
    or with the clamp's direction imposed at the first point when the clamp angle is given;
    arc length is measured along the spline (six-point Gauss-Legendre per interval).

    Attributes
    ----------
    points : ndarray, shape (n, 2)
        The points, the first where the rod leaves the clamp.
    s : ndarray, shape (n,)
        Arc length of each point along the curve.
    theta0 : float
        The tangent angle at the first point: the clamp's direction.
    """

    points: np.ndarray
    s: np.ndarray
    theta0: float
    _spline: CubicSpline = field(repr=False)
    _u: np.ndarray = field(repr=False)
    _dense_u: np.ndarray = field(repr=False)
    _dense_angle: np.ndarray = field(repr=False)

    @property
    def length(self) -> float:
        """Arc length ``L`` of the curve."""
        return float(self.s[-1])

    def _arc(self, u: np.ndarray) -> np.ndarray:
        """Arc length at spline parameters ``u``."""
        j = np.clip(np.searchsorted(self._u, u, side="right") - 1, 0, self._u.size - 2)
        start = self._u[j]
        half = 0.5 * (u - start)
        nodes = start[:, None] + half[:, None] * (1.0 + _GAUSS_X[None, :])
        speed = np.hypot(*np.moveaxis(self._spline(nodes, 1), -1, 0))
        return self.s[j] + half * (speed @ _GAUSS_W)

    def _parameter(self, s: np.ndarray) -> np.ndarray:
        """Spline parameters at arc lengths ``s`` (Newton on the arc length, from the
        piecewise-linear guess)."""
        u = np.interp(s, self.s, self._u)
        for _ in range(4):
            speed = np.hypot(*np.moveaxis(self._spline(u, 1), -1, 0))
            u = u - (self._arc(u) - s) / speed
        return u

    def xy(self, s: Sequence[float] | np.ndarray) -> np.ndarray:
        """Points at arc lengths ``s``, shape (len(s), 2)."""
        return self._spline(self._parameter(np.asarray(s, dtype=float)))

    def angle(self, s: Sequence[float] | np.ndarray) -> np.ndarray:
        """Tangent angle at arc lengths ``s``, continuous along the curve from ``theta0``."""
        u = self._parameter(np.asarray(s, dtype=float))
        dx, dy = np.moveaxis(self._spline(u, 1), -1, 0)
        raw = np.arctan2(dy, dx)
        reference = np.interp(u, self._dense_u, self._dense_angle)
        return raw + 2.0 * np.pi * np.round((reference - raw) / (2.0 * np.pi))


def smooth_curve(points: np.ndarray, clamp_angle: float | None = None) -> SmoothCurve:
    """The :class:`SmoothCurve` through ``points`` (at least 3, none repeated).

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The shape's points, the first where the rod leaves the clamp.
    clamp_angle : float, optional
        The clamp's direction, imposed as the curve's tangent at the first point; without it
        the tangent of the not-a-knot spline.

    Raises
    ------
    InputError
        Fewer than 3 points, or two consecutive points at one place.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 3:
        raise InputError("a smooth curve needs at least 3 points (x, y)")
    chords = np.hypot(*np.diff(points, axis=0).T)
    if np.any(chords <= 0.0):
        raise InputError("two consecutive points of the shape are at one place")
    u = np.concatenate(([0.0], np.cumsum(chords)))
    if clamp_angle is None:
        spline = CubicSpline(u, points, bc_type="not-a-knot")
    else:
        start = (1, np.array([np.cos(clamp_angle), np.sin(clamp_angle)]))
        spline = CubicSpline(u, points, bc_type=(start, "not-a-knot"))
    half = 0.5 * np.diff(u)
    nodes = u[:-1, None] + half[:, None] * (1.0 + _GAUSS_X[None, :])
    speed = np.hypot(*np.moveaxis(spline(nodes, 1), -1, 0))
    s = np.concatenate(([0.0], np.cumsum(half * (speed @ _GAUSS_W))))
    dense_u = np.linspace(0.0, u[-1], _DENSE * (u.size - 1) + 1)
    dense_angle = np.unwrap(np.arctan2(*np.moveaxis(spline(dense_u, 1), -1, 0)[::-1]))
    theta0 = float(dense_angle[0]) if clamp_angle is None else float(clamp_angle)
    dense_angle = dense_angle + 2.0 * np.pi * np.round((theta0 - dense_angle[0]) / (2.0 * np.pi))
    return SmoothCurve(points, s, theta0, spline, u, dense_u, dense_angle)


@dataclass(frozen=True)
class Grid:
    """A discrete rod of ``n_nodes`` nodes standing for a continuous rod of ``length``, its
    first edge centred on the clamp (and, for ``far_clamped``, its last edge on the far one).

    Attributes
    ----------
    n_nodes : int
    length : float
        ``L``, the continuous rod's length.
    far_clamped : bool
        The far end is clamped too (else free or pinned at the last node).
    """

    n_nodes: int
    length: float
    far_clamped: bool = False

    @property
    def dl(self) -> float:
        """Edge length: ``L / (N - 3/2)``, or ``L / (N - 2)`` with the far end clamped."""
        return self.length / (self.n_nodes - (2.0 if self.far_clamped else 1.5))

    @property
    def node_s(self) -> np.ndarray:
        """Arc length of each node from the clamp, ``(i - 1/2) dl`` (node 0 in the clamp)."""
        return (np.arange(self.n_nodes) - 0.5) * self.dl

    @property
    def edge_s(self) -> np.ndarray:
        """Arc length of each edge's midpoint, ``e dl`` (edge 0 centred on the clamp)."""
        return np.arange(self.n_nodes - 1) * self.dl

    def turning(self, curve: SmoothCurve) -> tuple[float, np.ndarray]:
        """``curve`` on this grid: the clamp angle and the turning angles of the edges, each
        edge at the tangent angle of the curve at its midpoint (past the curve's end, the
        angle at its end)."""
        angles = curve.angle(np.minimum(self.edge_s, curve.length))
        return float(angles[0]), np.diff(angles)

    def node_zero(self, clamp_point: np.ndarray, theta0: float) -> np.ndarray:
        """Where node 0 lies: half an edge behind the clamp point, along the clamp."""
        return np.asarray(clamp_point, dtype=float) - 0.5 * self.dl * np.array(
            [np.cos(theta0), np.sin(theta0)])

    def read(self, nodes: np.ndarray, clamp_point: np.ndarray, theta0: float,
             s: np.ndarray) -> np.ndarray:
        """The continuous rod at arc lengths ``s``, read from the grid's ``nodes`` (the same
        units as ``clamp_point``): a cubic spline through the clamp point (leaving it along
        the clamp) and nodes 1 to N-1 at their arc lengths."""
        knots = np.concatenate(([0.0], self.node_s[1:]))
        values = np.vstack([np.asarray(clamp_point, dtype=float), nodes[1:]])
        start = (1, np.array([np.cos(theta0), np.sin(theta0)]))
        return CubicSpline(knots, values, bc_type=(start, "not-a-knot"))(np.asarray(s))

    def at(self, s: float) -> tuple[int, float]:
        """The node just before arc length ``s`` and the fraction of the way to the next: a
        point load at ``s`` shared between them conserves its force and, to second order, its
        moment."""
        position = s / self.dl + 0.5
        node = int(np.clip(np.floor(position), 1, self.n_nodes - 2))
        return node, float(np.clip(position - node, 0.0, 1.0))


def extrapolate(coarse: np.ndarray, fine: np.ndarray, ratio: float,
                order: int = ORDER) -> np.ndarray:
    """Richardson extrapolation of an answer at two grids whose errors are ``C dl^order``:
    ``fine + (fine - coarse) / (ratio^order - 1)``, ``ratio`` the coarse edge over the fine."""
    return fine + (fine - coarse) / (ratio**order - 1.0)
