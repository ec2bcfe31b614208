"""The first step of a design: the closed-form inverse and where its loaded rod settles.

The closed form (docs/physics.md, section 4) gives the natural shape for which the target is
an equilibrium, with the certificate of its stability; the forward solve of that natural
shape, the rod loaded slowly from zero gravity, says whether the rod a person makes from it
settles on the target or on another branch (section 7). A rod held at both ends has a family
of exact designs instead (section 10), of which a criterion picks one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.inverse.held import FAR_END_TOL, HeldDesign, design_held, far_end_miss
from rodbench.inverse.reach import reaches
from rodbench.model.geometry import clamp_angle, turning_to_xy, wrap_angle, xy_to_turning
from rodbench.model.metrics import error_eq7, max_deviation
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.pipeline.frame import Shape
from rodbench.pipeline.options import MEASURE_TOL


@dataclass(frozen=True)
class ClosedForm:
    """The closed-form design of a target (docs/physics.md, section 4) and where the rod
    loaded slowly from its natural state settles (the branch, docs/physics.md, section 7).

    Attributes
    ----------
    natural_xy : ndarray, shape (N, 2)
        The natural shape for which the target is an equilibrium, in the target's units and
        frame.
    stable : bool
        That equilibrium is stable (every LDL^T pivot of the Hessian positive).
    smallest_pivot : float
        The smallest pivot, units of ``EI / dl``; None for a rod held at both ends, whose
        family of designs has no single pivot.
    reached : bool
        The forward solve of the natural shape (loaded slowly from zero gravity) converges to
        the target: eq. (7) error within the target's tolerance.
    distance : float
        Largest node distance between that forward solve and the target, over ``L``.
    length : float
        Rod length ``L``, the target's units.
    held_note : str
        For a rod held at both ends whose family gave no kept member: what was tried
        (:attr:`rodbench.inverse.held.HeldDesign.note`); empty otherwise.
    natural_turning : ndarray or None
        The closed form's natural turning angles (None for a rod held at both ends).
    """

    natural_xy: np.ndarray
    stable: bool
    smallest_pivot: float | None
    reached: bool
    distance: float
    length: float
    held_note: str = ""
    natural_turning: np.ndarray | None = None

    @property
    def turning(self) -> np.ndarray:
        """The design's natural turning angles: the closed form's, or for a held rod's member
        read off its natural shape."""
        if self.natural_turning is not None:
            return self.natural_turning
        return xy_to_turning(self.natural_xy)[1]

    @property
    def note(self) -> str:
        """The sentence on a stable target the loaded rod does not reach; empty otherwise."""
        if not self.stable or self.reached:
            return ""
        return (f"the closed-form design holds the target if placed in it by hand; left to sag "
                f"from its natural shape it settles {self.distance * self.length:.3g} away in "
                f"the target's units ({self.distance:.3g} L)")

    def to_dict(self) -> dict[str, Any]:
        return {
            "stable": self.stable,
            "smallest_pivot": self.smallest_pivot,
            "reached": self.reached,
            "distance": self.distance,
            "distance_units": self.distance * self.length,
            "note": self.note,
            "held_note": self.held_note,
        }


def closed_form(shape: Shape, problem: Problem, tolerance: float) -> ClosedForm:
    """The closed-form design (docs/physics.md, section 4) and its forward solve: the rod
    loaded slowly from the natural state, which reaches the target or settles elsewhere."""
    inverse = natural_from_target(problem.target, problem.dl_over_lgb, scene=problem.scene)
    eq = solve_scene(inverse.natural, problem.dl_over_lgb, problem.theta0, problem.scene,
                     tol=MEASURE_TOL)
    reached = reaches(error_eq7(eq.xy, problem.target), tolerance, inverse.stable and eq.ok)
    return ClosedForm(
        natural_xy=shape.to_frame(turning_to_xy(inverse.natural, shape.theta0)),
        stable=bool(inverse.stable),
        smallest_pivot=float(inverse.smallest_pivot),
        reached=reached,
        distance=max_deviation(eq.xy, problem.target),
        length=shape.length,
        natural_turning=inverse.natural,
    )


REVERSED_HINT = "the points may be in reverse order: the first point is the clamp"
"""The verdict's words on a target that the rod holds and reaches read from its last point."""


