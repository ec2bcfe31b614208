"""``closest-stable`` stops at the first exact design instead of spending its budget."""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver
from rodbench.inverse.refinement import closed_form
from rodbench.studies.strands import dl_over_lgb, strand_target

BUDGET = 20000


def test_closest_stable_stops_once_a_stage_is_exact():
    """Strand 34 of the strands study: its closed form is exact, but the forward solve at the
    objective's tolerance lands 1.8e-9 from it near a soft mode, so the search runs; the
    polish then meets the target to round-off, and the search stops there."""
    rng = np.random.default_rng(0)
    target = [strand_target(rng) for _ in range(35)][-1]
    problem = Problem("strands", "34", 0, target, dl_over_lgb())
    inverse = closed_form(target, problem.dl_over_lgb)
    assert inverse.stable and problem.score(inverse.natural).error > 1e-9
    result = run_solver("closest-stable", problem, seed=0, budget_evals=BUDGET)
    assert result.score.error < 1e-12 and result.score.stable
    assert result.n_evals < 0.5 * BUDGET
