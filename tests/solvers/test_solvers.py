"""Each built-in solver on small instances, with the accuracy it should reach."""

from __future__ import annotations

import logging
import os
import random

import numpy as np
import pytest

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.geometry import resample_polyline, turning_to_xy
from rodbench.model.inextensible import solve_static


def clean_problem(n_nodes: int, ratio: float, seed: int, theta0: float = 0.0,
                  amplitude: float = 0.4) -> Problem:
    """Target = static shape of a random piecewise-linear natural shape (a stable equilibrium)."""
    rng = np.random.default_rng(seed)
    natural = np.interp(
        np.linspace(0.0, 1.0, n_nodes - 2), np.linspace(0.0, 1.0, 4),
        rng.uniform(-amplitude, amplitude, 4),
    )
    eq = solve_static(natural, ratio, theta0)
    assert eq.ok
    return Problem("test", f"clean-{n_nodes}-{seed}", seed, eq.xy, ratio, natural=natural,
                   feasible=True)


def noisy_problem(clean: Problem, sigma: float, seed: int) -> Problem:
    """Gaussian noise of ``sigma L`` on the free nodes, resampled to equal spacing."""
    rng = np.random.default_rng(seed)
    n = clean.n_nodes
    xy = clean.target + rng.normal(0.0, sigma * (n - 1), clean.target.shape)
    xy[:2] = clean.target[:2]
    xy = resample_polyline(xy, n)
    xy /= np.hypot(*(xy[1] - xy[0]))
    return Problem("test", f"noisy-{n}-{seed}", seed, xy, clean.dl_over_lgb, natural=clean.natural,
                   clean_target=clean.target, tags={"noise": sigma})


def infeasible_problem(n_nodes: int = 8, ratio: float = 0.6, turning: float = 0.25) -> Problem:
    """A soft rod asked to curl upwards: no natural shape holds it (paper Fig. 6)."""
    xy = turning_to_xy(np.full(n_nodes - 2, turning))
    assert not natural_from_target(xy, ratio).stable
    return Problem("test", f"infeasible-{n_nodes}", 0, xy, ratio, feasible=False)


CLEAN = [clean_problem(8, 0.3, 1), clean_problem(20, 0.15, 2, theta0=0.5),
         clean_problem(41, 0.08, 3, theta0=-1.0)]


@pytest.mark.parametrize("problem", CLEAN, ids=lambda p: p.instance)
def test_statics_is_exact_without_forward_solves(problem):
    result = run_solver("statics", problem)
    assert result.n_evals == 0
    assert result.score.error < 1e-12
    assert result.score.natural_error < 1e-11
    assert result.message == ""


@pytest.mark.parametrize("problem", CLEAN, ids=lambda p: p.instance)
def test_gauss_newton_reaches_round_off_at_once(problem):
    result = run_solver("gauss-newton", problem)
    assert result.score.error < 1e-13
    assert result.n_evals <= 3


def test_gauss_newton_from_a_straight_rod():
    result = run_solver("gauss-newton", CLEAN[1], params={"start": "straight"})
    assert result.score.error < 1e-13
    assert result.n_evals <= 30


@pytest.mark.slow
def test_infeasible_target_is_flagged_and_refined():
    problem = infeasible_problem()
    closed_form = natural_from_target(problem.target, problem.dl_over_lgb).natural
    result = run_solver("statics", problem, budget_evals=2000)
    assert "no rod holds the target" in result.message
    assert result.score.stable and result.status == "budget" and result.n_evals == 2000
    assert result.score.error < 0.8 * problem.score(closed_form).error
    refined = run_solver("gauss-newton", problem, budget_evals=2000).score
    assert refined.error <= result.score.error + 1e-12


