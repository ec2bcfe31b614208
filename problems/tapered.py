"""``tapered``: random smooth rods whose radius varies along their length.

A tapered, printed or two-material rod (docs/physics.md, section 10). The natural shape is drawn
as in ``tip-loaded``. Instances ``linear-00``..``linear-03`` taper the radius linearly from the
clamp's (the reference rod's) to 0.4 to 0.9 of it at the tip: stiffness ``(r / r_0)^4`` and
weight ``(r / r_0)^2``. ``two-material-00`` and ``-01`` are uniform in weight but 2 to 5 times
stiffer over the half nearer the clamp.
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.scene import Scene
from rodbench.problems._common import rng_for, scene_problem

FAMILY = "tapered"
TIP_RADIUS_RANGE = (0.4, 0.9)
"""Tip radius over the clamp's of the linear tapers."""
STIFF_RANGE = (2.0, 5.0)
"""Stiffness of the clamp's half over the tip's, two-material rods."""


@register_family
class Tapered(ProblemFamily):
    """``tapered``: random smooth rods with a linear taper or a stiffer half."""

    name = FAMILY
    description = "random smooth rods tapering in radius, or stiffer over the clamp's half"

    def instances(self) -> list[str]:
        return [f"linear-{i:02d}" for i in range(4)] + [f"two-material-{i:02d}" for i in range(2)]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(FAMILY, instance, seed)
        if instance.startswith("linear"):
            tip = float(rng.uniform(*TIP_RADIUS_RANGE))

            def scene(n_nodes: int) -> Scene:
                radius = np.linspace(1.0, tip, n_nodes)
                return Scene(stiffness=radius[1:-1] ** 4, weight=radius**2)

            tags = {"tip_radius": tip}
        else:
            stiff = float(rng.uniform(*STIFF_RANGE))

            def scene(n_nodes: int) -> Scene:
                stiffness = np.ones(n_nodes - 2)
                stiffness[: (n_nodes - 2) // 2] = stiff
                return Scene(stiffness=stiffness)

            tags = {"stiffness_ratio": stiff}
        return scene_problem(FAMILY, instance, seed, rng, scene, "random smooth rod", tags)
