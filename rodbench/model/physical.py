"""The rod a person makes: the continuous rod through a shape's points, solved to second order
and extrapolated.

A shape given with a material is a set of samples of a smooth curve (its first point where the
rod leaves the clamp, in the clamp's direction). :func:`solve_physical` solves the continuous
rod that curve describes: it samples the curve on three discrete rods clamped at the middle of
their first edge (:class:`~rodbench.model.continuum.Grid`, second order in ``dl``), solves each
with the static solver of its scene, reads each back at the shape's arc lengths and
extrapolates (Richardson, :func:`~rodbench.model.continuum.extrapolate`). The answer is the
extrapolation of the two finer rods; its discretisation error is estimated as the distance
between that and the extrapolation of the two coarser ones (docs/physics.md, section 13).

A scene given for the shape's nodes (:class:`~rodbench.model.scene.Scene`) is carried over by
arc length: profiles are interpolated, a point load at a node is shared between the two grid
nodes around its arc length, masses and forces keep their values in kg and N, and a far end
held at a point stays at that point (a clamped far end straddles its clamp as the first edge
does). A magnetisation, constant on each of the shape's edges, is exactly the dead forces at the
shape's points where it changes (:mod:`rodbench.model.magnetic`), carried over as point forces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.model.continuum import Grid, SmoothCurve, extrapolate
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.magnetic import weight_fraction_forces
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

MIN_NODES = 41
"""The fewest nodes of the coarsest of the three rods."""
MAX_NODES = 201
"""The most nodes of the coarsest rod (a shape of more points is read at this resolution)."""


def levels(n_points: int) -> tuple[int, int, int]:
    """The node counts of the three rods for a shape of ``n_points`` points: ``n``, ``2n - 1``
    and ``4n - 3`` with ``n`` the point count clipped to [:data:`MIN_NODES`,
    :data:`MAX_NODES`] (each halves the edge length, nearly)."""
    n = int(np.clip(n_points, MIN_NODES, MAX_NODES))
    return n, 2 * n - 1, 4 * n - 3


@dataclass(frozen=True)
class PhysicalRod:
    """A continuous rod: its natural curve, its governing number and its scene.

    Attributes
    ----------
    natural : SmoothCurve
        The natural (undeformed) shape, from the clamp.
    clamp_point : ndarray, shape (2,)
        Where the rod leaves the clamp (the curve's first point).
    lgb : float
        The gravito-bending length ``L_gb`` (paper eq. 5), in the points' units.
    scene : Scene or None
        The scene for ``n_points`` nodes at the curve's points (as the shape's discrete rod
        has it: ``far_end`` in units of ``(n - 1) spacing`` from the clamp point, masses and
        forces in fractions of that rod's), or None for the rod's own weight.
    spacing : float
        The spacing the scene's far end and its fractions of the rod's mass are in: the
        shape's edge length, ``L_shape / (n - 1)``.
    node_s : ndarray, shape (n,)
        Arc lengths of the points the scene's node numbers refer to (the shape's points).
    """

    natural: SmoothCurve
    clamp_point: np.ndarray
    lgb: float
    scene: Scene | None
    spacing: float
    node_s: np.ndarray

    @property
    def n_points(self) -> int:
        """The number of points the scene's node numbers refer to."""
        return int(self.node_s.size)

    @property
    def far_clamped(self) -> bool:
        return self.scene is not None and self.scene.support == "clamped-clamped"

    def grid(self, n_nodes: int) -> Grid:
        """The discrete rod of ``n_nodes`` nodes standing for this one."""
        return Grid(n_nodes, self.natural.length, self.far_clamped)

    def dl_over_lgb(self, grid: Grid) -> float:
        """``dl / L_gb`` of ``grid``."""
        return grid.dl / self.lgb

    def scene_on(self, grid: Grid, theta0: float) -> Scene | None:
        """The scene carried over to ``grid`` (see the module's docstring)."""
        scene = self.scene
        if scene is None:
            return None
        s_points = self.node_s
        units = (self.n_points - 1) * self.spacing / ((grid.n_nodes - 1) * grid.dl)
        masses: dict[int, float] = {}
        forces: dict[int, np.ndarray] = {}
        for node, mass in scene.point_masses:
            for k, share in self._shares(grid, s_points[node]):
                masses[k] = masses.get(k, 0.0) + share * mass * units
        point_forces = list(scene.point_forces)
        if scene.is_magnetic:
            point_forces += weight_fraction_forces(
                self.n_points, self.spacing / self.lgb, scene.magnetoelastic_number,
                scene.magnetisation_angle, scene.magnetic_field)
        for node, fx, fy in point_forces:
            for k, share in self._shares(grid, s_points[node]):
                forces[k] = forces.get(k, np.zeros(2)) + share * units * np.array([fx, fy])
        node_s = grid.node_s
        weight = None if scene.weight is None else tuple(
            np.interp(np.clip(node_s, 0.0, None), s_points, scene.weight))
        stiffness = None if scene.stiffness is None else tuple(
            np.interp(node_s[1:-1], s_points[1:-1], scene.stiffness))
        return Scene(stiffness=stiffness, weight=weight,
                     point_masses=tuple(sorted(masses.items())),
                     point_forces=tuple((k, float(f[0]), float(f[1]))
                                        for k, f in sorted(forces.items())),
                     gravity_scale=scene.gravity_scale, support=scene.support,
                     far_end=self._far_end(grid, theta0))

    def _shares(self, grid: Grid, s: float) -> list[tuple[int, float]]:
        """A point load at arc length ``s`` shared between the grid nodes around it (the last
        node takes a load at the free end whole)."""
        if s >= grid.node_s[-1] - 1e-12 * grid.length:
            return [(grid.n_nodes - 1, 1.0)]
        node, fraction = grid.at(s)
        return [(node, 1.0 - fraction), (node + 1, fraction)]

    def _far_end(self, grid: Grid, theta0: float) -> tuple[float, ...] | None:
        """The held far end in the grid's frame (units of its rod length ``(N - 1) dl`` from
        node 0, as :class:`~rodbench.model.scene.Scene` has it): the same point, and for a
        clamped end half an edge beyond it along its angle."""
        scene = self.scene
        if scene is None or scene.far_end is None:
            return None
        point = (np.asarray(scene.far_end[:2]) * (self.n_points - 1) * self.spacing
                 + self.clamp_point)
        if scene.support == "clamped-clamped":
            angle = scene.far_end[2]
            point = point + 0.5 * grid.dl * np.array([np.cos(angle), np.sin(angle)])
        local = ((point - grid.node_zero(self.clamp_point, theta0))
                 / ((grid.n_nodes - 1) * grid.dl))
        return (float(local[0]), float(local[1]), *scene.far_end[2:])


