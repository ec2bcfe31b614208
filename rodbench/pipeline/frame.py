"""A target in its frame: the user's units and origin, and the models' units of ``dl``.

The models take a shape as its clamp angle ``theta0`` and turning angles (paper eq. 11), with
lengths in units of the edge length ``dl`` and node 0 at the origin. A :class:`Shape` keeps
the user's frame (node 0, ``dl``) beside them, so that every step of the design pipeline works
in units of ``dl`` and its answers go back to the user's units and frame in one place.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Shape:
    """A rod shape and its frame.

    Attributes
    ----------
    xy : ndarray, shape (N, 2)
        Node coordinates in the user's units and frame, node 0 (the clamped one) first.
    origin : ndarray, shape (2,)
        Node 0.
    theta0 : float
        Orientation of the clamped first edge, radians from the x axis.
    turning : ndarray, shape (N-2,)
        Turning angles at the interior nodes (paper eq. 11), radians.
    dl : float
        Edge length, in the user's units.
    name : str
        The file's stem, or ``"shape"`` for an array.
    rod_length : float, optional
        The length of the rod the nodes stand for, where it is not ``(N - 1) dl``: a discrete
        rod clamped at the middle of its first edge stands for a continuous rod half an edge
        shorter (:mod:`rodbench.model.continuum`).
    """

    xy: np.ndarray
    origin: np.ndarray
    theta0: float
    turning: np.ndarray
    dl: float
    name: str = "shape"
    rod_length: float | None = None

    @property
    def n_nodes(self) -> int:
        return self.xy.shape[0]

    @property
    def length(self) -> float:
        """Rod length, in the user's units: ``(N - 1) dl`` unless ``rod_length`` says
        otherwise."""
        return (self.n_nodes - 1) * self.dl if self.rod_length is None else self.rod_length

    @property
    def last_angle(self) -> float:
        """Orientation of the last edge, radians from the x axis (paper eq. 13)."""
        return self.theta0 + float(np.sum(self.turning))

    @property
    def in_dl(self) -> np.ndarray:
        """Node coordinates in units of ``dl`` with node 0 at the origin (the models' frame)."""
        return (self.xy - self.origin) / self.dl

    def to_frame(self, xy_in_dl: np.ndarray) -> np.ndarray:
        """Coordinates in units of ``dl`` with node 0 at the origin -> this shape's frame."""
        return self.origin + self.dl * np.asarray(xy_in_dl)
