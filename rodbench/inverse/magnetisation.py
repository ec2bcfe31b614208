"""The magnetisation that makes a given natural shape take a target in a field.

In a magnetic scene (docs/physics.md, section 14) the equilibrium is affine in the
magneto-elastic numbers: edge j's gradient holds ``a_j lam_j`` besides the bending and the
other loads. So at the target the balance ``g(target; lam) = 0`` is a linear system for the
magnetisation of each edge, or a linear least-squares problem for the magnetisation of K
segments (:meth:`~rodbench.model.design_space.MagnetisationSpace.fit_target`). Solved within
the bounds, it is the exact design wherever the target is an equilibrium of some
magnetisation of the space; the certificate of the target in that scene and a forward solve
then say whether the rod holds it and reaches it, as for every closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.model.design_space import MagnetisationSpace
from rodbench.model.geometry import check_shape, xy_to_turning
from rodbench.model.metrics import error_eq7
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.validation import check_real

REACH_TOL = 1e-9
"""Largest eq. 7 error at which the forward solve of a design counts as reaching the target."""


@dataclass(frozen=True)
class MagnetisationResult:
    """A magnetisation from the target's balance and its checks.

    Attributes
    ----------
    parameters : ndarray
        The magneto-elastic number of each segment (or of edges 1 to N-2).
    magnetoelastic_number : ndarray, shape (N-1,)
        Of every edge (edge 0, in the clamp, as edge 1 or its segment).
    scene : Scene
        The scene with that magnetisation.
    stable : bool
        The target is a stable equilibrium of the natural shape in that scene.
    error : float
        Eq. 7 error of the forward solve of the natural shape in that scene (infinite where
        it failed).
    at_bound : bool
        Some parameter lies on the space's bound.
    """

    parameters: np.ndarray
    magnetoelastic_number: np.ndarray
    scene: Scene
    stable: bool
    error: float
    at_bound: bool

    @property
    def ok(self) -> bool:
        """The target is held stably and the forward solve reaches it."""
        return self.stable and bool(self.error <= REACH_TOL)


def design_magnetisation(target: np.ndarray, dl_over_lgb: float, field: Scene, *,
                         segments: int | None = None,
                         natural: np.ndarray | None = None) -> MagnetisationResult:
    """The magnetisation, per edge or over ``segments`` equal segments, that makes the natural
    shape ``natural`` (straight by default) take ``target`` in the scene ``field`` (its field,
    magnetisation angle, weight and profiles are kept; its magnetisation is the answer).

    Examples
    --------
    A straight rod in two halves magnetised oppositely, the field across it:

    >>> from rodbench.model.scene_static import solve_scene
    >>> field = Scene(magnetic_field=(0.0, 1.0), gravity_scale=0.0)
    >>> made = Scene(magnetic_field=(0.0, 1.0), gravity_scale=0.0,
    ...              magnetoelastic_number=(4.0,) * 20 + (-4.0,) * 20)
    >>> target = solve_scene(np.zeros(39), 0.05, 0.0, made).xy
    >>> result = design_magnetisation(target, 0.05, field, segments=2)
    >>> result.ok, result.parameters.round(6).tolist()
    (True, [4.0, -4.0])

    Raises
    ------
    InputError
        A field without a magnetic field, a natural shape that does not fit the target, a
        segment count out of range.
    """
    theta0, turning, _ = xy_to_turning(check_shape(target))
    check_real("dl_over_lgb", dl_over_lgb, "positive")
    n_nodes = turning.size + 2
    if segments is not None and not 1 <= segments <= n_nodes - 2:
        raise InputError(f"the magnetisation needs 1 to {n_nodes - 2} segments, got {segments}")
    space = MagnetisationSpace(n_nodes, field, segments, natural)
    p = space.fit_target(turning, theta0, dl_over_lgb)
    scene = space.scene(p)
    stable = natural_from_turning(turning, dl_over_lgb, theta0, scene=scene).stable
    solved = solve_scene(space.natural, dl_over_lgb, theta0, scene)
    target = np.asarray(target, dtype=float)
    error = error_eq7(solved.xy, target - target[0]) if solved.ok else math.inf
    at_bound = bool(np.any(np.isclose(np.abs(p), space.upper[0], rtol=0.0, atol=1e-12)))
    return MagnetisationResult(p, space.edge_numbers(p), scene, stable, error, at_bound)
