"""``clamped-clamped``: random smooth rods clamped at both ends.

A cable, an arch or a hair clip held at both ends (docs/physics.md, section 10). The natural
shape is a gentle random spline (at most 0.05 rad a node), ``N`` from 30 to 80, ``dl/L_gb``
from 2e-2 to 8e-2 and the clamp angle from -0.5 to 0.5 rad; the far support is where the
natural shape puts its far end, brought 5% to 25% nearer the clamp, its last edge turned by up
to 0.3 rad. Instances ``span-00``..``span-03`` carry their own weight; ``mass-00`` and
``mass-01`` also a mass of 0.2 to 1 times the rod's own at the middle node. The target is
the truth's forward solve along the held path (:func:`rodbench.problems._common.held_problem`).
"""

from __future__ import annotations

from rodbench.benchmark.family import register_family
from rodbench.problems._common import HeldFamily


@register_family
class ClampedClamped(HeldFamily):
    """``clamped-clamped``: random smooth rods clamped at both ends."""

    name = "clamped-clamped"
    description = "random smooth rods clamped at both ends"
