"""Helpers shared by the problem families: seeding, random natural shapes, forward targets,
certified problems and the paper's special curves as problems."""

from __future__ import annotations

import math
import zlib
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline

from rodbench.benchmark.family import ProblemFamily
from rodbench.benchmark.problem import Problem
from rodbench.errors import SolveError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.geometry import clamp_angle, edge_lengths, resample_polyline
from rodbench.model.parameters import STANDARD_GRAVITY, dl_over_lgb_from_physical
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.paper.curves import CURVES, curve_target
from rodbench.paper.rods import PAPER_DENSITY, PAPER_DL, PAPER_RADIUS

MAX_TURNING = math.pi / 5
"""Bound of the natural turning angles (paper section 3.1 and 4.1)."""
KNOTS = (4, 8)
"""Smallest and largest number of spline knots."""
REACH_TOL = 1e-6
"""Largest node distance (units of dl) at which the forward solve of the true natural shape
counts as reproducing the target; the static solver's tolerance gives 1e-14 to 1e-7."""


def rng_for(family: str, instance: str, seed: int) -> np.random.Generator:
    """Generator seeded from ``(family, instance, seed)`` by CRC-32: stable across runs."""
    key = [zlib.crc32(family.encode()), zlib.crc32(instance.encode()), int(seed)]
    return np.random.default_rng(key)


def random_natural(
    rng: np.random.Generator,
    n_nodes: int,
    max_turning: float = MAX_TURNING,
    n_knots: int | None = None,
) -> np.ndarray:
    """Smooth random natural turning angles, shape (N-2,) (paper section 4.1).

    Parameters
    ----------
    rng : numpy.random.Generator
    n_nodes : int
        Number of nodes N.
    max_turning : float
        Knot values are uniform in ``[-max_turning, max_turning]``; the spline is clipped to it.
    n_knots : int, optional
        Number of knots; drawn from :data:`KNOTS` when not given.
    """
    if n_knots is None:
        n_knots = int(rng.integers(KNOTS[0], KNOTS[1] + 1))
    knots = rng.uniform(-max_turning, max_turning, n_knots)
    spline = CubicSpline(np.linspace(0.0, 1.0, n_knots), knots)
    return np.clip(spline(np.linspace(0.0, 1.0, n_nodes - 2)), -max_turning, max_turning)


def physical(youngs_modulus: float, dl: float = PAPER_DL) -> dict[str, float]:
    """Physical parameters of a paper rod (r = 1 mm, rho = 1000 kg/m^3) and its dl/L_gb."""
    return {
        "youngs_modulus": youngs_modulus,
        "radius": PAPER_RADIUS,
        "density": PAPER_DENSITY,
        "gravity": STANDARD_GRAVITY,
        "dl": dl,
        "dl_over_lgb": dl_over_lgb_from_physical(youngs_modulus, PAPER_RADIUS, PAPER_DENSITY, dl),
    }


def forward_target(natural: np.ndarray, dl_over_lgb: float, theta0: float = 0.0,
                   scene: Scene | None = None) -> np.ndarray:
    """Deformed shape (units of dl, node 0 at the origin) of a natural shape under gravity,
    in ``scene`` (None: the default scene).

    Raises
    ------
    SolveError
        If the static solve does not end at a converged, stable equilibrium.
    """
    eq = solve_scene(natural, dl_over_lgb, theta0, scene)
    if not eq.ok:
        raise SolveError(f"forward solve failed (residual {eq.residual:.2g})")
    return eq.xy


def clamp_resample(points: np.ndarray, n_nodes: int) -> np.ndarray:
    """Equally spaced ``n_nodes`` from a measured polyline whose first edge is the clamp.

    ``points[1:]`` is resampled to ``n_nodes - 1`` nodes; node 0 is put one edge back along the
    clamp direction ``points[1] - points[0]`` and moved to the origin, so the clamp angle is
    kept exactly and all edges share one length.
    """
    nodes = resample_polyline(points[1:], n_nodes - 1)
    clamp = points[1] - points[0]
    first = nodes[0] - edge_lengths(nodes).mean() * clamp / np.hypot(*clamp)
    return np.vstack([first, nodes]) - first


