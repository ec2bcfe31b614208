"""Smooth natural shapes: the rule a closest design keeps to, its penalty and a smooth basis.

Where no rod reaches a target, the closest design of the discrete model can be a zigzag: natural
turning angles of alternating sign that crumple the loaded rod into a cloud of nodes near the
target, which no one can make and which the continuous rod does not follow. A smooth design
keeps to a rule read off the target's turning angles ``phihat`` (docs/physics.md, section 4.3):

- **sign changes**: the natural turning angles ``x`` change sign at most
  ``S(phihat) + SIGN_SLACK`` times, ``S`` counting the sign changes of a sequence once the
  angles below ``t = SIGN_FRACTION max |phihat|`` are dropped (the same ``t`` for both);
- **no kinks**: every second difference ``(D2 x)_i = x_i - 2 x_{i+1} + x_{i+2}`` is at most
  ``KINK_RATIO max |x| + |(D2 phihat)_i|``: no jump of natural curvature between neighbouring
  edges beyond half the design's largest curvature and the target's own jump there (a
  zigzag's second differences are about four times its angles, a smooth curve's a small
  fraction of them).

The search is led there by the roughness ``rho(x) = sqrt(mean_i (w_i (D2 x)_i)^2)`` with
weights ``w_i = 1 / (1 + |(D2 phihat)_i| / t)`` (the design may bend where the target bends
itself), added to the error as ``e(x) + weight rho(x)``, and by a basis of cubic B-splines in
which the global search draws its natural shapes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

SIGN_FRACTION = 0.05
"""Turning angles below this fraction of the target's largest one carry no sign."""
SIGN_SLACK = 2
"""Sign changes of a smooth design beyond the target's own."""
KINK_RATIO = 0.5
"""Largest second difference of a smooth design's natural turning angles, over its largest
angle, beyond the target's own second difference at the same place."""
SPLINE_DEGREE = 3
"""Degree of the B-splines of :func:`spline_basis` (cubic: curvature continuous)."""


def sign_changes(angles: np.ndarray, threshold: float) -> int:
    """Sign changes of ``angles`` once those with ``|angle| < threshold`` are dropped."""
    angles = np.asarray(angles, dtype=float)
    signs = np.sign(angles[np.abs(angles) >= threshold])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def spline_basis(m: int, modes: int) -> np.ndarray:
    """Cubic B-splines on ``m`` equally spaced angles, shape (m, k), ``k = min(modes, m)``.

    ``x = B c`` is a cubic spline through the angle indices with ``k`` coefficients on a clamped
    uniform knot vector; B-splines sum to one and are non-negative, so ``max |x| <= max |c|``
    and ``x`` changes sign no more often than ``c`` does (variation diminishing). Where
    ``m <= modes`` or the spline would have too few knots, the identity.
    """
    if m <= modes or modes <= SPLINE_DEGREE:
        return np.eye(m)
    inner = np.linspace(0.0, 1.0, modes - SPLINE_DEGREE + 1)
    knots = np.concatenate((np.zeros(SPLINE_DEGREE), inner, np.ones(SPLINE_DEGREE)))
    points = (np.arange(m) + 0.5) / m
    return BSpline.design_matrix(points, knots, SPLINE_DEGREE).toarray()


@dataclass(frozen=True)
class SmoothRule:
    """The smoothness rule of one target (module docstring).

    Attributes
    ----------
    threshold : float
        ``t``, radians: angles below it carry no sign.
    allowed_sign_changes : int
        ``S(phihat) + SIGN_SLACK``.
    target_kinks : ndarray, shape (m-2,)
        ``|D2 phihat|``, the target's own second differences.
    weights : ndarray, shape (m-2,)
        ``w_i`` of the roughness.
    n_angles : int
        ``m``, the natural turning angles of a design.
    """

    threshold: float
    allowed_sign_changes: int
    target_kinks: np.ndarray
    weights: np.ndarray
    n_angles: int

    @classmethod
    def of(cls, target_turning: np.ndarray) -> SmoothRule:
        """The rule of a target's turning angles ``phihat``, shape (m,)."""
        phihat = np.asarray(target_turning, dtype=float)
        threshold = SIGN_FRACTION * float(np.max(np.abs(phihat), initial=0.0))
        kinks = np.abs(np.diff(phihat, 2))
        weights = 1.0 / (1.0 + kinks / threshold) if threshold > 0 else np.ones_like(kinks)
        return cls(threshold, sign_changes(phihat, threshold) + SIGN_SLACK, kinks, weights,
                   phihat.size)

    def roughness(self, naturals: np.ndarray) -> np.ndarray:
        """``rho`` of each row of ``naturals``, shape (P, m) -> (P,): ``rho(x) = ||R x|| /
        sqrt(m-2)``, ``R = diag(w) D2`` applied as second differences (``O(m)``, no
        ``(m-2, m)`` matrix); 0 where ``m < 3``."""
        naturals = np.atleast_2d(np.asarray(naturals, dtype=float))
        if self.weights.size == 0:
            return np.zeros(naturals.shape[0])
        return np.sqrt(np.mean((self.weights * np.diff(naturals, 2, axis=1)) ** 2, axis=1))

    def sign_changes(self, natural: np.ndarray) -> int:
        """Sign changes of ``natural`` at the rule's threshold."""
        return sign_changes(natural, self.threshold)

    def largest_kink(self, natural: np.ndarray) -> float:
        """Largest ``|(D2 x)_i| - |(D2 phihat)_i|`` over ``max |x|`` (0 for a straight rod or
        fewer than three angles): a kink where it exceeds :data:`KINK_RATIO`."""
        natural = np.asarray(natural, dtype=float)
        scale = float(np.max(np.abs(natural), initial=0.0))
        if self.weights.size == 0 or scale == 0.0:
            return 0.0
        excess = np.abs(np.diff(natural, 2)) - self.target_kinks
        return max(float(np.max(excess)) / scale, 0.0)

    def allows(self, natural: np.ndarray) -> bool:
        """``natural`` keeps to the rule: few enough sign changes and no kink."""
        return (self.sign_changes(natural) <= self.allowed_sign_changes
                and self.largest_kink(natural) <= KINK_RATIO)

    def describe(self) -> str:
        """The rule in one clause, for a solver's message."""
        return (f"natural turning angles changing sign at most {self.allowed_sign_changes} "
                f"times (angles below {self.threshold:.3g} rad ignored) and no kink (second "
                f"differences at most {KINK_RATIO:g} of the largest angle beyond the "
                f"target's own)")
