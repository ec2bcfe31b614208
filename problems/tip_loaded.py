"""``tip-loaded``: random smooth rods carrying a mass at the free end, some also pulled.

A gripper finger or a fishing rod with a weight at its tip (docs/physics.md, section 10). The
natural shape is drawn as in ``random-smooth``, ``N`` from 30 to 80, ``dl/L_gb`` from 2e-2 to
8e-2 and the clamp angle from -0.5 to 0.5 rad. Instances ``mass-00``..``mass-03`` carry a tip
mass of 0.1 to 1 times the rod's own mass; ``pull-00`` and ``pull-01`` also a horizontal pull
at the tip of 0.1 to 0.5 times the rod's weight, away from the clamp. The target is the truth's
forward solve in its scene.
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.scene import Scene
from rodbench.problems._common import rng_for, scene_problem

FAMILY = "tip-loaded"
MASS_RANGE = (0.1, 1.0)
"""Tip mass, a fraction of the rod's own mass."""
PULL_RANGE = (0.1, 0.5)
"""Horizontal tip pull, a fraction of the rod's own weight."""


@register_family
class TipLoaded(ProblemFamily):
    """``tip-loaded``: random smooth rods with a tip mass, some also pulled at the tip."""

    name = FAMILY
    description = "random smooth rods carrying a tip mass, some also pulled at the tip"

    def instances(self) -> list[str]:
        return [f"mass-{i:02d}" for i in range(4)] + [f"pull-{i:02d}" for i in range(2)]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(FAMILY, instance, seed)
        mass = float(rng.uniform(*MASS_RANGE))
        pull = float(rng.uniform(*PULL_RANGE)) if instance.startswith("pull") else 0.0

        def scene(n_nodes: int) -> Scene:
            forces = [(-1, pull, 0.0)] if pull else []
            return Scene(point_masses=[(-1, mass)], point_forces=forces)

        return scene_problem(FAMILY, instance, seed, rng, scene, "random smooth rod",
                             {"tip_mass": mass, "tip_pull": pull})
