"""``arcs``: targets made from K circular arcs of wire, posed in ``arcs:K`` (docs/physics.md,
section 12).

Each instance draws K arc lengths uniformly in ``[0.5, 1.5]`` and scaled to fill the rod, and
K curvatures ``k L`` uniformly in ``[-CURVATURE, CURVATURE]``; the natural shape of those arcs
under gravity is the target, so the true arcs and natural shape are known. Every solver that
searches the space sees the ``2K - 1`` arc parameters.
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.problems._common import rng_for
from rodbench.problems._spaces import space_problem

FAMILY = "arcs"
CURVATURE = 6.0
"""Largest ``|k L|`` of a drawn arc: about one turn over the rod."""
INSTANCES = {
    "k2-n41": (2, 41, 0.08),
    "k3-n61": (3, 61, 0.06),
    "k4-n61": (4, 61, 0.1),
    "k4-n101-soft": (4, 101, 0.06),
    "k6-n101": (6, 101, 0.04),
}
"""Arcs K, nodes N and dl/L_gb of each instance."""


def arc_parameters(rng: np.random.Generator, n_arcs: int) -> np.ndarray:
    """``(f_1 .. f_{K-1}, c_1 .. c_K)`` of K random arcs (the parameters of ``arcs:K``)."""
    lengths = rng.uniform(0.5, 1.5, n_arcs)
    left = 1.0 - np.concatenate([[0.0], np.cumsum(lengths)[:-1]]) / lengths.sum()
    fractions = lengths[:-1] / lengths.sum() / left[:-1]
    return np.concatenate([fractions, rng.uniform(-CURVATURE, CURVATURE, n_arcs)])


@register_family
class ArcsFamily(ProblemFamily):
    """``arcs``: targets made from K circular arcs, posed in ``arcs:K``."""

    name = FAMILY
    description = "targets made from K circular arcs of wire, designed in arcs:K."

    def instances(self) -> list[str]:
        return list(INSTANCES)

    def build(self, instance: str, seed: int) -> Problem:
        n_arcs, n_nodes, dl_over_lgb = INSTANCES[instance]
        parameters = arc_parameters(rng_for(FAMILY, instance, seed), n_arcs)
        return space_problem(FAMILY, instance, seed, f"arcs:{n_arcs}", n_nodes, parameters,
                             dl_over_lgb, f"{n_arcs} random circular arcs on {n_nodes} nodes "
                             f"at dl/L_gb = {dl_over_lgb:g}")
