"""The continuum elastica of a clamped-free rod under its own weight and a dead tip force.

The reference the discrete models converge to (docs/physics.md, sections 5 and 13). With
lengths in units of the rod length ``L``, ``q = rho A g L^3 / EI = (L / L_gb)^3 / 2``, the
natural curvature ``kappabar(s)`` and a tip force ``P`` in units of ``EI / L^2``, the bending
moment ``m = theta' - kappabar`` (units of ``EI / L``) and the force ``N(s) = P - q (1 - s) e_y``
carried across the section at ``s``:

    theta' = kappabar(s) + m,   m' = N_x sin(theta) - N_y cos(theta),
    x' = cos(theta),  y' = sin(theta),
    theta(0) = theta0,  m(1) = 0,  x(0) = y(0) = 0.

For a straight rod without a tip force this is ``theta'' = q (1 - s) cos(theta)``. A
hard-magnetic rod (docs/physics.md, section 14) adds the body torque of its magnetisation,
``m' = ... + lam(s) sin(theta + alpha(s) - phi_B)`` with ``lam = A M |B| L^2 / EI``
(:func:`magnetic_elastica`). Solved with :func:`scipy.integrate.solve_bvp` and continuation in
the load.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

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
    dense: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False)
    """The solver's cubic interpolant of ``(theta, m, x, y)``, where there is one."""

    @property
    def tip(self) -> np.ndarray:
        """Free-end position in units of ``L``."""
        return np.array([self.x[-1], self.y[-1]])

    def at(self, s: np.ndarray) -> np.ndarray:
        """Positions at arc lengths ``s`` (units of ``L``), shape (len(s), 2): the solver's
        cubic interpolant, or linear between its mesh nodes where there is none."""
        if self.dense is not None:
            return self.dense(np.asarray(s, dtype=float))[2:4].T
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
    return loaded_elastica(q, theta0=theta0, tol=tol)


def loaded_elastica(q: float, *, kappabar: Callable[[np.ndarray], np.ndarray] | None = None,
                    tip_force: tuple[float, float] = (0.0, 0.0), theta0: float = 0.0,
                    tol: float = 1e-10) -> Elastica:
    """The elastica of the module docstring: weight ``q``, natural curvature ``kappabar(s)``
    (units of ``1 / L``, straight when None) and dead tip force ``tip_force`` (units of
    ``EI / L^2``), clamped at ``theta0``.

    The load (weight and tip force together) is raised in steps of at most 2 in ``q`` and in
    ``|P|``, each solve starting from the last.

    Raises
    ------
    RuntimeError
        If ``solve_bvp`` fails at some load step.

    Examples
    --------
    Mattiasson's weightless cantilever under a tip load ``P L^2 / EI = 1`` drops 0.30172 L:

    >>> tip = loaded_elastica(0.0, tip_force=(0.0, -1.0)).tip
    >>> round(float(-tip[1]), 5)
    0.30172
    """
    q = check_real("q", q, "nonnegative")
    force = np.array([check_real("tip force", v, "finite") for v in tip_force])
    curvature = (lambda t: np.zeros_like(t)) if kappabar is None else kappabar
    s = np.linspace(0.0, 1.0, 201)
    state = np.vstack([theta0 + np.cumsum(np.r_[0.0, curvature(s[1:]) * np.diff(s)]),
                       np.zeros_like(s), s * np.cos(theta0), s * np.sin(theta0)])
    state[2:] = np.vstack([np.cumsum(np.r_[0.0, np.cos(state[0, 1:]) * np.diff(s)]),
                           np.cumsum(np.r_[0.0, np.sin(state[0, 1:]) * np.diff(s)])])

    def bc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.array([a[0] - theta0, b[1], a[2], a[3]])

    steps = max(1, int(np.ceil(max(q, float(np.hypot(*force))) / 2.0)))
    sol = None
    for fraction in np.linspace(1.0 / steps, 1.0, steps):

        def rhs(t: np.ndarray, y: np.ndarray, fraction: float = fraction) -> np.ndarray:
            nx = fraction * force[0]
            ny = fraction * (force[1] - q * (1.0 - t))
            return np.vstack([curvature(t) + y[1], nx * np.sin(y[0]) - ny * np.cos(y[0]),
                              np.cos(y[0]), np.sin(y[0])])

        sol = solve_bvp(rhs, bc, s, state, tol=tol, max_nodes=100000)
        if not sol.success:
            raise RuntimeError(f"solve_bvp failed at {fraction:.3g} of the load: {sol.message}")
        s, state = sol.x, sol.y
    return Elastica(q=float(q), s=s, theta=state[0], x=state[2], y=state[3], dense=sol.sol)


