"""Example rodbench problem-family plug-in: circular natural arcs sagging under gravity."""

from __future__ import annotations

import zlib
from typing import ClassVar

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.inextensible import solve_static


@register_family
class NaturalArcs(ProblemFamily):
    """A 41-node rod whose natural shape is a circular arc, loaded by its own weight.

    The instance sets the natural turning angle at every node; the seed draws dl/L_gb
    uniformly from [0.05, 0.15]. The target is the static equilibrium of that natural shape,
    so the true natural shape is known and the target is feasible.
    """

    name = "natural-arcs"
    description = "circular natural arcs of 41 nodes sagging under their own weight"
    TURNING: ClassVar[dict[str, float]] = {"straight": 0.0, "gentle": 0.02, "curled": 0.08}

    def instances(self) -> list[str]:
        return list(self.TURNING)

    def build(self, instance: str, seed: int) -> Problem:
        rng = np.random.default_rng([zlib.crc32(instance.encode()), seed])
        dl_over_lgb = float(rng.uniform(0.05, 0.15))
        natural = np.full(39, self.TURNING[instance])
        target = solve_static(natural, dl_over_lgb).xy
        return Problem(
            self.name, instance, seed, target, dl_over_lgb,
            natural=natural,
            feasible=natural_from_target(target, dl_over_lgb).stable,
            description=f"natural arc turning {self.TURNING[instance]} rad a node",
        )
