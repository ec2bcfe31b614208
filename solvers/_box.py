"""The box of natural turning angles searched by the box solvers, declared once.

``bottom-up``, ``sa``, ``ga``, ``pso``, ``cma-es`` and the Optuna samplers search every natural
turning angle in ``[dth_min, dth_max]``; they take :data:`BOX` into their parameters and read
it through :func:`box_bounds`. The global stage of ``closest-stable`` searches the same box.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from rodbench.defaults import NATURAL_BOX

BOX: dict[str, float] = {"dth_min": NATURAL_BOX[0], "dth_max": NATURAL_BOX[1]}
"""Bounds of every natural turning angle, radians: ``dth_min`` and ``dth_max``."""


def box_bounds(params: Mapping[str, Any]) -> tuple[float, float]:
    """``(dth_min, dth_max)`` of a solver's parameters, checked to lie in ``(-pi, pi)``."""
    low, high = float(params["dth_min"]), float(params["dth_max"])
    if not -math.pi < low < high < math.pi:
        raise ValueError(f"need -pi < dth_min < dth_max < pi, got [{low:g}, {high:g}]")
    return low, high
