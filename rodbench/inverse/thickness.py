"""The bottom-up moment balance for thickness: the radius profile that holds a target.

The natural shape is given (straight by default) and the radius of each edge is the design
variable (docs/physics.md, section 12, "Thickness"). Per-edge radii ``r_e`` enter the scene
of docs/physics.md, section 10 as

    x_e = (r_e / r)^2                         (cross-section of edge e, reference radius r)
    b_i = x_i^2                               (stiffness of node i: its outer edge, i)
    w_k m_k = (x_{k-1} + x_k) / 2,  x_{N-1} = 0 (node k lumps half of each edge beside it)

Sweeping from the free end, the moment at node i is that of the weight beyond it,

    tau_i = -gamma sum_{l >= i} cos(theta_l) sum_{k > l} w_k m_k,

and only the half of edge i lumped at node i+1 is not yet known, so the balance
``b_i (kappa_i - kappabar_i) s_i = tau_i``, ``s_i = 1 + kappa_i^2 / 4``, is the quadratic

    d_i x_i^2 + (gamma cos(theta_i) / 2) x_i + gamma (cos(theta_i) R_i + S_{i+1}) = 0,

``d_i = (kappa_i - kappabar_i) s_i``, ``R_i`` the weight beyond node i+1 plus the half of edge
i+1 at it, ``S_{i+1}`` the moment of everything beyond edge i. It is solved exactly for its
positive root. Edge 0 lies in the clamp and moves nothing; it takes edge 1's radius.

The sweep (:func:`~rodbench.model.profile.edge_sections`), the scene of a profile and its
exact sensitivity (:func:`~rodbench.model.profile.section_jacobian`) are the model layer's,
:mod:`rodbench.model.profile`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.reach import EXACT_TOLERANCE, reaches
from rodbench.model.geometry import check_shape, edge_angles, turning_to_xy, xy_to_turning
from rodbench.model.magnetic import torque_coefficients
from rodbench.model.metrics import error_eq7, rod_length
from rodbench.model.parameters import Rod, gravity_weight
from rodbench.model.profile import edge_sections, scene_of_sections
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.validation import check_real

PLUMB_TOL = 1e-9
"""Largest |cos(theta)| and change of turning angle (rad) at which a node hangs plumb and
unbent, and its balance ``0 = 0`` fixes no radius."""


@dataclass(frozen=True)
class ThicknessResult:
    """A radius profile from the bottom-up moment balance and its checks.

    Attributes
    ----------
    radius_ratio : ndarray, shape (N-1,)
        ``r_e / r`` per edge, ``r`` the reference radius ``dl_over_lgb`` is made of; NaN from
        ``no_radius_node`` to the clamp where the sweep stopped.
    scene : Scene or None
        The scene of that profile (stiffness and weight per node), None where it stopped.
    no_radius_node : int or None
        The node nearest the free end whose balance has no positive root: the target bends
        against the weight there and no radius holds it, or it hangs plumb and unbent there
        and the balance ``0 = 0`` fixes none.
    ambiguous_nodes : tuple of int
        Nodes whose balance had two positive roots (the larger is taken).
    stable : bool
        The target is a stable equilibrium of the natural shape in that scene.
    error : float
        Eq. 7 error of the forward solve of the natural shape in that scene, NaN where the
        sweep stopped and infinite where the forward solve failed.
    """

    radius_ratio: np.ndarray
    scene: Scene | None
    no_radius_node: int | None
    ambiguous_nodes: tuple[int, ...]
    stable: bool
    error: float

    @property
    def ok(self) -> bool:
        """Every node has a radius, the target is stable and the forward solve reaches it."""
        return reaches(self.error, EXACT_TOLERANCE, self.no_radius_node is None and self.stable)


def thickness_from_turning(turning: np.ndarray, dl_over_lgb: float, theta0: float = 0.0,
                           natural: np.ndarray | None = None,
                           field: Scene | None = None) -> ThicknessResult:
    """The radius per edge that makes the target an equilibrium of a given natural shape
    (docs/physics.md, section 12): the sweep of :func:`~rodbench.model.profile.edge_sections`,
    then the certificate of the target in that scene and a forward solve of it.

    Parameters
    ----------
    turning : ndarray, shape (N-2,)
        Target turning angles.
    dl_over_lgb : float
        Edge length over the gravito-bending length of the reference rod (radius ``r``).
    theta0 : float
        Clamp angle.
    natural : ndarray, shape (N-2,), optional
        Natural turning angles; straight (zeros) when not given.
    field : Scene, optional
        A magnetic scene (docs/physics.md, section 14): its field and magnetisation angle, its
        gravity scale and its one ``magnetoelastic_number`` ``lam``, that of the reference
        section; the rod is magnetised uniformly through its cross-section, so edge e's is
        ``lam x_e``.
    """
    turning = np.ascontiguousarray(turning, dtype=float)
    natural = np.zeros_like(turning) if natural is None else np.asarray(natural, dtype=float)
    gamma, torque = gravity_weight(dl_over_lgb), None
    if field is not None:
        if not field.is_magnetic or not isinstance(field.magnetoelastic_number, float):
            raise InputError("a taper at uniform magnetisation needs a magnetic field and one "
                             "magnetoelastic_number")
        theta = edge_angles(turning, theta0)
        torque = float(field.magnetoelastic_number) * np.concatenate(([0.0], torque_coefficients(
            theta, field.magnetisation_angle, field.magnetic_field)))
        gamma *= field.gravity_scale
    x, stopped, ambiguous = edge_sections(turning, natural, theta0, gamma, torque)
    if stopped is not None:
        return ThicknessResult(np.sqrt(x), None, stopped, ambiguous, False, math.nan)
    scene = scene_of_sections(x)
    if field is not None:
        scene = replace(scene, magnetic_field=field.magnetic_field,
                        magnetoelastic_number=tuple(float(field.magnetoelastic_number) * x),
                        magnetisation_angle=field.magnetisation_angle,
                        gravity_scale=field.gravity_scale)
    certificate = natural_from_turning(turning, dl_over_lgb, theta0, scene=scene)
    solved = solve_scene(natural, dl_over_lgb, theta0, scene)
    target = turning_to_xy(turning, theta0)
    error = error_eq7(solved.xy, target) if solved.ok else math.inf
    return ThicknessResult(np.sqrt(x), scene, None, ambiguous, certificate.stable, error)


def design_thickness(target: np.ndarray, dl_over_lgb: float, *,
                     natural: np.ndarray | None = None,
                     radius_range: tuple[float, float] | None = None) -> ThicknessResult:
    """:func:`thickness_from_turning` for a target of node coordinates, checked.

    Parameters
    ----------
    target : array_like, shape (N, 2)
        Equally spaced target nodes.
    dl_over_lgb : float
        Of the reference rod, whose radius the ratios are relative to.
    natural : array_like, shape (N-2,), optional
        Natural turning angles (straight when not given).
    radius_range : (low, high), optional
        Bounds on ``r_e / r``; a design outside them is refused.

    Raises
    ------
    InputError
        A node without a radius (the target bends against its weight there), a target the
        design does not hold stably or reach, or radii outside ``radius_range``; one sentence.
    """
    theta0, turning, _ = xy_to_turning(check_shape(target))
    check_real("dl_over_lgb", dl_over_lgb, "positive")
    if natural is not None:
        natural = np.asarray(natural, dtype=float)
        if natural.shape != turning.shape:
            raise InputError(f"the natural shape has {natural.size} turning angles; the "
                             f"target needs {turning.size}")
    result = thickness_from_turning(turning, dl_over_lgb, theta0, natural)
    if result.no_radius_node is not None:
        raise InputError(f"no radius holds the target at node {result.no_radius_node}: "
                         f"{_why_no_radius(turning, natural, theta0, result.no_radius_node)}")
    if not result.ok:
        raise InputError("the radius profile makes the target an equilibrium, but not one the "
                         f"rod holds (stable: {result.stable}, eq. 7 error {result.error:.3g})")
    if radius_range is not None:
        _check_range(result.radius_ratio, radius_range, "r / r_ref")
    return result


def _why_no_radius(turning: np.ndarray, natural: np.ndarray | None, theta0: float,
                   node: int) -> str:
    """Why node ``node`` has no radius: the rod hangs plumb there with its natural curvature
    (no moment and no curvature change, so every radius balances and none is fixed), or the
    target bends against the moment of the weight beyond it."""
    bend = turning[node - 1] - (0.0 if natural is None else natural[node - 1])
    plumb = abs(math.cos(edge_angles(turning, theta0)[node])) <= PLUMB_TOL
    if plumb and abs(bend) <= PLUMB_TOL:
        return ("the rod hangs plumb there with its natural curvature, so the moment balance "
                "fixes no radius")
    return "it bends there against the moment of the weight beyond it"


def _check_range(radius: np.ndarray, bounds: tuple[float, float], unit: str) -> None:
    """Raise :class:`InputError` unless every radius lies within ``bounds``."""
    low, high = bounds
    if radius.min() < low or radius.max() > high:
        raise InputError(f"the radius profile needs {unit} from {radius.min():.6g} to "
                         f"{radius.max():.6g}, outside [{low:g}, {high:g}]")


def radius_profile(target: np.ndarray, youngs_modulus: float, density: float, *,
                   natural: np.ndarray | None = None,
                   radius_range: tuple[float, float] | None = None,
                   gravity: float | None = None) -> tuple[np.ndarray, ThicknessResult]:
    """The radius of each edge in m of a rod of one material that holds a target in m.

    The sweep of :func:`design_thickness` runs for a reference rod of radius ``r`` (the
    largest of ``radius_range``, or 1 mm) and answers ``r_e = r sqrt(x_e)``. The answer does
    not depend on ``r``: scaling it by ``c`` scales ``gamma`` by ``c^2`` and ``x_e`` by
    ``c^-2``, and the balance ``d_i x_i^2 = gamma (...)`` is homogeneous of degree two in
    ``(x, 1 / gamma)`` (docs/physics.md, section 12).

    Parameters
    ----------
    target : array_like, shape (N, 2)
        Equally spaced target nodes in m.
    youngs_modulus, density : float
        ``E`` in Pa and ``rho`` in kg/m^3.
    natural : array_like, shape (N-2,), optional
        Natural turning angles (straight when not given).
    radius_range : (r_min, r_max), optional
        Bounds on every edge's radius in m; a profile outside them is refused.
    gravity : float, optional
        ``g`` in m/s^2 (:class:`~rodbench.model.parameters.Rod`'s default when not given).

    Returns
    -------
    radius : ndarray, shape (N-1,)
        Radius of each edge in m.
    result : ThicknessResult
        The design relative to the reference rod.
    """
    target = check_shape(target)
    if radius_range is not None:
        low = check_real("the smallest radius", radius_range[0], "positive")
        high = check_real("the largest radius", radius_range[1], "positive")
        if low > high:
            raise InputError(f"the radius range [{low:g}, {high:g}] m is empty")
    reference = 1e-3 if radius_range is None else high
    rod = (Rod(youngs_modulus, reference, density) if gravity is None
           else Rod(youngs_modulus, reference, density, gravity))
    dl = rod_length(target) / (target.shape[0] - 1)
    result = design_thickness(target, rod.dl_over_lgb(dl), natural=natural)
    radius = reference * result.radius_ratio
    if radius_range is not None:
        _check_range(radius, (low, high), "radii in m")
    return radius, result