@dataclass(frozen=True)
class PhysicalSolve:
    """The deformed continuous rod at the shape's arc lengths.

    Attributes
    ----------
    xy : ndarray, shape (n, 2)
        The deformed rod at the arc lengths of the natural shape's points, the points' units
        and frame (the extrapolation of the two finer rods).
    discretisation_error : float
        Estimated largest distance of ``xy`` from the continuous rod, over ``L``: the
        distance between the two extrapolations (of the coarser and of the finer pairs).
    ok : bool
        Every rod came to a converged, stable equilibrium.
    equilibria : tuple of Equilibrium
        The three discrete rods' equilibria, coarse to fine.
    n_nodes : tuple of int
        Their node counts.
    """

    xy: np.ndarray
    discretisation_error: float
    ok: bool
    equilibria: tuple[Equilibrium, ...]
    n_nodes: tuple[int, ...]

    @property
    def message(self) -> str:
        """The first failed rod's sentence; empty when all converged to a stable shape."""
        for n, eq in zip(self.n_nodes, self.equilibria, strict=True):
            if not eq.ok:
                what = "did not converge" if not eq.converged else "is unstable"
                residual = ("" if math.isnan(eq.residual)
                            else f" (relative residual {eq.residual:.2g})")
                return f"the static solve of the rod at {n} nodes {what}{residual}"
        return ""


def solve_on_grid(rod: PhysicalRod, n_nodes: int,
                  s: np.ndarray) -> tuple[np.ndarray, Equilibrium, Grid]:
    """``rod`` solved on one discrete rod of ``n_nodes`` nodes clamped at the middle of its
    first edge, read back at arc lengths ``s``: second order in its ``dl``, not extrapolated."""
    grid = rod.grid(n_nodes)
    theta0, turning = grid.turning(rod.natural)
    eq = solve_scene(turning, rod.dl_over_lgb(grid), theta0, rod.scene_on(grid, theta0))
    nodes = grid.node_zero(rod.clamp_point, theta0) + grid.dl * eq.xy
    return grid.read(nodes, rod.clamp_point, theta0, s), eq, grid


def solve_physical(rod: PhysicalRod) -> PhysicalSolve:
    """The continuous rod ``rod`` under its loads at the arc lengths of its shape's points
    (``rod.node_s``), solved on three discrete rods and extrapolated (module docstring)."""
    solved = [solve_on_grid(rod, n, rod.node_s) for n in levels(rod.n_points)]
    read = [xy for xy, _, _ in solved]
    equilibria = [eq for _, eq, _ in solved]
    grids = [grid for _, _, grid in solved]
    ratio_low = grids[0].dl / grids[1].dl
    ratio_high = grids[1].dl / grids[2].dl
    low = extrapolate(read[0], read[1], ratio_low)
    high = extrapolate(read[1], read[2], ratio_high)
    error = float(np.max(np.hypot(*(high - low).T))) / rod.natural.length
    return PhysicalSolve(high, error, all(eq.ok for eq in equilibria), tuple(equilibria),
                         tuple(g.n_nodes for g in grids))
