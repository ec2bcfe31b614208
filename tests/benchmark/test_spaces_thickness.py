"""The ``thickness`` design space (docs/physics.md, section 12): a radius per edge within
bounds, its exact sensitivities, the counted evaluations in the scene of each candidate, the
moment balance that ``statics`` answers there, and the ``thickness`` family."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.benchmark.family import get_family
from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.space import SolverBox, SpaceObjective, ThicknessSpace, parse_space
from rodbench.benchmark.suites import make_problem, suite_members
from rodbench.errors import InputError
from rodbench.inverse.space_fit import SpaceLeastSquares, fit_in_space
from rodbench.model.metrics import error_eq7, node_residuals
from rodbench.model.profile import scene_of_sections, sections_of_ratios
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.runner.tasks import make_tasks


def _profile(n_nodes: int, seed: int) -> np.ndarray:
    """A smooth radius ratio per edge 1 .. N-2, within [0.7, 1.5]."""
    s = np.linspace(0.0, 1.0, n_nodes - 2)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, 2)
    return 1.1 + 0.25 * np.sin(3.0 * s + phase[0]) + 0.1 * np.cos(7.0 * s + phase[1])


def _problem(ratio: np.ndarray, dl_over_lgb: float, natural: np.ndarray | None = None,
             theta0: float = 0.0) -> Problem:
    n_nodes = ratio.size + 2
    natural = np.zeros(n_nodes - 2) if natural is None else natural
    eq = solve_scene(natural, dl_over_lgb, theta0, scene_of_sections(sections_of_ratios(ratio)))
    assert eq.ok
    return Problem("test", "thickness", 0, eq.xy, dl_over_lgb,
                   tags={"space": "thickness", "natural": list(natural)})


def test_the_sensitivities_are_the_derivative_of_the_equilibrium_nodes():
    n_nodes, dl_over_lgb, theta0 = 31, 0.1, 0.3
    natural = 0.04 * np.sin(np.linspace(0.0, 4.0, n_nodes - 2))
    space = ThicknessSpace(n_nodes, natural)
    ratio = _profile(n_nodes, 1)

    def residuals(p):
        eq = solve_scene(natural, dl_over_lgb, theta0, space.scene(p))
        return node_residuals(eq.xy, np.zeros((n_nodes, 2))), eq

    _, eq = residuals(ratio)
    jacobian = space.residual_jacobian(eq, ratio, dl_over_lgb)
    h = 1e-6
    numeric = np.array([(residuals(ratio + h * e)[0] - residuals(ratio - h * e)[0]) / (2 * h)
                        for e in np.eye(ratio.size)]).T
    assert np.abs(jacobian).max() > 0.1
    assert np.allclose(jacobian, numeric, atol=1e-8)


@pytest.mark.parametrize(("n_nodes", "dl_over_lgb", "seed"), [(41, 0.1, 0), (81, 0.05, 2)])
def test_the_gradient_solver_recovers_a_radius_profile_from_a_perturbed_start(
        n_nodes, dl_over_lgb, seed):
    ratio = _profile(n_nodes, seed)
    problem = _problem(ratio, dl_over_lgb)
    space = ThicknessSpace(n_nodes)
    objective = SpaceObjective(Objective(problem, budget_evals=400), SolverBox(space))
    start = ratio * (1.0 + 0.03 * np.random.default_rng(seed).uniform(-1.0, 1.0, ratio.size))
    lsq = SpaceLeastSquares(objective, problem.target, problem.dl_over_lgb, 400)
    fit = fit_in_space(lsq, [start])
    assert objective.budget.n_evals > 20  # it searched: each radius starts up to 3% off
    error = error_eq7(solve_scene(np.zeros(n_nodes - 2), dl_over_lgb, 0.0,
                                  space.scene(fit.x)).xy, problem.target)
    assert error < 1e-9
    assert np.abs(fit.x / ratio - 1.0).max() < 1e-6


def test_statics_answers_the_moment_balance_and_scores_it_in_its_own_scene():
    ratio = _profile(41, 3)
    natural = np.full(39, -0.02)
    problem = _problem(ratio, 0.08, natural, theta0=0.2)
    result = run_solver("statics", problem, budget_evals=10)
    assert result.n_evals == 0 and result.message == ""
    assert np.abs(result.parameters / ratio - 1.0).max() < 1e-6
    assert np.array_equal(result.natural, natural)
    assert result.score.error < 1e-9 and result.score.stable
    # scored in the scene of the design, not the reference rod's
    assert problem.score(result.natural).error > 1e-3


@pytest.mark.parametrize("solver", ["cma-es", "pso"])
def test_a_whole_vector_solver_searches_the_radii_within_the_bounds(solver):
    problem = make_problem("thickness", "smooth-n41")
    result = run_solver(solver, problem, budget_evals=60, seed=1)
    space = result.space
    assert space.name == "thickness" and result.n_evals <= 60
    assert np.all(result.parameters >= space.lower) and np.all(result.parameters <= space.upper)
    assert result.score == space.posed(problem, result.parameters).score(result.natural)
    assert result.trace[-1].best_error == pytest.approx(result.score.error, rel=1e-9)


def test_a_profile_outside_the_bounds_is_clipped_and_the_best_lies_on_a_bound():
    problem = make_problem("thickness", "outside-thick-n61")  # needs r / r_ref up to 2.9
    assert not problem.tags["in_bounds"] and max(problem.tags["parameters"]) > 2.0
    closed = run_solver("statics", problem)
    assert "outside [0.5, 2]: clipped" in closed.message and closed.score.error > 1e-3
    result = run_solver("space-lm", problem, budget_evals=300)
    assert np.all(result.parameters <= 2.0) and np.isclose(result.parameters.max(), 2.0)
    assert result.score.stable and result.score.error < 0.1 * closed.score.error


def test_a_profile_on_the_bounds_is_recovered():
    problem = make_problem("thickness", "bounds-n61")
    truth = np.array(problem.tags["parameters"])
    assert truth.min() == 0.5 and truth.max() == 2.0 and problem.tags["in_bounds"]
    for solver in ("statics", "space-lm"):
        result = run_solver(solver, problem, budget_evals=200)
        assert result.score.error < 1e-9
        assert np.abs(result.parameters / truth - 1.0).max() < 1e-6


def test_a_problem_in_a_scene_of_its_own_is_refused():
    problem = _problem(_profile(21, 4), 0.1)
    loaded = Problem("test", "loaded", 0, problem.target, 0.1, tags=problem.tags,
                     scene=Scene(point_masses=[(-1, 0.2)]))
    with pytest.raises(InputError, match="sets the rod's scene"):
        run_solver("statics", loaded, budget_evals=10)


def test_the_space_is_parsed_with_its_bounds_and_refuses_bad_ones():
    space = parse_space("thickness:0.3:3", 12, np.full(10, 0.1))
    assert space.name == "thickness:0.3:3" and space.dimension == 10
    assert np.all(space.lower == 0.3) and np.all(space.upper == 3.0)
    assert np.array_equal(space.turning(np.ones(10)), np.full(10, 0.1))
    assert parse_space("thickness", 12).name == "thickness"
    for spec in ("thickness:4", "thickness:2:1", "thickness:0:1", "thickness:a:b"):
        with pytest.raises(InputError, match="thickness"):
            parse_space(spec, 12)


def test_every_instance_of_the_family_builds_from_its_radii():
    family = get_family("thickness")
    assert {m[1] for m in suite_members("make") if m[0] == "thickness"} == set(family.instances())
    for instance in family.instances():
        problem = family.make(instance)
        ratio = np.array(problem.tags["parameters"])
        assert problem.tags["space"] == "thickness" and ratio.size == problem.n_nodes - 2
        inside = bool(np.all((ratio >= 0.5) & (ratio <= 2.0))) and instance != "curl-up-n41"
        assert problem.tags["in_bounds"] == inside and problem.natural is None
        if inside:
            eq = solve_scene(problem.tags["natural"], problem.dl_over_lgb, problem.theta0,
                             scene_of_sections(sections_of_ratios(ratio)))
            assert error_eq7(eq.xy, problem.target) < 1e-9
    assert set(family.best_known) == {i for i in family.instances()
                                      if not family.make(i).tags["in_bounds"]}


def test_the_runner_pairs_statics_with_the_thickness_space_only():
    problems = [make_problem("thickness", "taper-n61"), make_problem("arcs", "k2-n41")]
    tasks = make_tasks(problems, ["statics", "bottom-up", "space-lm"], budget_evals=10)
    assert [(t.problem.family, t.solver) for t in tasks] == [
        ("thickness", "statics"), ("thickness", "space-lm"), ("arcs", "space-lm")]
