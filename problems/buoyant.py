"""``buoyant``: random smooth rods in a fluid that carries part of their weight.

A rod in water (docs/physics.md, section 10): gravity scaled by ``1 - rho_fluid / rho``. The
natural shape is drawn as in ``tip-loaded``. Instances ``water-00``..``water-03`` put rods of
density 1050 to 2500 kg/m^3 in water (1000 kg/m^3): gravity scales from 0.05 to 0.6;
``water-mass-00`` and ``-01`` also carry a tip mass of 0.2 to 1 times the rod's own, its weight
scaled alike by the scene's gravity scale (a tip of the rod's density: the physical inputs,
which let the water lift the rod alone, would add back a point force; docs/physics.md,
section 10).
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.scene import Scene
from rodbench.problems._common import rng_for, scene_problem

FAMILY = "buoyant"
WATER = 1000.0
"""Density of the fluid, kg/m^3."""
DENSITY_RANGE = (1050.0, 2500.0)
"""Densities of the rods, kg/m^3."""
MASS_RANGE = (0.2, 1.0)
"""Tip mass of the ``water-mass`` instances, a fraction of the rod's own mass."""


@register_family
class Buoyant(ProblemFamily):
    """``buoyant``: random smooth rods in water, some with a tip mass."""

    name = FAMILY
    description = "random smooth rods in water, which carries part of their weight"

    def instances(self) -> list[str]:
        return [f"water-{i:02d}" for i in range(4)] + [f"water-mass-{i:02d}" for i in range(2)]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(FAMILY, instance, seed)
        density = float(rng.uniform(*DENSITY_RANGE))
        mass = float(rng.uniform(*MASS_RANGE)) if "mass" in instance else 0.0

        def scene(n_nodes: int) -> Scene:
            return Scene(point_masses=[(-1, mass)] if mass else [],
                         gravity_scale=1.0 - WATER / density)

        return scene_problem(FAMILY, instance, seed, rng, scene, "random smooth rod in water",
                             {"density": density, "fluid_density": WATER, "tip_mass": mass})
