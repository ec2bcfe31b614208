"""The counted objective's contract: a budget and a forward model composed, few public
members, and the dimension, bounds and best point a solver reads from it."""

from __future__ import annotations

import importlib.util
import inspect

import numpy as np
import pytest

from rodbench.benchmark.budget import Budget, BudgetExhausted
from rodbench.benchmark.objective import MOVED_TO_BUDGET, Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import registry
from rodbench.benchmark.space import SolverBox, SpaceObjective, parse_space
from rodbench.model.inextensible import solve_static

MAX_PUBLIC_MEMBERS = 15


def small_problem(n_nodes: int = 12) -> Problem:
    natural = 0.2 * np.sin(np.linspace(0.0, 2.0, n_nodes - 2))
    return Problem("objective", "contract", 0, solve_static(natural, 0.2, 0.1).xy, 0.2,
                   natural=natural)


def public_members(cls: type) -> list[str]:
    """Methods and properties of ``cls`` (its bases' included) not starting with ``_``."""
    return [name for name, member in inspect.getmembers(cls)
            if not name.startswith("_")
            and (callable(member) or isinstance(member, property))]


def test_the_objective_has_at_most_fifteen_public_members():
    members = public_members(Objective)
    assert len(members) <= MAX_PUBLIC_MEMBERS, members
    assert {"dimension", "bounds", "best", "batch", "share"} <= set(members)


def test_the_objective_tells_its_dimension_bounds_and_best_point():
    problem = small_problem()
    objective = Objective(problem, budget_evals=10)
    lower, upper = objective.bounds
    assert objective.dimension == lower.size == upper.size == problem.n_nodes - 2
    assert np.all(lower < 0.0) and np.all(upper > 0.0) and objective.best is None
    objective(problem.natural)
    np.testing.assert_array_equal(objective.best, problem.natural)
    np.testing.assert_array_equal(objective.best_natural, problem.natural)
    assert objective.budget.n_evals == 1 and objective.solved


def test_the_members_that_moved_to_the_budget_still_read_with_a_warning():
    objective = Objective(small_problem(), budget_evals=10)
    objective.batch(np.zeros((3, 10)))
    for name in sorted(MOVED_TO_BUDGET - {"elapsed", "deadline"}):
        with pytest.warns(DeprecationWarning, match=f"budget.{name}"):
            old = getattr(objective, name)
        new = getattr(objective.budget, name)
        assert old() == new() if callable(new) else old == new
    with pytest.warns(DeprecationWarning, match="evaluate"):
        assert objective.evaluate_in == objective.evaluate
    with pytest.raises(AttributeError):
        objective.no_such_member  # noqa: B018


def test_the_space_view_shares_the_budget_and_names_its_best_point_best():
    problem = small_problem()
    space = parse_space("arcs:2", problem.n_nodes)
    view = SpaceObjective(Objective(problem, budget_evals=10), SolverBox(space))
    assert view.budget is view.base.budget and view.dimension == space.dimension == 3
    view.batch(np.zeros((2, 3)))
    np.testing.assert_array_equal(view.best, view.box.coordinates(view.best_parameters))
    with pytest.warns(DeprecationWarning, match="best"):
        np.testing.assert_array_equal(view.best_natural, view.best)
    assert view.base.best_natural.shape == (problem.n_nodes - 2,)  # turning angles there


class FakeObjective:
    """A counted objective of ``dimension`` unknowns, minimum at 0.1 in each, that records the
    shape of every candidate it is asked about."""

    def __init__(self, dimension: int, budget_evals: int) -> None:
        self.dimension = dimension
        self.bounds = (np.full(dimension, -3.0), np.full(dimension, 3.0))
        self.budget = Budget(dimension + 2, budget_evals)
        self.shapes: set[tuple[int, ...]] = set()

    def _values(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(np.asarray(x, dtype=float))
        self.shapes.add(x.shape[1:])
        fits = self.budget.charge(x.shape[0], self.budget.n_nodes)
        values = np.sum((x[:fits] - 0.1) ** 2, axis=1)
        i = int(np.argmin(values))
        self.budget.record(float(values[i]), x[i])
        if fits < x.shape[0]:
            raise self.budget.exhausted(self.budget.n_nodes)
        return values

    def __call__(self, x: np.ndarray) -> float:
        return float(self._values(x)[0])

    def batch(self, x: np.ndarray) -> np.ndarray:
        return self._values(x)

    def residuals(self, x: np.ndarray) -> np.ndarray:
        self._values(x)
        return np.asarray(x, dtype=float) - 0.1

    @property
    def best(self) -> np.ndarray | None:
        return self.budget.best_natural

    @property
    def best_error(self) -> float:
        return self.budget.best_error

    @property
    def solved(self) -> bool:
        return self.budget.solved


WHOLE_VECTOR = [name for name in sorted(registry)
                if registry[name].family in ("heuristic", "model-based")
                and registry[name].available()]
"""The solvers that search whatever unknowns the objective has (and so every design space),
with one of Nevergrad's where it is installed."""
if importlib.util.find_spec("nevergrad") is not None:
    WHOLE_VECTOR.append("ng:OnePlusOne")


@pytest.mark.parametrize("name", WHOLE_VECTOR)
def test_a_whole_vector_solver_searches_the_dimension_the_objective_tells(name):
    problem = small_problem(12)  # ten natural turning angles; the objective has three
    objective = FakeObjective(3, budget_evals=120)
    solver = registry[name]()
    try:
        answer = solver.solve(problem, objective, np.random.default_rng(0))
    except BudgetExhausted:
        answer = objective.best
    assert objective.shapes == {(3,)}
    assert np.shape(answer) == (3,)


def test_least_squares_searches_the_dimension_the_objective_tells():
    objective = FakeObjective(3, budget_evals=60)
    solver = registry["least-squares"](start="straight", starts=1)
    answer = solver.solve(small_problem(12), objective, np.random.default_rng(0))
    assert objective.shapes == {(3,)} and np.allclose(answer, 0.1)
