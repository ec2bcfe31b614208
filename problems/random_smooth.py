"""``random-smooth``: random smooth natural rods forward-solved to targets (paper section 4.1).

As in the paper, a few random turning angles in ``[-pi/5, pi/5]`` are drawn at evenly spaced
knots and spline-interpolated (``scipy.interpolate.CubicSpline``, clipped back into the range)
to the natural turning angles of every node; the clamp is horizontal. The static solve of that
natural shape is the target, so the true natural shape is known and the target is a stable
equilibrium.

Instances ``00``..``11`` draw ``N`` uniformly from 30..100 and ``dl/L_gb`` log-uniformly from
2e-2 to 2e-1 (the paper's ranges, E = 1e10..1e7 Pa for its rod). Instances ``fig3-n33``,
``fig3-n62`` and ``fig3-n94`` have the sizes and ``dl/L_gb`` of the three sample curves of the
paper's Fig. 3 (0.1639, 0.1427, 0.0799); their shapes are our own random draws.
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.problems._common import certified_problem, forward_target, random_natural, rng_for

FAMILY = "random-smooth"
N_RANGE = (30, 100)
DL_OVER_LGB_RANGE = (2e-2, 2e-1)
N_DRAWN = 12
FIG3 = {"fig3-n33": (33, 0.1639), "fig3-n62": (62, 0.1427), "fig3-n94": (94, 0.0799)}
"""Nodes and dl/L_gb of the sample curves of paper Fig. 3."""


@register_family
class RandomSmooth(ProblemFamily):
    """``random-smooth``: random smooth natural rods forward-solved to targets (section 4.1)."""

    name = FAMILY
    description = 'random smooth natural rods forward-solved to targets (paper section 4.1).'

    def instances(self) -> list[str]:
        """Instance ids: the drawn ones, then the Fig. 3 sizes."""
        return [f"{i:02d}" for i in range(N_DRAWN)] + list(FIG3)

    def build(self, instance: str, seed: int) -> Problem:
        """The instance ``instance`` drawn with ``seed``."""
        rng = rng_for(FAMILY, instance, seed)
        if instance in FIG3:
            n_nodes, dl_over_lgb = FIG3[instance]
            description = (
                f"random smooth rod with the size and dl/L_gb of paper Fig. 3 ({instance})"
            )
        else:
            n_nodes = int(rng.integers(N_RANGE[0], N_RANGE[1] + 1))
            dl_over_lgb = float(np.exp(rng.uniform(*np.log(DL_OVER_LGB_RANGE))))
            description = "random smooth rod over the paper's ranges of N and dl/L_gb (Fig. 7)"
        natural = random_natural(rng, n_nodes)
        return certified_problem(
            FAMILY,
            instance,
            seed,
            forward_target(natural, dl_over_lgb),
            dl_over_lgb,
            natural=natural,
            description=description,
            tags={"paper": "section 4.1, Fig. 3 and 7"},
        )