def certified_problem(
    family: str,
    instance: str,
    seed: int,
    target: np.ndarray,
    dl_over_lgb: float,
    *,
    tags: dict[str, Any] | None = None,
    **fields: Any,
) -> Problem:
    """A :class:`Problem` whose ``feasible`` flag is the closed-form stability certificate.

    The closed-form natural shape of the target (docs/physics.md, section 4) holds it as an
    equilibrium; the target is feasible exactly when that equilibrium is stable. The
    smallest LDL^T pivot of the certificate is kept in ``tags["closed_form_pivot"]``.

    Where the true natural shape is given, ``tags["truth_deviation"]`` is the largest node
    distance between its forward solve and the clean target (the target itself when there is
    no clean one), and ``tags["reachable"]`` says whether that is within :data:`REACH_TOL`:
    a target can be a stable equilibrium of its natural shape and still not be the one the
    rod reaches under load (several equilibria). A ``scene`` among the fields is the
    certificate's and the truth's too.
    """
    scene = fields.get("scene")
    certificate = natural_from_target(target, dl_over_lgb, scene=scene)
    tags = {**(tags or {}), "closed_form_pivot": certificate.smallest_pivot}
    if fields.get("natural") is not None:
        reference = fields.get("clean_target")
        reference = target if reference is None else reference
        # at the true clamp
        eq = solve_scene(fields["natural"], dl_over_lgb, clamp_angle(reference), scene)
        deviation = float(np.hypot(*(eq.xy + reference[0] - reference).T).max())
        tags["truth_deviation"] = deviation
        tags["reachable"] = bool(eq.ok and deviation <= REACH_TOL)
    return Problem(
        family=family,
        instance=instance,
        seed=seed,
        target=target,
        dl_over_lgb=dl_over_lgb,
        feasible=certificate.stable,
        tags=tags,
        **fields,
    )


def special_problem(
    family: str, instance: str, seed: int, name: str, youngs_modulus: float, paper: str
) -> Problem:
    """The special curve ``name`` on a paper rod of Young's modulus ``youngs_modulus``.

    The true natural shape is the closed-form one where the certificate says it holds the
    curve; ``paper`` names the paper's figure the instance comes from.
    """
    curve = CURVES[name]
    target, scale = curve_target(name)
    params = physical(youngs_modulus)
    certificate = natural_from_target(target, params["dl_over_lgb"])
    return certified_problem(
        family,
        instance,
        seed,
        target,
        params["dl_over_lgb"],
        natural=certificate.natural if certificate.stable else None,
        physical=params,
        description=f"paper curve {curve.title}, {curve.length:.3g} m, E = {youngs_modulus:.3g} Pa",
        tags={"paper": paper, "curve": name, "length_m": curve.length,
              "scale": scale},
    )


SCENE_N_RANGE = (30, 80)
"""Nodes of the scene families' rods."""
SCENE_DL_OVER_LGB_RANGE = (2e-2, 8e-2)
"""``dl / L_gb`` of the scene families' reference rods (log-uniform)."""


def scene_problem(family: str, instance: str, seed: int, rng: np.random.Generator,
                  make_scene: Any, description: str, tags: dict[str, Any]) -> Problem:
    """A random smooth natural rod in a clamped-free scene, forward-solved to its target.

    ``N`` is drawn from :data:`SCENE_N_RANGE`, ``dl / L_gb`` log-uniformly from
    :data:`SCENE_DL_OVER_LGB_RANGE`, the clamp angle from ``[-0.5, 0.5]`` rad, the natural
    shape by :func:`random_natural`; ``make_scene(n_nodes)`` gives the scene, in which the
    target is the truth's forward solve (docs/physics.md, section 10).
    """
    n_nodes = int(rng.integers(SCENE_N_RANGE[0], SCENE_N_RANGE[1] + 1))
    dl_over_lgb = float(np.exp(rng.uniform(*np.log(SCENE_DL_OVER_LGB_RANGE))))
    theta0 = float(rng.uniform(-0.5, 0.5))
    natural = random_natural(rng, n_nodes)
    scene = make_scene(n_nodes)
    return certified_problem(
        family, instance, seed, forward_target(natural, dl_over_lgb, theta0, scene),
        dl_over_lgb, natural=natural, scene=scene,
        description=f"{description}: {scene.describe()}", tags=tags,
    )


