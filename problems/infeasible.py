"""``infeasible``: targets that no natural shape holds as a stable equilibrium.

The closed-form inverse (docs/physics.md, section 4) gives the one natural shape for which a
target is an equilibrium; here that equilibrium is unstable (``feasible`` is false and
``tags["closed_form_pivot"]``, the smallest LDL^T pivot, is negative). The forward model
relaxes any design elsewhere, so the best answer is the closest shape a rod can hold and no
exact answer exists. The paper's Fig. 6 region, generalised to longer rods:

- ``fig6-3node``: the 3-node rod at dl/L_gb = 2 held at a deformed angle of 0.8 rad, inside the
  band (0.370..1.261 rad, docs/physics.md, section 4.1) where paper Fig. 6 has no natural angle.
- ``upright-3``, ``upright-4``, ``upright-5``: straight rods pointing straight up, 3, 4 and
  5 L_gb long: longer than the 2.50 L_gb at which an upright column buckles under its own
  weight (Greenhill; the certificate switches between 2.4 and 3 L_gb).
- ``tilted-34``, ``tilted-57``: straight rods 34 and 57 degrees above the horizontal.
- ``raised-arc``: a soft rod curving up from a horizontal clamp to point almost straight up.
"""

from __future__ import annotations

import math

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import turning_to_xy
from rodbench.problems._common import certified_problem

FAMILY = "infeasible"

SHAPES: dict[str, tuple[int, float, float, float, str]] = {
    "fig6-3node": (3, 2.0, 0.0, 0.8, "3-node rod at dl/L_gb = 2, deformed angle 0.8 rad"),
    "upright-3": (31, 0.1, math.pi / 2, 0.0, "straight upright rod, 3 L_gb long"),
    "upright-4": (41, 0.1, math.pi / 2, 0.0, "straight upright rod, 4 L_gb long"),
    "upright-5": (101, 0.05, math.pi / 2, 0.0, "straight upright rod, 5 L_gb long"),
    "tilted-34": (41, 0.1, 0.6, 0.0, "straight rod 34 degrees above horizontal, 4 L_gb"),
    "tilted-57": (41, 0.3, 1.0, 0.0, "straight soft rod 57 degrees above horizontal"),
    "raised-arc": (41, 0.15, 0.0, 0.04, "soft rod curving up from a horizontal clamp"),
}
"""Instance -> (N, dl/L_gb, clamp angle, turning angle at every node, description)."""

RUNS = {
    "closest-stable, 1e5 evaluations": "python -m rodbench run --suite infeasible --solvers "
    "closest-stable,ga,sa --seeds 1 --budget-evals 100000 --time-limit 120 "
    "--set closest-stable.cma_evals=20000 --workers 1",
    "closest-stable, 2e5 evaluations": "python -m rodbench run --suite infeasible --solvers "
    "closest-stable --seeds 1 --budget-evals 200000 --time-limit 300 "
    "--set closest-stable.cma_evals=150000 --workers 1",
    "closest-stable, defaults": "python -m rodbench run --suite infeasible --solvers "
    "closest-stable,ga,sa --seeds 1 --budget-evals 100000 --time-limit 120 --workers 1",
}
"""The runs behind :data:`BEST_KNOWN`: label -> command."""
_RUN_100K, _RUN_LONG, _RUN_DEFAULT = RUNS
BEST_KNOWN: dict[str, tuple[float, str]] = {
    "fig6-3node": (0.08538, _RUN_100K),
    "upright-3": (0.04862, _RUN_DEFAULT),
    "upright-4": (0.13737, _RUN_LONG),
    "upright-5": (0.26151, _RUN_LONG),
    "tilted-34": (0.14104, _RUN_100K),
    "tilted-57": (0.36334, _RUN_LONG),
    "raised-arc": (0.22990, _RUN_100K),
}
"""Instance -> (lowest eq. (7) error of a design that holds with a 1% stiffness margin
(:mod:`rodbench.inverse.margin`), the run of :data:`RUNS` that found it). ``ga`` and ``sa`` with
100 000 evaluations did no better: their designs were further or failed the margin."""


@register_family
class Infeasible(ProblemFamily):
    """``infeasible``: targets that no natural shape holds as a stable equilibrium."""

    name = FAMILY
    description = 'targets that no natural shape holds as a stable equilibrium.'
    best_known = BEST_KNOWN

    def instances(self) -> list[str]:
        return list(SHAPES)

    def build(self, instance: str, seed: int) -> Problem:
        """The target ``instance`` (fixed; the seed is recorded)."""
        n_nodes, dl_over_lgb, theta0, turning, description = SHAPES[instance]
        target = turning_to_xy(np.full(n_nodes - 2, turning), theta0)
        return certified_problem(FAMILY, instance, seed, target, dl_over_lgb,
                                 description=description,
                                 tags={"best_answer": "the closest shape a rod can hold",
                                       "best_known": BEST_KNOWN[instance][0]})
