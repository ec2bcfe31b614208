"""``self-contact``: targets whose plain design passes through itself (paper section 4.4).

The paper's Fig. 7 shows natural shapes with loops, rods that cannot be made because one part
would pass through another (section 4.4). Every instance here is a target whose exact design
(the closed form, docs/physics.md, section 4, which is the true natural shape) self-contacts
at the rod's radius, r = 0.1 dl (the paper's rods; ``tags["radius_over_dl"]``), so a design
that is to be made must miss it (docs/physics.md, section 11):

- ``coil-<N>``: a natural coil of constant turning ``2 pi / per_turn`` per edge, more than one
  full turn, that sags open under gravity into a target clear of itself;
- ``fig7-00``, ``fig7-01``, ``fig7-03``: the random smooth rods of our Fig. 7
  (``random-smooth/00``, ``01``, ``03``) whose natural shapes loop, as the paper's Fig. 7A2,
  C2 and D2 do; their targets loop too (``tags["target_self_contact"]``).
"""

from __future__ import annotations

import math

import numpy as np

from rodbench.benchmark.family import ProblemFamily, get_family, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy
from rodbench.problems._common import certified_problem, forward_target

FAMILY = "self-contact"
RADIUS_OVER_DL = 0.1
"""The paper's rods: r = 1 mm on edges of 1 cm."""
COILS = {
    "coil-61": (61, 40, 0.0, 0.12),
    "coil-81": (81, 40, 0.0, 0.16),
    "coil-61-tilted": (61, 30, 1.0, 0.16),
    "coil-101": (101, 50, -0.5, 0.12),
}
"""Nodes, edges per full turn of the natural coil, clamp angle and dl/L_gb of each coil."""
FIG7 = ("00", "01", "03")
"""The ``random-smooth`` instances of our Fig. 7 whose natural shapes loop."""


def _tags(natural: np.ndarray, theta0: float, target: np.ndarray) -> dict[str, object]:
    return {
        "paper": "section 4.4, Fig. 7",
        "radius_over_dl": RADIUS_OVER_DL,
        "natural_self_contact": self_contact(turning_to_xy(natural, theta0),
                                             RADIUS_OVER_DL).found,
        "target_self_contact": self_contact(target, RADIUS_OVER_DL).found,
    }


@register_family
class SelfContactFamily(ProblemFamily):
    """``self-contact``: targets whose plain design passes through itself (section 4.4)."""

    name = FAMILY
    description = "targets whose plain design passes through itself (paper section 4.4, Fig. 7)."

    def instances(self) -> list[str]:
        return [*COILS, *(f"fig7-{i}" for i in FIG7)]

    def build(self, instance: str, seed: int) -> Problem:
        """The coil or the Fig. 7 rod ``instance``; the seed is passed on to ``random-smooth``."""
        if instance in COILS:
            n_nodes, per_turn, theta0, dl_over_lgb = COILS[instance]
            natural = np.full(n_nodes - 2, 2.0 * math.pi / per_turn)
            target = forward_target(natural, dl_over_lgb, theta0)
            description = (f"a natural coil of {(n_nodes - 1) / per_turn:.2g} turns sagging open "
                           f"at dl/L_gb = {dl_over_lgb:g}")
        else:
            source = get_family("random-smooth").make(instance[len("fig7-"):], seed)
            natural, theta0, target = source.natural, source.theta0, source.target
            dl_over_lgb = source.dl_over_lgb
            description = f"random-smooth/{instance[len('fig7-'):]}, a looped rod of Fig. 7"
        return certified_problem(FAMILY, instance, seed, target, dl_over_lgb, natural=natural,
                                 description=description, tags=_tags(natural, theta0, target))
