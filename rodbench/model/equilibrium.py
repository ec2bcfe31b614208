"""The result type shared by the static solver and the DER model."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(slots=True)
class Equilibrium:
    """A deformed shape and how it was reached.

    Attributes
    ----------
    turning : ndarray, shape (N-2,)
        Deformed turning angles, radians.
    xy : ndarray, shape (N, 2)
        Node coordinates in units of ``dl``, node 0 at the origin.
    converged : bool
        The solver met its convergence criterion.
    stable : bool
        Converged and the equilibrium is a strict local energy minimum (the LDL^T pivots of
        the Hessian are all positive). Never true when ``converged`` is false.
    iterations : int
        Newton iterations (static) or time steps (DER).
    residual : float
        Largest gradient entry relative to the largest moment in the rod (static), or largest
        force relative to the rod's weight (DER).
    theta0 : float
        Orientation of the clamped first edge.
    fold : bool
        The slowly-loaded stable branch ends in a fold before full load (static solver): the
        rod snaps through there, and the shape it lands on depends on the dynamics, so the
        returned shape is one possible landing, not the statics' answer.
    fold_load : float or None
        Load fraction (0 to 1) of the first fold; None when ``fold`` is false.
    info : dict
        Solver-specific details (continuation steps, smallest pivot, simulated time...).
    """

    turning: np.ndarray
    xy: np.ndarray
    converged: bool
    stable: bool
    iterations: int
    residual: float
    theta0: float = 0.0
    fold: bool = False
    fold_load: float | None = None
    info: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the result is a converged, stable equilibrium."""
        return self.converged and self.stable

    @property
    def n_nodes(self) -> int:
        return self.xy.shape[0]
