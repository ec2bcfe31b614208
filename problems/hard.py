"""``hard``: instances beyond the paper's ranges, where solvers part ways.

Every instance is a natural shape forward-solved to its target (so the truth is known), except
the ``branch-*`` ones, whose targets are curves of the paper:

- ``soft-0.5``, ``soft-1``, ``soft-2``: dl/L_gb = 0.5, 1 and 2 (the paper stops at 0.2);
  gravity dominates and the inverse amplifies every error near the clamp.
- ``long-301``, ``long-1001``: long rods (N = 301, 1001), gentle curvature.
- ``loops``: tight loops, natural turning angles up to 1 rad (a loop every ~6 edges).
- ``kinks``: large turning angles, up to 2.6 rad, alternating in sign.
- ``hanging``: an almost straight soft rod that hangs almost straight down, where the deformed
  shape barely depends on the natural one (ill-conditioned inverse).
- ``stiff``: dl/L_gb = 1e-3; gravity moves the nodes by about 3e-5 dl, so the target hardly
  tells the design's response to gravity from round-off (the other end of conditioning).
- ``bistable``: a rod clamped pointing up, 3.5 L_gb long (beyond the 2.5 L_gb at which an
  upright column buckles under its own weight), with a slight natural curvature to the right.
  It droops to the right (the target); drooping to the left is another stable equilibrium of
  the same natural shape, kept in ``tags["other_equilibrium"]`` (turning angles).
- ``branch-semicircles``, ``branch-conical``: paper curves II and I at the paper's default
  dl/L_gb = 0.1639. Each is a stable equilibrium of its (unique) closed-form natural shape, but
  the static solve of that shape, loading it from zero gravity, ends on another equilibrium
  (``tags["reachable"]`` is false): no design reproduces the target under the forward model.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import minimize

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.errors import SolveError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.model.geometry import edge_angles, xy_to_turning
from rodbench.model.parameters import gravity_weight
from rodbench.paper.rods import PAPER_YOUNGS_MODULUS
from rodbench.problems._common import (
    certified_problem,
    forward_target,
    random_natural,
    rng_for,
    special_problem,
)

FAMILY = "hard"

BISTABLE_NODES = 41
BISTABLE_LENGTH_OVER_LGB = 3.5
BISTABLE_BIAS = -0.01
"""Natural turning angle of every node of ``bistable`` (slight clockwise curvature)."""


def _energy(turning: np.ndarray, kappabar: np.ndarray, gamma: float, theta0: float):
    """Energy (docs/physics.md, section 2) and its gradient with respect to the turning angles."""
    theta = edge_angles(turning, theta0)
    weight_beyond = (theta.size - 1 - np.arange(theta.size)) + 0.5
    kappa = 2.0 * np.tan(0.5 * turning)
    energy = 0.5 * np.sum((kappa - kappabar) ** 2) + gamma * np.sum(weight_beyond * np.sin(theta))
    moment = np.cumsum((weight_beyond * np.cos(theta))[::-1])[::-1]
    return energy, (kappa - kappabar) / np.cos(0.5 * turning) ** 2 + gamma * moment[1:]


def _bistable(_rng: np.random.Generator) -> dict:
    natural = np.full(BISTABLE_NODES - 2, BISTABLE_BIAS)
    ratio = BISTABLE_LENGTH_OVER_LGB / (BISTABLE_NODES - 1)
    theta0 = math.pi / 2
    target = forward_target(natural, ratio, theta0)
    turning = xy_to_turning(target)[1]
    kappabar = 2.0 * np.tan(0.5 * natural)
    other = minimize(_energy, -turning, args=(kappabar, gravity_weight(ratio), theta0),
                     jac=True, method="BFGS", options={"gtol": 1e-13, "maxiter": 10000}).x
    check = natural_from_turning(other, ratio, theta0)
    if not (check.stable and np.allclose(check.natural, natural, atol=1e-7)):
        raise SolveError("bistable: the mirror-image equilibrium was not found")
    return dict(natural=natural, ratio=ratio, theta0=theta0, target=target,
                tags={"other_equilibrium": other})


def _random(n_nodes: int, ratio: float, max_turning: float = math.pi / 5,
            theta0: float = 0.0, n_knots: int | None = None
            ) -> Callable[[np.random.Generator], dict]:
    def build(rng: np.random.Generator) -> dict:
        natural = random_natural(rng, n_nodes, max_turning, n_knots)
        return dict(natural=natural, ratio=ratio, theta0=theta0)

    return build


def _kinks(rng: np.random.Generator) -> dict:
    n_nodes = 41
    natural = random_natural(rng, n_nodes, 0.3)
    sites = rng.choice(np.arange(2, n_nodes - 4), size=6, replace=False)
    natural[sites] = rng.uniform(2.0, 2.6, sites.size) * np.resize([1.0, -1.0], sites.size)
    return dict(natural=natural, ratio=0.05, theta0=0.0)


BUILDERS: dict[str, tuple[Callable[[np.random.Generator], dict], str]] = {
    "soft-0.5": (_random(41, 0.5), "soft rod, dl/L_gb = 0.5"),
    "soft-1": (_random(31, 1.0), "soft rod, dl/L_gb = 1"),
    "soft-2": (_random(21, 2.0), "very soft rod, dl/L_gb = 2"),
    "long-301": (_random(301, 0.02, math.pi / 50, n_knots=12), "long rod, N = 301"),
    "long-1001": (_random(1001, 0.01, math.pi / 150, n_knots=16), "long rod, N = 1001"),
    "loops": (_random(61, 0.05, 1.0, n_knots=10), "tight loops, turning up to 1 rad"),
    "kinks": (_kinks, "large turning angles, up to 2.6 rad"),
    "hanging": (_random(61, 0.3, math.pi / 60, theta0=-1.2), "soft rod hanging almost straight"),
    "stiff": (_random(61, 1e-3), "stiff rod, dl/L_gb = 1e-3"),
    "bistable": (_bistable, "upright rod with two stable equilibria for its natural shape"),
}
BRANCH = {"branch-semicircles": "semicircles", "branch-conical": "conical-sine"}


@register_family
class Hard(ProblemFamily):
    """``hard``: instances beyond the paper's ranges, where solvers part ways."""

    name = FAMILY
    description = "instances beyond the paper's ranges, where solvers part ways."

    def instances(self) -> list[str]:
        return list(BUILDERS) + list(BRANCH)

    def build(self, instance: str, seed: int) -> Problem:
        """The hard instance ``instance`` drawn with ``seed``."""
        if instance in BRANCH:
            return special_problem(FAMILY, instance, seed, BRANCH[instance], PAPER_YOUNGS_MODULUS,
                                   "Fig. 8 at the default rod")
        build, description = BUILDERS[instance]
        spec = build(rng_for(FAMILY, instance, seed))
        target = spec.get("target")
        if target is None:
            target = forward_target(spec["natural"], spec["ratio"], spec["theta0"])
        return certified_problem(FAMILY, instance, seed, target, spec["ratio"],
                                 natural=spec["natural"], description=description,
                                 tags=spec.get("tags"))