def magnetic_elastica(lam: Sequence[float], field_angle: float, *,
                      alpha: Sequence[float] | None = None, q: float = 0.0,
                      kappabar: Callable[[np.ndarray], np.ndarray] | None = None,
                      theta0: float = 0.0, tol: float = 1e-10) -> Elastica:
    """The hard-magnetic elastica of a rod in K equal segments, each magnetised uniformly:
    ``(theta' - kappabar)' = q (1 - s) cos(theta) + lam_i sin(theta + alpha_i - phi_B)`` on
    segment i (docs/physics.md, section 14), ``lam_i = A M_i |B| L^2 / EI`` the magneto-elastic
    number, ``alpha_i`` the magnetisation's angle to the tangent (0 when None), ``phi_B`` the
    field's angle.

    Each segment is its own unknown on ``[0, 1]``, joined to the next by continuity of
    ``theta``, the moment and the position, so that the torque's jumps fall on mesh nodes;
    :func:`scipy.integrate.solve_bvp` with continuation in the loads (steps of at most 2).

    Examples
    --------
    A uniform magnetisation along the rod is a dead tip force ``lam`` along the field:
    across a straight rod, Mattiasson's ``P L^2 / EI = 1`` rises by 0.30172 L:

    >>> tip = magnetic_elastica([1.0], np.pi / 2).tip
    >>> round(float(tip[1]), 5)
    0.30172
    """
    lam_i = np.asarray(lam, dtype=float)
    k = lam_i.size
    alpha_i = np.zeros(k) if alpha is None else np.asarray(alpha, dtype=float)
    curvature = (lambda t: np.zeros_like(t)) if kappabar is None else kappabar
    h = 1.0 / k
    t = np.linspace(0.0, 1.0, 101)
    arc = (np.arange(k)[:, None] + t[None, :]) * h                      # (k, nodes)
    state = np.zeros((4 * k, t.size))
    state[0::4] = theta0 + arc * 0.0
    state[2::4] = arc * np.cos(theta0)
    state[3::4] = arc * np.sin(theta0)

    def bc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        joins = [a[4 * i:4 * i + 4] - b[4 * i - 4:4 * i] for i in range(1, k)]
        return np.concatenate([[a[0] - theta0, a[2], a[3], b[4 * k - 3]], *joins])

    steps = max(1, int(np.ceil(max(q, float(np.max(np.abs(lam_i)))) / 2.0)))
    sol = None
    for fraction in np.linspace(1.0 / steps, 1.0, steps):

        def rhs(x: np.ndarray, y: np.ndarray, fraction: float = fraction) -> np.ndarray:
            out = np.empty_like(y)
            for i in range(k):
                s = (i + x) * h
                theta = y[4 * i]
                out[4 * i] = h * (curvature(s) + y[4 * i + 1])
                out[4 * i + 1] = h * fraction * (
                    q * (1.0 - s) * np.cos(theta)
                    + lam_i[i] * np.sin(theta + alpha_i[i] - field_angle))
                out[4 * i + 2] = h * np.cos(theta)
                out[4 * i + 3] = h * np.sin(theta)
            return out

        sol = solve_bvp(rhs, bc, t, state, tol=tol, max_nodes=100000)
        if not sol.success:
            raise RuntimeError(f"solve_bvp failed at {fraction:.3g} of the load: {sol.message}")
        t, state = sol.x, sol.y
    s_all = np.concatenate([(i + t[:-1] if i < k - 1 else i + t) * h for i in range(k)])
    pick = [np.concatenate([state[4 * i + j, :-1] if i < k - 1 else state[4 * i + j]
                            for i in range(k)]) for j in (0, 2, 3)]
    return Elastica(q=float(q), s=s_all, theta=pick[0], x=pick[1], y=pick[2])
