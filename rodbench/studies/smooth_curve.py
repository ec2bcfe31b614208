"""The smooth curve through a shape's points, by arc length: how ``bench peers`` reads a shape.

A designed natural shape is made as the smooth curve through its points, and a target is
compared with a rod at its points' arc lengths along the smooth curve through them. The curve
is the cubic spline through the points in the chord-length parameter ``u`` (not-a-knot ends,
:class:`scipy.interpolate.CubicSpline`), extended past its ends by its end cubics; its arc
length ``S(u) = int_0^u |x'(v)| dv`` is integrated by Gauss-Legendre quadrature on each
interval, and points at given arc lengths are found by Newton's method on ``S(u) = sigma``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

GAUSS_POINTS = 10
"""Gauss-Legendre points per interval of the arc-length integral (exact to degree 19)."""
NEWTON_STEPS = 8
"""Newton steps of the inversion ``S(u) = sigma``; each one squares the relative error, which
starts at the chord's deviation from the arc (below 1e-2 on an interval turning 0.5 rad)."""

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(GAUSS_POINTS)


@dataclass(frozen=True)
class SmoothCurve:
    """The cubic spline through a polyline in its chord-length parameter, with arc lengths.

    Attributes
    ----------
    spline : CubicSpline
        ``u -> (x, y)``.
    knots : ndarray, shape (M,)
        The chord-length parameter of the points (0 at the first).
    arc : ndarray, shape (M,)
        The arc length of the curve at the points (0 at the first).
    """

    spline: CubicSpline
    knots: np.ndarray
    arc: np.ndarray

    @property
    def length(self) -> float:
        """The arc length from the first point to the last."""
        return float(self.arc[-1])

    def _speed(self, u: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.spline(u, 1), axis=-1)

    def _arc_between(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``int_a^b |x'(u)| du`` for arrays of bounds (Gauss-Legendre)."""
        half = 0.5 * (b - a)
        u = (0.5 * (a + b))[..., None] + half[..., None] * _NODES
        return half * (self._speed(u) * _WEIGHTS).sum(axis=-1)

    def at_arc(self, sigma: np.ndarray) -> np.ndarray:
        """Points of the curve at arc lengths ``sigma`` (negative ones before the first point,
        past :attr:`length` after the last: on the end cubics' extensions).

        Returns
        -------
        ndarray, shape (len(sigma), 2)
        """
        sigma = np.asarray(sigma, dtype=float)
        k = np.clip(np.searchsorted(self.arc, sigma, side="right") - 1, 0, self.arc.size - 2)
        start = self.knots[k]
        scale = (self.knots[k + 1] - start) / (self.arc[k + 1] - self.arc[k])
        u = start + (sigma - self.arc[k]) * scale
        for _ in range(NEWTON_STEPS):
            u = u - (self.arc[k] + self._arc_between(start, u) - sigma) / self._speed(u)
        return self.spline(u)


def smooth_curve(points: np.ndarray) -> SmoothCurve:
    """The :class:`SmoothCurve` through ``points`` (shape (M, 2), M >= 4, distinct neighbours)."""
    points = np.asarray(points, dtype=float)
    knots = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    spline = CubicSpline(knots, points, axis=0)
    curve = SmoothCurve(spline, knots, np.zeros_like(knots))
    arc = np.concatenate([[0.0], np.cumsum(curve._arc_between(knots[:-1], knots[1:]))])
    return SmoothCurve(spline, knots, arc)