def test_gauss_newton_is_best_on_noisy_targets():
    """Smoothing to the stated noise level beats fitting the noise, against the clean shape."""
    problem = noisy_problem(clean_problem(20, 0.2, 1, amplitude=0.3), 1e-3, 1)
    gauss_newton = run_solver("gauss-newton", problem).score
    for name, params in (("statics", {}), ("least-squares", {"jac": "exact"}),
                         ("gauss-newton", {"noise": None})):
        other = run_solver(name, problem, params=params).score
        assert gauss_newton.clean_error < 0.9 * other.clean_error, name
        assert gauss_newton.natural_error < 0.5 * other.natural_error, name
    assert run_solver("gauss-newton", problem, params={"noise": "auto"}).score.clean_error < (
        0.9 * run_solver("statics", problem).score.clean_error
    )


@pytest.mark.parametrize("seed", [0, 1])
def test_bottom_up_is_far_below_the_papers_error(seed):
    problem = CLEAN[1]
    result = run_solver("bottom-up", problem, params={"sweeps": 1}, seed=seed)
    assert result.status == "done"
    assert result.score.error < 1e-11
    assert result.score.natural_error < 1e-9
    assert result.trace and result.trace[-1].best_error == pytest.approx(result.score.error)


def test_bottom_up_trace_shows_the_sweep_progress_without_changing_the_answer():
    problem = CLEAN[1]
    shown = run_solver("bottom-up", problem, params={"sweeps": 1}, seed=0)
    plain = run_solver("bottom-up", problem, params={"sweeps": 1, "checkpoints": 0}, seed=0)
    np.testing.assert_array_equal(shown.natural, plain.natural)
    first_full = plain.trace[0].n_evals  # without checkpoints: the last step's batch
    assert sum(p.n_evals < first_full for p in shown.trace) >= 5
    assert shown.n_evals - plain.n_evals <= 10


def test_bottom_up_ranking_the_guess_can_lose_the_minimum():
    """The other reading of Algorithm 1 (see BottomUp's notes) ends near the paper's error."""
    variant = run_solver("bottom-up", CLEAN[2], params={"rank_guess": True, "sweeps": 1}, seed=1)
    assert 1e-5 < variant.score.error < 1e-3
    assert run_solver("bottom-up", CLEAN[2], params={"sweeps": 1}, seed=1).score.error < 1e-10


def test_bottom_up_simulates_only_sub_rods():
    """Steps 1..N-3 are sub-rod solves, only the last (whole rod) is a full-rod batch."""
    problem = CLEAN[0]
    objective = Objective(problem)
    from rodbench.solvers.bottom_up import BottomUp

    BottomUp(sweeps=1, checkpoints=0).solve(problem, objective, np.random.default_rng(0))
    n_full = objective.budget.trace[-1].n_evals - objective.budget.trace[0].n_evals
    assert objective.budget.n_node_evals < objective.budget.n_evals * problem.n_nodes
    assert 0 < n_full <= objective.budget.n_evals // (problem.n_nodes - 2) + 31 * 30


@pytest.mark.parametrize("jac", ["2-point", "exact"])
def test_least_squares(jac):
    result = run_solver("least-squares", CLEAN[1], params={"jac": jac})
    assert result.score.error < 1e-13
    assert result.n_evals <= (20 if jac == "exact" else 400)


TINY = clean_problem(6, 0.3, 4, amplitude=0.3)
HEURISTICS = [
    ("sa", {}, 3000, 1e-4),
    ("ga", {"population": 40}, 3000, 3e-2),
    ("pso", {"n_particles": 30}, 3000, 1e-2),
    ("optuna-tpe", {"n_trials": 200}, None, 2e-2),
    ("optuna-cmaes", {"n_trials": 400}, None, 1e-3),
]


@pytest.mark.parametrize(("name", "params", "budget", "bound"), HEURISTICS,
                         ids=[h[0] for h in HEURISTICS])
def test_heuristics_on_a_tiny_rod(name, params, budget, bound):
    straight = TINY.score(np.zeros(TINY.n_nodes - 2)).error
    result = run_solver(name, TINY, params=params, budget_evals=budget, seed=1)
    assert result.score.error < bound < straight


