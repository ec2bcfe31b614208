"""The stiffness margin of a task's design, as a results row records it.

The worker tests every design it returns for the margin (:data:`rodbench.defaults.MARGIN`,
:func:`rodbench.inverse.margin.assess_margin`) in the scene the design is scored in, and writes
the outcome into the row's :data:`MARGIN_COLUMNS`; the report reads them, and checks again with
:func:`design_margin` only rows written before those columns existed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult
from rodbench.defaults import MARGIN
from rodbench.inverse.margin import MarginCheck, assess_margin
from rodbench.model.scene_static import solve_scene

MARGIN_COLUMNS = ("margin", "margin_holds", "margin_deviation")
"""The row columns of the margin check, in :data:`rodbench.runner.store.SCHEMA` order."""


def design_margin(problem: Problem, natural: np.ndarray, theta0: float,
                  margin: float = MARGIN) -> MarginCheck:
    """Whether the design ``natural``, clamped at angle ``theta0``, holds with ``margin``.

    Parameters
    ----------
    problem : Problem
        The problem the design is scored in: in its design's own scene where the design space
        sets one (:meth:`~rodbench.benchmark.space.DesignSpace.posed`).
    natural : array_like, shape (N-2,)
        Natural turning angles of the design.
    theta0 : float
        Clamp angle of the design: its own where it answered one, else the target's.
    margin : float
        Relative change of Young's modulus tested.

    Returns
    -------
    MarginCheck
        Three forward solves in ``problem``'s scene (one where the nominal solve fails).
    """
    scene = problem.scene
    return assess_margin(np.asarray(natural, dtype=float), problem.dl_over_lgb, margin,
                        lambda x, r: solve_scene(x, r, theta0, scene))


def margin_columns(problem: Problem, result: SolveResult) -> dict[str, Any]:
    """The :data:`MARGIN_COLUMNS` of a solver's answer to ``problem``.

    Only a converged, stable design is tested; any other does not hold and has no deviation
    (null).
    """
    score = result.score
    if not (score.converged and score.stable):
        return {"margin": MARGIN, "margin_holds": False, "margin_deviation": None}
    scored = problem if result.space is None else result.space.posed(problem,
                                                                     result.parameters)
    theta0 = scored.theta0 if result.clamp is None else result.clamp[1]
    check = design_margin(scored, result.natural, theta0)
    return {"margin": check.margin, "margin_holds": check.holds,
            "margin_deviation": check.deviation}
