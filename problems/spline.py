"""``spline``: targets whose natural curvature is a spline through K values, posed in
``spline:K`` (docs/physics.md, section 12).

Each instance draws the K values ``k L`` uniformly in ``[-CURVATURE, CURVATURE]``; the
natural shape of that curvature under gravity is the target, so the true control values and
natural shape are known.
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.problems._common import rng_for
from rodbench.problems._spaces import space_problem

FAMILY = "spline"
CURVATURE = 6.0
"""Largest ``|k L|`` of a drawn control value: about one turn over the rod."""
INSTANCES = {
    "k4-n41": (4, 41, 0.08),
    "k6-n61": (6, 61, 0.1),
    "k6-n101-soft": (6, 101, 0.06),
    "k8-n101": (8, 101, 0.04),
}
"""Control points K, nodes N and dl/L_gb of each instance."""


@register_family
class SplineFamily(ProblemFamily):
    """``spline``: targets whose natural curvature is a K-point spline, posed in ``spline:K``."""

    name = FAMILY
    description = "targets whose natural curvature is a K-point spline, designed in spline:K."

    def instances(self) -> list[str]:
        return list(INSTANCES)

    def build(self, instance: str, seed: int) -> Problem:
        n_points, n_nodes, dl_over_lgb = INSTANCES[instance]
        values = rng_for(FAMILY, instance, seed).uniform(-CURVATURE, CURVATURE, n_points)
        return space_problem(FAMILY, instance, seed, f"spline:{n_points}", n_nodes, values,
                             dl_over_lgb, f"a natural curvature spline through {n_points} "
                             f"random values on {n_nodes} nodes at dl/L_gb = {dl_over_lgb:g}")
