"""The magnetisation that makes a given natural shape take a target in a field.

In a magnetic scene (docs/physics.md, section 14) the equilibrium is affine in the
magneto-elastic numbers: edge j's gradient holds ``a_j lam_j`` besides the bending and the
other loads. So at the target the balance ``g(target; lam) = 0`` is a linear system for the
magnetisation of each edge, or a linear least-squares problem for the magnetisation of K
segments (:meth:`~rodbench.model.design_space.MagnetisationSpace.fit_target`). Solved within
the bounds, it is the exact design wherever the target is an equilibrium of some
magnetisation of the space; the certificate of the target in that scene and a forward solve
then say whether the rod holds it and reaches it, as for every closed form.

The field is found the same way (:func:`field_for_target`): for a rod of given natural shape
and magnetisation profile ``m_e`` (its shape along the rod; the strength is the field's), edge
j's torque is ``m_j (sin(theta_j), -cos(theta_j)) R(-alpha_j) beta / (N - 1)^2``, linear in
the field vector ``beta = s b`` (direction ``b``, strength ``s`` multiplying ``m``): two
unknowns, one linear least-squares problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.reach import EXACT_TOLERANCE, given_precision, reach_tolerance, reaches
from rodbench.model.design_space import MagnetisationSpace, scene_gradient_hessian
from rodbench.model.geometry import check_shape, edge_angles, xy_to_turning
from rodbench.model.magnetic import per_edge
from rodbench.model.metrics import error_eq7, rod_length
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.validation import check_real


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
        return reaches(self.error, EXACT_TOLERANCE, self.stable)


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


@dataclass(frozen=True)
class FieldResult:
    """The field that makes a magnetised rod take a target, and its checks.

    Attributes
    ----------
    strength : float
        The factor ``s`` on the scene's magnetisation profile (``lam_e = s m_e``).
    angle : float
        The field's angle ``phi_B``, radians.
    scene : Scene
        The scene in that field.
    stable, error
        As in :class:`MagnetisationResult`.
    residual : float
        Largest equilibrium residual of the target in that field (0 where a field makes it).
    """

    strength: float
    angle: float
    scene: Scene
    stable: bool
    error: float
    residual: float

    @property
    def ok(self) -> bool:
        """The target is held stably and the forward solve reaches it."""
        return reaches(self.error, EXACT_TOLERANCE, self.stable)


def field_for_target(target: np.ndarray, dl_over_lgb: float, rod: Scene, *,
                     natural: np.ndarray | None = None) -> FieldResult:
    """The uniform field (direction and strength) in which a rod of natural shape ``natural``
    (straight by default) and magnetisation profile ``rod.magnetoelastic_number`` (its shape;
    the field's strength multiplies it) takes ``target`` (module docstring).

    Examples
    --------
    >>> made = Scene(magnetic_field=(1.0, 2.0), magnetoelastic_number=6.0, gravity_scale=0.5)
    >>> target = solve_scene(np.zeros(29), 0.05, 0.0, made).xy
    >>> rod = Scene(magnetic_field=(1.0, 0.0), magnetoelastic_number=1.0, gravity_scale=0.5)
    >>> found = field_for_target(target, 0.05, rod)
    >>> found.ok, round(found.strength, 6), round(found.angle, 6), round(math.atan2(2, 1), 6)
    (True, 6.0, 1.107149, 1.107149)

    Raises
    ------
    InputError
        A rod without a magnetisation, or a natural shape that does not fit the target.
    """
    theta0, turning, _ = xy_to_turning(check_shape(target))
    check_real("dl_over_lgb", dl_over_lgb, "positive")
    n_nodes = turning.size + 2
    if not rod.is_magnetic:
        raise InputError("the rod needs its magnetisation (magnetoelastic_number) in a field")
    natural = np.zeros(n_nodes - 2) if natural is None else np.asarray(natural, dtype=float)
    if natural.shape != turning.shape:
        raise InputError(f"the natural shape has {natural.size} turning angles; the target "
                         f"needs {turning.size}")
    theta = edge_angles(turning, theta0)
    g0, _ = scene_gradient_hessian(replace(rod, magnetoelastic_number=0.0), theta, natural,
                                   dl_over_lgb)
    m = per_edge(rod.magnetoelastic_number, n_nodes - 1)[1:]
    alpha = per_edge(rod.magnetisation_angle, n_nodes - 1)[1:]
    sin_t, cos_t = np.sin(theta[1:]), np.cos(theta[1:])
    # (sin, -cos) R(-alpha) beta: R(-alpha) = [[cos a, sin a], [-sin a, cos a]]
    rows = np.column_stack((sin_t * np.cos(alpha) + cos_t * np.sin(alpha),
                            sin_t * np.sin(alpha) - cos_t * np.cos(alpha)))
    rows *= (m / (n_nodes - 1) ** 2)[:, None]
    beta = np.linalg.lstsq(rows, -g0, rcond=None)[0]
    strength = float(np.hypot(*beta))
    if strength == 0.0:
        raise InputError("no field holds the target: its balance asks for none")
    lam = rod.magnetoelastic_number
    scene = replace(rod, magnetic_field=(float(beta[0]), float(beta[1])),
                    magnetoelastic_number=(lam * strength if isinstance(lam, float)
                                           else tuple(v * strength for v in lam)))
    stable = natural_from_turning(turning, dl_over_lgb, theta0, scene=scene).stable
    solved = solve_scene(natural, dl_over_lgb, theta0, scene)
    target = np.asarray(target, dtype=float)
    error = error_eq7(solved.xy, target - target[0]) if solved.ok else math.inf
    residual = float(np.abs(rows @ beta + g0).max())
    return FieldResult(strength, float(np.arctan2(beta[1], beta[0])), scene, stable, error,
                       residual)


def designable_at(target: np.ndarray, dl_over_lgb: float, field: Scene,
                  strength: float) -> bool:
    """Whether ``target`` is designable in ``field`` at ``strength`` times its magnetisation:
    its closed-form natural shape (docs/physics.md, section 10, the magnetic forces among the
    loads) holds it stably and the loaded rod reaches it (the reach rule,
    :func:`~rodbench.inverse.reach.reach_tolerance`, with the target's own precision)."""
    theta0, turning, _ = xy_to_turning(check_shape(target))
    lam = field.magnetoelastic_number
    scene = replace(field, magnetoelastic_number=(
        lam * strength if isinstance(lam, float) else tuple(v * strength for v in lam)))
    form = natural_from_turning(turning, dl_over_lgb, theta0, scene=scene)
    if not form.stable:
        return False
    solved = solve_scene(form.natural, dl_over_lgb, theta0, scene)
    target = np.asarray(target, dtype=float)
    tolerance = reach_tolerance(EXACT_TOLERANCE, given_precision(target), len(target),
                                rod_length(target))
    return reaches(error_eq7(solved.xy, target - target[0]), tolerance, solved.ok)


def designable_strengths(target: np.ndarray, dl_over_lgb: float, field: Scene, *,
                         low: float = 1e-2, high: float = 1e2, samples: int = 41,
                         rtol: float = 1e-3) -> list[tuple[float, float]]:
    """The field strengths (factors on ``field``'s magnetisation, in ``[low, high]``) at which
    ``target`` is designable (:func:`designable_at`): ``samples`` log-spaced strengths, each
    change between designable and not bisected in log space to a relative ``rtol``.

    Examples
    --------
    A straight weightless rod magnetised against the field is designable (straight, held
    straight) up to its buckling load
    (:func:`~rodbench.model.magnetic.critical_magnetoelastic_number`):

    >>> from rodbench.model.magnetic import critical_magnetoelastic_number
    >>> target = np.column_stack((np.arange(41.0), np.zeros(41)))
    >>> against = Scene(magnetic_field=(-1.0, 0.0), magnetoelastic_number=1.0, gravity_scale=0.0)
    >>> [(round(a, 2), round(b, 2)) for a, b in designable_strengths(target, 0.1, against)]
    [(0.01, 2.53)]
    >>> round(critical_magnetoelastic_number(41), 2)
    2.53
    """
    if not field.is_magnetic:
        raise InputError("designable field strengths need a magnetisation in a field")
    grid = np.geomspace(check_real("low", low, "positive"), check_real("high", high,
                                                                     "positive"), samples)
    flags = [designable_at(target, dl_over_lgb, field, float(s)) for s in grid]
    edges = []
    for i in range(samples - 1):
        if flags[i] != flags[i + 1]:
            a, b = math.log(grid[i]), math.log(grid[i + 1])
            while b - a > rtol:
                mid = 0.5 * (a + b)
                if designable_at(target, dl_over_lgb, field, math.exp(mid)) == flags[i]:
                    a = mid
                else:
                    b = mid
            edges.append(math.exp(0.5 * (a + b)))
    bounds = [float(grid[0]) if flags[0] else None, *edges,
              float(grid[-1]) if flags[-1] else None]
    points = [v for v in bounds if v is not None]
    return [(points[i], points[i + 1]) for i in range(0, len(points) - 1, 2)]
