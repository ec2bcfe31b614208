"""Hard-magnetic rods in a uniform field: the magnetisation as dead forces at the nodes.

A magnetisation fixed in the material, of magnitude ``M_e`` on edge e at the angle
``alpha_e`` to its tangent ``t_e`` (turning with the rod), in a uniform field ``B`` has the
energy ``E_m = -A dl sum_e M_e (R(alpha_e) t_e) . B``. Since ``dl t_e = X_{e+1} - X_e`` this is
the potential ``-sum_k F_k . X_k`` of dead forces at the nodes,

    F_k = A (M_{k-1} R(-alpha_{k-1}) - M_k R(-alpha_k)) B,   M_{-1} = M_{N-1} = 0,

so a magnetic scene is solved, certified, followed along its loading branch and designed by
the scene machinery as it stands (docs/physics.md, section 14). In units of ``EI / dl^2`` and
of the rod's length ``L = (N - 1) dl`` the magnetisation of edge e is the magneto-elastic
number ``lam_e = A M_e |B| L^2 / EI`` and the field its direction ``b``:

    F_k = (u_{k-1} - u_k) / (N - 1)^2,   u_e = lam_e R(-alpha_e) b.

The forces beyond edge j telescope to ``u_j / (N - 1)^2``: the load beyond an edge is that
edge's own magnetic moment, and all the forces together (the clamp's included) sum to zero.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from rodbench.errors import InputError
from rodbench.model.parameters import Rod, gravity_weight

MAGNETIC_KEYS = ("magnetic_field", "magnetisation", "magnetoelastic_number",
                 "magnetisation_angle")
"""The keys of a magnetic scene mapping (:func:`magnetic_keywords`)."""

EdgeValues = float | tuple[float, ...]
"""One number for every edge, or one per edge."""


def edge_values(name: str, values: object) -> EdgeValues:
    """``values`` checked: one finite number, or a list of finite numbers (one per edge).

    Examples
    --------
    >>> edge_values("magnetoelastic_number", [1, -1])
    (1.0, -1.0)
    >>> edge_values("angle", "up")
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: the angle must be a number or one number per edge, got 'up'
    """
    if isinstance(values, int | float | np.number) and not isinstance(values, bool):
        if not math.isfinite(float(values)):
            raise InputError(f"the {name} must be finite, got {values!r}")
        return float(values)
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        array = np.empty((0, 0))
    if array.ndim != 1 or array.size == 0 or isinstance(values, str | bytes):
        raise InputError(f"the {name} must be a number or one number per edge, got {values!r}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"the {name} must be finite on every edge")
    return tuple(float(v) for v in array)


def field_direction(field: object) -> tuple[float, float]:
    """The unit vector along a field ``(B_x, B_y)``; a zero or non-finite field is refused."""
    try:
        bx, by = (float(v) for v in field)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise InputError(f"the magnetic field is two numbers B_x, B_y, got {field!r}") from None
    size = math.hypot(bx, by)
    if not (math.isfinite(size) and size > 0.0):
        raise InputError(f"the magnetic field must be finite and not zero, got {field!r}")
    return bx / size, by / size


def per_edge(values: EdgeValues, n_edges: int) -> np.ndarray:
    """``values`` as an array of ``n_edges`` numbers."""
    if isinstance(values, float):
        return np.full(n_edges, values)
    if len(values) != n_edges:
        raise InputError(f"the magnetisation profile has {len(values)} values; a rod of "
                         f"{n_edges + 1} nodes needs one per edge, {n_edges}")
    return np.asarray(values, dtype=float)


def edge_moments(n_nodes: int, lam: EdgeValues, angle: EdgeValues,
                 direction: tuple[float, float]) -> np.ndarray:
    """``u_e / (N - 1)^2 = lam_e R(-alpha_e) b / (N - 1)^2`` of every edge, shape (N-1, 2),
    in units of ``EI / dl^2`` (module docstring): the magnetic load beyond edge e."""
    n_edges = n_nodes - 1
    lam_e, alpha = per_edge(lam, n_edges), per_edge(angle, n_edges)
    bx, by = direction
    cos, sin = np.cos(alpha), np.sin(alpha)
    rotated = np.column_stack((cos * bx + sin * by, -sin * bx + cos * by))
    return lam_e[:, None] * rotated / n_edges**2


def node_forces(n_nodes: int, lam: EdgeValues, angle: EdgeValues,
                direction: tuple[float, float]) -> np.ndarray:
    """The dead node forces ``F_k = (u_{k-1} - u_k) / (N - 1)^2`` of the magnetisation, shape
    (N, 2), units ``EI / dl^2`` (module docstring; node 0's is the clamp's)."""
    u = edge_moments(n_nodes, lam, angle, direction)
    forces = np.zeros((n_nodes, 2))
    forces[1:] += u
    forces[:-1] -= u
    return forces


def magnetic_energy(xy: np.ndarray, lam: EdgeValues, angle: EdgeValues,
                    direction: tuple[float, float]) -> float:
    """``E_m = -sum_e lam_e (R(alpha_e) t_e) . b / (N - 1)^2`` of nodes ``xy`` in units of
    ``dl`` (energy in units of ``EI / dl``), written from the edges' tangents directly: the
    reference the node forces are checked against."""
    xy = np.asarray(xy, dtype=float)
    n_edges = xy.shape[0] - 1
    tangent = np.diff(xy, axis=0)
    alpha = per_edge(angle, n_edges)
    cos, sin = np.cos(alpha), np.sin(alpha)
    turned = np.column_stack((cos * tangent[:, 0] - sin * tangent[:, 1],
                              sin * tangent[:, 0] + cos * tangent[:, 1]))
    return float(-np.sum(per_edge(lam, n_edges) * (turned @ np.asarray(direction)))
                 / n_edges**2)


def magnetoelastic_number(area: np.ndarray | float, magnetisation: np.ndarray | float,
                          field: float, length: float, bending_stiffness: float) -> np.ndarray:
    """``lam = A M |B| L^2 / EI`` (SI: m^2, A/m, T, m, N m^2): the magnetic torque over the
    bending moment it bends the rod against."""
    return np.asarray(area) * np.asarray(magnetisation) * field * length**2 / bending_stiffness


def magnetic_keywords(scene: Mapping[str, Any], rod: Rod | None, length: float,
                      radius_profile: Any = None) -> dict[str, Any]:
    """The :class:`~rodbench.model.scene.Scene` keywords of a scene mapping's magnetic keys.

    With a rod: ``magnetic_field`` in T, ``magnetisation`` in A/m on the rod's cross-section
    (the mean of its two nodes' areas ``pi r^2`` where a radius profile is given, in m),
    ``length`` in m. With ``dl_over_lgb``: ``magnetic_field`` gives the direction. Either way
    ``magnetoelastic_number`` gives ``lam`` directly (0 with the field alone: an unmagnetised
    rod, whose magnetisation the ``magnetisation`` design space sets) and
    ``magnetisation_angle`` is in radians to the tangent (a number or one per edge).
    """
    given = [key for key in MAGNETIC_KEYS if key in scene]
    if not given:
        return {}
    if "magnetic_field" not in scene:
        raise InputError("a magnetisation needs the magnetic_field it lies in, [B_x, B_y]")
    if "magnetisation" in scene and "magnetoelastic_number" in scene:
        raise InputError("give the magnetisation (A/m, with the rod's material) or the "
                         "magnetoelastic_number A M B L^2 / EI, not both")
    direction = field_direction(scene["magnetic_field"])
    if "magnetisation" not in scene:   # a field alone: the magnetisation space sets it
        lam = edge_values("magnetoelastic_number", scene.get("magnetoelastic_number", 0.0))
    else:
        if rod is None:
            raise InputError("a magnetisation in A/m needs the rod's material; with "
                             "dl_over_lgb give the magnetoelastic_number A M B L^2 / EI")
        magnetisation = np.asarray(edge_values("magnetisation", scene["magnetisation"]))
        area = math.pi * rod.radius**2
        if radius_profile is not None:
            squares = np.asarray(radius_profile, dtype=float) ** 2
            area = math.pi * 0.5 * (squares[1:] + squares[:-1])
        stiffness = math.pi * rod.youngs_modulus * rod.radius**4 / 4.0
        field = math.hypot(*(float(v) for v in scene["magnetic_field"]))
        values = magnetoelastic_number(area, magnetisation, field, length, stiffness)
        lam = float(values) if values.ndim == 0 else tuple(float(v) for v in values)
    angle = edge_values("magnetisation_angle", scene.get("magnetisation_angle", 0.0))
    return {"magnetic_field": direction, "magnetoelastic_number": lam,
            "magnetisation_angle": angle}


def weight_fraction_forces(n_nodes: int, dl_over_lgb: float, lam: EdgeValues,
                           angle: EdgeValues, direction: tuple[float, float]
                           ) -> list[tuple[int, float, float]]:
    """The node forces of the magnetisation as point forces ``(node, F_x, F_y)`` in fractions
    of the rod's own weight (``gamma (N - 1)`` in units of ``EI / dl^2``), nodes 1 to N-1 that
    carry one: what a scene's point forces are (docs/physics.md, section 10)."""
    forces = node_forces(n_nodes, lam, angle, direction) / (
        gravity_weight(dl_over_lgb) * (n_nodes - 1))
    return [(k, float(fx), float(fy)) for k, (fx, fy) in enumerate(forces)
            if k > 0 and (fx != 0.0 or fy != 0.0)]


def critical_magnetoelastic_number(n_nodes: int,
                                   stiffness: np.ndarray | None = None) -> float:
    """The magneto-elastic number at which a straight rod of ``n_nodes`` nodes, magnetised
    along itself against the field, stops being stable (docs/physics.md, section 14).

    Straight and magnetised against the field, every edge carries the compression
    ``lam / (N - 1)^2`` along it (the load beyond an edge is its own moment), so the Hessian is
    ``J^T diag(b) J - lam / (N - 1)^2 I``: it is singular first at ``lam_c = (N - 1)^2
    mu_min``, ``mu_min`` the smallest eigenvalue of the tridiagonal ``J^T diag(b) J``. This is
    the discrete model's Euler load, a symmetric (pitchfork) bifurcation, not a fold: in the
    continuum ``pi^2 / 4``, which the mid-clamp reading ``lam_c ((N - 3/2) / (N - 1))^2``
    approaches at second order in ``dl``.

    Examples
    --------
    >>> round(critical_magnetoelastic_number(201) * (199.5 / 200) ** 2, 4)
    2.4674
    """
    from scipy.linalg import eigh_tridiagonal

    m = n_nodes - 2
    b = np.ones(m) if stiffness is None else np.asarray(stiffness, dtype=float)
    # J maps edge angles 1..N-2 to turning angles 1..N-2 (theta_0 clamped): J^T diag(b) J
    diag = b + np.concatenate((b[1:], [0.0]))
    off = -b[1:]
    smallest = eigh_tridiagonal(diag, off, eigvals_only=True, select="i",
                                select_range=(0, 0))[0]
    return float((n_nodes - 1) ** 2 * smallest)


def segment_matrix(n_nodes: int, segments: int | None) -> np.ndarray:
    """The map from a magnetisation's parameters to its N-1 edges, shape (N-1, d).

    ``segments`` K: the rod in K equal lengths, edge e in segment ``floor(K (e + 1/2) /
    (N - 1))`` (by its midpoint); None: one parameter per edge 1 to N-2, edge 0 (in the clamp,
    it turns nothing) taking edge 1's.
    """
    n_edges = n_nodes - 1
    if segments is None:
        matrix = np.eye(n_edges, n_edges - 1, k=-1)
        matrix[0, 0] = 1.0
        return matrix
    member = np.minimum((segments * (np.arange(n_edges) + 0.5) / n_edges).astype(int),
                        segments - 1)
    return (member[:, None] == np.arange(segments)[None, :]).astype(float)


def torque_coefficients(theta: np.ndarray, angle: EdgeValues,
                        direction: tuple[float, float]) -> np.ndarray:
    """``a_j = dg_j / dlam_j`` of the free edges 1 to N-2 (``theta`` every edge's angle, N-1
    of them): the equilibrium's ``g_j`` holds ``lam_j (c_x sin(theta_j) - c_y cos(theta_j)) /
    (N - 1)^2 = -lam_j sin(theta_j + alpha_j - phi_B) / (N - 1)^2``, ``c = R(-alpha_j) b``
    (module docstring: the load beyond edge j is its own moment)."""
    theta = np.asarray(theta, dtype=float)
    n_edges = theta.size
    unit = edge_moments(n_edges + 1, 1.0, angle, direction) * n_edges**2
    coefficient = (unit[:, 0] * np.sin(theta) - unit[:, 1] * np.cos(theta)) / n_edges**2
    return coefficient[1:]
