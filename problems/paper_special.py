"""``paper-special``: the four special target curves of the paper (section 4.2, eqs. 17-20).

Each instance is one curve of :data:`rodbench.paper.curves.CURVES` on the rod given there; the
true natural shape is the closed-form inverse (docs/physics.md, section 4), recorded where the
certificate says the rod holds the curve. How each equation is read, and why each curve sits on
the rod it does, is in :mod:`rodbench.paper.curves`.
"""

from __future__ import annotations

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.paper.curves import CURVES
from rodbench.problems._common import special_problem

FAMILY = "paper-special"


@register_family
class PaperSpecial(ProblemFamily):
    """``paper-special``: the four special target curves of the paper (section 4.2, eqs. 17-20)."""

    name = FAMILY
    description = 'the four special target curves of the paper (section 4.2, eqs. 17-20).'

    def instances(self) -> list[str]:
        return list(CURVES)

    def build(self, instance: str, seed: int) -> Problem:
        """Special curve ``instance``; the seed is recorded but the curves are fixed."""
        curve = CURVES[instance]
        return special_problem(FAMILY, instance, seed, instance, curve.youngs_modulus, "Fig. 8")
