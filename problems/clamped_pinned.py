"""``clamped-pinned``: random smooth rods clamped at one end, pinned at the other.

A cable, an arch or a hair clip held at both ends (docs/physics.md, section 10). The natural
shape is a gentle random spline (at most 0.05 rad a node), ``N`` from 30 to 80, ``dl/L_gb``
from 2e-2 to 8e-2 and the clamp angle from -0.5 to 0.5 rad; the far support is where the
natural shape puts its far end, brought 5% to 25% nearer the clamp
(pinned: the far end turns freely). Instances ``span-00``..``span-03`` carry their own
weight; ``mass-00`` and ``mass-01`` also a mass of 0.2 to 1 times the rod's own at the middle
node. The target is the truth's forward solve along the held path
(:func:`rodbench.problems._common.held_problem`).
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.problems._common import held_problem, rng_for

FAMILY = "clamped-pinned"
MASS_RANGE = (0.2, 1.0)
"""Mass at the middle node, a fraction of the rod's own mass."""


@register_family
class ClampedPinned(ProblemFamily):
    """``clamped-pinned``: random smooth rods clamped at one end, pinned at the other."""

    name = FAMILY
    description = "random smooth rods clamped at one end, pinned at the other"

    def instances(self) -> list[str]:
        return [f"span-{i:02d}" for i in range(4)] + [f"mass-{i:02d}" for i in range(2)]

    def build(self, instance: str, seed: int) -> Problem:
        rng = rng_for(FAMILY, instance, seed)
        mass = float(rng.uniform(*MASS_RANGE)) if instance.startswith("mass") else 0.0
        return held_problem(FAMILY, instance, seed, rng, FAMILY, mass, {"middle_mass": mass})
