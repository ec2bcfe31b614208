"""Self-contact of a rod shape: does the rod of radius ``r`` pass through itself?

The static model has no contact (paper section 2, assumption 3), so a shape in which two parts
of the rod come closer than its diameter ``2 r`` is no physical rod: a natural shape like that
cannot be made, a deformed one cannot be reached (docs/physics.md, section 11). Two points of
the centreline count as in contact when they are closer in space than ``2 r`` and further
apart along the rod than ``pi r``: a bend of radius ``R`` brings points ``pi R`` apart along the
rod to ``2 R`` in space, so nearer points are a tight bend, not a contact. Each edge is a
segment; the check (:func:`self_contact`) is a compiled uniform-grid search, ``O(N)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _contact_kernels as kernels
from rodbench.validation import check_real

GAP_OVER_RADIUS = math.pi
"""Arc length along the rod, in radii, below which two close points are a bend, not a contact:
a bend of radius ``R`` brings points ``pi R`` apart along it within ``2 R`` of each other."""


@dataclass(frozen=True)
class SelfContact:
    """Where a rod shape passes through itself.

    Attributes
    ----------
    radius : float
        Rod radius checked, the shape's units.
    pairs : ndarray of int, shape (K, 2)
        Edges ``(i, j)``, ``i < j``, closer than the diameter (edge ``i`` joins nodes ``i``
        and ``i + 1``), ordered by ``i`` then ``j``.
    distance : ndarray, shape (K,)
        Segment distance of each pair, the shape's units.
    places : ndarray, shape (P, 2)
        One row per place of contact (pairs of neighbouring edges touching the same way are
        one place): the arc lengths from the clamp, the shape's units, of the two closest
        points of its closest pair.
    """

    radius: float
    pairs: np.ndarray
    distance: np.ndarray
    places: np.ndarray

    @property
    def found(self) -> bool:
        """Some part of the rod passes within its diameter of another."""
        return bool(self.pairs.shape[0])

    @property
    def closest(self) -> float:
        """Smallest distance between two parts in contact (inf when none)."""
        return float(self.distance.min()) if self.found else math.inf

    def describe(self, unit: str = "") -> str:
        """``"2 places, at s = 0.12 and 0.31 (...)"``: the places as arc-length pairs."""
        where = ", ".join(f"s = {a:.3g} and {b:.3g}{unit}" for a, b in self.places[:3])
        more = f" and {len(self.places) - 3} more" if len(self.places) > 3 else ""
        return (f"{len(self.places)} place{'s' * (len(self.places) > 1)} ({where}{more}), "
                f"closest {self.closest:.3g}{unit} apart for a diameter of "
                f"{2 * self.radius:.3g}{unit}")

    def to_dict(self) -> dict[str, object]:
        """Plain values: the places as arc-length pairs, the closest distance, the pairs."""
        return {
            "places": [[float(a), float(b)] for a, b in self.places],
            "closest": None if not self.found else self.closest,
            "edge_pairs": int(self.pairs.shape[0]),
        }


def _checked(xy: np.ndarray) -> np.ndarray:
    xy = np.ascontiguousarray(xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 2:
        raise InputError(f"a rod shape is an (N, 2) array of N >= 2 nodes, got {xy.shape}")
    if not np.isfinite(xy).all():
        raise InputError("a rod shape's coordinates must be finite")
    if not (np.hypot(*np.diff(xy, axis=0).T) > 0.0).all():
        raise InputError("a rod shape has an edge of zero length")
    return xy


def _places(xy: np.ndarray, arc: np.ndarray, pairs: np.ndarray,
            distance: np.ndarray) -> np.ndarray:
    """Per place (:func:`_contact_kernels.contact_places`), the arc lengths of the closest
    points of its closest pair (:func:`_contact_kernels.segment_distance`)."""
    rows = []
    for k in kernels.contact_places(pairs, distance, xy.shape[0] - 1):
        i, j = pairs[k]
        _, s, t = kernels.segment_distance(*xy[i], *xy[i + 1], *xy[j], *xy[j + 1])
        rows.append((arc[i] + s * (arc[i + 1] - arc[i]), arc[j] + t * (arc[j + 1] - arc[j])))
    return np.array(rows, dtype=float).reshape(-1, 2)


def self_contact(xy: np.ndarray, radius: float) -> SelfContact:
    """Where the rod of centreline ``xy`` and radius ``radius`` passes through itself.

    Edges ``i < j`` are in contact when ``dist(edge i, edge j) < 2 r`` (segment-segment
    distance) and the rod between them, ``s_j - s_{i+1}``, is longer than ``pi r``
    (:data:`GAP_OVER_RADIUS`; docs/physics.md, section 11).

    Parameters
    ----------
    xy : array_like, shape (N, 2)
        The centreline's nodes from the clamp to the free end, any units.
    radius : float
        Rod radius, the same units.

    Returns
    -------
    SelfContact
        The pairs in contact and the places; ``found`` is false for a rod clear of itself.

    Examples
    --------
    A rod bent into a full circle of radius 1 and on: its free part overlaps the start.

    >>> import numpy as np
    >>> phi = np.linspace(0.0, 2.5 * np.pi, 81)
    >>> contact = self_contact(np.column_stack([np.sin(phi), 1 - np.cos(phi)]), 0.05)
    >>> contact.found, len(contact.places)
    (True, 1)
    >>> self_contact(np.column_stack([np.linspace(0, 1, 11), np.zeros(11)]), 0.05).found
    False
    """
    xy = _checked(xy)
    radius = check_real("radius", radius, "positive")
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))))
    capacity = 4 * xy.shape[0]
    while True:
        pairs = np.empty((capacity, 2), dtype=np.int64)
        distance = np.empty(capacity)
        count = kernels.self_contacts(xy, arc, 2.0 * radius, GAP_OVER_RADIUS * radius,
                                      pairs, distance)
        if count <= capacity:
            break
        capacity = count
    pairs, distance = pairs[:count], distance[:count]
    return SelfContact(radius, pairs, distance, _places(xy, arc, pairs, distance))
