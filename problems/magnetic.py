"""``magnetic``: hard-magnetic rods in a uniform field (docs/physics.md, section 14).

A rod magnetised along itself (or at an angle to its tangent) turns towards a uniform field;
the magnetisation is dead forces at the nodes, so each instance is a clamped-free scene whose
target is the truth's forward solve in it. ``lam = A M B L^2 / EI`` is the magneto-elastic
number (per edge where it varies).

- ``tip-force-l1``, ``tip-force-l10``: a straight weightless rod, 41 nodes, magnetised
  uniformly along itself, the field across it: Mattiasson's tip loads ``P L^2 / EI`` = 1 and
  10 (the tip rises 0.30 and 0.81 L in the continuum).
- ``curled-00``, ``curled-01``: random smooth natural rods (as ``random-smooth``; ``N``, ``dl /
  L_gb`` and the clamp as the scene families draw them) under their weight, magnetised
  uniformly, ``lam`` from 2 to 8, the field at a random angle in the upper half plane.
- ``reversed-00``, ``reversed-01``: the same, the rod in two halves magnetised oppositely
  (``+lam`` then ``-lam``), the field across the clamp; ``reversed-01`` weightless.
- ``graded-00``: a magnetisation falling linearly from ``lam`` at the clamp to 0 at the tip.
- ``angled-00``: a magnetisation across the rod (at pi / 2 to the tangent), the field along
  the clamp.
- ``space-reversed``, ``space-graded``: a straight rod under its weight, posed in the
  ``magnetisation:2`` and ``magnetisation:4`` design spaces (the magnetisation is the answer;
  the truth's is the scene's and ``tags["parameters"]``); only the solvers that search the
  space run them.
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.scene import Scene
from rodbench.problems._common import (
    certified_problem,
    forward_target,
    rng_for,
    scene_problem,
)

FAMILY = "magnetic"
LAM_RANGE = (2.0, 8.0)
"""Magneto-elastic number ``A M B L^2 / EI`` of the random rods."""
SPACE_INSTANCES = {
    "space-reversed": ("magnetisation:2", (6.0, -6.0), 41, 0.05),
    "space-graded": ("magnetisation:4", (8.0, 5.0, 2.5, 1.0), 61, 0.03),
}
"""Space, true magnetisation per segment, nodes and dl/L_gb of the instances posed in a space."""


def _halves(n_nodes: int, lam: float) -> tuple[float, ...]:
    n_edges = n_nodes - 1
    return tuple(lam if e < n_edges // 2 else -lam for e in range(n_edges))


@register_family
class MagneticFamily(ProblemFamily):
    """``magnetic``: hard-magnetic rods in a uniform field, uniform, reversed and graded."""

    name = FAMILY
    description = ("hard-magnetic rods in a uniform field: magnetised uniformly, in reversed "
                   "halves, graded or across the rod, and two posed in the magnetisation space")

    def instances(self) -> list[str]:
        return ["tip-force-l1", "tip-force-l10", "curled-00", "curled-01", "reversed-00",
                "reversed-01", "graded-00", "angled-00", *SPACE_INSTANCES]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(FAMILY, instance, seed)
        if instance.startswith("tip-force"):
            return self._tip_force(instance, seed, float(instance.split("-l")[1]))
        if instance in SPACE_INSTANCES:
            return self._in_space(instance, seed)
        lam = float(rng.uniform(*LAM_RANGE))
        angle = float(rng.uniform(0.2, np.pi - 0.2))
        field = (float(np.cos(angle)), float(np.sin(angle)))

        def scene(n_nodes: int) -> Scene:
            if instance.startswith("curled"):
                return Scene(magnetic_field=field, magnetoelastic_number=lam)
            if instance.startswith("reversed"):
                return Scene(magnetic_field=(0.0, 1.0), magnetoelastic_number=_halves(
                    n_nodes, lam), gravity_scale=0.0 if instance == "reversed-01" else 1.0)
            if instance == "graded-00":
                s = (np.arange(n_nodes - 1) + 0.5) / (n_nodes - 1)
                return Scene(magnetic_field=field,
                             magnetoelastic_number=tuple(float(v) for v in lam * (1.0 - s)))
            return Scene(magnetic_field=(1.0, 0.0), magnetoelastic_number=lam,
                         magnetisation_angle=float(np.pi / 2))

        return scene_problem(FAMILY, instance, seed, rng, scene, "random smooth rod",
                             {"magnetoelastic_number": lam})

    def _tip_force(self, instance: str, seed: int, lam: float) -> Problem:
        n_nodes, dl_over_lgb = 41, 0.05
        natural = np.zeros(n_nodes - 2)
        scene = Scene(magnetic_field=(0.0, 1.0), magnetoelastic_number=lam, gravity_scale=0.0)
        return certified_problem(
            FAMILY, instance, seed, forward_target(natural, dl_over_lgb, 0.0, scene),
            dl_over_lgb, natural=natural, scene=scene,
            description=f"straight weightless rod, {n_nodes} nodes: {scene.describe()}",
            tags={"magnetoelastic_number": lam})

    def _in_space(self, instance: str, seed: int) -> Problem:
        spec, truth, n_nodes, dl_over_lgb = SPACE_INSTANCES[instance]
        segments = len(truth)
        member = np.minimum((segments * (np.arange(n_nodes - 1) + 0.5) / (n_nodes - 1))
                            .astype(int), segments - 1)
        scene = Scene(magnetic_field=(0.0, 1.0),
                      magnetoelastic_number=tuple(float(truth[i]) for i in member))
        natural = np.zeros(n_nodes - 2)
        return certified_problem(
            FAMILY, instance, seed, forward_target(natural, dl_over_lgb, 0.0, scene),
            dl_over_lgb, scene=scene,
            description=(f"straight rod under its weight, {n_nodes} nodes at dl/L_gb = "
                         f"{dl_over_lgb:g}, magnetised in {segments} segments "
                         f"({', '.join(f'{v:g}' for v in truth)}), field across the clamp"),
            tags={"space": spec, "parameters": [float(v) for v in truth],
                  "natural": [float(v) for v in natural]})
