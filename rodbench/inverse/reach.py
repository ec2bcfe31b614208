"""When a design reaches its target: the one rule of ``design``, ``designable`` and their
figures (docs/guide/command-line.md, "When a target is reached").

Without a material, a design reaches its target when its loaded rod converges and its eq. (7)
error is within the larger of

- the stated tolerance: :data:`EXACT_TOLERANCE` for an exact target, :data:`NOISE_TOLERANCE`
  times the noise ``sigma / L`` for a measured one;
- the precision of the numbers given (:func:`given_precision`): half a unit in the last decimal
  place they are written with (a CSV's own digits), at least float64's round-off for an array.
  A rod of equal edges cannot follow points rounded to ``+-h``: each edge's length is known to
  about ``h`` and the nodes add the edges up, a random walk of ``sqrt(N)`` steps along the rod,
  so the tolerance is ``h sqrt(N) / L`` (:func:`reach_tolerance`).

With a material, the made rod reaches its target when its largest distance from the target's
points is within the fabrication tolerance (:mod:`rodbench.pipeline.physical`).
"""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np

EXACT_TOLERANCE = 1e-9
"""Eq. (7) error within which a design reaches an exact (noise-free) target."""
NOISE_TOLERANCE = 2.0
"""A measured target's tolerance in units of its noise ``sigma`` (per coordinate, over ``L``):
points off the rod by ``sigma`` per coordinate lie ``sqrt(pi / 2) sigma = 1.25 sigma`` from it on
average (eq. 7), so a design within twice the noise is one the points cannot tell from exact."""


def given_precision(points: np.ndarray) -> float:
    """Half a unit in the last decimal place of the numbers ``points`` (their units), at least
    float64's round-off of the largest.

    The last decimal place of each number is that of the shortest decimal that reads back as it
    (``repr``), so the digits a CSV gives them with: ``0.123456789`` read from a file written to
    9 decimal places gives ``5e-10``; a computed array, about ``1e-16`` of its largest value.
    """
    values = np.asarray(points, dtype=float).ravel()
    values = values[np.isfinite(values)]
    if values.size == 0:
        return 0.0
    finest = min(Decimal(repr(float(v))).as_tuple().exponent for v in values)
    round_off = float(np.finfo(float).eps * np.abs(values).max())
    return max(0.5 * 10.0 ** int(finest), round_off)


def reach_tolerance(stated: float, precision: float, n_nodes: int, length: float) -> float:
    """Eq. (7) error within which a design reaches its target: the ``stated`` tolerance or the
    ``precision`` of the numbers given (:func:`given_precision`, the target's units) as it adds
    up along the ``n_nodes`` nodes of a rod of ``length``, ``h sqrt(N) / L``, whichever is
    larger."""
    return max(stated, precision * math.sqrt(n_nodes) / length)


def reaches(error: float, tolerance: float, converged: bool = True) -> bool:
    """The rule itself: a converged loaded rod whose miss is within ``tolerance``: the eq. (7)
    ``error`` within :func:`reach_tolerance`, or for the made rod its largest distance from
    the target's points, over ``L``, within the fabrication tolerance."""
    return bool(converged and error <= tolerance)