def test_pso_leaves_logging_and_numpy_random_alone(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("LOG_CFG", raising=False)
    root = logging.getLogger()
    before = (root.level, list(root.handlers))
    np.random.seed(123)  # noqa: NPY002 - the legacy global state pyswarms must not disturb
    expected = np.random.random()  # noqa: NPY002
    np.random.seed(123)  # noqa: NPY002
    run_solver("pso", TINY, params={"n_particles": 10, "iters": 5})
    assert np.random.random() == expected  # noqa: NPY002
    assert (root.level, list(root.handlers)) == before
    assert "LOG_CFG" not in os.environ
    assert not (tmp_path / "report.log").exists()


def test_ga_and_optuna_restore_global_state():
    import optuna

    random.seed(5)
    expected = random.random()
    random.seed(5)
    verbosity = optuna.logging.get_verbosity()
    run_solver("ga", TINY, params={"population": 10, "generations": 3})
    run_solver("optuna-tpe", TINY, params={"n_trials": 5})
    assert random.random() == expected
    assert optuna.logging.get_verbosity() == verbosity


def test_a_work_budget_lets_bottom_up_finish_a_long_rod():
    """Sub-rod solves cost n/N of a full solve: 15 000 full-rod solves of work finish the
    301-node rod, where 15 000 evaluations end midway (the answer is a partial design)."""
    from rodbench.benchmark.suites import get_problem

    problem = get_problem("hard/long-301")
    params = {"n_seed": 10, "e_tol": 1e-6}
    by_work = run_solver("bottom-up", problem, params=params, budget_work=15_000)
    assert by_work.status == "done" and by_work.score.error < 1e-6
    assert by_work.n_evals > 15_000 >= by_work.work
    by_evals = run_solver("bottom-up", problem, params=params, budget_evals=15_000)
    assert by_evals.status == "budget" and "budget" in by_evals.message
    assert by_evals.n_evals == 15_000 and by_evals.work < 15_000
    assert by_evals.score.error > 1e3 * by_work.score.error


def test_objective_values_are_eq7_plus_the_penalty_and_budgets_cut_batches():
    from rodbench.benchmark.objective import PENALTY, BudgetExhausted
    from rodbench.model.metrics import error_eq7

    problem = CLEAN[1]
    rng = np.random.default_rng(4)
    shapes = rng.normal(0.0, 0.3, (6, problem.n_nodes - 2))
    objective = Objective(problem, budget_work=4.5)
    with pytest.raises(BudgetExhausted, match=r"work budget of 4\.5"):
        objective.batch(shapes)
    assert objective.budget.n_evals == 4 and objective.budget.work == 4.0
    for x in shapes[:4]:
        eq = solve_static(x, problem.dl_over_lgb, problem.theta0)
        value = error_eq7(eq.xy + problem.target[0], problem.target) + (0 if eq.ok else PENALTY)
        assert Objective(problem)(x) == pytest.approx(value, rel=1e-12)
    assert objective.best_error == pytest.approx(min(Objective(problem)(x) for x in shapes[:4]))


DETERMINISTIC = ["gauss-newton", "least-squares", "measured", "statics"]


@pytest.mark.parametrize("name", DETERMINISTIC)
def test_a_deterministic_solver_answers_the_same_for_every_seed(name):
    from rodbench.benchmark.solver import solver_registry

    assert solver_registry[name].deterministic
    problem = CLEAN[1]
    first, second = (run_solver(name, problem, seed=seed, budget_evals=2000) for seed in (1, 2))
    np.testing.assert_array_equal(first.natural, second.natural)
    assert first.n_evals == second.n_evals


def test_the_searches_are_randomised():
    from rodbench.benchmark.solver import solver_registry

    assert not any(solver_registry[name].deterministic
                   for name in ("sa", "ga", "pso", "cma-es", "bottom-up", "closest-stable"))