def reaches_reversed(problem: Problem, tolerance: float) -> bool:
    """Whether the target read from its last point to its first (clamped at its last point)
    has a stable closed-form design that the loaded rod reaches, eq. (7) error within
    ``tolerance``: a hint that the points were given from the free end to the clamp."""
    target = problem.target[::-1] - problem.target[-1]
    inverse = natural_from_target(target, problem.dl_over_lgb)
    if not inverse.stable:
        return False
    eq = solve_scene(inverse.natural, problem.dl_over_lgb, clamp_angle(target), None)
    return reaches(error_eq7(eq.xy, target), tolerance, eq.ok)


def held_closed_form(shape: Shape, problem: Problem, tolerance: float, criterion: str,
                     margin: float) -> tuple[ClosedForm, HeldDesign]:
    """The design of a target held at both ends (:func:`rodbench.inverse.held.design_held`:
    the member of the family of exact designs that ``criterion`` picks among those stable,
    reached and holding the ``margin``), as a :class:`ClosedForm`, with the family's answer.

    Raises
    ------
    InputError
        The target's far end is not at the far support.
    """
    theta = problem.theta0 + np.concatenate(([0.0], np.cumsum(problem.target_turning)))
    if far_end_miss(theta, problem.scene) > FAR_END_TOL:
        raise InputError(_far_end_refusal(shape, problem.scene, float(theta[-1])))
    held = design_held(problem.target_turning, problem.theta0,
                       problem.target - problem.target[0], problem.dl_over_lgb,
                       problem.scene, criterion, margin, tolerance)
    eq = solve_scene(held.chosen.natural, problem.dl_over_lgb, problem.theta0, problem.scene)
    form = ClosedForm(
        natural_xy=shape.to_frame(turning_to_xy(held.chosen.natural, shape.theta0)),
        stable=held.chosen.stable, smallest_pivot=None, reached=held.chosen.reached,
        distance=max_deviation(eq.xy, problem.target), length=shape.length,
        held_note=held.note)
    return form, held


def check_far_end(shape: Shape, scene: Scene, tolerance: float) -> None:
    """Raise :class:`InputError` where the target's last point lies further than ``tolerance``
    (over ``L``) from the far support's point: the made rod, which ends there, cannot reach
    it."""
    support = shape.origin + shape.length * np.asarray(scene.far_end[:2])
    if np.hypot(*(shape.xy[-1] - support)) > tolerance * shape.length:
        raise InputError(_far_end_refusal(shape, scene, None))


def _far_end_refusal(shape: Shape, scene: Scene, last_angle: float | None) -> str:
    """The sentence on a target whose far end is not at the far support: where the target
    ends, how far that is from the support (in the target's units and over ``L``), and for a
    clamped support (given the target's ``last_angle``) the angle between the target's last
    edge and the support's where they differ."""
    end = shape.xy[-1]
    support = shape.origin + shape.length * np.asarray(scene.far_end[:2])
    end, support = (shape.length * (np.round(p / shape.length, 9) + 0.0) for p in (end, support))
    gap = float(np.hypot(*(end - support)))
    angle, clamped = "", scene.support == "clamped-clamped" and last_angle is not None
    turn = wrap_angle(scene.far_end[2] - last_angle) if clamped else 0.0
    if abs(turn) > FAR_END_TOL:
        angle = (f", its last edge at {last_angle:.4g} rad, {abs(turn):.3g} rad (mod 2 pi) "
                 "from the support's")
    return (f"the target's far end is not at the far support (--far-end): the target ends at "
            f"({end[0]:.6g}, {end[1]:.6g}), {gap:.3g} (its units, {gap / shape.length:.3g} L) "
            f"from the support at ({support[0]:.6g}, {support[1]:.6g}){angle}; no rod held "
            "there takes that shape")
