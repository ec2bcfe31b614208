"""``unreached``: stable targets that the rod loaded from their natural shape does not reach.

The closed-form inverse (docs/physics.md, section 4) gives the one natural shape for which a
target is an equilibrium; here that equilibrium is stable (``feasible`` is true and
``tags["closed_form_pivot"]``, the smallest LDL^T pivot, is positive), yet the forward model,
which loads the rod slowly from its natural state (docs/physics.md, section 7), settles on
another branch ``tags["closed_form_distance"]`` L away. Placed in the target by hand the rod
would stay; left to sag it does not get there. Since the closed-form natural shape is the only
one that holds the target, no design reaches it exactly: the best answer is the closest shape
that a loaded rod reaches and holds, as on ``infeasible``.

Every target is a hook on a soft silicone rod (E = 2 MPa, radius 2 mm, density 1100 kg/m^3):
a straight run from the clamp, then a curl of constant curvature. ``hook`` is the target a new
user drew: 40 points 5 mm apart, 195 mm long, L/L_gb = 4.3, curling down by 4 rad.
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.geometry import clamp_angle, turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import max_deviation
from rodbench.model.parameters import STANDARD_GRAVITY, dl_over_lgb_from_physical
from rodbench.problems._common import certified_problem

FAMILY = "unreached"
YOUNGS_MODULUS = 2e6
"""Silicone rubber, Pa."""
RADIUS = 2e-3
"""Rod radius, m."""
DENSITY = 1100.0
"""Silicone rubber, kg/m^3."""
DL = 5e-3
"""Edge length, m: the hook's points are 5 mm apart."""

SHAPES: dict[str, tuple[int, float, int, float, str]] = {
    "hook": (40, 0.0, 18, -4.0, "hook from a horizontal clamp, 195 mm, curling down by 4 rad"),
    "hook-raised": (40, 0.3, 18, -4.0, "the hook from a clamp raised 17 degrees"),
    "hook-late": (40, 0.0, 24, -4.0, "the hook with a longer straight run, 24 of 39 edges"),
    "hook-tight": (40, 0.0, 18, -4.5, "the hook curling down by 4.5 rad"),
    "hook-soft": (56, 0.0, 26, -4.0, "a 275 mm hook, L/L_gb = 6.1, curling down by 4 rad"),
}
"""Instance -> (N, clamp angle, straight edges from the clamp, total turning of the curl in
radians, description)."""


def hook_target(n_nodes: int, theta0: float, straight: int, curl: float) -> np.ndarray:
    """A hook in units of ``dl``: ``straight`` edges from the clamp at angle ``theta0``, then a
    curl of constant curvature turning by ``curl`` radians over the remaining edges
    (eq. 11: the turning angles are 0, then ``curl / (N - 2 - straight)`` at every node)."""
    turning = np.zeros(n_nodes - 2)
    turning[straight:] = curl / (n_nodes - 2 - straight)
    return turning_to_xy(turning, theta0)


def closed_form_distance(target: np.ndarray, dl_over_lgb: float) -> float:
    """Largest node distance, over ``L``, between the target and the forward solve of its
    closed-form natural shape (docs/physics.md, sections 4 and 7)."""
    natural = natural_from_target(target, dl_over_lgb).natural
    eq = solve_static(natural, dl_over_lgb, clamp_angle(target))
    return max_deviation(eq.xy, target)


def physical() -> dict[str, float]:
    """The silicone rod's parameters (SI) and its ``dl / L_gb`` (paper eq. 5)."""
    return {
        "youngs_modulus": YOUNGS_MODULUS,
        "radius": RADIUS,
        "density": DENSITY,
        "gravity": STANDARD_GRAVITY,
        "dl": DL,
        "dl_over_lgb": dl_over_lgb_from_physical(YOUNGS_MODULUS, RADIUS, DENSITY, DL),
    }


@register_family
class Unreached(ProblemFamily):
    """``unreached``: stable targets that the rod loaded from their natural shape does not
    reach."""

    name = FAMILY
    description = "stable targets that the rod loaded from their natural shape does not reach."

    def instances(self) -> list[str]:
        return list(SHAPES)

    def build(self, instance: str, seed: int) -> Problem:
        """The hook ``instance`` (fixed; the seed is recorded)."""
        n_nodes, theta0, straight, curl, description = SHAPES[instance]
        target = hook_target(n_nodes, theta0, straight, curl)
        params = physical()
        return certified_problem(
            FAMILY, instance, seed, target, params["dl_over_lgb"], physical=params,
            description=description,
            tags={"best_answer": "the closest shape a loaded rod reaches and holds",
                  "closed_form_distance": closed_form_distance(target, params["dl_over_lgb"])})
