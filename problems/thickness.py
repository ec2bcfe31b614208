"""``thickness``: targets a rod holds by the radius of each edge, posed in the ``thickness``
design space (docs/physics.md, section 12).

Each instance is a given natural shape (straight, or one circular arc) and a radius profile
``r_e / r`` over edges 1 to N-2 (edge 0, in the clamp, takes edge 1's); the target is the
forward solve of that rod in the scene of the profile, so the true radii are known
(``tags["parameters"]``, with ``tags["in_bounds"]`` where they lie in the space's bounds).
The given natural shape is ``tags["natural"]``; ``Problem.natural`` is None, since no natural
shape of the reference rod is the truth, and ``feasible`` is, as for every family, the
closed-form certificate of the reference rod. Every solver that searches the space sees the
N - 2 radius ratios in ``[0.5, 2]`` (:data:`~rodbench.defaults.THICKNESS_RADIUS_RANGE`).

- ``smooth-*``: smooth random profiles inside the bounds; ``taper-n61`` a linear taper;
  ``curved-n61`` a smooth profile on a natural arc: the moment balance holds each exactly.
- ``bounds-n61``: a taper clipped to the bounds, lying on the upper one near the clamp and on
  the lower one near the tip.
- ``outside-thick-n61``, ``outside-thin-n41``: profiles that reach radii of 3 and 0.25, outside
  the bounds; ``curl-up-n41``: a uniform rod whose natural arc curls upwards, posed on a
  straight natural shape, which bends against the weight at every node and no radius holds.
  No design of the space holds these three: their best-known errors are recorded in
  :attr:`ThicknessFamily.best_known` with how they were found, and the report shows each
  solver's gap to them.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

import numpy as np
from scipy.interpolate import CubicSpline

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.space import parse_space
from rodbench.defaults import THICKNESS_RADIUS_RANGE
from rodbench.model.profile import scene_of_sections, sections_of_ratios
from rodbench.problems._common import certified_problem, forward_target, rng_for

FAMILY = "thickness"
SPACE = "thickness"
HOW = ("lowest of space-lm, cma-es and ng:NGOpt at 5000 full-rod solves each, seed 0 "
       "(run_solver(name, problem, budget_evals=5000)): {solver}'s")


def _smooth(low: float, high: float, knots: int) -> Callable[[np.random.Generator, int],
                                                            np.ndarray]:
    """Profiles through ``knots`` values uniform in ``[low, high]``, a cubic spline along
    the rod, clipped to ``[low, high]``."""

    def profile(rng: np.random.Generator, n_edges: int) -> np.ndarray:
        values = rng.uniform(low, high, knots)
        spline = CubicSpline(np.linspace(0.0, 1.0, knots), values)
        return np.clip(spline(np.linspace(0.0, 1.0, n_edges)), low, high)

    return profile


def _taper(clamp: float, tip: float) -> Callable[[np.random.Generator, int], np.ndarray]:
    """A linear taper from ``clamp`` at edge 1 to ``tip`` at the last edge."""
    return lambda rng, n_edges: np.linspace(clamp, tip, n_edges)


def _clipped(rng: np.random.Generator, n_edges: int) -> np.ndarray:
    """A taper from 2.6 to 0.2 with a smooth random ripple of up to 0.2, clipped to the
    space's bounds: on the upper one near the clamp, on the lower one near the tip."""
    ripple = _smooth(-0.2, 0.2, 5)(rng, n_edges)
    return np.clip(np.linspace(2.6, 0.2, n_edges) + ripple, *THICKNESS_RADIUS_RANGE)


INSTANCES: dict[str, tuple[int, float, float, Callable, float | None]] = {
    "smooth-n41": (41, 0.1, 0.0, _smooth(0.7, 1.5, 5), None),
    "smooth-n101": (101, 0.04, 0.0, _smooth(0.6, 1.8, 7), None),
    "taper-n61": (61, 0.06, 0.0, _taper(1.8, 0.6), None),
    "curved-n61": (61, 0.06, -3.0, _smooth(0.7, 1.6, 5), None),
    "bounds-n61": (61, 0.06, 0.0, _clipped, None),
    "outside-thick-n61": (61, 0.06, 0.0, _smooth(1.5, 3.0, 4), None),
    "outside-thin-n41": (41, 0.1, 0.0, _taper(1.0, 0.25), None),
    "curl-up-n41": (41, 0.04, 0.0, _taper(1.0, 1.0), 4.0),
}
"""Nodes N, dl/L_gb, the natural arc's ``k L`` (0: straight), the radius profile, and for
``curl-up-n41`` the ``k L`` of the natural arc the target was made on (it is posed on the
straight rod)."""


def _arc(n_nodes: int, curvature: float) -> np.ndarray:
    """Natural turning angles of one circular arc of ``k L = curvature``."""
    return np.full(n_nodes - 2, 2.0 * np.arctan(0.5 * curvature / (n_nodes - 1)))


@register_family
class ThicknessFamily(ProblemFamily):
    """``thickness``: targets held by the radius of each edge, posed in ``thickness``."""

    name = FAMILY
    description = ("targets a rod holds by its radius per edge, on a straight or arc natural "
                   "shape, designed in thickness (radii within [0.5, 2] of the reference)")
    best_known: ClassVar[dict[str, tuple[float, str]]] = {
        "outside-thick-n61": (0.000225032, HOW.format(solver="space-lm")),
        "outside-thin-n41": (2.64063e-07, HOW.format(solver="space-lm")),
        "curl-up-n41": (0.502001, "sa:tuned, 1000 full-rod solves, seed 1831494519: its task "
                        "of the make reference run (reports/reference-make)"),
    }
    """The lowest eq. (7) error known of the instances no design of the space holds, and how
    it was found."""

    def instances(self) -> list[str]:
        return list(INSTANCES)

    def build(self, instance: str, seed: int) -> Problem:
        n_nodes, dl_over_lgb, curvature, profile, made_on = INSTANCES[instance]
        ratio = profile(rng_for(FAMILY, instance, seed), n_nodes - 2)
        natural = _arc(n_nodes, curvature)
        made = natural if made_on is None else _arc(n_nodes, made_on)
        target = forward_target(made, dl_over_lgb, 0.0,
                                scene_of_sections(sections_of_ratios(ratio)))
        space = parse_space(SPACE, n_nodes, natural)
        inside = made_on is None and bool(np.all((ratio >= space.lower[0] - 1e-12)
                                                 & (ratio <= space.upper[0] + 1e-12)))
        shape = "straight" if curvature == 0.0 else f"arc of k L = {curvature:g}"
        return certified_problem(
            FAMILY, instance, seed, target, dl_over_lgb,
            description=(f"radius profile {ratio.min():.3g} to {ratio.max():.3g} of the "
                         f"reference on a {shape} natural shape, {n_nodes} nodes at dl/L_gb = "
                         f"{dl_over_lgb:g}"
                         + ("" if made_on is None else f", made on an arc of k L = {made_on:g}")),
            tags={"space": SPACE, "parameters": [float(v) for v in ratio],
                  "natural": [float(v) for v in natural], "in_bounds": inside},
        )
