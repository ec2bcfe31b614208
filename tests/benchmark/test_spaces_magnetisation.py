"""The ``magnetisation`` design space (docs/physics.md, section 14): a magneto-elastic number
per edge or per segment in a magnetic scene, its exact sensitivities, the target's own balance
as its start, and the gradient solver in it."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.space import SolverBox, SpaceObjective, parse_space
from rodbench.errors import InputError
from rodbench.model.design_space import MagnetisationSpace
from rodbench.model.metrics import error_eq7, node_residuals
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

FIELD = Scene(magnetic_field=(0.3, 1.0), gravity_scale=0.5)


def _graded(n_nodes: int) -> np.ndarray:
    return 4.0 * np.cos(np.linspace(0.0, 3.0, n_nodes - 2))


def _problem(space: MagnetisationSpace, p: np.ndarray, dl_over_lgb: float,
             theta0: float = 0.0) -> Problem:
    eq = solve_scene(space.natural, dl_over_lgb, theta0, space.scene(p))
    assert eq.ok
    return Problem("test", "magnetic", 0, eq.xy, dl_over_lgb, scene=FIELD,
                   tags={"space": space.name, "natural": list(space.natural)})


@pytest.mark.parametrize("segments", [None, 3])
def test_the_sensitivities_are_the_derivative_of_the_equilibrium_nodes(segments):
    n_nodes, dl_over_lgb, theta0 = 25, 0.1, 0.3
    natural = 0.05 * np.sin(np.linspace(0.0, 4.0, n_nodes - 2))
    space = MagnetisationSpace(n_nodes, FIELD, segments, natural)
    p = _graded(n_nodes) if segments is None else np.array([3.0, -2.0, 5.0])

    def residuals(q):
        eq = solve_scene(natural, dl_over_lgb, theta0, space.scene(q))
        return node_residuals(eq.xy, np.zeros((n_nodes, 2))), eq

    _, eq = residuals(p)
    jacobian = space.residual_jacobian(eq, p, dl_over_lgb)
    h = 1e-6
    numeric = np.array([(residuals(p + h * e)[0] - residuals(p - h * e)[0]) / (2 * h)
                        for e in np.eye(p.size)]).T
    assert np.abs(jacobian).max() > 1e-3
    assert np.allclose(jacobian, numeric, atol=1e-8)


@pytest.mark.parametrize("segments", [None, 2, 4])
def test_the_targets_own_balance_is_its_magnetisation_and_space_lm_confirms_it(segments):
    n_nodes, dl_over_lgb = 41, 0.05
    space = MagnetisationSpace(n_nodes, FIELD, segments)
    truth = (_graded(n_nodes) if segments is None
             else np.array([6.0, -6.0, 3.0, -1.0][:segments]))
    problem = _problem(space, truth, dl_over_lgb)
    start = space.fit_problem(problem)
    assert np.abs(start - truth).max() < 1e-8
    result = run_solver("space-lm", problem, budget_evals=50, space=parse_space(
        space.name, n_nodes, None, FIELD))
    assert result.score.stable and result.score.error < 1e-12 and result.n_evals <= 2
    assert np.abs(np.asarray(result.parameters) - truth).max() < 1e-8


def test_space_lm_recovers_reversed_segments_from_a_start_far_off():
    n_nodes, dl_over_lgb = 41, 0.05
    space = MagnetisationSpace(n_nodes, FIELD, 2)
    truth = np.array([5.0, -5.0])
    problem = _problem(space, truth, dl_over_lgb)
    from rodbench.inverse.space_fit import SpaceLeastSquares, fit_in_space
    objective = SpaceObjective(Objective(problem, budget_evals=200), SolverBox(space))
    lsq = SpaceLeastSquares(objective, problem.target, problem.dl_over_lgb, 200)
    fit = fit_in_space(lsq, [np.array([1.0, 1.0])])
    assert objective.budget.n_evals > 3
    assert error_eq7(solve_scene(space.natural, dl_over_lgb, 0.0, space.scene(fit.x)).xy,
                     problem.target) < 1e-10
    assert np.abs(fit.x - truth).max() < 1e-6


def test_the_space_needs_a_field_and_a_count_that_fits():
    with pytest.raises(InputError, match="magnetic field"):
        parse_space("magnetisation", 21)
    with pytest.raises(InputError, match="1 <= K <= 19"):
        parse_space("magnetisation:30", 21, None, FIELD)
    assert parse_space("magnetisation:3", 21, None, FIELD).dimension == 3
    assert parse_space("magnetisation", 21, None, FIELD).dimension == 19
