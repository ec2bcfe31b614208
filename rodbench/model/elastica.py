"""The continuum elastica of a straight clamped-free rod under its own weight.

The reference the discrete models converge to (docs/physics.md, section 5). With lengths in
units of the rod length ``L`` and ``q = rho A g L^3 / EI = (L / L_gb)^3 / 2``:

    theta'' = q (1 - s) cos(theta),  theta(0) = theta0,  theta'(1) = 0,
    x' = cos(theta),  y' = sin(theta),  x(0) = y(0) = 0.

Solved with :func:`scipy.integrate.solve_bvp` and continuation in ``q``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_bvp

from rodbench.validation import check_real


@dataclass(frozen=True)
class Elastica:
    """Continuum solution: arc length ``s`` in [0, 1] and ``theta``, ``x``, ``y`` on it."""

    q: float
    s: np.ndarray
    theta: np.ndarray
    x: np.ndarray
    y: np.ndarray

    @property
    def tip(self) -> np.ndarray:
        """Free-end position in units of ``L``."""
        return np.array([self.x[-1], self.y[-1]])

    def at(self, s: np.ndarray) -> np.ndarray:
        """Positions at arc lengths ``s`` (units of ``L``), shape (len(s), 2)."""
        return np.column_stack([np.interp(s, self.s, self.x), np.interp(s, self.s, self.y)])


def q_from_length(length_over_lgb: float) -> float:
    """``q = (L / L_gb)^3 / 2`` (docs/physics.md, section 5)."""
    return 0.5 * float(length_over_lgb) ** 3


def cantilever_elastica(q: float, theta0: float = 0.0, tol: float = 1e-10) -> Elastica:
    """Large-deflection shape of a straight cantilever under its own weight.

    Parameters
    ----------
    q : float
        Load parameter ``rho A g L^3 / EI``, non-negative.
    theta0 : float
        Clamp angle.
    tol : float
        Tolerance passed to ``solve_bvp``.

    Raises
    ------
    RuntimeError
        If ``solve_bvp`` fails at some load step.

    Examples
    --------
    >>> tip = cantilever_elastica(39.24).tip
    >>> [round(float(v), 4) for v in tip]
    [0.2871, -0.8934]
    """
    q = check_real("q", q, "nonnegative")
    s = np.linspace(0.0, 1.0, 201)
    state = np.vstack([np.full_like(s, theta0), np.zeros_like(s), s * np.cos(theta0),
                       s * np.sin(theta0)])

    def bc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.array([a[0] - theta0, b[1], a[2], a[3]])

    steps = max(1, int(np.ceil(q / 2.0)))
    for load in np.linspace(q / steps, q, steps):

        def rhs(t: np.ndarray, y: np.ndarray, load: float = load) -> np.ndarray:
            return np.vstack([y[1], load * (1.0 - t) * np.cos(y[0]), np.cos(y[0]), np.sin(y[0])])

        sol = solve_bvp(rhs, bc, s, state, tol=tol, max_nodes=100000)
        if not sol.success:
            raise RuntimeError(f"solve_bvp failed at q = {load:g}: {sol.message}")
        s, state = sol.x, sol.y
    return Elastica(q=float(q), s=s, theta=state[0], x=state[2], y=state[3])