HELD_MAX_TURNING = 0.05
"""Bound of the natural turning angles of the held families' rods, radians a node (gentler
than :data:`MAX_TURNING`: a rod held at both ends is a span, not a coil)."""
HELD_CHORD_RANGE = (0.75, 0.95)
"""The far support's distance from the clamp, a fraction of where the natural shape puts it."""
HELD_ANGLE_RANGE = (-0.3, 0.3)
"""The far clamp's angle less the natural shape's last edge angle, radians."""
HELD_DRAWS = 20
"""Natural shapes drawn before a held family gives up on an instance."""
HELD_MASS_RANGE = (0.2, 1.0)
"""Mass at the middle node of a held family's ``mass-`` instances, a fraction of the rod's
own mass."""


def held_problem(family: str, instance: str, seed: int, rng: np.random.Generator,
                 support: str, mass: float, tags: dict[str, Any]) -> Problem:
    """A random smooth natural rod held at both ends, forward-solved to its target.

    ``N``, ``dl / L_gb`` and the clamp angle are drawn as in :func:`scene_problem`, the natural
    shape by :func:`random_natural` with :data:`HELD_MAX_TURNING`; the far support is the point
    the natural shape puts its far end at, brought towards the clamp by a factor of
    :data:`HELD_CHORD_RANGE`, and (``clamped-clamped``) the last edge turned by
    :data:`HELD_ANGLE_RANGE`; a ``mass`` above zero (a fraction of the rod's own) hangs at its
    middle node. The target is the truth's forward solve along the held path
    (docs/physics.md, section 10); a draw whose path folds is drawn again (at most
    :data:`HELD_DRAWS` times). The target is feasible: the truth holds it stably.
    """
    for _ in range(HELD_DRAWS):
        n_nodes = int(rng.integers(SCENE_N_RANGE[0], SCENE_N_RANGE[1] + 1))
        dl_over_lgb = float(np.exp(rng.uniform(*np.log(SCENE_DL_OVER_LGB_RANGE))))
        theta0 = float(rng.uniform(-0.5, 0.5))
        natural = random_natural(rng, n_nodes, HELD_MAX_TURNING)
        theta = theta0 + np.concatenate(([0.0], np.cumsum(natural)))
        chord = np.array([np.cos(theta).sum(), np.sin(theta).sum()]) / (n_nodes - 1.0)
        point = tuple(float(v) for v in chord * rng.uniform(*HELD_CHORD_RANGE))
        angle = float(theta[-1] + rng.uniform(*HELD_ANGLE_RANGE))
        far_end = (*point, angle) if support == "clamped-clamped" else point
        masses = [(n_nodes // 2, mass)] if mass > 0.0 else []
        scene = Scene(point_masses=masses, support=support, far_end=far_end)
        eq = solve_scene(natural, dl_over_lgb, theta0, scene)
        if eq.ok:
            break
    else:
        raise SolveError(f"{family}/{instance}: no held path of {HELD_DRAWS} draws ends stable")
    return Problem(
        family=family, instance=instance, seed=seed, target=eq.xy, dl_over_lgb=dl_over_lgb,
        feasible=True, natural=natural, scene=scene,
        description=f"random smooth rod held at both ends: {scene.describe()}",
        tags={**tags, "reaction": eq.info["reaction"], "truth_deviation": 0.0,
              "reachable": True},
    )


class HeldFamily(ProblemFamily):
    """A family of random smooth rods held at both ends (:func:`held_problem`), its ``name``
    also the far support's: instances ``span-00``..``span-03`` carry their own weight,
    ``mass-00`` and ``mass-01`` also a mass of :data:`HELD_MASS_RANGE` at the middle node."""

    def instances(self) -> list[str]:
        return [f"span-{i:02d}" for i in range(4)] + [f"mass-{i:02d}" for i in range(2)]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(self.name, instance, seed)
        mass = float(rng.uniform(*HELD_MASS_RANGE)) if instance.startswith("mass") else 0.0
        return held_problem(self.name, instance, seed, rng, self.name, mass,
                            {"middle_mass": mass})
