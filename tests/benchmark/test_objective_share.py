"""Shares of the counted objective: a view that spends part of what is left."""

from __future__ import annotations

import numpy as np
import pytest
from shared_inputs import tiny_problem

from rodbench.benchmark.objective import BudgetExhausted, Objective, ShareSpent


def shapes(count: int) -> np.ndarray:
    return np.random.default_rng(0).normal(0.0, 0.2, (count, 4))


def test_a_share_counts_on_its_parent_and_improves_its_best():
    problem = tiny_problem()
    objective = Objective(problem, budget_evals=100)
    objective.batch(shapes(10))
    part = objective.share(0.5)
    part.batch(shapes(5))
    part.equilibrium(problem.natural)
    assert objective.budget.n_evals == part.budget.n_evals == 16
    assert objective.budget.work == pytest.approx(16.0)
    assert objective.best_error == part.best_error < 1e-12  # the truth, met through the share
    assert objective.budget.trace is part.budget.trace and objective.budget.trace[-1].n_evals == 16


def test_a_share_stops_at_its_part_of_what_is_left():
    objective = Objective(tiny_problem(), budget_evals=100)
    objective.batch(shapes(20))
    part = objective.share(0.25)  # a quarter of the 80 left
    assert part.budget.budget_evals == 40 and part.budget.evals_left() == 20
    with pytest.raises(ShareSpent):
        part.batch(shapes(30))  # the 20 that fit are solved, then the share is spent
    assert objective.budget.n_evals == 40 and part.budget.spent and not objective.budget.spent
    with pytest.raises(ShareSpent):
        part(shapes(1)[0])
    objective.batch(shapes(60))  # the parent still has its 60
    assert objective.budget.n_evals == 100


def test_the_block_of_a_share_ends_quietly_and_the_parent_goes_on():
    objective = Objective(tiny_problem(), budget_evals=50)
    with objective.share(0.2) as part:
        while True:
            part.batch(shapes(3))
    assert objective.budget.n_evals == 10
    assert objective.batch(shapes(3)).shape == (3,)


def test_the_parents_limits_still_bind():
    objective = Objective(tiny_problem(), budget_evals=30, budget_work=20.0)
    part = objective.share(1.0)
    assert part.budget.budget_evals == 30 and part.budget.budget_work == pytest.approx(20.0)
    with pytest.raises(BudgetExhausted) as raised, part:  # the parent's: the block re-raises
        part.batch(shapes(25))
    assert not isinstance(raised.value, ShareSpent)
    assert objective.budget.n_evals == 20 and objective.budget.spent
    nested = objective.share(1.0).share(1.0)
    with pytest.raises(BudgetExhausted) as raised:
        nested.equilibrium(np.zeros(4))
    assert not isinstance(raised.value, ShareSpent)


def test_a_share_of_the_work_counts_sub_rods_by_their_nodes():
    problem = tiny_problem()  # 6 nodes
    objective = Objective(problem, budget_work=4.0)
    part = objective.share(0.5)  # two full-rod solves of work
    tail = problem.natural[2:]  # the sub-rod from edge 2 has 4 nodes: 2/3 of a full solve
    for _ in range(3):
        part.subrod(tail, 2)
    with pytest.raises(ShareSpent):
        part.subrod(tail, 2)
    assert objective.budget.work == pytest.approx(2.0) and objective.budget.n_evals == 3


def test_a_share_of_a_share_ends_inside_it():
    objective = Objective(tiny_problem(), budget_evals=100)
    with objective.share(0.5) as outer:
        with outer.share(0.2) as inner:  # a fifth of the 50 of the outer share
            while True:
                inner.batch(shapes(4))
        assert objective.budget.n_evals == 10 and not outer.budget.spent
        while True:
            outer.batch(shapes(7))
    assert objective.budget.n_evals == 50


def test_a_share_of_the_time_ends_at_its_part_of_the_time_left(step_clock):
    clock = step_clock(0.0)  # stands still but where the test moves it
    objective = Objective(tiny_problem(), time_limit=10.0)
    clock.advance(2.0)
    part = objective.share(0.5, time_fraction=0.01)
    assert part.budget.budget_evals is None and part.budget.budget_work is None
    assert part.budget.time_limit == pytest.approx(2.0 + 0.01 * 8.0)  # 1% of the 8 s left
    assert part.budget.deadline == pytest.approx(clock.now + 0.08)
    clock.advance(0.07)
    assert not part.budget.spent
    clock.advance(0.02)
    assert part.budget.spent and not objective.budget.spent
    with pytest.raises(ShareSpent, match="time limit"):
        part.batch(shapes(2))


@pytest.mark.parametrize(("fraction", "time_fraction"), [(-0.1, None), (1.5, None), (0.5, 2.0)])
def test_a_share_is_a_fraction(fraction, time_fraction):
    with pytest.raises(ValueError, match="in \\[0, 1\\]"):
        Objective(tiny_problem()).share(fraction, time_fraction)
