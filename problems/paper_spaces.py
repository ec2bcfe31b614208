"""``paper-spaces``: the paper's four special curves (section 4.2) designed in the spaces a
workshop can make (docs/physics.md, section 12).

Each instance is one curve of :data:`rodbench.paper.curves.CURVES` on its rod, as in
``paper-special``, posed in ``arcs:4``, ``arcs:8`` or ``spline:8``. No design of these spaces
is known to reach a curve, so the lowest eq. (7) error known is recorded in
:attr:`PaperSpaces.best_known` with how it was found, and the report shows each solver's gap
to it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.paper.curves import CURVES
from rodbench.problems._common import special_problem

FAMILY = "paper-spaces"
SPACES = ("arcs:4", "arcs:8", "spline:8")
"""The spaces each curve is posed in."""
HOW = ("space-lm, 5000 full-rod solves, seed 0: run_solver('space-lm', problem, "
       "budget_evals=5000)")


def _instance(curve: str, space: str) -> str:
    return f"{curve}-{space.replace(':', '')}"


@register_family
class PaperSpaces(ProblemFamily):
    """``paper-spaces``: the paper's special curves designed in ``arcs:K`` and ``spline:K``."""

    name = FAMILY
    description = "the paper's four special curves designed in arcs:4, arcs:8 and spline:8."
    best_known: ClassVar[dict[str, tuple[float, str]]] = {
        "conical-sine-arcs4": (0.0292643, HOW),
        "conical-sine-arcs8": (0.00268082, HOW),
        "conical-sine-spline8": (0.0133279, HOW),
        "semicircles-arcs4": (0.000659254, HOW),
        "semicircles-arcs8": (7.83415e-05, HOW),
        "semicircles-spline8": (0.00074351, HOW),
        "parabola-arcs4": (0.000765402, HOW),
        "parabola-arcs8": (0.000116435, HOW),
        "parabola-spline8": (0.000121257, HOW),
        "tendril-arcs4": (0.00515889, "space-lm, 1000 full-rod solves, seed 2915614153: its "
                          "task of the make reference run (reports/reference-make, make@v2)"),
        "tendril-arcs8": (0.00048235, HOW),
        "tendril-spline8": (0.000841332, "space-lm, 1000 full-rod solves, seed 3493693240: "
                            "its task of the make reference run (reports/reference-make)"),
    }
    """The lowest eq. (7) error known of each instance and how it was found."""

    def instances(self) -> list[str]:
        return [_instance(curve, space) for curve in CURVES for space in SPACES]

    def build(self, instance: str, seed: int) -> Problem:
        """Curve and space of ``instance``; the seed is recorded but the curves are fixed."""
        curve, space = next((c, s) for c in CURVES for s in SPACES if _instance(c, s) == instance)
        problem = special_problem(FAMILY, instance, seed, curve, CURVES[curve].youngs_modulus,
                                  "Fig. 8")
        return replace(problem, tags={**problem.tags, "space": space})
