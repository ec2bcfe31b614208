"""A scene: the rod's stiffness and weight along its length, its loads and its supports.

The default scene is today's: a uniform rod clamped at node 0 and free at the other end,
loaded by its own weight. A :class:`Scene` generalises it (docs/physics.md, section 10):

- the rod: bending stiffness ``b_i = EI_i / EI`` at each interior node and weight
  ``m_k`` of each node relative to the uniform rod's (``EI`` and the weight of the reference
  rod, the one ``dl_over_lgb`` describes), or a radius profile ``r_k``, which gives
  ``b_k = (r_k / r)^4`` and ``m_k = (r_k / r)^2``;
- the loads: point masses at nodes, as fractions of the uniform rod's own mass (a tip mass),
  and point forces ``(F_x, F_y)`` at nodes, as fractions of its own weight (a pull), with a
  gravity scale on every weight (buoyancy: ``1 - rho_fluid / rho``; the physical inputs let
  the fluid lift the rod alone, :func:`buoyancy_on_the_rod`);
- a magnetisation in a uniform field (a hard-magnetic rod): the magneto-elastic number
  ``lam_e = A M_e |B| L^2 / EI`` of each edge, its angle to the tangent and the field's
  direction, which act as dead forces at the nodes (:mod:`rodbench.model.magnetic`);
- the supports: clamped at node 0 and free (the default), clamped at both ends (the far end's
  point and angle) or clamped and pinned (the far end's point). Every support has a static
  solver (:mod:`rodbench.model.scene_static` for the clamped-free scenes,
  :mod:`rodbench.model.held` for the held ones) and a dynamic DER one
  (:mod:`rodbench.model.der`).

Masses and forces in these units do not depend on the number of nodes; the profiles are per
node and fix it. :meth:`Scene.physical` makes a scene of SI values as :class:`Rod` has them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache

import numpy as np

from rodbench.errors import InputError
from rodbench.model import magnetic
from rodbench.model.geometry import wrap_angle
from rodbench.model.parameters import Rod, gravity_weight
from rodbench.validation import check_real

SUPPORTS = ("clamped-free", "clamped-clamped", "clamped-pinned")
"""The supports of a scene: node 0 is always clamped; the far end is free, clamped or pinned."""


def _profile(name: str, values: object) -> tuple[float, ...] | None:
    """A profile of positive finite numbers as a tuple, or None."""
    if values is None:
        return None
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"the {name} profile must be a list of numbers") from None
    if array.ndim != 1 or array.size == 0:
        raise InputError(f"the {name} profile must be one list of numbers, got shape "
                         f"{array.shape}")
    if not np.all(np.isfinite(array) & (array > 0.0)):
        raise InputError(f"the {name} profile must be positive and finite everywhere")
    return tuple(float(v) for v in array)


def _node(what: str, node: object) -> int:
    if isinstance(node, bool) or not isinstance(node, int | np.integer):
        raise InputError(f"a {what} needs a whole node number, got {node!r}")
    return int(node)


def _point_masses(masses: object) -> tuple[tuple[int, float], ...]:
    out = []
    for entry in masses or ():
        try:
            node, mass = entry
        except (TypeError, ValueError):
            raise InputError(f"a point mass is (node, mass), got {entry!r}") from None
        mass = check_real("a point mass", mass, "finite")
        if mass < 0.0:
            raise InputError(f"a point mass cannot be negative, got {mass!r} at node {node}")
        out.append((_node("point mass", node), mass))
    return tuple(out)


def _point_forces(forces: object) -> tuple[tuple[int, float, float], ...]:
    out = []
    for entry in forces or ():
        try:
            node, fx, fy = entry
        except (TypeError, ValueError):
            raise InputError(f"a point force is (node, F_x, F_y), got {entry!r}") from None
        out.append((_node("point force", node), check_real("a point force's F_x", fx),
                    check_real("a point force's F_y", fy)))
    return tuple(out)


def _far_end(support: str, far_end: object) -> tuple[float, ...] | None:
    if support == "clamped-free":
        if far_end is not None:
            raise InputError("a free far end takes no far_end point; give the support "
                             "'clamped-clamped' or 'clamped-pinned' with it")
        return None
    if far_end is None:
        raise InputError(f"a {support} scene needs the far end's point (far_end)")
    try:
        values = tuple(float(v) for v in far_end)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise InputError(f"far_end must be numbers X,Y[,ANGLE], got {far_end!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"far_end must be finite, got {far_end!r}")
    if support == "clamped-pinned" and len(values) != 2:
        raise InputError("a pinned far end turns freely: give its point X,Y without an angle")
    if support == "clamped-clamped" and len(values) != 3:
        raise InputError("a clamped far end needs its point and angle X,Y,ANGLE")
    if math.hypot(values[0], values[1]) > 1.0:
        raise InputError(f"the far end ({values[0]:g}, {values[1]:g}) L lies further from the "
                         "clamp than the rod's length")
    return values


def buoyancy_on_the_rod(point_masses: object, fluid: float,
                        gravity_scale: float = 1.0) -> tuple[tuple[int, float, float], ...]:
    """The point forces that keep point masses at their whole weight in a fluid of density
    ``fluid`` times the rod's: the scene's gravity scale ``s (1 - fluid)`` lifts every weight
    and point mass, and these forces, ``-s fluid M`` at each mass ``M``, give the masses back
    what it lifted from them, so that the fluid's buoyancy acts on the rod alone and a mass
    weighs ``s M`` (units of the uniform rod's own weight; docs/physics.md, section 10)."""
    return tuple((k, 0.0, -gravity_scale * fluid * m) for k, m in _point_masses(point_masses)
                 if fluid > 0.0)


@dataclass(frozen=True)
class SceneLoads:
    """A scene resolved for a rod of N nodes, in units of ``EI / dl`` (docs/physics.md, 10).

    Attributes
    ----------
    stiffness : ndarray, shape (N-2,)
        ``b_i``, bending stiffness of interior node i relative to the reference rod.
    vertical : ndarray, shape (N-1,)
        ``V_j``, the downward load beyond edge j: weights and point masses of the nodes
        beyond it times the gravity scale, less the point forces' y components.
    horizontal : ndarray, shape (N-1,)
        ``H_j``, the point forces' x components beyond edge j.
    kernel_stiffness, kernel_horizontal : ndarray or None
        What the kernels take (:func:`rodbench.model._inextensible_kernels.solve_rod`):
        ``stiffness`` and ``horizontal``, or None where they are all ones and all zeros, for
        the variant compiled without the stiffness factors or the horizontal terms.
    """

    stiffness: np.ndarray
    vertical: np.ndarray
    horizontal: np.ndarray

    @cached_property
    def kernel_stiffness(self) -> np.ndarray | None:
        return self.stiffness if np.any(self.stiffness != 1.0) else None

    @cached_property
    def kernel_horizontal(self) -> np.ndarray | None:
        return self.horizontal if np.any(self.horizontal != 0.0) else None


@dataclass(frozen=True)
class NodeLoads:
    """A scene resolved per node for a rod of N nodes (units ``rho A dl`` and ``EI / dl^2``).

    Attributes
    ----------
    mass : ndarray, shape (N,)
        Node masses (the rod's lumped mass and the point masses; node 0's is 0).
    weight : ndarray, shape (N,)
        Downward weight of each node, the gravity scale included.
    force : ndarray, shape (N, 2)
        Point forces at the nodes.
    bend : ndarray, shape (N-2,)
        Bending stiffness factor of each interior node.
    stretch : ndarray, shape (N-1,)
        Stretching stiffness factor of each edge (the mean weight factor of its nodes: the
        cross-section's area, for a rod of one density).
    """

    mass: np.ndarray
    weight: np.ndarray
    force: np.ndarray
    bend: np.ndarray
    stretch: np.ndarray


@dataclass(frozen=True)
class Scene:
    """What a rod is, what loads it and what holds it (docs/physics.md, section 10).

    Parameters
    ----------
    stiffness : sequence of float, optional
        Bending stiffness at each of the N-2 interior nodes relative to the reference rod's
        ``EI`` (the one ``dl_over_lgb`` describes); uniform (all 1) when not given.
    weight : sequence of float, optional
        Weight of each of the N nodes relative to the uniform rod's lumped weight there
        (node 0's is carried by the clamp); uniform when not given.
    point_masses : sequence of (node, mass), optional
        Masses at nodes, each a fraction of the uniform rod's own mass (a tip mass: node -1).
        Negative node numbers count from the free end.
    point_forces : sequence of (node, F_x, F_y), optional
        Forces at nodes, each component a fraction of the uniform rod's own weight (a pull
        along +x at the tip: ``(-1, f, 0)``); they do not turn with the rod.
    gravity_scale : float, default 1
        Factor on every weight and point mass: ``1 - rho_fluid / rho`` for a rod in a fluid
        (buoyancy; the physical inputs add :func:`buoyancy_on_the_rod`'s forces, so that
        the fluid lifts the rod and not the masses it carries); 0 leaves only the point
        forces.
    support : {"clamped-free", "clamped-clamped", "clamped-pinned"}
        Node 0 is clamped; the far end is free (default), clamped or pinned.
    far_end : (x, y) or (x, y, angle), optional
        The far support in units of the rod length, relative to the clamp: its point, and its
        angle where it is clamped, as it is (the static solve turns the last edge from the
        natural shape's angle to it); :func:`rodbench.forward` and :func:`rodbench.design`
        take it modulo ``2 pi`` (:meth:`far_angle_near` their shape's last edge).
    magnetic_field : (B_x, B_y), optional
        The uniform field's direction (normalised; its strength is in the magneto-elastic
        number); without it the rod is not magnetic.
    magnetoelastic_number : float or sequence of float, default 0
        ``lam_e = A M_e |B| L^2 / EI`` of each of the N-1 edges (one number: every edge),
        signed (negative: magnetised the other way), ``L = (N - 1) dl``
        (docs/physics.md, section 14).
    magnetisation_angle : float or sequence of float, default 0
        The magnetisation's angle to each edge's tangent, radians (0: along the rod).

    Raises
    ------
    InputError
        A negative mass, a profile that is not positive, a far end further from the clamp
        than the rod's length, a pin given an angle, an unknown support.

    Examples
    --------
    >>> Scene().is_default
    True
    >>> Scene(point_masses=[(-1, 0.5)]).describe()
    'point mass 0.5 at node -1'
    >>> Scene(magnetic_field=(0, 2), magnetoelastic_number=3).describe()
    'magnetoelastic number 3 in a field at 1.5708 rad'
    >>> Scene(point_masses=[(-1, -0.1)])
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: a point mass cannot be negative, got -0.1 at node -1
    """

    stiffness: tuple[float, ...] | None = None
    weight: tuple[float, ...] | None = None
    point_masses: tuple[tuple[int, float], ...] = ()
    point_forces: tuple[tuple[int, float, float], ...] = ()
    gravity_scale: float = 1.0
    support: str = "clamped-free"
    far_end: tuple[float, ...] | None = None
    magnetic_field: tuple[float, float] | None = None
    magnetoelastic_number: magnetic.EdgeValues = 0.0
    magnetisation_angle: magnetic.EdgeValues = 0.0

    def __post_init__(self) -> None:
        if self.support not in SUPPORTS:
            raise InputError(f"support must be one of {', '.join(SUPPORTS)}, got "
                             f"{self.support!r}")
        scale = check_real("gravity_scale", self.gravity_scale, "nonnegative")
        values = {
            "stiffness": _profile("stiffness", self.stiffness),
            "weight": _profile("weight", self.weight),
            "point_masses": _point_masses(self.point_masses),
            "point_forces": _point_forces(self.point_forces),
            "gravity_scale": scale,
            "far_end": _far_end(self.support, self.far_end),
            "magnetic_field": (None if self.magnetic_field is None
                               else magnetic.field_direction(self.magnetic_field)),
            "magnetoelastic_number": magnetic.edge_values("magnetoelastic_number",
                                                          self.magnetoelastic_number),
            "magnetisation_angle": magnetic.edge_values("magnetisation_angle",
                                                        self.magnetisation_angle),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    @classmethod
    def physical(
        cls,
        rod: Rod,
        length: float,
        *,
        radius_profile: object = None,
        tip_mass: float = 0.0,
        fluid_density: float = 0.0,
    ) -> Scene:
        """A clamped-free scene of SI values: the rod's material, a radius profile, a tip
        mass and the fluid it hangs in.

        Parameters
        ----------
        rod : Rod
            The reference rod; its radius ``r`` is the one ``dl_over_lgb`` is made of.
        length : float
            The rod's length ``L`` in m.
        radius_profile : sequence of float, optional
            The radius ``r_k`` at each node in m: stiffness ``(r_k / r)^4`` at the interior
            nodes and weight ``(r_k / r)^2`` at every node.
        tip_mass : float, default 0
            A mass at the free end in kg, weighing ``M g`` in the fluid too: its apparent mass
            there (its mass in air less the fluid's it displaces; for a small weight much
            denser than the fluid, its mass in air). The scene holds it as a fraction
            ``M / (rho pi r^2 L)`` of the uniform reference rod's own mass.
        fluid_density : float, default 0
            The density of the fluid around the rod in kg/m^3: its buoyancy scales the rod's
            weight by ``1 - rho_fluid / rho`` (the gravity scale) and leaves the tip mass's
            (:func:`buoyancy_on_the_rod`).

        Examples
        --------
        >>> rod = Rod(1e9, 1e-3, 1000.0)
        >>> scene = Scene.physical(rod, 0.5, tip_mass=1e-3, fluid_density=500.0)
        >>> round(scene.point_masses[0][1], 4), scene.gravity_scale
        (0.6366, 0.5)
        >>> round(scene.point_forces[0][2], 4)  # what the fluid lifted from the tip mass
        -0.3183
        """
        length = check_real("the rod's length", length, "positive")
        mass = check_real("tip_mass", tip_mass, "finite")
        if mass < 0.0:
            raise InputError(f"the tip mass cannot be negative, got {mass!r} kg")
        fluid = check_real("fluid_density", fluid_density, "nonnegative")
        if fluid > rod.density:
            raise InputError(f"a fluid of density {fluid:g} kg/m^3 is denser than the rod "
                             f"({rod.density:g}): it floats, and hangs from nothing")
        radius = _profile("radius", radius_profile)
        stiffness = weight = None
        if radius is not None:
            ratio = np.asarray(radius) / rod.radius
            stiffness, weight = tuple(ratio[1:-1] ** 4), tuple(ratio**2)
            if len(radius) < 3:
                raise InputError("a radius profile needs one radius per node, at least 3")
        rod_mass = rod.density * math.pi * rod.radius**2 * length
        masses = ((-1, mass / rod_mass),) if mass > 0.0 else ()
        return cls(stiffness=stiffness, weight=weight, point_masses=masses,
                   point_forces=buoyancy_on_the_rod(masses, fluid / rod.density),
                   gravity_scale=1.0 - fluid / rod.density)

    @property
    def is_default(self) -> bool:
        """Today's scene: a uniform clamped-free rod under its own weight, nothing else."""
        return (self.stiffness is None and self.weight is None and not self.point_masses
                and not self.point_forces and self.gravity_scale == 1.0
                and self.support == "clamped-free" and not self.is_magnetic)

    @property
    def is_magnetic(self) -> bool:
        """A magnetised rod in a field (docs/physics.md, section 14)."""
        return self.magnetic_field is not None

    @property
    def n_nodes(self) -> int | None:
        """The number of nodes the profiles fix, or None when the scene has none."""
        if self.weight is not None:
            return len(self.weight)
        if self.stiffness is not None:
            return len(self.stiffness) + 2
        for values in (self.magnetoelastic_number, self.magnetisation_angle):
            if self.is_magnetic and isinstance(values, tuple):
                return len(values) + 1
        return None

    def describe(self) -> str:
        """What the scene adds to today's, in a few words; empty for the default."""
        parts = []
        if self.stiffness is not None or self.weight is not None:
            parts.append(f"profile over {self.n_nodes} nodes")
        parts += [f"point mass {m:g} at node {k}" for k, m in self.point_masses]
        parts += [f"point force ({fx:g}, {fy:g}) at node {k}" for k, fx, fy in self.point_forces]
        if self.gravity_scale != 1.0:
            parts.append(f"gravity scale {self.gravity_scale:g}")
        if self.support != "clamped-free":
            parts.append(f"{self.support} at {', '.join(f'{v:g}' for v in self.far_end)}")
        if self.is_magnetic:
            lam = self.magnetoelastic_number
            number = (f"{lam:g}" if isinstance(lam, float)
                      else f"profile over {len(lam)} edges")
            angle = math.atan2(self.magnetic_field[1], self.magnetic_field[0])
            parts.append(f"magnetoelastic number {number} in a field at {angle:.5g} rad")
        return ", ".join(parts)

    def far_angle_near(self, angle: float) -> Scene:
        """This scene with its far clamp's angle taken modulo ``2 pi`` within ``pi`` of
        ``angle`` (a shape's last edge): the same clamp, its last edge turned to it the short
        way round from the shape's; the scene itself for any other support."""
        if self.support != "clamped-clamped":
            return self
        x, y, alpha = self.far_end
        return replace(self, far_end=(x, y, angle + wrap_angle(alpha - angle)))

    def check_nodes(self, n_nodes: int) -> None:
        """Raise :class:`InputError` unless the scene fits a rod of ``n_nodes`` nodes."""
        if self.stiffness is not None and len(self.stiffness) != n_nodes - 2:
            raise InputError(f"the stiffness profile has {len(self.stiffness)} values; a rod "
                             f"of {n_nodes} nodes needs one per interior node, {n_nodes - 2}")
        if self.weight is not None and len(self.weight) != n_nodes:
            raise InputError(f"the weight profile has {len(self.weight)} values; a rod of "
                             f"{n_nodes} nodes needs one per node")
        for what, node in ([("point mass", k) for k, _ in self.point_masses]
                           + [("point force", k) for k, _, _ in self.point_forces]):
            if not -n_nodes < node < n_nodes:
                raise InputError(f"a {what} at node {node} is off a rod of {n_nodes} nodes")
            if node % n_nodes == 0:
                raise InputError(f"a {what} at node 0 is carried by the clamp; put it on "
                                 "nodes 1 to N-1")
        if self.is_magnetic:
            magnetic.per_edge(self.magnetoelastic_number, n_nodes - 1)
            magnetic.per_edge(self.magnetisation_angle, n_nodes - 1)

    def tail(self, first_edge: int, n_nodes: int) -> Scene:
        """The scene of the sub-rod from node ``first_edge`` of a rod of ``n_nodes`` nodes to
        the free end, clamped at that node.

        Its point loads are those of the nodes beyond the new clamp, renumbered from it (a
        load at or before the new clamp is carried by it), and rescaled to the sub-rod's own
        mass, so that they stay the same loads; profiles are cut the same way.
        """
        self.check_nodes(n_nodes)
        if first_edge == 0:
            return self
        units = (n_nodes - 1) / (n_nodes - 1 - first_edge)
        masses = tuple((k % n_nodes - first_edge, m * units) for k, m in self.point_masses
                       if k % n_nodes > first_edge)
        forces = tuple((k % n_nodes - first_edge, fx * units, fy * units)
                       for k, fx, fy in self.point_forces if k % n_nodes > first_edge)
        # lam goes as the rod's length squared, and the sub-rod is 1 / units of the rod
        lam, angle = self.magnetoelastic_number, self.magnetisation_angle
        lam = (lam / units**2 if isinstance(lam, float)
               else tuple(v / units**2 for v in lam[first_edge:]))
        return Scene(
            stiffness=None if self.stiffness is None else self.stiffness[first_edge:],
            weight=None if self.weight is None else self.weight[first_edge:],
            point_masses=masses, point_forces=forces, gravity_scale=self.gravity_scale,
            support=self.support, far_end=self.far_end, magnetic_field=self.magnetic_field,
            magnetoelastic_number=lam,
            magnetisation_angle=(angle if isinstance(angle, float) else angle[first_edge:]),
        )

    def node_loads(self, n_nodes: int, dl_over_lgb: float) -> NodeLoads:
        """The scene per node for a rod of ``n_nodes`` nodes: what the DER model takes.

        ``gamma = (dl / L_gb)^3 / 2`` is the weight of one uniform interior node in units of
        ``EI / dl^2`` (docs/physics.md, section 2), so the uniform rod's own mass is ``N - 1``
        node masses: node k's mass is ``w_k m_k + M_k (N - 1)`` (``w_k`` 1 inside and 1/2 at
        the free end, ``m_k`` the weight profile, ``M_k`` the point masses), its weight
        ``gamma s`` times that (``s`` the gravity scale), and a point force
        ``gamma (N - 1) F_k``.
        """
        self.check_nodes(n_nodes)
        gamma = gravity_weight(dl_over_lgb)
        units = n_nodes - 1
        mass = np.ones(n_nodes)
        mass[-1] = 0.5
        if self.weight is not None:
            mass *= np.asarray(self.weight)
        for k, m in self.point_masses:
            mass[k] += m * units
        force = np.zeros((n_nodes, 2))
        for k, fx, fy in self.point_forces:
            force[k] += (gamma * units * fx, gamma * units * fy)
        if self.is_magnetic:
            force += magnetic.node_forces(n_nodes, self.magnetoelastic_number,
                                          self.magnetisation_angle, self.magnetic_field)
        mass[0] = 0.0
        force[0] = 0.0
        bend = (np.ones(n_nodes - 2) if self.stiffness is None
                else np.asarray(self.stiffness, dtype=float))
        area = np.ones(n_nodes) if self.weight is None else np.asarray(self.weight, dtype=float)
        return NodeLoads(mass=mass, weight=gamma * self.gravity_scale * mass, force=force,
                         bend=np.ascontiguousarray(bend),
                         stretch=np.ascontiguousarray(0.5 * (area[1:] + area[:-1])))

    def loads(self, n_nodes: int, dl_over_lgb: float) -> SceneLoads:
        """The stiffness and the loads beyond each edge for a rod of ``n_nodes`` nodes
        (docs/physics.md, section 10): ``b_i``,
        ``V_j = sum_{k>j} (g_k - F_y,k)`` and ``H_j = sum_{k>j} F_x,k`` with the weights
        ``g_k`` and forces ``F_k`` of :meth:`node_loads`.
        """
        nodes = self.node_loads(n_nodes, dl_over_lgb)
        down = nodes.weight - nodes.force[:, 1]
        across = nodes.force[:, 0]
        # beyond edge j: nodes j+1 .. N-1, a cumulative sum from the free end
        vertical = np.cumsum(down[::-1])[::-1][1:]
        horizontal = np.cumsum(across[::-1])[::-1][1:]
        return SceneLoads(nodes.bend, np.ascontiguousarray(vertical),
                          np.ascontiguousarray(horizontal))


LOADS_CACHE = 64
"""Scenes whose resolved loads :func:`scene_loads` keeps."""


@lru_cache(maxsize=LOADS_CACHE)
def scene_loads(scene: Scene, n_nodes: int, dl_over_lgb: float) -> SceneLoads:
    """:meth:`Scene.loads`, kept for the last :data:`LOADS_CACHE` scenes (a design solves one
    scene many times); the arrays are read-only."""
    loads = scene.loads(n_nodes, dl_over_lgb)
    for array in (loads.stiffness, loads.vertical, loads.horizontal):
        array.flags.writeable = False
    return loads
