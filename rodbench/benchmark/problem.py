"""The inverse-design problem: a target deformed shape and how candidates are scored.

A :class:`Problem` holds the target in units of the edge length ``dl`` with node 0 at the
origin and the first edge clamped at ``theta0``. The problem, not the solver, computes the
reported error of a candidate natural shape (paper eq. 7 and docs/physics.md, section 6). Where
the clamp was measured with the rest of the target (``clamp_known`` false), node 0 and the
first edge are noisy too, and a solver may answer a :class:`ClampedDesign`: the natural shape
and the clamp it fitted, which the score then uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from rodbench.model.geometry import check_shape, clamp_angle, xy_to_turning
from rodbench.model.metrics import error_eq7, max_deviation, turning_rms_error
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene


@dataclass(frozen=True)
class Score:
    """Measures of one candidate natural shape.

    Attributes
    ----------
    error : float
        Paper eq. (7) between the candidate's deformed shape and the target.
    max_deviation : float
        Largest node distance over the rod length.
    natural_error : float or None
        RMS error of the natural turning angles against the true natural shape, if known.
    clean_error : float or None
        Eq. (7) against the clean target (noisy instances only).
    converged, stable : bool
        Flags of the candidate's forward solve. A design whose forward solve is not a
        converged, stable equilibrium is not a design a rod can hold.
    """

    error: float
    max_deviation: float
    natural_error: float | None
    clean_error: float | None
    converged: bool
    stable: bool


@dataclass(frozen=True)
class ClampedDesign:
    """A design with its own clamp, for a problem whose clamp was measured.

    Attributes
    ----------
    natural : ndarray, shape (N-2,)
        Natural turning angles.
    clamp_point : ndarray, shape (2,)
        Clamp (node 0) in the target's frame, units of ``dl``.
    clamp_angle : float
        Clamp angle (first edge), radians.
    """

    natural: np.ndarray
    clamp_point: np.ndarray
    clamp_angle: float


@dataclass(frozen=True, eq=False)
class Problem:
    """One inverse-design instance.

    Attributes
    ----------
    family, instance : str
        Problem family and instance id; ``name`` is ``family/instance``.
    seed : int
        Seed the instance was generated from (same triple, same arrays).
    target : ndarray, shape (N, 2)
        Target deformed shape in units of ``dl``, node 0 at the origin, equal spacing.
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    natural : ndarray, shape (N-2,), optional
        True natural turning angles, where known.
    clean_target : ndarray, shape (N, 2), optional
        Target before measurement noise (noisy instances).
    feasible : bool, optional
        Whether some natural shape holds the target as a stable equilibrium, where known.
    physical : dict
        Physical parameters the instance came from (E, r, rho, g, dl, ...), where known.
    description : str
        One line on what the instance is.
    tags : dict
        Family-specific facts (noise level, paper figure, ...).
    clamp_known : bool
        Whether node 0 and the first edge of the target are the rod's clamp exactly (default).
        False where they were measured with noise like every other point: a solver may then
        answer a :class:`ClampedDesign`.
    scene : Scene, optional
        The rod's profile, loads and supports (docs/physics.md, section 10); None for the
        default scene, a uniform clamped-free rod under its own weight.
    """

    family: str
    instance: str
    seed: int
    target: np.ndarray
    dl_over_lgb: float
    natural: np.ndarray | None = None
    clean_target: np.ndarray | None = None
    feasible: bool | None = None
    physical: dict[str, float] = field(default_factory=dict)
    description: str = ""
    tags: dict[str, Any] = field(default_factory=dict)
    clamp_known: bool = True
    scene: Scene | None = None

    def __post_init__(self) -> None:
        target = check_shape(self.target)
        object.__setattr__(self, "target", target)
        if self.natural is not None and np.shape(self.natural) != (target.shape[0] - 2,):
            raise ValueError(f"{self.name}: natural has shape {np.shape(self.natural)}")
        if self.clean_target is not None and np.shape(self.clean_target) != target.shape:
            raise ValueError(f"{self.name}: clean_target has shape {np.shape(self.clean_target)}")
        if not self.dl_over_lgb > 0:
            raise ValueError(f"{self.name}: dl_over_lgb must be positive")
        if self.scene is not None:
            if self.scene.is_default:
                object.__setattr__(self, "scene", None)
            else:
                self.scene.check_nodes(target.shape[0])

    @property
    def name(self) -> str:
        return f"{self.family}/{self.instance}"

    @property
    def n_nodes(self) -> int:
        return self.target.shape[0]

    @cached_property
    def theta0(self) -> float:
        """Orientation of the clamped first edge."""
        return clamp_angle(self.target)

    @cached_property
    def target_turning(self) -> np.ndarray:
        """Turning angles of the target, shape (N-2,)."""
        return xy_to_turning(self.target)[1]

    def score(self, natural_turning: np.ndarray,
              clamp: tuple[np.ndarray, float] | None = None) -> Score:
        """Forward-solve a candidate natural shape and measure it against the target.

        ``clamp`` is ``(clamp_point, clamp_angle)`` of a :class:`ClampedDesign`, allowed only
        where the clamp was measured (``clamp_known`` false); by default the rod is clamped
        at node 0 of the target along its first edge.
        """
        point, angle = self.target[0], self.theta0
        if clamp is not None:
            if self.clamp_known:
                raise ValueError(f"{self.name}: its clamp is known; a design cannot move it")
            point, angle = np.asarray(clamp[0], dtype=float), float(clamp[1])
        eq = solve_scene(natural_turning, self.dl_over_lgb, angle, self.scene)
        xy = eq.xy + point
        return Score(
            error=error_eq7(xy, self.target),
            max_deviation=max_deviation(xy, self.target),
            natural_error=None
            if self.natural is None
            else turning_rms_error(natural_turning, self.natural),
            clean_error=None if self.clean_target is None else error_eq7(xy, self.clean_target),
            converged=eq.converged,
            stable=eq.stable,
        )
