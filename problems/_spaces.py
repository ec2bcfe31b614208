"""Targets made in a design space (docs/physics.md, section 12), shared by the ``arcs`` and
``spline`` families: the natural shape of known parameters, forward-solved, certified, and
posed in its space (``tags["space"]``), with the true parameters in ``tags["parameters"]``."""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.space import parse_space
from rodbench.problems._common import certified_problem, forward_target


def space_problem(family: str, instance: str, seed: int, spec: str, n_nodes: int,
                  parameters: np.ndarray, dl_over_lgb: float, description: str) -> Problem:
    """The target of ``parameters`` in space ``spec`` on an ``n_nodes`` rod at
    ``dl_over_lgb``, clamped horizontally, posed in that space."""
    space = parse_space(spec, n_nodes)
    natural = space.turning(parameters)
    return certified_problem(
        family, instance, seed, forward_target(natural, dl_over_lgb), dl_over_lgb,
        natural=natural, description=description,
        tags={"space": spec, "parameters": [float(v) for v in parameters]},
    )
